#include "core/motion/link_primitives.h"

#include <algorithm>

#include "core/common/check.h"

namespace nbv::motion {

std::vector<bool> MovingLinks(const RobotModel& robot) {
  const std::vector<RobotLink>& links = robot.links();
  // Parents come before children.
  std::vector<bool> moves(links.size(), false);
  for (size_t l = 0; l < links.size(); ++l) {
    const RobotLink& link = links[l];
    moves[l] = link.dof >= 0 || (link.parent >= 0 && moves[static_cast<size_t>(link.parent)]);
  }
  return moves;
}

std::vector<LinkPrimitive> CollectPrimitives(const RobotModel& robot,
                                             const std::vector<bool>& use_link, double grow_m,
                                             bool distal_first) {
  const std::vector<RobotLink>& links = robot.links();
  NBV_CHECK(use_link.size() == links.size());
  std::vector<LinkPrimitive> primitives;
  for (size_t k = 0; k < links.size(); ++k) {
    const size_t l = distal_first ? links.size() - 1 - k : k;
    if (!use_link[l]) continue;
    for (const RobotShape& s : links[l].collisions) {
      LinkPrimitive p;
      p.link = static_cast<int>(l);
      p.type = s.type;
      p.T_L_S = s.T_L_S;
      switch (s.type) {
        case RobotShape::Type::kBox:
          p.half_extents = 0.5 * s.size + Eigen::Vector3d::Constant(grow_m);
          break;
        case RobotShape::Type::kCylinder:
          p.radius = s.size.x() + grow_m;
          p.half_length = 0.5 * s.size.y() + grow_m;
          break;
        case RobotShape::Type::kSphere:
          p.radius = s.size.x() + grow_m;
          break;
      }
      primitives.push_back(p);
    }
  }
  return primitives;
}

Eigen::Vector3d WorldHalfExtents(const LinkPrimitive& primitive, const Eigen::Matrix3d& R_W_S) {
  switch (primitive.type) {
    case RobotShape::Type::kBox:
      return R_W_S.cwiseAbs() * primitive.half_extents;
    case RobotShape::Type::kCylinder: {
      const Eigen::Vector3d axis = R_W_S.col(2);
      Eigen::Vector3d e;
      for (int i = 0; i < 3; ++i) {
        e[i] = std::abs(axis[i]) * primitive.half_length +
               primitive.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      }
      return e;
    }
    case RobotShape::Type::kSphere:
      return Eigen::Vector3d::Constant(primitive.radius);
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace nbv::motion
