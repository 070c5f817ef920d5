#include "core/geometry/radius_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <utility>
#include <vector>

#include "core/common/rng.h"

namespace nbv {
namespace {

std::vector<size_t> Sorted(std::vector<size_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<size_t> BruteForce(const std::vector<Eigen::Vector3d>& points, size_t i, double r) {
  std::vector<size_t> found;
  for (size_t j = 0; j < points.size(); ++j) {
    if ((points[j] - points[i]).squaredNorm() < r * r) found.push_back(j);
  }
  return found;
}

TEST(RadiusGridTest, NeighboursAgreeWithBruteForceOnAClusteredCloud) {
  // Points on a few small spheres and in a sparse haze, at a radius comparable to their spacing,
  // with negative coordinates so that cells on both sides of the origin are used.
  Rng rng(3);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d centre(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3),
                                 rng.Uniform(-0.3, 0.3));
    for (int i = 0; i < 300; ++i) {
      Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
      points.push_back(centre + 0.04 * d.normalized());
    }
  }
  for (int i = 0; i < 200; ++i) {
    points.emplace_back(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5));
  }
  const double radius = 0.015;
  const RadiusGrid grid(points, radius);
  ASSERT_EQ(grid.size(), points.size());
  std::vector<size_t> found;
  for (size_t i = 0; i < points.size(); ++i) {
    grid.Neighbours(i, &found);
    ASSERT_EQ(Sorted(found), BruteForce(points, i, radius)) << "point " << i;
  }
}

// Neighbours come by cell (lexicographic in the cells' x, y, z) and by index within a cell, as
// documented: the grid's sorted order. Three clouds of 9000 points (the grid sorts clouds of
// 8192 points or more another way): a compact one; a flat one whose points share their z cell;
// and one whose cells span more than 2^16 along x. Every 30th point's neighbours are checked.
TEST(RadiusGridTest, NeighboursComeByCellThenByIndex) {
  Rng rng(9);
  const double radius = 0.01;
  std::vector<std::vector<Eigen::Vector3d>> clouds(3);
  for (int i = 0; i < 9000; ++i) {
    clouds[0].emplace_back(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
    clouds[1].emplace_back(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), 0.0051);
    // Clumps 10 m apart along x, over 4 km: 400 000 cells across.
    const double clump_x = -20.0 + 10.0 * static_cast<double>(rng.UniformIndex(400));
    clouds[2].emplace_back(clump_x + rng.Uniform(0.0, 0.02), rng.Uniform(0.0, 0.02),
                           rng.Uniform(0.0, 0.02));
  }
  for (size_t c = 0; c < clouds.size(); ++c) {
    const std::vector<Eigen::Vector3d>& points = clouds[c];
    const RadiusGrid grid(points, radius);
    const auto cell = [&](size_t j) {
      return std::make_tuple(std::floor(points[j].x() / radius), std::floor(points[j].y() / radius),
                             std::floor(points[j].z() / radius), j);
    };
    std::vector<size_t> found;
    size_t others = 0;
    for (size_t i = 0; i < points.size(); i += 30) {
      grid.Neighbours(i, &found);
      std::vector<size_t> expected = BruteForce(points, i, radius);
      std::sort(expected.begin(), expected.end(),
                [&](size_t a, size_t b) { return cell(a) < cell(b); });
      ASSERT_EQ(found, expected) << "cloud " << c << ", point " << i;
      others += expected.size() - 1;
    }
    EXPECT_GT(others, 600u) << "test geometry: cloud " << c << " must have neighbours to order";
  }
}

// A line of points 6 mm apart over 840 m, across 84 000 cells of 1 cm (more than 2^16, which the
// grid sorts another way than smaller spans): each point links to the next one only.
TEST(RadiusGridTest, ForEachPairFindsTheNeighboursOfAVeryLongLine) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 140000; ++i) points.emplace_back(-420.0 + 0.006 * i, 0.3, -0.2);
  const RadiusGrid grid(points, 0.01);
  size_t pairs = 0;
  bool consecutive = true;
  grid.ForEachPair([&](size_t a, size_t b) {
    ++pairs;
    consecutive = consecutive && (a + 1 == b || b + 1 == a);
  });
  EXPECT_EQ(pairs, points.size() - 1) << "one pair per consecutive two points";
  EXPECT_TRUE(consecutive) << "only consecutive points are closer than 1 cm";
}

