#include "core/mapping/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/yaml_archive.h"

namespace nbv::mapping {

// Readable keys in gtest messages (found by argument-dependent lookup, hence here).
void PrintTo(const CellKey& k, std::ostream* os) {
  *os << "(" << k.x << ", " << k.y << ", " << k.z << ")";
}

namespace {

constexpr double kResolutionM = 0.01;  // OccupancyConfig's default
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Log-odds are stored as floats: probabilities are exact to ~1e-7.
constexpr double kProbabilityTolerance = 1e-6;

double Logit(double p) { return std::log(p / (1.0 - p)); }
double Probability(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }

// Centre of the cell (i, j, k) counted from the world origin: cell i spans [i, i + 1) cm.
Eigen::Vector3d Cell(int i, int j = 0, int k = 0) {
  return ((Eigen::Vector3d(i, j, k).array() + 0.5) * kResolutionM).matrix();
}
const Eigen::Vector3d kOrigin_W = Cell(0);

CellKey KeyAt(const OccupancyMap& map, const Eigen::Vector3d& p_W) {
  const std::optional<CellKey> key = map.KeyOf(p_W);
  EXPECT_TRUE(key.has_value()) << "no key for " << p_W.transpose();
  return key.value_or(CellKey{});
}

std::vector<CellKey> KeysAlongX(const OccupancyMap& map, int first, int last) {
  std::vector<CellKey> keys;
  const int step = first <= last ? 1 : -1;
  for (int i = first; i != last + step; i += step) keys.push_back(KeyAt(map, Cell(i)));
  return keys;
}

std::vector<CellKey> Sorted(std::vector<CellKey> keys) {
  std::sort(keys.begin(), keys.end());
  return keys;
}

// Every leaf as a comparable tuple: (key, size, state, probability, ROI log-odds).
using LeafTuple = std::tuple<std::uint16_t, std::uint16_t, std::uint16_t, int, int, double, double>;
std::vector<LeafTuple> Leaves(const OccupancyMap& map) {
  std::vector<LeafTuple> leaves;
  map.ForEachLeaf([&](const LeafBlock& leaf) {
    leaves.emplace_back(leaf.min_key.x, leaf.min_key.y, leaf.min_key.z, leaf.size_cells,
                        static_cast<int>(leaf.value.state), leaf.value.probability,
                        leaf.value.roi_log_odds);
  });
  return leaves;
}

// Inserts one point (a fruit point if is_fruit) seen from kOrigin_W.
OccupancyInsertionSummary InsertPoint(OccupancyMap* map, const Eigen::Vector3d& p_W,
                                      bool is_fruit = false) {
  return map->Insert({p_W}, {static_cast<std::uint8_t>(is_fruit ? 1 : 0)}, kOrigin_W);
}

// --- Keys ---------------------------------------------------------------------------------------

TEST(OccupancyMapKeyTest, KeysCountCellsFromTheWorldOrigin) {
  const OccupancyMap map;
  EXPECT_EQ(KeyAt(map, Eigen::Vector3d(0.0, 0.0, 0.0)), (CellKey{32768, 32768, 32768}));
  EXPECT_EQ(KeyAt(map, Eigen::Vector3d(0.0099, -0.0001, 0.105)), (CellKey{32768, 32767, 32778}));
  EXPECT_TRUE(map.CenterOf(CellKey{32768, 32767, 32778})
                  .isApprox(Eigen::Vector3d(0.005, -0.005, 0.105), 1e-12));
  const Eigen::Vector3d p_W(-1.234, 0.567, 2.001);
  EXPECT_LE((map.CenterOf(KeyAt(map, p_W)) - p_W).cwiseAbs().maxCoeff(), kResolutionM / 2 + 1e-12)
      << "the key's centre must lie within half a cell of the point";
}

TEST(OccupancyMapKeyTest, NoKeyOutsideTheMapOrForNonFinitePoints) {
  const OccupancyMap map;  // 1 cm: the key space spans +-327.68 m
  EXPECT_FALSE(map.KeyOf(Eigen::Vector3d(400.0, 0.0, 0.0)).has_value());
  EXPECT_FALSE(map.KeyOf(Eigen::Vector3d(kNaN, 0.0, 0.0)).has_value());
  EXPECT_FALSE(map.KeyOf(Eigen::Vector3d(0.0, kInf, 0.0)).has_value());
  EXPECT_TRUE(map.KeyOf(Eigen::Vector3d(327.0, -327.0, 0.0)).has_value());
}

// --- One ray ------------------------------------------------------------------------------------

TEST(OccupancyMapRayTest, SingleRayFreesTheCellsBeforeTheHitAndOccupiesTheHit) {
  OccupancyMap map;
  const OccupancyInsertionSummary summary = InsertPoint(&map, Cell(10));
  EXPECT_TRUE(summary.origin_valid);
  EXPECT_EQ(summary.num_points_hit, 1u);
  EXPECT_EQ(summary.num_hit_cells, 1u);
  EXPECT_EQ(summary.num_free_cells, 10u) << "cells 0..9, the origin's own cell included";
  EXPECT_EQ(summary.num_new_cells, 11u);
  EXPECT_EQ(map.NumObservedCells(), 11u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(map.State(Cell(i)), CellState::kFree) << "cell " << i;
    EXPECT_NEAR(map.Probability(Cell(i)).value_or(-1.0), 0.4, kProbabilityTolerance)
        << "one miss: p = prob_miss, cell " << i;
  }
  EXPECT_EQ(map.State(Cell(10)), CellState::kOccupied);
  EXPECT_NEAR(map.Probability(Cell(10)).value_or(-1.0), 0.7, kProbabilityTolerance)
      << "one hit: p = prob_hit";
  EXPECT_EQ(map.State(Cell(11)), CellState::kUnknown) << "nothing behind the hit";
  EXPECT_FALSE(map.Probability(Cell(11)).has_value());
  EXPECT_EQ(map.State(Cell(5, 1, 0)), CellState::kUnknown) << "nothing beside the ray";
  EXPECT_EQ(Sorted(map.CellKeys(CellState::kFree)), Sorted(KeysAlongX(map, 0, 9)));
  EXPECT_EQ(map.CellKeys(CellState::kOccupied), std::vector<CellKey>{KeyAt(map, Cell(10))});
}

TEST(OccupancyMapRayTest, ObservedBoundsSpanTheRayCells) {
  OccupancyMap map;
  EXPECT_TRUE(map.ObservedBounds().isEmpty());
  InsertPoint(&map, Cell(10));
  const Eigen::AlignedBox3d bounds = map.ObservedBounds();
  EXPECT_TRUE(bounds.min().isApprox(Eigen::Vector3d(0.0, 0.0, 0.0), 1e-12)) << bounds.min();
  EXPECT_TRUE(bounds.max().isApprox(Eigen::Vector3d(0.11, 0.01, 0.01), 1e-12)) << bounds.max();
}

TEST(OccupancyMapRayTest, HitsAndMissesClampAtTheConfiguredBounds) {
  OccupancyMap map;
  const double hit = Logit(0.7);   // 0.847
  const double miss = Logit(0.4);  // -0.405
  for (int n = 1; n <= 4; ++n) InsertPoint(&map, Cell(10));
  // 4 hits: 3.389 < logit(0.97) = 3.476; 4 misses: -1.622 > logit(0.12) = -1.992.
  EXPECT_NEAR(*map.Probability(Cell(10)), Probability(4 * hit), kProbabilityTolerance);
  EXPECT_NEAR(*map.Probability(Cell(3)), Probability(4 * miss), kProbabilityTolerance);
  InsertPoint(&map, Cell(10));  // the fifth passes both bounds
  EXPECT_NEAR(*map.Probability(Cell(10)), 0.97, kProbabilityTolerance) << "clamp_max";
  EXPECT_NEAR(*map.Probability(Cell(3)), 0.12, kProbabilityTolerance) << "clamp_min";
  for (int n = 0; n < 20; ++n) InsertPoint(&map, Cell(10));
  EXPECT_NEAR(*map.Probability(Cell(10)), 0.97, kProbabilityTolerance);
  EXPECT_NEAR(*map.Probability(Cell(3)), 0.12, kProbabilityTolerance);
  // A saturated cell responds to the opposite update at once.
  InsertPoint(&map, Cell(20));
  EXPECT_NEAR(*map.Probability(Cell(10)), Probability(Logit(0.97) + miss), kProbabilityTolerance);
}

TEST(OccupancyMapRayTest, PointBeyondMaxRangeClearsUpToTheRangeAndHitsNothing) {
  OccupancyMap map;                                                        // max_range_m = 3
  const OccupancyInsertionSummary summary = InsertPoint(&map, Cell(350));  // 3.5 m away
  EXPECT_EQ(summary.num_points_beyond_range, 1u);
  EXPECT_EQ(summary.num_points_hit, 0u);
  EXPECT_EQ(summary.num_hit_cells, 0u);
  // Cut off at 3.0 m from the origin (the centre of cell 0): the centre of cell 300.
  EXPECT_EQ(summary.num_free_cells, 300u) << "cells 0..299";
  EXPECT_EQ(map.State(Cell(299)), CellState::kFree);
  EXPECT_EQ(map.State(Cell(300)), CellState::kUnknown) << "the cut-off cell itself is not updated";
  EXPECT_EQ(map.State(Cell(350)), CellState::kUnknown) << "no hit beyond the range";
  EXPECT_TRUE(map.CellKeys(CellState::kOccupied).empty());
}

TEST(OccupancyMapRayTest, AHitWinsOverAMissInTheSameInsertion) {
  OccupancyMap map;
  const OccupancyInsertionSummary summary = map.Insert({Cell(5), Cell(10)}, {}, kOrigin_W);
  EXPECT_EQ(summary.num_hit_cells, 2u);
  EXPECT_EQ(summary.num_free_cells, 9u) << "cells 0..4 and 6..9, each once";
  EXPECT_NEAR(*map.Probability(Cell(5)), 0.7, kProbabilityTolerance)
      << "the ray to cell 10 crosses cell 5, but cell 5 was hit in this view";
  EXPECT_NEAR(*map.Probability(Cell(7)), 0.4, kProbabilityTolerance)
      << "one miss per view, however many rays cross a cell";
}

TEST(OccupancyMapRayTest, HundredPointsInOneCellCountAsOneHit) {
  OccupancyMap map;
  Rng rng(11);
  std::vector<Eigen::Vector3d> points_W;
  for (int i = 0; i < 100; ++i) {
    points_W.push_back(Cell(10) + Eigen::Vector3d(rng.Uniform(-0.0049, 0.0049),
                                                  rng.Uniform(-0.0049, 0.0049),
                                                  rng.Uniform(-0.0049, 0.0049)));
  }
  const OccupancyInsertionSummary summary = map.Insert(points_W, {}, kOrigin_W);
  EXPECT_EQ(summary.num_points_hit, 100u);
  EXPECT_EQ(summary.num_hit_cells, 1u);
  EXPECT_NEAR(*map.Probability(Cell(10)), 0.7, kProbabilityTolerance)
      << "downsampled to one point per cell: one hit, not 100 (which would clamp at 0.97)";
  EXPECT_EQ(Sorted(map.CellKeys(CellState::kFree)), Sorted(KeysAlongX(map, 0, 9)))
      << "the ray runs to the cell centre, so off-centre points carve no extra cells";
}

TEST(OccupancyMapRayTest, InsertionCarvesExactlyOctoMapsRayKeys) {
  // Insertion traces rays itself; it must list the very cells of OctoMap's computeRayKeys, ties
  // (rays through cell edges, common between cell centres) included.
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Vector3d o_W(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0), rng.Uniform(0.0, 2.0));
    Eigen::Vector3d p_W =
        o_W + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized() *
                  rng.Uniform(0.05, 1.0);
    if (trial % 2 == 0) {  // cell centre to cell centre, along axis-parallel and diagonal lines
      o_W = Cell(static_cast<int>(rng.UniformIndex(50)), 3, -7);
      const Eigen::Vector3i step(static_cast<int>(rng.UniformIndex(3)) - 1,
                                 static_cast<int>(rng.UniformIndex(3)) - 1, 1);
      p_W = o_W + step.cast<double>() * kResolutionM * static_cast<double>(5 + trial % 17);
    }
    OccupancyMap map;
    map.Insert({p_W}, {}, o_W);
    const std::vector<CellKey> ray = map.RayKeys(o_W, map.CenterOf(KeyAt(map, p_W)));
    ASSERT_EQ(Sorted(map.CellKeys(CellState::kFree)), Sorted(ray))
        << "trial " << trial << ": from " << o_W.transpose() << " to " << p_W.transpose();
  }
}

