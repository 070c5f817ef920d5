#include "core/planning/samplers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <ostream>
#include <set>
#include <vector>

#include "core/common/rng.h"

namespace nbv::mapping {

// Readable keys in gtest messages (found by argument-dependent lookup, hence here).
void PrintTo(const CellKey& k, std::ostream* os) {
  *os << "(" << k.x << ", " << k.y << ", " << k.z << ")";
}

}  // namespace nbv::mapping

namespace nbv::planning {
namespace {

using mapping::CellKey;
using mapping::CellState;
using mapping::OccupancyMap;

constexpr double kResolutionM = 0.01;  // OccupancyConfig's default
constexpr double kTolerance = 1e-9;

// Centre of the cell (i, j, k) counted from the world origin: cell i spans [i, i + 1) cm.
Eigen::Vector3d Cell(int i, int j = 0, int k = 0) {
  return ((Eigen::Vector3d(i, j, k).array() + 0.5) * kResolutionM).matrix();
}

const Eigen::AlignedBox3d kEverywhere(Eigen::Vector3d::Constant(-10.0),
                                      Eigen::Vector3d::Constant(10.0));
// The current camera looks along +z.
const Eigen::Matrix3d kRCurrent = Eigen::Matrix3d::Identity();

CellKey KeyAt(const OccupancyMap& map, const Eigen::Vector3d& p_W) {
  const std::optional<CellKey> key = map.KeyOf(p_W);
  EXPECT_TRUE(key.has_value()) << "no key for " << p_W.transpose();
  return key.value_or(CellKey{});
}

// One ray along +x from the centre of cell 0 to a point in cell 10: cells 0..9 free, cell 10
// occupied (ROI when fruit), everything else unknown.
OccupancyMap SingleRayMap(bool fruit) {
  OccupancyMap map;
  map.Insert({Cell(10)}, {static_cast<std::uint8_t>(fruit ? 1 : 0)}, Cell(0));
  return map;
}

// A wall at x = 40 cells seen from cell 0: 31 x 31 points; the strip j >= 10 is fruit.
OccupancyMap WallMap() {
  OccupancyMap map;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint8_t> is_fruit;
  for (int j = -15; j <= 15; ++j) {
    for (int k = -15; k <= 15; ++k) {
      points.push_back(Cell(40, j, k));
      is_fruit.push_back(j >= 10 ? 1 : 0);
    }
  }
  map.Insert(points, is_fruit, Cell(0));
  return map;
}

bool HasNeighborInState(const OccupancyMap& map, const CellKey& key, CellState state) {
  for (const CellKey& n : OccupancyMap::Neighbors6(key)) {
    if (map.State(n) == state) return true;
  }
  return false;
}

bool HasRoiNeighbor(const OccupancyMap& map, const CellKey& key) {
  for (const CellKey& n : OccupancyMap::Neighbors6(key)) {
    if (map.IsRoi(n)) return true;
  }
  return false;
}

bool IsSortedUnique(const std::vector<CellKey>& keys) {
  return std::adjacent_find(keys.begin(), keys.end(), [](const CellKey& a, const CellKey& b) {
           return !(a < b);
         }) == keys.end();
}

// Properties every sampled viewpoint has: a unit direction from the origin at the target, the
// optical frame at the origin with z along the direction, the origin at a sampled distance.
void ExpectConsistentViewpoint(const Viewpoint& vp, const SamplerConfig& config) {
  EXPECT_NEAR(vp.direction_W.norm(), 1.0, kTolerance);
  const Eigen::Vector3d to_target = vp.target_W - vp.origin_W;
  EXPECT_GE(to_target.norm(), config.min_distance_m - kTolerance) << vp.origin_W.transpose();
  EXPECT_LE(to_target.norm(), config.max_distance_m + kTolerance) << vp.origin_W.transpose();
  EXPECT_NEAR((to_target.normalized() - vp.direction_W).norm(), 0.0, 1e-9)
      << "the direction points from the origin at the target";
  EXPECT_NEAR((vp.T_W_C.translation() - vp.origin_W).norm(), 0.0, kTolerance);
  EXPECT_NEAR((vp.T_W_C.linear().col(2) - vp.direction_W).norm(), 0.0, 1e-9)
      << "optical z is the view direction";
}

// --- Exploration contours ---

TEST(ContourTargetsTest, SingleRayGivesTheFreeCellBeforeTheHit) {
  const OccupancyMap map = SingleRayMap(false);
  const std::vector<CellKey> targets = ContourTargets(map, kEverywhere);
  ASSERT_EQ(targets.size(), 1u) << "only cell 9 is free with an occupied and an unknown neighbour";
  EXPECT_EQ(targets[0], KeyAt(map, Cell(9)));
}

TEST(ContourTargetsTest, NormalPointsAwayFromTheOccupiedNeighbours) {
  const OccupancyMap map = SingleRayMap(false);
  const Eigen::Vector3d normal = ContourNormal(map, KeyAt(map, Cell(9)));
  EXPECT_NEAR((normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, kTolerance) << normal.transpose();
  EXPECT_TRUE(ContourNormal(map, KeyAt(map, Cell(5))).isZero())
      << "a cell without occupied 18-neighbours has no normal";
}

TEST(ContourTargetsTest, MatchTheDefinitionOnAWallViewInsideTheBox) {
  const OccupancyMap map = WallMap();
  // A box cutting through the view: targets must have their centre inside it.
  const Eigen::AlignedBox3d box(Cell(20, -20, -3) - Eigen::Vector3d::Constant(0.005),
                                Cell(45, 20, 20) + Eigen::Vector3d::Constant(0.005));
  std::vector<CellKey> expected;
  for (const CellKey& key : map.CellKeys(CellState::kFree, box)) {
    if (HasNeighborInState(map, key, CellState::kUnknown) &&
        HasNeighborInState(map, key, CellState::kOccupied)) {
      expected.push_back(key);
    }
  }
  std::sort(expected.begin(), expected.end());
  ASSERT_GT(expected.size(), 20u) << "the wall view should have a contour";
  const std::vector<CellKey> targets = ContourTargets(map, box);
  EXPECT_EQ(targets, expected);
  for (const CellKey& key : targets) {
    EXPECT_EQ(map.State(key), CellState::kFree);
    EXPECT_TRUE(box.contains(map.CenterOf(key)));
  }
}

TEST(ContourTargetsTest, EmptyMapOrEmptyBoxGivesNone) {
  EXPECT_TRUE(ContourTargets(OccupancyMap(), kEverywhere).empty());
  EXPECT_TRUE(ContourTargets(WallMap(), Eigen::AlignedBox3d()).empty());
}

TEST(SampleContoursTest, ViewpointsLookAtTheirTargetAlongMinusTheNormal) {
  const OccupancyMap map = WallMap();
  const SamplerConfig config;
  Rng rng(1);
  const SampleSet set = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, config, rng);
  const std::vector<CellKey> targets = ContourTargets(map, kEverywhere);
  ASSERT_GT(targets.size(), 100u);
  EXPECT_EQ(set.drawn, 100);
  EXPECT_EQ(set.num_targets, targets.size());
  EXPECT_EQ(set.drawn, static_cast<int>(set.viewpoints.size()) + set.rejected);
  ASSERT_FALSE(set.viewpoints.empty());
  for (const Viewpoint& vp : set.viewpoints) {
    ExpectConsistentViewpoint(vp, config);
    const CellKey target = KeyAt(map, vp.target_W);
    EXPECT_TRUE(std::binary_search(targets.begin(), targets.end(), target));
    EXPECT_NEAR((map.CenterOf(target) - vp.target_W).norm(), 0.0, kTolerance)
        << "the target is a cell centre";
    EXPECT_NEAR((vp.direction_W + ContourNormal(map, target)).norm(), 0.0, 1e-9)
        << "the view direction is minus the surface normal";
    EXPECT_NE(map.State(vp.origin_W), CellState::kOccupied);
  }
}

TEST(SampleContoursTest, DrawsDistinctTargetsInTargetOrder) {
  const OccupancyMap map = WallMap();
  const size_t num_targets = ContourTargets(map, kEverywhere).size();
  SamplerConfig config;
  config.num_samples = 20;
  Rng rng(2);
  const SampleSet set = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, config, rng);
  EXPECT_EQ(set.drawn, 20);
  std::vector<CellKey> drawn;
  for (const Viewpoint& vp : set.viewpoints) drawn.push_back(KeyAt(map, vp.target_W));
  EXPECT_TRUE(IsSortedUnique(drawn)) << "without replacement, in target order";

