#pragma once

// The scratch of one OccupancyMap::Insert (occupancy_map.cc): the key box of its rays and the set
// of cells it has touched. For core/mapping only.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <memory>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/mapping/internal/keys.h"
#include "core/mapping/internal/morton.h"

namespace nbv::mapping::internal {

// The visited-cell bitset of one insertion is used while the box around its rays holds at most
// this many cells (32 MiB); beyond that (max_range_m of many metres) a hash set takes over.
constexpr std::uint64_t kMaxVisitedBits = std::uint64_t{1} << 28;

// Room handed out ahead in the insertion's lists grows them by what is asked plus this many
// words, not by doubling their size: resize zero-fills, so memory it reaches is resident, while a
// vector's spare capacity is not until written.
constexpr size_t kRoomSlack = size_t{1} << 16;

// An inclusive box of keys, empty until extended.
struct KeyBox {
  OcTreeKey lo{65535, 65535, 65535};
  OcTreeKey hi{0, 0, 0};
  bool empty = true;

  void Extend(const OcTreeKey& k) {
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = std::min(lo[axis], k[axis]);
      hi[axis] = std::max(hi[axis], k[axis]);
    }
    empty = false;
  }
  void Extend(const KeyBox& other) {
    if (other.empty) return;
    Extend(other.lo);
    Extend(other.hi);
  }
  // One more cell on every side, within the key space.
  KeyBox Grown() const {
    KeyBox grown = *this;
    for (int axis = 0; axis < 3; ++axis) {
      grown.lo[axis] = static_cast<octomap::key_type>(std::max(int{lo[axis]} - 1, 0));
      grown.hi[axis] = static_cast<octomap::key_type>(std::min(int{hi[axis]} + 1, 65535));
    }
    return grown;
  }
};

// The set of cells an insertion has touched: a bitset over the key box of its rays, with a hash
// set for anything outside (or for boxes too large for the bitset).
//
// The bitset lives in calloc'ed memory, which the system hands out as untouched zero pages, and
// is cleared word by word after use (the words an insertion dirtied are listed): zero-filling the
// whole box for every insertion (up to 32 MiB at a 3 m range) cost more than the insertion's
// rays, and committed every page of the box.
class VisitedCells {
 public:
  VisitedCells() = default;
  VisitedCells(const VisitedCells&) = delete;
  VisitedCells& operator=(const VisitedCells&) = delete;
  // A move takes the memory (and the dirty words still to clear); the source is left empty.
  VisitedCells(VisitedCells&& other) noexcept { *this = std::move(other); }
  VisitedCells& operator=(VisitedCells&& other) noexcept {
    if (this == &other) return *this;
    lo_ = other.lo_;
    std::copy(std::begin(other.dims_), std::end(other.dims_), std::begin(dims_));
    use_bits_ = std::exchange(other.use_bits_, false);
    bits_ = std::move(other.bits_);
    capacity_words_ = std::exchange(other.capacity_words_, 0);
    dirty_words_ = std::move(other.dirty_words_);
    num_dirty_ = std::exchange(other.num_dirty_, 0);
    overflow_ = std::move(other.overflow_);
    return *this;
  }

  void Reset(const KeyBox& box) {
    NBV_DCHECK(!box.empty);
    for (size_t k = 0; k < num_dirty_; ++k) bits_[dirty_words_[k]] = 0;
    num_dirty_ = 0;
    overflow_.clear();
    lo_ = box.lo;
    for (int axis = 0; axis < 3; ++axis) {
      dims_[axis] = std::uint64_t{box.hi[axis]} - box.lo[axis] + 1;
    }
    const std::uint64_t cells = dims_[0] * dims_[1] * dims_[2];
    use_bits_ = cells <= kMaxVisitedBits;
    if (!use_bits_) return;
    const std::uint64_t words = (cells + 63) / 64;
    if (words > capacity_words_) {
      bits_.reset(static_cast<std::uint64_t*>(std::calloc(words, sizeof(std::uint64_t))));
      NBV_CHECK_MSG(bits_ != nullptr, "out of memory allocating an insertion's visited cells");
      capacity_words_ = words;
    }
  }

