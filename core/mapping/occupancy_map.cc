#include "core/mapping/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <unordered_set>
#include <utility>

#include <octomap/OcTree.h>
#include <octomap/OcTreeKey.h>
#include <octomap/octomap_types.h>

#include "core/common/check.h"
#include "core/common/radix_sort.h"
#include "core/config/config_check.h"
#include "core/mapping/internal/insertion_scratch.h"
#include "core/mapping/internal/keys.h"
#include "core/mapping/internal/morton.h"
#include "core/mapping/internal/ray_trace.h"
#include "core/mapping/internal/roi_index.h"
#include "core/mapping/internal/roi_octree.h"
#include "core/mapping/occupied_voxels.h"

namespace nbv::mapping {
namespace {

using internal::CenterCoordinate;
using internal::Compact3;
using internal::KeyBox;
using internal::kHitFruit;
using internal::kHitOther;
using internal::kKeyCenter;
using internal::kKindBits;
using internal::kMiss;
using internal::kTreeDepth;
using internal::MarkRay;
using internal::MaxRayCells;
using internal::Morton;
using internal::RadixSortByMorton;
using internal::RayMarks;
using internal::RoiIndex;
using internal::RoiNode;
using internal::RoiOcTree;
using internal::ToCellKey;
using internal::ToOcTreeKey;
using internal::TraceRay;
using internal::UnpackKey;
using internal::UpdateKind;
using internal::UpdateOccupiedCodes;
using internal::VisitedCells;
using octomap::OcTreeKey;

// Coordinates beyond this are garbage (as in TsdfMap): it keeps distances and keys well defined.
constexpr double kMaxAbsCoordinateM = 1e5;

double Logit(double p) { return std::log(p / (1.0 - p)); }

bool IsSane(const Eigen::Vector3d& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxAbsCoordinateM;
}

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

// The state of a cell whose leaf is `node` (nullptr: never observed).
CellState StateOfLeaf(const RoiNode* node) {
  return node == nullptr ? CellState::kUnknown : StateOfLogOdds(node->log_odds);
}

CellValue ValueOf(const RoiNode& node) {
  return {StateOfLogOdds(node.log_odds), node.Probability(),
          static_cast<double>(node.roi_log_odds)};
}

octomap::point3d ToPoint3d(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

Eigen::Vector3d ToEigen(const octomap::point3d& p) { return {p.x(), p.y(), p.z()}; }

// The cell of a Morton code.
[[gnu::always_inline]] inline CellKey CellKeyOfCode(std::uint64_t code) {
  return {Compact3(code), Compact3(code >> 1), Compact3(code >> 2)};
}

// OctoMap's key ray, reused per thread: constructing one allocates and clears 100000 keys.
octomap::KeyRay& ThreadKeyRay() {
  thread_local octomap::KeyRay ray;
  return ray;
}

}  // namespace

// --- OccupancyMap -----------------------------------------------------------------------------

struct OccupancyMap::Impl {
  explicit Impl(const OccupancyConfig& config)
      : key_space(config.resolution_m),
        tree(MakeRules(config)),
        half_extent_m(kKeyCenter * config.resolution_m) {}

  // An empty OctoMap tree of the map's resolution, for OctoMap's own key arithmetic (a point's
  // key, the keys of a ray); the cells live in `tree`.
  octomap::OcTree key_space;
  RoiOcTree tree;
  double half_extent_m;  // the key space covers [-half_extent_m, half_extent_m) per axis
  // Iteration order reaches no result: it is only copied into a vector that is then sorted by a
  // total order (RoiIndex::Build: bucket, then key; RoiKeys: Morton code, one per key).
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
    Scratch(Scratch&&) = default;
    Scratch& operator=(Scratch&&) = default;

    VisitedCells visited;
    std::vector<OcTreeKey> fruit_hits, other_hits, cut_ends, hit_cells;
    std::vector<std::uint64_t> updates, sort_scratch, merged_codes;
    RoiOcTree::Changes tree_changes;
  };
  Scratch scratch;

