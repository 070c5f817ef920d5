#pragma once

// The octree of OccupancyMap (occupancy_map.cc): OctoMap's occupancy octree, cell for cell, with
// a second layer (the ROI log-odds), updated a whole insertion at a time, in a compact layout.
// For core/mapping only.
//
// OctoMap keeps each node on its own (16 bytes) and, for each inner node, an array of 8 child
// pointers (64 bytes); a scenario-3 trial's map held 9.1 million nodes and 1.3 million arrays,
// 228 MB with the allocator's overhead. Here the 8 children of a node are one block of 8 nodes
// (12 bytes each: the two log-odds and the block index of the node's own children), and a child
// that does not exist is a slot marked absent: 96 bytes per inner node, and one memory load per
// level of a descent instead of two. The tree follows OctoMap's rules for the same updates
// (nodes created with value 0, a merged node expanded before a change below it, 8 equal leaf
// children pruned, an inner node's value the maximum of its children's), with both layers in
// "equal": every cell has OctoMap's occupancy, and a node OctoMap merges stays divided here
// where the ROI values below it differ.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <octomap/octomap_utils.h>

#include "core/common/check.h"
#include "core/mapping/internal/keys.h"
#include "core/mapping/internal/morton.h"

namespace nbv::mapping::internal {

// A node: OctoMap's occupancy log-odds and the ROI log-odds (both float, as OctoMap's), and where
// its children are.
struct RoiNode {
  // The block of the node's 8 children; kNoChildren: a leaf (a cell, or a merged node that stands
  // for all cells below it); kAbsent: this slot of its parent's block holds no node.
  static constexpr std::uint32_t kNoChildren = 0;
  static constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();

  float log_odds = 0.0f;
  float roi_log_odds = 0.0f;
  std::uint32_t children = kNoChildren;

  // The occupancy probability, as OctoMap's OcTreeNode::getOccupancy computes it.
  double Probability() const { return octomap::probability(log_odds); }
  bool Exists() const { return children != kAbsent; }
  bool HasChildren() const { return children != kNoChildren; }
  // OctoMap's pruning compares nodes by value (both layers here).
  bool SameValue(const RoiNode& other) const {
    return log_odds == other.log_odds && roi_log_odds == other.roi_log_odds;
  }
};
static_assert(sizeof(RoiNode) == 12, "a node is its two log-odds and a block index");

// Blocks of 8 nodes in slabs that never move (node pointers stay valid while the tree grows),
// addressed by a 32-bit index; index 0 is never handed out (RoiNode::kNoChildren). Freed blocks
// are reused, last freed first, before the slabs grow.
class NodeBlocks {
 public:
  struct Block {
    RoiNode node[8];
  };

  NodeBlocks() = default;
  NodeBlocks(const NodeBlocks& other) : next_(other.next_), free_head_(other.free_head_) {
    for (const std::unique_ptr<Block[]>& slab : other.slabs_) {
      slabs_.push_back(std::make_unique<Block[]>(kSlabBlocks));
      std::copy(slab.get(), slab.get() + kSlabBlocks, slabs_.back().get());
    }
  }
  NodeBlocks& operator=(const NodeBlocks&) = delete;

  Block& operator[](std::uint32_t b) { return slabs_[b >> kSlabBits][b & (kSlabBlocks - 1)]; }
  const Block& operator[](std::uint32_t b) const {
    return slabs_[b >> kSlabBits][b & (kSlabBlocks - 1)];
  }

  // A block whose 8 slots are absent.
  std::uint32_t Allocate() {
    std::uint32_t b;
    if (free_head_ != 0) {
      b = free_head_;
      free_head_ = (*this)[b].node[0].children;
    } else {
      NBV_CHECK_MSG(next_ < RoiNode::kAbsent - 1, "occupancy map: more than 2^32 node blocks");
      b = next_++;
      if ((b >> kSlabBits) == slabs_.size()) {
        slabs_.push_back(std::make_unique<Block[]>(kSlabBlocks));
      }
    }
    for (RoiNode& slot : (*this)[b].node) slot = RoiNode{0.0f, 0.0f, RoiNode::kAbsent};
    return b;
  }
  // Links the block into the free list through its first slot.
  void Free(std::uint32_t b) {
    (*this)[b].node[0].children = free_head_;
    free_head_ = b;
  }

  size_t MemoryBytes() const { return slabs_.size() * kSlabBlocks * sizeof(Block); }

