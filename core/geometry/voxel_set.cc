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
  // Without Insert's checks and bounds updates: every cell lies in the extent, and the members'
  // bounds are the extent itself.
  for (const Eigen::Vector3i& c : cells) set.SetBit(c - lo);
  set.cell_bounds_ = CellBox(lo, hi);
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
  if (SetBit(cell - min_cell_)) cell_bounds_.extend(cell);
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

namespace {

// A count per bit position of a word, bit-sliced: bit[i] holds bit i of the 64 counts. Five
// bits count up to 31, enough for 26 neighbours.
struct BitCounts {
  std::uint64_t bit[5] = {0, 0, 0, 0, 0};

  // Adds 1 at the positions set in v.
  void Add(std::uint64_t v) {
    for (int i = 0; i < 5 && v != 0; ++i) {
      const std::uint64_t carry = bit[i] & v;
      bit[i] ^= v;
      v = carry;
    }
  }
  // The positions whose count is at least k (0 <= k <= 31): compared from the top bit down.
  std::uint64_t AtLeast(int k) const {
    std::uint64_t greater = 0;
    std::uint64_t equal = ~std::uint64_t{0};
    for (int i = 4; i >= 0; --i) {
      if ((k >> i) & 1) {
        equal &= bit[i];
      } else {
        greater |= equal & bit[i];
        equal &= ~bit[i];
      }
    }
    return greater | equal;
  }
};

}  // namespace

template <typename Visit>
void VoxelSet::ForEachMemberWord(Visit&& visit) const {
  if (count_ == 0) return;
  const Eigen::Vector3i a = cell_bounds_.min() - min_cell_;
  const Eigen::Vector3i b = cell_bounds_.max() - min_cell_;
  for (int z = a.z(); z <= b.z(); ++z) {
    for (int y = a.y(); y <= b.y(); ++y) {
      const size_t row_start = WordIndex(Eigen::Vector3i(0, y, z));
      for (int w = a.x() >> 6; w <= b.x() >> 6; ++w) {
        const size_t index = row_start + static_cast<size_t>(w);
        if (words_[index] != 0) visit(index, w, y, z, words_[index]);
      }
    }
  }
}

// Word-parallel: the 26 neighbours of the 64 cells of a word are the words of the 3 x 3 rows
// around it (same x), each shifted by one cell either way (with the bit carried over from the
// adjacent word) and, for the 8 rows other than its own, unshifted; their counts are summed
// bit-sliced. The same set as counting each member's neighbours one by one, at a small fraction
// of the cost (a map collision snapshot of every view filters its occupied cells so).
VoxelSet VoxelSet::WithMinNeighbors(int min_neighbors) const {
  if (min_neighbors <= 0) return *this;
  VoxelSet kept(resolution_m_, min_cell_, dims_);
  if (min_neighbors > 26) return kept;
  ForEachMemberWord([&](size_t index, int w, int y, int z, std::uint64_t self) {
    BitCounts counts;
    std::uint64_t any = 0;  // at least one neighbour: the counts are not needed
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = y + dy;
        const int zz = z + dz;
        if (yy < 0 || yy >= dims_.y() || zz < 0 || zz >= dims_.z()) continue;
        const std::uint64_t* row = words_.data() + WordIndex(Eigen::Vector3i(0, yy, zz));
        const size_t wu = static_cast<size_t>(w);
        const std::uint64_t mid = row[wu];
        const std::uint64_t before = wu > 0 ? row[wu - 1] : 0;
        const std::uint64_t after = wu + 1 < words_per_row_ ? row[wu + 1] : 0;
        const std::uint64_t left = (mid << 1) | (before >> 63);  // the neighbour at x - 1
        const std::uint64_t right = (mid >> 1) | (after << 63);  // at x + 1
        const std::uint64_t centre = (dy != 0 || dz != 0) ? mid : 0;
        if (min_neighbors == 1) {
          any |= left | right | centre;
        } else {
          counts.Add(left);
          counts.Add(right);
          counts.Add(centre);
        }
      }
    }
    const std::uint64_t bits = self & (min_neighbors == 1 ? any : counts.AtLeast(min_neighbors));
    if (bits == 0) return;
    kept.words_[index] = bits;
    kept.count_ += static_cast<size_t>(__builtin_popcountll(bits));
    const int x0 = min_cell_.x() + w * 64;
    const int cy = min_cell_.y() + y;
    const int cz = min_cell_.z() + z;
    kept.cell_bounds_.extend(Eigen::Vector3i(x0 + __builtin_ctzll(bits), cy, cz));
    kept.cell_bounds_.extend(Eigen::Vector3i(x0 + 63 - __builtin_clzll(bits), cy, cz));
  });
  return kept;
}

VoxelSet VoxelSet::Coarsened(int shift) const {
  NBV_CHECK_MSG(shift >= 0 && shift <= 16, "VoxelSet::Coarsened: shift must be in [0, 16]");
  const double resolution_m = resolution_m_ * static_cast<double>(1 << shift);
  if (count_ == 0) return VoxelSet(resolution_m, Eigen::Vector3i::Zero(), Eigen::Vector3i::Zero());
  // >> rounds towards minus infinity on negative cells too: the containing coarse cell.
  auto coarse = [shift](const Eigen::Vector3i& c) {
    return Eigen::Vector3i(c.x() >> shift, c.y() >> shift, c.z() >> shift);
  };
  const Eigen::Vector3i lo = coarse(cell_bounds_.min());
  const Eigen::Vector3i hi = coarse(cell_bounds_.max());
  VoxelSet out(resolution_m, lo, hi - lo + Eigen::Vector3i::Ones());
  // One insertion per coarse cell and row: the other bits of a coarse cell are skipped.
  const int cell_size = 1 << shift;
  ForEachMemberWord([&](size_t, int w, int y, int z, std::uint64_t bits) {
    const int cy = (min_cell_.y() + y) >> shift;
    const int cz = (min_cell_.z() + z) >> shift;
    const int x0 = min_cell_.x() + w * 64;
    while (bits != 0) {
      const int cx = (x0 + __builtin_ctzll(bits)) >> shift;
      out.Insert(Eigen::Vector3i(cx, cy, cz));
      const int next = (cx + 1) * cell_size - x0;  // the next coarse cell's first bit
      bits = next >= 64 ? 0 : bits & (~std::uint64_t{0} << next);
    }
  });
  return out;
}

}  // namespace nbv
