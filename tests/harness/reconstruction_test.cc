#include "experiments/harness/reconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/rng.h"
#include "experiments/harness/evaluation.h"

namespace nbv::harness {
namespace {

// The visible half of a sphere seen from `eye`, as a camera would sample it, all fruit points.
PointCloud HalfSphereCloud(const Eigen::Vector3d& center, double radius, const Eigen::Vector3d& eye,
                           Rng& rng) {
  PointCloud cloud;
  for (int i = 0; i < 6000; ++i) {
    Eigen::Vector3d n(rng.Normal(), rng.Normal(), rng.Normal());
    n.normalize();
    const Eigen::Vector3d p = center + radius * n;
    if (n.dot(eye - p) <= 0.0) continue;
    cloud.points.push_back(p);
    cloud.is_fruit.push_back(1);
  }
  return cloud;
}

bool AllFinite(const PointCloud& cloud) {
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) return false;
  }
  return true;
}

TEST(ReconstructionTest, EmptyViewChangesNothing) {
  Reconstruction reconstruction{ReconstructionConfig{}};
  const ViewTiming timing = reconstruction.AddView(PointCloud{}, Pose::Identity(), 1.0);
  EXPECT_GE(timing.tsdf_ms, 0.0);
  EXPECT_TRUE(reconstruction.surface().empty());
  EXPECT_TRUE(reconstruction.Detections().empty());
}

TEST(ReconstructionTest, NonFinitePointsNeverReachTheMaps) {
  Reconstruction reconstruction{ReconstructionConfig{}};
  PointCloud cloud;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  cloud.points = {{nan, 0, 1}, {0, inf, 1}, {0.1, 0.1, 1.0}};
  cloud.is_fruit = {1, 1, 1};
  reconstruction.AddView(cloud, Pose::Identity(), 1.0);
  EXPECT_TRUE(AllFinite(reconstruction.surface()));
  for (const auto& d : reconstruction.Detections()) {
    EXPECT_TRUE(d.shape.T_W_S.translation().allFinite());
    EXPECT_TRUE(std::isfinite(d.shape.Volume()));
  }
}

TEST(ReconstructionTest, SphereSeenFromTwoSidesIsDetectedWithItsVolume) {
  const Eigen::Vector3d center(0.3, 0.5, 0.4);
  const double radius = 0.04;
  Reconstruction reconstruction{ReconstructionConfig{}};
  Rng rng(3);
  const Eigen::Vector3d eyes[] = {
      {0.3, 0.0, 0.4}, {0.3, 1.0, 0.4}, {0.8, 0.5, 0.5}, {-0.2, 0.5, 0.5}};
  for (int i = 0; i < 4; ++i) {
    Pose T_W_C = Pose::Identity();
    T_W_C.translation() = eyes[i];
    reconstruction.AddView(HalfSphereCloud(center, radius, eyes[i], rng), T_W_C, i + 1.0);
  }
  const auto detections = reconstruction.Detections();
  ASSERT_EQ(detections.size(), 1u) << "one sphere, one shape";
  EXPECT_LT((detections[0].shape.T_W_S.translation() - center).norm(), 0.004);
  const double volume = 4.0 / 3.0 * M_PI * radius * radius * radius;
  EXPECT_NEAR(detections[0].shape.Volume() / volume, 1.0, 0.15)
      << "a superellipsoid fit of a sphere's TSDF surface";
}

