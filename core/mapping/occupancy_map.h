#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/config/archive.h"
#include "core/geometry/point_cloud.h"

namespace nbv::mapping {

// The occupancy map (an OctoMap, 1 cm cells by default) with RVP's region-of-interest (ROI) layer
// in the same octree. Probabilities are given as probabilities; the map stores their log-odds.
struct OccupancyConfig {
  // Cell size. OctoMap's 16-bit keys then span +-32768 cells per axis (+-327.68 m at 1 cm).
  double resolution_m = 0.01;
  // Occupancy update of a cell hit by a point (its end point) and of a cell a ray passes.
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  // Occupancy probabilities are clamped to [clamp_min, clamp_max] after every update.
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  // Points up to this far from the sensor are ray-cast and hit their cell; farther points only
  // clear free space up to this distance (OctoMap's maxrange semantics).
  double max_range_m = 3.0;
  // Ray gains stop at cells with p > blocking_probability (the baseline's 0.6).
  double blocking_probability = 0.6;
  // ROI update of a hit cell: += logit(roi_prob_fruit) if a fruit point fell in it, else
  // += logit(roi_prob_other) (RVP's insertRegionScan). A cell is ROI iff its ROI log-odds > 0.
  double roi_prob_fruit = 0.7;
  double roi_prob_other = 0.4;
  // ROI log-odds are clamped to [logit(roi_clamp_min), logit(roi_clamp_max)], as RVP clamps them
  // with the occupancy bounds: a fruit cell seen 50 times stays revisable by a few non-fruit views.
  double roi_clamp_min = 0.12;
  double roi_clamp_max = 0.97;
  // InflatedRoi falls off linearly from 1 at an ROI cell to 0 at this distance (RVP: 0.3 m).
  double roi_inflation_radius_m = 0.3;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("resolution_m", &resolution_m, config::Range::Closed(0.001, 1.0));
    a->Visit("prob_hit", &prob_hit, config::Range{0.5, 1.0, true, true});
    a->Visit("prob_miss", &prob_miss, config::Range{0.0, 0.5, true, true});
    a->Visit("clamp_min", &clamp_min, config::Range{0.0, 0.5, true, true});
    a->Visit("clamp_max", &clamp_max, config::Range{0.5, 1.0, true, true});
    a->Visit("max_range_m", &max_range_m, config::Range{0.0, 100.0, true, false});
    a->Visit("blocking_probability", &blocking_probability, config::Range{0.5, 1.0, false, true});
    a->Visit("roi_prob_fruit", &roi_prob_fruit, config::Range{0.5, 1.0, true, true});
    a->Visit("roi_prob_other", &roi_prob_other, config::Range{0.0, 0.5, true, false});
    a->Visit("roi_clamp_min", &roi_clamp_min, config::Range{0.0, 0.5, true, true});
    a->Visit("roi_clamp_max", &roi_clamp_max, config::Range{0.5, 1.0, true, true});
    a->Visit("roi_inflation_radius_m", &roi_inflation_radius_m,
             config::Range{0.0, 10.0, true, false});
    // OctoMap's ray buffer holds 100000 cells; a ray crosses at most sqrt(3) * length cells.
    a->Require(max_range_m < 50000.0 * resolution_m, "max_range_m",
               "must be < 50000 * resolution_m (OctoMap's ray buffer holds 100000 cells)");
  }
};

// Unknown: never observed (no octree node), or log-odds exactly 0 (p = 0.5, as RVP counts it).
// Free: p < 0.5. Occupied: p > 0.5.
enum class CellState { kUnknown, kFree, kOccupied };

// The integer index of a cell, OctoMap's key without OctoMap's type: the cell with key k spans
// [(k - 32768) * resolution, (k - 32767) * resolution) along its axis.
struct CellKey {
  std::uint16_t x = 0;
  std::uint16_t y = 0;
  std::uint16_t z = 0;

