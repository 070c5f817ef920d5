#include "core/config/yaml_archive.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/common/error.h"

namespace nbv::config {
namespace {

struct Inner {
  double voxel_size_m = 0.004;
  bool enabled = true;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("voxel_size_m", &voxel_size_m, Range::Positive());
    a->Visit("enabled", &enabled);
  }
};

struct Item {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  template <typename A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("position_m", &position_m);
  }
};

enum class Mode { kFast, kExact };

struct Outer {
  int count = 3;
  std::uint64_t seed = 0;
  Mode mode = Mode::kFast;
  Inner inner;
  std::vector<Item> items;
  double lo = 0.0;
  double hi = 1.0;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("count", &count, Range::Closed(0, 10));
    a->Visit("seed", &seed);
    a->VisitEnum("mode", &mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}});
    a->Visit("inner", &inner);
    a->Visit("items", &items);
    a->Visit("lo", &lo);
    a->Visit("hi", &hi);
    a->Require(lo < hi, "hi", "must be > lo");
  }
};

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadYamlString<Outer>(yaml, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlArchiveTest, AbsentKeysKeepDefaults) {
  const Outer o = LoadYamlString<Outer>("count: 5\n");
  EXPECT_EQ(o.count, 5);
  EXPECT_DOUBLE_EQ(o.inner.voxel_size_m, 0.004);
  EXPECT_TRUE(o.items.empty());
}

TEST(YamlArchiveTest, ReadsNestedListsEnumsAndVectors) {
  const Outer o = LoadYamlString<Outer>(
      "mode: exact\nseed: 18446744073709551615\ninner: {voxel_size_m: 0.01, enabled: false}\n"
      "items:\n  - {name: a, position_m: [1, 2, 3]}\n  - {name: b}\n");
  EXPECT_EQ(o.mode, Mode::kExact);
  EXPECT_EQ(o.seed, 18446744073709551615ULL);
  EXPECT_DOUBLE_EQ(o.inner.voxel_size_m, 0.01);
  EXPECT_FALSE(o.inner.enabled);
  ASSERT_EQ(o.items.size(), 2u);
  EXPECT_EQ(o.items[0].position_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(o.items[1].name, "b");
}

TEST(YamlArchiveTest, UnknownKeyNamesLineColumnPathAndHint) {
  EXPECT_EQ(ErrorOf("count: 1\ninner:\n  voxel_sise_m: 0.1\n"),
            "test.yaml:3:3: inner.voxel_sise_m: unknown key (did you mean 'voxel_size_m'?)");
}

TEST(YamlArchiveTest, WrongTypeIsReported) {
  EXPECT_EQ(ErrorOf("inner: {enabled: maybe}\n"),
            "test.yaml:1:18: inner.enabled: expected true or false, got 'maybe'");
  EXPECT_EQ(ErrorOf("count: 2.5\n"), "test.yaml:1:8: count: expected an integer, got '2.5'");
  EXPECT_EQ(ErrorOf("inner: 3\n"), "test.yaml:1:8: inner: expected a map of keys");
}

TEST(YamlArchiveTest, RangeViolationShowsValueAndRule) {
  EXPECT_EQ(ErrorOf("inner:\n  voxel_size_m: 0\n"),
            "test.yaml:2:17: inner.voxel_size_m = 0; violated: > 0");
  EXPECT_EQ(ErrorOf("count: 11\n"), "test.yaml:1:8: count = 11; violated: in [0, 10]");
  EXPECT_EQ(ErrorOf("seed: -1\n"), "test.yaml:1:7: seed = -1; violated: >= 0");
}

TEST(YamlArchiveTest, ListItemErrorsNameTheIndex) {
  EXPECT_EQ(ErrorOf("items:\n  - {name: a}\n  - {name: b, position_m: [1, 2]}\n"),
            "test.yaml:3:27: items[1].position_m: expected a list of 3 numbers [x, y, z]");
}

TEST(YamlArchiveTest, ChoiceListsAllowedValues) {
  EXPECT_EQ(ErrorOf("mode: quick\n"),
            "test.yaml:1:7: mode = 'quick'; expected one of: fast, exact");
}

TEST(YamlArchiveTest, RequireReportsCrossFieldRule) {
  EXPECT_EQ(ErrorOf("lo: 2\nhi: 1\n"), "test.yaml:2:5: hi: must be > lo");
}

TEST(YamlArchiveTest, SyntaxErrorHasLocation) {
  EXPECT_NE(ErrorOf("count: [1, 2\n").find("test.yaml:2:1: YAML syntax error"), std::string::npos)
      << ErrorOf("count: [1, 2\n");
}

TEST(YamlArchiveTest, MissingFileIsInputError) {
  try {
    LoadYamlFile<Outer>("/nonexistent/config.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/config.yaml: cannot open file");
  }
}

TEST(YamlArchiveTest, OverridesGoThroughTheStrictLoader) {
  auto reader = YamlReader::FromString("inner: {voxel_size_m: 0.01}\n", "test.yaml");
  reader->Override("inner.voxel_size_m", "0.02");
  reader->Override("count", "7");
  Outer o;
  o.Serialize(reader.get());
  reader->Finish();
  EXPECT_DOUBLE_EQ(o.inner.voxel_size_m, 0.02);
  EXPECT_EQ(o.count, 7);

  auto bad = YamlReader::FromString("", "test.yaml");
  bad->Override("inner.voxel_size_m", "-1");
  Outer unused;
  try {
    unused.Serialize(bad.get());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "test.yaml (--set): inner.voxel_size_m = -1; violated: > 0");
  }
}

