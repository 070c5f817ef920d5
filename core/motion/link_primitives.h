#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "core/motion/robot_model.h"

namespace nbv::motion {

// A collision primitive of a robot link with its sizes as half measures: what the map collision
// checker and the self-filter test points against.
struct LinkPrimitive {
  int link = -1;
  RobotShape::Type type = RobotShape::Type::kBox;
  Pose T_L_S = Pose::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box
  double radius = 0.0;                                     // cylinder, sphere
  double half_length = 0.0;                                // cylinder, along local z
};

// Whether each link moves with some dof (its own joint or one on its path from the root).
std::vector<bool> MovingLinks(const RobotModel& robot);

// The collision primitives of the links for which `use_link[link]` holds, grown by `grow_m` (a
// box on each face, a cylinder in radius and at both caps, a sphere in radius), in link order or,
// with distal_first, in reverse link order.
std::vector<LinkPrimitive> CollectPrimitives(const RobotModel& robot,
                                             const std::vector<bool>& use_link, double grow_m,
                                             bool distal_first);

// Half extents of the world AABB of the primitive rotated by R_W_S.
Eigen::Vector3d WorldHalfExtents(const LinkPrimitive& primitive, const Eigen::Matrix3d& R_W_S);

// Squared distance from p_S (in the primitive's frame) to the primitive; 0 inside.
inline double SquaredDistance(const LinkPrimitive& primitive, const Eigen::Vector3d& p_S) {
  switch (primitive.type) {
    case RobotShape::Type::kBox:
      return (p_S.cwiseAbs() - primitive.half_extents).cwiseMax(0.0).squaredNorm();
    case RobotShape::Type::kCylinder: {
      const double radial =
          std::max(0.0, std::sqrt(p_S.x() * p_S.x() + p_S.y() * p_S.y()) - primitive.radius);
      const double axial = std::max(0.0, std::abs(p_S.z()) - primitive.half_length);
      return radial * radial + axial * axial;
    }
    case RobotShape::Type::kSphere: {
      const double outside = std::max(0.0, p_S.norm() - primitive.radius);
      return outside * outside;
    }
  }
  return 0.0;
}

}  // namespace nbv::motion