TEST(OccupancyMapRayTest, PointCloudOverloadUsesTheCloudsFruitFlags) {
  PointCloud cloud_W;
  cloud_W.points = {Cell(10), Cell(0, 10, 0)};
  cloud_W.is_fruit = {0, 1};
  OccupancyMap from_cloud;
  OccupancyMap from_vectors;
  from_cloud.Insert(cloud_W, kOrigin_W);
  from_vectors.Insert(cloud_W.points, cloud_W.is_fruit, kOrigin_W);
  EXPECT_EQ(Leaves(from_cloud), Leaves(from_vectors));
  EXPECT_TRUE(from_cloud.IsRoi(Cell(0, 10, 0)));
  EXPECT_FALSE(from_cloud.IsRoi(Cell(10)));
}

// --- Blocking -----------------------------------------------------------------------------------

TEST(OccupancyMapBlockingTest, BlockingMeansAboveThePointSixThreshold) {
  OccupancyMap map;
  InsertPoint(&map, Cell(10));
  EXPECT_TRUE(map.IsBlocking(Cell(10))) << "p = 0.7";
  InsertPoint(&map, Cell(20));                                   // a miss for cell 10
  const double one_miss = Probability(Logit(0.7) + Logit(0.4));  // 0.609
  EXPECT_NEAR(*map.Probability(Cell(10)), one_miss, kProbabilityTolerance);
  EXPECT_TRUE(map.IsBlocking(Cell(10))) << "p = 0.609 > 0.6";
  InsertPoint(&map, Cell(20));
  const double two_misses = Probability(Logit(0.7) + 2 * Logit(0.4));  // 0.509
  EXPECT_NEAR(*map.Probability(Cell(10)), two_misses, kProbabilityTolerance);
  EXPECT_EQ(map.State(Cell(10)), CellState::kOccupied) << "p = 0.509 > 0.5";
  EXPECT_FALSE(map.IsBlocking(Cell(10))) << "p = 0.509 <= 0.6: occupied but not blocking";
  EXPECT_FALSE(map.IsBlocking(Cell(5))) << "free";
  EXPECT_FALSE(map.IsBlocking(Cell(30))) << "unknown";
}

