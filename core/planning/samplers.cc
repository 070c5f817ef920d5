#include "core/planning/samplers.h"

#include <algorithm>
#include <cstdint>

#include "core/common/check.h"
#include "core/common/radix_sort.h"
#include "core/config/config_check.h"
#include "core/geometry/voxel_set.h"
#include "core/mapping/occupied_voxels.h"

namespace nbv::planning {
namespace {

using mapping::CellKey;
using mapping::CellState;
using mapping::OccupancyMap;

// Neighbors6/18 need a key off the edge of the key space.
bool Interior(const CellKey& k) {
  constexpr std::uint16_t kMax = 65535;
  return k.x > 0 && k.y > 0 && k.z > 0 && k.x < kMax && k.y < kMax && k.z < kMax;
}

bool HasNeighborInState(OccupancyMap::Cursor& cursor, const CellKey& key, CellState state) {
  for (const CellKey& n : OccupancyMap::Neighbors6(key)) {
    if (cursor.State(n) == state) return true;
  }
  return false;
}

// The keys in CellKey order (x, then y, then z), each once: x, y, z packed into a 48-bit word in
// that order sort as the keys do, by a radix sort (a comparison sort of the keys was 3 % of an
// RVP trial).
std::vector<CellKey> SortedUnique(const std::vector<CellKey>& keys) {
  std::vector<std::uint64_t> words;
  words.reserve(keys.size());
  for (const CellKey& k : keys) {
    words.push_back((std::uint64_t{k.x} << 32) | (std::uint64_t{k.y} << 16) | k.z);
  }
  std::vector<std::uint64_t> scratch;
  RadixSort48(&words, &scratch, 0);
  words.erase(std::unique(words.begin(), words.end()), words.end());
  std::vector<CellKey> sorted;
  sorted.reserve(words.size());
  for (const std::uint64_t w : words) {
    sorted.push_back({static_cast<std::uint16_t>(w >> 32), static_cast<std::uint16_t>(w >> 16),
                      static_cast<std::uint16_t>(w)});
  }
  return sorted;
}

Viewpoint MakeViewpoint(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                        const Eigen::Vector3d& target_W, const Eigen::Matrix3d& R_W_current) {
  Viewpoint vp;
  vp.origin_W = origin_W;
  vp.direction_W = direction_W.normalized();
  vp.target_W = target_W;
  vp.T_W_C = OrientedPose(origin_W, vp.direction_W, R_W_current);
  return vp;
}

void CheckSamplerConfig(const SamplerConfig& config) {
  config::CheckConfig(config, "SamplerConfig");
}

// A uniform point on the unit sphere: an isotropic Gaussian vector, normalised (the baseline's
// sampleRandomPointOnSphere). A vector too short to normalise is drawn again.
Eigen::Vector3d RandomUnitVector(Rng& rng) {
  while (true) {
    const Eigen::Vector3d g(rng.Normal(), rng.Normal(), rng.Normal());
    const double norm = g.norm();
    if (norm > 1e-9) return g / norm;
  }
}

}  // namespace

// --- Exploration contours ---

std::vector<CellKey> ContourTargets(const OccupancyMap& map,
                                    const Eigen::AlignedBox3d& sampling_box_W) {
  if (sampling_box_W.isEmpty()) return {};
  // Every target has an occupied face neighbour, whose centre is one cell from the target's:
  // enumerate the occupied cells of the box grown by one cell and test their free neighbours.
  const double r = map.resolution_m();
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(1.5 * r);
  const Eigen::AlignedBox3d grown(sampling_box_W.min() - grow, sampling_box_W.max() + grow);
  // The occupied cells of the grown box, as a set: a neighbour in it is occupied (neither free
  // nor unknown) without an octree lookup; most neighbours of a surface cell are surface cells.
  const std::vector<CellKey> occupied_keys = map.CellKeys(CellState::kOccupied, grown);
  std::vector<Eigen::Vector3i> occupied_cells;
  occupied_cells.reserve(occupied_keys.size());
  for (const CellKey& k : occupied_keys) occupied_cells.push_back(mapping::VoxelCellOf(k));
  const VoxelSet occupied = VoxelSet::FromCells(r, occupied_cells);
  const auto is_occupied = [&](const CellKey& k) {
    return occupied.Contains(mapping::VoxelCellOf(k));
  };
  // The other neighbours whose centres lie in the sampling box, each looked up once (a free cell
  // next to several occupied ones is listed several times) and in octree order, where
  // consecutive cells share most of their octree path; the targets are sorted by CellKey at the
  // end.
  std::vector<CellKey> neighbors;
  for (const CellKey& key : occupied_keys) {
    if (!Interior(key)) continue;
    for (const CellKey& n : OccupancyMap::Neighbors6(key)) {
      if (Interior(n) && !is_occupied(n) && sampling_box_W.contains(map.CenterOf(n))) {
        neighbors.push_back(n);
      }
    }
  }
  OccupancyMap::Cursor cursor(map);
  std::vector<CellKey> targets;
  for (const CellKey& n : OccupancyMap::InOctreeOrder(neighbors)) {
    if (cursor.State(n) != CellState::kFree) continue;
    // Its neighbours lie in the grown box, so the set knows every occupied one.
    for (const CellKey& m : OccupancyMap::Neighbors6(n)) {
      if (!is_occupied(m) && cursor.State(m) == CellState::kUnknown) {
        targets.push_back(n);
        break;
      }
    }
  }
  return SortedUnique(targets);
}

Eigen::Vector3d ContourNormal(const OccupancyMap& map, const CellKey& key) {
  if (!Interior(key)) return Eigen::Vector3d::Zero();
  const auto& offsets = OccupancyMap::NeighborOffsets18();
  const auto neighbors = OccupancyMap::Neighbors18(key);
  OccupancyMap::Cursor cursor(map);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < neighbors.size(); ++i) {
    if (cursor.State(neighbors[i]) == CellState::kOccupied) sum += offsets[i].cast<double>();
  }
  const double norm = sum.norm();
  if (norm < 1e-9) return Eigen::Vector3d::Zero();
  return -sum / norm;
}

