#include "core/mapping/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>

#include <octomap/OcTreeKey.h>
#include <octomap/OcTreeNode.h>
#include <octomap/OccupancyOcTreeBase.h>

#include "core/common/check.h"
#include "core/config/config_check.h"

namespace nbv::mapping {
namespace {

using octomap::OcTreeKey;

// OctoMap's fixed tree depth: keys have 16 bits per axis.
constexpr unsigned kTreeDepth = 16;
constexpr int kKeyCenter = 32768;  // the key of the cell [0, resolution) along an axis

// Coordinates beyond this are garbage (as in TsdfMap): it keeps distances and keys well defined.
constexpr double kMaxAbsCoordinateM = 1e5;

// The visited-cell bitset of one insertion is used while the box around its rays holds at most
// this many cells (32 MiB); beyond that (max_range_m of many metres) a hash set takes over.
constexpr std::uint64_t kMaxVisitedBits = std::uint64_t{1} << 28;

double Logit(double p) { return std::log(p / (1.0 - p)); }

bool IsSane(const Eigen::Vector3d& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxAbsCoordinateM;
}

CellKey ToCellKey(const OcTreeKey& k) { return {k[0], k[1], k[2]}; }
OcTreeKey ToOcTreeKey(const CellKey& k) { return OcTreeKey(k.x, k.y, k.z); }

// 48-bit Morton code of a key: bits 3i, 3i + 1, 3i + 2 hold bit i of x, y, z, so the three bits of
// level i are OctoMap's child index at that level (x -> 1, y -> 2, z -> 4) and sorting by the code
// lists cells in octree order.
std::uint64_t Spread3(std::uint64_t v) {
  v &= 0xffff;
  v = (v | (v << 16)) & 0x0000ff0000ffull;
  v = (v | (v << 8)) & 0x00f00f00f00full;
  v = (v | (v << 4)) & 0x0c30c30c30c3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

// The inverse of Spread3.
std::uint16_t Compact3(std::uint64_t v) {
  v &= 0x249249249249ull;
  v = (v | (v >> 2)) & 0x0c30c30c30c3ull;
  v = (v | (v >> 4)) & 0x00f00f00f00full;
  v = (v | (v >> 8)) & 0x0000ff0000ffull;
  v = (v | (v >> 16)) & 0xffffull;
  return static_cast<std::uint16_t>(v);
}

std::uint64_t Morton(std::uint16_t x, std::uint16_t y, std::uint16_t z) {
  return Spread3(x) | (Spread3(y) << 1) | (Spread3(z) << 2);
}
std::uint64_t Morton(const OcTreeKey& k) { return Morton(k[0], k[1], k[2]); }
std::uint64_t Morton(const CellKey& k) { return Morton(k.x, k.y, k.z); }

// What an insertion does to one cell, stored in the two low bits of an update word (the Morton
// code of the cell above them).
enum UpdateKind : std::uint64_t { kMiss = 0, kHitOther = 1, kHitFruit = 2 };
constexpr int kKindBits = 2;
UpdateKind KindOf(std::uint64_t update) { return static_cast<UpdateKind>(update & 3); }

// Sorts update words by their Morton code (bits 2..49): LSD radix sort, 4 passes of 12 bits.
void RadixSortByMorton(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch) {
  constexpr int kDigitBits = 12;
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  scratch->resize(words->size());
  std::vector<size_t> counts(kBuckets);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = kKindBits + pass * kDigitBits;
    std::fill(counts.begin(), counts.end(), 0);
    for (const std::uint64_t w : *words) ++counts[(w >> shift) & (kBuckets - 1)];
    size_t sum = 0;
    for (size_t& c : counts) sum += std::exchange(c, sum);
    for (const std::uint64_t w : *words) (*scratch)[counts[(w >> shift) & (kBuckets - 1)]++] = w;
    words->swap(*scratch);
  }
}

// --- The octree -------------------------------------------------------------------------------

// An occupancy node with the ROI log-odds (float, like OctoMap's occupancy log-odds; it fits in
// the padding of OcTreeNode, so a node stays 16 bytes).
class RoiNode : public octomap::OcTreeNode {
 public:
  RoiNode() = default;
  // Deep copy that keeps the node type: OcTreeDataNode's copy constructor would clone the
  // children as plain data nodes, dropping their ROI values. The tree's copy constructor uses it.
  RoiNode(const RoiNode& other) : octomap::OcTreeNode(), roi_log_odds_(other.roi_log_odds_) {
    value = other.value;
    if (other.children != nullptr) {
      allocChildren();
      for (int i = 0; i < 8; ++i) {
        if (other.children[i] != nullptr) {
          children[i] = new RoiNode(*static_cast<const RoiNode*>(other.children[i]));
        }
      }
    }
  }
  RoiNode& operator=(const RoiNode&) = delete;

  // Used by OctoMap's pruning (isNodeCollapsible) and expansion through the node type: both
  // layers must agree for children to merge, and both are copied.
  bool operator==(const RoiNode& other) const {
    return value == other.value && roi_log_odds_ == other.roi_log_odds_;
  }
  void copyData(const RoiNode& from) {
    value = from.value;
    roi_log_odds_ = from.roi_log_odds_;
  }

  float roi_log_odds() const { return roi_log_odds_; }
  void set_roi_log_odds(float l) { roi_log_odds_ = l; }

  // Inner node: the maximum of the children in both layers (OctoMap's conservative rule).
  void UpdateFromChildren() {
    float occupancy = -std::numeric_limits<float>::max();
    float roi = -std::numeric_limits<float>::max();
    for (int i = 0; i < 8; ++i) {
      if (children[i] == nullptr) continue;
      const RoiNode* child = static_cast<const RoiNode*>(children[i]);
      occupancy = std::max(occupancy, child->value);
      roi = std::max(roi, child->roi_log_odds_);
    }
    value = occupancy;
    roi_log_odds_ = roi;
  }

