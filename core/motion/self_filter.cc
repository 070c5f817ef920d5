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
  const LinkPrimitive* primitive = nullptr;
  Eigen::Matrix3d R_S_W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_W_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi_W = Eigen::Vector3d::Zero();
};

// False for NaN coordinates: every comparison with NaN is false.
inline bool InBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() &&
         p.z() >= lo.z() && p.z() <= hi.z();
}

}  // namespace

SelfFilter::SelfFilter(const RobotModel& robot, const SelfFilterConfig& config)
    : robot_(&robot), config_(config) {
  config::CheckConfig(config_, "SelfFilterConfig");
  std::vector<bool> use = MovingLinks(robot);
  if (config_.include_fixed_links) use.assign(use.size(), true);
  shapes_ = CollectPrimitives(robot, use, /*grow_m=*/0.0, /*distal_first=*/false);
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
  for (const LinkPrimitive& shape : shapes_) {
    const Pose T_W_S = T_W_L[static_cast<size_t>(shape.link)] * shape.T_L_S;
    PlacedShape s;
    s.primitive = &shape;
    s.R_S_W = T_W_S.linear().transpose();
    s.t_W_S = T_W_S.translation();
    Eigen::Vector3d e = WorldHalfExtents(shape, T_W_S.linear());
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
      if (InBox(p, s.lo_W, s.hi_W) &&
          SquaredDistance(*s.primitive, s.R_S_W * (p - s.t_W_S)) <= pad2) {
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