TEST(OccupancyMapBlockingTest, ThresholdComesFromTheConfig) {
  OccupancyConfig config;
  config.blocking_probability = 0.65;
  OccupancyMap map(config);
  InsertPoint(&map, Cell(10));
  InsertPoint(&map, Cell(20));  // cell 10: p = 0.609
  EXPECT_FALSE(map.IsBlocking(Cell(10))) << "0.609 <= 0.65";
  EXPECT_TRUE(map.IsBlocking(Cell(20))) << "0.7 > 0.65";
}

// --- ROI layer ----------------------------------------------------------------------------------

TEST(OccupancyMapRoiTest, FruitHitAddsLogitPointSevenAndIsRoi) {
  OccupancyMap map;
  const OccupancyInsertionSummary summary = InsertPoint(&map, Cell(10), /*is_fruit=*/true);
  EXPECT_EQ(summary.num_fruit_cells, 1u);
  EXPECT_NEAR(map.RoiLogOdds(Cell(10)), Logit(0.7), 1e-6);
  EXPECT_TRUE(map.IsRoi(Cell(10)));
  EXPECT_EQ(map.RoiKeys(), std::vector<CellKey>{KeyAt(map, Cell(10))});
  EXPECT_EQ(map.NumRoiCells(), 1u);
  EXPECT_EQ(map.RoiLogOdds(Cell(5)), 0.0) << "free cells on the ray keep their ROI value";
  EXPECT_FALSE(map.IsRoi(Cell(5)));
  EXPECT_NEAR(*map.Probability(Cell(10)), 0.7, kProbabilityTolerance)
      << "occupancy does not care about fruit";
}

TEST(OccupancyMapRoiTest, NonFruitHitAddsLogitPointFourAndIsNotRoi) {
  OccupancyMap map;
  InsertPoint(&map, Cell(10), /*is_fruit=*/false);
  EXPECT_NEAR(map.RoiLogOdds(Cell(10)), Logit(0.4), 1e-6);
  EXPECT_FALSE(map.IsRoi(Cell(10)));
  EXPECT_TRUE(map.RoiKeys().empty());
}

TEST(OccupancyMapRoiTest, FruitThenNonFruitHitsAddUp) {
  OccupancyMap map;
  InsertPoint(&map, Cell(10), true);
  InsertPoint(&map, Cell(10), false);
  InsertPoint(&map, Cell(10), false);
  // logit(0.7) + 2 logit(0.4) = 0.847 - 0.811 = +0.036: still ROI.
  EXPECT_NEAR(map.RoiLogOdds(Cell(10)), Logit(0.7) + 2 * Logit(0.4), 1e-6);
  EXPECT_TRUE(map.IsRoi(Cell(10))) << "one fruit hit outweighs two others";
  InsertPoint(&map, Cell(10), false);
  // + logit(0.4) once more = -0.369.
  EXPECT_NEAR(map.RoiLogOdds(Cell(10)), Logit(0.7) + 3 * Logit(0.4), 1e-6);
  EXPECT_FALSE(map.IsRoi(Cell(10)));
  EXPECT_TRUE(map.RoiKeys().empty()) << "the cell must leave the ROI list";
  EXPECT_EQ(map.NumRoiCells(), 0u);
}

TEST(OccupancyMapRoiTest, RoiLogOddsClampLikeOccupancy) {
  OccupancyMap map;
  for (int n = 0; n < 20; ++n) InsertPoint(&map, Cell(10), true);
  EXPECT_NEAR(map.RoiLogOdds(Cell(10)), Logit(0.97), 1e-6) << "roi_clamp_max";
  OccupancyMap other;
  for (int n = 0; n < 20; ++n) InsertPoint(&other, Cell(10), false);
  EXPECT_NEAR(other.RoiLogOdds(Cell(10)), Logit(0.12), 1e-6) << "roi_clamp_min";
}

TEST(OccupancyMapRoiTest, OneFruitPointMakesAFruitCell) {
  OccupancyMap map;
  std::vector<Eigen::Vector3d> points_W(100, Cell(10));
  std::vector<std::uint8_t> is_fruit(100, 0);
  is_fruit.back() = 1;
  const OccupancyInsertionSummary summary = map.Insert(points_W, is_fruit, kOrigin_W);
  EXPECT_EQ(summary.num_hit_cells, 1u);
  EXPECT_EQ(summary.num_fruit_cells, 1u);
  EXPECT_NEAR(map.RoiLogOdds(Cell(10)), Logit(0.7), 1e-6)
      << "any fruit point makes the cell a fruit cell, counted once";
}

