#include "core/config/csv_archive.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace nbv::config {
namespace {

struct Row {
  int view = 0;
  double length_s = 0.0;
  std::string branch = "home";
  bool matched = false;
  std::optional<double> accuracy;
  std::uint64_t seed = 0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("view", &view, Range::NonNegative());
    a->Visit("length_s", &length_s);
    a->VisitChoice("branch", &branch, {"home", "roi", "a,b"});
    a->Visit("matched", &matched);
    a->Visit("accuracy", &accuracy);
    a->Visit("seed", &seed);
  }
};

TEST(CsvArchiveTest, HeaderComesFromTheFieldList) {
  EXPECT_EQ(ToCsv(std::vector<Row>{}), "view,length_s,branch,matched,accuracy,seed\n");
}

TEST(CsvArchiveTest, AbsentValueIsAnEmptyCellNotZero) {
  Row r;
  r.view = 2;
  r.length_s = 0.1;
  EXPECT_EQ(ToCsv(std::vector<Row>{r}),
            "view,length_s,branch,matched,accuracy,seed\n2,0.1,home,0,,0\n");
}

TEST(CsvArchiveTest, AnOlderTableWithoutSomeColumnsKeepsTheirDefaults) {
  // Written before `branch` and `seed` existed.
  const std::vector<Row> rows = FromCsvAllowingAbsentColumns<Row>(
      "view,length_s,matched,accuracy\n3,1.5,1,0.25\n", "old.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].view, 3);
  EXPECT_EQ(rows[0].length_s, 1.5);
  EXPECT_TRUE(rows[0].matched);
  EXPECT_EQ(rows[0].accuracy, 0.25);
  EXPECT_EQ(rows[0].branch, "home") << "absent: the default";
  EXPECT_EQ(rows[0].seed, 0u) << "absent: the default";
  EXPECT_THROW(FromCsv<Row>("view,length_s,matched,accuracy\n3,1.5,1,0.25\n", "old.csv"),
               InputError)
      << "the strict reader still wants every column";
}

TEST(CsvArchiveTest, AnOlderTableMustNotHaveUnknownOrReorderedColumns) {
  try {
    FromCsvAllowingAbsentColumns<Row>("view,colour\n1,red\n", "old.csv");
    FAIL() << "an unknown column";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'colour' is not a known column"), std::string::npos)
        << e.what();
  }
  try {
    FromCsvAllowingAbsentColumns<Row>("length_s,view\n1,2\n", "old.csv");
    FAIL() << "columns out of order";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'view' is out of order"), std::string::npos) << e.what();
  }
}

TEST(CsvArchiveTest, RoundTripIsExact) {
  Row a;
  a.view = 1;
  a.length_s = 0.30000000000000004;
  a.branch = "a,b";  // quoted: holds a comma
  a.matched = true;
  a.accuracy = -29.83;
  a.seed = 12345678901234ull;
  Row b;
  b.view = 2;
  const std::string text = ToCsv(std::vector<Row>{a, b});
  const std::vector<Row> back = FromCsv<Row>(text, "views.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].length_s, a.length_s);
  EXPECT_EQ(back[0].branch, "a,b");
  EXPECT_TRUE(back[0].matched);
  ASSERT_TRUE(back[0].accuracy.has_value());
  EXPECT_EQ(*back[0].accuracy, -29.83);
  EXPECT_EQ(back[0].seed, a.seed);
  EXPECT_FALSE(back[1].accuracy.has_value());
  EXPECT_EQ(ToCsv(back), text);
}

TEST(CsvArchiveTest, BadCellNamesFileLineColumnAndKey) {
  const std::string text =
      "view,length_s,branch,matched,accuracy,seed\n1,0.5,home,0,,0\n2,x,home,0,,0\n";
  try {
    FromCsv<Row>(text, "t/views.csv");
    FAIL() << "a non-number must be refused";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t/views.csv:3:2: length_s: expected a number, got 'x'");
  }
}

TEST(CsvArchiveTest, WrongHeaderIsRefused) {
  EXPECT_THROW(FromCsv<Row>("view,length\n", "t.csv"), InputError);
  EXPECT_THROW(FromCsv<Row>("", "t.csv"), InputError);
}

TEST(CsvArchiveTest, ShortRowIsAnError) {
  EXPECT_THROW(FromCsv<Row>("view,length_s,branch,matched,accuracy,seed\n1,0.5\n", "t.csv"),
               InputError);
}

}  // namespace
}  // namespace nbv::config
