#include "core/planning/viewpoint.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/rng.h"

namespace nbv::planning {
namespace {

constexpr double kTight = 1e-12;

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.normalized();
}

Eigen::Matrix3d RandomRotation(Rng& rng) {
  return Eigen::Quaterniond(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal())
      .normalized()
      .toRotationMatrix();
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The angle of the rotation taking orientation a to orientation b.
double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(b * a.transpose()).angle();
}

void ExpectProperRotation(const Eigen::Matrix3d& R) {
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), kTight)
      << "not orthonormal:\n"
      << R;
  EXPECT_NEAR(R.determinant(), 1.0, kTight) << "not a proper rotation:\n" << R;
}

TEST(OrientedPoseTest, OpticalZEqualsTheNormalisedDirection) {
  Rng rng(1);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Matrix3d R_current = RandomRotation(rng);
    const Eigen::Vector3d direction = rng.Uniform(0.01, 10.0) * RandomUnit(rng);
    const Pose T = OrientedPose(Eigen::Vector3d::Zero(), direction, R_current);
    EXPECT_LT((T.linear().col(2) - direction.normalized()).norm(), kTight)
        << "trial " << trial << ": z = " << T.linear().col(2).transpose()
        << ", direction = " << direction.normalized().transpose();
  }
}

TEST(OrientedPoseTest, ResultIsAProperRotationAtTheOrigin) {
  Rng rng(2);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d origin(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
    const Pose T = OrientedPose(origin, RandomUnit(rng), RandomRotation(rng));
    SCOPED_TRACE(trial);
    ExpectProperRotation(T.linear());
    EXPECT_EQ(T.translation(), origin);
  }
}

// The minimal rotation turns by exactly the angle between the old and the new optical axes,
// about an axis perpendicular to both: nothing is spent on roll.
TEST(OrientedPoseTest, RotatesByTheAngleBetweenTheAxesOnly) {
  Rng rng(3);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Matrix3d R_current = RandomRotation(rng);
    const Eigen::Vector3d direction = RandomUnit(rng);
    const double expected = AngleBetween(R_current.col(2), direction);
    if (expected > M_PI - 1e-3) continue;  // the opposite case has its own test
    const Eigen::Matrix3d R = OrientedPose(Eigen::Vector3d::Zero(), direction, R_current).linear();
    EXPECT_NEAR(RotationAngle(R_current, R), expected, 1e-9) << "trial " << trial;
    const Eigen::AngleAxisd delta(R * R_current.transpose());
    if (expected > 1e-6) {
      EXPECT_NEAR(delta.axis().dot(R_current.col(2)), 0.0, 1e-9) << "trial " << trial;
      EXPECT_NEAR(delta.axis().dot(direction), 0.0, 1e-9) << "trial " << trial;
    }
  }
}

// Roll continuity: a small change of direction gives a small rotation, so x stays near the
// current x (|x_new - x| <= angle, the chord of a rotation by that angle).
TEST(OrientedPoseTest, SmallDirectionChangeKeepsTheCameraX) {
  Rng rng(4);
  const double kAngle = 0.01;
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Matrix3d R_current = RandomRotation(rng);
    // A direction kAngle away from the current z, towards a random side.
    const Eigen::Vector3d side = R_current.col(2).cross(RandomUnit(rng)).normalized();
    const Eigen::Vector3d direction =
        Eigen::AngleAxisd(kAngle, side).toRotationMatrix() * R_current.col(2);
    const Eigen::Matrix3d R = OrientedPose(Eigen::Vector3d::Zero(), direction, R_current).linear();
    EXPECT_NEAR(RotationAngle(R_current, R), kAngle, 1e-9) << "trial " << trial;
    EXPECT_LE((R.col(0) - R_current.col(0)).norm(), kAngle + 1e-12) << "trial " << trial;
  }
}

