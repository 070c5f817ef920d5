#include "core/metrics/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace nbv::metrics {
namespace {

// Expected p-values below were computed once with Debian 12's python3-scipy 1.10.1 and are
// hard-coded (the tests do not need Python):
//  - no ties: scipy.stats.mannwhitneyu(x, y, alternative=..., method='exact');
//  - ties: scipy's 'exact' method ignores ties, so the exact conditional p-value was obtained by
//    enumerating all C(n1 + n2, n1) splits of the pooled mid-ranks (scipy.stats.rankdata) in
//    Python, and cross-checked with scipy.stats.permutation_test(..., n_resamples=np.inf) where
//    noted;
//  - asymptotic: mannwhitneyu(..., method='asymptotic', use_continuity=True) (tie-corrected).
constexpr double kExactTol = 1e-12;  // both sides are exact ratios of integers
constexpr double kAsymTol = 1e-12;

std::vector<double> Nan() { return {std::numeric_limits<double>::quiet_NaN()}; }

// --- Mean and standard error -------------------------------------------------------------------

TEST(MedianTest, OddEvenEmptyAndNonFinite) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5) << "mean of the two middle values";
  EXPECT_EQ(Median({}), 0.0);
  EXPECT_EQ(Median({std::nan(""), 5.0, INFINITY, 1.0}), 3.0) << "non-finite values are left out";
}

