#include "core/metrics/matching.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace nbv::metrics {
namespace {

using Points = std::vector<Eigen::Vector3d>;

Eigen::Vector3d X(double x) { return {x, 0.0, 0.0}; }

TEST(GreedyMatchTest, TakesTheGlobalClosestPairFirst) {
  // d0 = 0, d1 = 0.05, t0 = 0.04, t1 = -0.05 (on the x axis). Distances: d0-t0 0.04, d0-t1 0.05,
  // d1-t0 0.01, d1-t1 0.10. Greedy global takes d1-t0 (0.01) first, then d0-t1 (0.05); matching
  // detections in index order would have taken d0-t0 and left d1 without a truth within 10 cm.
  const std::vector<Match> matches = GreedyMatch({X(0.0), X(0.05)}, {X(0.04), X(-0.05)});
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0].detected, 1);
  EXPECT_EQ(matches[0].truth, 0);
  EXPECT_NEAR(matches[0].distance_m, 0.01, 1e-12);
  EXPECT_EQ(matches[1].detected, 0) << "d0 must get the truth that d1 did not take";
  EXPECT_EQ(matches[1].truth, 1);
  EXPECT_NEAR(matches[1].distance_m, 0.05, 1e-12);
}

TEST(GreedyMatchTest, PairBeyondTenCentimetresIsNotMatched) {
  EXPECT_TRUE(GreedyMatch({X(0.0)}, {X(0.1001)}).empty()) << "10.01 cm is beyond the 10 cm limit";
  EXPECT_TRUE(GreedyMatch({Eigen::Vector3d(0.06, 0.06, 0.06)}, {Eigen::Vector3d::Zero()}).empty())
      << "|(6, 6, 6) cm| = 10.4 cm";
  EXPECT_EQ(GreedyMatch({X(0.0)}, {X(0.0999)}).size(), 1u) << "9.99 cm is within the limit";
}

TEST(GreedyMatchTest, LimitIsStrict) {
  // 0.25 is exact in binary, so the distance equals the limit exactly.
  EXPECT_TRUE(GreedyMatch({X(0.0)}, {X(0.25)}, 0.25).empty());
  EXPECT_EQ(GreedyMatch({X(0.0)}, {X(0.25)}, 0.5).size(), 1u);
}

TEST(GreedyMatchTest, CustomLimitAsInRvpEvaluator) {
  EXPECT_TRUE(GreedyMatch({X(0.0)}, {X(0.15)}).empty());
  ASSERT_EQ(GreedyMatch({X(0.0)}, {X(0.15)}, 0.20).size(), 1u) << "RVP's evaluator uses 0.2 m";
}

TEST(GreedyMatchTest, MoreDetectionsThanTruthsMatchesEachTruthOnce) {
  const std::vector<Match> matches = GreedyMatch({X(0.03), X(0.01), X(-0.02)}, {X(0.0)});
  ASSERT_EQ(matches.size(), 1u) << "one truth can be matched only once";
  EXPECT_EQ(matches[0].detected, 1) << "the closest detection (1 cm) wins";
  EXPECT_EQ(matches[0].truth, 0);
}

TEST(GreedyMatchTest, MoreTruthsThanDetectionsMatchesEachDetectionOnce) {
  const std::vector<Match> matches = GreedyMatch({X(0.0)}, {X(0.05), X(-0.02), X(0.08)});
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].detected, 0);
  EXPECT_EQ(matches[0].truth, 1);
}

TEST(GreedyMatchTest, EqualDistancesAreBrokenByLowerIndex) {
  // Both detections are exactly 0.25 m from the truth: detection 0 wins, whatever the order.
  const std::vector<Match> a = GreedyMatch({X(-0.25), X(0.25)}, {X(0.0)}, 0.5);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].detected, 0);
  // One detection exactly 0.25 m from two truths: truth 0 wins.
  const std::vector<Match> b = GreedyMatch({X(0.0)}, {X(0.25), X(-0.25)}, 0.5);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].truth, 0);
}

TEST(GreedyMatchTest, MatchesAreReturnedInOrderOfDistance) {
  const std::vector<Match> matches =
      GreedyMatch({X(0.0), X(1.0), X(2.0)}, {X(2.03), X(0.01), X(1.02)});
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].detected, 0);
  EXPECT_EQ(matches[0].truth, 1);
  EXPECT_EQ(matches[1].detected, 1);
  EXPECT_EQ(matches[1].truth, 2);
  EXPECT_EQ(matches[2].detected, 2);
  EXPECT_EQ(matches[2].truth, 0);
}

TEST(GreedyMatchTest, EmptyInputsGiveNoMatches) {
  EXPECT_TRUE(GreedyMatch({}, {}).empty());
  EXPECT_TRUE(GreedyMatch({X(0.0)}, {}).empty());
  EXPECT_TRUE(GreedyMatch({}, {X(0.0)}).empty());
}

TEST(GreedyMatchTest, NonFiniteCentreIsNeverMatched) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Match> matches =
      GreedyMatch({Eigen::Vector3d(nan, 0.0, 0.0), Eigen::Vector3d(inf, 0.0, 0.0), X(0.02)},
                  {X(0.0), Eigen::Vector3d(0.0, nan, 0.0)});
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].detected, 2);
  EXPECT_EQ(matches[0].truth, 0);
}

TEST(GreedyMatchDeathTest, NegativeLimitIsAProgrammerError) {
  EXPECT_DEATH(GreedyMatch({X(0.0)}, {X(0.0)}, -0.1), "max_distance_m");
}

TEST(VolumeAccuracyTest, ExactVolumeGivesOne) {
  EXPECT_DOUBLE_EQ(VolumeAccuracy(2.5e-4, 2.5e-4), 1.0);
}

TEST(VolumeAccuracyTest, OverAndUnderEstimatesLoseEqually) {
  EXPECT_DOUBLE_EQ(VolumeAccuracy(1.25, 1.0), 0.75) << "25 % too large";
  EXPECT_DOUBLE_EQ(VolumeAccuracy(0.75, 1.0), 0.75) << "25 % too small";
  EXPECT_DOUBLE_EQ(VolumeAccuracy(0.0, 1.0), 0.0) << "nothing detected";
  EXPECT_DOUBLE_EQ(VolumeAccuracy(2.0, 1.0), 0.0) << "doubled volume";
}

TEST(VolumeAccuracyTest, MoreThanTwiceTheTruthIsNegative) {
  EXPECT_DOUBLE_EQ(VolumeAccuracy(3.0, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(VolumeAccuracy(6.0e-4, 2.0e-4), -1.0);
}

TEST(VolumeAccuracyDeathTest, NonPositiveTruthIsAProgrammerError) {
  EXPECT_DEATH(VolumeAccuracy(1.0, 0.0), "v_truth");
  EXPECT_DEATH(VolumeAccuracy(1.0, std::numeric_limits<double>::quiet_NaN()), "v_truth");
  EXPECT_DEATH(VolumeAccuracy(std::numeric_limits<double>::quiet_NaN(), 1.0), "v_detected");
}

}  // namespace
}  // namespace nbv::metrics
