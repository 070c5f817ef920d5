#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/voxel_set.h"
#include "core/mapping/occupancy_map.h"

namespace nbv::mapping {

// The VoxelSet cell of the map cell `key`: key - 32768 per axis (same grid, same resolution).
Eigen::Vector3i VoxelCellOf(const CellKey& key);

// A snapshot of the map's occupied space: every cell in state kOccupied (p > 0.5; merged leaves
// expanded to single cells) at the map's resolution, with the smallest extent holding them (an
// empty set with an empty extent when there is none). Free and unknown cells are not in it.
VoxelSet OccupiedVoxels(const OccupancyMap& map);
// The same, restricted to the occupied cells whose centre lies in box_W (closed), e.g. the robot's
// reach; subtrees outside the box are not visited.
VoxelSet OccupiedVoxels(const OccupancyMap& map, const Eigen::AlignedBox3d& box_W);

}  // namespace nbv::mapping