  friend bool operator==(const CellKey& a, const CellKey& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend bool operator!=(const CellKey& a, const CellKey& b) { return !(a == b); }
  // Lexicographic: x, then y, then z.
  friend bool operator<(const CellKey& a, const CellKey& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
  }
};

struct CellKeyHash {
  size_t operator()(const CellKey& k) const {
    std::uint64_t h = (std::uint64_t{k.x} << 32) | (std::uint64_t{k.y} << 16) | k.z;
    h = (h ^ (h >> 31)) * 0x7fb5d329728ea185ull;
    return static_cast<size_t>(h ^ (h >> 27));
  }
};

// What is known about one observed cell.
struct CellValue {
  CellState state = CellState::kUnknown;
  double probability = 0.5;   // occupancy
  double roi_log_odds = 0.0;  // > 0: ROI
};

// A leaf of the octree: a cube of size_cells^3 cells with keys min_key + [0, size_cells) along
// each axis, all with the same value. size_cells is a power of two, 1 for a single cell; larger
// leaves are OctoMap's pruned nodes (eight equal children merged).
struct LeafBlock {
  CellKey min_key;
  int size_cells = 1;
  CellValue value;
};

// What one Insert call did. Skipped points are expected input (invalid depth, noise), not errors.
struct OccupancyInsertionSummary {
  bool origin_valid = true;            // false: non-finite origin or outside the map, nothing done
  size_t num_points_hit = 0;           // within max_range_m: ray-cast and hit their cell
  size_t num_points_beyond_range = 0;  // free space up to max_range_m only, no hit
  size_t num_points_non_finite = 0;    // NaN or inf coordinates, or beyond 1e5 m
  size_t num_points_outside_map = 0;   // their cell (or cut-off end) lies outside the key range
  size_t num_points_at_origin = 0;     // in the sensor's own cell: no ray, no hit
  size_t num_hit_cells = 0;            // distinct cells updated with a hit (after downsampling)
  size_t num_fruit_cells = 0;          // of those, cells with a fruit point: ROI += fruit
  size_t num_free_cells = 0;           // distinct cells updated with a miss
  size_t num_new_cells = 0;            // cells observed for the first time
};

// OctoMap's occupancy octree, cell for cell, whose nodes also carry the ROI log-odds (like a
// custom OctoMap node type), kept in a compact layout of its own (core/mapping/internal/
// roi_octree.h) and checked against OctoMap's own insertion on rendered frames; OctoMap's key
// arithmetic is used as is. OctoMap itself stays inside the .cc file.
//
// Insertion (Insert) follows OctoMap's insertPointCloud with discretisation and a maxrange:
// - Non-finite points and points in the sensor's own cell are dropped.
// - Points within max_range_m of the origin (tested per point) are downsampled to one per cell;
//   the cell is a fruit cell if any of its points is a fruit point. Each such cell gets a hit,
//   and every cell that the ray from the origin to the cell's centre crosses before it gets a
//   miss: exactly the cells of OctoMap's computeRayKeys (see RayKeys).
// - A point beyond max_range_m is cut to the point at max_range_m on its own ray; the rays to the
//   centres of the (distinct) cells of those cut-off points give misses, the cut-off cells
//   nothing. (OctoMap with discretize first snaps each point to its cell's centre and tests the
//   centre: a cell whose centre is within maxrange is a hit; for a centre beyond, the ray to the
//   centre is cut at maxrange and cast to the cut-off point itself, its cell getting nothing. Ours
//   tests each point, cuts a far point on its own ray and casts to the centre of the cut-off
//   cell, so that the points cut off within one cell share one ray.)
// - Each cell is updated at most once per call, and a hit wins over a miss (as in OctoMap).
// - Hit cells also get their ROI update (OccupancyConfig::roi_prob_*); other cells keep theirs.
// The cost grows with the free volume seen, ~40-55 ns per free cell on one core: ~40 ms for a
// 640 x 480 view of a wall at 1 m (0.7 M free cells), ~0.5 s for one at 3 m (12 M free cells).
//
// Pruning (OctoMap merges eight equal children into their parent) stays on: two nodes are equal
// only if both their occupancy and their ROI log-odds are equal, so a merged node speaks for all
// its cells in both layers, and a node is expanded again before any of its cells changes.
// Queries read leaves only; an inner node carries the maximum of its children in both layers.
//
// A value type: copies are deep, moves are cheap (a moved-from map may only be assigned to or
// destroyed). Insertion is deterministic: the same inputs give the same map, and every query that
// lists cells lists them in a fixed order. Const queries may run concurrently.
class OccupancyMap {
 public:
  // The config must satisfy the ranges of OccupancyConfig::Serialize (NBV_CHECK).
  explicit OccupancyMap(const OccupancyConfig& config = {});
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap& other);
  OccupancyMap(OccupancyMap&& other) noexcept;
  OccupancyMap& operator=(OccupancyMap&& other) noexcept;

  // Inserts one view seen from origin_W (the sensor centre), see above. is_fruit is empty (no
  // fruit points) or has one flag per point (NBV_CHECK). An empty cloud is a no-op.
  OccupancyInsertionSummary Insert(const std::vector<Eigen::Vector3d>& points_W,
                                   const std::vector<std::uint8_t>& is_fruit,
                                   const Eigen::Vector3d& origin_W);
  // The same with the cloud's fruit flags.
  OccupancyInsertionSummary Insert(const PointCloud& cloud_W, const Eigen::Vector3d& origin_W);

