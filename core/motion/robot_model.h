#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"

namespace nbv::motion {

enum class JointType { kFixed, kRevolute, kPrismatic };

// A primitive of a link, in the link frame. Sizes: box = full edge lengths; cylinder = (radius,
// length along local z, 0); sphere = (radius, 0, 0).
struct RobotShape {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Pose T_L_S = Pose::Identity();
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);
};

// A link with the joint that connects it to its parent (none for the root).
struct RobotLink {
  std::string name;
  int parent = -1;  // index into RobotModel::links(); parents come before children
  JointType joint_type = JointType::kFixed;
  std::string joint_name;
  Pose T_P_J = Pose::Identity();                    // joint frame in the parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // in the joint frame, unit length
  int dof = -1;                                     // index into q, -1 for fixed joints
  std::vector<RobotShape> visuals;
  std::vector<RobotShape> collisions;
};

// The robot as the project's single description gives it: a mount URDF (static pole or
// retractable gantry) ending in a link "arm_mount", and the arm URDF whose root link is attached
// there. Immutable after Load; joint values q follow dof order (mount joints first).
class RobotModel {
 public:
  // Reads both URDFs with urdfdom; throws nbv::InputError naming the file on bad input.
  static RobotModel Load(const std::string& mount_urdf_path, const std::string& arm_urdf_path);

  const std::vector<RobotLink>& links() const { return links_; }
  int num_dofs() const { return static_cast<int>(dof_links_.size()); }
  const std::string& dof_name(int dof) const { return links_[dof_links_[dof]].joint_name; }
  JointType dof_type(int dof) const { return links_[dof_links_[dof]].joint_type; }
  double lower_limit(int dof) const { return lower_[dof]; }
  double upper_limit(int dof) const { return upper_[dof]; }
  double velocity_limit(int dof) const { return velocity_[dof]; }
  // -1 when there is no such link.
  int LinkIndex(const std::string& name) const;
  // The dof of the named joint, -1 when absent or fixed.
  int DofIndex(const std::string& joint_name) const;

  // World poses of every link at joint values q (size num_dofs()).
  std::vector<Pose> LinkPoses(const Eigen::VectorXd& q) const;
  // The same into *T_W_L (resized to links().size()), reusing its storage: for callers that pose
  // the robot at many states in a row (playback, validity checks).
  void LinkPoses(const Eigen::VectorXd& q, std::vector<Pose>* T_W_L) const;
  Pose LinkPose(const Eigen::VectorXd& q, int link) const;

 private:
  std::vector<RobotLink> links_;
  std::vector<int> dof_links_;
  std::vector<double> lower_, upper_, velocity_;
};

}  // namespace nbv::motion