 private:
  float roi_log_odds_ = 0.0f;
};

// The occupancy octree over RoiNode. OctoMap's own update functions are not used: ApplySorted
// updates a whole insertion in one pass over the tree, with OctoMap's rules for each cell (add
// the log-odds, clamp; expand merged nodes before changing them; prune on the way back up).
class RoiOcTree final : public octomap::OccupancyOcTreeBase<RoiNode> {
 public:
  // Per-kind log-odds updates and the clamping bounds of both layers.
  struct Rules {
    float occupancy_delta[3];
    float roi_delta[3];
    float occupancy_min, occupancy_max;
    float roi_min, roi_max;
  };

  RoiOcTree(double resolution_m, const Rules& rules)
      : octomap::OccupancyOcTreeBase<RoiNode>(resolution_m), rules_(rules) {}
  RoiOcTree(const RoiOcTree&) = default;

  // No registration with AbstractOcTree's type registry: nothing reads or writes .ot files.
  RoiOcTree* create() const override { return new RoiOcTree(resolution, rules_); }
  std::string getTreeType() const override { return "NbvRoiOcTree"; }

  // The cells whose occupancy crossed 0.5 in one ApplySorted: Morton codes, ascending.
  struct OccupiedChanges {
    std::vector<std::uint64_t> added;    // now occupied, before not
    std::vector<std::uint64_t> removed;  // before occupied, now not
  };

  // Applies update words (Morton code << 2 | kind), sorted by code, one per cell. Returns the
  // number of cells that were not in the tree before; lists the cells that became occupied or
  // stopped being occupied in *changes (cleared first).
  size_t ApplySorted(const std::vector<std::uint64_t>& updates, OccupiedChanges* changes) {
    changes->added.clear();
    changes->removed.clear();
    changes_ = changes;
    if (updates.empty()) return 0;
    size_t num_new = 0;
    bool root_created = false;
    if (root == nullptr) {
      root = new RoiNode();
      ++tree_size;
      root_created = true;
      num_new = updates.size();
    }
    ApplyRecurs(root, root_created, 0, updates.data(), updates.data() + updates.size(), &num_new);
    return num_new;
  }

  // Calls visit(node, min_key, depth) for every leaf whose cube intersects the key box [lo, hi],
  // in octree order.
  template <typename Visit>
  void VisitLeaves(const OcTreeKey& lo, const OcTreeKey& hi, Visit&& visit) const {
    if (root != nullptr) VisitRecurs(root, OcTreeKey(0, 0, 0), 0, lo, hi, visit);
  }

 private:
  static std::uint64_t CellsBelow(unsigned depth) {
    return std::uint64_t{1} << (3 * (kTreeDepth - depth));
  }

  // Applies one update to a node that stands for the cells first_code .. first_code + cells - 1
  // (a cell, or a merged node) and records their change of occupancy, if any.
  void ApplyToNode(RoiNode* node, UpdateKind kind, std::uint64_t first_code, std::uint64_t cells) {
    const bool was_occupied = node->getLogOdds() > 0.0f;
    ApplyToNode(node, kind);
    const bool is_occupied = node->getLogOdds() > 0.0f;
    if (was_occupied == is_occupied) return;
    std::vector<std::uint64_t>& list = is_occupied ? changes_->added : changes_->removed;
    for (std::uint64_t i = 0; i < cells; ++i) list.push_back(first_code + i);
  }

  void ApplyToNode(RoiNode* node, UpdateKind kind) const {
    const float occupancy = node->getLogOdds() + rules_.occupancy_delta[kind];
    node->setLogOdds(std::clamp(occupancy, rules_.occupancy_min, rules_.occupancy_max));
    if (rules_.roi_delta[kind] != 0.0f) {
      const float roi = node->roi_log_odds() + rules_.roi_delta[kind];
      node->set_roi_log_odds(std::clamp(roi, rules_.roi_min, rules_.roi_max));
    }
  }