  std::optional<OcTreeKey> Key(const Eigen::Vector3d& p_W) const {
    if (!p_W.allFinite() || p_W.cwiseAbs().maxCoeff() >= half_extent_m) return std::nullopt;
    OcTreeKey key;
    if (!key_space.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), key)) return std::nullopt;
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
    // The insertion scratch stays with this map (unless moved from): its memory is reused.
    if (impl_ != nullptr) copy.impl_->scratch = std::move(impl_->scratch);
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
  const bool by_index = x.visited.UsesBits() && x.visited.InBox(*origin_key);
  auto trace_by_key = [&](const OcTreeKey& end) {
    TraceRay(origin, *origin_key, end, resolution_m, [&](const OcTreeKey& k) {
      if (x.visited.Insert(k)) add_update(k, kMiss);
    });
  };
  if (by_index) {
    // Rays inside the bitset are walked by MarkRay, whose loop keeps its state in registers: the
    // update list and the bitset's dirty-word list get room for each ray's cells ahead, and the
    // ray's new cells go into the update list as packed keys, made update words afterwards.
    const std::uint64_t origin_index = x.visited.IndexOf(*origin_key);
    RayMarks marks;
    marks.words = x.visited.Words();
    marks.num_bits = x.visited.NumBits();
    for (int axis = 0; axis < 3; ++axis) {
      marks.stride[axis] = static_cast<std::int64_t>(x.visited.Stride(axis));
    }
    marks.lo = x.visited.Lo();
    size_t num_updates = x.updates.size();
    auto to_update_words = [&](size_t begin) {
      for (size_t j = begin; j < num_updates; ++j) {
        x.updates[j] = Morton(UnpackKey(x.updates[j])) << kKindBits | kMiss;
      }
    };
    for (const auto* ends : {&x.hit_cells, &x.cut_ends}) {
      for (const OcTreeKey& end : *ends) {
        bool inside = false;
        if (x.visited.InBox(end)) {
          const std::uint64_t room = MaxRayCells(*origin_key, end);
          if (x.updates.size() < num_updates + room) {
            x.updates.resize(num_updates + room + internal::kRoomSlack);
          }
          const size_t begin = num_updates;
          marks.cells = x.updates.data() + begin;
          marks.dirty = x.visited.DirtyRoom(room);
          std::uint64_t last;
          inside = MarkRay(origin, *origin_key, origin_index, end, resolution_m, &marks, &last);
          x.visited.EndDirty(marks.dirty);
          num_updates = static_cast<size_t>(marks.cells - x.updates.data());
          NBV_DCHECK(num_updates - begin <= room);
          to_update_words(begin);
          if (num_updates > begin) {
            updated_box.Extend(*origin_key);
            updated_box.Extend(UnpackKey(last));
          }
        }
        if (!inside) {
          // An end outside the bitset, or (never seen) a ray that left its box: the cells
          // MarkRay marked are in the set already.
          x.updates.resize(num_updates);
          trace_by_key(end);
          num_updates = x.updates.size();
        }
      }
    }
    x.updates.resize(num_updates);
  } else {
    for (const auto* ends : {&x.hit_cells, &x.cut_ends}) {
      for (const OcTreeKey& end : *ends) trace_by_key(end);
    }
  }
  summary.num_free_cells = x.updates.size() - summary.num_hit_cells;

  // 4. One pass over the tree in octree order.
  RadixSortByMorton(&x.updates, &x.sort_scratch);
  summary.num_new_cells = m.tree.ApplySorted(x.updates, &x.tree_changes);
  UpdateOccupiedCodes(x.tree_changes, &m.occupied_codes, &x.merged_codes);
  m.num_observed_cells += summary.num_new_cells;
  m.observed_box.Extend(updated_box);

