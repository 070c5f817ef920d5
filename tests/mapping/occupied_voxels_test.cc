#include "core/mapping/occupied_voxels.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/rng.h"

namespace nbv::mapping {
namespace {

constexpr double kResolutionM = 0.01;

// Centre of the cell (i, j, k) counted from the world origin: cell i spans [i, i + 1) cm.
Eigen::Vector3d Cell(int i, int j, int k) {
  return ((Eigen::Vector3d(i, j, k).array() + 0.5) * kResolutionM).matrix();
}

int NumOccupiedLeavesLargerThanOneCell(const OccupancyMap& map) {
  int n = 0;
  map.ForEachLeaf([&n](const LeafBlock& leaf) {
    if (leaf.value.state == CellState::kOccupied && leaf.size_cells > 1) ++n;
  });
  return n;
}

// A few scattered surfaces seen from one origin, on both sides of the world origin.
OccupancyMap ScatteredMap() {
  OccupancyMap map;
  std::vector<Eigen::Vector3d> points_W;
  Rng rng(7);
  for (int i = 0; i < 300; ++i) {
    points_W.emplace_back(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), rng.Uniform(0.4, 0.5));
  }
  for (int i = 0; i < 100; ++i) {
    points_W.emplace_back(rng.Uniform(-0.5, -0.4), rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2));
  }
  map.Insert(points_W, {}, Eigen::Vector3d(0.003, -0.002, 0.001));
  return map;
}

TEST(OccupiedVoxelsTest, VoxelCellOfCountsFromTheWorldOriginLikeTheMapsKeys) {
  const OccupancyMap map;
  const VoxelSet grid(kResolutionM, Eigen::Vector3i::Zero(), Eigen::Vector3i::Zero());
  EXPECT_EQ(VoxelCellOf(CellKey{32768, 32768, 32768}), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(VoxelCellOf(CellKey{32767, 32800, 0}), Eigen::Vector3i(-1, 32, -32768));
  for (const Eigen::Vector3d& p_W :
       {Eigen::Vector3d(0.1234, -0.5678, 0.9), Eigen::Vector3d(-1.005, 2.0049, -0.0001)}) {
    const CellKey key = map.KeyOf(p_W).value();
    EXPECT_EQ(VoxelCellOf(key), grid.CellOf(p_W)) << p_W.transpose();
    EXPECT_TRUE(grid.CenterOf(VoxelCellOf(key)).isApprox(map.CenterOf(key), 1e-12));
  }
}

TEST(OccupiedVoxelsTest, EmptyMapGivesAnEmptySetAtTheMapsResolution) {
  OccupancyConfig config;
  config.resolution_m = 0.05;
  const VoxelSet set = OccupiedVoxels(OccupancyMap(config));
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.resolution_m(), 0.05);
}

TEST(OccupiedVoxelsTest, MembersAreExactlyTheMapsOccupiedCells) {
  const OccupancyMap map = ScatteredMap();
  const VoxelSet set = OccupiedVoxels(map);
  const std::vector<CellKey> occupied = map.CellKeys(CellState::kOccupied);
  ASSERT_GT(occupied.size(), 100u);
  EXPECT_EQ(set.count(), occupied.size());
  for (const CellKey& key : occupied) {
    EXPECT_TRUE(set.Contains(VoxelCellOf(key)))
        << "occupied cell missing: " << VoxelCellOf(key).transpose();
  }
  for (const Eigen::Vector3i& cell : set.Cells()) {
    EXPECT_EQ(map.State(set.CenterOf(cell)), CellState::kOccupied) << cell.transpose();
  }
}

// The snapshot's direct path: the cells of CellKeys(kOccupied), in its order, none missing or
// added.
TEST(OccupiedVoxelsTest, OccupiedCellsAreTheOccupiedKeysCellsInOrder) {
  const OccupancyMap map = ScatteredMap();
  const std::vector<CellKey> keys = map.CellKeys(CellState::kOccupied);
  const std::vector<Eigen::Vector3i> cells = map.OccupiedCells();
  ASSERT_GT(keys.size(), 100u);
  ASSERT_EQ(cells.size(), keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    ASSERT_EQ(cells[i], VoxelCellOf(keys[i])) << "cell " << i;
  }
}