TEST(MeanSeTest, KnownNumbers) {
  // {2, 4, 4, 4, 5, 5, 7, 9}: mean 5, sample variance 32 / 7, SE = sqrt(32 / 7 / 8) = sqrt(4 / 7).
  const MeanSe r = ComputeMeanSe({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(r.n, 8);
  EXPECT_DOUBLE_EQ(r.mean, 5.0);
  EXPECT_NEAR(r.standard_error, std::sqrt(4.0 / 7.0), 1e-15);
  EXPECT_NEAR(r.standard_error, 0.7559289460184544, 1e-15) << "scipy.stats.sem";
}

TEST(MeanSeTest, VolumeAccuraciesMatchScipySem) {
  const MeanSe r = ComputeMeanSe({0.585, 0.62, 0.591, 0.32, 0.448});
  EXPECT_NEAR(r.mean, 0.5128, 1e-15);
  EXPECT_NEAR(r.standard_error, 0.056652802225485716, 1e-15) << "scipy.stats.sem";
}

TEST(MeanSeTest, SingleValueHasZeroStandardError) {
  const MeanSe r = ComputeMeanSe({0.42});
  EXPECT_EQ(r.n, 1);
  EXPECT_DOUBLE_EQ(r.mean, 0.42);
  EXPECT_EQ(r.standard_error, 0.0) << "documented: n = 1 reports SE 0, not NaN";
}

TEST(MeanSeTest, EmptyGivesZeros) {
  const MeanSe r = ComputeMeanSe({});
  EXPECT_EQ(r.n, 0);
  EXPECT_EQ(r.mean, 0.0);
  EXPECT_EQ(r.standard_error, 0.0);
}

TEST(MeanSeTest, NonFiniteValuesAreExcludedAndCounted) {
  const double inf = std::numeric_limits<double>::infinity();
  const MeanSe r = ComputeMeanSe({1.0, std::nan(""), 3.0, inf, -inf});
  EXPECT_EQ(r.n, 2);
  EXPECT_EQ(r.n_excluded, 3);
  EXPECT_DOUBLE_EQ(r.mean, 2.0);
  EXPECT_DOUBLE_EQ(r.standard_error, 1.0);  // SD sqrt(2) over sqrt(2)
  const MeanSe only_nan = ComputeMeanSe(Nan());
  EXPECT_EQ(only_nan.n, 0);
  EXPECT_EQ(only_nan.mean, 0.0);
}

// --- U statistic -------------------------------------------------------------------------------

TEST(MannWhitneyUTest, CountsWinsAndHalfTies) {
  // Pairs against y = 2: 1 < 2 (0), 2 = 2 (0.5), 3 > 2 (1).
  EXPECT_DOUBLE_EQ(MannWhitneyU({1, 2, 3}, {2}), 1.5);
  EXPECT_DOUBLE_EQ(MannWhitneyU({2}, {1, 2, 3}), 1.5);
  EXPECT_DOUBLE_EQ(MannWhitneyU({5, 6}, {1, 2, 3}), 6.0);
  EXPECT_DOUBLE_EQ(MannWhitneyU({1, 2, 3}, {5, 6}), 0.0);
}

TEST(MannWhitneyUTest, USumsToProductOfSizes) {
  const std::vector<double> x = {1, 2, 2, 3, 5};
  const std::vector<double> y = {2, 3, 3, 4, 4, 7};
  EXPECT_DOUBLE_EQ(MannWhitneyU(x, y) + MannWhitneyU(y, x), 30.0);
}

TEST(MannWhitneyUTest, NanValuesAreExcluded) {
  EXPECT_DOUBLE_EQ(MannWhitneyU({1, 2, 3, std::nan("")}, {2, std::nan("")}), 1.5);
  EXPECT_DOUBLE_EQ(MannWhitneyU(Nan(), {1.0}), 0.0);
}

// --- Exact test --------------------------------------------------------------------------------

// x holds ranks {1..7, 17, 18, 19} of the pooled 20, so U = 82 - 55 = 27 (no ties).
const std::vector<double> kX27 = {1.2, 2.3, 3.1, 4.8, 5.5, 6.0, 7.7, 17.1, 18.4, 19.9};
const std::vector<double> kY27 = {8.2, 9.6, 10.1, 11.3, 12.8, 13.0, 14.4, 15.9, 16.5, 20.6};

TEST(MannWhitneyTest, TabulatedCriticalValueTenVersusTen) {
  const MannWhitneyResult r = MannWhitney(kX27, kY27, Alternative::kLess);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.exact) << "10 vs 10 must use the exact distribution";
  EXPECT_DOUBLE_EQ(r.u, 27.0);
  // Published tables: n1 = n2 = 10, U = 27 is the one-sided 5 % critical value, P(U <= 27) =
  // 0.0446.
  EXPECT_NEAR(r.p_value, 0.0446, 5e-5);
  // Exactly 8241 of the C(20, 10) = 184756 rank assignments have U <= 27 (scipy exact and a
  // Python enumeration agree: 0.04460477602892464).
  EXPECT_NEAR(r.p_value, 8241.0 / 184756.0, kExactTol);
}

TEST(MannWhitneyTest, GreaterTailOfTheSameSample) {
  const MannWhitneyResult r = MannWhitney(kX27, kY27, Alternative::kGreater);
  EXPECT_NEAR(r.p_value, 0.9623719933317457, kExactTol) << "P(U >= 27) = 177804 / 184756";
}

TEST(MannWhitneyTest, NoTiesFiveVersusSevenMatchesScipyExact) {
  const std::vector<double> x = {0.52, 0.61, 0.47, 0.70, 0.58};
  const std::vector<double> y = {0.41, 0.44, 0.50, 0.39, 0.55, 0.48, 0.36};
  const MannWhitneyResult greater = MannWhitney(x, y, Alternative::kGreater);
  EXPECT_DOUBLE_EQ(greater.u, 31.0);
  EXPECT_NEAR(greater.p_value, 0.015151515151515152, kExactTol) << "12 / 792";
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kLess).p_value, 0.991161616161616, kExactTol)
      << "785 / 792";
}

TEST(MannWhitneyTest, NoTiesThreeVersusFourMatchesScipyExact) {
  const std::vector<double> x = {3, 5, 7};
  const std::vector<double> y = {1, 2, 4, 6};
  EXPECT_DOUBLE_EQ(MannWhitney(x, y, Alternative::kGreater).u, 9.0);
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kGreater).p_value, 0.2, kExactTol) << "7 / 35";
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kLess).p_value, 0.8857142857142858, kExactTol)
      << "31 / 35";
}

