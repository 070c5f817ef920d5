#pragma once

#include <vector>

namespace nbv::metrics {

// Mean and standard error of the mean, for result tables that give "mean ± SE" with n stated.
struct MeanSe {
  double mean = 0.0;
  // Sample standard deviation (divisor n - 1) over sqrt(n). With n = 1 the spread is unknown and
  // the standard error is reported as 0; with n = 0 mean and standard error are 0.
  double standard_error = 0.0;
  int n = 0;           // values used
  int n_excluded = 0;  // values left out because they were NaN or infinite
};

// Non-finite values are excluded (and counted), never propagated.
MeanSe ComputeMeanSe(const std::vector<double>& values);

// The median of the finite values (the mean of the two middle ones for an even count); 0 when
// there is none.
double Median(const std::vector<double>& values);

// Mann-Whitney U statistic of x: the number of pairs (x_i, y_j) with x_i > y_j, plus 0.5 for each
// tied pair (scipy's U1). U of y is n_x n_y - U of x. NaN values are excluded (infinities are
// ordinary values for a rank test).
double MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

// Alternative hypothesis of the one-sided test.
enum class Alternative {
  kGreater,  // H1: x is stochastically greater than y; p = P(U >= u_observed)
  kLess,     // H1: x is stochastically less than y;    p = P(U <= u_observed)
};

enum class MannWhitneyMethod {
  // Exact when both samples have at most kMannWhitneyMaxExact values, else asymptotic.
  kAuto,
  // Exact permutation distribution of U given the observed ties (mid-ranks), enumerated by
  // dynamic programming over all C(n_x + n_y, n_x) assignments. Requires both samples to have at
  // most kMannWhitneyMaxExact values (checked).
  kExact,
  // Normal approximation with tie correction and continuity correction (scipy's 'asymptotic'
  // with use_continuity=True).
  kAsymptotic,
};

inline constexpr int kMannWhitneyMaxExact = 25;

struct MannWhitneyResult {
  // False when a sample is empty after NaN removal; then u = 0 and p_value = 1 (no evidence).
  bool valid = false;
  double u = 0.0;        // U of x, as MannWhitneyU
  double p_value = 1.0;  // one-sided, for the requested alternative
  bool exact = false;    // true if p_value comes from the exact distribution
  int n_x = 0;           // values used (NaN excluded)
  int n_y = 0;
};

// One-sided Mann-Whitney U test (Wilcoxon rank-sum) of x against y. When every value is tied the
// statistic cannot move and p = 1 for both alternatives.
MannWhitneyResult MannWhitney(const std::vector<double>& x, const std::vector<double>& y,
                              Alternative alternative,
                              MannWhitneyMethod method = MannWhitneyMethod::kAuto);

}  // namespace nbv::metrics
