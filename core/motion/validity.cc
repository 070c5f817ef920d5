#include "core/motion/validity.h"

#include <sstream>

#include "core/common/check.h"

namespace nbv::motion {

StateValidity::StateValidity(const RobotModel& robot) : robot_(&robot) {}

void StateValidity::Add(const CollisionChecker* checker) {
  NBV_CHECK(checker != nullptr);
  checkers_.push_back(checker);
  uses_link_poses_ = uses_link_poses_ || checker->UsesLinkPoses();
}

bool StateValidity::WithinLimits(const Eigen::VectorXd& q) const {
  NBV_CHECK(q.size() == robot_->num_dofs());
  for (int i = 0; i < q.size(); ++i) {
    if (!(q[i] >= robot_->lower_limit(i) && q[i] <= robot_->upper_limit(i))) return false;
  }
  return true;
}

bool StateValidity::IsValid(const Eigen::VectorXd& q) const {
  if (!WithinLimits(q)) return false;
  if (!uses_link_poses_) {
    for (const CollisionChecker* checker : checkers_) {
      if (checker->InCollision(q)) return false;
    }
    return true;
  }
  robot_->LinkPoses(q, &link_poses_);
  for (const CollisionChecker* checker : checkers_) {
    if (checker->InCollisionAt(q, link_poses_)) return false;
  }
  return true;
}

std::string StateValidity::Reason(const Eigen::VectorXd& q) const {
  NBV_CHECK(q.size() == robot_->num_dofs());
  for (int i = 0; i < q.size(); ++i) {
    if (!(q[i] >= robot_->lower_limit(i) && q[i] <= robot_->upper_limit(i))) {
      std::ostringstream out;
      out << "joint " << i << " (" << robot_->dof_name(i) << ") = " << q[i] << " outside ["
          << robot_->lower_limit(i) << ", " << robot_->upper_limit(i) << "]";
      return out.str();
    }
  }
  for (const CollisionChecker* checker : checkers_) {
    if (checker->InCollision(q)) return "in collision with " + checker->name();
  }
  return "";
}

}  // namespace nbv::motion