  config.num_samples = static_cast<int>(num_targets) + 50;
  const SampleSet all = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, config, rng);
  EXPECT_EQ(all.drawn, static_cast<int>(num_targets)) << "more samples than targets: all targets";
}

TEST(SampleContoursTest, OriginsOutsideTheWorkspaceAreRejected) {
  const OccupancyMap map = SingleRayMap(false);
  Rng rng(3);
  // The only target is cell 9; its origin lies 0.3-0.5 m along -x, at x < -0.2.
  const SampleSet inside = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, {}, rng);
  ASSERT_EQ(inside.viewpoints.size(), 1u);
  EXPECT_LT(inside.viewpoints[0].origin_W.x(), -0.2);
  const Eigen::AlignedBox3d workspace(Eigen::Vector3d(-0.1, -1, -1), Eigen::Vector3d(1, 1, 1));
  const SampleSet outside = SampleContours(map, kEverywhere, workspace, kRCurrent, {}, rng);
  EXPECT_EQ(outside.drawn, 1);
  EXPECT_EQ(outside.rejected, 1);
  EXPECT_TRUE(outside.viewpoints.empty());
}

TEST(SampleContoursTest, OriginsInOccupiedCellsAreRejected) {
  OccupancyMap map;
  // Cells -50..-20 on the x axis occupied, seen from the side (rays along +y) ...
  std::vector<Eigen::Vector3d> slab;
  for (int i = -50; i <= -20; ++i) slab.push_back(Cell(i));
  map.Insert(slab, {}, Cell(-35, -30, 0));
  // ... then the single ray: the origin of target cell 9 lies in cells -41..-21.
  map.Insert({Cell(10)}, {}, Cell(0));
  const Eigen::AlignedBox3d around_cell_9(Cell(9) - Eigen::Vector3d::Constant(0.004),
                                          Cell(9) + Eigen::Vector3d::Constant(0.004));
  ASSERT_EQ(ContourTargets(map, around_cell_9), std::vector<CellKey>{KeyAt(map, Cell(9))});
  Rng rng(4);
  const SampleSet set = SampleContours(map, around_cell_9, kEverywhere, kRCurrent, {}, rng);
  EXPECT_EQ(set.drawn, 1);
  EXPECT_EQ(set.rejected, 1);
  EXPECT_TRUE(set.viewpoints.empty());
}

