#include "core/completion/missing_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace nbv::completion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Pose SomePose() {
  return MakePose(Eigen::Vector3d(0.3, 0.6, 0.4),
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
}

Superellipsoid Shape(double a, double b, double c, double e1, double e2) {
  Superellipsoid s;
  s.semi_axes_m = Eigen::Vector3d(a, b, c);
  s.e1 = e1;
  s.e2 = e2;
  s.T_W_S = SomePose();
  return s;
}

double LocalZ(const Superellipsoid& s, const Eigen::Vector3d& p_W) {
  return (s.T_W_S.inverse() * p_W).z();
}

// What one side sees: the dense surface samples with local z > 0.
std::vector<Eigen::Vector3d> UpperHalf(const Superellipsoid& s, int dense) {
  std::vector<Eigen::Vector3d> half;
  for (const auto& p : s.SampleSurface(dense)) {
    if (LocalZ(s, p) > 0.0) half.push_back(p);
  }
  return half;
}

TEST(MissingSurfaceTest, HalfObservedSphereMatchesTheAnalyticCount) {
  // Sphere of radius r observed on z > 0. A point at polar angle phi > pi/2 is at chord distance
  // 2 r sin((phi - pi/2) / 2) from the nearest rim point, so it is missing iff
  // z < -r sin(2 asin(tau / (2 r))): not half of the samples, since the band within tau below
  // the rim is close to observed points (about 0.5 - 0.18 = 32 % for r = 4 cm, tau = 1.5 cm).
  const double r = 0.04;
  const Superellipsoid sphere = Shape(r, r, r, 1.0, 1.0);
  const MissingSurfaceConfig config;
  const double z_limit = -r * std::sin(2.0 * std::asin(config.missing_distance_m / (2.0 * r)));
  int expected = 0;
  for (const auto& p : sphere.SampleSurface(config.num_samples)) {
    expected += LocalZ(sphere, p) < z_limit;
  }
  const MissingSurface missing = EstimateMissingSurface(sphere, UpperHalf(sphere, 40000), config);
  EXPECT_EQ(missing.num_samples, 500);
  EXPECT_EQ(missing.num_missing, static_cast<int>(missing.missing_points_W.size()));
  // The observed set is a discrete subset of the hemisphere, so it can only add missing samples,
  // and only within ~0.01 mm of the threshold.
  EXPECT_GE(missing.num_missing, expected);
  EXPECT_LE(missing.num_missing, expected + 2) << "analytic count " << expected;
  EXPECT_NEAR(missing.num_missing / 500.0, 0.5 - (-z_limit) / (2 * r), 0.02)
      << "uniform area: the missing fraction is the height fraction below z_limit";
}

TEST(MissingSurfaceTest, HalfObservedSuperellipsoidMissesOnlyTheUnseenSide) {
  // Every observed point has local z > 0, so a sample with z < -tau is certainly missing; every
  // sample with z >= 0 has a dense observed neighbour, so it is never missing.
  const Superellipsoid s = Shape(0.042, 0.037, 0.045, 0.6, 0.7);
  const MissingSurfaceConfig config;
  const MissingSurface missing = EstimateMissingSurface(s, UpperHalf(s, 40000), config);
  int below_tau = 0, below_zero = 0;
  for (const auto& p : s.SampleSurface(config.num_samples)) {
    below_tau += LocalZ(s, p) < -config.missing_distance_m;
    below_zero += LocalZ(s, p) < 0.0;
  }
  EXPECT_GE(missing.num_missing, below_tau);
  EXPECT_LE(missing.num_missing, below_zero);
  EXPECT_NEAR(below_zero, 250, 5) << "test geometry: half of the samples lie below z = 0";
  for (const auto& p : missing.missing_points_W) {
    ASSERT_LT(LocalZ(s, p), 0.0) << "a sample on the observed side was reported missing";
  }
  EXPECT_LT(LocalZ(s, missing.missing_centroid_W), -0.02)
      << "the missing centroid lies on the unseen side";
  EXPECT_TRUE(missing.complete_center_W.isApprox(s.center_W()));
  EXPECT_TRUE(missing.enters_planning);
}

TEST(MissingSurfaceTest, FullyObservedShapeMissesNothing) {
  const Superellipsoid s = Shape(0.042, 0.037, 0.045, 0.6, 0.7);
  const MissingSurface missing = EstimateMissingSurface(s, s.SampleSurface(5000), {});
  EXPECT_EQ(missing.num_missing, 0);
  EXPECT_TRUE(missing.missing_points_W.empty());
  EXPECT_FALSE(missing.enters_planning);
  EXPECT_TRUE(missing.missing_centroid_W.isApprox(s.center_W()))
      << "with nothing missing the centroid falls back to the fitted centre";
}

TEST(MissingSurfaceTest, EntersPlanningIffAtLeastMinMissing) {
  const Superellipsoid s = Shape(0.042, 0.037, 0.045, 0.6, 0.7);
  const auto observed = UpperHalf(s, 20000);
  MissingSurfaceConfig config;
  const int n = EstimateMissingSurface(s, observed, config).num_missing;
  ASSERT_GT(n, 0);
  config.min_missing = n;
  EXPECT_TRUE(EstimateMissingSurface(s, observed, config).enters_planning) << n << " >= " << n;
  config.min_missing = n + 1;
  EXPECT_FALSE(EstimateMissingSurface(s, observed, config).enters_planning) << n << " < " << n + 1;
}

TEST(MissingSurfaceTest, NoFiniteObservationMeansEverythingMissingWithoutNaN) {
  const Superellipsoid s = Shape(0.042, 0.037, 0.045, 0.6, 0.7);
  for (const auto& observed : {std::vector<Eigen::Vector3d>{},
                               std::vector<Eigen::Vector3d>(10, Eigen::Vector3d::Constant(kNaN))}) {
    const MissingSurface missing = EstimateMissingSurface(s, observed, {});
    EXPECT_EQ(missing.num_missing, 500);
    EXPECT_TRUE(missing.missing_centroid_W.allFinite());
    EXPECT_LT((missing.missing_centroid_W - s.center_W()).norm(), 0.002)
        << "a near-uniform full sample is centred on the shape";
    for (const auto& p : missing.missing_points_W) ASSERT_TRUE(p.allFinite());
  }
}

TEST(MissingSurfaceTest, NaNObservedPointsAreIgnored) {
  const Superellipsoid s = Shape(0.042, 0.037, 0.045, 0.6, 0.7);
  auto observed = UpperHalf(s, 20000);
  const int clean = EstimateMissingSurface(s, observed, {}).num_missing;
  observed.insert(observed.begin() + 5, Eigen::Vector3d(kNaN, 0, 0));
  observed.push_back(Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  const MissingSurface missing = EstimateMissingSurface(s, observed, {});
  EXPECT_EQ(missing.num_missing, clean);
  EXPECT_TRUE(missing.missing_centroid_W.allFinite());
}

}  // namespace
}  // namespace nbv::completion