// The eight cells of the 2x2x2 block at cells 20-21, 0-1, 0-1 (keys 32788-32789 etc., aligned to
// 2, so OctoMap can merge them into one node), x fastest.
std::vector<Eigen::Vector3d> AlignedBlock() {
  std::vector<Eigen::Vector3d> block_W;
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < 2; ++j) {
      for (int i = 20; i < 22; ++i) block_W.push_back(Cell(i, j, k));
    }
  }
  return block_W;
}

// The size in cells of the leaf whose lowest cell is min_key's, 0 if no leaf starts there.
int LeafSizeAt(const OccupancyMap& map, const CellKey& min_key) {
  int size = 0;
  map.ForEachLeaf([&](const LeafBlock& leaf) {
    if (leaf.min_key == min_key) size = leaf.size_cells;
  });
  return size;
}

TEST(OccupancyMapRoiTest, FruitHitsFillingANewBlockAreAllRoi) {
  // All eight cells of a 2x2x2 block aligned to 2, fruit hits in an empty map: the update pass
  // applies them to the new block's node as a whole (one merged leaf), and each cell must still
  // count as ROI.
  OccupancyMap map;
  const std::vector<Eigen::Vector3d> block_W = AlignedBlock();
  map.Insert(block_W, std::vector<std::uint8_t>(8, 1), kOrigin_W);
  EXPECT_EQ(LeafSizeAt(map, KeyAt(map, Cell(20))), 2) << "the block is one merged leaf";
  EXPECT_EQ(map.NumRoiCells(), 8u);
  EXPECT_EQ(map.RoiKeys().size(), 8u);
  for (const Eigen::Vector3d& c_W : block_W) EXPECT_TRUE(map.IsRoi(c_W)) << c_W.transpose();
}

TEST(OccupancyMapRoiTest, MergedCellsKeepTheirRoiValues) {
  // A 2x2x2 block of cells that OctoMap could merge.
  OccupancyMap map;
  const std::vector<Eigen::Vector3d> block_W = AlignedBlock();
  const CellKey block_key = KeyAt(map, Cell(20));
  auto leaf_at_block = [&]() { return LeafSizeAt(map, block_key); };
  // View 1: same occupancy for all eight, ROI +0.847 for four, -0.405 for the others.
  map.Insert(block_W, {1, 1, 1, 1, 0, 0, 0, 0}, kOrigin_W);
  EXPECT_EQ(leaf_at_block(), 1) << "equal occupancy but different ROI: must not merge";
  for (int n = 0; n < 8; ++n) {
    EXPECT_NEAR(map.RoiLogOdds(block_W[n]), n < 4 ? Logit(0.7) : Logit(0.4), 1e-6) << n;
  }
  // View 2, flags swapped: every cell now has 0.847 - 0.405 (same floats, so equal).
  map.Insert(block_W, {0, 0, 0, 0, 1, 1, 1, 1}, kOrigin_W);
  EXPECT_EQ(leaf_at_block(), 2) << "both layers equal: OctoMap merges the eight";
  EXPECT_EQ(map.NumRoiCells(), 8u);
  for (const Eigen::Vector3d& c_W : block_W) {
    EXPECT_NEAR(map.RoiLogOdds(c_W), Logit(0.7) + Logit(0.4), 1e-6);
    EXPECT_NEAR(*map.Probability(c_W), Probability(2 * Logit(0.7)), kProbabilityTolerance);
  }
  // View 3: a non-fruit hit on one cell, reached along the x axis without crossing the others.
  InsertPoint(&map, Cell(20), false);
  EXPECT_EQ(leaf_at_block(), 1) << "the merged node must be expanded before one cell changes";
  EXPECT_NEAR(map.RoiLogOdds(Cell(20)), Logit(0.7) + 2 * Logit(0.4), 1e-6);
  EXPECT_NEAR(*map.Probability(Cell(20)), Probability(3 * Logit(0.7)), kProbabilityTolerance);
  for (int n = 1; n < 8; ++n) {
    EXPECT_NEAR(map.RoiLogOdds(block_W[n]), Logit(0.7) + Logit(0.4), 1e-6) << n;
    EXPECT_NEAR(*map.Probability(block_W[n]), Probability(2 * Logit(0.7)), kProbabilityTolerance);
  }
}

TEST(OccupancyMapRoiTest, InflatedRoiFallsOffLinearlyToZeroAtThirtyCentimetres) {
  OccupancyMap map;
  EXPECT_EQ(map.InflatedRoi(Cell(20)), 0.0) << "no ROI cell yet";
  InsertPoint(&map, Cell(20), true);
  EXPECT_DOUBLE_EQ(map.InflatedRoi(Cell(20)), 1.0) << "at the ROI cell";
  EXPECT_DOUBLE_EQ(map.InflatedRoi(Cell(20) + Eigen::Vector3d(0.004, -0.004, 0.004)), 1.0)
      << "a value per cell: anywhere in the ROI cell";
  EXPECT_NEAR(map.InflatedRoi(Cell(35)), 0.5, 1e-12) << "15 cm away";
  EXPECT_NEAR(map.InflatedRoi(Cell(20, 10, 10)), 1.0 - std::sqrt(200.0) / 30.0, 1e-12)
      << "14.1 cm away, diagonally";
  EXPECT_NEAR(map.InflatedRoi(Cell(49)), 1.0 / 30.0, 1e-12) << "29 cm away";
  EXPECT_EQ(map.InflatedRoi(Cell(50)), 0.0) << "30 cm away";
  EXPECT_EQ(map.InflatedRoi(Cell(90, 5, 5)), 0.0) << "far away";
  EXPECT_EQ(map.InflatedRoi(Eigen::Vector3d(kNaN, 0.0, 0.0)), 0.0);
}