TEST(YamlArchiveTest, FileErrorNextToAnOverrideKeepsItsLine) {
  // An override of "h" must not turn the file's own "hi" error into a --set error.
  auto reader = YamlReader::FromString("lo: 0\nhi: -1\n", "test.yaml");
  reader->Override("h", "5");  // a prefix of "hi", not "hi" itself
  Outer o;
  try {
    o.Serialize(reader.get());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "test.yaml:2:5: hi: must be > lo");
  }
}

TEST(YamlArchiveTest, WriterOutputReadsBackIdentically) {
  Outer o;
  o.count = 9;
  o.seed = 123456789012345ULL;
  o.mode = Mode::kExact;
  o.inner.voxel_size_m = 0.1 + 0.2;  // not exactly representable in short decimal
  o.items = {{"x", Eigen::Vector3d(0.25, -1.5, 1e-9)}};
  const std::string text = ToYaml(o);
  const Outer back = LoadYamlString<Outer>(text);
  EXPECT_EQ(back.count, 9);
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_EQ(back.mode, Mode::kExact);
  EXPECT_EQ(back.inner.voxel_size_m, o.inner.voxel_size_m) << text;
  ASSERT_EQ(back.items.size(), 1u);
  EXPECT_EQ(back.items[0].position_m, o.items[0].position_m) << text;
}

TEST(YamlArchiveTest, LocateFindsNestedListKeys) {
  auto reader = YamlReader::FromString("a: 1\nitems:\n  - {name: a}\n  - name: b\n", "t.yaml");
  EXPECT_EQ(reader->Locate("items[1].name"), "t.yaml:4:11: ");
}

}  // namespace
}  // namespace nbv::config

#include "core/config/config_check.h"

namespace nbv::config {
namespace {

TEST(ConfigCheckTest, ValidConfigPasses) { CheckConfig(Outer{}, "Outer"); }

TEST(ConfigCheckDeathTest, RangeViolationNamesTheKeyPath) {
  Outer bad;
  bad.inner.voxel_size_m = 0.0;
  EXPECT_DEATH(CheckConfig(bad, "Outer"), "Outer.inner.voxel_size_m must be > 0");
}

TEST(ConfigCheckDeathTest, RequireRuleIsChecked) {
  Outer bad;
  bad.lo = 2.0;
  EXPECT_DEATH(CheckConfig(bad, "Outer"), "Outer.hi must be > lo");
}

TEST(RangeTest, InfinityIsNeverInRange) {
  EXPECT_FALSE(Range::Positive().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Range{}.Contains(-std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(Range{}.Contains(1e300));
}

}  // namespace
}  // namespace nbv::config
