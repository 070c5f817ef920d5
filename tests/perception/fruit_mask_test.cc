#include "core/perception/fruit_mask.h"

#include <gtest/gtest.h>

namespace nbv::perception {
namespace {

struct Hsv {
  double hue_deg = 0.0;
  double saturation = 0.0;
  double value = 0.0;
};

Hsv ToHsv(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Hsv hsv;
  RgbToHsv(r, g, b, &hsv.hue_deg, &hsv.saturation, &hsv.value);
  return hsv;
}

// The mask of a 1x1 image of one colour.
bool IsFruit(std::uint8_t r, std::uint8_t g, std::uint8_t b,
             const FruitMaskConfig& config = FruitMaskConfig{}) {
  RgbImage rgb(1, 1, 3);
  rgb.at(0, 0, 0) = r;
  rgb.at(0, 0, 1) = g;
  rgb.at(0, 0, 2) = b;
  const MaskImage mask = FruitMask(rgb, config);
  EXPECT_EQ(mask.width(), 1);
  EXPECT_EQ(mask.height(), 1);
  EXPECT_TRUE(mask.at(0, 0) == 0 || mask.at(0, 0) == 1) << "mask values are 0 or 1";
  return mask.at(0, 0) == 1;
}

TEST(RgbToHsvTest, PureRedIsHueZero) {
  const Hsv hsv = ToHsv(255, 0, 0);
  EXPECT_DOUBLE_EQ(hsv.hue_deg, 0.0);
  EXPECT_DOUBLE_EQ(hsv.saturation, 1.0);
  EXPECT_DOUBLE_EQ(hsv.value, 1.0);
}

TEST(RgbToHsvTest, PureGreenIsHue120) {
  const Hsv hsv = ToHsv(0, 255, 0);
  EXPECT_DOUBLE_EQ(hsv.hue_deg, 120.0);
  EXPECT_DOUBLE_EQ(hsv.saturation, 1.0);
}

TEST(RgbToHsvTest, PureBlueIsHue240) { EXPECT_DOUBLE_EQ(ToHsv(0, 0, 255).hue_deg, 240.0); }

// (204, 41, 9): max 204 (red), min 9, so hue = 60 * (41 - 9) / 195, saturation 195 / 204, value
// 204 / 255.
TEST(RgbToHsvTest, FruitColour) {
  const Hsv hsv = ToHsv(204, 41, 9);
  EXPECT_NEAR(hsv.hue_deg, 60.0 * 32.0 / 195.0, 1e-12) << "about 9.85 degrees";
  EXPECT_NEAR(hsv.saturation, 195.0 / 204.0, 1e-12);
  EXPECT_NEAR(hsv.value, 0.8, 1e-12);
}

// Red maximum with blue above green: the hue is just below 360, never negative.
TEST(RgbToHsvTest, MagentaRedWrapsToJustBelow360) {
  const Hsv hsv = ToHsv(204, 0, 34);  // 60 * (0 - 34) / 204 = -10 -> 350
  EXPECT_NEAR(hsv.hue_deg, 350.0, 1e-12);
}

TEST(RgbToHsvTest, GreyHasZeroSaturation) {
  const Hsv hsv = ToHsv(128, 128, 128);
  EXPECT_DOUBLE_EQ(hsv.saturation, 0.0);
  EXPECT_NEAR(hsv.value, 128.0 / 255.0, 1e-12);
}

TEST(RgbToHsvTest, BlackHasZeroSaturationAndValue) {
  const Hsv hsv = ToHsv(0, 0, 0);
  EXPECT_DOUBLE_EQ(hsv.saturation, 0.0) << "no division by a zero maximum";
  EXPECT_DOUBLE_EQ(hsv.value, 0.0);
}

TEST(FruitMaskTest, AcceptsFruitRed) { EXPECT_TRUE(IsFruit(204, 41, 9)); }

TEST(FruitMaskTest, AcceptsDarkerShadesOfFruitRed) {
  EXPECT_TRUE(IsFruit(102, 20, 4)) << "half brightness";
  EXPECT_TRUE(IsFruit(51, 10, 2)) << "a quarter brightness (value 0.2)";
}

TEST(FruitMaskTest, AcceptsLighterShadesOfFruitRed) {
  EXPECT_TRUE(IsFruit(255, 51, 11)) << "full brightness";
  EXPECT_TRUE(IsFruit(255, 110, 80)) << "highlight, saturation 0.69";
}

TEST(FruitMaskTest, RejectsLeafGreen) { EXPECT_FALSE(IsFruit(60, 83, 22)) << "hue ~83 degrees"; }

TEST(FruitMaskTest, RejectsStem) { EXPECT_FALSE(IsFruit(101, 118, 40)) << "hue ~73 degrees"; }

TEST(FruitMaskTest, RejectsGreyWhiteAndBlack) {
  EXPECT_FALSE(IsFruit(128, 128, 128)) << "grey: saturation 0";
  EXPECT_FALSE(IsFruit(255, 255, 255)) << "white: saturation 0";
  EXPECT_FALSE(IsFruit(0, 0, 0)) << "black: value 0";
}

TEST(FruitMaskTest, RejectsRedTooDarkForValueMin) {
  EXPECT_FALSE(IsFruit(20, 4, 1)) << "value 20/255 = 0.08 < value_min 0.12";
}

TEST(FruitMaskTest, RejectsPaleRedBelowSaturationMin) {
  EXPECT_FALSE(IsFruit(255, 200, 190)) << "saturation 65/255 = 0.25 < saturation_min 0.45";
}

// hue_min_deg = -20 means [340, 360) and [0, 35].
TEST(FruitMaskTest, HueWrapsAroundZero) {
  EXPECT_TRUE(IsFruit(204, 0, 34)) << "hue 350 is inside [-20, 35]";
  EXPECT_FALSE(IsFruit(204, 0, 102)) << "hue 330 is outside [-20, 35]";
  FruitMaskConfig no_wrap;
  no_wrap.hue_min_deg = 0.0;
  EXPECT_FALSE(IsFruit(204, 0, 34, no_wrap)) << "hue 350 is outside [0, 35]";
}

TEST(FruitMaskTest, HueBoundsAreInclusive) {
  FruitMaskConfig config;
  config.hue_min_deg = -60.0;  // 300
  config.hue_max_deg = 120.0;
  EXPECT_TRUE(IsFruit(0, 255, 0, config)) << "hue exactly 120 = hue_max_deg";
  EXPECT_TRUE(IsFruit(255, 0, 255, config)) << "hue exactly 300 = hue_min_deg + 360";
  EXPECT_FALSE(IsFruit(0, 255, 1, config)) << "hue just above 120";
}

TEST(FruitMaskTest, MaskMatchesImageLayout) {
  RgbImage rgb(3, 2, 3);
  // Fruit at (2, 0) and (0, 1), leaf elsewhere.
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 3; ++u) {
      const bool fruit = (u == 2 && v == 0) || (u == 0 && v == 1);
      rgb.at(u, v, 0) = fruit ? 204 : 60;
      rgb.at(u, v, 1) = fruit ? 41 : 83;
      rgb.at(u, v, 2) = fruit ? 9 : 22;
    }
  }
  const MaskImage mask = FruitMask(rgb, FruitMaskConfig{});
  ASSERT_EQ(mask.width(), 3);
  ASSERT_EQ(mask.height(), 2);
  ASSERT_EQ(mask.channels(), 1);
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 3; ++u) {
      const int expected = (u == 2 && v == 0) || (u == 0 && v == 1) ? 1 : 0;
      EXPECT_EQ(mask.at(u, v), expected) << "pixel (" << u << ", " << v << ")";
    }
  }
}

}  // namespace
}  // namespace nbv::perception