TEST(OccupancyMapRoiTest, InflatedRoiFollowsTheNearestRoiCell) {
  OccupancyMap map;
  InsertPoint(&map, Cell(20), true);
  map.Insert({Cell(0, 0, 12)}, {1}, kOrigin_W);  // a second ROI cell, 12 cm above the origin
  EXPECT_NEAR(map.InflatedRoi(Cell(0, 0, 6)), 1.0 - 6.0 / 30.0, 1e-12) << "6 cm from the second";
  EXPECT_NEAR(map.InflatedRoi(Cell(25)), 1.0 - 5.0 / 30.0, 1e-12) << "5 cm from the first";
  // Three non-fruit hits take the first cell out of the ROI: the index must forget it.
  for (int n = 0; n < 3; ++n) InsertPoint(&map, Cell(20), false);
  ASSERT_FALSE(map.IsRoi(Cell(20)));
  EXPECT_NEAR(map.InflatedRoi(Cell(20)), 1.0 - std::sqrt(20.0 * 20.0 + 12.0 * 12.0) / 30.0, 1e-12)
      << "now only the second ROI cell counts";
}

// --- Neighbourhoods and rays --------------------------------------------------------------------

TEST(OccupancyMapNeighborTest, SixNeighboursAreTheFaces) {
  const CellKey key{100, 200, 300};
  const std::array<CellKey, 6> expected = {CellKey{99, 200, 300},  CellKey{101, 200, 300},
                                           CellKey{100, 199, 300}, CellKey{100, 201, 300},
                                           CellKey{100, 200, 299}, CellKey{100, 200, 301}};
  EXPECT_EQ(OccupancyMap::Neighbors6(key), expected) << "order -x, +x, -y, +y, -z, +z";
}

TEST(OccupancyMapNeighborTest, EighteenNeighboursAreTheFacesThenTheEdges) {
  // By hand: the 26 offsets of the 3x3x3 cube minus the 8 corners (three non-zero components).
  std::set<std::tuple<int, int, int>> expected;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const int non_zero = (dx != 0) + (dy != 0) + (dz != 0);
        if (non_zero == 1 || non_zero == 2) expected.emplace(dx, dy, dz);
      }
    }
  }
  ASSERT_EQ(expected.size(), 18u);
  const std::array<Eigen::Vector3i, 18>& offsets = OccupancyMap::NeighborOffsets18();
  std::set<std::tuple<int, int, int>> actual;
  for (const Eigen::Vector3i& o : offsets) actual.emplace(o.x(), o.y(), o.z());
  EXPECT_EQ(actual, expected) << "18 distinct offsets, the faces and the edges";
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(offsets[i], OccupancyMap::NeighborOffsets6()[i]) << "the faces come first";
  }
  const CellKey key{100, 200, 300};
  const std::array<CellKey, 18> neighbors = OccupancyMap::Neighbors18(key);
  for (int i = 0; i < 18; ++i) {
    EXPECT_EQ(neighbors[i], (CellKey{static_cast<std::uint16_t>(100 + offsets[i].x()),
                                     static_cast<std::uint16_t>(200 + offsets[i].y()),
                                     static_cast<std::uint16_t>(300 + offsets[i].z())}))
        << "neighbour " << i << " is the key plus offset " << i;
  }
}

TEST(OccupancyMapRayKeysTest, AxisAlignedFiveCentimetresGiveFiveCellsInOrder) {
  const OccupancyMap map;
  EXPECT_EQ(map.RayKeys(Cell(0), Cell(5)), KeysAlongX(map, 0, 4))
      << "the start cell included, the end cell excluded";
  EXPECT_EQ(map.RayKeys(Cell(5), Cell(0)), KeysAlongX(map, 5, 1)) << "in the direction of travel";
}

TEST(OccupancyMapRayKeysTest, DegenerateSegmentsGiveNoCells) {
  const OccupancyMap map;
  EXPECT_TRUE(map.RayKeys(Cell(3), Cell(3) + Eigen::Vector3d::Constant(0.004)).empty())
      << "both ends in one cell";
  EXPECT_TRUE(map.RayKeys(Cell(0), Eigen::Vector3d(kNaN, 0.0, 0.0)).empty());
  EXPECT_TRUE(map.RayKeys(Eigen::Vector3d(0.0, kInf, 0.0), Cell(0)).empty());
  EXPECT_TRUE(map.RayKeys(Cell(0), Eigen::Vector3d(400.0, 0.0, 0.0)).empty()) << "outside the map";
}

// --- Whole-map queries --------------------------------------------------------------------------

// A plane of 2500 points 0.3 m in front of the origin: many rays, free space that merges.
OccupancyMap PlaneMap() {
  OccupancyMap map;
  std::vector<Eigen::Vector3d> points_W;
  std::vector<std::uint8_t> is_fruit;
  for (int a = -25; a < 25; ++a) {
    for (int b = -25; b < 25; ++b) {
      points_W.push_back(kOrigin_W + Eigen::Vector3d(0.3, 0.004 * a + 0.001, 0.004 * b + 0.001));
      is_fruit.push_back(a > 10 && b > 10 ? 1 : 0);
    }
  }
  map.Insert(points_W, is_fruit, kOrigin_W);
  map.Insert(points_W, is_fruit, kOrigin_W + Eigen::Vector3d(0.0, 0.02, 0.0));
  return map;
}

TEST(OccupancyMapWholeMapTest, LeavesCoverExactlyTheObservedCells) {
  const OccupancyMap map = PlaneMap();
  size_t cells = 0;
  int largest = 0;
  map.ForEachLeaf([&](const LeafBlock& leaf) {
    cells += static_cast<size_t>(leaf.size_cells) * leaf.size_cells * leaf.size_cells;
    largest = std::max(largest, leaf.size_cells);
  });
  EXPECT_EQ(cells, map.NumObservedCells());
  EXPECT_GT(largest, 1) << "free space should have merged";
  const std::vector<CellKey> free = map.CellKeys(CellState::kFree);
  const std::vector<CellKey> occupied = map.CellKeys(CellState::kOccupied);
  EXPECT_EQ(free.size() + occupied.size(), map.NumObservedCells())
      << "merged leaves expand to single cells; no cell sits at p = 0.5 here";
  const Eigen::AlignedBox3d bounds = map.ObservedBounds();
  for (const std::vector<CellKey>* keys : {&free, &occupied}) {
    for (const CellKey& k : *keys) {
      ASSERT_TRUE(bounds.contains(map.CenterOf(k))) << "cell outside ObservedBounds";
      ASSERT_NE(map.State(k), CellState::kUnknown);
    }
  }
  std::vector<CellKey> unique = Sorted(free);
  EXPECT_TRUE(std::adjacent_find(unique.begin(), unique.end()) == unique.end())
      << "no cell listed twice";
}

