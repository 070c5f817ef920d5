#include "core/mapping/occupied_voxels.h"

#include <vector>

namespace nbv::mapping {
namespace {

VoxelSet FromKeys(double resolution_m, const std::vector<CellKey>& keys) {
  std::vector<Eigen::Vector3i> cells;
  cells.reserve(keys.size());
  for (const CellKey& key : keys) cells.push_back(VoxelCellOf(key));
  return VoxelSet::FromCells(resolution_m, cells);
}

}  // namespace

VoxelSet OccupiedVoxels(const OccupancyMap& map) {
  return VoxelSet::FromCells(map.resolution_m(), map.OccupiedCells());
}

VoxelSet OccupiedVoxels(const OccupancyMap& map, const Eigen::AlignedBox3d& box_W) {
  return FromKeys(map.resolution_m(), map.CellKeys(CellState::kOccupied, box_W));
}

}  // namespace nbv::mapping
