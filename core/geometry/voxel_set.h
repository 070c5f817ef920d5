#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nbv {

// A set of cells of the world-anchored grid of cubes with edge resolution_m: cell c = (i, j, k)
// spans [c * r, (c + 1) * r) along each axis and has its centre at (c + 0.5) * r. This is the grid
// of mapping::OccupancyMap at the same resolution (its key k is cell k - 32768 per axis), so a cell
// of a set is exactly a map cell.
//
// Stored as a dense bitset over a box of cells, the extent [min_cell, min_cell + dims): Contains
// and Insert are O(1); memory is one bit per extent cell (2.3 MB for 3 x 3 x 2 m at 1 cm). A value
// type: copies are deep.
class VoxelSet {
 public:
  using CellBox = Eigen::AlignedBox<int, 3>;

  // An empty set with an empty extent at 1 cm.
  VoxelSet();
  // An empty set whose extent is [min_cell, min_cell + dims). NBV_CHECK: resolution_m finite and
  // > 0, dims >= 0, min_cell + dims within int range, at most 2^36 extent cells.
  VoxelSet(double resolution_m, const Eigen::Vector3i& min_cell, const Eigen::Vector3i& dims);
  // The set of the given cells (duplicates allowed) with the smallest extent holding them; an
  // empty extent when cells is empty.
  static VoxelSet FromCells(double resolution_m, const std::vector<Eigen::Vector3i>& cells);

  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector3i& min_cell() const { return min_cell_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  // Number of cells in the set.
  size_t count() const { return count_; }
  bool empty() const { return count_ == 0; }

  // --- Grid geometry (any cell, inside the extent or not) ---
  // The cell containing p: floor(p / r) per axis, computed as OctoMap does (p * (1 / r)).
  // NBV_CHECK: p finite and its cell within int range.
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  Eigen::Vector3d CenterOf(const Eigen::Vector3i& cell) const {
    return (cell.cast<double>().array() + 0.5).matrix() * resolution_m_;
  }
  Eigen::AlignedBox3d BoxOf(const Eigen::Vector3i& cell) const;

  // --- Membership ---
  bool InExtent(const Eigen::Vector3i& cell) const {
    const Eigen::Vector3i local = cell - min_cell_;
    return (local.array() >= 0).all() && (local.array() < dims_.array()).all();
  }
  // False outside the extent.
  bool Contains(const Eigen::Vector3i& cell) const {
    if (!InExtent(cell)) return false;
    const Eigen::Vector3i local = cell - min_cell_;
    return (words_[WordIndex(local)] >> (local.x() & 63)) & 1u;
  }
  // Whether the cell containing p is in the set; false when p is not finite.
  bool Contains(const Eigen::Vector3d& p) const;
  // NBV_CHECK: the cell lies in the extent. Inserting a member again changes nothing.
  void Insert(const Eigen::Vector3i& cell);
  // Removes the cell if it is a member (a cell outside the extent is never one). cell_bounds()
  // keeps its extent: it stays a box holding every member, not necessarily the smallest.
  void Erase(const Eigen::Vector3i& cell);

  // --- Bounds ---
  // The world box of the extent (empty box when the extent is).
  Eigen::AlignedBox3d ExtentBox() const;
  // The smallest box of cells holding every member, corners inclusive (empty box when empty()).
  const CellBox& cell_bounds() const { return cell_bounds_; }
  // The world box of cell_bounds() (empty box when empty()).
  Eigen::AlignedBox3d Bounds() const;

  // --- Enumeration ---
  // Every member, x fastest, then y, then z.
  std::vector<Eigen::Vector3i> Cells() const;
  // Calls visit(cell) for the members in the closed cell range [lo, hi] (clipped to the extent; an
  // empty range when lo > hi along an axis), x fastest, then y, then z, and stops at the first for
  // which visit returns true. Returns whether one did. Scans 64 cells per word along x.
  template <typename Visit>
  bool AnyInRange(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, Visit&& visit) const;

  // The members with at least min_neighbors members among their 26 neighbours (all members when
  // min_neighbors <= 0), on the same extent: a speckle filter for isolated cells.
  VoxelSet WithMinNeighbors(int min_neighbors) const;
  // The set at 2^shift times the resolution whose cells hold a member (cell c maps to c >> shift
  // on each axis, the coarse cell containing it), with the extent of cell_bounds() so mapped.
  // NBV_CHECK: 0 <= shift <= 16.
  VoxelSet Coarsened(int shift) const;

 private:
  // Calls visit(index, w, y, z, bits) for every non-zero word of the rows of cell_bounds(): its
  // index in words_, its position w in its row, the row's local y and z, and the word.
  template <typename Visit>
  void ForEachMemberWord(Visit&& visit) const;

  // Sets the bit of the cell at `local` (relative to min_cell, inside the extent); whether it was
  // clear. Counts the new member; the bounds are the caller's.
  bool SetBit(const Eigen::Vector3i& local) {
    std::uint64_t& word = words_[WordIndex(local)];
    const std::uint64_t bit = std::uint64_t{1} << (local.x() & 63);
    if ((word & bit) != 0) return false;
    word |= bit;
    ++count_;
    return true;
  }

  size_t WordIndex(const Eigen::Vector3i& local) const {
    return (static_cast<size_t>(local.z()) * static_cast<size_t>(dims_.y()) +
            static_cast<size_t>(local.y())) *
               words_per_row_ +
           static_cast<size_t>(local.x() >> 6);
  }

  double resolution_m_ = 0.01;
  double inv_resolution_ = 100.0;
  Eigen::Vector3i min_cell_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  size_t words_per_row_ = 0;  // each row (fixed y, z) starts at a word
  std::vector<std::uint64_t> words_;
  size_t count_ = 0;
  CellBox cell_bounds_;  // empty while count_ == 0
};

template <typename Visit>
bool VoxelSet::AnyInRange(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                          Visit&& visit) const {
  if (count_ == 0) return false;
  const Eigen::Vector3i a = lo.cwiseMax(cell_bounds_.min()) - min_cell_;
  const Eigen::Vector3i b = hi.cwiseMin(cell_bounds_.max()) - min_cell_;
  if ((a.array() > b.array()).any()) return false;
  const int w_first = a.x() >> 6;
  const int w_last = b.x() >> 6;
  const std::uint64_t first_mask = ~std::uint64_t{0} << (a.x() & 63);
  const std::uint64_t last_mask = ~std::uint64_t{0} >> (63 - (b.x() & 63));
  Eigen::Vector3i cell;
  for (int z = a.z(); z <= b.z(); ++z) {
    cell.z() = min_cell_.z() + z;
    for (int y = a.y(); y <= b.y(); ++y) {
      const std::uint64_t* row = words_.data() + WordIndex(Eigen::Vector3i(0, y, z));
      cell.y() = min_cell_.y() + y;
      for (int w = w_first; w <= w_last; ++w) {
        std::uint64_t bits = row[w];
        if (w == w_first) bits &= first_mask;
        if (w == w_last) bits &= last_mask;
        while (bits != 0) {
          const int bit = __builtin_ctzll(bits);
          cell.x() = min_cell_.x() + w * 64 + bit;
          if (visit(static_cast<const Eigen::Vector3i&>(cell))) return true;
          bits &= bits - 1;
        }
      }
    }
  }
  return false;
}

}  // namespace nbv
