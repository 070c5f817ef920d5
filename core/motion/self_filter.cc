#include "core/motion/self_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/common/check.h"
#include "core/config/config_check.h"

namespace nbv::motion {
namespace {

// A primitive at q: the world-to-shape rotation and translation, and the world AABB of the padded
// primitive.
struct PlacedShape {
  RobotShape::Type type = RobotShape::Type::kBox;
  Eigen::Matrix3d R_S_W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_W_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double half_length = 0.0;
  Eigen::Vector3d lo_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi_W = Eigen::Vector3d::Zero();
};

// False for NaN coordinates: every comparison with NaN is false.
inline bool InBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() &&
         p.z() >= lo.z() && p.z() <= hi.z();
}

// Whether p_W lies within `padding` of the primitive (padding2 = padding^2).
inline bool WithinPadding(const PlacedShape& s, const Eigen::Vector3d& p_W, double padding,
                          double padding2) {
  const Eigen::Vector3d p = s.R_S_W * (p_W - s.t_W_S);
  switch (s.type) {
    case RobotShape::Type::kBox:
      return (p.cwiseAbs() - s.half_extents).cwiseMax(0.0).squaredNorm() <= padding2;
    case RobotShape::Type::kCylinder: {
      const double axial = std::max(0.0, std::abs(p.z()) - s.half_length);
      const double radial2 = p.x() * p.x() + p.y() * p.y();
      double radial = 0.0;
      if (radial2 > s.radius * s.radius) radial = std::sqrt(radial2) - s.radius;
      return radial * radial + axial * axial <= padding2;
    }
    case RobotShape::Type::kSphere: {
      const double reach = s.radius + padding;
      return p.squaredNorm() <= reach * reach;
    }
  }
  return false;
}

}  // namespace

SelfFilter::SelfFilter(const RobotModel& robot, const SelfFilterConfig& config)
    : robot_(&robot), config_(config) {
  config::CheckConfig(config_, "SelfFilterConfig");
  const std::vector<RobotLink>& links = robot.links();
  // A link moves when its own joint or one on its path from the root has a dof; parents come
  // before children.
  std::vector<bool> moves(links.size(), false);
  for (size_t l = 0; l < links.size(); ++l) {
    const RobotLink& link = links[l];
    moves[l] = link.dof >= 0 || (link.parent >= 0 && moves[static_cast<size_t>(link.parent)]);
  }
  for (size_t l = 0; l < links.size(); ++l) {
    if (!moves[l] && !config_.include_fixed_links) continue;
    for (const RobotShape& s : links[l].collisions) {
      Shape shape;
      shape.link = static_cast<int>(l);
      shape.type = s.type;
      shape.T_L_S = s.T_L_S;
      switch (s.type) {
        case RobotShape::Type::kBox:
          shape.half_extents = 0.5 * s.size;
          break;
        case RobotShape::Type::kCylinder:
          shape.radius = s.size.x();
          shape.half_length = 0.5 * s.size.y();
          break;
        case RobotShape::Type::kSphere:
          shape.radius = s.size.x();
          break;
      }
      shapes_.push_back(shape);
    }
  }
}

void SelfFilter::Classify(const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& points_W,
                          std::vector<std::uint8_t>* is_robot) const {
  NBV_CHECK_MSG(q.size() == robot_->num_dofs(), "SelfFilter: q has the wrong size");
  is_robot->assign(points_W.size(), 0);
  if (points_W.empty() || shapes_.empty()) return;

  const double pad = config_.padding_m;
  const double pad2 = pad * pad;
  const std::vector<Pose> T_W_L = robot_->LinkPoses(q);
  std::vector<PlacedShape> placed;
  placed.reserve(shapes_.size());
  Eigen::Vector3d lo_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi_W = -lo_W;
  for (const Shape& shape : shapes_) {
    const Pose T_W_S = T_W_L[static_cast<size_t>(shape.link)] * shape.T_L_S;
    PlacedShape s;
    s.type = shape.type;
    s.R_S_W = T_W_S.linear().transpose();
    s.t_W_S = T_W_S.translation();
    s.half_extents = shape.half_extents;
    s.radius = shape.radius;
    s.half_length = shape.half_length;
    const Eigen::Matrix3d R_W_S = T_W_S.linear();
    // Half extents of the primitive's world AABB.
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
    // A hair of slack so that rounding in the rotation never rejects a point the exact test
    // accepts.
    e += Eigen::Vector3d::Constant(pad + 1e-9);
    s.lo_W = s.t_W_S - e;
    s.hi_W = s.t_W_S + e;
    lo_W = lo_W.cwiseMin(s.lo_W);
    hi_W = hi_W.cwiseMax(s.hi_W);
    placed.push_back(s);
  }

  const size_t n = points_W.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = points_W[i];
    if (!InBox(p, lo_W, hi_W)) continue;
    for (const PlacedShape& s : placed) {
      if (InBox(p, s.lo_W, s.hi_W) && WithinPadding(s, p, pad, pad2)) {
        (*is_robot)[i] = 1;
        break;
      }
    }
  }
}

std::vector<std::uint8_t> SelfFilter::RobotMask(
    const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& points_W) const {
  std::vector<std::uint8_t> is_robot;
  Classify(q, points_W, &is_robot);
  return is_robot;
}

SelfFilterResult SelfFilter::Apply(const Eigen::VectorXd& q, PointCloud cloud_W) const {
  const size_t n = cloud_W.size();
  const bool has_colors = !cloud_W.colors.empty();
  const bool has_fruit = !cloud_W.is_fruit.empty();
  NBV_CHECK_MSG(!has_colors || cloud_W.colors.size() == n,
                "SelfFilter: colors must be empty or one per point");
  NBV_CHECK_MSG(!has_fruit || cloud_W.is_fruit.size() == n,
                "SelfFilter: is_fruit must be empty or one per point");
  std::vector<std::uint8_t> is_robot;
  Classify(q, cloud_W.points, &is_robot);

  // Stable in-place compaction: kept point i moves to slot `kept` <= i.
  size_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    if (is_robot[i] != 0) continue;
    if (kept != i) {
      cloud_W.points[kept] = cloud_W.points[i];
      if (has_colors) cloud_W.colors[kept] = cloud_W.colors[i];
      if (has_fruit) cloud_W.is_fruit[kept] = cloud_W.is_fruit[i];
    }
    ++kept;
  }
  cloud_W.points.resize(kept);
  if (has_colors) cloud_W.colors.resize(kept);
  if (has_fruit) cloud_W.is_fruit.resize(kept);

  SelfFilterResult result;
  result.num_removed = n - kept;
  result.cloud_W = std::move(cloud_W);
  return result;
}

}  // namespace nbv::motion
