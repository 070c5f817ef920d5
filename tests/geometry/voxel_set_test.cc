#include "core/geometry/voxel_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <tuple>
#include <vector>

#include "core/common/rng.h"

namespace nbv {
namespace {

using Cell = std::tuple<int, int, int>;

Cell AsTuple(const Eigen::Vector3i& c) { return {c.x(), c.y(), c.z()}; }

TEST(VoxelSetTest, DefaultIsEmptyWithEmptyExtent) {
  const VoxelSet set;
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.count(), 0u);
  EXPECT_EQ(set.dims(), Eigen::Vector3i::Zero());
  EXPECT_TRUE(set.ExtentBox().isEmpty());
  EXPECT_TRUE(set.Bounds().isEmpty());
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(0, 0, 0)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(0.001, 0.001, 0.001)));
  EXPECT_TRUE(set.Cells().empty());
}

// Cell c spans [c r, (c + 1) r): the grid is anchored at the world origin, negative cells included.
TEST(VoxelSetTest, CellOfFloorsAndCenterIsMidCell) {
  const VoxelSet set(0.01, Eigen::Vector3i::Zero(), Eigen::Vector3i::Zero());
  EXPECT_EQ(set.CellOf(Eigen::Vector3d(0.0, 0.005, 0.0099)), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(set.CellOf(Eigen::Vector3d(-0.0001, -0.01, -0.0101)), Eigen::Vector3i(-1, -1, -2));
  EXPECT_EQ(set.CellOf(Eigen::Vector3d(1.234, -0.567, 0.8905)), Eigen::Vector3i(123, -57, 89));
  EXPECT_TRUE(set.CenterOf(Eigen::Vector3i(3, -2, 0))
                  .isApprox(Eigen::Vector3d(0.035, -0.015, 0.005), 1e-12));
  const Eigen::AlignedBox3d box = set.BoxOf(Eigen::Vector3i(-1, 0, 2));
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-0.01, 0.0, 0.02), 1e-12));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(0.0, 0.01, 0.03), 1e-12));
}

TEST(VoxelSetTest, InsertThenContainsCellAndPointsInIt) {
  VoxelSet set(0.05, Eigen::Vector3i(-4, -4, -4), Eigen::Vector3i(8, 8, 8));
  set.Insert(Eigen::Vector3i(-2, 1, 3));
  EXPECT_TRUE(set.Contains(Eigen::Vector3i(-2, 1, 3)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(-2, 1, 2)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(-1, 1, 3)));
  // The cell spans [-0.10, -0.05) x [0.05, 0.10) x [0.15, 0.20).
  EXPECT_TRUE(set.Contains(Eigen::Vector3d(-0.0999, 0.0501, 0.1999)));
  EXPECT_TRUE(set.Contains(Eigen::Vector3d(-0.075, 0.075, 0.175)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(-0.0499, 0.075, 0.175))) << "next cell in +x";
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(-0.075, 0.075, 0.2001))) << "next cell in +z";
}

TEST(VoxelSetTest, ContainsIsFalseOutsideTheExtentAndForNonFinitePoints) {
  VoxelSet set(0.01, Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(2, 2, 2));
  set.Insert(Eigen::Vector3i(1, 1, 1));
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(2, 1, 1)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(-1, 1, 1)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(1000000, 1, 1)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(nan, 0.015, 0.015)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(0.015, inf, 0.015)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(0.015, 0.015, -inf)));
  EXPECT_FALSE(set.Contains(Eigen::Vector3d(1e300, 0.015, 0.015)));
  EXPECT_TRUE(set.Contains(Eigen::Vector3d(0.015, 0.015, 0.015)));
}

// A lone cell, a pair touching at a corner and a 3x3 plate: with min_neighbors 1 only the lone
// cell goes, with 2 the pair goes too, and the plate's every cell has >= 3 neighbours.
TEST(VoxelSetTest, WithMinNeighborsDropsCellsWithTooFewOccupiedNeighbours) {
  std::vector<Eigen::Vector3i> cells = {{-10, 0, 0}, {5, 5, 5}, {6, 6, 6}};
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) cells.emplace_back(20 + x, y, 0);
  const VoxelSet set = VoxelSet::FromCells(0.01, cells);
  EXPECT_EQ(set.WithMinNeighbors(0).count(), 12u);
  const VoxelSet one = set.WithMinNeighbors(1);
  EXPECT_EQ(one.count(), 11u);
  EXPECT_FALSE(one.Contains(Eigen::Vector3i(-10, 0, 0)));
  EXPECT_TRUE(one.Contains(Eigen::Vector3i(5, 5, 5)));
  const VoxelSet two = set.WithMinNeighbors(2);
  EXPECT_EQ(two.count(), 9u);
  EXPECT_FALSE(two.Contains(Eigen::Vector3i(6, 6, 6)));
  EXPECT_EQ(set.WithMinNeighbors(4).count(), 5u) << "the plate's 4 corners have 3 neighbours";
  EXPECT_EQ(set.WithMinNeighbors(1).resolution_m(), 0.01);
}