 private:
  static constexpr unsigned kSlabBits = 13;  // 8192 blocks, 768 KiB per slab
  static constexpr std::uint32_t kSlabBlocks = std::uint32_t{1} << kSlabBits;

  std::vector<std::unique_ptr<Block[]>> slabs_;
  std::uint32_t next_ = 1;  // blocks below it have been handed out at some time
  std::uint32_t free_head_ = 0;
};

// The occupancy octree over RoiNode, of OctoMap's fixed depth (16). ApplySorted updates a whole
// insertion in one pass over the tree, with OctoMap's rules for each cell (add the log-odds,
// clamp; expand merged nodes before changing them; prune on the way back up).
class RoiOcTree {
 public:
  // Per-kind log-odds updates and the clamping bounds of both layers.
  struct Rules {
    float occupancy_delta[3];
    float roi_delta[3];
    float occupancy_min, occupancy_max;
    float roi_min, roi_max;
  };

  explicit RoiOcTree(const Rules& rules) : rules_(rules) {}
  RoiOcTree(const RoiOcTree&) = default;
  RoiOcTree& operator=(const RoiOcTree&) = delete;

  // nullptr while no cell has been updated.
  const RoiNode* Root() const { return has_root_ ? &root_ : nullptr; }
  // The child at pos (OctoMap's child index: x -> 1, y -> 2, z -> 4) of a node with children;
  // nullptr if it does not exist.
  const RoiNode* Child(const RoiNode& node, unsigned pos) const {
    NBV_DCHECK(node.HasChildren() && node.Exists() && pos < 8);
    const RoiNode& child = blocks_[node.children].node[pos];
    return child.Exists() ? &child : nullptr;
  }

  // OctoMap's search: the leaf holding the cell (a merged node holds all cells below it), or
  // nullptr if the cell was never observed.
  const RoiNode* Search(const OcTreeKey& key) const {
    if (!has_root_) return nullptr;
    const RoiNode* node = &root_;
    for (int bit = static_cast<int>(kTreeDepth) - 1; bit >= 0; --bit) {
      if (!node->HasChildren()) return node;
      const unsigned pos =
          ((key[0] >> bit) & 1u) | (((key[1] >> bit) & 1u) << 1) | (((key[2] >> bit) & 1u) << 2);
      node = Child(*node, pos);
      if (node == nullptr) return nullptr;
    }
    return node;
  }

  // What one ApplySorted did: the cells whose occupancy crossed 0.5 (Morton codes, ascending),
  // and whether each hit cell is in the ROI afterwards (ROI log-odds above 0).
  struct Changes {
    std::vector<std::uint64_t> added;    // now occupied, before not
    std::vector<std::uint64_t> removed;  // before occupied, now not
    std::vector<std::uint64_t> hits;     // Morton code << 1 | in the ROI, ascending
  };

  // Applies update words (Morton code << 2 | kind), sorted by code, one per cell. Returns the
  // number of cells that were not in the tree before; reports in *changes (cleared first).
  size_t ApplySorted(const std::vector<std::uint64_t>& updates, Changes* changes) {
    changes->added.clear();
    changes->removed.clear();
    changes->hits.clear();
    changes_ = changes;
    if (updates.empty()) return 0;
    size_t num_new = 0;
    bool root_created = false;
    if (!has_root_) {
      has_root_ = true;
      root_ = RoiNode{};
      root_created = true;
      num_new = updates.size();
    }
    ApplyRecurs(&root_, root_created, 0, updates.data(), updates.data() + updates.size(), &num_new);
    return num_new;
  }

  // Calls visit(node, min_key, depth) for every leaf whose cube intersects the key box [lo, hi],
  // in octree order.
  template <typename Visit>
  void VisitLeaves(const OcTreeKey& lo, const OcTreeKey& hi, Visit&& visit) const {
    if (has_root_) VisitRecurs(root_, OcTreeKey(0, 0, 0), 0, lo, hi, visit);
  }

  // The memory of the node blocks (in use or free).
  size_t MemoryBytes() const { return sizeof(*this) + blocks_.MemoryBytes(); }

 private:
  static std::uint64_t CellsBelow(unsigned depth) {
    return std::uint64_t{1} << (3 * (kTreeDepth - depth));
  }

