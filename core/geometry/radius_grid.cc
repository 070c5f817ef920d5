#include "core/geometry/radius_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/common/check.h"
#include "core/common/radix_sort.h"

namespace nbv {
namespace {

// Cell coordinates are clamped to 21 bits per axis and packed x | y | z with z lowest, so that the
// three cells of a column (x, y, z - 1 .. z + 1) are consecutive keys. Clamping keeps neighbouring
// cells neighbouring (it is monotone and never increases a coordinate difference), so only the
// speed, never the result, suffers for points more than 2^20 cells from the origin.
constexpr int64_t kBits = 21;
constexpr int64_t kOffset = int64_t{1} << (kBits - 1);
constexpr int64_t kMax = (int64_t{1} << kBits) - 1;

int64_t CellCoordinate(double value, double inverse_cell) {
  const double c = std::floor(value * inverse_cell) + static_cast<double>(kOffset);
  // Clamp in double before converting, so that huge values never overflow. The interior 1..kMax-1
  // leaves room for the -1 / +1 neighbour coordinates.
  return static_cast<int64_t>(std::clamp(c, 1.0, static_cast<double>(kMax - 1)));
}

uint64_t Key(int64_t x, int64_t y, int64_t z) {
  return (static_cast<uint64_t>(x) << (2 * kBits)) | (static_cast<uint64_t>(y) << kBits) |
         static_cast<uint64_t>(z);
}

// The cell coordinate along `axis` (0: x, 1: y, 2: z) of a Key.
uint64_t KeyCoordinate(uint64_t key, int axis) {
  return key >> (kBits * (2 - axis)) & ((uint64_t{1} << kBits) - 1);
}

// Sorts the (key, index) pairs, given in index order, ascending, as std::sort does. For many
// points whose cells span fewer than 2^16 along each axis, the keys relative to the lowest cell fit
// in 48 bits, and the indices' stable order by them (RadixOrder48) is that order; otherwise (and
// below a few thousand points, where the radix passes' 4096 counts each cost more) std::sort.
void SortByKey(std::vector<std::pair<uint64_t, uint32_t>>* keyed) {
  constexpr size_t kRadixMinPoints = 8192;
  const size_t n = keyed->size();
  uint64_t lo[3] = {kMax, kMax, kMax}, hi[3] = {0, 0, 0};
  bool fits = n >= kRadixMinPoints;
  for (size_t i = 0; i < n && fits; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const uint64_t c = KeyCoordinate((*keyed)[i].first, axis);
      lo[axis] = std::min(lo[axis], c);
      hi[axis] = std::max(hi[axis], c);
    }
  }
  for (int axis = 0; axis < 3 && fits; ++axis) fits = hi[axis] - lo[axis] < (uint64_t{1} << 16);
  if (!fits) {
    std::sort(keyed->begin(), keyed->end());
    return;
  }
  std::vector<uint64_t> relative(n);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t k = (*keyed)[i].first;
    relative[i] = (KeyCoordinate(k, 0) - lo[0]) << 32 | (KeyCoordinate(k, 1) - lo[1]) << 16 |
                  (KeyCoordinate(k, 2) - lo[2]);
  }
  const std::vector<uint32_t> order = RadixOrder48(relative);
  std::vector<std::pair<uint64_t, uint32_t>> sorted(n);
  for (size_t k = 0; k < n; ++k) sorted[k] = (*keyed)[order[k]];
  keyed->swap(sorted);
}

}  // namespace

