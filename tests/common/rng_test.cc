#include "core/common/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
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

// Blocks of odd and even sizes (and of none), so that blocks begin and end with a spare draw
// pending; each draw's mean and deviation differ, and a Normal() and a Uniform() after each block
// check that the generator is left as the calls would leave it.
TEST(RngTest, NormalPartsAreTheNextNormalCallsBitForBit) {
  Rng batched(11), sequential(11);
  int draws = 0;
  for (const size_t n : {1, 0, 2, 3, 7, 1, 1, 64, 5, 1000, 1, 0, 4, 9}) {
    std::vector<double> a(n), b(n);
    batched.NormalParts(n, a.data(), b.data());
    for (size_t i = 0; i < n; ++i, ++draws) {
      const double mean = 0.25 * static_cast<double>(draws % 5) - 0.5;
      const double stddev = 0.001 + 0.3 * static_cast<double>(draws % 7);
      const double expected = sequential.Normal(mean, stddev);
      const double got = mean + stddev * a[i] * b[i];
      ASSERT_EQ(std::memcmp(&expected, &got, sizeof(double)), 0)
          << "draw " << draws << " (block of " << n << ", position " << i << "): " << got
          << " != Normal()'s " << expected;
    }
    ASSERT_EQ(batched.Normal(1.0, 2.0), sequential.Normal(1.0, 2.0))
        << "the draw after the block of " << n;
    ASSERT_EQ(batched.Uniform(), sequential.Uniform()) << "the uniform after the block of " << n;
  }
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

TEST(RngTest, HashHexIsSixteenLowercaseDigitsWithLeadingZeros) {
  EXPECT_EQ(HashHex(0), "0000000000000000");
  EXPECT_EQ(HashHex(0xcbf29ce484222325ULL), "cbf29ce484222325");
  EXPECT_EQ(HashHex(0xabcULL), "0000000000000abc");
}

TEST(RngTest, StableHashAppendContinuesTheHashOfTheBytesBefore) {
  EXPECT_EQ(StableHashAppend(StableHash("foo"), "bar"), StableHash("foobar"));
  EXPECT_EQ(StableHashAppend(StableHash("foobar"), ""), StableHash("foobar"));
}

// Golden values: the first outputs for seed 42, computed once and checked against an independent
// implementation of SplitMix64, xoshiro256** and FNV-1a. A change here changes every trial's
// random draws, so it must be deliberate (and break result comparisons across versions).
TEST(RngGoldenTest, NextU64MatchesGoldenValues) {
  Rng rng(42);
  EXPECT_EQ(rng.NextU64(), 0x15780b2e0c2ec716ULL) << "draw 0: the seeding or the generator changed";
  EXPECT_EQ(rng.NextU64(), 0x6104d9866d113a7eULL) << "draw 1";
  EXPECT_EQ(rng.NextU64(), 0xae17533239e499a1ULL) << "draw 2";
}

TEST(RngGoldenTest, UniformMatchesGoldenValues) {
  Rng rng(42);
  EXPECT_EQ(rng.Uniform(), 0x1.5780b2e0c2ecp-4) << "draw 0: Uniform is not NextU64's top 53 bits";
  EXPECT_EQ(rng.Uniform(), 0x1.84136619b444ep-2) << "draw 1";
  EXPECT_EQ(rng.Uniform(), 0x1.5c2ea66473c93p-1) << "draw 2";
}

TEST(RngGoldenTest, UniformIndexMatchesGoldenValues) {
  Rng rng(42);
  EXPECT_EQ(rng.UniformIndex(10), 2u) << "draw 0";
  EXPECT_EQ(rng.UniformIndex(10), 2u) << "draw 1";
  EXPECT_EQ(rng.UniformIndex(10), 9u) << "draw 2";
  EXPECT_EQ(rng.UniformIndex(10), 3u) << "draw 3";
}

// Normal goes through std::log, which IEEE 754 does not require to be correctly rounded (sqrt it
// does). The values are exact where log is correctly rounded for these arguments (glibc); on
// another C library the guarantee is the library's.
TEST(RngGoldenTest, NormalMatchesGoldenValues) {
  Rng rng(42);
  EXPECT_EQ(rng.Normal(), -0x1.73d2feb0fb377p-1) << "draw 0: the polar method changed";
  EXPECT_EQ(rng.Normal(), -0x1.b088028693f9cp-3) << "draw 1: the spare of draw 0";
  EXPECT_EQ(rng.Normal(), 0x1.c5e21f7812a4cp-3) << "draw 2";
}

// With a mean and a deviation other than 0 and 1 the order of the products shows: the first of a
// pair is mean + (stddev * u) * factor, its spare mean + stddev * (v * factor). The first four
// draws, and an FNV-1a hash of the bits of the first 1000 (a changed product order changes some of
// them, though not necessarily the first four).
TEST(RngGoldenTest, ScaledNormalMatchesGoldenValues) {
  Rng rng(42);
  EXPECT_EQ(rng.Normal(0.25, 0.3), 0x1.073e6cae7d5c4p-5) << "draw 0";
  EXPECT_EQ(rng.Normal(0.25, 0.3), 0x1.7e3d98d7a0684p-3) << "draw 1: the spare of draw 0";
  EXPECT_EQ(rng.Normal(0.25, 0.3), 0x1.44151e5202cbep-2) << "draw 2";
  EXPECT_EQ(rng.Normal(0.25, 0.3), 0x1.a098703a9fc97p-2) << "draw 3: the spare of draw 2";
  Rng again(42);
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (int i = 0; i < 1000; ++i) {
    const double x = again.Normal(0.25, 0.3);
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof(bits));
    hash = (hash ^ bits) * 0x100000001b3ULL;
  }
  EXPECT_EQ(hash, 0x03df3b30993c39c4ULL) << "the first 1000 draws changed";
}

TEST(RngGoldenTest, StableHashMatchesGoldenValues) {
  EXPECT_EQ(StableHash("foobar"), 0x85944171f73967e8ULL) << "published FNV-1a 64 vector";
  EXPECT_EQ(StableHash("sensor"), 0xe27214187bb4af5bULL);
}

TEST(RngGoldenTest, DeriveSeedMatchesGoldenValues) {
  EXPECT_EQ(DeriveSeed(5, "sensor"), 0x233b74b6d1a22474ULL);
  EXPECT_EQ(DeriveSeed(0, "path_planner.sampler"), 0xb02daa584a5ee8e7ULL);
}

}  // namespace
}  // namespace nbv