// Dense random clutter around a corner where the cell coordinates change sign and the rows'
// 64-cell words meet, so that neighbours across words, rows, slices and the extent's faces all
// occur.
VoxelSet RandomClutter(std::uint64_t seed, double fill) {
  Rng rng(seed);
  std::vector<Eigen::Vector3i> cells;
  for (int z = -4; z < 5; ++z) {
    for (int y = -5; y < 4; ++y) {
      for (int x = -70; x < 75; ++x) {
        if (rng.Bernoulli(fill)) cells.emplace_back(x, y, z);
      }
    }
  }
  return VoxelSet::FromCells(0.01, cells);
}

// The definition, one member at a time.
int OccupiedNeighbours(const VoxelSet& set, const Eigen::Vector3i& c) {
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx | dy | dz) != 0 && set.Contains(Eigen::Vector3i(c + Eigen::Vector3i(dx, dy, dz))))
          ++n;
  return n;
}

TEST(VoxelSetTest, WithMinNeighborsKeepsExactlyTheMembersWithThatManyNeighbours) {
  for (const double fill : {0.05, 0.3, 0.8}) {
    const VoxelSet set = RandomClutter(static_cast<std::uint64_t>(fill * 100), fill);
    for (const int k : {1, 2, 3, 7, 13, 26}) {
      const VoxelSet kept = set.WithMinNeighbors(k);
      std::vector<Eigen::Vector3i> expected;
      Eigen::AlignedBox<int, 3> bounds;
      for (const Eigen::Vector3i& c : set.Cells()) {
        if (OccupiedNeighbours(set, c) >= k) {
          expected.push_back(c);
          bounds.extend(c);
        }
      }
      ASSERT_EQ(kept.Cells(), expected) << "fill " << fill << ", at least " << k << " neighbours";
      EXPECT_EQ(kept.count(), expected.size()) << "fill " << fill << ", k " << k;
      if (!expected.empty()) {
        EXPECT_EQ(kept.cell_bounds().min(), bounds.min()) << "fill " << fill << ", k " << k;
        EXPECT_EQ(kept.cell_bounds().max(), bounds.max()) << "fill " << fill << ", k " << k;
      }
      EXPECT_EQ(kept.min_cell(), set.min_cell()) << "the same extent";
      EXPECT_EQ(kept.dims(), set.dims()) << "the same extent";
    }
  }
}

TEST(VoxelSetTest, WithMinNeighborsAboveTwentySixKeepsNothing) {
  const VoxelSet set = RandomClutter(3, 1.0);
  EXPECT_GT(set.WithMinNeighbors(26).count(), 0u) << "the inner cells of a full box have 26";
  EXPECT_EQ(set.WithMinNeighbors(27).count(), 0u);
}

TEST(VoxelSetTest, CoarsenedHoldsTheCoarseCellOfEveryMember) {
  for (const int shift : {0, 1, 2, 5}) {
    const VoxelSet set = RandomClutter(11 + static_cast<std::uint64_t>(shift), 0.02);
    std::vector<Eigen::Vector3i> coarse;
    for (const Eigen::Vector3i& c : set.Cells()) {
      // Floor division, written out.
      const double size = static_cast<double>(1 << shift);
      coarse.emplace_back(static_cast<int>(std::floor(c.x() / size)),
                          static_cast<int>(std::floor(c.y() / size)),
                          static_cast<int>(std::floor(c.z() / size)));
    }
    const VoxelSet expected = VoxelSet::FromCells(0.01 * (1 << shift), coarse);
    const VoxelSet got = set.Coarsened(shift);
    EXPECT_EQ(got.Cells(), expected.Cells()) << "shift " << shift;
    EXPECT_EQ(got.count(), expected.count()) << "shift " << shift;
    EXPECT_EQ(got.min_cell(), expected.min_cell()) << "shift " << shift;
    EXPECT_EQ(got.dims(), expected.dims()) << "shift " << shift;
    EXPECT_DOUBLE_EQ(got.resolution_m(), 0.01 * (1 << shift));
  }
  EXPECT_TRUE(VoxelSet().Coarsened(2).empty());
}

