#include "core/motion/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/motion/robot_model.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

Eigen::VectorXd V(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

MotionLimits Limits(const Eigen::VectorXd& velocity, const Eigen::VectorXd& acceleration) {
  return MotionLimits{velocity, acceleration};
}

// Samples the trajectory every dt and checks the limits, continuity and consistency of
// Velocity with Position: |v_j| <= v_max_j, |dv_j/dt| <= a_max_j (difference quotients, which
// are bounded by the largest slope even across the kinks), |dq_j| <= v_max_j dt.
void ExpectWithinLimits(const Trajectory& trajectory, const MotionLimits& limits, double dt) {
  const double tolerance = 1e-9;
  Eigen::VectorXd q_prev = trajectory.Position(0.0);
  Eigen::VectorXd v_prev = trajectory.Velocity(0.0);
  const int steps = static_cast<int>(std::ceil(trajectory.duration_s() / dt));
  for (int k = 1; k <= steps; ++k) {
    const double t = std::min(k * dt, trajectory.duration_s());
    const double h = t - (k - 1) * dt;
    const Eigen::VectorXd q = trajectory.Position(t);
    const Eigen::VectorXd v = trajectory.Velocity(t);
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      ASSERT_LE(std::abs(v[j]), limits.velocity[j] * (1 + tolerance))
          << "joint " << j << " too fast at t = " << t;
      ASSERT_LE(std::abs(v[j] - v_prev[j]), limits.acceleration[j] * h * (1 + 1e-6) + 1e-12)
          << "joint " << j << " accelerates too hard at t = " << t;
      ASSERT_LE(std::abs(q[j] - q_prev[j]), limits.velocity[j] * h * (1 + 1e-6) + 1e-12)
          << "joint " << j << " jumps at t = " << t;
      // Mean velocity over the step lies between the velocities at its ends (piecewise-linear
      // velocity, at most one kink per step when dt is small): a loose consistency check.
      const double mean = (q[j] - q_prev[j]) / h;
      ASSERT_NEAR(mean, 0.5 * (v[j] + v_prev[j]), limits.acceleration[j] * h + 1e-9)
          << "joint " << j << " Velocity disagrees with Position at t = " << t;
    }
    q_prev = q;
    v_prev = v;
  }
}

TEST(TrajectoryTest, LongSingleJointMoveIsTrapezoidWithDurationDOverVPlusVOverA) {
  // d = 2, v = 1, a = 2: ramps cover v²/a = 0.5 < d, so T = d/v + v/a = 2.5.
  const MotionLimits limits = Limits(V({1.0}), V({2.0}));
  const Trajectory trajectory = Trajectory::FromPath({V({0.5}), V({2.5})}, limits);
  EXPECT_NEAR(trajectory.duration_s(), 2.5, 1e-12);
  // Cruising at v between the ramps (ramp time v/a = 0.5); accelerating at a before.
  EXPECT_NEAR(trajectory.Velocity(1.25)[0], 1.0, 1e-12);
  EXPECT_NEAR(trajectory.Velocity(0.25)[0], 0.5, 1e-12);
  EXPECT_NEAR(trajectory.Position(0.25)[0], 0.5 + 0.5 * 2.0 * 0.25 * 0.25, 1e-12);
  EXPECT_NEAR(trajectory.Position(1.25)[0], 1.5, 1e-12) << "midpoint by symmetry";
  EXPECT_NEAR(trajectory.Velocity(2.25)[0], 0.5, 1e-12);
}

TEST(TrajectoryTest, ShortSingleJointMoveIsTriangleWithDurationTwoSqrtDOverA) {
  // d = 0.2, v = 1, a = 2: v²/a = 0.5 > d, the peak sqrt(a d) = 0.632 stays below v.
  const MotionLimits limits = Limits(V({1.0}), V({2.0}));
  const Trajectory trajectory = Trajectory::FromPath({V({0.0}), V({-0.2})}, limits);
  EXPECT_NEAR(trajectory.duration_s(), 2.0 * std::sqrt(0.2 / 2.0), 1e-12);
  const double half = 0.5 * trajectory.duration_s();
  EXPECT_NEAR(trajectory.Velocity(half)[0], -std::sqrt(2.0 * 0.2), 1e-9) << "peak at the middle";
  EXPECT_NEAR(trajectory.Position(half)[0], -0.1, 1e-12);
}