TEST(OccupancyMapWholeMapTest, CellKeysInABoxAreTheCellsWhoseCentreLiesInIt) {
  OccupancyMap map;
  InsertPoint(&map, Cell(10));
  const Eigen::AlignedBox3d box_W(Eigen::Vector3d(0.03, 0.0, 0.0),
                                  Eigen::Vector3d(0.06, 0.01, 0.01));
  EXPECT_EQ(map.CellKeys(CellState::kFree, box_W), KeysAlongX(map, 3, 5))
      << "centres 0.035, 0.045, 0.055 lie in [0.03, 0.06]";
  EXPECT_TRUE(map.CellKeys(CellState::kOccupied, box_W).empty());
  EXPECT_TRUE(map.CellKeys(CellState::kFree, Eigen::AlignedBox3d()).empty()) << "empty box";
}

TEST(OccupancyMapWholeMapTest, BoxQueryAgreesWithTheFullListing) {
  const OccupancyMap map = PlaneMap();
  const Eigen::AlignedBox3d box_W(Eigen::Vector3d(0.1, -0.05, -0.02),
                                  Eigen::Vector3d(0.31, 0.07, 0.04));
  std::vector<CellKey> expected;
  for (const CellKey& k : map.CellKeys(CellState::kFree)) {
    if (box_W.contains(map.CenterOf(k))) expected.push_back(k);
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(map.CellKeys(CellState::kFree, box_W), expected) << "same cells, same order";
}

TEST(OccupancyMapWholeMapTest, SameInputGivesTheSameMap) {
  const OccupancyMap a = PlaneMap();
  const OccupancyMap b = PlaneMap();
  EXPECT_EQ(Leaves(a), Leaves(b));
  EXPECT_EQ(a.RoiKeys(), b.RoiKeys()) << "same ROI cells in the same order";
  EXPECT_GT(a.NumRoiCells(), 0u);
}

TEST(OccupancyMapWholeMapTest, CopiesAreDeepAndKeepTheRoiLayer) {
  const OccupancyMap original = PlaneMap();
  OccupancyMap copy = original;
  EXPECT_EQ(Leaves(copy), Leaves(original)) << "a copy must keep every node's ROI value";
  EXPECT_EQ(copy.RoiKeys(), original.RoiKeys());
  EXPECT_EQ(copy.InflatedRoi(Cell(30, 10, 10)), original.InflatedRoi(Cell(30, 10, 10)));
  copy.Insert({Cell(0, 0, 20)}, {1}, kOrigin_W);
  EXPECT_NE(Leaves(copy), Leaves(original)) << "inserting into the copy changed the original";
  OccupancyMap assigned;
  assigned = original;
  EXPECT_EQ(Leaves(assigned), Leaves(original)) << "copy assignment";
  const OccupancyMap moved = std::move(assigned);
  EXPECT_EQ(Leaves(moved), Leaves(original));
  EXPECT_EQ(moved.NumObservedCells(), original.NumObservedCells());
}

// The occupied cells of the tree itself: every occupied leaf expanded to its cells, sorted.
std::vector<CellKey> OccupiedCellsOfTheLeaves(const OccupancyMap& map) {
  std::vector<CellKey> cells;
  map.ForEachLeaf([&](const LeafBlock& leaf) {
    if (leaf.value.state != CellState::kOccupied) return;
    for (int dz = 0; dz < leaf.size_cells; ++dz) {
      for (int dy = 0; dy < leaf.size_cells; ++dy) {
        for (int dx = 0; dx < leaf.size_cells; ++dx) {
          cells.push_back({static_cast<std::uint16_t>(leaf.min_key.x + dx),
                           static_cast<std::uint16_t>(leaf.min_key.y + dy),
                           static_cast<std::uint16_t>(leaf.min_key.z + dz)});
        }
      }
    }
  });
  return Sorted(cells);
}

// Octree (Morton) order: compare the highest bit in which two keys differ.
bool MortonLess(const CellKey& a, const CellKey& b) {
  for (int bit = 15; bit >= 0; --bit) {
    for (const auto& [ka, kb] : {std::pair<int, int>{a.z, b.z}, {a.y, b.y}, {a.x, b.x}}) {
      const int ba = (ka >> bit) & 1;
      const int bb = (kb >> bit) & 1;
      if (ba != bb) return ba < bb;
    }
  }
  return false;
}

TEST(OccupancyMapWholeMapTest, OccupiedListingFollowsTheTreeAsCellsFillAndClear) {
  OccupancyMap map;
  // A solid 4 x 4 x 4 cube of hits, seen five times: saturated, its cells merge into one leaf.
  std::vector<Eigen::Vector3d> cube;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) cube.push_back(Cell(16 + i, 8 + j, 8 + k));
    }
  }
  // A wall at x = 10 cm, then points behind it at x = 30 cm: their rays pass the wall's cells,
  // whose misses turn them free again (one hit +0.85, three misses -1.22).
  std::vector<Eigen::Vector3d> wall, behind;
  for (int j = -3; j <= 3; ++j) {
    for (int k = -3; k <= 3; ++k) {
      wall.push_back(Cell(10, j, k));
      behind.push_back(Cell(30, 3 * j, 3 * k));
    }
  }
  const Eigen::Vector3d origin = Cell(0);
  std::vector<std::vector<Eigen::Vector3d>> views = {cube, cube, cube, cube, cube, wall};
  for (int i = 0; i < 4; ++i) views.push_back(behind);
  bool merged_seen = false;
  size_t most_occupied = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    map.Insert(views[v], {}, origin);
    const std::vector<CellKey> listed = map.CellKeys(CellState::kOccupied);
    ASSERT_EQ(Sorted(listed), OccupiedCellsOfTheLeaves(map)) << "after view " << v;
    ASSERT_TRUE(std::is_sorted(listed.begin(), listed.end(), MortonLess))
        << "after view " << v << ": not in octree order";
    most_occupied = std::max(most_occupied, listed.size());
    map.ForEachLeaf([&](const LeafBlock& leaf) {
      merged_seen |= leaf.size_cells > 1 && leaf.value.state == CellState::kOccupied;
    });
  }
  EXPECT_TRUE(merged_seen) << "the saturated cube should have merged into larger leaves";
  EXPECT_LT(map.CellKeys(CellState::kOccupied).size(), most_occupied)
      << "the misses behind the wall should have freed some of its cells";
  const Eigen::AlignedBox3d box_W(Cell(9) - Eigen::Vector3d::Constant(0.005),
                                  Cell(17, 9, 9) + Eigen::Vector3d::Constant(0.005));
  std::vector<CellKey> expected;
  for (const CellKey& k : map.CellKeys(CellState::kOccupied)) {
    if (box_W.contains(map.CenterOf(k))) expected.push_back(k);
  }
  EXPECT_EQ(map.CellKeys(CellState::kOccupied, box_W), expected) << "the box query of the index";
}