TEST(SampleContoursTest, SameSeedSameSamples) {
  const OccupancyMap map = WallMap();
  Rng a(5), b(5), c(6);
  const SampleSet first = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, {}, a);
  const SampleSet second = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, {}, b);
  const SampleSet other = SampleContours(map, kEverywhere, kEverywhere, kRCurrent, {}, c);
  ASSERT_EQ(first.viewpoints.size(), second.viewpoints.size());
  bool all_equal_to_other = first.viewpoints.size() == other.viewpoints.size();
  for (size_t i = 0; i < first.viewpoints.size(); ++i) {
    EXPECT_EQ(first.viewpoints[i].origin_W, second.viewpoints[i].origin_W);
    EXPECT_EQ(first.viewpoints[i].direction_W, second.viewpoints[i].direction_W);
    EXPECT_TRUE(first.viewpoints[i].T_W_C.isApprox(second.viewpoints[i].T_W_C, 0.0));
    all_equal_to_other = all_equal_to_other && i < other.viewpoints.size() &&
                         first.viewpoints[i].origin_W == other.viewpoints[i].origin_W;
  }
  EXPECT_FALSE(all_equal_to_other) << "another seed draws other samples";
}

// --- ROI contours ---

TEST(RoiContourTargetsTest, SingleFruitHitGivesTheFreeCellBeforeIt) {
  const OccupancyMap fruit = SingleRayMap(true);
  EXPECT_EQ(RoiContourTargets(fruit, kEverywhere), std::vector<CellKey>{KeyAt(fruit, Cell(9))});
  EXPECT_TRUE(RoiContourTargets(SingleRayMap(false), kEverywhere).empty())
      << "no ROI cell, no target";
}