TEST(RadiusGridTest, ForEachPairVisitsEveryNeighbourPairOnce) {
  Rng rng(4);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 600; ++i) {
    Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
    points.push_back(Eigen::Vector3d(0.02 * (i % 3), -0.01, 0.0) + 0.03 * d.normalized());
  }
  points.push_back(points[7]);  // a duplicate: distance 0 is a pair too
  const double radius = 0.01;
  const RadiusGrid grid(points, radius);
  std::vector<std::pair<size_t, size_t>> visited;
  grid.ForEachPair(
      [&](size_t i, size_t j) { visited.emplace_back(std::min(i, j), std::max(i, j)); });
  std::sort(visited.begin(), visited.end());
  std::vector<std::pair<size_t, size_t>> expected;
  for (size_t i = 0; i < points.size(); ++i) {
    for (const size_t j : BruteForce(points, i, radius)) {
      if (j > i) expected.emplace_back(i, j);
    }
  }
  ASSERT_GT(expected.size(), points.size()) << "the cloud must be dense enough to have pairs";
  EXPECT_EQ(visited, expected) << "each pair closer than the radius once, no other pair";
}

TEST(RadiusGridTest, RadiusIsStrictAndIncludesTheQueryPoint) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {0, 0.2, 0}};
  const RadiusGrid grid(points, 0.5);
  std::vector<size_t> found;
  grid.Neighbours(0, &found);
  EXPECT_EQ(Sorted(found), (std::vector<size_t>{0, 3})) << "the point at exactly 0.5 is outside";
  grid.Neighbours(1, &found);
  EXPECT_EQ(Sorted(found), (std::vector<size_t>{1})) << "0.5 to both sides: only itself";
}

TEST(RadiusGridTest, DuplicatePointsAreAllNeighbours) {
  const std::vector<Eigen::Vector3d> points(5, Eigen::Vector3d(0.1, -0.2, 0.3));
  const RadiusGrid grid(points, 0.01);
  std::vector<size_t> found;
  grid.Neighbours(2, &found);
  EXPECT_EQ(Sorted(found), (std::vector<size_t>{0, 1, 2, 3, 4}));
}

TEST(RadiusGridTest, FarCoordinatesStayCorrect) {
  // Cell coordinates beyond 2^20 cells are clamped into the grid's range; neighbours must still
  // be exactly the points within the radius.
  const std::vector<Eigen::Vector3d> points = {{1e9, 0, 0},   {1e9 + 0.005, 0, 0}, {1e12, 0, 0},
                                               {-1e15, 3, 0}, {-1e15, 3.004, 0},   {0, 0, 0}};
  const RadiusGrid grid(points, 0.01);
  std::vector<size_t> found;
  for (size_t i = 0; i < points.size(); ++i) {
    grid.Neighbours(i, &found);
    EXPECT_EQ(Sorted(found), BruteForce(points, i, 0.01)) << "point " << i;
  }
}

TEST(RadiusGridTest, EmptySetIsEmpty) {
  const RadiusGrid grid({}, 0.01);
  EXPECT_EQ(grid.size(), 0u);
  EXPECT_FALSE(grid.AnyWithin(Eigen::Vector3d::Zero(), 0.005));
}

TEST(RadiusGridTest, AnyWithinAgreesWithBruteForceForFreeQueries) {
  // Queries anywhere (not points of the set), near and between two shells, at a distance just
  // below the grid's radius as the missing-surface test uses it.
  Rng rng(5);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 400; ++i) {
    Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
    points.push_back(Eigen::Vector3d(-0.1 * (i % 2), 0.05, 0.2) + 0.04 * d.normalized());
  }
  const double radius = 0.015;
  const double max_distance = radius * (1.0 - 1e-9);
  const RadiusGrid grid(points, radius);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d query(rng.Uniform(-0.2, 0.1), rng.Uniform(-0.05, 0.15),
                                rng.Uniform(0.1, 0.3));
    bool expected = false;
    for (const Eigen::Vector3d& p : points) {
      expected = expected || (p - query).squaredNorm() <= max_distance * max_distance;
    }
    ASSERT_EQ(grid.AnyWithin(query, max_distance), expected) << "query " << query.transpose();
    hits += expected ? 1 : 0;
  }
  EXPECT_GT(hits, 100) << "the queries must exercise both answers";
  EXPECT_LT(hits, 1900) << "the queries must exercise both answers";
}

TEST(RadiusGridTest, AnyWithinIsInclusive) {
  const RadiusGrid grid({{0, 0, 0}, {1, 0, 0}}, 0.5);
  EXPECT_TRUE(grid.AnyWithin({0.25, 0, 0}, 0.25)) << "a point at exactly max_distance counts";
  EXPECT_FALSE(grid.AnyWithin({0.5, 0, 0}, 0.25)) << "both points are 0.5 away";
  EXPECT_TRUE(grid.AnyWithin({1, 0, 0}, 0.0)) << "a query on a point, at distance 0";
}

TEST(RadiusGridDeathTest, AnyWithinNeedsADistanceBelowTheRadius) {
  const RadiusGrid grid({{0, 0, 0}}, 0.5);
  EXPECT_DEATH(grid.AnyWithin({0, 0, 0}, 0.5), "max_distance < radius");
}

}  // namespace
}  // namespace nbv