TEST(MannWhitneyTest, NoTiesTwentyFiveVersusTwentyFiveMatchesScipyExact) {
  // The largest exact case: C(50, 25) ~ 1.3e14 assignments.
  std::vector<double> x;
  std::vector<double> y;
  for (int i = 0; i < 25; ++i) x.push_back((i * 13) % 53 + 0.25);
  for (int j = 0; j < 25; ++j) y.push_back((j * 17) % 59 + 0.75);
  const MannWhitneyResult less = MannWhitney(x, y, Alternative::kLess);
  EXPECT_TRUE(less.exact);
  EXPECT_DOUBLE_EQ(less.u, 324.0);
  EXPECT_NEAR(less.p_value, 0.5912478293583378, 1e-12);
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kGreater).p_value, 0.4162403948862006, 1e-12);
}

TEST(MannWhitneyTest, TiesFiveVersusFiveMatchesEnumeration) {
  // U = 8; enumeration 48 / 252 (less) and 213 / 252 (greater); scipy.stats.permutation_test
  // gives the same. The no-tie formula would be wrong here.
  const std::vector<double> x = {1, 2, 2, 3, 5};
  const std::vector<double> y = {2, 3, 3, 4, 4};
  const MannWhitneyResult less = MannWhitney(x, y, Alternative::kLess);
  EXPECT_TRUE(less.exact) << "ties are handled exactly, not by the normal approximation";
  EXPECT_DOUBLE_EQ(less.u, 8.0);
  EXPECT_NEAR(less.p_value, 48.0 / 252.0, kExactTol);
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kGreater).p_value, 213.0 / 252.0, kExactTol);
}

TEST(MannWhitneyTest, TiesSixVersusFourMatchesEnumeration) {
  // U = 19.5; enumeration 18 / 210 (greater) and 206 / 210 (less); permutation_test agrees.
  const std::vector<double> x = {0.5, 0.6, 0.6, 0.7, 0.7, 0.9};
  const std::vector<double> y = {0.4, 0.5, 0.6, 0.6};
  const MannWhitneyResult greater = MannWhitney(x, y, Alternative::kGreater);
  EXPECT_DOUBLE_EQ(greater.u, 19.5);
  EXPECT_NEAR(greater.p_value, 0.08571428571428572, kExactTol);
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kLess).p_value, 0.9809523809523809, kExactTol);
}

TEST(MannWhitneyTest, TiesTenVersusTenMatchesEnumeration) {
  // U = 69.5; enumeration over 184756 splits: 14095 (greater) and 171777 (less).
  const std::vector<double> x = {3, 5, 5, 6, 7, 7, 7, 8, 9, 9};
  const std::vector<double> y = {1, 2, 3, 3, 5, 6, 6, 7, 8, 8};
  const MannWhitneyResult greater = MannWhitney(x, y, Alternative::kGreater);
  EXPECT_DOUBLE_EQ(greater.u, 69.5);
  EXPECT_NEAR(greater.p_value, 14095.0 / 184756.0, kExactTol);
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kLess).p_value, 171777.0 / 184756.0, kExactTol);
}

TEST(MannWhitneyTest, LessOfXyEqualsGreaterOfYx) {
  const std::vector<double> x = {3, 5, 5, 6, 7, 7, 7, 8, 9, 9};
  const std::vector<double> y = {1, 2, 3, 3, 5, 6, 6, 7, 8, 8, 4.5};
  for (MannWhitneyMethod method : {MannWhitneyMethod::kExact, MannWhitneyMethod::kAsymptotic}) {
    EXPECT_DOUBLE_EQ(MannWhitney(x, y, Alternative::kLess, method).p_value,
                     MannWhitney(y, x, Alternative::kGreater, method).p_value);
    EXPECT_DOUBLE_EQ(MannWhitney(x, y, Alternative::kGreater, method).p_value,
                     MannWhitney(y, x, Alternative::kLess, method).p_value);
  }
}

TEST(MannWhitneyTest, AllTiedGivesOneForBothAlternatives) {
  // Every split gives U = n1 n2 / 2 = 6, so both tails contain the whole distribution (35 / 35).
  for (MannWhitneyMethod method : {MannWhitneyMethod::kExact, MannWhitneyMethod::kAsymptotic}) {
    const MannWhitneyResult less = MannWhitney({1, 1, 1}, {1, 1, 1, 1}, Alternative::kLess, method);
    const MannWhitneyResult greater =
        MannWhitney({1, 1, 1}, {1, 1, 1, 1}, Alternative::kGreater, method);
    EXPECT_DOUBLE_EQ(less.u, 6.0);
    EXPECT_EQ(less.p_value, 1.0);
    EXPECT_EQ(greater.p_value, 1.0);
  }
}