TEST(RoiContourTargetsTest, MatchTheDefinitionOnAWallView) {
  const OccupancyMap map = WallMap();
  const Eigen::AlignedBox3d box(Cell(0, -30, -30), Cell(45, 30, 5));
  std::vector<CellKey> expected;
  for (const CellKey& key : map.CellKeys(CellState::kFree, box)) {
    if (!map.IsRoi(key) && HasRoiNeighbor(map, key) &&
        HasNeighborInState(map, key, CellState::kUnknown)) {
      expected.push_back(key);
    }
  }
  std::sort(expected.begin(), expected.end());
  ASSERT_FALSE(expected.empty()) << "the fruit strip at the rim of the view has ROI contours";
  EXPECT_EQ(RoiContourTargets(map, box), expected);
}

TEST(SampleRoiContoursTest, OriginsLieOnASphereAroundTheTarget) {
  const OccupancyMap map = SingleRayMap(true);
  SamplerConfig config;
  config.num_samples = 400;
  Rng rng(7);
  const SampleSet set = SampleRoiContours(map, kEverywhere, kEverywhere, kRCurrent, config, rng);
  EXPECT_EQ(set.drawn, 400) << "with replacement: every draw from the one target";
  ASSERT_EQ(set.viewpoints.size(), 400u);
  Eigen::Vector3d mean_offset = Eigen::Vector3d::Zero();
  for (const Viewpoint& vp : set.viewpoints) {
    ExpectConsistentViewpoint(vp, config);
    EXPECT_NEAR((vp.target_W - Cell(9)).norm(), 0.0, kTolerance);
    mean_offset += (vp.origin_W - vp.target_W).normalized() / 400.0;
  }
  // Uniform on the sphere: each component of the mean has a standard deviation 1/sqrt(3 * 400).
  EXPECT_LT(mean_offset.norm(), 0.15) << "origins cluster on one side: " << mean_offset.transpose();
}

TEST(SampleRoiContoursTest, OriginsOutsideTheWorkspaceAreRejected) {
  const OccupancyMap map = SingleRayMap(true);
  const Eigen::AlignedBox3d half(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, Cell(9).z()));
  Rng rng(8);
  const SampleSet set = SampleRoiContours(map, kEverywhere, half, kRCurrent, {}, rng);
  EXPECT_EQ(set.drawn, 100);
  EXPECT_GT(set.rejected, 20) << "about half the sphere lies above the workspace";
  EXPECT_GT(set.viewpoints.size(), 20u);
  for (const Viewpoint& vp : set.viewpoints) EXPECT_TRUE(half.contains(vp.origin_W));
}

TEST(SampleRoiContoursTest, SameSeedSameSamplesAndNoTargetsNoSamples) {
  const OccupancyMap map = WallMap();
  Rng a(9), b(9);
  const SampleSet first = SampleRoiContours(map, kEverywhere, kEverywhere, kRCurrent, {}, a);
  const SampleSet second = SampleRoiContours(map, kEverywhere, kEverywhere, kRCurrent, {}, b);
  ASSERT_FALSE(first.viewpoints.empty());
  ASSERT_EQ(first.viewpoints.size(), second.viewpoints.size());
  for (size_t i = 0; i < first.viewpoints.size(); ++i) {
    EXPECT_EQ(first.viewpoints[i].origin_W, second.viewpoints[i].origin_W);
    EXPECT_EQ(first.viewpoints[i].target_W, second.viewpoints[i].target_W);
  }
  const SampleSet none =
      SampleRoiContours(SingleRayMap(false), kEverywhere, kEverywhere, kRCurrent, {}, a);
  EXPECT_EQ(none.drawn, 0);
  EXPECT_TRUE(none.viewpoints.empty());
}

// --- Missing-surface targets ---