  // Applies one update to a node that stands for the cells first_code .. first_code + cells - 1
  // (a cell, or a merged node) and records their change of occupancy, if any, and where the
  // update is a hit, their ROI membership.
  void ApplyToNode(RoiNode* node, UpdateKind kind, std::uint64_t first_code, std::uint64_t cells) {
    const bool was_occupied = node->log_odds > 0.0f;
    ApplyToNode(node, kind);
    const bool is_occupied = node->log_odds > 0.0f;
    if (kind != kMiss) RecordHits(*node, first_code, cells);
    if (was_occupied == is_occupied) return;
    std::vector<std::uint64_t>& list = is_occupied ? changes_->added : changes_->removed;
    for (std::uint64_t i = 0; i < cells; ++i) list.push_back(first_code + i);
  }

  // The ROI membership of the cells first_code .. first_code + cells - 1, all hit cells whose
  // leaf is node.
  void RecordHits(const RoiNode& node, std::uint64_t first_code, std::uint64_t cells) {
    const std::uint64_t in_roi = node.roi_log_odds > 0.0f ? 1 : 0;
    for (std::uint64_t i = 0; i < cells; ++i)
      changes_->hits.push_back((first_code + i) << 1 | in_roi);
  }

  void ApplyToNode(RoiNode* node, UpdateKind kind) const {
    const float occupancy = node->log_odds + rules_.occupancy_delta[kind];
    node->log_odds = std::clamp(occupancy, rules_.occupancy_min, rules_.occupancy_max);
    if (rules_.roi_delta[kind] != 0.0f) {
      const float roi = node->roi_log_odds + rules_.roi_delta[kind];
      node->roi_log_odds = std::clamp(roi, rules_.roi_min, rules_.roi_max);
    }
  }

  // True when no update in [begin, end) changes the node: each pushes a layer that is already at
  // its bound in that direction (OctoMap's early abort for saturated cells).
  bool AllNoOps(const RoiNode* node, const std::uint64_t* begin, const std::uint64_t* end) const {
    const float occupancy = node->log_odds;
    const float roi = node->roi_log_odds;
    for (const std::uint64_t* it = begin; it != end; ++it) {
      const UpdateKind kind = KindOf(*it);
      const float d = rules_.occupancy_delta[kind];
      if (!((d >= 0.0f && occupancy >= rules_.occupancy_max) ||
            (d <= 0.0f && occupancy <= rules_.occupancy_min))) {
        return false;
      }
      const float r = rules_.roi_delta[kind];
      if (!(r == 0.0f || (r > 0.0f && roi >= rules_.roi_max) ||
            (r < 0.0f && roi <= rules_.roi_min))) {
        return false;
      }
    }
    return true;
  }

  static bool AllSameKind(const std::uint64_t* begin, const std::uint64_t* end) {
    const UpdateKind kind = KindOf(*begin);
    return std::all_of(begin, end, [kind](std::uint64_t w) { return KindOf(w) == kind; });
  }

  // OctoMap's expandNode: 8 children with the merged node's value.
  void Expand(RoiNode* node) {
    NBV_DCHECK(!node->HasChildren());
    const std::uint32_t b = blocks_.Allocate();
    for (RoiNode& child : blocks_[b].node) {
      child = RoiNode{node->log_odds, node->roi_log_odds, RoiNode::kNoChildren};
    }
    node->children = b;
  }

  // OctoMap's pruneNode: 8 leaf children of equal value merge into their parent. children is the
  // node's block of children (ApplyRecurs has it at hand).
  bool Prune(RoiNode* node, const RoiNode* children) {
    for (int i = 0; i < 8; ++i) {
      if (!children[i].Exists() || children[i].HasChildren() || !children[i].SameValue(children[0]))
        return false;
    }
    node->log_odds = children[0].log_odds;
    node->roi_log_odds = children[0].roi_log_odds;
    blocks_.Free(node->children);
    node->children = RoiNode::kNoChildren;
    return true;
  }

  // An inner node with that block of children: the maximum of the children in both layers
  // (OctoMap's conservative rule).
  static void UpdateFromChildren(RoiNode* node, const RoiNode* children) {
    float occupancy = -std::numeric_limits<float>::max();
    float roi = -std::numeric_limits<float>::max();
    for (int i = 0; i < 8; ++i) {
      const RoiNode& child = children[i];
      if (!child.Exists()) continue;
      occupancy = std::max(occupancy, child.log_odds);
      roi = std::max(roi, child.roi_log_odds);
    }
    node->log_odds = occupancy;
    node->roi_log_odds = roi;
  }