TEST(VoxelSetTest, EraseRemovesMembersOnlyAndKeepsTheRest) {
  VoxelSet set = VoxelSet::FromCells(0.01, {{0, 0, 0}, {3, 1, 2}, {70, 1, 2}});
  set.Erase(Eigen::Vector3i(3, 1, 2));
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(3, 1, 2)));
  EXPECT_EQ(set.count(), 2u);
  set.Erase(Eigen::Vector3i(3, 1, 2));        // not a member any more
  set.Erase(Eigen::Vector3i(500, 500, 500));  // outside the extent
  set.Erase(Eigen::Vector3i(1, 0, 0));        // in the extent, never a member
  EXPECT_EQ(set.count(), 2u);
  EXPECT_TRUE(set.Contains(Eigen::Vector3i(0, 0, 0)));
  EXPECT_TRUE(set.Contains(Eigen::Vector3i(70, 1, 2))) << "a cell in another word of the row";
}

TEST(VoxelSetTest, CountIgnoresRepeatedInsertsAndBoundsFollowMembers) {
  VoxelSet set(0.1, Eigen::Vector3i(-10, -10, -10), Eigen::Vector3i(20, 20, 20));
  EXPECT_TRUE(set.Bounds().isEmpty());
  set.Insert(Eigen::Vector3i(-3, 2, 0));
  set.Insert(Eigen::Vector3i(-3, 2, 0));
  set.Insert(Eigen::Vector3i(4, -1, 7));
  EXPECT_EQ(set.count(), 2u);
  EXPECT_EQ(set.cell_bounds().min(), Eigen::Vector3i(-3, -1, 0));
  EXPECT_EQ(set.cell_bounds().max(), Eigen::Vector3i(4, 2, 7));
  EXPECT_TRUE(set.Bounds().min().isApprox(Eigen::Vector3d(-0.3, -0.1, 0.0), 1e-12));
  EXPECT_TRUE(set.Bounds().max().isApprox(Eigen::Vector3d(0.5, 0.3, 0.8), 1e-12));
  EXPECT_TRUE(set.ExtentBox().min().isApprox(Eigen::Vector3d(-1, -1, -1), 1e-12));
  EXPECT_TRUE(set.ExtentBox().max().isApprox(Eigen::Vector3d(1, 1, 1), 1e-12));
}

TEST(VoxelSetTest, FromCellsHoldsExactlyTheCellsInTheirBoundingExtent) {
  const std::vector<Eigen::Vector3i> cells = {
      {5, -7, 100}, {-70, 3, 99}, {5, -7, 100}, {130, 0, 101}};
  const VoxelSet set = VoxelSet::FromCells(0.01, cells);
  EXPECT_EQ(set.count(), 3u);
  EXPECT_EQ(set.min_cell(), Eigen::Vector3i(-70, -7, 99));
  EXPECT_EQ(set.dims(), Eigen::Vector3i(201, 11, 3));
  EXPECT_EQ(set.cell_bounds().min(), Eigen::Vector3i(-70, -7, 99));
  EXPECT_EQ(set.cell_bounds().max(), Eigen::Vector3i(130, 3, 101));
  for (const Eigen::Vector3i& c : cells) EXPECT_TRUE(set.Contains(c)) << c.transpose();
  EXPECT_FALSE(set.Contains(Eigen::Vector3i(5, -7, 101)));
  EXPECT_TRUE(VoxelSet::FromCells(0.01, {}).empty());
}

// Random members against a std::set, across word boundaries (rows of 150 cells = 3 words).
TEST(VoxelSetTest, CellsListsEveryMemberOnceInXThenYThenZOrder) {
  VoxelSet set(0.01, Eigen::Vector3i(-75, -3, 10), Eigen::Vector3i(150, 7, 4));
  std::set<Cell> truth;
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3i c(-75 + static_cast<int>(rng.UniformIndex(150)),
                            -3 + static_cast<int>(rng.UniformIndex(7)),
                            10 + static_cast<int>(rng.UniformIndex(4)));
    set.Insert(c);
    truth.insert(AsTuple(c));
  }
  const std::vector<Eigen::Vector3i> cells = set.Cells();
  ASSERT_EQ(cells.size(), truth.size());
  ASSERT_EQ(set.count(), truth.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(truth.count(AsTuple(cells[i])), 1u) << cells[i].transpose();
    if (i > 0) {
      const Eigen::Vector3i& a = cells[i - 1];
      const Eigen::Vector3i& b = cells[i];
      EXPECT_TRUE(std::make_tuple(a.z(), a.y(), a.x()) < std::make_tuple(b.z(), b.y(), b.x()))
          << "order broken between " << a.transpose() << " and " << b.transpose();
    }
  }
}

