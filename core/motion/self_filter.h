#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"
#include "core/motion/link_primitives.h"
#include "core/motion/robot_model.h"

namespace nbv::motion {

struct SelfFilterConfig {
  // A point is the robot's when its distance to some collision primitive is at most padding_m
  // (0: only points inside or on a primitive). The distance is the exact Euclidean one, so the
  // padded region is the primitive grown by a ball: a box keeps rounded edges and corners.
  double padding_m = 0.02;
  // Also remove points on links rigidly fixed to the world (the pole, the gantry frame), not only
  // on links that move with some dof.
  bool include_fixed_links = true;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("padding_m", &padding_m, config::Range::Closed(0.0, 0.5));
    a->Visit("include_fixed_links", &include_fixed_links);
  }
};

struct SelfFilterResult {
  PointCloud cloud_W;      // the points that are not the robot's, in their input order
  size_t num_removed = 0;  // input size minus cloud_W.size()
};

// Removes the points of a world-frame depth cloud that lie on the robot itself (what MoveIt's
// robot_self_filter does): those inside, or within config.padding_m of, a collision primitive
// (box, cylinder, sphere of RobotLink::collisions) at joint values q. colors and is_fruit stay
// aligned with the points.
//
// Non-finite points (NaN or infinite coordinates) are never inside a primitive: they are kept,
// unchanged and in place. Dropping invalid points is the depth conversion's job
// (perception::DepthToCloud emits only finite points).
//
// Per call: forward kinematics, then per point a test against the union of the primitives' world
// AABBs (grown by the padding), then per primitive an AABB test and, inside it, the exact distance
// test; the first hit removes the point. Stateless after construction; concurrent calls on one
// object are safe.
class SelfFilter {
 public:
  // The robot must outlive the filter. The config must satisfy the ranges of
  // SelfFilterConfig::Serialize (NBV_CHECK).
  explicit SelfFilter(const RobotModel& robot, const SelfFilterConfig& config = {});

  // q has robot.num_dofs() entries; cloud_W.colors and cloud_W.is_fruit are empty or of the
  // cloud's size (NBV_CHECK). The cloud is taken by value and compacted in place: pass an rvalue
  // (e.g. DepthToCloud(...) directly, or std::move) to avoid a copy.
  SelfFilterResult Apply(const Eigen::VectorXd& q, PointCloud cloud_W) const;

  // Per point of points_W: 1 where it is the robot's at q (what Apply removes), else 0.
  std::vector<std::uint8_t> RobotMask(const Eigen::VectorXd& q,
                                      const std::vector<Eigen::Vector3d>& points_W) const;

  const SelfFilterConfig& config() const { return config_; }
  // Number of primitives tested (all collision primitives, or those of moving links only).
  int num_shapes() const { return static_cast<int>(shapes_.size()); }

 private:
  // (*is_robot)[i] = 1 where points_W[i] is the robot's at q, else 0.
  void Classify(const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& points_W,
                std::vector<std::uint8_t>* is_robot) const;

  const RobotModel* robot_;
  SelfFilterConfig config_;
  std::vector<LinkPrimitive> shapes_;  // unpadded; the padding is a distance
};

}  // namespace nbv::motion
