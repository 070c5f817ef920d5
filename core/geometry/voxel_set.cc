#include "core/geometry/voxel_set.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "core/common/check.h"

namespace nbv {
namespace {

constexpr std::int64_t kMaxExtentCells = std::int64_t{1} << 36;

}  // namespace

VoxelSet::VoxelSet() = default;

VoxelSet::VoxelSet(double resolution_m, const Eigen::Vector3i& min_cell,
                   const Eigen::Vector3i& dims)
    : resolution_m_(resolution_m),
      inv_resolution_(1.0 / resolution_m),
      min_cell_(min_cell),
      dims_(dims) {
  NBV_CHECK_MSG(std::isfinite(resolution_m) && resolution_m > 0.0,
                "VoxelSet: resolution_m must be finite and > 0");
  NBV_CHECK_MSG((dims.array() >= 0).all(), "VoxelSet: dims must be >= 0");
  std::int64_t num_cells = 1;
  for (int i = 0; i < 3; ++i) {
    NBV_CHECK_MSG(std::int64_t{min_cell[i]} + dims[i] <= std::numeric_limits<int>::max(),
                  "VoxelSet: min_cell + dims exceeds the int range");
    num_cells *= dims[i];
    NBV_CHECK_MSG(num_cells <= kMaxExtentCells, "VoxelSet: more than 2^36 extent cells");
  }
  words_per_row_ = static_cast<size_t>((dims.x() + 63) / 64);
  words_.assign(words_per_row_ * static_cast<size_t>(dims.y()) * static_cast<size_t>(dims.z()), 0);
}

VoxelSet VoxelSet::FromCells(double resolution_m, const std::vector<Eigen::Vector3i>& cells) {
  if (cells.empty())
    return VoxelSet(resolution_m, Eigen::Vector3i::Zero(), Eigen::Vector3i::Zero());
  Eigen::Vector3i lo = cells.front();
  Eigen::Vector3i hi = cells.front();
  for (const Eigen::Vector3i& c : cells) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  Eigen::Vector3i dims;
  for (int i = 0; i < 3; ++i) {
    const std::int64_t extent = std::int64_t{hi[i]} - lo[i] + 1;
    NBV_CHECK_MSG(extent <= std::numeric_limits<int>::max(), "VoxelSet: cells span too far");
    dims[i] = static_cast<int>(extent);
  }
  VoxelSet set(resolution_m, lo, dims);
  for (const Eigen::Vector3i& c : cells) set.Insert(c);
  return set;
}

Eigen::Vector3i VoxelSet::CellOf(const Eigen::Vector3d& p) const {
  Eigen::Vector3i cell;
  for (int i = 0; i < 3; ++i) {
    const double f = std::floor(p[i] * inv_resolution_);
    NBV_CHECK_MSG(std::isfinite(f) && f >= std::numeric_limits<int>::min() &&
                      f <= std::numeric_limits<int>::max(),
                  "VoxelSet::CellOf: point not finite or its cell outside the int range");
    cell[i] = static_cast<int>(f);
  }
  return cell;
}

Eigen::AlignedBox3d VoxelSet::BoxOf(const Eigen::Vector3i& cell) const {
  const Eigen::Vector3d lo = cell.cast<double>() * resolution_m_;
  return Eigen::AlignedBox3d(lo, lo + Eigen::Vector3d::Constant(resolution_m_));
}

bool VoxelSet::Contains(const Eigen::Vector3d& p) const {
  Eigen::Vector3i cell;
  for (int i = 0; i < 3; ++i) {
    const double f = std::floor(p[i] * inv_resolution_);
    // Outside [min_cell, min_cell + dims) is outside the set; this also rejects NaN.
    if (!(f >= min_cell_[i] && f < static_cast<double>(min_cell_[i]) + dims_[i])) return false;
    cell[i] = static_cast<int>(f);
  }
  return Contains(cell);
}

void VoxelSet::Insert(const Eigen::Vector3i& cell) {
  NBV_CHECK_MSG(InExtent(cell), "VoxelSet::Insert: cell outside the extent");
  const Eigen::Vector3i local = cell - min_cell_;
  std::uint64_t& word = words_[WordIndex(local)];
  const std::uint64_t bit = std::uint64_t{1} << (local.x() & 63);
  if ((word & bit) != 0) return;
  word |= bit;
  ++count_;
  cell_bounds_.extend(cell);
}

void VoxelSet::Erase(const Eigen::Vector3i& cell) {
  if (!InExtent(cell)) return;
  const Eigen::Vector3i local = cell - min_cell_;
  std::uint64_t& word = words_[WordIndex(local)];
  const std::uint64_t bit = std::uint64_t{1} << (local.x() & 63);
  if ((word & bit) == 0) return;
  word &= ~bit;
  --count_;
}

Eigen::AlignedBox3d VoxelSet::ExtentBox() const {
  if ((dims_.array() == 0).any()) return Eigen::AlignedBox3d();
  return Eigen::AlignedBox3d(min_cell_.cast<double>() * resolution_m_,
                             (min_cell_ + dims_).cast<double>() * resolution_m_);
}

Eigen::AlignedBox3d VoxelSet::Bounds() const {
  if (count_ == 0) return Eigen::AlignedBox3d();
  return Eigen::AlignedBox3d(
      cell_bounds_.min().cast<double>() * resolution_m_,
      (cell_bounds_.max().array() + 1).cast<double>().matrix() * resolution_m_);
}

std::vector<Eigen::Vector3i> VoxelSet::Cells() const {
  std::vector<Eigen::Vector3i> cells;
  cells.reserve(count_);
  AnyInRange(min_cell_, min_cell_ + dims_ - Eigen::Vector3i::Ones(),
             [&cells](const Eigen::Vector3i& c) {
               cells.push_back(c);
               return false;
             });
  return cells;
}

VoxelSet VoxelSet::WithMinNeighbors(int min_neighbors) const {
  if (min_neighbors <= 0) return *this;
  VoxelSet kept(resolution_m_, min_cell_, dims_);
  for (const Eigen::Vector3i& cell : Cells()) {
    int neighbors = 0;
    for (int dz = -1; dz <= 1 && neighbors < min_neighbors; ++dz) {
      for (int dy = -1; dy <= 1 && neighbors < min_neighbors; ++dy) {
        for (int dx = -1; dx <= 1 && neighbors < min_neighbors; ++dx) {
          if ((dx | dy | dz) == 0) continue;
          neighbors += Contains(Eigen::Vector3i(cell + Eigen::Vector3i(dx, dy, dz))) ? 1 : 0;
        }
      }
    }
    if (neighbors >= min_neighbors) kept.Insert(cell);
  }
  return kept;
}

}  // namespace nbv
