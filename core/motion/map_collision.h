#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/geometry/pose.h"
#include "core/geometry/voxel_set.h"
#include "core/motion/link_primitives.h"
#include "core/motion/robot_model.h"
#include "core/motion/validity.h"

namespace nbv::motion {

struct MapCollisionConfig {
  // Safety margin added to every robot shape: a box grows by padding_m on each face (its half
  // extents), a cylinder in radius and at both caps, a sphere in radius.
  double padding_m = 0.0;
  // Occupied cells with fewer occupied cells than this among their 26 neighbours are ignored (0:
  // every occupied cell counts). Salt-and-pepper depth noise leaves single occupied cells floating
  // in free space, densest just in front of each past camera pose; with all of them as obstacles,
  // 25 of 29 view-to-view queries in scenario 2 found no path within 1 s. Surfaces of plants, floor
  // and walls are connected and keep their cells.
  int min_occupied_neighbors = 1;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("padding_m", &padding_m, config::Range::Closed(0.0, 0.5));
    a->Visit("min_occupied_neighbors", &min_occupied_neighbors, config::Range::Closed(0, 26));
  }
};

// Collision of the robot with a snapshot of the perceived occupied cells (the "occupancy map"
// checker of validity.h; mapping::OccupiedVoxels makes the snapshot). Only occupied cells count:
// free and never observed space are free.
//
// Which shapes: the collision primitives of every link that moves with some dof (a joint with a
// dof on its path from the root). Links rigidly fixed to the world (the pole, the arm base on the
// pole, the gantry frame) are skipped: what the camera saw there is that structure itself.
//
// The overlap test treats each occupied cell as its circumscribed sphere: the robot at q collides
// when the centre of some occupied cell lies within sqrt(3) / 2 * resolution of a (padded)
// primitive, the distance measured exactly for boxes, cylinders and spheres. Conservative: a cell
// whose cube touches a primitive always counts; a cell may count when its cube stays up to
// (sqrt(3) - 1) / 2 * resolution (0.37 cm at 1 cm) clear of a flat face.
//
// Per check: forward kinematics, then per primitive (distal links first) the members of the
// snapshot in the primitive's world AABB grown by that radius, each tested as above; the first hit
// ends the check. The members are visited by blocks of 4 x 4 x 4 cells: a block whose centre is
// farther from the primitive than the radius plus the block's reach is skipped (distance to a
// convex shape changes by at most the distance moved, and a margin leaves every close call to the
// cell test), so the answer is the one the cell-by-cell test gives. Like every CollisionChecker,
// not for concurrent use of one object (this one has no mutable state, but the interface promises
// nothing more).
class MapCollisionChecker final : public CollisionChecker {
 public:
  // The robot must outlive the checker; the snapshot is owned (pass an rvalue to move it in). The
  // config must satisfy the ranges of MapCollisionConfig::Serialize (NBV_CHECK).
  MapCollisionChecker(const RobotModel& robot, VoxelSet occupied,
                      const MapCollisionConfig& config = {});

  // q has robot.num_dofs() entries (NBV_CHECK).
  bool InCollision(const Eigen::VectorXd& q) const override;
  bool InCollisionAt(const Eigen::VectorXd& q, const std::vector<Pose>& link_poses) const override;
  bool UsesLinkPoses() const override { return true; }
  std::string name() const override { return "occupancy map"; }

  // Removes from the snapshot every cell that the robot at q touches (by the test InCollision
  // makes) and returns how many: the robot is where it is, so what it overlaps there (leaves it
  // brushes, cells seen next to it) must not make its own start state invalid.
  int ClearCellsTouching(const Eigen::VectorXd& q);

  const VoxelSet& occupied() const { return occupied_; }
  const MapCollisionConfig& config() const { return config_; }
  // Number of primitives tested per check (those of links that move with some dof).
  int num_shapes() const { return static_cast<int>(shapes_.size()); }

 private:
  // Calls visit(cell) for every snapshot cell the shape at T_W_S touches until visit returns
  // true; returns whether it did.
  template <typename Visit>
  bool ForEachTouchedCell(const LinkPrimitive& shape, const Pose& T_W_S, Visit&& visit) const;

  const RobotModel* robot_;
  VoxelSet occupied_;
  MapCollisionConfig config_;
  double cell_radius_;                 // sqrt(3) / 2 * resolution
  VoxelSet blocks_;                    // the blocks (cell >> 2 per axis) holding a member
  std::vector<LinkPrimitive> shapes_;  // of the moving links, padded, distal links first
};

}  // namespace nbv::motion