  // True when no update in [begin, end) changes the node: each pushes a layer that is already at
  // its bound in that direction (OctoMap's early abort for saturated cells).
  bool AllNoOps(const RoiNode* node, const std::uint64_t* begin, const std::uint64_t* end) const {
    const float occupancy = node->getLogOdds();
    const float roi = node->roi_log_odds();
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

  // node is at `depth` (0: root) and [begin, end) are the updates of cells below it.
  void ApplyRecurs(RoiNode* node, bool just_created, unsigned depth, const std::uint64_t* begin,
                   const std::uint64_t* end, size_t* num_new) {
    if (depth == kTreeDepth) {
      NBV_DCHECK(end - begin == 1);
      ApplyToNode(node, KindOf(*begin), *begin >> kKindBits, 1);
      return;
    }
    if (!nodeHasChildren(node)) {
      // A merged node (or one just created): all its cells have its value.
      if (!just_created && AllNoOps(node, begin, end)) return;
      // Every cell below gets the same update: they stay equal, so the node stays merged.
      const std::uint64_t cells = CellsBelow(depth);
      if (static_cast<std::uint64_t>(end - begin) == cells && AllSameKind(begin, end)) {
        ApplyToNode(node, KindOf(*begin), (*begin >> kKindBits) & ~(cells - 1), cells);
        return;
      }
    }
    const int shift = kKindBits + 3 * static_cast<int>(kTreeDepth - 1 - depth);
    const std::uint64_t below_mask = (std::uint64_t{1} << shift) - 1;
    for (const std::uint64_t* it = begin; it != end;) {
      const unsigned pos = static_cast<unsigned>((*it >> shift) & 7);
      const std::uint64_t* run_end = std::upper_bound(it, end, *it | below_mask);
      bool created = false;
      if (!nodeChildExists(node, pos)) {
        if (!nodeHasChildren(node) && !just_created) {
          expandNode(node);  // a merged node: its children take its value
        } else {
          createNodeChild(node, pos);
          created = true;
          if (!just_created) *num_new += static_cast<size_t>(run_end - it);
        }
      }
      ApplyRecurs(getNodeChild(node, pos), created, depth + 1, it, run_end, num_new);
      it = run_end;
    }
    if (!pruneNode(node)) node->UpdateFromChildren();
  }

  template <typename Visit>
  void VisitRecurs(const RoiNode* node, const OcTreeKey& min_key, unsigned depth,
                   const OcTreeKey& lo, const OcTreeKey& hi, Visit& visit) const {
    const int size = 1 << (kTreeDepth - depth);
    for (int axis = 0; axis < 3; ++axis) {
      if (min_key[axis] + size - 1 < lo[axis] || min_key[axis] > hi[axis]) return;
    }
    if (!nodeHasChildren(node)) {
      visit(*node, min_key, depth);
      return;
    }
    const int half = size / 2;
    for (unsigned pos = 0; pos < 8; ++pos) {
      if (!nodeChildExists(node, pos)) continue;
      OcTreeKey child_key = min_key;
      for (int axis = 0; axis < 3; ++axis) {
        if (pos & (1u << axis))
          child_key[axis] = static_cast<octomap::key_type>(child_key[axis] + half);
      }
      VisitRecurs(getNodeChild(node, pos), child_key, depth + 1, lo, hi, visit);
    }
  }

  Rules rules_;
  OccupiedChanges* changes_ = nullptr;  // of the ApplySorted in progress
};

// --- Insertion scratch ------------------------------------------------------------------------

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

  void Reset(const KeyBox& box) {
    NBV_DCHECK(!box.empty);
    for (const std::uint64_t w : dirty_words_) bits_[w] = 0;
    dirty_words_.clear();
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
        if (word == 0) dirty_words_.push_back(i >> 6);
        word |= bit;
        return true;
      }
    }
    return overflow_.insert(Morton(k)).second;
  }

 private:
  struct FreeDeleter {
    void operator()(std::uint64_t* p) const { std::free(p); }
  };

  OcTreeKey lo_;
  std::uint64_t dims_[3] = {0, 0, 0};
  bool use_bits_ = false;
  std::unique_ptr<std::uint64_t[], FreeDeleter> bits_;
  std::uint64_t capacity_words_ = 0;
  std::vector<std::uint64_t> dirty_words_;  // words of bits_ that are not zero
  std::unordered_set<std::uint64_t> overflow_;
};

// --- ROI index --------------------------------------------------------------------------------

// ROI cell centres grouped in buckets of 8^3 cells, each with the tight box of its centres, for
// distance-to-nearest queries within a radius.
class RoiIndex {
 public:
  void Build(std::vector<CellKey> keys,
             const std::function<Eigen::Vector3d(const CellKey&)>& center) {
    buckets_.clear();
    centers_W_.clear();
    auto bucket_of = [](const CellKey& k) {
      return ((std::uint64_t{k.x} >> 3) << 26) | ((std::uint64_t{k.y} >> 3) << 13) | (k.z >> 3u);
    };
    std::sort(keys.begin(), keys.end(), [&](const CellKey& a, const CellKey& b) {
      const std::uint64_t ba = bucket_of(a);
      const std::uint64_t bb = bucket_of(b);
      return ba != bb ? ba < bb : a < b;
    });
    centers_W_.reserve(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
      if (i == 0 || bucket_of(keys[i]) != bucket_of(keys[i - 1])) {
        buckets_.push_back({Eigen::AlignedBox3d(), centers_W_.size(), centers_W_.size()});
      }
      centers_W_.push_back(center(keys[i]));
      buckets_.back().box_W.extend(centers_W_.back());
      buckets_.back().end = centers_W_.size();
    }
  }

  // Squared distance from p_W to the nearest centre if it is < radius_m^2, else radius_m^2.
  double NearestSquaredDistance(const Eigen::Vector3d& p_W, double radius_m) const {
    double best2 = radius_m * radius_m;
    if (buckets_.empty()) return best2;
    // The bucket nearest to p first, for a small bound; then the others it does not exclude.
    size_t nearest = 0;
    double nearest2 = std::numeric_limits<double>::infinity();
    for (size_t b = 0; b < buckets_.size(); ++b) {
      const double d2 = buckets_[b].box_W.squaredExteriorDistance(p_W);
      if (d2 < nearest2) {
        nearest2 = d2;
        nearest = b;
      }
    }
    if (nearest2 >= best2) return best2;
    Scan(buckets_[nearest], p_W, &best2);
    for (size_t b = 0; b < buckets_.size(); ++b) {
      if (b == nearest || buckets_[b].box_W.squaredExteriorDistance(p_W) >= best2) continue;
      Scan(buckets_[b], p_W, &best2);
    }
    return best2;
  }

  size_t MemoryBytes() const {
    return buckets_.capacity() * sizeof(Bucket) + centers_W_.capacity() * sizeof(Eigen::Vector3d);
  }

 private:
  struct Bucket {
    Eigen::AlignedBox3d box_W;
    size_t begin;
    size_t end;
  };

  void Scan(const Bucket& bucket, const Eigen::Vector3d& p_W, double* best2) const {
    for (size_t i = bucket.begin; i < bucket.end; ++i) {
      *best2 = std::min(*best2, (centers_W_[i] - p_W).squaredNorm());
    }
  }

  std::vector<Bucket> buckets_;
  std::vector<Eigen::Vector3d> centers_W_;
};