// AnyInRange against brute force over random sub-ranges, some beyond the extent.
TEST(VoxelSetTest, AnyInRangeVisitsExactlyTheMembersInTheClippedRange) {
  VoxelSet set(0.01, Eigen::Vector3i(-70, 0, -5), Eigen::Vector3i(140, 5, 6));
  Rng rng(5);
  for (int i = 0; i < 300; ++i) {
    set.Insert(Eigen::Vector3i(-70 + static_cast<int>(rng.UniformIndex(140)),
                               static_cast<int>(rng.UniformIndex(5)),
                               -5 + static_cast<int>(rng.UniformIndex(6))));
  }
  const std::vector<Eigen::Vector3i> all = set.Cells();
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      const int x = static_cast<int>(rng.UniformIndex(160)) - 80;
      const int y = static_cast<int>(rng.UniformIndex(160)) - 80;
      lo[a] = std::min(x, y) / (a == 0 ? 1 : 10);
      hi[a] = std::max(x, y) / (a == 0 ? 1 : 10);
    }
    std::set<Cell> expected;
    for (const Eigen::Vector3i& c : all) {
      if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
        expected.insert(AsTuple(c));
      }
    }
    std::set<Cell> visited;
    const bool stopped = set.AnyInRange(lo, hi, [&](const Eigen::Vector3i& c) {
      EXPECT_TRUE(visited.insert(AsTuple(c)).second) << "visited twice: " << c.transpose();
      return false;
    });
    EXPECT_FALSE(stopped);
    EXPECT_EQ(visited, expected) << "range " << lo.transpose() << " .. " << hi.transpose();
  }
}

TEST(VoxelSetTest, AnyInRangeStopsAtTheFirstAcceptedMember) {
  VoxelSet set(0.01, Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(10, 1, 1));
  for (int x = 0; x < 10; ++x) set.Insert(Eigen::Vector3i(x, 0, 0));
  int calls = 0;
  const bool found = set.AnyInRange(Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(9, 0, 0),
                                    [&](const Eigen::Vector3i& c) {
                                      ++calls;
                                      return c.x() == 3;
                                    });
  EXPECT_TRUE(found);
  EXPECT_EQ(calls, 4) << "cells 0..3, then stop";
  EXPECT_FALSE(set.AnyInRange(Eigen::Vector3i(5, 0, 0), Eigen::Vector3i(4, 0, 0),
                              [](const Eigen::Vector3i&) { return true; }))
      << "lo > hi is an empty range";
}

TEST(VoxelSetTest, CopiesAreDeep) {
  VoxelSet a(0.01, Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(4, 4, 4));
  a.Insert(Eigen::Vector3i(1, 1, 1));
  VoxelSet b = a;
  b.Insert(Eigen::Vector3i(2, 2, 2));
  EXPECT_EQ(a.count(), 1u);
  EXPECT_FALSE(a.Contains(Eigen::Vector3i(2, 2, 2)));
  EXPECT_EQ(b.count(), 2u);
}

TEST(VoxelSetDeathTest, InsertOutsideTheExtentAborts) {
  VoxelSet set(0.01, Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(2, 2, 2));
  EXPECT_DEATH(set.Insert(Eigen::Vector3i(2, 0, 0)), "outside the extent");
}

TEST(VoxelSetDeathTest, BadResolutionOrDimsAbort) {
  EXPECT_DEATH(VoxelSet(0.0, Eigen::Vector3i::Zero(), Eigen::Vector3i::Ones()), "resolution_m");
  EXPECT_DEATH(VoxelSet(std::nan(""), Eigen::Vector3i::Zero(), Eigen::Vector3i::Ones()),
               "resolution_m");
  EXPECT_DEATH(VoxelSet(0.01, Eigen::Vector3i::Zero(), Eigen::Vector3i(1, -1, 1)), "dims");
  EXPECT_DEATH(VoxelSet(0.01, Eigen::Vector3i::Zero(), Eigen::Vector3i::Constant(1 << 13)),
               "2\\^36");
}

}  // namespace
}  // namespace nbv
