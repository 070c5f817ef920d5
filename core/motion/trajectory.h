#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/motion/robot_model.h"

namespace nbv::motion {

// Per-dof velocity and acceleration limits (RobotModel dof order), all > 0.
struct MotionLimits {
  Eigen::VectorXd velocity;
  Eigen::VectorXd acceleration;
};

// Acceleration limits by joint type. Velocity limits come from the URDF.
struct TrajectoryConfig {
  // Arm joints π rad/s² (the ROS 2 UR description's placeholder value).
  double arm_acceleration_rad_s2 = M_PI;
  // The baseline declares none for its gantry; 1.0 is MoveIt's fallback default.
  double prismatic_acceleration_m_s2 = 1.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("arm_acceleration_rad_s2", &arm_acceleration_rad_s2,
             config::Range{0.0, 1000.0, true, false});
    a->Visit("prismatic_acceleration_m_s2", &prismatic_acceleration_m_s2,
             config::Range{0.0, 1000.0, true, false});
  }
};

// Velocity from each dof's URDF velocity_limit; acceleration from `config` by joint type
// (revolute: arm_acceleration_rad_s2, prismatic: prismatic_acceleration_m_s2). Requires a valid
// config (NBV_CHECK).
MotionLimits LimitsFor(const RobotModel& robot, const TrajectoryConfig& config);

// A time-parameterised joint path: every joint starts and ends at rest, all joints are
// synchronised, no joint exceeds its velocity or acceleration limit. Its duration is what a trial's
// plan length accumulates.
//
// The robot follows the straight joint-space segments between waypoints exactly (the segments a
// planner validated), so it must stop where the path turns: each maximal run of segments with
// the same direction is one rest-to-rest move with a synchronised time-optimal profile
// (trapezoidal, or triangular when the limits are not reached). Zero-length segments take no
// time; collinear waypoints are passed without stopping.
class Trajectory {
 public:
  Trajectory() = default;  // empty: no waypoints, duration 0

  // Waypoints in dof order (at least one; consecutive duplicates allowed), all of the limits'
  // size, finite; limits finite and > 0 (NBV_CHECK).
  static Trajectory FromPath(const std::vector<Eigen::VectorXd>& waypoints,
                             const MotionLimits& limits);

  double duration_s() const;
  // Joint values at time t_s, clamped to [0, duration_s()]. Exactly the first waypoint at 0 and
  // the last at duration_s().
  Eigen::VectorXd Position(double t_s) const;
  // Zero outside (0, duration_s()).
  Eigen::VectorXd Velocity(double t_s) const;
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  bool empty() const { return waypoints_.empty(); }
  // The rest-to-rest moves the trajectory is made of (one per maximal straight run).
  int num_moves() const { return static_cast<int>(moves_.size()); }

 private:
  // q(t) = from + (to - from) s(t - start_s), s rising from 0 to 1 with |s'| <= peak_rate and
  // |s''| <= rate_acceleration, at rest at both ends.
  struct Move {
    Eigen::VectorXd from;
    Eigen::VectorXd to;
    double start_s = 0.0;
    double duration_s = 0.0;
    double ramp_s = 0.0;             // time of the acceleration (and deceleration) phase
    double peak_rate = 0.0;          // ds/dt while cruising (or at the triangle's top), 1/s
    double rate_acceleration = 0.0;  // d²s/dt², 1/s²
  };
  // The path parameter s in [0, 1] and its rate ds/dt of `move` at time tau_s since its start.
  static void Profile(const Move& move, double tau_s, double* s, double* rate);
  // The move at time t_s (clamped), nullptr when there is none.
  const Move* MoveAt(double t_s, double* tau_s) const;

  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<Move> moves_;
  double duration_s_ = 0.0;
};

}  // namespace nbv::motion