RoiOcTree::Rules MakeRules(const OccupancyConfig& c) {
  RoiOcTree::Rules rules;
  const float hit = static_cast<float>(Logit(c.prob_hit));
  const float miss = static_cast<float>(Logit(c.prob_miss));
  rules.occupancy_delta[kMiss] = miss;
  rules.occupancy_delta[kHitOther] = hit;
  rules.occupancy_delta[kHitFruit] = hit;
  rules.roi_delta[kMiss] = 0.0f;
  rules.roi_delta[kHitOther] = static_cast<float>(Logit(c.roi_prob_other));
  rules.roi_delta[kHitFruit] = static_cast<float>(Logit(c.roi_prob_fruit));
  rules.occupancy_min = static_cast<float>(Logit(c.clamp_min));
  rules.occupancy_max = static_cast<float>(Logit(c.clamp_max));
  rules.roi_min = static_cast<float>(Logit(c.roi_clamp_min));
  rules.roi_max = static_cast<float>(Logit(c.roi_clamp_max));
  return rules;
}

CellState StateOfLogOdds(float log_odds) {
  if (log_odds < 0.0f) return CellState::kFree;
  if (log_odds > 0.0f) return CellState::kOccupied;
  return CellState::kUnknown;
}

CellValue ValueOf(const RoiNode& node) {
  return {StateOfLogOdds(node.getLogOdds()), node.getOccupancy(),
          static_cast<double>(node.roi_log_odds())};
}

octomap::point3d ToPoint3d(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

Eigen::Vector3d ToEigen(const octomap::point3d& p) { return {p.x(), p.y(), p.z()}; }

// The centre of cell k along an axis, as OctoMap's keyToCoord computes it.
double CenterCoordinate(int k, double resolution_m) {
  return (k - kKeyCenter + 0.5) * resolution_m;
}

// Calls visit(key) for exactly the cells that OctoMap's computeRayKeys lists for the segment from
// origin to the centre of cell end_key, in the same order: the origin cell (included) up to the
// end cell (excluded), by the same 3D DDA (Amanatides & Woo) with the same float and double
// arithmetic, so that ties (rays through cell edges) break the same way. It skips OctoMap's
// intermediate key buffer and keeps the loop in registers: insertion spends most of its time here.
// origin_key must be the key of origin (its float coordinates).
template <typename Visit>
void TraceRay(const octomap::point3d& origin, const OcTreeKey& origin_key, const OcTreeKey& end_key,
              double resolution_m, Visit&& visit) {
  if (origin_key == end_key) return;
  const octomap::point3d end(static_cast<float>(CenterCoordinate(end_key[0], resolution_m)),
                             static_cast<float>(CenterCoordinate(end_key[1], resolution_m)),
                             static_cast<float>(CenterCoordinate(end_key[2], resolution_m)));
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  int step[3];
  double t_max[3];
  double t_delta[3];
  for (unsigned axis = 0; axis < 3; ++axis) {
    step[axis] = direction(axis) > 0.0 ? 1 : (direction(axis) < 0.0 ? -1 : 0);
    if (step[axis] != 0) {
      const double border = CenterCoordinate(origin_key[axis], resolution_m) +
                            static_cast<float>(step[axis] * resolution_m * 0.5);
      t_max[axis] = (border - origin(axis)) / direction(axis);
      t_delta[axis] = resolution_m / std::fabs(direction(axis));
    } else {
      t_max[axis] = std::numeric_limits<double>::max();
      t_delta[axis] = std::numeric_limits<double>::max();
    }
  }
  // Scalars rather than arrays indexed by the axis keep the loop in registers.
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
  OcTreeKey key = origin_key;
  visit(key);
  while (true) {
    if (tx < ty) {
      if (tx < tz) {
        key[0] = static_cast<octomap::key_type>(key[0] + step[0]);
        tx += dx;
      } else {
        key[2] = static_cast<octomap::key_type>(key[2] + step[2]);
        tz += dz;
      }
    } else if (ty < tz) {
      key[1] = static_cast<octomap::key_type>(key[1] + step[1]);
      ty += dy;
    } else {
      key[2] = static_cast<octomap::key_type>(key[2] + step[2]);
      tz += dz;
    }
    if (key == end_key) return;
    // Past the end without meeting its cell (rounding): stop, as OctoMap does.
    if (std::min({tx, ty, tz}) > length) return;
    visit(key);
  }
}

// OctoMap's key ray, reused per thread: constructing one allocates and clears 100000 keys.
octomap::KeyRay& ThreadKeyRay() {
  thread_local octomap::KeyRay ray;
  return ray;
}

// codes minus changes.removed (a subset of codes) plus changes.added (disjoint from codes), all
// ascending; scratch is reused memory.
void UpdateOccupiedCodes(const RoiOcTree::OccupiedChanges& changes,
                         std::vector<std::uint64_t>* codes, std::vector<std::uint64_t>* scratch) {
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

}  // namespace

// --- OccupancyMap -----------------------------------------------------------------------------

struct OccupancyMap::Impl {
  explicit Impl(const OccupancyConfig& config)
      : tree(config.resolution_m, MakeRules(config)),
        half_extent_m(kKeyCenter * config.resolution_m) {
    // Only OctoMap's own update functions read these, and none is called; set for consistency.
    tree.setProbHit(config.prob_hit);
    tree.setProbMiss(config.prob_miss);
    tree.setClampingThresMin(config.clamp_min);
    tree.setClampingThresMax(config.clamp_max);
  }

  RoiOcTree tree;
  double half_extent_m;  // the key space covers [-half_extent_m, half_extent_m) per axis
  std::unordered_set<CellKey, CellKeyHash> roi_keys;
  RoiIndex roi_index;
  size_t num_observed_cells = 0;
  KeyBox observed_box;
  // The Morton codes of the occupied cells, ascending: kept up to date by Insert from the changes
  // ApplySorted reports, so that listing occupied cells (every view, for the motion planner's
  // obstacles and the samplers) does not walk the whole tree, which is mostly free space.
  std::vector<std::uint64_t> occupied_codes;

  // Insertion scratch, kept to reuse its memory; a copy of the map starts with none.
  struct Scratch {
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }

    VisitedCells visited;
    std::vector<OcTreeKey> fruit_hits, other_hits, cut_ends, hit_cells;
    std::vector<std::uint64_t> updates, sort_scratch, merged_codes;
    RoiOcTree::OccupiedChanges occupied_changes;
  };
  Scratch scratch;

  std::optional<OcTreeKey> Key(const Eigen::Vector3d& p_W) const {
    if (!p_W.allFinite() || p_W.cwiseAbs().maxCoeff() >= half_extent_m) return std::nullopt;
    OcTreeKey key;
    if (!tree.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), key)) return std::nullopt;
    return key;
  }
};

