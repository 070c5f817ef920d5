#include "core/motion/robot_model.h"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <functional>

#include "core/common/check.h"
#include "core/common/error.h"

namespace nbv::motion {
namespace {

Pose ToPose(const urdf::Pose& p) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

RobotShape ToShape(const urdf::Geometry& geometry, const urdf::Pose& origin,
                   const std::string& file, const std::string& link) {
  RobotShape shape;
  shape.T_L_S = ToPose(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      shape.type = RobotShape::Type::kBox;
      shape.size = {box.dim.x, box.dim.y, box.dim.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape.type = RobotShape::Type::kCylinder;
      shape.size = {cylinder.radius, cylinder.length, 0.0};
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
      shape.type = RobotShape::Type::kSphere;
      shape.size = {sphere.radius, 0.0, 0.0};
      break;
    }
    default:
      throw InputError(Where(file) + "link '" + link +
                       "': only box, cylinder and sphere geometry are supported");
  }
  if ((shape.size.array() < 0.0).any() || shape.size.x() <= 0.0) {
    throw InputError(Where(file) + "link '" + link + "': geometry sizes must be positive");
  }
  return shape;
}

urdf::ModelInterfaceSharedPtr Parse(const std::string& path) {
  if (!std::ifstream(path)) throw InputError(Where(path) + "cannot open URDF file");
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) throw InputError(Where(path) + "not a valid URDF (see the parser's message above)");
  return model;
}

}  // namespace

RobotModel RobotModel::Load(const std::string& mount_urdf_path, const std::string& arm_urdf_path) {
  RobotModel robot;
  // Appends `link` and its subtree (depth first, parents first). `attach` replaces the link's
  // own parent joint for the arm's root.
  std::function<void(const std::string&, const urdf::Link&, int)> add_subtree;
  add_subtree = [&](const std::string& file, const urdf::Link& link, int parent) {
    RobotLink out;
    out.name = link.name;
    out.parent = parent;
    if (link.parent_joint && parent >= 0 && robot.links_[parent].name == link.getParent()->name) {
      const urdf::Joint& joint = *link.parent_joint;
      out.joint_name = joint.name;
      out.T_P_J = ToPose(joint.parent_to_joint_origin_transform);
      out.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
      switch (joint.type) {
        case urdf::Joint::FIXED:
          out.joint_type = JointType::kFixed;
          break;
        case urdf::Joint::REVOLUTE:
          out.joint_type = JointType::kRevolute;
          break;
        case urdf::Joint::PRISMATIC:
          out.joint_type = JointType::kPrismatic;
          break;
        default:
          throw InputError(Where(file) + "joint '" + joint.name +
                           "': only fixed, revolute and prismatic joints are supported");
      }
      if (out.joint_type != JointType::kFixed) {
        if (!joint.limits || !(joint.limits->upper > joint.limits->lower) ||
            !(joint.limits->velocity > 0.0)) {
          throw InputError(Where(file) + "joint '" + joint.name +
                           "': needs <limit> with lower < upper and velocity > 0");
        }
        if (out.axis.norm() < 1e-9) {
          throw InputError(Where(file) + "joint '" + joint.name + "': zero axis");
        }
        out.axis.normalize();
        out.dof = static_cast<int>(robot.dof_links_.size());
        robot.dof_links_.push_back(static_cast<int>(robot.links_.size()));
        robot.lower_.push_back(joint.limits->lower);
        robot.upper_.push_back(joint.limits->upper);
        robot.velocity_.push_back(joint.limits->velocity);
      }
    } else if (parent >= 0) {
      out.joint_name = link.name + "_attachment";
    }
    for (const auto& visual : link.visual_array) {
      RobotShape shape = ToShape(*visual->geometry, visual->origin, file, link.name);
      if (visual->material) {
        const urdf::Color& c = visual->material->color;
        shape.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
      out.visuals.push_back(shape);
    }
    for (const auto& collision : link.collision_array) {
      out.collisions.push_back(ToShape(*collision->geometry, collision->origin, file, link.name));
    }
    const int index = static_cast<int>(robot.links_.size());
    robot.links_.push_back(std::move(out));
    for (const auto& child : link.child_links) add_subtree(file, *child, index);
  };

  const auto mount = Parse(mount_urdf_path);
  const auto arm = Parse(arm_urdf_path);
  if (!mount->getLink("arm_mount")) {
    throw InputError(Where(mount_urdf_path) + "the mount has no link named 'arm_mount'");
  }
  if (!mount->getLink("arm_mount")->child_links.empty()) {
    throw InputError(Where(mount_urdf_path) + "link 'arm_mount' must be a leaf");
  }
  add_subtree(mount_urdf_path, *mount->getRoot(), -1);
  const int mount_index = robot.LinkIndex("arm_mount");
  NBV_CHECK(mount_index >= 0);
  add_subtree(arm_urdf_path, *arm->getRoot(), mount_index);
  return robot;
}

int RobotModel::LinkIndex(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::DofIndex(const std::string& joint_name) const {
  for (int dof = 0; dof < num_dofs(); ++dof) {
    if (dof_name(dof) == joint_name) return dof;
  }
  return -1;
}

std::vector<Pose> RobotModel::LinkPoses(const Eigen::VectorXd& q) const {
  std::vector<Pose> T_W_L;
  LinkPoses(q, &T_W_L);
  return T_W_L;
}

void RobotModel::LinkPoses(const Eigen::VectorXd& q, std::vector<Pose>* T_W_L) const {
  NBV_CHECK(q.size() == num_dofs());
  T_W_L->resize(links_.size());
  for (size_t i = 0; i < links_.size(); ++i) {
    const RobotLink& link = links_[i];
    Pose& out = (*T_W_L)[i];
    if (link.parent < 0 || link.joint_type == JointType::kPrismatic) {
      Pose T_P_L = link.T_P_J;
      if (link.joint_type == JointType::kRevolute) {
        T_P_L = T_P_L * Eigen::AngleAxisd(q[link.dof], link.axis);
      } else if (link.joint_type == JointType::kPrismatic) {
        T_P_L = T_P_L * Eigen::Translation3d(q[link.dof] * link.axis);
      }
      out = link.parent >= 0 ? (*T_W_L)[link.parent] * T_P_L : T_P_L;
      continue;
    }
    // A revolute or fixed joint below the root: the operations of T_W_P * (T_P_J * R) as
    // Eigen's isometry products compute them (the joint rotation R turns the linear part only),
    // without their temporaries.
    const Pose& T_W_P = (*T_W_L)[link.parent];
    if (link.joint_type == JointType::kRevolute) {
      const Eigen::Matrix3d R_P_L =
          link.T_P_J.linear() * Eigen::AngleAxisd(q[link.dof], link.axis).toRotationMatrix();
      out.linear() = T_W_P.linear() * R_P_L;
    } else {
      out.linear() = T_W_P.linear() * link.T_P_J.linear();
    }
    out.translation() = T_W_P.linear() * link.T_P_J.translation() + T_W_P.translation();
    out.makeAffine();
  }
}

Pose RobotModel::LinkPose(const Eigen::VectorXd& q, int link) const {
  NBV_CHECK(link >= 0 && link < static_cast<int>(links_.size()));
  return LinkPoses(q)[link];
}

}  // namespace nbv::motion
