#pragma once

// The ray walk of OccupancyMap::Insert (occupancy_map.cc). For core/mapping only.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <octomap/octomap_types.h>

#include "core/common/check.h"
#include "core/mapping/internal/keys.h"
#include "core/mapping/internal/morton.h"

namespace nbv::mapping::internal {

// Where a ray's 3D DDA (Amanatides & Woo) starts, as OctoMap's computeRayKeys sets it up for the
// segment from origin to the centre of cell end_key: per axis the direction of the steps (+1, -1,
// 0), the ray parameter at which the walk leaves the origin cell and the parameter per cell,
// with the same float and double arithmetic, so that ties (rays through cell edges) break the
// same way; and the segment's length, where the walk stops should it miss the end cell (rounding).
struct RayStart {
  int step[3];
  double t_max[3];
  double t_delta[3];
  float length;
};

inline RayStart StartRay(const octomap::point3d& origin, const OcTreeKey& origin_key,
                         const OcTreeKey& end_key, double resolution_m) {
  const octomap::point3d end(static_cast<float>(CenterCoordinate(end_key[0], resolution_m)),
                             static_cast<float>(CenterCoordinate(end_key[1], resolution_m)),
                             static_cast<float>(CenterCoordinate(end_key[2], resolution_m)));
  octomap::point3d direction = end - origin;
  RayStart r;
  r.length = static_cast<float>(direction.norm());
  direction /= r.length;
  for (unsigned axis = 0; axis < 3; ++axis) {
    r.step[axis] = direction(axis) > 0.0 ? 1 : (direction(axis) < 0.0 ? -1 : 0);
    if (r.step[axis] != 0) {
      const double border = CenterCoordinate(origin_key[axis], resolution_m) +
                            static_cast<float>(r.step[axis] * resolution_m * 0.5);
      r.t_max[axis] = (border - origin(axis)) / direction(axis);
      r.t_delta[axis] = resolution_m / std::fabs(direction(axis));
    } else {
      r.t_max[axis] = std::numeric_limits<double>::max();
      r.t_delta[axis] = std::numeric_limits<double>::max();
    }
  }
  return r;
}

// Calls visit(key) for exactly the cells that OctoMap's computeRayKeys lists for the segment from
// origin to the centre of cell end_key, in the same order: the origin cell (included) up to the
// end cell (excluded). It skips OctoMap's intermediate key buffer. origin_key must be the key of
// origin (its float coordinates).
template <typename Visit>
void TraceRay(const octomap::point3d& origin, const OcTreeKey& origin_key, const OcTreeKey& end_key,
              double resolution_m, Visit&& visit) {
  if (origin_key == end_key) return;
  const RayStart r = StartRay(origin, origin_key, end_key, resolution_m);
  // Scalars rather than arrays indexed by the axis keep the loop in registers.
  double tx = r.t_max[0], ty = r.t_max[1], tz = r.t_max[2];
  const double dx = r.t_delta[0], dy = r.t_delta[1], dz = r.t_delta[2];
  const float length = r.length;
  OcTreeKey key = origin_key;
  visit(key);
  while (true) {
    if (tx < ty) {
      if (tx < tz) {
        key[0] = static_cast<octomap::key_type>(key[0] + r.step[0]);
        tx += dx;
      } else {
        key[2] = static_cast<octomap::key_type>(key[2] + r.step[2]);
        tz += dz;
      }
    } else if (ty < tz) {
      key[1] = static_cast<octomap::key_type>(key[1] + r.step[1]);
      ty += dy;
    } else {
      key[2] = static_cast<octomap::key_type>(key[2] + r.step[2]);
      tz += dz;
    }
    if (key == end_key) return;
    // Past the end without meeting its cell (rounding): stop, as OctoMap does.
    if (std::min({tx, ty, tz}) > length) return;
    visit(key);
  }
}

// The most cells TraceRay visits from origin_key to end_key: per axis the walk steps at most
// |end - origin| + 2 times (it steps along an axis only while that axis' ray parameter is at most
// the segment's length, which is at most |end - origin| + 1/2 cells along it), plus the origin
// cell; a margin on top for the rounding of the parameters.
inline std::uint64_t MaxRayCells(const OcTreeKey& origin_key, const OcTreeKey& end_key) {
  std::uint64_t n = 16;
  for (int axis = 0; axis < 3; ++axis) {
    n += static_cast<std::uint64_t>(std::abs(int{end_key[axis]} - int{origin_key[axis]}));
  }
  return n;
}

// A key packed into one word, x in bits 0-15, y in 16-31, z in 32-47: a step of one cell along
// an axis adds one constant, as long as no field leaves 0..65535.
inline std::uint64_t PackKey(const OcTreeKey& k) {
  return std::uint64_t{k[0]} | std::uint64_t{k[1]} << 16 | std::uint64_t{k[2]} << 32;
}
inline OcTreeKey UnpackKey(std::uint64_t p) {
  return OcTreeKey(static_cast<octomap::key_type>(p & 0xffff),
                   static_cast<octomap::key_type>(p >> 16 & 0xffff),
                   static_cast<octomap::key_type>(p >> 32 & 0xffff));
}

// The state MarkRay works on: a visited-cell bitset over a box of keys (bit index = x + y *
// stride[1] + z * stride[2] relative to the box) and the lists it appends to.
struct RayMarks {
  std::uint64_t* words;    // the bitset
  std::uint64_t num_bits;  // the bits of the box
  std::int64_t stride[3];  // the bit index change of one cell along each axis
  std::uint64_t* cells;    // the next slot of the list of newly marked cells (packed keys)
  std::uint64_t* dirty;    // the next slot of the list of words that were zero
  OcTreeKey lo;            // the box's lowest key (bit index 0), for checks in debug builds
};

// TraceRay's walk from origin_key (bit index origin_index) to end_key, in one loop without calls
// that keeps its state in registers: each cell whose bit was clear gets it set and its packed key
// appended to marks->cells, and the index of its word to marks->dirty if the word was zero. Both
// lists need room for MaxRayCells(origin_key, end_key) more words. *last is set to the packed key
// of the walk's last cell (each axis moves one way only, so the walk's cells lie in the box of
// origin_key and *last). Returns false, having marked the cells before it, at the first cell
// outside the bitset: a ray stays in the box of its ends grown by one cell, so a caller whose box
// holds that never sees it, and then the keys and bit indices agree at every step.
[[gnu::always_inline]] inline bool MarkRay(const octomap::point3d& origin,
                                           const OcTreeKey& origin_key, std::uint64_t origin_index,
                                           const OcTreeKey& end_key, double resolution_m,
                                           RayMarks* marks, std::uint64_t* last) {
  *last = PackKey(origin_key);
  if (origin_key == end_key) return true;
  const RayStart r = StartRay(origin, origin_key, end_key, resolution_m);
  double tx = r.t_max[0], ty = r.t_max[1], tz = r.t_max[2];
  const double dx = r.t_delta[0], dy = r.t_delta[1], dz = r.t_delta[2];
  const double length = r.length;
  // Per axis, the change of the packed key and of the bit index in one step. The key step shifts
  // the step converted to unsigned (-1 becomes all ones): shifting a negative int is undefined
  // before C++20.
  auto key_step = [&](int axis) { return static_cast<std::uint64_t>(r.step[axis]) << (16 * axis); };
  const std::uint64_t kx = key_step(0), ky = key_step(1), kz = key_step(2);
  const std::uint64_t ix = static_cast<std::uint64_t>(r.step[0] * marks->stride[0]);
  const std::uint64_t iy = static_cast<std::uint64_t>(r.step[1] * marks->stride[1]);
  const std::uint64_t iz = static_cast<std::uint64_t>(r.step[2] * marks->stride[2]);
  const std::uint64_t end = PackKey(end_key);
  std::uint64_t* const words = marks->words;
  const std::uint64_t num_bits = marks->num_bits;
  std::uint64_t* cells = marks->cells;
  std::uint64_t* dirty = marks->dirty;
  std::uint64_t key = *last;
  std::uint64_t i = origin_index;
  std::uint64_t last_step = 0;
  // One step along an axis: its ray parameter, the key and the bit index move on.
  auto advance = [&](double& t, double t_delta, std::uint64_t key_step, std::uint64_t index_step) {
    t += t_delta;
    key += key_step;
    i += index_step;
    last_step = key_step;
  };
  bool inside = true;
  while (true) {
    if (i >= num_bits) {
      inside = false;
      break;
    }
    NBV_DCHECK(i == ((key >> 32) - marks->lo[2]) * static_cast<std::uint64_t>(marks->stride[2]) +
                        ((key >> 16 & 0xffff) - marks->lo[1]) *
                            static_cast<std::uint64_t>(marks->stride[1]) +
                        ((key & 0xffff) - marks->lo[0]));
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    std::uint64_t& word = words[i >> 6];
    if ((word & bit) == 0) {
      if (word == 0) *dirty++ = i >> 6;
      word |= bit;
      *cells++ = key;
    }
    // TraceRay's choice of axis, ties included.
    if (tx < ty) {
      if (tx < tz) {
        advance(tx, dx, kx, ix);
      } else {
        advance(tz, dz, kz, iz);
      }
    } else if (ty < tz) {
      advance(ty, dy, ky, iy);
    } else {
      advance(tz, dz, kz, iz);
    }
    if (key == end) break;
    if (std::min({tx, ty, tz}) > length) break;
  }
  marks->cells = cells;
  marks->dirty = dirty;
  *last = key - last_step;
  return inside;
}

}  // namespace nbv::mapping::internal