OccupancyMap::OccupancyMap(const OccupancyConfig& config) : config_(config) {
  config::CheckConfig(config_, "OccupancyConfig");
  impl_ = std::make_unique<Impl>(config_);
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : config_(other.config_), impl_(std::make_unique<Impl>(*other.impl_)) {}
OccupancyMap& OccupancyMap::operator=(const OccupancyMap& other) {
  if (this != &other) {
    OccupancyMap copy(other);
    *this = std::move(copy);
  }
  return *this;
}
OccupancyMap::OccupancyMap(OccupancyMap&& other) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&& other) noexcept = default;

OccupancyInsertionSummary OccupancyMap::Insert(const PointCloud& cloud_W,
                                               const Eigen::Vector3d& origin_W) {
  return Insert(cloud_W.points, cloud_W.is_fruit, origin_W);
}

OccupancyInsertionSummary OccupancyMap::Insert(const std::vector<Eigen::Vector3d>& points_W,
                                               const std::vector<std::uint8_t>& is_fruit,
                                               const Eigen::Vector3d& origin_W) {
  NBV_CHECK_MSG(is_fruit.empty() || is_fruit.size() == points_W.size(),
                "is_fruit must be empty or have one flag per point");
  OccupancyInsertionSummary summary;
  Impl& m = *impl_;
  Impl::Scratch& x = m.scratch;
  // Rays start at the origin in float coordinates, as OctoMap's do (see TraceRay).
  const std::optional<OcTreeKey> origin_key =
      origin_W.allFinite() ? m.Key(ToEigen(ToPoint3d(origin_W))) : std::nullopt;
  if (!origin_key) {
    summary.origin_valid = false;
    return summary;
  }

  // 1. Classify the points: cells of in-range points by fruit flag, cut-off ends of the others.
  x.fruit_hits.clear();
  x.other_hits.clear();
  x.cut_ends.clear();
  const double max_range_m = config_.max_range_m;
  for (size_t i = 0; i < points_W.size(); ++i) {
    const Eigen::Vector3d& p_W = points_W[i];
    if (!IsSane(p_W)) {
      ++summary.num_points_non_finite;
      continue;
    }
    const Eigen::Vector3d ray_W = p_W - origin_W;
    const double distance_m = ray_W.norm();
    if (distance_m <= max_range_m) {
      const std::optional<OcTreeKey> key = m.Key(p_W);
      if (!key) {
        ++summary.num_points_outside_map;
      } else if (*key == *origin_key) {
        ++summary.num_points_at_origin;
      } else {
        ++summary.num_points_hit;
        (!is_fruit.empty() && is_fruit[i] != 0 ? x.fruit_hits : x.other_hits).push_back(*key);
      }
    } else {
      const std::optional<OcTreeKey> key = m.Key(origin_W + ray_W * (max_range_m / distance_m));
      if (!key) {
        ++summary.num_points_outside_map;
      } else {
        ++summary.num_points_beyond_range;
        x.cut_ends.push_back(*key);
      }
    }
  }
  if (x.fruit_hits.empty() && x.other_hits.empty() && x.cut_ends.empty()) return summary;

  // 2. Distinct cells. Every ray stays in the key box of its two ends (one cell of margin for the
  // DDA's rounding). Hits are marked first, fruit cells before the others, so that a cell with
  // any fruit point is a fruit cell and no hit cell gets a miss.
  KeyBox ray_box;
  ray_box.Extend(*origin_key);
  for (const auto* keys : {&x.fruit_hits, &x.other_hits, &x.cut_ends}) {
    for (const OcTreeKey& k : *keys) ray_box.Extend(k);
  }
  x.visited.Reset(ray_box.Grown());
  x.updates.clear();
  KeyBox updated_box;
  auto add_update = [&](const OcTreeKey& k, UpdateKind kind) {
    x.updates.push_back(Morton(k) << kKindBits | kind);
    updated_box.Extend(k);
  };
  x.hit_cells.clear();  // distinct, in order of first appearance
  for (const OcTreeKey& k : x.fruit_hits) {
    if (!x.visited.Insert(k)) continue;
    x.hit_cells.push_back(k);
    add_update(k, kHitFruit);
  }
  summary.num_fruit_cells = x.hit_cells.size();
  for (const OcTreeKey& k : x.other_hits) {
    if (!x.visited.Insert(k)) continue;
    x.hit_cells.push_back(k);
    add_update(k, kHitOther);
  }
  summary.num_hit_cells = x.hit_cells.size();

  // 3. Rays to the hit cells' centres and to the distinct cut-off cells' centres.
  std::sort(x.cut_ends.begin(), x.cut_ends.end(),
            [](const OcTreeKey& a, const OcTreeKey& b) { return Morton(a) < Morton(b); });
  x.cut_ends.erase(std::unique(x.cut_ends.begin(), x.cut_ends.end()), x.cut_ends.end());
  const octomap::point3d origin = ToPoint3d(origin_W);
  const double resolution_m = config_.resolution_m;
  for (const auto* ends : {&x.hit_cells, &x.cut_ends}) {
    for (const OcTreeKey& end : *ends) {
      TraceRay(origin, *origin_key, end, resolution_m, [&](const OcTreeKey& k) {
        if (x.visited.Insert(k)) add_update(k, kMiss);
      });
    }
  }
  summary.num_free_cells = x.updates.size() - summary.num_hit_cells;

  // 4. One pass over the tree in octree order.
  RadixSortByMorton(&x.updates, &x.sort_scratch);
  summary.num_new_cells = m.tree.ApplySorted(x.updates, &x.occupied_changes);
  UpdateOccupiedCodes(x.occupied_changes, &m.occupied_codes, &x.merged_codes);
  m.num_observed_cells += summary.num_new_cells;
  m.observed_box.Extend(updated_box);

  // 5. ROI membership changes only in hit cells.
  bool roi_changed = false;
  for (const OcTreeKey& k : x.hit_cells) {
    const RoiNode* node = m.tree.search(k);
    NBV_DCHECK(node != nullptr);
    const CellKey key = ToCellKey(k);
    if (node->roi_log_odds() > 0.0f) {
      roi_changed |= m.roi_keys.insert(key).second;
    } else {
      roi_changed |= m.roi_keys.erase(key) > 0;
    }
  }
  if (roi_changed) {
    m.roi_index.Build(std::vector<CellKey>(m.roi_keys.begin(), m.roi_keys.end()),
                      [this](const CellKey& k) { return CenterOf(k); });
  }
  return summary;
}

