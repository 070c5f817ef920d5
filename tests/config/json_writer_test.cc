#include "core/config/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace nbv::config {
namespace {

struct Leaf {
  std::string name = "a";
  Eigen::Vector3d position_m = Eigen::Vector3d(1.0, -2.5, 0.0);
  template <typename A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("position_m", &position_m);
  }
};

enum class Mode { kFast, kExact };

struct Branch {
  double voxel_size_m = 0.004;
  bool enabled = true;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("voxel_size_m", &voxel_size_m, Range::Positive());
    a->Visit("enabled", &enabled);
  }
};

struct Root {
  int count = 3;
  std::uint64_t seed = 18446744073709551615ull;
  Mode mode = Mode::kExact;
  std::string planner = "nbv_sc";
  Branch branch;
  std::vector<Leaf> leaves = {Leaf{}, Leaf{"b", Eigen::Vector3d(0.1, 0.2, 0.3)}};
  std::vector<double> weights = {0.5, 2.0};
  template <typename A>
  void Serialize(A* a) {
    a->Visit("count", &count, Range::Closed(0, 10));
    a->Visit("seed", &seed);
    a->VisitEnum("mode", &mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}});
    a->VisitChoice("planner", &planner, {"nbv_sc", "rvp"});
    a->Visit("branch", &branch);
    a->Visit("leaves", &leaves);
    a->Visit("weights", &weights);
    a->Require(count > 0, "count", "must be > 0");
  }
};

// Fields listed in an order that is not alphabetical, to see that the writer keeps it.
struct Unsorted {
  int zeta = 1;
  int alpha = 2;
  int mid = 3;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("zeta", &zeta);
    a->Visit("alpha", &alpha);
    a->Visit("mid", &mid);
  }
};

struct OneDouble {
  double x = 0.0;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("x", &x);
  }
};

struct OneString {
  std::string s;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("s", &s);
  }
};

struct EmptyList {
  std::vector<Leaf> leaves;
  std::vector<double> values;
  template <typename A>
  void Serialize(A* a) {
    a->Visit("leaves", &leaves);
    a->Visit("values", &values);
  }
};

TEST(JsonWriterTest, NestedConfigCompactMatchesExpectedText) {
  const std::string expected =
      "{\"count\":3,\"seed\":18446744073709551615,\"mode\":\"exact\",\"planner\":\"nbv_sc\","
      "\"branch\":{\"voxel_size_m\":0.004,\"enabled\":true},"
      "\"leaves\":[{\"name\":\"a\",\"position_m\":[1.0,-2.5,0.0]},"
      "{\"name\":\"b\",\"position_m\":[0.1,0.2,0.3]}],"
      "\"weights\":[0.5,2.0]}";
  EXPECT_EQ(ToJson(Root{}, 0), expected);
}

TEST(JsonWriterTest, NestedConfigPrettyMatchesExpectedText) {
  const std::string expected = R"({
  "count": 3,
  "seed": 18446744073709551615,
  "mode": "exact",
  "planner": "nbv_sc",
  "branch": {
    "voxel_size_m": 0.004,
    "enabled": true
  },
  "leaves": [
    {
      "name": "a",
      "position_m": [1.0, -2.5, 0.0]
    },
    {
      "name": "b",
      "position_m": [0.1, 0.2, 0.3]
    }
  ],
  "weights": [0.5, 2.0]
})";
  EXPECT_EQ(ToJson(Root{}), expected);
}

TEST(JsonWriterTest, KeysFollowFieldOrderNotAlphabetical) {
  EXPECT_EQ(ToJson(Unsorted{}, 0), "{\"zeta\":1,\"alpha\":2,\"mid\":3}");
}

TEST(JsonWriterTest, EmptyListsAreEmptyArrays) {
  EXPECT_EQ(ToJson(EmptyList{}, 0), "{\"leaves\":[],\"values\":[]}");
  EXPECT_EQ(ToJson(EmptyList{}), "{\n  \"leaves\": [],\n  \"values\": []\n}");
}

// The text of each double reads back (strtod) to exactly the same value.
TEST(JsonWriterTest, DoublesRoundTripExactly) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           2.0 / 3.0,
                           -1e-300,
                           6.02214076e23,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           std::nextafter(1.0, 2.0),
                           123456789.125};
  for (const double x : values) {
    const std::string text = JsonNumber(x);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << "text " << text;
  }
}

TEST(JsonWriterTest, ShortestTextIsUsedWhenItRoundTrips) {
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(0.004), "0.004");
  EXPECT_EQ(JsonNumber(1.0 / 3.0), "0.3333333333333333");  // 16 digits suffice
  EXPECT_EQ(JsonNumber(1e20), "1e+20");
}

TEST(JsonWriterTest, IntegralDoublesKeepADecimalPoint) {
  EXPECT_EQ(JsonNumber(2.0), "2.0");
  EXPECT_EQ(JsonNumber(0.0), "0.0");
  EXPECT_EQ(JsonNumber(-0.0), "-0.0");
  EXPECT_EQ(JsonNumber(-150.0), "-150.0");
}