TEST(EvaluationTest, MatchesDetectionsAndComputesAccuracyAndChamfer) {
  // Two truths; one detection near the second with 10 % more volume; one far-away detection.
  std::vector<Eigen::Vector3d> samples_a = {{0, 0, 0}, {0.01, 0, 0}};
  std::vector<Eigen::Vector3d> samples_b = {{1, 0, 0}, {1.01, 0, 0}};
  std::vector<FruitTruth> truth(2);
  truth[0].id = 0;
  truth[0].center_W = {0, 0, 0};
  truth[0].surface_samples_W = &samples_a;
  truth[1].id = 1;
  truth[1].center_W = {1, 0, 0};
  truth[1].surface_samples_W = &samples_b;
  Detection near;
  near.shape.T_W_S.translation() = Eigen::Vector3d(1.02, 0, 0);
  for (auto& t : truth) {
    t.fitted_volume_m3 = near.shape.Volume() / 1.1;
    t.mesh_volume_m3 = near.shape.Volume() / 1.25;
  }
  near.points_W = {{1.0, 0, 0.002}};
  Detection far;
  far.shape.T_W_S.translation() = Eigen::Vector3d(5, 5, 5);
  far.points_W = {{5, 5, 5}};
  const Evaluation e = Evaluate(truth, {far, near});
  EXPECT_EQ(e.summary.detected, 1);
  EXPECT_EQ(e.summary.fruits, 2);
  EXPECT_FALSE(e.fruits[0].matched);
  ASSERT_TRUE(e.fruits[1].matched);
  EXPECT_EQ(e.fruits[1].detection, 1);
  EXPECT_NEAR(e.fruits[1].center_error_m, 0.02, 1e-12);
  EXPECT_NEAR(e.fruits[1].accuracy_fitted, 0.9, 1e-9);
  EXPECT_NEAR(e.fruits[1].accuracy_mesh, 0.75, 1e-9);
  EXPECT_NEAR(e.fruits[1].chamfer_reconstruction_to_truth_mm, 2.0, 1e-6);
  ASSERT_TRUE(e.summary.mean_accuracy_fitted.has_value());
  EXPECT_NEAR(*e.summary.mean_accuracy_fitted, 0.9, 1e-9);
}

TEST(EvaluationTest, UnchangedDetectionPointsReuseTheirSurfaceScores) {
  // The detection near fruit 1 is evaluated three times: unchanged, its scores come from the
  // cache (and equal the computed ones); with one more point they are computed again.
  std::vector<Eigen::Vector3d> samples = {{1, 0, 0}, {1.01, 0, 0}, {1, 0.01, 0}};
  std::vector<FruitTruth> truth(1);
  truth[0].center_W = {1, 0, 0};
  truth[0].surface_samples_W = &samples;
  truth[0].fitted_volume_m3 = truth[0].mesh_volume_m3 = 1e-4;
  Detection d;
  d.shape.T_W_S.translation() = Eigen::Vector3d(1.0, 0, 0);
  d.points_W = {{1.0, 0, 0.002}, {1.01, 0, 0.004}};
  SurfaceScoreCache cache;
  const Evaluation first = Evaluate(truth, {d}, kMaxMatchDistanceM, &cache);
  const Evaluation again = Evaluate(truth, {d}, kMaxMatchDistanceM, &cache);
  EXPECT_EQ(cache.computed, 1);
  EXPECT_EQ(cache.reused, 1);
  const Evaluation uncached = Evaluate(truth, {d});
  EXPECT_EQ(again.fruits[0].chamfer_mean_mm, uncached.fruits[0].chamfer_mean_mm);
  EXPECT_EQ(again.fruits[0].f_score_pct, uncached.fruits[0].f_score_pct);
  d.points_W.push_back({1.0, 0.01, 0.001});
  const Evaluation changed = Evaluate(truth, {d}, kMaxMatchDistanceM, &cache);
  EXPECT_EQ(cache.computed, 2) << "new points, new scores";
  EXPECT_EQ(changed.fruits[0].chamfer_mean_mm, Evaluate(truth, {d}).fruits[0].chamfer_mean_mm);
  ASSERT_EQ(first.fruits[0].f_score_pct.size(), FScoreThresholdsMm().size());
}

TEST(EvaluationTest, NothingDetectedGivesNoMeansRatherThanAPerfectScore) {
  std::vector<Eigen::Vector3d> samples = {{0, 0, 0}};
  std::vector<FruitTruth> truth(1);
  truth[0].surface_samples_W = &samples;
  truth[0].fitted_volume_m3 = truth[0].mesh_volume_m3 = 1e-4;
  const Evaluation e = Evaluate(truth, {});
  EXPECT_EQ(e.summary.detected, 0);
  EXPECT_FALSE(e.summary.mean_accuracy_fitted.has_value())
      << "no detection has no accuracy, got " << *e.summary.mean_accuracy_fitted;
  EXPECT_FALSE(e.summary.mean_center_error_mm.has_value())
      << "no detection has no centre error; 0 would read as perfect";
  EXPECT_FALSE(e.summary.chamfer_reconstruction_to_truth_mm.has_value())
      << "no detection has no Chamfer; 0 mm would read as perfect";
  EXPECT_FALSE(e.summary.chamfer_mean_mm.has_value());
}

}  // namespace
}  // namespace nbv::harness
