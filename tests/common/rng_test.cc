#include "core/common/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace nbv {
namespace {

TEST(RngTest, SameSeedGivesSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64()) << "draw " << i;
}

TEST(RngTest, DifferentSeedsDiffer) {
  Rng a(1), b(2);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += a.NextU64() == b.NextU64();
  EXPECT_EQ(equal, 0);
}

TEST(RngTest, UniformHasMeanHalfAndStaysInRange) {
  Rng rng(7);
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Standard error of the mean is 1/sqrt(12 n) = 6.5e-4.
  EXPECT_NEAR(sum / n, 0.5, 4e-3);
}

TEST(RngTest, NormalHasRequestedMeanAndDeviation) {
  Rng rng(9);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal(2.0, 0.5);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 2.0, 0.01);
  EXPECT_NEAR(sd, 0.5, 0.01);
}

TEST(RngTest, UniformIndexCoversRangeEvenly) {
  Rng rng(3);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) ++counts[rng.UniformIndex(5)];
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(counts[k], 10000, 500) << "bucket " << k;
}

TEST(RngTest, DerivedSeedsDependOnComponentName) {
  EXPECT_EQ(DeriveSeed(5, "sensor"), DeriveSeed(5, "sensor"));
  EXPECT_NE(DeriveSeed(5, "sensor"), DeriveSeed(5, "planner"));
  EXPECT_NE(DeriveSeed(5, "sensor"), DeriveSeed(6, "sensor"));
}

TEST(RngTest, StableHashIsFnv1a) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(StableHash(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(StableHash("a"), 0xaf63dc4c8601ec8cULL);
}

}  // namespace
}  // namespace nbv