TEST(JsonWriterTest, NonFiniteDoublesBecomeNull) {
  EXPECT_EQ(ToJson(OneDouble{std::numeric_limits<double>::quiet_NaN()}, 0), "{\"x\":null}");
  EXPECT_EQ(ToJson(OneDouble{std::numeric_limits<double>::infinity()}, 0), "{\"x\":null}");
  EXPECT_EQ(ToJson(OneDouble{-std::numeric_limits<double>::infinity()}, 0), "{\"x\":null}");
}

TEST(JsonWriterTest, QuotesAndBackslashesAreEscaped) {
  EXPECT_EQ(ToJson(OneString{"say \"hi\" C:\\dir\\"}, 0), R"({"s":"say \"hi\" C:\\dir\\"})");
}

TEST(JsonWriterTest, ControlCharactersAreEscaped) {
  const std::string s = std::string("a\nb\tc\rd\be\ff") + '\x01' + '\x1f' + std::string(1, '\0');
  EXPECT_EQ(JsonString(s), R"("a\nb\tc\rd\be\ff\u0001\u001f\u0000")");
  // DEL (0x7f) and '/' need no escape.
  EXPECT_EQ(JsonString("\x7f/"), "\"\x7f/\"");
}

TEST(JsonWriterTest, ValidUtf8PassesThroughInvalidBytesAreReplaced) {
  const std::string valid = "Gr\xc3\xbc\xc3\x9f \xe2\x82\xac \xf0\x9f\x8c\xb6";  // Grüß € 🌶
  EXPECT_EQ(JsonString(valid), "\"" + valid + "\"");
  EXPECT_EQ(JsonString("a\xff"
                       "b"),
            R"("a\ufffdb")")
      << "a byte that never starts UTF-8";
  EXPECT_EQ(JsonString("\xc3"), R"("\ufffd")") << "a truncated sequence";
  EXPECT_EQ(JsonString("\xc0\xaf"), R"("\ufffd\ufffd")") << "an overlong '/'";
  EXPECT_EQ(JsonString("\xed\xa0\x80"), R"("\ufffd\ufffd\ufffd")") << "a UTF-16 surrogate";
}

TEST(JsonWriterTest, KeysAreEscapedToo) {
  JsonObject object;
  object.Add("a\"b", 1);
  EXPECT_EQ(object.Text(0), R"({"a\"b":1})");
}

TEST(JsonObjectTest, BuildsNestedDocumentInInsertionOrder) {
  JsonObject versions;
  versions.Add("eigen", "3.4.0").Add("ceres", std::string("2.1.0"));
  JsonArray views;
  views.Add(JsonObject().Add("view", 0).Add("branch", "home"));
  JsonObject summary;
  summary.Add("seed", std::uint64_t{7})
      .Add("wall_time_s", 12.5)
      .Add("complete", false)
      .Add("missing", std::numeric_limits<double>::quiet_NaN())
      .AddNull("renderer")
      .Add("planning_ms", std::vector<double>{1.5, 2.0})
      .Add("planners", std::vector<std::string>{"nbv_sc", "rvp"})
      .Add("versions", versions)
      .Add("views", views)
      .AddRaw("config", ToJson(Unsorted{}, 0));
  EXPECT_EQ(summary.Text(0),
            "{\"seed\":7,\"wall_time_s\":12.5,\"complete\":false,\"missing\":null,"
            "\"renderer\":null,\"planning_ms\":[1.5,2.0],\"planners\":[\"nbv_sc\",\"rvp\"],"
            "\"versions\":{\"eigen\":\"3.4.0\",\"ceres\":\"2.1.0\"},"
            "\"views\":[{\"view\":0,\"branch\":\"home\"}],"
            "\"config\":{\"zeta\":1,\"alpha\":2,\"mid\":3}}");
  EXPECT_EQ(summary.size(), 10u);
  EXPECT_TRUE(summary.Contains("views"));
  EXPECT_FALSE(summary.Contains("view"));
}

TEST(JsonObjectTest, ConfigObjectNestsWithIndentation) {
  JsonObject summary;
  summary.Add("seed", 1).Add("config", ToJsonObject(Unsorted{}));
  EXPECT_EQ(summary.Text(),
            "{\n  \"seed\": 1,\n  \"config\": {\n    \"zeta\": 1,\n    \"alpha\": 2,\n"
            "    \"mid\": 3\n  }\n}");
}

TEST(JsonObjectTest, EmptyObjectAndArray) {
  EXPECT_EQ(JsonObject().Text(), "{}");
  EXPECT_EQ(JsonArray().Text(), "[]");
  EXPECT_TRUE(JsonObject().empty());
}

TEST(JsonObjectDeathTest, AddingAKeyTwiceAborts) {
  JsonObject object;
  object.Add("x", 1);
  EXPECT_DEATH(object.Add("x", 2), "key 'x' added twice");
}

}  // namespace
}  // namespace nbv::config