// Point queries: the set answers like map.State == kOccupied, whether the point's cell is
// occupied, free (the rays) or unknown (never observed).
TEST(OccupiedVoxelsTest, ContainsAgreesWithTheMapStateAtEveryPoint) {
  const OccupancyMap map = ScatteredMap();
  const VoxelSet set = OccupiedVoxels(map);
  Rng rng(11);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p_W(rng.Uniform(-0.6, 0.4), rng.Uniform(-0.4, 0.4),
                              rng.Uniform(-0.3, 0.6));
    const CellState state = map.State(p_W);
    ++counts[static_cast<int>(state)];
    EXPECT_EQ(set.Contains(p_W), state == CellState::kOccupied) << p_W.transpose();
  }
  EXPECT_GT(counts[static_cast<int>(CellState::kUnknown)], 0);
  EXPECT_GT(counts[static_cast<int>(CellState::kFree)], 0);
  EXPECT_GT(counts[static_cast<int>(CellState::kOccupied)], 0);
}

TEST(OccupiedVoxelsTest, MergedOccupiedLeavesAreExpandedToSingleCells) {
  // A 4x4x4 block aligned to 4 cells (keys 32788.. are multiples of 4): one hit each, so OctoMap
  // merges it into one leaf.
  OccupancyMap map;
  std::vector<Eigen::Vector3d> block_W;
  for (int k = 8; k < 12; ++k) {
    for (int j = -4; j < 0; ++j) {
      for (int i = 20; i < 24; ++i) block_W.push_back(Cell(i, j, k));
    }
  }
  map.Insert(block_W, {}, Cell(0, 0, 0));
  ASSERT_GE(NumOccupiedLeavesLargerThanOneCell(map), 1) << "precondition: the block merged";
  const VoxelSet set = OccupiedVoxels(map);
  EXPECT_EQ(set.count(), 64u);
  for (const Eigen::Vector3d& c_W : block_W) EXPECT_TRUE(set.Contains(c_W)) << c_W.transpose();
  EXPECT_EQ(set.cell_bounds().min(), Eigen::Vector3i(20, -4, 8));
  EXPECT_EQ(set.cell_bounds().max(), Eigen::Vector3i(23, -1, 11));
}

TEST(OccupiedVoxelsTest, CellsClearedByLaterViewsLeaveTheSnapshot) {
  OccupancyMap map;
  map.Insert({Cell(30, 0, 0)}, {}, Cell(0, 0, 0));
  ASSERT_TRUE(OccupiedVoxels(map).Contains(Eigen::Vector3i(30, 0, 0)));
  // Rays to a wall behind it pass the cell: 0.7 + three misses of 0.4 bring it below one half.
  for (int view = 0; view < 3; ++view) map.Insert({Cell(60, 0, 0)}, {}, Cell(0, 0, 0));
  ASSERT_EQ(map.State(Cell(30, 0, 0)), CellState::kFree);
  const VoxelSet set = OccupiedVoxels(map);
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(30, 0, 0)));
  EXPECT_TRUE(set.Contains(Eigen::Vector3i(60, 0, 0)));
  EXPECT_EQ(set.count(), 1u);
}

TEST(OccupiedVoxelsTest, BoxKeepsTheOccupiedCellsWhoseCentreLiesInIt) {
  const OccupancyMap map = ScatteredMap();
  const Eigen::AlignedBox3d box_W(Eigen::Vector3d(-0.1, -0.2, 0.3), Eigen::Vector3d(0.2, 0.1, 0.6));
  const VoxelSet all = OccupiedVoxels(map);
  const VoxelSet in_box = OccupiedVoxels(map, box_W);
  size_t expected = 0;
  for (const Eigen::Vector3i& cell : all.Cells()) {
    const bool inside = box_W.contains(all.CenterOf(cell));
    expected += inside ? 1 : 0;
    EXPECT_EQ(in_box.Contains(cell), inside) << cell.transpose();
  }
  ASSERT_GT(expected, 0u);
  ASSERT_LT(expected, all.count());
  EXPECT_EQ(in_box.count(), expected);
  EXPECT_TRUE(OccupiedVoxels(map, Eigen::AlignedBox3d()).empty()) << "empty box, empty set";
}

}  // namespace
}  // namespace nbv::mapping
