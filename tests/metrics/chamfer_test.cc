#include "core/metrics/chamfer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/common/rng.h"

namespace nbv::metrics {
namespace {

using Points = std::vector<Eigen::Vector3d>;

// 3 x 3 x 3 grid with 1 cm spacing, shifted by `offset_m`.
Points Grid(const Eigen::Vector3d& offset_m) {
  Points points;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) points.push_back(0.01 * Eigen::Vector3d(i, j, k) + offset_m);
    }
  }
  return points;
}

double BruteForceMeanNearestM(const Points& from, const Points& to) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : from) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : to) best = std::min(best, (p - q).norm());
    sum += best;
  }
  return sum / static_cast<double>(from.size());
}

TEST(ChamferTest, IdenticalSetsAreZero) {
  const ChamferResult r = Chamfer(Grid(Eigen::Vector3d::Zero()), Grid(Eigen::Vector3d::Zero()));
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.reconstruction_to_truth_mm, 0.0);
  EXPECT_EQ(r.truth_to_reconstruction_mm, 0.0);
  EXPECT_EQ(r.mean_mm, 0.0);
  EXPECT_EQ(r.n_reconstruction, 27u);
  EXPECT_EQ(r.n_truth, 27u);
}

TEST(ChamferTest, TwoPointsAgainstOneIsAsymmetric) {
  // Reconstruction {0, 2 mm} against truth {0}: reconstruction->truth = (0 + 2) / 2 = 1 mm,
  // truth->reconstruction = 0, mean = 0.5 mm.
  const ChamferResult r = Chamfer({Eigen::Vector3d::Zero(), {0.002, 0.0, 0.0}}, {{0.0, 0.0, 0.0}});
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.reconstruction_to_truth_mm, 1.0, 1e-12);
  EXPECT_NEAR(r.truth_to_reconstruction_mm, 0.0, 1e-12);
  EXPECT_NEAR(r.mean_mm, 0.5, 1e-12);
  EXPECT_EQ(r.n_reconstruction, 2u);
  EXPECT_EQ(r.n_truth, 1u);
}

TEST(ChamferTest, PrecisionRecallAndFScoreAtThresholds) {
  // Reconstruction {0, 2 mm, 6 mm} against truth {0}: its points lie 0, 2 and 6 mm from the
  // truth, the truth point 0 mm from it. Precision at 1, 2.5, 7 mm: 1/3, 2/3, 3/3; recall 100 %
  // at each; F = 2 P R / (P + R): 50, 80, 100 %.
  const ChamferResult r = Chamfer({Eigen::Vector3d::Zero(), {0.002, 0.0, 0.0}, {0.0, 0.006, 0.0}},
                                  {{0.0, 0.0, 0.0}}, {1.0, 2.5, 7.0});
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.f_score_pct.size(), 3u);
  EXPECT_NEAR(r.precision_pct[0], 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(r.precision_pct[1], 200.0 / 3.0, 1e-9);
  EXPECT_NEAR(r.precision_pct[2], 100.0, 1e-9);
  for (double recall : r.recall_pct) EXPECT_NEAR(recall, 100.0, 1e-9);
  EXPECT_NEAR(r.f_score_pct[0], 50.0, 1e-9);
  EXPECT_NEAR(r.f_score_pct[1], 80.0, 1e-9);
  EXPECT_NEAR(r.f_score_pct[2], 100.0, 1e-9);
}

TEST(ChamferTest, FScoreIsZeroWhenNothingIsWithinTheThreshold) {
  // 5 mm apart: at 1 mm neither set has a point near the other (the benchmark's rule: F = 0).
  const ChamferResult r = Chamfer({{0.005, 0.0, 0.0}}, {{0.0, 0.0, 0.0}}, {1.0});
  ASSERT_EQ(r.f_score_pct.size(), 1u);
  EXPECT_EQ(r.precision_pct[0], 0.0);
  EXPECT_EQ(r.recall_pct[0], 0.0);
  EXPECT_EQ(r.f_score_pct[0], 0.0);
  EXPECT_TRUE(Chamfer({{0.005, 0.0, 0.0}}, {{0.0, 0.0, 0.0}}).f_score_pct.empty())
      << "no thresholds, no scores";
}

TEST(ChamferTest, ShiftedGridIsTheShiftInBothDirections) {
  // A shift of (1, 2, 2) mm (length 3 mm) is below half the 10 mm spacing, so every point's
  // nearest neighbour is its own shifted copy: 3 mm both ways. Non-squared: 3, not 9.
  const ChamferResult r =
      Chamfer(Grid(Eigen::Vector3d(0.001, 0.002, 0.002)), Grid(Eigen::Vector3d::Zero()));
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.reconstruction_to_truth_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.truth_to_reconstruction_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.mean_mm, 3.0, 1e-9);
}