// --- Keys, cells ------------------------------------------------------------------------------

std::optional<CellKey> OccupancyMap::KeyOf(const Eigen::Vector3d& p_W) const {
  const std::optional<OcTreeKey> key = impl_->Key(p_W);
  if (!key) return std::nullopt;
  return ToCellKey(*key);
}

Eigen::Vector3d OccupancyMap::CenterOf(const CellKey& key) const {
  const double r = config_.resolution_m;
  return {CenterCoordinate(key.x, r), CenterCoordinate(key.y, r), CenterCoordinate(key.z, r)};
}

std::optional<CellValue> OccupancyMap::Find(const CellKey& key) const {
  const RoiNode* node = impl_->tree.search(ToOcTreeKey(key));
  if (node == nullptr) return std::nullopt;
  return ValueOf(*node);
}

OccupancyMap::Cursor::Cursor(const OccupancyMap& map) : map_(&map) {}

std::optional<CellValue> OccupancyMap::Cursor::Find(const CellKey& key) {
  const RoiOcTree& tree = map_->impl_->tree;
  // OcTreeBaseImpl::search, resumed. The node at depth d is fixed by key bits 15 .. 16 - d, so two
  // keys that first differ in bit h share the nodes of depths 0 .. 15 - h.
  int depth = 0;
  if (last_depth_ >= 0) {
    const unsigned diff = static_cast<unsigned>((key.x ^ last_key_.x) | (key.y ^ last_key_.y) |
                                                (key.z ^ last_key_.z));
    const RoiNode* last = static_cast<const RoiNode*>(path_[static_cast<size_t>(last_depth_)]);
    if (diff == 0) return last_found_ ? std::optional<CellValue>(ValueOf(*last)) : std::nullopt;
    const int shared = 15 - (31 - __builtin_clz(diff));  // the deepest depth both keys share
    // The last lookup ended above that depth, or at it in a merged node: at the same leaf (a
    // merged node holds both cells) or at the same missing child.
    if (shared > last_depth_ || (shared == last_depth_ && last_found_)) {
      last_key_ = key;
      return last_found_ ? std::optional<CellValue>(ValueOf(*last)) : std::nullopt;
    }
    depth = shared;
  } else {
    if (tree.getRoot() == nullptr) return std::nullopt;
    path_[0] = tree.getRoot();
  }
  last_key_ = key;
  const RoiNode* node = static_cast<const RoiNode*>(path_[static_cast<size_t>(depth)]);
  for (; depth < static_cast<int>(kTreeDepth); ++depth) {
    const int bit = static_cast<int>(kTreeDepth) - 1 - depth;
    const unsigned pos =
        ((key.x >> bit) & 1u) | (((key.y >> bit) & 1u) << 1) | (((key.z >> bit) & 1u) << 2);
    if (!tree.nodeChildExists(node, pos)) {
      last_depth_ = depth;
      last_found_ = !tree.nodeHasChildren(node);  // a merged node: its cells' leaf
      if (!last_found_) return std::nullopt;
      return ValueOf(*node);
    }
    node = tree.getNodeChild(node, pos);
    path_[static_cast<size_t>(depth + 1)] = node;
  }
  last_depth_ = static_cast<int>(kTreeDepth);
  last_found_ = true;
  return ValueOf(*node);
}

CellState OccupancyMap::Cursor::State(const CellKey& key) {
  const std::optional<CellValue> value = Find(key);
  return value ? value->state : CellState::kUnknown;
}

CellState OccupancyMap::State(const CellKey& key) const {
  const std::optional<CellValue> value = Find(key);
  return value ? value->state : CellState::kUnknown;
}
CellState OccupancyMap::State(const Eigen::Vector3d& p_W) const {
  const std::optional<CellKey> key = KeyOf(p_W);
  return key ? State(*key) : CellState::kUnknown;
}