RadiusGrid::RadiusGrid(const std::vector<Eigen::Vector3d>& points, double radius)
    : radius_(radius), squared_radius_(radius * radius), inverse_cell_(1.0 / radius) {
  NBV_CHECK_MSG(radius > 0.0 && std::isfinite(radius), "RadiusGrid radius must be finite and > 0");
  NBV_CHECK_MSG(points.size() < std::numeric_limits<uint32_t>::max(), "too many points");
  std::vector<std::pair<uint64_t, uint32_t>> keyed(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    NBV_CHECK_MSG(p.allFinite(), "RadiusGrid points must be finite");
    keyed[i] = {Key(CellCoordinate(p.x(), inverse_cell_), CellCoordinate(p.y(), inverse_cell_),
                    CellCoordinate(p.z(), inverse_cell_)),
                static_cast<uint32_t>(i)};
  }
  SortByKey(&keyed);

  const size_t n = keyed.size();
  sorted_points_.resize(n);
  index_of_.resize(n);
  position_of_.resize(n);
  cell_at_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      cell_keys_.push_back(keyed[k].first);
      cell_begin_.push_back(static_cast<uint32_t>(k));
    }
    const uint32_t i = keyed[k].second;
    sorted_points_[k] = points[i];
    index_of_[k] = i;
    position_of_[i] = static_cast<uint32_t>(k);
    cell_at_[k] = static_cast<uint32_t>(cell_keys_.size() - 1);
  }
  cell_begin_.push_back(static_cast<uint32_t>(n));

  // Runs: for each of the 3 x 3 columns around a cell, the sorted positions of the cells
  // (x + dx, y + dy, z - 1 .. z + 1), which are consecutive in key order. A column's keys are the
  // cell's key plus a constant, so over the cells in key order each column's bounds only move
  // forward: nine merge-like sweeps instead of a binary search per cell and column.
  runs_.resize(cell_keys_.size());
  const size_t num_cells = cell_keys_.size();
  int run = 0;
  for (int64_t dx = -1; dx <= 1; ++dx) {
    for (int64_t dy = -1; dy <= 1; ++dy, ++run) {
      // Key(x + dx, y + dy, z) - Key(x, y, z), as unsigned wrap-around arithmetic; the clamped
      // coordinates keep every neighbour coordinate in range, so no field borrows from the next.
      const uint64_t offset =
          (static_cast<uint64_t>(dx) << (2 * kBits)) + (static_cast<uint64_t>(dy) << kBits);
      size_t lo = 0;
      size_t hi = 0;
      for (size_t c = 0; c < num_cells; ++c) {
        const uint64_t first = cell_keys_[c] + offset - 1;
        const uint64_t last = cell_keys_[c] + offset + 1;
        while (lo < num_cells && cell_keys_[lo] < first) ++lo;
        if (hi < lo) hi = lo;
        while (hi < num_cells && cell_keys_[hi] <= last) ++hi;
        runs_[c][2 * run] = cell_begin_[lo];
        runs_[c][2 * run + 1] = cell_begin_[hi];
      }
    }
  }
}

void RadiusGrid::Neighbours(size_t i, std::vector<size_t>* indices) const {
  NBV_CHECK(i < size());
  HitsFrom(position_of_[i], 0, indices, [this](uint32_t j) { return index_of_[j]; });
}

bool RadiusGrid::AnyWithin(const Eigen::Vector3d& query, double max_distance) const {
  NBV_CHECK_MSG(query.allFinite(), "RadiusGrid::AnyWithin needs a finite query");
  NBV_CHECK_MSG(max_distance >= 0.0 && max_distance < radius_,
                "RadiusGrid::AnyWithin needs 0 <= max_distance < radius");
  if (cell_keys_.empty()) return false;
  const double squared_max = max_distance * max_distance;
  const int64_t x = CellCoordinate(query.x(), inverse_cell_);
  const int64_t y = CellCoordinate(query.y(), inverse_cell_);
  const int64_t z = CellCoordinate(query.z(), inverse_cell_);
  for (int64_t dx = -1; dx <= 1; ++dx) {
    for (int64_t dy = -1; dy <= 1; ++dy) {
      // The column's cells (x + dx, y + dy, z - 1 .. z + 1) are consecutive keys.
      const auto first =
          std::lower_bound(cell_keys_.begin(), cell_keys_.end(), Key(x + dx, y + dy, z - 1));
      const auto last = std::upper_bound(first, cell_keys_.end(), Key(x + dx, y + dy, z + 1));
      const uint32_t begin = cell_begin_[first - cell_keys_.begin()];
      const uint32_t end = cell_begin_[last - cell_keys_.begin()];
      for (uint32_t j = begin; j < end; ++j) {
        if ((sorted_points_[j] - query).squaredNorm() <= squared_max) return true;
      }
    }
  }
  return false;
}

}  // namespace nbv
