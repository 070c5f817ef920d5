#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/rng.h"
#include "core/config/archive.h"
#include "core/geometry/pose.h"
#include "core/motion/robot_model.h"
#include "core/motion/ur_ik.h"
#include "core/motion/ur_kinematics.h"
#include "core/motion/validity.h"

namespace nbv::motion {

// How a mount with prismatic joints (the retractable gantry) is placed for a camera pose. The
// arm base is placed relative to the wrist centre w (the arm's frame-5 origin, 0.12 m behind
// the camera along its view): `horizontal` is the distance from w to the base's z axis across
// it, `height` the distance of the base from w along the base's -z (up for the hanging arm).
// Candidate 0 is deterministic: `preferred_*` offsets, directly behind the camera (opposite its
// horizontal view direction). Candidates 1.. are drawn from the Rng, uniform in the offset
// ranges and within +-azimuth_spread_rad of behind. Each candidate's mount values are clamped to
// the joint limits. A static mount has a single candidate and ignores all of this.
struct ReachabilityConfig {
  int num_mount_candidates = 12;
  double preferred_horizontal_m = 0.3;
  double preferred_height_m = 0.45;
  double min_horizontal_m = 0.15;
  double max_horizontal_m = 0.7;
  double min_height_m = -0.2;
  double max_height_m = 0.9;
  double azimuth_spread_rad = 1.5707963267948966;
  // Weight of the prismatic joints in the joint distance that picks the solution nearest to the
  // current joints: rad per m.
  double prismatic_weight_rad_per_m = 1.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("num_mount_candidates", &num_mount_candidates, config::Range::Closed(1, 1000));
    a->Visit("preferred_horizontal_m", &preferred_horizontal_m, config::Range::Closed(0.0, 2.0));
    a->Visit("preferred_height_m", &preferred_height_m, config::Range::Closed(-2.0, 2.0));
    a->Visit("min_horizontal_m", &min_horizontal_m, config::Range::Closed(0.0, 2.0));
    a->Visit("max_horizontal_m", &max_horizontal_m, config::Range::Closed(0.0, 2.0));
    a->Require(min_horizontal_m <= max_horizontal_m, "max_horizontal_m",
               "must be >= min_horizontal_m");
    a->Visit("min_height_m", &min_height_m, config::Range::Closed(-2.0, 2.0));
    a->Visit("max_height_m", &max_height_m, config::Range::Closed(-2.0, 2.0));
    a->Require(min_height_m <= max_height_m, "max_height_m", "must be >= min_height_m");
    a->Visit("azimuth_spread_rad", &azimuth_spread_rad, config::Range::Closed(0.0, M_PI));
    a->Visit("prismatic_weight_rad_per_m", &prismatic_weight_rad_per_m,
             config::Range::NonNegative());
  }
};

struct ReachabilityResult {
  enum class Outcome {
    kReachable,
    kNoIkSolution,         // no mount candidate lets the arm reach the pose
    kOutsideJointLimits,   // IK solutions exist, none has an alias inside the arm's limits
    kAllSolutionsInvalid,  // every solution inside the limits was rejected by the validity
  };

  Outcome outcome = Outcome::kNoIkSolution;
  std::string reason;  // human-readable; empty when reachable
  Eigen::VectorXd q;   // full joint vector (mount + arm); empty unless reachable
  int candidates = 0;  // mount candidates tried (1 for a static mount)
  int solutions = 0;   // IK solutions inside the limits, over all candidates
  int validity_checks = 0;

  bool reachable() const { return outcome == Outcome::kReachable; }
};

const char* ToString(ReachabilityResult::Outcome outcome);

// Which joint vector puts the camera at a given pose: closed-form UR IK for the arm, after a
// mount position for a gantry. Built once per robot (what is constant is computed in the
// constructor); Query is const, allocation-light and cheap (microseconds without a validity),
// so planners can call it for hundreds of candidate views.
class Reachability {
 public:
  // The robot must end in the 6 revolute joints of a UR5e (checked against the DH forward
  // kinematics), have links base_link, tool0 and camera_optical, and have only prismatic mount
  // joints that translate the base without rotating it; throws nbv::InputError otherwise.
  Reachability(const RobotModel& robot, const ReachabilityConfig& config = {});

  // The joint vector that puts the camera optical frame at T_W_C, nearest to q_current (size
  // robot.num_dofs()) among every IK solution of every mount candidate (Euclidean joint
  // distance, prismatic joints weighted by prismatic_weight_rad_per_m), inside the joint limits
  // and, when `validity` is given, valid. Mount candidates are deterministic given the Rng
  // state; a static mount draws nothing from it.
  ReachabilityResult Query(const Pose& T_W_C, const Eigen::VectorXd& q_current, Rng& rng,
                           const StateValidity* validity = nullptr) const;

  // The arm base (DH frame 0) in the world for mount joint values (size num_mount_dofs()).
  Pose BasePose(const Eigen::VectorXd& mount_q) const;
  int num_mount_dofs() const { return num_mount_dofs_; }
  const Pose& T_tool0_C() const { return T_tool0_C_; }
  const RobotModel& robot() const { return *robot_; }
  const ReachabilityConfig& config() const { return config_; }

 private:
  const RobotModel* robot_;
  ReachabilityConfig config_;
  DhParameters dh_ = DhParameters::Ur5e();
  int num_mount_dofs_ = 0;
  int arm_first_dof_ = 0;
  UrJointLimits arm_limits_;
  Pose T_tool0_C_ = Pose::Identity();
  Pose T_C_tool0_ = Pose::Identity();
  // Base pose = (R_W_base_, p_W_base0_ + base_jacobian_ * mount_q).
  Eigen::Matrix3d R_W_base_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W_base0_ = Eigen::Vector3d::Zero();
  Eigen::MatrixXd base_jacobian_;       // 3 x num_mount_dofs
  Eigen::MatrixXd base_jacobian_pinv_;  // num_mount_dofs x 3
  Eigen::VectorXd mount_lower_, mount_upper_;
};

}  // namespace nbv::motion