TEST(TrajectoryTest, MultiJointMoveIsLimitedByItsSlowestJointAndSynchronised) {
  // Joint 0: 3 rad at v 1, a 1 -> alone 3/1 + 1/1 = 4 s. Joint 1: 1 m at v 0.5, a 4 -> alone
  // 2.125 s. Joint 2: 0.1 rad at v 2, a 2 -> 0.447 s. Together: joint 0 sets the pace (4 s).
  const MotionLimits limits = Limits(V({1.0, 0.5, 2.0}), V({1.0, 4.0, 2.0}));
  const Eigen::VectorXd a = V({0.0, 0.2, -1.0});
  const Eigen::VectorXd b = V({3.0, -0.8, -0.9});
  const Trajectory trajectory = Trajectory::FromPath({a, b}, limits);
  EXPECT_NEAR(trajectory.duration_s(), 4.0, 1e-12);
  // Synchronised: every joint has covered the same fraction of its way at every time.
  for (double t = 0.0; t <= 4.0; t += 0.1) {
    const Eigen::VectorXd q = trajectory.Position(t);
    const double s = (q[0] - a[0]) / (b[0] - a[0]);
    for (int j = 1; j < 3; ++j) {
      EXPECT_NEAR((q[j] - a[j]) / (b[j] - a[j]), s, 1e-12) << "joint " << j << " at t = " << t;
    }
  }
  ExpectWithinLimits(trajectory, limits, 1e-3);
}

TEST(TrajectoryTest, PathEndsExactlyAtItsWaypointsAndAtRest) {
  const MotionLimits limits = Limits(V({1.0, 3.15}), V({M_PI, 1.0}));
  const std::vector<Eigen::VectorXd> path = {V({0.1, 0.3}), V({1.7, -0.2}), V({-0.4, 0.25}),
                                             V({-0.4, 0.9})};
  const Trajectory trajectory = Trajectory::FromPath(path, limits);
  EXPECT_EQ(trajectory.Position(0.0), path.front()) << "bitwise the first waypoint";
  EXPECT_EQ(trajectory.Position(trajectory.duration_s()), path.back()) << "bitwise the last";
  EXPECT_EQ(trajectory.Position(-1.0), path.front()) << "clamped before the start";
  EXPECT_EQ(trajectory.Position(trajectory.duration_s() + 1.0), path.back()) << "clamped after";
  EXPECT_TRUE(trajectory.Velocity(0.0).isZero());
  EXPECT_TRUE(trajectory.Velocity(trajectory.duration_s()).isZero());
  EXPECT_EQ(trajectory.waypoints(), path);
}

TEST(TrajectoryTest, TurningPathStopsAtEachCornerAndTakesTheSumOfItsMoves) {
  const MotionLimits limits = Limits(V({1.0, 3.15}), V({M_PI, 1.0}));
  const std::vector<Eigen::VectorXd> path = {V({0.1, 0.3}), V({1.7, -0.2}), V({-0.4, 0.25}),
                                             V({-0.4, 0.9})};
  const Trajectory trajectory = Trajectory::FromPath(path, limits);
  ASSERT_EQ(trajectory.num_moves(), 3);
  double sum = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Trajectory move = Trajectory::FromPath({path[i - 1], path[i]}, limits);
    // The corner is passed at rest: the position there is the waypoint itself.
    EXPECT_LT((trajectory.Position(sum + move.duration_s()) - path[i]).norm(), 1e-12)
        << "waypoint " << i;
    EXPECT_LT(trajectory.Velocity(sum + move.duration_s()).norm(), 1e-9) << "waypoint " << i;
    sum += move.duration_s();
  }
  EXPECT_NEAR(trajectory.duration_s(), sum, 1e-12);
  ExpectWithinLimits(trajectory, limits, 1e-3);
}

TEST(TrajectoryTest, CollinearWaypointsArePassedWithoutStopping) {
  // 0 -> 1 -> 3 along one line (with a duplicate waypoint): one trapezoid over d = 3.
  const MotionLimits limits = Limits(V({1.0, 2.0}), V({1.0, 2.0}));
  const Trajectory trajectory =
      Trajectory::FromPath({V({0.0, 0.0}), V({1.0, 2.0}), V({1.0, 2.0}), V({3.0, 6.0})}, limits);
  EXPECT_EQ(trajectory.num_moves(), 1);
  EXPECT_NEAR(trajectory.duration_s(), 3.0 / 1.0 + 1.0 / 1.0, 1e-12);
  ExpectWithinLimits(trajectory, limits, 1e-3);
}

