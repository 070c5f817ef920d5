#include "core/planning/dissimilarity.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/config/config_check.h"

namespace nbv::planning {
namespace {

constexpr double kTol = 1e-12;

// A view at origin looking along the direction with the given angle (rad) from +x, in the xy
// plane.
Viewpoint View(const Eigen::Vector3d& origin, double angle_rad = 0.0) {
  Viewpoint v;
  v.origin_W = origin;
  v.direction_W = Eigen::Vector3d(std::cos(angle_rad), std::sin(angle_rad), 0.0);
  return v;
}

const VpdConfig kDefault;

TEST(DissimilarityTest, IdenticalViewsAreZero) {
  const Viewpoint a = View({0.3, -0.2, 1.1}, 0.7);
  EXPECT_EQ(Dissimilarity(a, a, kDefault), 0.0);
}

// Same direction, some distance: 1 - cos 0 = 0, whatever the distance below the threshold.
TEST(DissimilarityTest, ParallelViewsCloserThanTheThresholdAreZero) {
  EXPECT_NEAR(Dissimilarity(View({0, 0, 0}), View({0.05, 0, 0}), kDefault), 0.0, kTol);
}

TEST(DissimilarityTest, AngleAboveThresholdIsOne) {
  // 31 deg > 30 deg, origins 1 cm apart.
  const double angle = 31.0 * M_PI / 180.0;
  EXPECT_EQ(Dissimilarity(View({0, 0, 0}), View({0.01, 0, 0}, angle), kDefault), 1.0);
}

TEST(DissimilarityTest, DistanceAboveThresholdIsOne) {
  // 0.11 m > 0.1 m, same direction.
  EXPECT_EQ(Dissimilarity(View({0, 0, 0}), View({0, 0.11, 0}), kDefault), 1.0);
}

TEST(DissimilarityTest, InBetweenPairIsComputedByHand) {
  // 20 deg apart, 0.05 m apart: (1 - cos 20 deg) * 0.05 / 0.1 = 0.0603073792...
  const double angle = 20.0 * M_PI / 180.0;
  const double expected = (1.0 - 0.93969262078590838) * 0.5;
  EXPECT_NEAR(Dissimilarity(View({0, 0, 0}), View({0.03, 0.04, 0}, angle), kDefault), expected,
              kTol);
  EXPECT_NEAR(expected, 0.030153689607045808, kTol);
}

TEST(DissimilarityTest, IsSymmetric) {
  const Viewpoint a = View({0.01, 0.02, 0.0}, 0.1);
  const Viewpoint b = View({0.03, -0.01, 0.02}, 0.35);
  EXPECT_NEAR(Dissimilarity(a, b, kDefault), Dissimilarity(b, a, kDefault), kTol);
}

// Just inside both thresholds the value is at most 1 - cos(theta): the formula (dissimilarity.h)
// jumps to 1 at the thresholds.
TEST(DissimilarityTest, JustInsideBothThresholdsIsOneMinusCosTheta) {
  const double angle = kDefault.theta_thresh_rad - 1e-9;
  const double d = kDefault.dist_thresh_m - 1e-12;
  EXPECT_NEAR(Dissimilarity(View({0, 0, 0}), View({0, 0, d}, angle), kDefault),
              1.0 - std::cos(M_PI / 6), 1e-8);
}

TEST(DissimilarityTest, ThresholdsComeFromTheConfig) {
  const double angle = 20.0 * M_PI / 180.0;
  const Viewpoint a = View({0, 0, 0});
  const Viewpoint b = View({0.03, 0.04, 0}, angle);  // 0.05 m apart
  VpdConfig config;
  config.theta_thresh_rad = 10.0 * M_PI / 180.0;
  EXPECT_EQ(Dissimilarity(a, b, config), 1.0) << "20 deg > theta_thresh 10 deg";
  config = VpdConfig{};
  config.dist_thresh_m = 0.04;
  EXPECT_EQ(Dissimilarity(a, b, config), 1.0) << "0.05 m > dist_thresh 0.04 m";
  config.dist_thresh_m = 0.2;
  EXPECT_NEAR(Dissimilarity(a, b, config), (1.0 - std::cos(angle)) * 0.05 / 0.2, kTol)
      << "the in-between value divides by dist_thresh";
}

TEST(MinDissimilarityTest, NoPastViewsIsOne) {
  EXPECT_EQ(MinDissimilarity(View({0, 0, 0}), {}, kDefault), 1.0);
}

TEST(MinDissimilarityTest, IsTheMinimumOverPastViews) {
  const Viewpoint candidate = View({0, 0, 0});
  const double a20 = 20.0 * M_PI / 180.0;
  const double a10 = 10.0 * M_PI / 180.0;
  const std::vector<Viewpoint> past = {
      View({1.0, 0, 0}),        // far: 1
      View({0.05, 0, 0}, a20),  // (1 - cos 20) * 0.5 = 0.0302
      View({0.08, 0, 0}, a10),  // (1 - cos 10) * 0.8 = 0.01215
      View({0.0, 0, 0}, 1.0),   // 57 deg: 1
  };
  const double expected = (1.0 - std::cos(a10)) * 0.8;
  EXPECT_NEAR(MinDissimilarity(candidate, past, kDefault), expected, kTol);
  // The order of the past views does not matter.
  const std::vector<Viewpoint> reversed(past.rbegin(), past.rend());
  EXPECT_NEAR(MinDissimilarity(candidate, reversed, kDefault), expected, kTol);
}

TEST(MinDissimilarityTest, AllPastViewsFarIsOne) {
  const std::vector<Viewpoint> past = {View({1, 0, 0}), View({0, 0, 0}, M_PI)};
  EXPECT_EQ(MinDissimilarity(View({0, 0, 0}), past, kDefault), 1.0);
}

TEST(VpdConfigTest, DefaultsAreTheSpecValues) {
  EXPECT_NEAR(kDefault.theta_thresh_rad, M_PI / 6, kTol);
  EXPECT_EQ(kDefault.dist_thresh_m, 0.1);
  EXPECT_EQ(kDefault.min_vpd, 0.1);
}

// (1 - cos angle) exceeds 1 beyond pi/2: the range keeps VpD within [0, 1].
TEST(VpdConfigDeathTest, ThetaThresholdAboveHalfPiIsRejected) {
  config::CheckConfig(kDefault, "vpd");
  VpdConfig bad;
  bad.theta_thresh_rad = 2.0;
  EXPECT_DEATH(config::CheckConfig(bad, "vpd"), "vpd.theta_thresh_rad must be");
}

}  // namespace
}  // namespace nbv::planning