SampleSet SampleContours(const OccupancyMap& map, const Eigen::AlignedBox3d& sampling_box_W,
                         const Eigen::AlignedBox3d& workspace_W, const Eigen::Matrix3d& R_W_current,
                         const SamplerConfig& config, Rng& rng) {
  CheckSamplerConfig(config);
  SampleSet set;
  const std::vector<CellKey> targets = ContourTargets(map, sampling_box_W);
  set.num_targets = targets.size();
  // Selection sampling (Knuth's algorithm S): each target is taken with probability
  // needed / remaining, which draws a uniform subset and keeps the target order.
  size_t needed = std::min(targets.size(), static_cast<size_t>(config.num_samples));
  for (size_t i = 0; i < targets.size() && needed > 0; ++i) {
    const size_t remaining = targets.size() - i;
    if (rng.UniformIndex(remaining) >= needed) continue;
    --needed;
    ++set.drawn;
    const double distance = rng.Uniform(config.min_distance_m, config.max_distance_m);
    const Eigen::Vector3d normal = ContourNormal(map, targets[i]);
    const Eigen::Vector3d target_W = map.CenterOf(targets[i]);
    const Eigen::Vector3d origin_W = target_W + normal * distance;
    if (normal.isZero() || !workspace_W.contains(origin_W) ||
        map.State(origin_W) == CellState::kOccupied) {
      ++set.rejected;
      continue;
    }
    set.viewpoints.push_back(MakeViewpoint(origin_W, -normal, target_W, R_W_current));
  }
  return set;
}

// --- ROI contours ---

std::vector<CellKey> RoiContourTargets(const OccupancyMap& map,
                                       const Eigen::AlignedBox3d& sampling_box_W) {
  std::vector<CellKey> free_neighbors;
  for (const CellKey& roi : map.RoiKeys()) {
    if (!Interior(roi)) continue;
    for (const CellKey& n : OccupancyMap::Neighbors6(roi)) {
      if (Interior(n)) free_neighbors.push_back(n);
    }
  }
  OccupancyMap::Cursor cursor(map);
  std::vector<CellKey> targets;
  for (const CellKey& n : SortedUnique(free_neighbors)) {
    const std::optional<mapping::CellValue> value = cursor.Find(n);
    if (!value || value->state != CellState::kFree || value->roi_log_odds > 0.0) continue;
    if (!sampling_box_W.contains(map.CenterOf(n))) continue;
    if (HasNeighborInState(cursor, n, CellState::kUnknown)) targets.push_back(n);
  }
  return targets;
}

