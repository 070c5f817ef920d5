#include "core/motion/reachability.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <Eigen/Dense>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/config/config_check.h"

namespace nbv::motion {
namespace {

constexpr int kArmDofs = 6;

// Arm configurations at which the model's base_link -> tool0 must equal the DH formula.
constexpr double kCheckJoints[3][6] = {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
                                       {0.3, -1.1, 1.4, -0.6, 0.9, 2.1},
                                       {-2.2, 0.7, -2.5, 1.9, -1.3, -0.4}};

int RequireLink(const RobotModel& robot, const std::string& name) {
  const int index = robot.LinkIndex(name);
  if (index < 0) throw InputError("Reachability: the robot has no link \"" + name + "\"");
  return index;
}

std::string Format(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

// One IK solution of one mount candidate, with its distance to the current joints.
struct Entry {
  double distance;
  int candidate;
  UrJoints arm;
};

}  // namespace

const char* ToString(ReachabilityResult::Outcome outcome) {
  switch (outcome) {
    case ReachabilityResult::Outcome::kReachable:
      return "reachable";
    case ReachabilityResult::Outcome::kNoIkSolution:
      return "no IK solution";
    case ReachabilityResult::Outcome::kOutsideJointLimits:
      return "outside joint limits";
    case ReachabilityResult::Outcome::kAllSolutionsInvalid:
      return "all solutions invalid";
  }
  return "unknown";
}

Reachability::Reachability(const RobotModel& robot, const ReachabilityConfig& config)
    : robot_(&robot), config_(config) {
  config::CheckConfig(config_, "ReachabilityConfig");
  const int n = robot.num_dofs();
  if (n < kArmDofs) {
    throw InputError("Reachability: the robot has " + std::to_string(n) +
                     " joints, fewer than the arm's 6");
  }
  num_mount_dofs_ = n - kArmDofs;
  arm_first_dof_ = num_mount_dofs_;
  for (int dof = 0; dof < n; ++dof) {
    const bool arm = dof >= arm_first_dof_;
    const JointType expected = arm ? JointType::kRevolute : JointType::kPrismatic;
    if (robot.dof_type(dof) != expected) {
      throw InputError("Reachability: joint " + std::to_string(dof) + " (" + robot.dof_name(dof) +
                       ") must be " + (arm ? "a revolute arm joint" : "a prismatic mount joint"));
    }
  }
  if (num_mount_dofs_ > 3) {
    throw InputError("Reachability: " + std::to_string(num_mount_dofs_) +
                     " prismatic mount joints; at most 3 translate the base independently");
  }
  for (int j = 0; j < kArmDofs; ++j) {
    arm_limits_.lower[static_cast<size_t>(j)] = robot.lower_limit(arm_first_dof_ + j);
    arm_limits_.upper[static_cast<size_t>(j)] = robot.upper_limit(arm_first_dof_ + j);
  }
  mount_lower_.resize(num_mount_dofs_);
  mount_upper_.resize(num_mount_dofs_);
  for (int i = 0; i < num_mount_dofs_; ++i) {
    mount_lower_[i] = robot.lower_limit(i);
    mount_upper_[i] = robot.upper_limit(i);
  }

  const int base = RequireLink(robot, "base_link");
  const int tool0 = RequireLink(robot, "tool0");
  const int camera = RequireLink(robot, "camera_optical");

  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  const std::vector<Pose> poses = robot.LinkPoses(q);
  T_tool0_C_ = poses[tool0].inverse(Eigen::Isometry) * poses[camera];
  T_C_tool0_ = T_tool0_C_.inverse(Eigen::Isometry);
  R_W_base_ = poses[base].linear();
  p_W_base0_ = poses[base].translation();

  // The arm must be the UR5e in DH frames: base_link -> tool0 is the DH forward kinematics.
  for (const auto& check : kCheckJoints) {
    UrJoints arm;
    for (int j = 0; j < kArmDofs; ++j) {
      arm[static_cast<size_t>(j)] = check[j];
      q[arm_first_dof_ + j] = check[j];
    }
    const std::vector<Pose> check_poses = robot.LinkPoses(q);
    const Pose T_base_tool0 = check_poses[base].inverse(Eigen::Isometry) * check_poses[tool0];
    const Pose T06 = UrForwardKinematics(dh_, arm);
    if (!T_base_tool0.matrix().isApprox(T06.matrix(), 1e-6)) {
      throw InputError(
          "Reachability: base_link -> tool0 of the robot is not the UR5e DH forward "
          "kinematics; the closed-form IK does not apply");
    }
  }

  // Mount joints: the base must translate linearly without rotating.
  base_jacobian_.resize(3, num_mount_dofs_);
  for (int i = 0; i < num_mount_dofs_; ++i) {
    Eigen::VectorXd q_unit = Eigen::VectorXd::Zero(n);
    q_unit[i] = 1.0;
    const Pose T_W_base = robot.LinkPose(q_unit, base);
    if (!T_W_base.linear().isApprox(R_W_base_, 1e-9)) {
      throw InputError("Reachability: mount joint " + robot.dof_name(i) +
                       " rotates the arm base; only translating mounts are supported");
    }
    base_jacobian_.col(i) = T_W_base.translation() - p_W_base0_;
  }
  if (num_mount_dofs_ > 0) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(base_jacobian_);
    if (svd.singularValues().minCoeff() < 1e-6) {
      throw InputError("Reachability: the mount joints do not move the arm base independently");
    }
    base_jacobian_pinv_ =
        (base_jacobian_.transpose() * base_jacobian_).inverse() * base_jacobian_.transpose();
  }
}

Pose Reachability::BasePose(const Eigen::VectorXd& mount_q) const {
  NBV_CHECK(mount_q.size() == num_mount_dofs_);
  Pose T = Pose::Identity();
  T.linear() = R_W_base_;
  T.translation() = p_W_base0_;
  if (num_mount_dofs_ > 0) T.translation() += base_jacobian_ * mount_q;
  return T;
}

ReachabilityResult Reachability::Query(const Pose& T_W_C, const Eigen::VectorXd& q_current,
                                       Rng& rng, const StateValidity* validity) const {
  const int n = robot_->num_dofs();
  NBV_CHECK(q_current.size() == n);
  NBV_CHECK(validity == nullptr || &validity->robot() == robot_);
  ReachabilityResult result;
  if (!T_W_C.matrix().allFinite()) {
    result.outcome = ReachabilityResult::Outcome::kNoIkSolution;
    result.reason = "the camera pose is not finite";
    return result;
  }
  const Pose T_W_tool0 = T_W_C * T_C_tool0_;
  const Eigen::Matrix3d R_base_tool0 = R_W_base_.transpose() * T_W_tool0.linear();
  const Eigen::Vector3d wrist_W = T_W_tool0.translation() - dh_.d[5] * T_W_tool0.linear().col(2);
  const Eigen::Vector3d base_z_W = R_W_base_.col(2);

  UrJoints arm_current;
  for (int j = 0; j < kArmDofs; ++j)
    arm_current[static_cast<size_t>(j)] = q_current[arm_first_dof_ + j];
  const int m = num_mount_dofs_;
  Eigen::Vector3d mount_now = Eigen::Vector3d::Zero();
  for (int i = 0; i < m; ++i) mount_now[i] = q_current[i];

  // Mount candidates, as mount joint values (first m of 3 used).
  const int num_candidates = m > 0 ? config_.num_mount_candidates : 1;
  std::vector<Eigen::Vector3d> candidates(static_cast<size_t>(num_candidates),
                                          Eigen::Vector3d::Zero());
  if (m > 0) {
    // "Behind the camera": opposite its view direction, across the base axis.
    Eigen::Vector3d behind = -T_W_C.linear().col(2);
    behind -= behind.dot(base_z_W) * base_z_W;
    if (behind.norm() < 1e-6) {  // looking along the base axis: behind = towards the base now
      behind = BasePose(q_current.head(m)).translation() - wrist_W;
      behind -= behind.dot(base_z_W) * base_z_W;
    }
    if (behind.norm() < 1e-6) behind = base_z_W.unitOrthogonal();
    behind.normalize();
    const Eigen::Vector3d side = base_z_W.cross(behind);
    for (int c = 0; c < num_candidates; ++c) {
      double azimuth = 0.0, horizontal = config_.preferred_horizontal_m,
             height = config_.preferred_height_m;
      if (c > 0) {
        azimuth = rng.Uniform(-config_.azimuth_spread_rad, config_.azimuth_spread_rad);
        horizontal = rng.Uniform(config_.min_horizontal_m, config_.max_horizontal_m);
        height = rng.Uniform(config_.min_height_m, config_.max_height_m);
      }
      const Eigen::Vector3d base_W =
          wrist_W + horizontal * (std::cos(azimuth) * behind + std::sin(azimuth) * side) -
          height * base_z_W;
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> s_raw =
          base_jacobian_pinv_ * (base_W - p_W_base0_);
      for (int i = 0; i < m; ++i) {
        candidates[static_cast<size_t>(c)][i] =
            std::clamp(s_raw[i], mount_lower_[i], mount_upper_[i]);
      }
    }
  }

  std::vector<Entry> entries;
  entries.reserve(static_cast<size_t>(num_candidates) * UrIkSolutions::kMaxSolutions);
  int candidates_with_ik = 0;
  double nearest_shoulder_m = std::numeric_limits<double>::infinity();
  std::array<UrRankedSolution, UrIkSolutions::kMaxSolutions> ranked;
  const double weight_sq = config_.prismatic_weight_rad_per_m * config_.prismatic_weight_rad_per_m;
  for (int c = 0; c < num_candidates; ++c) {
    const Eigen::Vector3d& s = candidates[static_cast<size_t>(c)];
    Eigen::Vector3d p_W_base = p_W_base0_;
    for (int i = 0; i < m; ++i) p_W_base += s[i] * base_jacobian_.col(i);
    Pose T06 = Pose::Identity();
    T06.linear() = R_base_tool0;
    T06.translation() = R_W_base_.transpose() * (T_W_tool0.translation() - p_W_base);
    const UrIkSolutions solutions = SolveUrIk(dh_, T06, arm_current[5]);
    if (solutions.empty()) {
      const Eigen::Vector3d shoulder_W = p_W_base + dh_.d[0] * base_z_W;
      nearest_shoulder_m = std::min(nearest_shoulder_m, (wrist_W - shoulder_W).norm());
      continue;
    }
    ++candidates_with_ik;
    double mount_sq = 0.0;
    for (int i = 0; i < m; ++i)
      mount_sq += weight_sq * (s[i] - mount_now[i]) * (s[i] - mount_now[i]);
    const int count = RankUrSolutions(solutions, arm_limits_, arm_current, &ranked);
    for (int k = 0; k < count; ++k) {
      const UrRankedSolution& r = ranked[static_cast<size_t>(k)];
      entries.push_back({std::sqrt(mount_sq + r.distance_rad * r.distance_rad), c, r.q});
    }
  }
  result.candidates = num_candidates;
  result.solutions = static_cast<int>(entries.size());

  const std::string mount_text =
      m > 0 ? " from any of " + std::to_string(num_candidates) + " mount positions" : "";
  if (entries.empty()) {
    std::ostringstream reason;
    if (candidates_with_ik == 0) {
      result.outcome = ReachabilityResult::Outcome::kNoIkSolution;
      const double reach_m =
          std::hypot(std::abs(dh_.a[1]) + std::abs(dh_.a[2]) + dh_.d[4], dh_.d[3]);
      reason << "no IK solution for the camera at " << Format(T_W_C.translation()) << mount_text
             << ": the wrist centre " << Format(wrist_W) << " is " << std::setprecision(3)
             << nearest_shoulder_m << " m from the " << (m > 0 ? "nearest " : "")
             << "shoulder (it must lie within " << reach_m << " m of the shoulder and at least "
             << dh_.d[3] << " m from its axis)";
    } else {
      result.outcome = ReachabilityResult::Outcome::kOutsideJointLimits;
      reason << "the IK solutions for the camera at " << Format(T_W_C.translation())
             << " have no alias inside the arm's joint limits";
    }
    result.reason = reason.str();
    return result;
  }

  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.distance < b.distance; });
  Eigen::VectorXd q(n);
  const auto assemble = [&](const Entry& e) {
    for (int i = 0; i < m; ++i) q[i] = candidates[static_cast<size_t>(e.candidate)][i];
    for (int j = 0; j < kArmDofs; ++j) q[arm_first_dof_ + j] = e.arm[static_cast<size_t>(j)];
  };
  for (const Entry& e : entries) {
    assemble(e);
    if (validity != nullptr) {
      ++result.validity_checks;
      if (!validity->IsValid(q)) continue;
    }
    result.outcome = ReachabilityResult::Outcome::kReachable;
    result.q = q;
    return result;
  }
  assemble(entries.front());
  result.outcome = ReachabilityResult::Outcome::kAllSolutionsInvalid;
  result.reason = "all " + std::to_string(entries.size()) + " IK solutions for the camera at " +
                  Format(T_W_C.translation()) + mount_text +
                  " are invalid; the nearest: " + validity->Reason(q);
  return result;
}

}  // namespace nbv::motion