TEST(OrientedPoseTest, SameDirectionKeepsTheOrientation) {
  Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d R_current = RandomRotation(rng);
    const Eigen::Matrix3d R =
        OrientedPose(Eigen::Vector3d::Zero(), 3.0 * R_current.col(2), R_current).linear();
    EXPECT_LT((R - R_current).norm(), kTight) << "trial " << trial;
  }
}

// Opposite direction: pi about the current optical x, so x stays and y, z flip.
TEST(OrientedPoseTest, OppositeDirectionTurnsByPiAboutTheCurrentX) {
  Rng rng(6);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d R_current = RandomRotation(rng);
    const Eigen::Matrix3d R =
        OrientedPose(Eigen::Vector3d::Zero(), -R_current.col(2), R_current).linear();
    EXPECT_LT((R.col(0) - R_current.col(0)).norm(), kTight) << "trial " << trial;
    EXPECT_LT((R.col(1) + R_current.col(1)).norm(), kTight) << "trial " << trial;
    EXPECT_LT((R.col(2) + R_current.col(2)).norm(), kTight) << "trial " << trial;
  }
}

// Just off the opposite direction (where the minimal rotation's axis is ill-conditioned) the
// result is still exact in z and a proper rotation by ~pi.
TEST(OrientedPoseTest, NearlyOppositeDirectionsStayExact) {
  Rng rng(7);
  for (const double offset : {1e-3, 1e-5, 1e-7, 1e-9, 1e-11, 1e-14}) {
    const Eigen::Matrix3d R_current = RandomRotation(rng);
    const Eigen::Vector3d side = R_current.col(2).cross(RandomUnit(rng)).normalized();
    const Eigen::Vector3d direction =
        Eigen::AngleAxisd(M_PI - offset, side).toRotationMatrix() * R_current.col(2);
    const Eigen::Matrix3d R = OrientedPose(Eigen::Vector3d::Zero(), direction, R_current).linear();
    SCOPED_TRACE(offset);
    EXPECT_LT((R.col(2) - direction.normalized()).norm(), kTight);
    ExpectProperRotation(R);
    // The minimal rotation turns by pi - offset; the pi-about-x branch by up to pi.
    EXPECT_GE(RotationAngle(R_current, R), M_PI - offset - 1e-9);
  }
}

// A current orientation with rounding (e.g. after many compositions) still gives an exact frame.
TEST(OrientedPoseTest, SlightlyNonOrthonormalCurrentOrientationGivesAProperRotation) {
  Rng rng(8);
  Eigen::Matrix3d R_current = RandomRotation(rng);
  R_current(0, 1) += 1e-9;
  const Eigen::Vector3d direction = RandomUnit(rng);
  const Eigen::Matrix3d R = OrientedPose(Eigen::Vector3d::Zero(), direction, R_current).linear();
  EXPECT_LT((R.col(2) - direction).norm(), kTight);
  ExpectProperRotation(R);
}

TEST(OrientedPoseDeathTest, ZeroOrNonFiniteDirectionIsABug) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_DEATH(OrientedPose(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), I),
               "finite and non-zero");
  EXPECT_DEATH(OrientedPose(Eigen::Vector3d::Zero(), Eigen::Vector3d(NAN, 0, 1), I),
               "finite and non-zero");
}

TEST(ExecutedViewTest, TakesOriginAndOpticalZFromThePoseAndAimsOneMetreAhead) {
  Pose T_W_C = Pose::Identity();
  T_W_C.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T_W_C.translation() = Eigen::Vector3d(0.3, -0.2, 1.1);
  const Viewpoint v = ExecutedView(T_W_C);
  EXPECT_EQ(v.origin_W, T_W_C.translation());
  EXPECT_EQ(v.direction_W, Eigen::Vector3d(T_W_C.linear().col(2)));
  EXPECT_NEAR((v.target_W - v.origin_W).norm(), 1.0, 1e-12);
  EXPECT_TRUE(v.T_W_C.isApprox(T_W_C, 0.0)) << "the pose itself, unchanged";
  EXPECT_EQ(v.shape_index, -1);
}

}  // namespace
}  // namespace nbv::planning