completion::TrackedShape ShapeWithMissing(const std::vector<Eigen::Vector3d>& missing_W,
                                          const Eigen::Vector3d& complete_center_W) {
  completion::TrackedShape shape;
  shape.active = true;
  shape.has_fit = true;
  shape.missing.missing_points_W = missing_W;
  shape.missing.num_missing = static_cast<int>(missing_W.size());
  shape.missing.complete_center_W = complete_center_W;
  shape.missing.missing_centroid_W = complete_center_W;
  shape.missing.enters_planning = true;
  return shape;
}

// On the single-ray map: (9, 1, 0) and (3, 1, 0) are unknown (predicted fruit cells) with the free
// face neighbours 9 and 3; cell 5 is free and cell 10 occupied, so neither is a fruit cell.
std::vector<Eigen::Vector3d> MixedMissingPoints() {
  return {Cell(9, 1, 0), Cell(5), Cell(10), Cell(3, 1, 0)};
}

TEST(MissingSurfaceTargetsTest, FreeNeighboursOfUnknownPredictedFruitCells) {
  const OccupancyMap map = SingleRayMap(false);
  const std::vector<completion::TrackedShape> shapes = {
      ShapeWithMissing(MixedMissingPoints(), Cell(9, 5, 0))};
  const std::vector<MissingSurfaceTargets> targets = MissingSurfaceTargetCells(map, shapes);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].shape_index, 0);
  const std::vector<CellKey> expected = {KeyAt(map, Cell(3)), KeyAt(map, Cell(9))};
  EXPECT_EQ(targets[0].targets, expected)
      << "cells 4 and 6 (next to the free missing point in cell 5) are not targets";
}

TEST(MissingSurfaceTargetsTest, MatchTheDefinitionOnAWallView) {
  const OccupancyMap map = WallMap();
  // Missing points on a grid through the wall region: some unknown, some free, some occupied.
  std::vector<Eigen::Vector3d> missing;
  for (int i = 30; i <= 50; i += 2) {
    for (int j = -20; j <= 20; j += 3) missing.push_back(Cell(i, j, 5));
  }
  const std::vector<completion::TrackedShape> shapes = {ShapeWithMissing(missing, Cell(45, 0, 0))};
  std::set<CellKey> fruit_cells;
  for (const Eigen::Vector3d& p : missing) {
    if (map.State(p) == CellState::kUnknown) fruit_cells.insert(KeyAt(map, p));
  }
  std::vector<CellKey> expected;
  for (const CellKey& key : map.CellKeys(CellState::kFree)) {
    for (const CellKey& n : OccupancyMap::Neighbors6(key)) {
      if (fruit_cells.count(n) > 0) {
        expected.push_back(key);
        break;
      }
    }
  }
  std::sort(expected.begin(), expected.end());
  ASSERT_GT(expected.size(), 2u);
  const std::vector<MissingSurfaceTargets> targets = MissingSurfaceTargetCells(map, shapes);
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].targets, expected);
}

TEST(MissingSurfaceTargetsTest, ShapesOutsidePlanningGiveNone) {
  const OccupancyMap map = SingleRayMap(false);
  completion::TrackedShape inactive = ShapeWithMissing(MixedMissingPoints(), Cell(9, 5, 0));
  inactive.active = false;
  completion::TrackedShape unfitted = inactive;
  unfitted.active = true;
  unfitted.has_fit = false;
  completion::TrackedShape too_few = unfitted;
  too_few.has_fit = true;
  too_few.missing.enters_planning = false;
  EXPECT_TRUE(MissingSurfaceTargetCells(map, {inactive, unfitted, too_few}).empty());
  EXPECT_FALSE(UsesMissingSurface(inactive));
  EXPECT_FALSE(UsesMissingSurface(unfitted));
  EXPECT_FALSE(UsesMissingSurface(too_few));
}

