#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/motion/robot_model.h"

namespace nbv::motion {

// One source of collisions for the robot at joint values q (RobotModel dof order): the known
// static world, the robot itself, the perceived occupancy map. Checkers are not thread-safe
// (MuJoCo-backed ones reuse one mjData); use one per thread.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  // True when the robot at q touches what this checker guards.
  virtual bool InCollision(const Eigen::VectorXd& q) const = 0;
  // The same answer, given link_poses = robot.LinkPoses(q) of the robot the checker was made
  // for. Checkers that pose the robot's links override it (and UsesLinkPoses), so that
  // StateValidity computes the forward kinematics once per state for all of them.
  virtual bool InCollisionAt(const Eigen::VectorXd& q, const std::vector<Pose>& link_poses) const {
    (void)link_poses;
    return InCollision(q);
  }
  virtual bool UsesLinkPoses() const { return false; }
  // What this checker guards, for failure reasons ("static world", "occupancy map").
  virtual std::string name() const = 0;
};

// The validity of a configuration as planners and IK queries see it: joint limits first, then
// every added checker in the order added. Checkers are not owned and must outlive this object.
// IsValid computes the link poses once when some checker uses them
// (CollisionChecker::InCollisionAt), into storage it keeps from call to call: like the checkers,
// one object is not for concurrent use. Every checker must be made for the same robot model (the
// one given here).
class StateValidity {
 public:
  explicit StateValidity(const RobotModel& robot);

  void Add(const CollisionChecker* checker);

  bool WithinLimits(const Eigen::VectorXd& q) const;
  bool IsValid(const Eigen::VectorXd& q) const;
  // Why q is not valid, empty when it is: "joint 3 (elbow_joint) = 3.2 outside [-3.14159,
  // 3.14159]" or "in collision with static world".
  std::string Reason(const Eigen::VectorXd& q) const;

  const RobotModel& robot() const { return *robot_; }

 private:
  const RobotModel* robot_;
  std::vector<const CollisionChecker*> checkers_;
  bool uses_link_poses_ = false;          // some checker takes the link poses
  mutable std::vector<Pose> link_poses_;  // IsValid's, at its latest q
};

}  // namespace nbv::motion