std::optional<double> OccupancyMap::Probability(const CellKey& key) const {
  const std::optional<CellValue> value = Find(key);
  if (!value) return std::nullopt;
  return value->probability;
}
std::optional<double> OccupancyMap::Probability(const Eigen::Vector3d& p_W) const {
  const std::optional<CellKey> key = KeyOf(p_W);
  return key ? Probability(*key) : std::nullopt;
}

bool OccupancyMap::IsBlocking(const CellKey& key) const {
  const std::optional<double> p = Probability(key);
  return p && *p > config_.blocking_probability;
}
bool OccupancyMap::IsBlocking(const Eigen::Vector3d& p_W) const {
  const std::optional<CellKey> key = KeyOf(p_W);
  return key && IsBlocking(*key);
}

double OccupancyMap::RoiLogOdds(const CellKey& key) const {
  const std::optional<CellValue> value = Find(key);
  return value ? value->roi_log_odds : 0.0;
}
double OccupancyMap::RoiLogOdds(const Eigen::Vector3d& p_W) const {
  const std::optional<CellKey> key = KeyOf(p_W);
  return key ? RoiLogOdds(*key) : 0.0;
}

bool OccupancyMap::IsRoi(const CellKey& key) const { return RoiLogOdds(key) > 0.0; }
bool OccupancyMap::IsRoi(const Eigen::Vector3d& p_W) const { return RoiLogOdds(p_W) > 0.0; }

double OccupancyMap::InflatedRoi(const CellKey& key) const {
  const double radius_m = config_.roi_inflation_radius_m;
  const double d2 = impl_->roi_index.NearestSquaredDistance(CenterOf(key), radius_m);
  return d2 < radius_m * radius_m ? 1.0 - std::sqrt(d2) / radius_m : 0.0;
}
double OccupancyMap::InflatedRoi(const Eigen::Vector3d& p_W) const {
  const std::optional<CellKey> key = KeyOf(p_W);
  return key ? InflatedRoi(*key) : 0.0;
}

// --- Neighbourhoods ---------------------------------------------------------------------------

const std::array<Eigen::Vector3i, 6>& OccupancyMap::NeighborOffsets6() {
  static const std::array<Eigen::Vector3i, 6> kOffsets = {
      Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(1, 0, 0),  Eigen::Vector3i(0, -1, 0),
      Eigen::Vector3i(0, 1, 0),  Eigen::Vector3i(0, 0, -1), Eigen::Vector3i(0, 0, 1)};
  return kOffsets;
}

const std::array<Eigen::Vector3i, 18>& OccupancyMap::NeighborOffsets18() {
  static const std::array<Eigen::Vector3i, 18> kOffsets = [] {
    std::array<Eigen::Vector3i, 18> offsets;
    size_t n = 0;
    for (const Eigen::Vector3i& face : NeighborOffsets6()) offsets[n++] = face;
    // Edges: two non-zero components, in the order xy, xz, yz, each with signs --, -+, +-, ++.
    for (int a = 0; a < 3; ++a) {
      for (int b = a + 1; b < 3; ++b) {
        for (int sa : {-1, 1}) {
          for (int sb : {-1, 1}) {
            Eigen::Vector3i offset = Eigen::Vector3i::Zero();
            offset[a] = sa;
            offset[b] = sb;
            offsets[n++] = offset;
          }
        }
      }
    }
    return offsets;
  }();
  return kOffsets;
}

namespace {

template <size_t N>
std::array<CellKey, N> OffsetKeys(const CellKey& key,
                                  const std::array<Eigen::Vector3i, N>& offsets) {
  NBV_CHECK_MSG(
      key.x > 0 && key.x < 65535 && key.y > 0 && key.y < 65535 && key.z > 0 && key.z < 65535,
      "a cell on the edge of the key space has no neighbours on one side");
  std::array<CellKey, N> keys;
  for (size_t i = 0; i < N; ++i) {
    keys[i] = {static_cast<std::uint16_t>(key.x + offsets[i].x()),
               static_cast<std::uint16_t>(key.y + offsets[i].y()),
               static_cast<std::uint16_t>(key.z + offsets[i].z())};
  }
  return keys;
}

}  // namespace

std::array<CellKey, 6> OccupancyMap::Neighbors6(const CellKey& key) {
  return OffsetKeys(key, NeighborOffsets6());
}
std::array<CellKey, 18> OccupancyMap::Neighbors18(const CellKey& key) {
  return OffsetKeys(key, NeighborOffsets18());
}

// --- Rays -------------------------------------------------------------------------------------

std::vector<CellKey> OccupancyMap::RayKeys(const Eigen::Vector3d& from_W,
                                           const Eigen::Vector3d& to_W) const {
  // OctoMap works in float coordinates: check the keys of those.
  const std::optional<OcTreeKey> from =
      from_W.allFinite() ? impl_->Key(ToEigen(ToPoint3d(from_W))) : std::nullopt;
  const std::optional<OcTreeKey> to =
      to_W.allFinite() ? impl_->Key(ToEigen(ToPoint3d(to_W))) : std::nullopt;
  if (!from || !to) return {};
  octomap::KeyRay& ray = ThreadKeyRay();
  // The DDA visits at most the L1 distance in cells, plus one.
  int l1_cells = 0;
  for (int axis = 0; axis < 3; ++axis) l1_cells += std::abs(int{(*from)[axis]} - int{(*to)[axis]});
  NBV_CHECK_MSG(static_cast<size_t>(l1_cells) + 2 < ray.sizeMax(),
                "RayKeys: segment too long for OctoMap's ray buffer");
  impl_->tree.computeRayKeys(ToPoint3d(from_W), ToPoint3d(to_W), ray);
  std::vector<CellKey> keys;
  keys.reserve(ray.size());
  for (const OcTreeKey& k : ray) keys.push_back(ToCellKey(k));
  return keys;
}

// --- The whole map ----------------------------------------------------------------------------