// --- Cursor -------------------------------------------------------------------------------------

void ExpectSameValue(const std::optional<CellValue>& expected,
                     const std::optional<CellValue>& actual, const CellKey& key, size_t step) {
  ASSERT_EQ(expected.has_value(), actual.has_value())
      << "lookup " << step << " of (" << key.x << ", " << key.y << ", " << key.z << ")";
  if (!expected) return;
  ASSERT_EQ(expected->state, actual->state) << "lookup " << step;
  ASSERT_EQ(expected->probability, actual->probability) << "lookup " << step;
  ASSERT_EQ(expected->roi_log_odds, actual->roi_log_odds) << "lookup " << step;
}

TEST(OccupancyMapCursorTest, AnswersEveryLookupAsFindDoes) {
  const OccupancyMap map = PlaneMap();
  OccupancyMap::Cursor cursor(map);
  Rng rng(7);
  const CellKey start = KeyAt(map, Cell(20, 0, 0));
  CellKey key = start;
  size_t found = 0, missing = 0;
  for (size_t step = 0; step < 20000; ++step) {
    // Mostly neighbours (the samplers' pattern), sometimes a jump near the plane or anywhere.
    const double u = rng.Uniform();
    if (u < 0.8) {
      const auto& offsets = OccupancyMap::NeighborOffsets18();
      const Eigen::Vector3i& o = offsets[rng.UniformIndex(offsets.size())];
      key = {static_cast<std::uint16_t>(key.x + o.x()), static_cast<std::uint16_t>(key.y + o.y()),
             static_cast<std::uint16_t>(key.z + o.z())};
    } else if (u < 0.98) {
      // The plane's free pyramid and beyond: x 5-35 cm, y and z -10-10 cm.
      key = {static_cast<std::uint16_t>(start.x - 15 + static_cast<int>(rng.UniformIndex(30))),
             static_cast<std::uint16_t>(start.y - 10 + static_cast<int>(rng.UniformIndex(20))),
             static_cast<std::uint16_t>(start.z - 10 + static_cast<int>(rng.UniformIndex(20)))};
    } else {
      key = {static_cast<std::uint16_t>(rng.UniformIndex(65536)),
             static_cast<std::uint16_t>(rng.UniformIndex(65536)),
             static_cast<std::uint16_t>(rng.UniformIndex(65536))};
    }
    const std::optional<CellValue> expected = map.Find(key);
    ASSERT_NO_FATAL_FAILURE(ExpectSameValue(expected, cursor.Find(key), key, step));
    ASSERT_EQ(cursor.State(key), map.State(key)) << "lookup " << step;
    (expected ? found : missing) += 1;
  }
  EXPECT_GT(found, 5000u) << "the walk should mostly stay in observed space";
  EXPECT_GT(missing, 100u) << "and leave it sometimes";
}

TEST(OccupancyMapCursorTest, AnswersAlongARayAndOnAnEmptyMap) {
  const OccupancyMap map = PlaneMap();
  OccupancyMap::Cursor cursor(map);
  const std::vector<CellKey> ray = map.RayKeys(Cell(-5, -3, -2), Cell(60, 9, 4));
  ASSERT_GT(ray.size(), 50u);
  for (size_t i = 0; i < ray.size(); ++i) {
    ASSERT_NO_FATAL_FAILURE(ExpectSameValue(map.Find(ray[i]), cursor.Find(ray[i]), ray[i], i));
  }
  const OccupancyMap empty;
  OccupancyMap::Cursor empty_cursor(empty);
  EXPECT_FALSE(empty_cursor.Find(ray[0]).has_value());
  EXPECT_EQ(empty_cursor.State(ray[1]), CellState::kUnknown);
}

TEST(OccupancyMapOctreeOrderTest, OrdersByChildIndexFromTheTopLevelDown) {
  const std::vector<CellKey> keys = {{2, 0, 0}, {0, 0, 1}, {1, 1, 1}, {0, 1, 0}, {1, 0, 0}};
  const std::vector<CellKey> expected = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {2, 0, 0}};
  EXPECT_EQ(OccupancyMap::InOctreeOrder(keys), expected)
      << "x before y before z within a level; a higher level decides first";
}

TEST(OccupancyMapOctreeOrderTest, SortsAnyKeysOnceEach) {
  Rng rng(11);
  std::vector<CellKey> keys;
  for (int i = 0; i < 3000; ++i) {
    keys.push_back({static_cast<std::uint16_t>(32760 + rng.UniformIndex(16)),
                    static_cast<std::uint16_t>(rng.UniformIndex(65536)),
                    static_cast<std::uint16_t>(32760 + rng.UniformIndex(16))});
    if (i % 3 == 0) keys.push_back(keys[rng.UniformIndex(keys.size())]);  // duplicates
  }
  std::vector<CellKey> expected = keys;
  std::sort(expected.begin(), expected.end(), MortonLess);
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  ASSERT_LT(expected.size(), keys.size()) << "the input should hold duplicates";
  EXPECT_EQ(OccupancyMap::InOctreeOrder(keys), expected);
  EXPECT_TRUE(OccupancyMap::InOctreeOrder({}).empty());
}

TEST(OccupancyMapOctreeOrderTest, IsTheOrderOfCellKeys) {
  const OccupancyMap map = PlaneMap();
  std::vector<CellKey> cells = map.CellKeys(CellState::kOccupied);
  ASSERT_GT(cells.size(), 100u);
  std::vector<CellKey> shuffled(cells.rbegin(), cells.rend());
  EXPECT_EQ(OccupancyMap::InOctreeOrder(shuffled), cells);
}

// --- Degenerate input ---------------------------------------------------------------------------

TEST(OccupancyMapDegenerateTest, EmptyCloudIsANoOp) {
  OccupancyMap map;
  const OccupancyInsertionSummary summary = map.Insert({}, {}, kOrigin_W);
  EXPECT_TRUE(summary.origin_valid);
  EXPECT_EQ(summary.num_free_cells + summary.num_hit_cells + summary.num_new_cells, 0u);
  EXPECT_EQ(map.NumObservedCells(), 0u);
  EXPECT_TRUE(Leaves(map).empty());
  EXPECT_TRUE(map.ObservedBounds().isEmpty());
  EXPECT_EQ(map.State(kOrigin_W), CellState::kUnknown) << "not even the origin's cell";
}

