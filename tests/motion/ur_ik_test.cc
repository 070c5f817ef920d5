#include "core/motion/ur_ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/common/rng.h"
#include "core/motion/ur_kinematics.h"

namespace nbv::motion {
namespace {

constexpr double kPoseTolerance = 1e-9;  // m and rad

double RotationErrorRad(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

std::string ToString(const UrJoints& q) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << q[0] << ", " << q[1] << ", " << q[2] << ", " << q[3] << ", " << q[4] << ", " << q[5]
     << ")";
  return os.str();
}

// Largest per-joint difference modulo 2 pi.
double AngularDistance(const UrJoints& a, const UrJoints& b) {
  double worst = 0.0;
  for (size_t j = 0; j < 6; ++j) worst = std::max(worst, std::abs(WrapToPi(a[j] - b[j])));
  return worst;
}

bool Contains(const UrIkSolutions& solutions, const UrJoints& q, double tolerance) {
  for (const UrJoints& s : solutions) {
    if (AngularDistance(s, q) < tolerance) return true;
  }
  return false;
}

class UrIkTest : public ::testing::Test {
 protected:
  // Every solution must reproduce T06; returns a description of the first that does not.
  ::testing::AssertionResult AllReproduce(const UrIkSolutions& solutions, const Pose& T06) const {
    for (const UrJoints& q : solutions) {
      const Pose T = UrForwardKinematics(dh_, q);
      const double position_error = (T.translation() - T06.translation()).norm();
      const double rotation_error = RotationErrorRad(T, T06);
      if (position_error > kPoseTolerance || rotation_error > kPoseTolerance) {
        return ::testing::AssertionFailure()
               << "solution " << ToString(q) << " is off by " << position_error << " m and "
               << rotation_error << " rad";
      }
    }
    return ::testing::AssertionSuccess();
  }