void OccupancyMap::ForEachLeaf(const std::function<void(const LeafBlock&)>& visit) const {
  impl_->tree.VisitLeaves(OcTreeKey(0, 0, 0), OcTreeKey(65535, 65535, 65535),
                          [&](const RoiNode& node, const OcTreeKey& min_key, unsigned depth) {
                            visit({ToCellKey(min_key), 1 << (kTreeDepth - depth), ValueOf(node)});
                          });
}

namespace {

// Appends the cells of a leaf with keys in [lo, hi], in Morton order.
void AppendCells(const OcTreeKey& min_key, int size, const OcTreeKey& lo, const OcTreeKey& hi,
                 std::vector<CellKey>* keys) {
  if (size == 1) {
    keys->push_back(ToCellKey(min_key));
    return;
  }
  if (int{min_key[0]} >= lo[0] && int{min_key[0]} + size - 1 <= hi[0] && int{min_key[1]} >= lo[1] &&
      int{min_key[1]} + size - 1 <= hi[1] && int{min_key[2]} >= lo[2] &&
      int{min_key[2]} + size - 1 <= hi[2]) {
    // Wholly inside: the cells in Morton order are the codes min..min + size^3 - 1.
    const std::uint64_t base = Morton(min_key);
    const std::uint64_t n = std::uint64_t(size) * size * size;
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t code = base | i;
      keys->push_back({Compact3(code), Compact3(code >> 1), Compact3(code >> 2)});
    }
    return;
  }
  const int half = size / 2;
  for (unsigned pos = 0; pos < 8; ++pos) {
    OcTreeKey child = min_key;
    bool outside = false;
    for (int axis = 0; axis < 3; ++axis) {
      if (pos & (1u << axis)) child[axis] = static_cast<octomap::key_type>(child[axis] + half);
      outside |= int{child[axis]} + half - 1 < lo[axis] || child[axis] > hi[axis];
    }
    if (!outside) AppendCells(child, half, lo, hi, keys);
  }
}

}  // namespace

std::vector<CellKey> OccupancyMap::CellKeys(CellState state) const {
  return CellKeys(state, Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-impl_->half_extent_m),
                                             Eigen::Vector3d::Constant(impl_->half_extent_m)));
}

std::vector<CellKey> OccupancyMap::CellKeys(CellState state,
                                            const Eigen::AlignedBox3d& box_W) const {
  NBV_CHECK_MSG(state != CellState::kUnknown, "CellKeys lists observed cells only");
  std::vector<CellKey> keys;
  if (box_W.isEmpty() || !box_W.min().allFinite() || !box_W.max().allFinite()) return keys;
  // Keys of the cells whose centre lies in the box: centre(k) = (k - 32768 + 0.5) * resolution,
  // estimated, then settled against CenterCoordinate itself so that the box is exactly closed.
  OcTreeKey lo, hi;
  const double r = config_.resolution_m;
  for (int axis = 0; axis < 3; ++axis) {
    const double min = box_W.min()[axis];
    const double max = box_W.max()[axis];
    int first = static_cast<int>(std::clamp(std::ceil(min / r - 0.5) + kKeyCenter, 0.0, 65535.0));
    int last = static_cast<int>(std::clamp(std::floor(max / r - 0.5) + kKeyCenter, 0.0, 65535.0));
    while (first > 0 && CenterCoordinate(first - 1, r) >= min) --first;
    while (first <= 65535 && CenterCoordinate(first, r) < min) ++first;
    while (last < 65535 && CenterCoordinate(last + 1, r) <= max) ++last;
    while (last >= 0 && CenterCoordinate(last, r) > max) --last;
    if (first > last) return keys;
    lo[axis] = static_cast<octomap::key_type>(first);
    hi[axis] = static_cast<octomap::key_type>(last);
  }
  if (state == CellState::kOccupied) {
    for (const std::uint64_t code : impl_->occupied_codes) {
      const CellKey k{Compact3(code), Compact3(code >> 1), Compact3(code >> 2)};
      if (k.x >= lo[0] && k.x <= hi[0] && k.y >= lo[1] && k.y <= hi[1] && k.z >= lo[2] &&
          k.z <= hi[2]) {
        keys.push_back(k);
      }
    }
    return keys;
  }
  impl_->tree.VisitLeaves(lo, hi,
                          [&](const RoiNode& node, const OcTreeKey& min_key, unsigned depth) {
                            if (StateOfLogOdds(node.getLogOdds()) != state) return;
                            AppendCells(min_key, 1 << (kTreeDepth - depth), lo, hi, &keys);
                          });
  return keys;
}

std::vector<CellKey> OccupancyMap::RoiKeys() const {
  std::vector<CellKey> keys(impl_->roi_keys.begin(), impl_->roi_keys.end());
  std::sort(keys.begin(), keys.end(),
            [](const CellKey& a, const CellKey& b) { return Morton(a) < Morton(b); });
  return keys;
}

size_t OccupancyMap::NumRoiCells() const { return impl_->roi_keys.size(); }

size_t OccupancyMap::NumObservedCells() const { return impl_->num_observed_cells; }

Eigen::AlignedBox3d OccupancyMap::ObservedBounds() const {
  const KeyBox& box = impl_->observed_box;
  if (box.empty) return Eigen::AlignedBox3d();
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * config_.resolution_m);
  return Eigen::AlignedBox3d(CenterOf(ToCellKey(box.lo)) - half,
                             CenterOf(ToCellKey(box.hi)) + half);
}

size_t OccupancyMap::MemoryBytes() const {
  return impl_->tree.memoryUsage() + impl_->roi_index.MemoryBytes() +
         impl_->roi_keys.size() * (sizeof(CellKey) + 2 * sizeof(void*));
}

}  // namespace nbv::mapping