  // Whether the cells of the current box are kept in the bitset (rather than the hash set), and
  // then the box's lowest key (bit index 0), a cell's bit index and the index change of one cell
  // along each axis: for a walk through neighbouring cells of the box (a ray, which stays in the
  // box of its two ends grown by one cell), whose index changes by one stride per step.
  bool UsesBits() const { return use_bits_; }
  const OcTreeKey& Lo() const { return lo_; }
  bool InBox(const OcTreeKey& k) const {
    return std::uint64_t{k[0]} - lo_[0] < dims_[0] && std::uint64_t{k[1]} - lo_[1] < dims_[1] &&
           std::uint64_t{k[2]} - lo_[2] < dims_[2];
  }
  std::uint64_t IndexOf(const OcTreeKey& k) const {
    NBV_DCHECK(use_bits_ && InBox(k));
    return ((std::uint64_t{k[2]} - lo_[2]) * dims_[1] + (std::uint64_t{k[1]} - lo_[1])) * dims_[0] +
           (std::uint64_t{k[0]} - lo_[0]);
  }
  std::uint64_t Stride(int axis) const {
    return axis == 0 ? 1 : (axis == 1 ? dims_[0] : dims_[0] * dims_[1]);
  }
  // The number of cells of the box (bit indices 0 .. NumBits() - 1).
  std::uint64_t NumBits() const { return dims_[0] * dims_[1] * dims_[2]; }
  // For a walk that marks bits by index in a loop of its own (MarkRay in ray_trace.h): the
  // bitset's words, and room for n more entries of the list of words that were zero, from the
  // returned pointer on; EndDirty(p) keeps the entries written before p.
  std::uint64_t* Words() {
    NBV_DCHECK(use_bits_);
    return bits_.get();
  }
  std::uint64_t* DirtyRoom(size_t n) {
    if (dirty_words_.size() < num_dirty_ + n) dirty_words_.resize(num_dirty_ + n + kRoomSlack);
    return dirty_words_.data() + num_dirty_;
  }
  void EndDirty(const std::uint64_t* end) {
    NBV_DCHECK(end >= dirty_words_.data() + num_dirty_ &&
               end <= dirty_words_.data() + dirty_words_.size());
    num_dirty_ = static_cast<size_t>(end - dirty_words_.data());
  }

  // True if the cell was not in the set.
  bool Insert(const OcTreeKey& k) {
    if (use_bits_) {
      const std::uint64_t x = std::uint64_t{k[0]} - lo_[0];
      const std::uint64_t y = std::uint64_t{k[1]} - lo_[1];
      const std::uint64_t z = std::uint64_t{k[2]} - lo_[2];
      // Unsigned wrap-around makes keys below lo_ large: one comparison per axis.
      if (x < dims_[0] && y < dims_[1] && z < dims_[2]) {
        const std::uint64_t i = (z * dims_[1] + y) * dims_[0] + x;
        const std::uint64_t bit = std::uint64_t{1} << (i & 63);
        std::uint64_t& word = bits_[i >> 6];
        if (word & bit) return false;
        if (word == 0) AddDirty(i >> 6);
        word |= bit;
        return true;
      }
    }
    return overflow_.insert(Morton(k)).second;
  }

 private:
  void AddDirty(std::uint64_t w) {
    *DirtyRoom(1) = w;
    ++num_dirty_;
  }

  struct FreeDeleter {
    void operator()(std::uint64_t* p) const { std::free(p); }
  };

  OcTreeKey lo_;
  std::uint64_t dims_[3] = {0, 0, 0};
  bool use_bits_ = false;
  std::unique_ptr<std::uint64_t[], FreeDeleter> bits_;
  std::uint64_t capacity_words_ = 0;
  // Words of bits_ that are not zero: the first num_dirty_ entries (the vector only grows, so
  // that handing out room does not fill it again and again).
  std::vector<std::uint64_t> dirty_words_;
  size_t num_dirty_ = 0;
  std::unordered_set<std::uint64_t> overflow_;  // membership only, never iterated
};

}  // namespace nbv::mapping::internal