TEST(TrajectoryTest, ReversalIsTwoMoves) {
  const MotionLimits limits = Limits(V({1.0}), V({1.0}));
  const Trajectory trajectory = Trajectory::FromPath({V({0.0}), V({2.0}), V({0.0})}, limits);
  EXPECT_EQ(trajectory.num_moves(), 2);
  EXPECT_NEAR(trajectory.duration_s(), 2 * (2.0 + 1.0), 1e-12);
  EXPECT_NEAR(trajectory.Position(3.0)[0], 2.0, 1e-12) << "at rest at the turning point";
}

TEST(TrajectoryTest, ZeroLengthPathTakesNoTime) {
  const MotionLimits limits = Limits(V({1.0, 1.0}), V({1.0, 1.0}));
  const Eigen::VectorXd q = V({0.3, -0.2});
  const Trajectory trajectory = Trajectory::FromPath({q, q, q}, limits);
  EXPECT_FALSE(trajectory.empty());
  EXPECT_EQ(trajectory.duration_s(), 0.0);
  EXPECT_EQ(trajectory.num_moves(), 0);
  EXPECT_EQ(trajectory.Position(0.5), q);
  EXPECT_TRUE(trajectory.Velocity(0.0).isZero());
}

TEST(TrajectoryTest, OneWaypointIsAtRestThere) {
  const MotionLimits limits = Limits(V({1.0}), V({1.0}));
  const Trajectory trajectory = Trajectory::FromPath({V({1.25})}, limits);
  EXPECT_EQ(trajectory.duration_s(), 0.0);
  EXPECT_EQ(trajectory.Position(0.0)[0], 1.25);
  EXPECT_EQ(trajectory.Position(3.0)[0], 1.25);
  EXPECT_EQ(trajectory.Velocity(0.0)[0], 0.0);
  ASSERT_EQ(trajectory.waypoints().size(), 1u);
}

TEST(TrajectoryTest, DefaultIsEmpty) {
  const Trajectory trajectory;
  EXPECT_TRUE(trajectory.empty());
  EXPECT_EQ(trajectory.duration_s(), 0.0);
}

TEST(TrajectoryTest, LimitsForStaticArmArePiAndPi) {
  const RobotModel robot = RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf");
  const MotionLimits limits = LimitsFor(robot, TrajectoryConfig{});
  ASSERT_EQ(limits.velocity.size(), 6);
  ASSERT_EQ(limits.acceleration.size(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(limits.velocity[i], M_PI, 1e-12) << robot.dof_name(i);
    EXPECT_NEAR(limits.acceleration[i], M_PI, 1e-12) << robot.dof_name(i);
  }
}

TEST(TrajectoryTest, LimitsForGantryUseThePrismaticAccelerationOnItsRails) {
  const RobotModel robot =
      RobotModel::Load(kModels + "retractable_mount.urdf", kModels + "ur5e.urdf");
  TrajectoryConfig config;
  config.prismatic_acceleration_m_s2 = 0.75;
  const MotionLimits limits = LimitsFor(robot, config);
  ASSERT_EQ(limits.velocity.size(), 9);
  for (int i = 0; i < 9; ++i) {
    const bool rail = robot.dof_type(i) == JointType::kPrismatic;
    EXPECT_EQ(rail, i < 3) << robot.dof_name(i);
    EXPECT_NEAR(limits.velocity[i], robot.velocity_limit(i), 1e-12) << robot.dof_name(i);
    EXPECT_NEAR(limits.acceleration[i], rail ? 0.75 : M_PI, 1e-12) << robot.dof_name(i);
  }
}

TEST(TrajectoryDeathTest, NoWaypointsIsABug) {
  const MotionLimits limits = Limits(V({1.0}), V({1.0}));
  EXPECT_DEATH(Trajectory::FromPath({}, limits), "at least one waypoint");
}

TEST(TrajectoryDeathTest, ZeroAccelerationLimitIsABug) {
  const MotionLimits limits = Limits(V({1.0}), V({0.0}));
  EXPECT_DEATH(Trajectory::FromPath({V({0.0}), V({1.0})}, limits), "finite and > 0");
}

}  // namespace
}  // namespace nbv::motion