  const DhParameters dh_ = DhParameters::Ur5e();
  const UrJointLimits limits_ = UrJointLimits::Ur5e();
};

TEST(WrapToPiTest, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapToPi(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapToPi(-M_PI), M_PI) << "-pi is outside (-pi, pi]";
  EXPECT_NEAR(WrapToPi(3 * M_PI), M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(WrapToPi(0.5), 0.5);
  EXPECT_DOUBLE_EQ(WrapToPi(-0.5), -0.5);
  EXPECT_NEAR(WrapToPi(0.5 + 4 * M_PI), 0.5, 1e-12);
  EXPECT_NEAR(WrapToPi(-0.5 - 6 * M_PI), -0.5, 1e-12);
}

TEST_F(UrIkTest, RandomRoundTripsReproduceThePoseAndContainTheOriginal) {
  Rng rng(2024);
  int total_solutions = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    UrJoints q;
    for (size_t j = 0; j < 6; ++j) q[j] = rng.Uniform(limits_.lower[j], limits_.upper[j]);
    const Pose T06 = UrForwardKinematics(dh_, q);
    const UrIkSolutions solutions = SolveUrIk(dh_, T06, q[5]);
    ASSERT_FALSE(solutions.empty()) << "trial " << trial << " q " << ToString(q);
    ASSERT_TRUE(AllReproduce(solutions, T06)) << "trial " << trial << " q " << ToString(q);
    ASSERT_TRUE(Contains(solutions, q, 1e-7))
        << "trial " << trial << ": the original joints " << ToString(q) << " are not among the "
        << solutions.size() << " solutions (modulo 2 pi)";
    for (const UrJoints& s : solutions) {
      for (double angle : s) {
        ASSERT_GT(angle, -M_PI) << "trial " << trial << " solution " << ToString(s);
        ASSERT_LE(angle, M_PI) << "trial " << trial << " solution " << ToString(s);
      }
    }
    total_solutions += solutions.size();
  }
  // Generic poses have up to 8 solutions; random poses were measured at 7.2 on average.
  EXPECT_GT(total_solutions / 10000.0, 6.0);
}

TEST_F(UrIkTest, GenericPoseHasEightDistinctSolutions) {
  const UrJoints q = {0.4, -1.1, 0.9, -0.7, 1.2, 0.3};
  const Pose T06 = UrForwardKinematics(dh_, q);
  const UrIkSolutions solutions = SolveUrIk(dh_, T06);
  ASSERT_EQ(solutions.size(), 8);
  EXPECT_TRUE(AllReproduce(solutions, T06));
  for (int i = 0; i < solutions.size(); ++i) {
    for (int k = i + 1; k < solutions.size(); ++k) {
      EXPECT_GT(AngularDistance(solutions[i], solutions[k]), 1e-3)
          << "solutions " << i << " and " << k << " coincide: " << ToString(solutions[i]);
    }
  }
}

// q5 = 0: joints 2, 3, 4 and 6 are parallel and the arm has a self-motion; q6 takes the hint
// on the singular shoulder branch (the other shoulder branch is not singular).
TEST_F(UrIkTest, WristSingularityAtZeroTakesTheQ6Hint) {
  const UrJoints q = {0.3, -1.2, 1.1, -0.5, 0.0, 0.7};
  const Pose T06 = UrForwardKinematics(dh_, q);
  const double hint = 0.2;
  const UrIkSolutions solutions = SolveUrIk(dh_, T06, hint);
  ASSERT_FALSE(solutions.empty());
  EXPECT_TRUE(AllReproduce(solutions, T06));
  int singular = 0;
  for (const UrJoints& s : solutions) {
    if (std::abs(s[4]) > 1e-9) continue;
    ++singular;
    EXPECT_NEAR(s[5], hint, 1e-12) << ToString(s);
  }
  EXPECT_EQ(singular, 2) << "one per elbow branch: the two wrist branches must merge";
}

TEST_F(UrIkTest, WristSingularityWithTheCurrentQ6AsHintContainsTheOriginal) {
  const UrJoints q = {0.3, -1.2, 1.1, -0.5, 0.0, 0.7};
  const Pose T06 = UrForwardKinematics(dh_, q);
  const UrIkSolutions solutions = SolveUrIk(dh_, T06, q[5]);
  EXPECT_TRUE(AllReproduce(solutions, T06));
  EXPECT_TRUE(Contains(solutions, q, 1e-9)) << "original " << ToString(q);
}

TEST_F(UrIkTest, WristSingularityAtPiIsSolved) {
  const UrJoints q = {-2.0, -0.6, -1.4, 0.9, M_PI, -1.0};
  const Pose T06 = UrForwardKinematics(dh_, q);
  EXPECT_TRUE(AllReproduce(SolveUrIk(dh_, T06, 0.5), T06)) << "hint 0.5";
  const UrIkSolutions solutions = SolveUrIk(dh_, T06, q[5]);
  EXPECT_TRUE(AllReproduce(solutions, T06));
  EXPECT_TRUE(Contains(solutions, q, 1e-9)) << "original " << ToString(q);
}

TEST_F(UrIkTest, StretchedElbowGivesOneElbowBranch) {
  const UrJoints q = {1.0, -0.8, 0.0, 0.4, -1.3, 2.0};
  const Pose T06 = UrForwardKinematics(dh_, q);
  const UrIkSolutions solutions = SolveUrIk(dh_, T06);
  ASSERT_FALSE(solutions.empty());
  EXPECT_TRUE(AllReproduce(solutions, T06));
  EXPECT_TRUE(Contains(solutions, q, 1e-9)) << "original " << ToString(q);
  for (int i = 0; i < solutions.size(); ++i) {
    for (int k = i + 1; k < solutions.size(); ++k) {
      EXPECT_GT(AngularDistance(solutions[i], solutions[k]), 1e-6)
          << "elbow branches were not merged: " << ToString(solutions[i]);
    }
  }
}

TEST_F(UrIkTest, FoldedElbowIsSolved) {
  const UrJoints q = {-0.5, 0.7, M_PI, -0.4, 0.8, 0.1};
  const Pose T06 = UrForwardKinematics(dh_, q);
  const UrIkSolutions solutions = SolveUrIk(dh_, T06);
  EXPECT_TRUE(AllReproduce(solutions, T06));
  EXPECT_TRUE(Contains(solutions, q, 1e-9)) << "original " << ToString(q);
}

// The wrist centre p05 lies in the plane spanned by the shoulder axis z0 and z1 (r = d4): the
// boundary where the two shoulder branches meet. Chosen by solving
// a2 c2 + a3 c23 + d5 sin(q2 + q3 + q4) = 0 for q4.
TEST_F(UrIkTest, WristCentreOverTheShoulderMergesTheShoulderBranches) {
  const double q2 = -1.4, q3 = -0.3;
  const double s234 = -(dh_.a[1] * std::cos(q2) + dh_.a[2] * std::cos(q2 + q3)) / dh_.d[4];
  ASSERT_LE(std::abs(s234), 1.0);
  const UrJoints q = {0.6, q2, q3, std::asin(s234) - q2 - q3, 0.9, -0.4};
  const Pose T06 = UrForwardKinematics(dh_, q);
  const Eigen::Vector3d p05 = T06.translation() - dh_.d[5] * T06.linear().col(2);
  ASSERT_NEAR(std::hypot(p05.x(), p05.y()), dh_.d[3], 1e-12) << "test set-up";
  const UrIkSolutions solutions = SolveUrIk(dh_, T06);
  ASSERT_FALSE(solutions.empty());
  EXPECT_TRUE(AllReproduce(solutions, T06));
  EXPECT_TRUE(Contains(solutions, q, 1e-7)) << "original " << ToString(q);
  EXPECT_LE(solutions.size(), 4) << "the two shoulder branches must merge";
}

// A wrist centre on the shoulder axis itself (r = 0 < d4) is inside the unreachable cylinder.
TEST_F(UrIkTest, WristCentreOnTheShoulderAxisHasNoSolution) {
  Pose T06 = Pose::Identity();
  T06.translation() = Eigen::Vector3d(0.0, 0.0, 0.4 + dh_.d[5]);
  EXPECT_TRUE(SolveUrIk(dh_, T06).empty());
}

TEST_F(UrIkTest, PoseTwoMetresAwayHasNoSolution) {
  Pose T06 = UrForwardKinematics(dh_, {0.1, -0.5, 0.5, 0.2, 0.3, 0.4});
  T06.translation() += Eigen::Vector3d(2.0, 0.0, 0.0);
  EXPECT_TRUE(SolveUrIk(dh_, T06).empty());
}

TEST_F(UrIkTest, NonFinitePoseHasNoSolution) {
  Pose T06 = Pose::Identity();
  T06.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(SolveUrIk(dh_, T06).empty());
}

TEST_F(UrIkTest, SelectionPicksTheNearestAlias) {
  UrIkSolutions solutions;
  solutions.Add({-3.0, 0.0, 0.0, 0.0, 0.0, 0.0});  // alias -3 + 2 pi = 3.28 is 0.28 from 3.0
  solutions.Add({2.5, 0.0, 0.0, 0.0, 0.0, 0.0});   // 0.5 from 3.0 without any alias
  const UrJoints current = {3.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const std::optional<UrJoints> selected = SelectNearestUrSolution(solutions, limits_, current);
  ASSERT_TRUE(selected.has_value());
  EXPECT_NEAR((*selected)[0], -3.0 + 2 * M_PI, 1e-12) << ToString(*selected);
}

TEST_F(UrIkTest, SelectionKeepsTheElbowInsideItsLimit) {
  UrIkSolutions solutions;
  // Its elbow alias -3.1 + 2 pi = 3.18 would be 0.08 from the current 3.1 but exceeds pi.
  solutions.Add({0.0, 0.0, -3.1, 0.0, 0.0, 0.0});
  solutions.Add({0.0, 0.0, 2.0, 0.0, 0.0, 0.0});
  const UrJoints current = {0.0, 0.0, 3.1, 0.0, 0.0, 0.0};
  std::array<UrRankedSolution, UrIkSolutions::kMaxSolutions> ranked;
  ASSERT_EQ(RankUrSolutions(solutions, limits_, current, &ranked), 2);
  EXPECT_DOUBLE_EQ(ranked[0].q[2], 2.0);
  EXPECT_NEAR(ranked[0].distance_rad, 1.1, 1e-12);
  EXPECT_DOUBLE_EQ(ranked[1].q[2], -3.1) << "the elbow has no alias inside +-pi";
  EXPECT_NEAR(ranked[1].distance_rad, 6.2, 1e-12);
}

TEST_F(UrIkTest, SelectionUsesAliasesUpToTwoPiOnTheOtherJoints) {
  UrIkSolutions solutions;
  solutions.Add({-0.5, 0.5, 0.0, 3.0, -3.0, 0.1});
  const UrJoints current = {6.0, -6.0, 0.0, -3.0, 3.0, 0.1};
  const std::optional<UrJoints> selected = SelectNearestUrSolution(solutions, limits_, current);
  ASSERT_TRUE(selected.has_value());
  const UrJoints expected = {-0.5 + 2 * M_PI, 0.5 - 2 * M_PI,  0.0,
                             3.0 - 2 * M_PI,  -3.0 + 2 * M_PI, 0.1};
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR((*selected)[j], expected[j], 1e-12) << "joint " << j;
}

TEST_F(UrIkTest, SelectionDropsSolutionsOutsideTheLimits) {
  UrJointLimits limits = limits_;
  limits.lower[0] = 0.0;
  limits.upper[0] = 0.1;
  UrIkSolutions solutions;
  solutions.Add({1.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_FALSE(SelectNearestUrSolution(solutions, limits, {0, 0, 0, 0, 0, 0}).has_value());
  EXPECT_FALSE(SelectNearestUrSolution(UrIkSolutions(), limits_, {0, 0, 0, 0, 0, 0}).has_value());
}

TEST_F(UrIkTest, SelectionTieGoesToTheFirstSolution) {
  UrIkSolutions solutions;
  solutions.Add({0.0, 0.0, 0.0, 0.0, 0.0, 0.5});
  solutions.Add({0.0, 0.0, 0.0, 0.0, 0.0, -0.5});
  for (int repeat = 0; repeat < 3; ++repeat) {
    const std::optional<UrJoints> selected =
        SelectNearestUrSolution(solutions, limits_, {0, 0, 0, 0, 0, 0});
    ASSERT_TRUE(selected.has_value());
    EXPECT_DOUBLE_EQ((*selected)[5], 0.5);
  }
}

TEST_F(UrIkTest, SelectionOfRealSolutionsReturnsTheCurrentJointsWhenTheyReachThePose) {
  const UrJoints current = {5.5, -4.0, -2.5, 4.5, -5.0, 6.0};  // aliases outside (-pi, pi]
  const Pose T06 = UrForwardKinematics(dh_, current);
  const std::optional<UrJoints> selected =
      SelectNearestUrSolution(SolveUrIk(dh_, T06, current[5]), limits_, current);
  ASSERT_TRUE(selected.has_value());
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR((*selected)[j], current[j], 1e-9) << "joint " << j;
}

}  // namespace
}  // namespace nbv::motion
