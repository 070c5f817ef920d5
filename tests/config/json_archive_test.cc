#include "core/config/json_archive.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"

namespace nbv::config {
namespace {

struct Inner {
  int count = 3;
  std::vector<double> values = {0.5, 1.0};

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("count", &count, Range::NonNegative());
    a->Visit("values", &values);
  }
};

struct Item {
  std::string name = "a";
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
  }
};

// Fields deliberately not in alphabetical order: the output keeps field order.
struct Record {
  double zeta = 0.1;
  std::uint64_t seed = 18446744073709551615ull;
  bool flag = true;
  std::string text = "quote \" backslash \\ newline \n";
  std::optional<double> present = 2.0;
  std::optional<double> absent;
  Eigen::Vector3d point = Eigen::Vector3d(1.0, -2.5, 1e-7);
  std::vector<std::string> words = {"x=1", "y"};
  std::string choice = "rvp";
  Inner inner;
  std::vector<Item> items = {{"first"}, {"second"}};

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("zeta", &zeta);
    a->Visit("seed", &seed);
    a->Visit("flag", &flag);
    a->Visit("text", &text);
    a->Visit("present", &present);
    a->Visit("absent", &absent);
    a->Visit("point", &point);
    a->Visit("words", &words);
    a->VisitChoice("choice", &choice, {"nbvsc", "rvp"});
    a->Visit("inner", &inner);
    a->Visit("items", &items);
  }
};

TEST(JsonArchiveTest, CompactTextKeepsFieldOrderAndNumberForms) {
  const Record record;
  EXPECT_EQ(ToJson(record, 0),
            "{\"zeta\":0.1,\"seed\":18446744073709551615,\"flag\":true,"
            "\"text\":\"quote \\\" backslash \\\\ newline \\n\",\"present\":2.0,\"absent\":null,"
            "\"point\":[1.0,-2.5,1e-07],\"words\":[\"x=1\",\"y\"],\"choice\":\"rvp\","
            "\"inner\":{\"count\":3,\"values\":[0.5,1.0]},"
            "\"items\":[{\"name\":\"first\"},{\"name\":\"second\"}]}");
}

TEST(JsonArchiveTest, RoundTripRestoresEveryField) {
  Record r;
  r.zeta = 0.30000000000000004;  // needs 17 digits
  r.present.reset();
  r.absent = -1.25;
  r.items.push_back({"third"});
  r.inner.count = 7;
  const Record back = FromJson<Record>(ToJson(r), "test.json");
  EXPECT_EQ(back.zeta, r.zeta);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_FALSE(back.present.has_value());
  ASSERT_TRUE(back.absent.has_value());
  EXPECT_EQ(*back.absent, -1.25);
  EXPECT_EQ(back.text, r.text);
  EXPECT_EQ(back.point, r.point);
  EXPECT_EQ(back.words, r.words);
  ASSERT_EQ(back.items.size(), 3u);
  EXPECT_EQ(back.items[2].name, "third");
  EXPECT_EQ(back.inner.count, 7);
  EXPECT_EQ(ToJson(back), ToJson(r)) << "writing what was read gives the same text";
}

struct One {
  double x = std::numeric_limits<double>::infinity();
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("x", &x);
  }
};

TEST(JsonArchiveTest, NonFiniteDoubleIsWrittenAsNullAndReadAsNan) {
  const One one;
  EXPECT_EQ(ToJson(one, 0), "{\"x\":null}");
  EXPECT_TRUE(std::isnan(FromJson<One>("{\"x\":null}", "t.json").x));
}

TEST(JsonArchiveTest, UnknownKeyIsAnErrorNamingFileAndPath) {
  try {
    FromJson<Record>("{\"inner\":{\"cuont\":1}}", "out/summary.json");
    FAIL() << "an unknown key must be refused";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "out/summary.json: inner.cuont: unknown key");
  }
}

TEST(JsonArchiveTest, WrongTypeAndRangeAreErrors) {
  EXPECT_THROW(FromJson<Record>("{\"flag\":1}", "f.json"), InputError);
  EXPECT_THROW(FromJson<Record>("{\"inner\":{\"count\":-1}}", "f.json"), InputError);
  EXPECT_THROW(FromJson<Record>("{\"choice\":\"other\"}", "f.json"), InputError);
  EXPECT_THROW(FromJson<Record>("{\"zeta\":", "f.json"), InputError) << "syntax error";
  EXPECT_THROW(FromJson<Record>("[1]", "f.json"), InputError) << "not an object";
}

TEST(JsonArchiveTest, AbsentKeysKeepDefaults) {
  const Record r = FromJson<Record>("{}", "empty.json");
  EXPECT_EQ(r.zeta, 0.1);
  EXPECT_EQ(r.items.size(), 2u);
}

}  // namespace
}  // namespace nbv::config

namespace nbv::config {
namespace {

// A new, empty folder of its own under the system's temporary directory.
std::string TempDir() {
  std::string pattern =
      (std::filesystem::temp_directory_path() / "nbvsc_read_text_XXXXXX").string();
  return mkdtemp(pattern.data()) != nullptr ? pattern : "";
}

TEST(ReadTextFileTest, ReturnsEveryByteOfAFile) {
  const std::string dir = TempDir();
  ASSERT_FALSE(dir.empty());
  std::string bytes;
  for (int i = 0; i < 3 * 65536 + 7; ++i) bytes.push_back(static_cast<char>(i * 131 % 256));
  for (const std::string& text : {std::string(), std::string("a\0b\n", 4), bytes}) {
    std::ofstream(dir + "/file", std::ios::binary | std::ios::trunc) << text;
    EXPECT_TRUE(ReadTextFile(dir + "/file") == text) << "a file of " << text.size() << " bytes";
  }
}

TEST(ReadTextFileTest, ReadsAStreamWithoutASizeThrough) {
  const std::string dir = TempDir();
  ASSERT_FALSE(dir.empty());
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Less than a pipe's buffer, so the writer never waits for the reader once both have opened;
  // a reader that gives up early then fails the test instead of killing it (SIGPIPE ignored).
  const std::string text(20000, 'x');
  signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << text; });
  std::string read, error;
  try {
    read = ReadTextFile(fifo);
  } catch (const InputError& e) {
    error = e.what();
  }
  writer.join();
  EXPECT_EQ(error, "");
  EXPECT_EQ(read.size(), text.size());
  EXPECT_TRUE(read == text);
}

TEST(ReadTextFileTest, AMissingFileIsAnErrorNamingIt) {
  try {
    ReadTextFile("/nonexistent/nbvsc/file.yaml");
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/nbvsc/file.yaml"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nbv::config