TEST(OccupancyMapDegenerateTest, NonFinitePointsAreSkipped) {
  const std::vector<Eigen::Vector3d> clean_W = {Cell(10), Cell(5, 8, 2), Cell(-7, 3, 12)};
  std::vector<Eigen::Vector3d> dirty_W = {
      Eigen::Vector3d(kNaN, 0.1, 0.1),  clean_W[0], Eigen::Vector3d(0.1, kInf, 0.1),     clean_W[1],
      Eigen::Vector3d(0.1, 0.1, -kInf), clean_W[2], Eigen::Vector3d(1e300, 1e300, 1e300)};
  OccupancyMap clean;
  OccupancyMap dirty;
  clean.Insert(clean_W, {1, 0, 1}, kOrigin_W);
  const OccupancyInsertionSummary summary = dirty.Insert(dirty_W, {1, 1, 1, 0, 0, 1, 1}, kOrigin_W);
  EXPECT_EQ(summary.num_points_non_finite, 4u);
  EXPECT_EQ(summary.num_points_hit, 3u);
  EXPECT_EQ(Leaves(dirty), Leaves(clean)) << "skipped points must leave no trace";
  dirty.ForEachLeaf([](const LeafBlock& leaf) {
    EXPECT_TRUE(std::isfinite(leaf.value.probability) && std::isfinite(leaf.value.roi_log_odds));
  });
}

TEST(OccupancyMapDegenerateTest, PointsInTheSensorCellInsertNothing) {
  OccupancyMap map;
  const OccupancyInsertionSummary summary =
      map.Insert({kOrigin_W, kOrigin_W + Eigen::Vector3d(0.003, -0.002, 0.001)}, {1, 0}, kOrigin_W);
  EXPECT_EQ(summary.num_points_at_origin, 2u);
  EXPECT_EQ(summary.num_points_hit, 0u);
  EXPECT_EQ(map.NumObservedCells(), 0u) << "no ray, no hit in the camera's own cell";
  EXPECT_EQ(map.NumRoiCells(), 0u);
}

TEST(OccupancyMapDegenerateTest, BadOriginInsertsNothing) {
  OccupancyMap map;
  for (const Eigen::Vector3d& o_W :
       {Eigen::Vector3d(kNaN, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, kInf),
        Eigen::Vector3d(400.0, 0.0, 0.0)}) {
    const OccupancyInsertionSummary summary = map.Insert({Cell(10)}, {}, o_W);
    EXPECT_FALSE(summary.origin_valid) << o_W.transpose();
  }
  EXPECT_EQ(map.NumObservedCells(), 0u);
}

TEST(OccupancyMapDegenerateTest, PointsOutsideTheMapAreSkipped) {
  OccupancyMap map;  // the key space ends at 327.68 m
  const Eigen::Vector3d o_W(327.0, 0.0, 0.0);
  const OccupancyInsertionSummary summary =
      map.Insert({Eigen::Vector3d(329.0, 0.0, 0.0), Eigen::Vector3d(326.0, 0.0, 0.0)}, {}, o_W);
  EXPECT_EQ(summary.num_points_outside_map, 1u);
  EXPECT_EQ(summary.num_points_hit, 1u);
  EXPECT_EQ(map.State(Eigen::Vector3d(326.0, 0.0, 0.0)), CellState::kOccupied);
}

TEST(OccupancyMapDegenerateTest, QueriesOfUnobservedOrInvalidPointsAreUnknown) {
  OccupancyMap map;
  InsertPoint(&map, Cell(10), true);
  for (const Eigen::Vector3d& p_W :
       {Cell(40), Eigen::Vector3d(kNaN, 0.0, 0.0), Eigen::Vector3d(400.0, 0.0, 0.0)}) {
    EXPECT_EQ(map.State(p_W), CellState::kUnknown) << p_W.transpose();
    EXPECT_FALSE(map.Probability(p_W).has_value());
    EXPECT_FALSE(map.IsBlocking(p_W));
    EXPECT_FALSE(map.IsRoi(p_W));
    EXPECT_EQ(map.RoiLogOdds(p_W), 0.0);
  }
}

TEST(OccupancyMapDegenerateTest, FruitFlagsMustMatchThePoints) {
  OccupancyMap map;
  EXPECT_DEATH(map.Insert({Cell(1), Cell(2)}, {1}, kOrigin_W), "one flag per point");
}

// --- Config -------------------------------------------------------------------------------------

TEST(OccupancyConfigTest, LoadsFromYamlAndRoundTrips) {
  const OccupancyConfig config =
      config::LoadYamlString<OccupancyConfig>("resolution_m: 0.02\nprob_hit: 0.65\n");
  EXPECT_EQ(config.resolution_m, 0.02);
  EXPECT_EQ(config.prob_hit, 0.65);
  EXPECT_EQ(config.clamp_max, 0.97) << "absent keys keep their defaults";
  const OccupancyConfig again = config::LoadYamlString<OccupancyConfig>(config::ToYaml(config));
  EXPECT_EQ(again.resolution_m, config.resolution_m);
  EXPECT_EQ(again.prob_hit, config.prob_hit);
  EXPECT_EQ(again.roi_inflation_radius_m, config.roi_inflation_radius_m);
}

TEST(OccupancyConfigTest, RejectsAHitProbabilityBelowOneHalf) {
  try {
    config::LoadYamlString<OccupancyConfig>("prob_hit: 0.4\n", "occupancy.yaml");
    FAIL() << "prob_hit = 0.4 was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "occupancy.yaml:1:11: prob_hit = 0.4; violated: in (0.5, 1)");
  }
}

TEST(OccupancyConfigTest, RejectsARangeTooLongForOctoMapsRayBuffer) {
  EXPECT_THROW(config::LoadYamlString<OccupancyConfig>("resolution_m: 0.001\nmax_range_m: 60\n"),
               InputError);
}

TEST(OccupancyConfigTest, MapRejectsAnInvalidConfig) {
  OccupancyConfig config;
  config.resolution_m = 0.0;
  EXPECT_DEATH(OccupancyMap map(config), "OccupancyConfig.resolution_m must be in");
}

}  // namespace
}  // namespace nbv::mapping