TEST(ChamferTest, PartialReconstructionIsAccurateButIncomplete) {
  // Reconstruction = one corner of the 3 x 3 x 3 grid. Accuracy 0; completeness = mean distance
  // of the 27 grid points to the corner = (10 mm / 27) * sum over i,j,k in {0,1,2} of
  // sqrt(i^2 + j^2 + k^2).
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) sum += std::sqrt(i * i + j * j + k * k);
    }
  }
  const double expected_mm = 10.0 * sum / 27.0;  // ~ 17.72 mm
  const ChamferResult r = Chamfer({Eigen::Vector3d::Zero()}, Grid(Eigen::Vector3d::Zero()));
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.reconstruction_to_truth_mm, 0.0, 1e-12);
  EXPECT_NEAR(r.truth_to_reconstruction_mm, expected_mm, 1e-9);
  EXPECT_NEAR(r.mean_mm, 0.5 * expected_mm, 1e-9);
}

TEST(ChamferTest, InputInMetresOutputInMillimetres) {
  const ChamferResult r = Chamfer({{0.0, 0.0, 1.0}}, {{0.0, 0.0, 0.0}});
  ASSERT_TRUE(r.valid);
  EXPECT_DOUBLE_EQ(r.reconstruction_to_truth_mm, 1000.0) << "1 m apart must read 1000 mm";
  EXPECT_DOUBLE_EQ(r.truth_to_reconstruction_mm, 1000.0);
}

TEST(ChamferTest, KdTreeEqualsBruteForceOnRandomClouds) {
  Rng rng(20230517);
  Points reconstruction(400);
  Points truth(600);
  for (Eigen::Vector3d& p : reconstruction) {
    p = {rng.Uniform(-0.04, 0.04), rng.Uniform(-0.04, 0.04), rng.Uniform(0.0, 0.08)};
  }
  for (Eigen::Vector3d& p : truth) {
    p = {rng.Normal(0.0, 0.03), rng.Normal(0.0, 0.03), rng.Normal(0.04, 0.03)};
  }
  const ChamferResult r = Chamfer(reconstruction, truth);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.reconstruction_to_truth_mm, 1000.0 * BruteForceMeanNearestM(reconstruction, truth),
              1e-9)
      << "the kd-tree search must be exact";
  EXPECT_NEAR(r.truth_to_reconstruction_mm, 1000.0 * BruteForceMeanNearestM(truth, reconstruction),
              1e-9);
}

TEST(ChamferTest, EmptySetIsNotValidAndNotNan) {
  const Points one = {Eigen::Vector3d::Zero()};
  const std::vector<std::pair<Points, Points>> cases = {{{}, one}, {one, {}}, {{}, {}}};
  for (const auto& [reconstruction, truth] : cases) {
    const ChamferResult r = Chamfer(reconstruction, truth);
    EXPECT_FALSE(r.valid) << "Chamfer with an empty set is not available";
    EXPECT_EQ(r.reconstruction_to_truth_mm, 0.0) << "reported as 0, never NaN";
    EXPECT_EQ(r.truth_to_reconstruction_mm, 0.0);
    EXPECT_EQ(r.mean_mm, 0.0);
    EXPECT_EQ(r.n_reconstruction, reconstruction.size());
    EXPECT_EQ(r.n_truth, truth.size());
  }
}

TEST(ChamferTest, NonFinitePointsAreDroppedAndCounted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const ChamferResult r = Chamfer({{0.002, 0.0, 0.0}, {nan, 0.0, 0.0}, {0.0, inf, 0.0}},
                                  {Eigen::Vector3d::Zero(), {0.0, 0.0, nan}});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.n_reconstruction, 1u);
  EXPECT_EQ(r.n_truth, 1u);
  EXPECT_EQ(r.n_nonfinite_dropped, 3u);
  EXPECT_NEAR(r.reconstruction_to_truth_mm, 2.0, 1e-12);
  EXPECT_NEAR(r.truth_to_reconstruction_mm, 2.0, 1e-12);
}

TEST(ChamferTest, OnlyNonFinitePointsIsNotValid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ChamferResult r = Chamfer({{nan, nan, nan}}, {Eigen::Vector3d::Zero()});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.mean_mm, 0.0);
  EXPECT_EQ(r.n_reconstruction, 0u);
  EXPECT_EQ(r.n_nonfinite_dropped, 1u);
}

}  // namespace
}  // namespace nbv::metrics