SampleSet SampleRoiContours(const OccupancyMap& map, const Eigen::AlignedBox3d& sampling_box_W,
                            const Eigen::AlignedBox3d& workspace_W,
                            const Eigen::Matrix3d& R_W_current, const SamplerConfig& config,
                            Rng& rng) {
  CheckSamplerConfig(config);
  SampleSet set;
  const std::vector<CellKey> targets = RoiContourTargets(map, sampling_box_W);
  set.num_targets = targets.size();
  if (targets.empty()) return set;
  for (int i = 0; i < config.num_samples; ++i) {
    ++set.drawn;
    const Eigen::Vector3d target_W = map.CenterOf(targets[rng.UniformIndex(targets.size())]);
    const double distance = rng.Uniform(config.min_distance_m, config.max_distance_m);
    const Eigen::Vector3d origin_W = target_W + RandomUnitVector(rng) * distance;
    if (!workspace_W.contains(origin_W)) {
      ++set.rejected;
      continue;
    }
    set.viewpoints.push_back(MakeViewpoint(origin_W, target_W - origin_W, target_W, R_W_current));
  }
  return set;
}

// --- Missing-surface targets ---

bool UsesMissingSurface(const completion::TrackedShape& shape) {
  return shape.active && shape.has_fit && shape.missing.enters_planning &&
         !shape.missing.missing_points_W.empty();
}

std::vector<MissingSurfaceTargets> MissingSurfaceTargetCells(
    const OccupancyMap& map, const std::vector<completion::TrackedShape>& shapes) {
  std::vector<MissingSurfaceTargets> result;
  for (size_t s = 0; s < shapes.size(); ++s) {
    if (!UsesMissingSurface(shapes[s])) continue;
    // Predicted fruit cells: the unknown cells of the missing points.
    OccupancyMap::Cursor cursor(map);
    std::vector<CellKey> fruit_cells;
    for (const Eigen::Vector3d& p_W : shapes[s].missing.missing_points_W) {
      const std::optional<CellKey> key = map.KeyOf(p_W);
      if (key && Interior(*key) && cursor.State(*key) == CellState::kUnknown) {
        fruit_cells.push_back(*key);
      }
    }
    std::vector<CellKey> candidates;
    for (const CellKey& fruit : SortedUnique(fruit_cells)) {
      for (const CellKey& n : OccupancyMap::Neighbors6(fruit)) candidates.push_back(n);
    }
    MissingSurfaceTargets entry;
    entry.shape_index = static_cast<int>(s);
    for (const CellKey& n : SortedUnique(candidates)) {
      if (cursor.State(n) == CellState::kFree) entry.targets.push_back(n);
    }
    if (!entry.targets.empty()) result.push_back(std::move(entry));
  }
  return result;
}

SampleSet SampleMissingSurface(const OccupancyMap& map,
                               const std::vector<completion::TrackedShape>& shapes,
                               const Eigen::AlignedBox3d& workspace_W,
                               const Eigen::Matrix3d& R_W_current, const SamplerConfig& config,
                               Rng& rng) {
  CheckSamplerConfig(config);
  SampleSet set;
  const std::vector<MissingSurfaceTargets> per_shape = MissingSurfaceTargetCells(map, shapes);
  for (const MissingSurfaceTargets& entry : per_shape) set.num_targets += entry.targets.size();
  if (per_shape.empty()) return set;
  for (int i = 0; i < config.num_samples; ++i) {
    ++set.drawn;
    const MissingSurfaceTargets& entry = per_shape[static_cast<size_t>(i) % per_shape.size()];
    const Eigen::Vector3d target_W =
        map.CenterOf(entry.targets[rng.UniformIndex(entry.targets.size())]);
    const double distance = rng.Uniform(config.min_distance_m, config.max_distance_m);
    const Eigen::Vector3d to_center =
        shapes[static_cast<size_t>(entry.shape_index)].missing.complete_center_W - target_W;
    const double norm = to_center.norm();
    if (norm < 1e-9) {
      ++set.rejected;
      continue;
    }
    const Eigen::Vector3d direction_W = to_center / norm;
    const Eigen::Vector3d origin_W = target_W - direction_W * distance;
    if (!workspace_W.contains(origin_W)) {
      ++set.rejected;
      continue;
    }
    set.viewpoints.push_back(MakeViewpoint(origin_W, direction_W, target_W, R_W_current));
    set.viewpoints.back().shape_index = entry.shape_index;
    set.shape_indices.push_back(entry.shape_index);
  }
  return set;
}

}  // namespace nbv::planning
