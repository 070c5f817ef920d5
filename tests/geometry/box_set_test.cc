#include "core/geometry/box_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/common/rng.h"

namespace nbv {
namespace {

Eigen::AlignedBox3d RandomBox(Rng& rng) {
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[k] = rng.Uniform(-2.0, 2.0);
    hi[k] = lo[k] + (rng.Uniform(0.0, 1.0) < 0.1 ? 0.0 : rng.Uniform(0.0, 1.5));  // some flat
  }
  return Eigen::AlignedBox3d(lo, hi);
}

// Points inside, outside along one, two or three axes, exactly on faces and corners, and far
// away: every distance must be Eigen's own bit for bit (playback's step lengths depend on it).
TEST(BoxSetTest, SquaredDistancesAreEigensBitForBit) {
  Rng rng(41);
  std::vector<Eigen::AlignedBox3d> boxes;
  BoxSet set;
  for (int i = 0; i < 13; ++i) {  // an odd count: the vectorised loops' remainder too
    boxes.push_back(RandomBox(rng));
    set.Add(boxes.back());
  }
  ASSERT_EQ(set.size(), 13);
  Eigen::ArrayXd out;
  int inside = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Vector3d p;
    const Eigen::AlignedBox3d& near = boxes[static_cast<size_t>(trial) % boxes.size()];
    for (int k = 0; k < 3; ++k) {
      switch (static_cast<int>(rng.Uniform(0.0, 4.0))) {
        case 0:
          p[k] = near.min()[k];  // on a face
          break;
        case 1:
          p[k] = near.max()[k];
          break;
        default:
          p[k] = rng.Uniform(-4.0, 4.0);
      }
    }
    if (trial % 50 == 0) p *= 1e3;
    const double least = set.SquaredDistances(p, &out);
    ASSERT_EQ(out.size(), set.size());
    double expected_least = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < boxes.size(); ++i) {
      const double expected = boxes[i].squaredExteriorDistance(p);
      ASSERT_EQ(out[static_cast<Eigen::Index>(i)], expected)
          << "box " << i << " [" << boxes[i].min().transpose() << "] - ["
          << boxes[i].max().transpose() << "], point " << p.transpose();
      expected_least = std::min(expected_least, expected);
      inside += expected == 0.0;
    }
    ASSERT_EQ(least, expected_least) << "point " << p.transpose();
  }
  EXPECT_GT(inside, 1000) << "too few points inside or on a box: the zero case went untested";
}

TEST(BoxSetTest, EmptySetHasNoNearestBox) {
  const BoxSet set;
  Eigen::ArrayXd out = Eigen::ArrayXd::Ones(3);
  EXPECT_EQ(set.SquaredDistances(Eigen::Vector3d(1, 2, 3), &out),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(out.size(), 0);
}

TEST(BoxSetTest, RejectsAnEmptyBox) {
  BoxSet set;
  EXPECT_DEATH(set.Add(Eigen::AlignedBox3d()), "empty box");
}

}  // namespace
}  // namespace nbv