TEST(SampleMissingSurfaceTest, ViewpointsLookFromTheTargetAtTheCompleteCentre) {
  const OccupancyMap map = SingleRayMap(false);
  const std::vector<completion::TrackedShape> shapes = {
      ShapeWithMissing(MixedMissingPoints(), Cell(9, 5, 0)),
      ShapeWithMissing({Cell(6, 0, 1)}, Cell(6, 0, 4))};
  const SamplerConfig config;
  Rng rng(10);
  const SampleSet set = SampleMissingSurface(map, shapes, kEverywhere, kRCurrent, config, rng);
  EXPECT_EQ(set.drawn, 100);
  ASSERT_EQ(set.viewpoints.size(), 100u);
  ASSERT_EQ(set.shape_indices.size(), 100u);
  int per_shape[2] = {0, 0};
  for (size_t i = 0; i < set.viewpoints.size(); ++i) {
    const Viewpoint& vp = set.viewpoints[i];
    const int s = set.shape_indices[i];
    ASSERT_TRUE(s == 0 || s == 1);
    ++per_shape[s];
    ExpectConsistentViewpoint(vp, config);
    const Eigen::Vector3d to_center = shapes[s].missing.complete_center_W - vp.target_W;
    EXPECT_NEAR((to_center.normalized() - vp.direction_W).norm(), 0.0, 1e-9)
        << "the direction points at c_complete";
    if (s == 1) {
      EXPECT_NEAR((vp.target_W - Cell(6)).norm(), 0.0, kTolerance);
    }
  }
  EXPECT_EQ(per_shape[0], 50) << "draws alternate between the shapes";
  EXPECT_EQ(per_shape[1], 50);
}

TEST(SampleMissingSurfaceTest, OriginsOutsideTheWorkspaceAreRejected) {
  const OccupancyMap map = SingleRayMap(false);
  // Target cell 6, looking along +z at the centre: origins 0.3-0.5 m below it.
  const std::vector<completion::TrackedShape> shapes = {
      ShapeWithMissing({Cell(6, 0, 1)}, Cell(6, 0, 4))};
  const Eigen::AlignedBox3d above(Eigen::Vector3d(-1, -1, -0.2), Eigen::Vector3d(1, 1, 1));
  Rng rng(11);
  const SampleSet set = SampleMissingSurface(map, shapes, above, kRCurrent, {}, rng);
  EXPECT_EQ(set.drawn, 100);
  EXPECT_EQ(set.rejected, 100);
  EXPECT_TRUE(set.viewpoints.empty());
  EXPECT_TRUE(set.shape_indices.empty());
}

TEST(SampleMissingSurfaceTest, SameSeedSameSamples) {
  const OccupancyMap map = SingleRayMap(false);
  const std::vector<completion::TrackedShape> shapes = {
      ShapeWithMissing(MixedMissingPoints(), Cell(9, 5, 0))};
  Rng a(12), b(12);
  const SampleSet first = SampleMissingSurface(map, shapes, kEverywhere, kRCurrent, {}, a);
  const SampleSet second = SampleMissingSurface(map, shapes, kEverywhere, kRCurrent, {}, b);
  ASSERT_EQ(first.viewpoints.size(), second.viewpoints.size());
  std::set<double> distinct_x;
  for (size_t i = 0; i < first.viewpoints.size(); ++i) {
    EXPECT_EQ(first.viewpoints[i].origin_W, second.viewpoints[i].origin_W);
    EXPECT_EQ(first.viewpoints[i].target_W, second.viewpoints[i].target_W);
    distinct_x.insert(first.viewpoints[i].target_W.x());
  }
  EXPECT_EQ(distinct_x.size(), 2u) << "both targets (cells 3 and 9) are drawn";
}

TEST(SamplersTest, NoSamplesRequestedNoSamples) {
  SamplerConfig config;
  config.num_samples = 0;
  Rng rng(13);
  const OccupancyMap map = SingleRayMap(true);
  EXPECT_EQ(SampleContours(map, kEverywhere, kEverywhere, kRCurrent, config, rng).drawn, 0);
  EXPECT_EQ(SampleRoiContours(map, kEverywhere, kEverywhere, kRCurrent, config, rng).drawn, 0);
  const std::vector<completion::TrackedShape> shapes = {
      ShapeWithMissing(MixedMissingPoints(), Cell(9, 5, 0))};
  EXPECT_EQ(SampleMissingSurface(map, shapes, kEverywhere, kRCurrent, config, rng).drawn, 0);
}

}  // namespace
}  // namespace nbv::planning
