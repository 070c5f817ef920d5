#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/geometry/superellipsoid.h"

namespace nbv::completion {

// The linear solver of each Levenberg-Marquardt step (see FitConfig::linear_solver).
enum class LinearSolver { kDenseNormalCholesky, kDenseQr };

// Superellipsoid fit of one fruit cluster (baseline: Marangoz et al. 2022).
struct FitConfig {
  int max_iterations = 100;
  // Weights of the centre and shape priors (baseline values; see FitSuperellipsoid).
  double center_prior_weight = 0.1;
  double shape_prior_weight = 0.1;
  // The baseline code adds both priors to every point's residual block, so they count once per
  // point (true, the default, reproduces that). That makes the shape prior strong enough to bias
  // one-sided views: about +10 % volume and 3 mm centre error on a 42 x 37 x 45 mm fruit, against
  // < 1 % and < 1 mm with each prior added once (false: our improvement, docs/defaults.md).
  bool priors_per_point = true;
  // Bounds of the semi-axes a, b, c and of the exponents e1, e2.
  double axis_min_m = 0.02;
  double axis_max_m = 0.15;
  double exponent_min = 0.3;
  double exponent_max = 0.9;
  // Ceres' projected line search after each trust-region step of this bounded problem (Ceres'
  // default, which the baseline ran; on by default). It costs an extra residual-and-Jacobian
  // evaluation per iteration plus backtracking where a bound is active; without it each step is
  // clamped onto the bounds, still Levenberg-Marquardt, and the active-set fits are ~2x faster.
  // Well-posed fits do not care (the scenario-1 ring: no detected volume moves by 0.1 %), but
  // fits of ill-posed clusters (two merged fruits, a sliver) do: in trials, clamped steps grew
  // such fits to 1191 ml instead of 744 ml and 1398 ml instead of 249 ml, which moved those
  // trials' mean volume accuracy by 12-27 points. Over the whole paper protocol the cells' means
  // moved by -2.4 to +2.6 points and completion took 28 % less time
  // (experiments/speed_clamped_steps.yaml, docs/performance.md). Off is for speed studies, not
  // for baseline comparisons.
  bool projected_line_search = true;
  // dense_normal_cholesky (the default) solves each step's normal equations, as the baseline
  // did: it left Ceres' default, SPARSE_NORMAL_CHOLESKY wherever Ceres is built with a sparse
  // library (ROS's is). dense_qr factors the Jacobian itself: better conditioned, and ~40 % slower
  // on these 11-parameter fits (1.84 against 1.33 ms for a cold 1521-point fit); the ring's fits
  // are the same to the printed digits either way.
  LinearSolver linear_solver = LinearSolver::kDenseNormalCholesky;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("max_iterations", &max_iterations, config::Range::Closed(1, 10000));
    a->Visit("center_prior_weight", &center_prior_weight, config::Range::NonNegative());
    a->Visit("shape_prior_weight", &shape_prior_weight, config::Range::NonNegative());
    a->Visit("priors_per_point", &priors_per_point);
    a->Visit("axis_min_m", &axis_min_m, config::Range::Closed(0.001, 1.0));
    a->Visit("axis_max_m", &axis_max_m, config::Range::Closed(0.001, 1.0));
    a->Require(axis_min_m <= axis_max_m, "axis_max_m", "must be >= axis_min_m");
    a->Visit("exponent_min", &exponent_min, config::Range::Closed(0.1, 2.0));
    a->Visit("exponent_max", &exponent_max, config::Range::Closed(0.1, 2.0));
    a->Require(exponent_min <= exponent_max, "exponent_max", "must be >= exponent_min");
    a->Visit("projected_line_search", &projected_line_search);
    a->VisitEnum("linear_solver", &linear_solver,
                 {{"dense_normal_cholesky", LinearSolver::kDenseNormalCholesky},
                  {"dense_qr", LinearSolver::kDenseQr}});
  }
};

enum class FitOutcome {
  kConverged,      // Ceres met a convergence tolerance
  kNoConvergence,  // max_iterations reached or the solver gave up; `shape` is the best iterate
  kTooFewPoints,   // fewer than kMinFitPoints points
  kInvalidInput,   // non-finite input, (nearly) collinear points or an inconsistent config
};

const char* FitOutcomeName(FitOutcome outcome);

inline constexpr int kMinFitPoints = 10;

struct FitResult {
  FitOutcome outcome = FitOutcome::kInvalidInput;
  std::string message;
  // Always finite. For kTooFewPoints / kInvalidInput it is the starting shape (or, when the
  // centre estimate itself is not finite, a default shape at the origin).
  Superellipsoid shape;
  int iterations = 0;         // Levenberg-Marquardt iterations (accepted and rejected steps)
  int line_search_steps = 0;  // steps of Ceres' projected line search (0 when it is off)
  LinearSolver linear_solver = LinearSolver::kDenseNormalCholesky;  // the one Ceres used
  // Ceres' cost 1/2 * sum of squared residuals, priors included; 0 when no fit ran.
  double final_cost = 0.0;
};

// Fits a superellipsoid to the surface points of one cluster with Ceres' Levenberg-Marquardt
// (single-threaded, silent, at most config.max_iterations iterations).
// Parameters: semi-axes a, b, c in [axis_min_m, axis_max_m]; exponents e1, e2 in [exponent_min,
// exponent_max]; centre t (free); rotation R as a unit quaternion (Ceres' QuaternionManifold).
// Cost, per point p: the radial Euclidean distance ||p_S|| * (1 - F(p_S)^(-e1/2)) with
// p_S = R^T (p - t) (squaring removes the sign, so this is the baseline's |...|); plus the
// baseline's priors w_c * sqrt(0.001 + ||t - center_estimate||^2) and
// w_s * sqrt(0.001 + (a-b)^2 + (b-c)^2 + (c-a)^2), each one residual block; with
// config.priors_per_point their weights are multiplied by sqrt(n), which gives exactly the cost of
// the baseline's n copies.
// Start: a = b = c = 0.05 m, e1 = e2 = 0.5, t = center_estimate_W, R = identity; or, with
// warm_start (e.g. the previous fit of the same cluster), its parameters clamped into the bounds.
// Never throws; the returned shape never contains NaN.
FitResult FitSuperellipsoid(const std::vector<Eigen::Vector3d>& points_W,
                            const Eigen::Vector3d& center_estimate_W, const FitConfig& config,
                            const Superellipsoid* warm_start = nullptr);

// Centre of a cluster as the regularised least-squares intersection of its normal lines (baseline
// estimateClusterCenter): the x minimising
//   sum_i ||(I - n_i n_i^T)(x - p_i)||^2 + lambda * ||x - mean||^2,
// i.e. (sum_i P_i + lambda I) x = sum_i P_i p_i + lambda * mean with P_i = I - n_i n_i^T. As in the
// baseline, lambda is not scaled by the number of points, so with well-spread normals
// (sum_i P_i ~ 2n/3 I) the pull toward the mean is about lambda / (2n/3 + lambda) of the way.
// It is solved for x - mean with a pseudo-inverse, so directions no line constrains (all normals
// parallel, lambda = 0) take the mean's coordinate. Normals need not be unit or consistently
// oriented; a point whose normal is zero or not finite adds no line (but counts in the mean).
// Non-finite points are skipped; with no finite point the result is the origin. Never NaN. Requires
// normals.size() == points.size() and lambda >= 0.
Eigen::Vector3d EstimateCenter(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Eigen::Vector3d>& normals, double lambda = 2.5);

}  // namespace nbv::completion
