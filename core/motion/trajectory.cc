#include "core/motion/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check.h"
#include "core/config/config_check.h"

namespace nbv::motion {
namespace {

// Two unit directions closer than this are one straight run: an intermediate waypoint then lies
// within 1e-9 * segment length of the merged line, far below any collision resolution.
constexpr double kCollinearTolerance = 1e-9;

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

bool AllPositiveFinite(const Eigen::VectorXd& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0.0) || !std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

MotionLimits LimitsFor(const RobotModel& robot, const TrajectoryConfig& config) {
  config::CheckConfig(config, "TrajectoryConfig");
  MotionLimits limits;
  limits.velocity.resize(robot.num_dofs());
  limits.acceleration.resize(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    limits.velocity[i] = robot.velocity_limit(i);
    NBV_CHECK(robot.dof_type(i) == JointType::kRevolute ||
              robot.dof_type(i) == JointType::kPrismatic);
    limits.acceleration[i] = robot.dof_type(i) == JointType::kPrismatic
                                 ? config.prismatic_acceleration_m_s2
                                 : config.arm_acceleration_rad_s2;
  }
  return limits;
}

Trajectory Trajectory::FromPath(const std::vector<Eigen::VectorXd>& waypoints,
                                const MotionLimits& limits) {
  NBV_CHECK_MSG(!waypoints.empty(), "a trajectory needs at least one waypoint");
  const Eigen::Index n = limits.velocity.size();
  NBV_CHECK(limits.acceleration.size() == n);
  NBV_CHECK_MSG(AllPositiveFinite(limits.velocity) && AllPositiveFinite(limits.acceleration),
                "motion limits must be finite and > 0");
  for (const Eigen::VectorXd& q : waypoints) {
    NBV_CHECK_MSG(q.size() == n, "waypoint size differs from the limits' size");
    NBV_CHECK_MSG(AllFinite(q), "waypoints must be finite");
  }

  Trajectory trajectory;
  trajectory.waypoints_ = waypoints;

  // Maximal straight runs [run_from, run_to] of non-zero segments with one direction.
  std::vector<std::pair<size_t, size_t>> runs;
  Eigen::VectorXd run_direction;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const Eigen::VectorXd delta = waypoints[i] - waypoints[i - 1];
    const double length = delta.norm();
    if (length == 0.0) {  // a duplicate waypoint: part of the run it ends, if any
      if (!runs.empty() && runs.back().second == i - 1) runs.back().second = i;
      continue;
    }
    const Eigen::VectorXd direction = delta / length;
    if (!runs.empty() && runs.back().second == i - 1 &&
        (direction - run_direction).norm() <= kCollinearTolerance) {
      runs.back().second = i;
    } else {
      runs.emplace_back(i - 1, i);
      run_direction = direction;
    }
  }

  double t_s = 0.0;
  for (const auto& [from, to] : runs) {
    Move move;
    move.from = waypoints[from];
    move.to = waypoints[to];
    const Eigen::VectorXd delta = move.to - move.from;
    // s in [0, 1]: joint j moves |delta_j| s, so the rate limits are the tightest ratios.
    double max_rate = std::numeric_limits<double>::infinity();
    double max_rate_acceleration = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d = std::abs(delta[j]);
      if (d == 0.0) continue;
      max_rate = std::min(max_rate, limits.velocity[j] / d);
      max_rate_acceleration = std::min(max_rate_acceleration, limits.acceleration[j] / d);
    }
    NBV_CHECK(std::isfinite(max_rate) && std::isfinite(max_rate_acceleration));
    move.rate_acceleration = max_rate_acceleration;
    // Accelerating to max_rate and back covers max_rate² / max_rate_acceleration of s.
    if (max_rate * max_rate / max_rate_acceleration <= 1.0) {
      move.peak_rate = max_rate;
      move.ramp_s = max_rate / max_rate_acceleration;
      move.duration_s = 1.0 / max_rate + move.ramp_s;
    } else {
      move.peak_rate = std::sqrt(max_rate_acceleration);
      move.ramp_s = 1.0 / move.peak_rate;
      move.duration_s = 2.0 * move.ramp_s;
    }
    move.start_s = t_s;
    t_s += move.duration_s;
    trajectory.moves_.push_back(std::move(move));
  }
  trajectory.duration_s_ = t_s;
  return trajectory;
}

double Trajectory::duration_s() const { return duration_s_; }

void Trajectory::Profile(const Move& move, double tau_s, double* s, double* rate) {
  const double a = move.rate_acceleration;
  if (tau_s <= 0.0) {
    *s = 0.0;
    *rate = 0.0;
  } else if (tau_s >= move.duration_s) {
    *s = 1.0;
    *rate = 0.0;
  } else if (tau_s < move.ramp_s) {
    *s = 0.5 * a * tau_s * tau_s;
    *rate = a * tau_s;
  } else if (tau_s <= move.duration_s - move.ramp_s) {
    *s = 0.5 * move.peak_rate * move.ramp_s + move.peak_rate * (tau_s - move.ramp_s);
    *rate = move.peak_rate;
  } else {
    const double left = move.duration_s - tau_s;
    *s = 1.0 - 0.5 * a * left * left;
    *rate = a * left;
  }
  *s = std::clamp(*s, 0.0, 1.0);
}

const Trajectory::Move* Trajectory::MoveAt(double t_s, double* tau_s) const {
  if (moves_.empty()) return nullptr;
  t_s = std::clamp(t_s, 0.0, duration_s_);
  // The last move starting at or before t_s.
  auto it = std::upper_bound(moves_.begin(), moves_.end(), t_s,
                             [](double t, const Move& m) { return t < m.start_s; });
  if (it != moves_.begin()) --it;
  *tau_s = t_s - it->start_s;
  return &*it;
}

Eigen::VectorXd Trajectory::Position(double t_s) const {
  NBV_CHECK_MSG(!empty(), "Position of an empty trajectory");
  double tau_s = 0.0;
  const Move* move = MoveAt(t_s, &tau_s);
  if (move == nullptr) return waypoints_.front();
  if (!(t_s > 0.0)) return waypoints_.front();
  if (t_s >= duration_s_) return waypoints_.back();
  double s = 0.0;
  double rate = 0.0;
  Profile(*move, tau_s, &s, &rate);
  // From the nearer end, so that s = 0 and s = 1 give the waypoints exactly.
  if (s <= 0.5) return move->from + (move->to - move->from) * s;
  return move->to - (move->to - move->from) * (1.0 - s);
}

Eigen::VectorXd Trajectory::Velocity(double t_s) const {
  NBV_CHECK_MSG(!empty(), "Velocity of an empty trajectory");
  double tau_s = 0.0;
  const Move* move = MoveAt(t_s, &tau_s);
  if (move == nullptr || !(t_s > 0.0) || t_s >= duration_s_) {
    return Eigen::VectorXd::Zero(waypoints_.front().size());
  }
  double s = 0.0;
  double rate = 0.0;
  Profile(*move, tau_s, &s, &rate);
  return (move->to - move->from) * rate;
}

}  // namespace nbv::motion