  // 5. ROI membership changes only in hit cells, which ApplySorted reported.
  bool roi_changed = false;
  for (const std::uint64_t hit : x.tree_changes.hits) {
    const std::uint64_t code = hit >> 1;
    const CellKey key = CellKeyOfCode(code);
    if (hit & 1) {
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
  const RoiNode* node = impl_->tree.Search(ToOcTreeKey(key));
  if (node == nullptr) return std::nullopt;
  return ValueOf(*node);
}

OccupancyMap::Cursor::Cursor(const OccupancyMap& map) : map_(&map) {}

const void* OccupancyMap::Cursor::FindNode(const CellKey& key) {
  const RoiOcTree& tree = map_->impl_->tree;
  // OcTreeBaseImpl::search, resumed. The node at depth d is fixed by key bits 15 .. 16 - d, so two
  // keys that first differ in bit h share the nodes of depths 0 .. 15 - h.
  int depth = 0;
  if (last_depth_ >= 0) {
    const unsigned diff = static_cast<unsigned>((key.x ^ last_key_.x) | (key.y ^ last_key_.y) |
                                                (key.z ^ last_key_.z));
    const RoiNode* last = static_cast<const RoiNode*>(path_[static_cast<size_t>(last_depth_)]);
    if (diff == 0) return last_found_ ? last : nullptr;
    const int shared = 15 - (31 - __builtin_clz(diff));  // the deepest depth both keys share
    // The last lookup ended above that depth, or at it in a merged node: at the same leaf (a
    // merged node holds both cells) or at the same missing child.
    if (shared > last_depth_ || (shared == last_depth_ && last_found_)) {
      last_key_ = key;
      return last_found_ ? last : nullptr;
    }
    depth = shared;
  } else {
    if (tree.Root() == nullptr) return nullptr;
    path_[0] = tree.Root();
  }
  last_key_ = key;
  const RoiNode* node = static_cast<const RoiNode*>(path_[static_cast<size_t>(depth)]);
  for (; depth < static_cast<int>(kTreeDepth); ++depth) {
    if (!node->HasChildren()) {  // a merged node: its cells' leaf
      last_depth_ = depth;
      last_found_ = true;
      return node;
    }
    const int bit = static_cast<int>(kTreeDepth) - 1 - depth;
    const unsigned pos =
        ((key.x >> bit) & 1u) | (((key.y >> bit) & 1u) << 1) | (((key.z >> bit) & 1u) << 2);
    const RoiNode* child = tree.Child(*node, pos);
    if (child == nullptr) {
      last_depth_ = depth;
      last_found_ = false;
      return nullptr;
    }
    node = child;
    path_[static_cast<size_t>(depth + 1)] = node;
  }
  last_depth_ = static_cast<int>(kTreeDepth);
  last_found_ = true;
  return node;
}

std::optional<CellValue> OccupancyMap::Cursor::Find(const CellKey& key) {
  const RoiNode* node = static_cast<const RoiNode*>(FindNode(key));
  if (node == nullptr) return std::nullopt;
  return ValueOf(*node);
}

// The state alone needs no probability (an exp per lookup).
CellState OccupancyMap::Cursor::State(const CellKey& key) {
  return StateOfLeaf(static_cast<const RoiNode*>(FindNode(key)));
}

CellState OccupancyMap::State(const CellKey& key) const {
  return StateOfLeaf(impl_->tree.Search(ToOcTreeKey(key)));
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

std::vector<CellKey> OccupancyMap::InOctreeOrder(const std::vector<CellKey>& keys) {
  std::vector<std::uint64_t> codes;
  codes.reserve(keys.size());
  for (const CellKey& k : keys) codes.push_back(Morton(k));
  std::vector<std::uint64_t> scratch;
  RadixSort48(&codes, &scratch, 0);
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  std::vector<CellKey> sorted;
  sorted.reserve(codes.size());
  for (const std::uint64_t code : codes) sorted.push_back(CellKeyOfCode(code));
  return sorted;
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
  impl_->key_space.computeRayKeys(ToPoint3d(from_W), ToPoint3d(to_W), ray);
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
      keys->push_back(CellKeyOfCode(code));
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
    keys.reserve(impl_->occupied_codes.size());
    for (const std::uint64_t code : impl_->occupied_codes) {
      const CellKey k = CellKeyOfCode(code);
      if (k.x >= lo[0] && k.x <= hi[0] && k.y >= lo[1] && k.y <= hi[1] && k.z >= lo[2] &&
          k.z <= hi[2]) {
        keys.push_back(k);
      }
    }
    return keys;
  }
  impl_->tree.VisitLeaves(lo, hi,
                          [&](const RoiNode& node, const OcTreeKey& min_key, unsigned depth) {
                            if (StateOfLogOdds(node.log_odds) != state) return;
                            AppendCells(min_key, 1 << (kTreeDepth - depth), lo, hi, &keys);
                          });
  return keys;
}

// Defined here, beside the keys' own arithmetic, so that OccupiedCells' loop inlines it.
Eigen::Vector3i VoxelCellOf(const CellKey& key) {
  return Eigen::Vector3i(int{key.x} - kKeyCenter, int{key.y} - kKeyCenter, int{key.z} - kKeyCenter);
}

std::vector<Eigen::Vector3i> OccupancyMap::OccupiedCells() const {
  // Every key's cell centre lies in the map's box, so CellKeys(kOccupied) lists every code.
  std::vector<Eigen::Vector3i> cells(impl_->occupied_codes.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    cells[i] = VoxelCellOf(CellKeyOfCode(impl_->occupied_codes[i]));
  }
  return cells;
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
  return impl_->tree.MemoryBytes() + impl_->roi_index.MemoryBytes() +
         impl_->roi_keys.size() * (sizeof(CellKey) + 2 * sizeof(void*));
}

}  // namespace nbv::mapping
