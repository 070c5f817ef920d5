#include "core/motion/map_collision.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/common/check.h"
#include "core/config/config_check.h"

namespace nbv::motion {
namespace {

// The closed cell range whose centres (c + 0.5) * r lie in [lo_W, hi_W], clamped to one cell
// beyond `bounds` so that the double -> int conversion cannot overflow (the scan clips anyway).
void CellRange(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W, double inv_resolution,
               const VoxelSet::CellBox& bounds, Eigen::Vector3i* lo, Eigen::Vector3i* hi) {
  for (int i = 0; i < 3; ++i) {
    const double min_cell = bounds.min()[i] - 1.0;
    const double max_cell = bounds.max()[i] + 1.0;
    (*lo)[i] =
        static_cast<int>(std::clamp(std::ceil(lo_W[i] * inv_resolution - 0.5), min_cell, max_cell));
    (*hi)[i] = static_cast<int>(
        std::clamp(std::floor(hi_W[i] * inv_resolution - 0.5), min_cell, max_cell));
  }
}

}  // namespace

MapCollisionChecker::MapCollisionChecker(const RobotModel& robot, VoxelSet occupied,
                                         const MapCollisionConfig& config)
    : robot_(&robot),
      occupied_(config.min_occupied_neighbors > 0
                    ? occupied.WithMinNeighbors(config.min_occupied_neighbors)
                    : std::move(occupied)),
      config_(config),
      cell_radius_(0.5 * std::sqrt(3.0) * occupied_.resolution_m()) {
  config::CheckConfig(config_, "MapCollisionConfig");
  const std::vector<RobotLink>& links = robot.links();
  // A link moves when its own joint or one on its path from the root has a dof; parents come
  // before children.
  std::vector<bool> moves(links.size(), false);
  for (size_t l = 0; l < links.size(); ++l) {
    const RobotLink& link = links[l];
    moves[l] = link.dof >= 0 || (link.parent >= 0 && moves[static_cast<size_t>(link.parent)]);
  }
  const double pad = config_.padding_m;
  // Distal links first: they are the ones that reach into the plants, so a colliding
  // configuration usually ends the check early.
  for (size_t l = links.size(); l-- > 0;) {
    if (!moves[l]) continue;
    for (const RobotShape& s : links[l].collisions) {
      Shape shape;
      shape.link = static_cast<int>(l);
      shape.type = s.type;
      shape.T_L_S = s.T_L_S;
      switch (s.type) {
        case RobotShape::Type::kBox:
          shape.half_extents = 0.5 * s.size + Eigen::Vector3d::Constant(pad);
          break;
        case RobotShape::Type::kCylinder:
          shape.radius = s.size.x() + pad;
          shape.half_length = 0.5 * s.size.y() + pad;
          break;
        case RobotShape::Type::kSphere:
          shape.radius = s.size.x() + pad;
          break;
      }
      shapes_.push_back(shape);
    }
  }
}

bool MapCollisionChecker::InCollision(const Eigen::VectorXd& q) const {
  NBV_CHECK_MSG(q.size() == robot_->num_dofs(), "MapCollisionChecker: q has the wrong size");
  if (occupied_.empty() || shapes_.empty()) return false;
  const std::vector<Pose> T_W_L = robot_->LinkPoses(q);
  for (const Shape& shape : shapes_) {
    if (ShapeHits(shape, T_W_L[static_cast<size_t>(shape.link)] * shape.T_L_S)) return true;
  }
  return false;
}

bool MapCollisionChecker::ShapeHits(const Shape& shape, const Pose& T_W_S) const {
  const Eigen::Matrix3d R_W_S = T_W_S.linear();
  const Eigen::Matrix3d R_S_W = R_W_S.transpose();
  const Eigen::Vector3d t = T_W_S.translation();
  const double c = cell_radius_;
  const double c2 = c * c;
  const double r = occupied_.resolution_m();
  const double inv_r = 1.0 / r;

  // Half extents of the shape's world AABB.
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  switch (shape.type) {
    case RobotShape::Type::kBox:
      e = R_W_S.cwiseAbs() * shape.half_extents;
      break;
    case RobotShape::Type::kCylinder: {
      const Eigen::Vector3d axis = R_W_S.col(2);
      for (int i = 0; i < 3; ++i) {
        e[i] = std::abs(axis[i]) * shape.half_length +
               shape.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      }
      break;
    }
    case RobotShape::Type::kSphere:
      e = Eigen::Vector3d::Constant(shape.radius);
      break;
  }
  const Eigen::Vector3d grow = e + Eigen::Vector3d::Constant(c);
  Eigen::Vector3i lo, hi;
  CellRange(t - grow, t + grow, inv_r, occupied_.cell_bounds(), &lo, &hi);

  // The cell centre in the shape frame.
  const auto local = [&](const Eigen::Vector3i& cell) -> Eigen::Vector3d {
    const Eigen::Vector3d p_W = (cell.cast<double>().array() + 0.5).matrix() * r;
    return R_S_W * (p_W - t);
  };
  switch (shape.type) {
    case RobotShape::Type::kBox: {
      const Eigen::Vector3d h = shape.half_extents;
      return occupied_.AnyInRange(lo, hi, [&](const Eigen::Vector3i& cell) {
        const Eigen::Vector3d outside = (local(cell).cwiseAbs() - h).cwiseMax(0.0);
        return outside.squaredNorm() <= c2;
      });
    }
    case RobotShape::Type::kCylinder: {
      const double radius = shape.radius;
      const double half_length = shape.half_length;
      return occupied_.AnyInRange(lo, hi, [&](const Eigen::Vector3i& cell) {
        const Eigen::Vector3d p = local(cell);
        const double radial = std::max(0.0, std::sqrt(p.x() * p.x() + p.y() * p.y()) - radius);
        const double axial = std::max(0.0, std::abs(p.z()) - half_length);
        return radial * radial + axial * axial <= c2;
      });
    }
    case RobotShape::Type::kSphere: {
      const double reach = shape.radius + c;
      return occupied_.AnyInRange(lo, hi, [&](const Eigen::Vector3i& cell) {
        return local(cell).squaredNorm() <= reach * reach;
      });
    }
  }
  return false;
}

}  // namespace nbv::motion