  // --- Keys and coordinates ---
  // The cell containing p_W; nullopt when p_W is not finite or outside the map's key range.
  std::optional<CellKey> KeyOf(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d CenterOf(const CellKey& key) const;
  double resolution_m() const { return config_.resolution_m; }

  // --- Cells --- (a point outside the map or not finite is in an unknown cell)
  // The value of an observed cell; nullopt if the cell was never observed.
  std::optional<CellValue> Find(const CellKey& key) const;
  CellState State(const CellKey& key) const;
  CellState State(const Eigen::Vector3d& p_W) const;
  // Occupancy probability of an observed cell, nullopt if never observed.
  std::optional<double> Probability(const CellKey& key) const;
  std::optional<double> Probability(const Eigen::Vector3d& p_W) const;
  // p > blocking_probability (never for an unobserved cell).
  bool IsBlocking(const CellKey& key) const;
  bool IsBlocking(const Eigen::Vector3d& p_W) const;
  // ROI log-odds (0 for a cell never hit) and ROI membership (log-odds > 0).
  double RoiLogOdds(const CellKey& key) const;
  double RoiLogOdds(const Eigen::Vector3d& p_W) const;
  bool IsRoi(const CellKey& key) const;
  bool IsRoi(const Eigen::Vector3d& p_W) const;
  // max(0, 1 - d / roi_inflation_radius_m), d the distance between the centres of this cell and
  // of the nearest ROI cell: 1 at an ROI cell, 0 at roi_inflation_radius_m and beyond, 0 when
  // there is no ROI cell. Served from an index of ROI cell centres rebuilt by Insert.
  double InflatedRoi(const CellKey& key) const;
  double InflatedRoi(const Eigen::Vector3d& p_W) const;  // of the cell containing p_W

  // Many lookups of cells near one another (the neighbours of a cell, the cells along a ray), each
  // answered as Find answers it, faster: the cursor keeps the octree path of its last lookup and
  // starts the next one at the deepest node the two keys share, instead of at the root. The map
  // must outlive the cursor and must not change while it is used.
  class Cursor {
   public:
    explicit Cursor(const OccupancyMap& map);
    std::optional<CellValue> Find(const CellKey& key);
    CellState State(const CellKey& key);

   private:
    // The leaf holding the cell (an internal node type), or nullptr if it was never observed.
    const void* FindNode(const CellKey& key);

    const OccupancyMap* map_;
    CellKey last_key_;
    int last_depth_ = -1;      // depth of the node the last lookup ended at; -1: no lookup yet
    bool last_found_ = false;  // whether that node is the leaf of last_key_ (else: none)
    std::array<const void*, 17> path_{};  // the octree nodes from the root (depth 0) down
  };
  // The keys in octree order (Morton order, as CellKeys lists them), each once. A cursor that
  // looks them up in this order descends each octree node once; in CellKey order (x first), it
  // re-descends from near the root wherever y or z jumps back.
  static std::vector<CellKey> InOctreeOrder(const std::vector<CellKey>& keys);

  // --- Neighbourhoods --- (no map lookups; the key must not lie on the edge of the key space)
  // The 6 face neighbours, in the order -x, +x, -y, +y, -z, +z.
  static const std::array<Eigen::Vector3i, 6>& NeighborOffsets6();
  // The 6 face neighbours as above, then the 12 edge neighbours (two non-zero offsets).
  static const std::array<Eigen::Vector3i, 18>& NeighborOffsets18();
  static std::array<CellKey, 6> Neighbors6(const CellKey& key);
  static std::array<CellKey, 18> Neighbors18(const CellKey& key);

  // --- Rays ---
  // The cells the segment from_W -> to_W crosses, in order, from the cell containing from_W
  // (included) up to the cell containing to_W (excluded): OctoMap's computeRayKeys, the ray of
  // an insertion. Empty when both lie in one cell, when either is not finite or outside the map.
  // The segment must be shorter than ~50000 cells (NBV_CHECK).
  std::vector<CellKey> RayKeys(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;

  // --- The whole map ---
  // Every leaf (observed space only), in octree order (Morton order of min_key).
  void ForEachLeaf(const std::function<void(const LeafBlock&)>& visit) const;
  // The cells in state kFree or kOccupied (NBV_CHECK: not kUnknown), merged leaves expanded to
  // single cells, in Morton order. A free leaf may hold many cells: prefer the box overload.
  std::vector<CellKey> CellKeys(CellState state) const;
  // The same, restricted to cells whose centre lies in box_W (closed); subtrees outside the box
  // are not visited.
  std::vector<CellKey> CellKeys(CellState state, const Eigen::AlignedBox3d& box_W) const;
  // The occupied cells of CellKeys(kOccupied), in its order, each as its key minus 32768 on
  // every axis (mapping::VoxelCellOf: the cell indices of a VoxelSet at the map's resolution),
  // without the keys in between: for the motion planner's snapshot after every view.
  std::vector<Eigen::Vector3i> OccupiedCells() const;
  // The ROI cells, in Morton order.
  std::vector<CellKey> RoiKeys() const;
  size_t NumRoiCells() const;
  // Cells observed at least once (whatever their state).
  size_t NumObservedCells() const;
  // The smallest box holding every observed cell (empty box when none is).
  Eigen::AlignedBox3d ObservedBounds() const;
  // Memory of the octree's node blocks (in use or free for reuse) plus the ROI index.
  size_t MemoryBytes() const;

  const OccupancyConfig& config() const { return config_; }

 private:
  struct Impl;  // the octree and the ROI index, defined in the .cc file

  OccupancyConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::mapping