  // node is at `depth` (0: root) and [begin, end) are the updates of cells below it.
  void ApplyRecurs(RoiNode* node, bool just_created, unsigned depth, const std::uint64_t* begin,
                   const std::uint64_t* end, size_t* num_new) {
    if (depth == kTreeDepth) {
      NBV_DCHECK(end - begin == 1);
      ApplyToNode(node, KindOf(*begin), *begin >> kKindBits, 1);
      return;
    }
    if (!node->HasChildren()) {
      // A merged node (or one just created): all its cells have its value.
      if (!just_created && AllNoOps(node, begin, end)) {
        for (const std::uint64_t* it = begin; it != end; ++it) {
          if (KindOf(*it) != kMiss) RecordHits(*node, *it >> kKindBits, 1);
        }
        return;
      }
      // Every cell below gets the same update: they stay equal, so the node stays merged.
      const std::uint64_t cells = CellsBelow(depth);
      if (static_cast<std::uint64_t>(end - begin) == cells && AllSameKind(begin, end)) {
        ApplyToNode(node, KindOf(*begin), (*begin >> kKindBits) & ~(cells - 1), cells);
        return;
      }
      if (just_created) {
        node->children = blocks_.Allocate();
      } else {
        Expand(node);  // a merged node: its children take its value
      }
    }
    const int shift = kKindBits + 3 * static_cast<int>(kTreeDepth - 1 - depth);
    const std::uint64_t below_mask = (std::uint64_t{1} << shift) - 1;
    // The block stays where it is while the recursion allocates others.
    RoiNode* children = blocks_[node->children].node;
    for (const std::uint64_t* it = begin; it != end;) {
      const unsigned pos = static_cast<unsigned>((*it >> shift) & 7);
      const std::uint64_t* run_end = std::upper_bound(it, end, *it | below_mask);
      RoiNode* child = &children[pos];
      const bool created = !child->Exists();
      if (created) {
        *child = RoiNode{};
        if (!just_created) *num_new += static_cast<size_t>(run_end - it);
      }
      ApplyRecurs(child, created, depth + 1, it, run_end, num_new);
      it = run_end;
    }
    if (!Prune(node, children)) UpdateFromChildren(node, children);
  }

  template <typename Visit>
  void VisitRecurs(const RoiNode& node, const OcTreeKey& min_key, unsigned depth,
                   const OcTreeKey& lo, const OcTreeKey& hi, Visit& visit) const {
    const int size = 1 << (kTreeDepth - depth);
    for (int axis = 0; axis < 3; ++axis) {
      if (min_key[axis] + size - 1 < lo[axis] || min_key[axis] > hi[axis]) return;
    }
    if (!node.HasChildren()) {
      visit(node, min_key, depth);
      return;
    }
    const int half = size / 2;
    for (unsigned pos = 0; pos < 8; ++pos) {
      const RoiNode* child = Child(node, pos);
      if (child == nullptr) continue;
      OcTreeKey child_key = min_key;
      for (int axis = 0; axis < 3; ++axis) {
        if (pos & (1u << axis))
          child_key[axis] = static_cast<octomap::key_type>(child_key[axis] + half);
      }
      VisitRecurs(*child, child_key, depth + 1, lo, hi, visit);
    }
  }

  Rules rules_;
  bool has_root_ = false;
  RoiNode root_;
  NodeBlocks blocks_;
  Changes* changes_ = nullptr;  // of the ApplySorted in progress
};

// codes minus changes.removed (a subset of codes) plus changes.added (disjoint from codes), all
// ascending; scratch is reused memory.
inline void UpdateOccupiedCodes(const RoiOcTree::Changes& changes,
                                std::vector<std::uint64_t>* codes,
                                std::vector<std::uint64_t>* scratch) {
  if (changes.added.empty() && changes.removed.empty()) return;
  scratch->clear();
  scratch->reserve(codes->size() + changes.added.size());
  auto removed = changes.removed.begin();
  auto added = changes.added.begin();
  for (const std::uint64_t code : *codes) {
    if (removed != changes.removed.end() && *removed == code) {
      ++removed;
      continue;
    }
    while (added != changes.added.end() && *added < code) scratch->push_back(*added++);
    scratch->push_back(code);
  }
  scratch->insert(scratch->end(), added, changes.added.end());
  NBV_DCHECK(removed == changes.removed.end());
  codes->swap(*scratch);
}

}  // namespace nbv::mapping::internal