TEST(MannWhitneyTest, SingleValuesEachSide) {
  EXPECT_NEAR(MannWhitney({3.0}, {2.0}, Alternative::kGreater).p_value, 0.5, kExactTol);
  EXPECT_NEAR(MannWhitney({3.0}, {2.0}, Alternative::kLess).p_value, 1.0, kExactTol);
  EXPECT_NEAR(MannWhitney({2.0}, {2.0}, Alternative::kGreater).p_value, 1.0, kExactTol);
}

// --- Asymptotic --------------------------------------------------------------------------------

TEST(MannWhitneyTest, LargeSamplesUseTieCorrectedNormalApproximation) {
  // 30 vs 40 half-integers with many ties: beyond the exact limit, so kAuto goes asymptotic.
  std::vector<double> x;
  std::vector<double> y;
  for (int i = 0; i < 30; ++i) x.push_back(((i * 7) % 23) / 2.0);
  for (int j = 0; j < 40; ++j) y.push_back(((j * 5) % 19) / 2.0 + 1.0);
  const MannWhitneyResult greater = MannWhitney(x, y, Alternative::kGreater);
  EXPECT_FALSE(greater.exact);
  EXPECT_DOUBLE_EQ(greater.u, 620.5);
  EXPECT_NEAR(greater.p_value, 0.40609015699539086, kAsymTol) << "scipy asymptotic";
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kLess).p_value, 0.5985110226352981, kAsymTol);
}

TEST(MannWhitneyTest, AsymptoticOnSmallTiedSampleMatchesScipy) {
  const std::vector<double> x = {3, 5, 5, 6, 7, 7, 7, 8, 9, 9};
  const std::vector<double> y = {1, 2, 3, 3, 5, 6, 6, 7, 8, 8};
  const MannWhitneyResult greater =
      MannWhitney(x, y, Alternative::kGreater, MannWhitneyMethod::kAsymptotic);
  EXPECT_FALSE(greater.exact);
  EXPECT_NEAR(greater.p_value, 0.07338026562884171, kAsymTol);
  EXPECT_NEAR(MannWhitney(x, y, Alternative::kLess, MannWhitneyMethod::kAsymptotic).p_value,
              0.9366743673029279, kAsymTol);
  EXPECT_NEAR(MannWhitney(kX27, kY27, Alternative::kLess, MannWhitneyMethod::kAsymptotic).p_value,
              0.04448650585090664, kAsymTol);
}

// --- Degenerate input --------------------------------------------------------------------------

TEST(MannWhitneyTest, EmptySampleIsNotValidWithPOne) {
  for (const auto& [x, y] : std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {{}, {1.0}}, {{1.0}, {}}, {{}, {}}, {Nan(), {1.0, 2.0}}}) {
    const MannWhitneyResult r = MannWhitney(x, y, Alternative::kLess);
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.u, 0.0);
    EXPECT_EQ(r.p_value, 1.0) << "no data is no evidence against H0, never NaN";
  }
}

TEST(MannWhitneyTest, NanValuesAreExcludedFromTheTest) {
  std::vector<double> x = kX27;
  std::vector<double> y = kY27;
  x.push_back(std::nan(""));
  y.insert(y.begin(), std::nan(""));
  const MannWhitneyResult r = MannWhitney(x, y, Alternative::kLess);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.n_x, 10);
  EXPECT_EQ(r.n_y, 10);
  EXPECT_NEAR(r.p_value, 8241.0 / 184756.0, kExactTol);
}

TEST(MannWhitneyDeathTest, ExactBeyondLimitIsAProgrammerError) {
  const std::vector<double> big(kMannWhitneyMaxExact + 1, 1.0);
  EXPECT_DEATH(MannWhitney(big, {1.0}, Alternative::kLess, MannWhitneyMethod::kExact),
               "kMannWhitneyMaxExact");
}

}  // namespace
}  // namespace nbv::metrics
