#pragma once

// OctoMap's key space as OccupancyMap uses it, for occupancy_map.cc and the other internal headers
// (which take OctoMap's key type from here). For core/mapping only: OctoMap's types stay out of
// the public header.

// octomap/OcTreeKey.h uses size_t, uint16_t and std::vector without including their headers.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "core/mapping/occupancy_map.h"

namespace nbv::mapping::internal {

using octomap::OcTreeKey;

// OctoMap's fixed tree depth: keys have 16 bits per axis.
constexpr unsigned kTreeDepth = 16;
constexpr int kKeyCenter = 32768;  // the key of the cell [0, resolution) along an axis

inline CellKey ToCellKey(const OcTreeKey& k) { return {k[0], k[1], k[2]}; }
inline OcTreeKey ToOcTreeKey(const CellKey& k) { return OcTreeKey(k.x, k.y, k.z); }

// The centre of cell k along an axis, as OctoMap's keyToCoord computes it.
inline double CenterCoordinate(int k, double resolution_m) {
  return (k - kKeyCenter + 0.5) * resolution_m;
}

}  // namespace nbv::mapping::internal
