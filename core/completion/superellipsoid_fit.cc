#include "core/completion/superellipsoid_fit.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <ceres/solver.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "core/common/check.h"

namespace nbv::completion {
namespace {

// |u|^k has no usable derivative at u = 0 for autodiff: with the exponent k itself a parameter,
// d/dk |u|^k = |u|^k * log|u| evaluates 0 * (-inf) = NaN. The cost therefore uses the smooth
// (u^2 + eps)^(k/2) with u = x/a etc. (dimensionless); eps = 1e-12 changes F only where
// |x| < ~1e-6 a, i.e. by far less than a nanometre on a fruit.
constexpr double kPowEpsilon = 1e-12;
// Floor under ||p_S||^2 (m^2) so that sqrt stays differentiable at the centre.
constexpr double kNormEpsilon = 1e-18;
// Constant inside both priors' square roots (baseline).
constexpr double kPriorOffset = 0.001;

template <typename T>
T SafeAbsPow(const T& u, const T& k) {
  using std::pow;
  return pow(u * u + T(kPowEpsilon), T(0.5) * k);
}

// Parameter blocks: shape = (a, b, c, e1, e2), t = centre (3), q = rotation S -> W as a unit
// quaternion (w, x, y, z), Ceres' order.
enum ShapeIndex { kA = 0, kB = 1, kC = 2, kE1 = 3, kE2 = 4, kShapeSize = 5 };

struct RadialResidual {
  explicit RadialResidual(const Eigen::Vector3d& p) : p_W(p) {}

  template <typename T>
  bool operator()(const T* shape, const T* t, const T* q, T* residual) const {
    using std::pow;
    using std::sqrt;
    const T d[3] = {T(p_W.x()) - t[0], T(p_W.y()) - t[1], T(p_W.z()) - t[2]};
    const T q_inverse[4] = {q[0], -q[1], -q[2], -q[3]};
    T p_S[3];
    ceres::QuaternionRotatePoint(q_inverse, d, p_S);  // p_S = R^T (p_W - t)
    const T& e1 = shape[kE1];
    const T& e2 = shape[kE2];
    const T xy_exponent = T(2.0) / e2;
    const T xy =
        SafeAbsPow(p_S[0] / shape[kA], xy_exponent) + SafeAbsPow(p_S[1] / shape[kB], xy_exponent);
    const T f = pow(xy, e2 / e1) + SafeAbsPow(p_S[2] / shape[kC], T(2.0) / e1);
    const T norm = sqrt(p_S[0] * p_S[0] + p_S[1] * p_S[1] + p_S[2] * p_S[2] + T(kNormEpsilon));
    // Signed: the square equals the baseline's ||p|| * |1 - F^(-e1/2)| squared, and the signed
    // form is smooth across the surface.
    residual[0] = norm * (T(1.0) - pow(f, T(-0.5) * e1));
    return true;
  }

  Eigen::Vector3d p_W;
};

struct CenterPrior {
  CenterPrior(const Eigen::Vector3d& c, double w) : center_estimate(c), weight(w) {}

  template <typename T>
  bool operator()(const T* t, T* residual) const {
    using std::sqrt;
    const T dx = t[0] - T(center_estimate.x());
    const T dy = t[1] - T(center_estimate.y());
    const T dz = t[2] - T(center_estimate.z());
    residual[0] = T(weight) * sqrt(T(kPriorOffset) + dx * dx + dy * dy + dz * dz);
    return true;
  }

  Eigen::Vector3d center_estimate;
  double weight;
};

struct ShapePrior {
  explicit ShapePrior(double w) : weight(w) {}

  template <typename T>
  bool operator()(const T* shape, T* residual) const {
    using std::sqrt;
    const T ab = shape[kA] - shape[kB];
    const T bc = shape[kB] - shape[kC];
    const T ca = shape[kC] - shape[kA];
    residual[0] = T(weight) * sqrt(T(kPriorOffset) + ab * ab + bc * bc + ca * ca);
    return true;
  }

  double weight;
};

bool AllFinite(const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

std::string CheckConfig(const FitConfig& c) {
  if (c.max_iterations < 1) return "max_iterations must be >= 1";
  if (!(c.center_prior_weight >= 0.0) || !std::isfinite(c.center_prior_weight) ||
      !(c.shape_prior_weight >= 0.0) || !std::isfinite(c.shape_prior_weight)) {
    return "prior weights must be finite and >= 0";
  }
  if (!(c.axis_min_m > 0.0) || !(c.axis_min_m <= c.axis_max_m) || !std::isfinite(c.axis_max_m)) {
    return "semi-axis bounds must satisfy 0 < axis_min_m <= axis_max_m < inf";
  }
  if (!(c.exponent_min > 0.0) || !(c.exponent_min <= c.exponent_max) ||
      !std::isfinite(c.exponent_max)) {
    return "exponent bounds must satisfy 0 < exponent_min <= exponent_max < inf";
  }
  return "";
}

// Empty when the points span at least a plane; otherwise why not.
std::string CheckSpread(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  covariance /= static_cast<double>(points.size());
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance, Eigen::EigenvaluesOnly)
          .eigenvalues();  // ascending
  if (!(eigenvalues(2) > 1e-14)) return "all points coincide (spread < 0.1 um)";
  if (!(eigenvalues(1) > 1e-6 * eigenvalues(2))) {
    return "points are (nearly) collinear: a surface fit is undetermined";
  }
  return "";
}

Superellipsoid ToShape(const double* shape, const double* t, const double* q) {
  Superellipsoid s;
  s.semi_axes_m = Eigen::Vector3d(shape[kA], shape[kB], shape[kC]);
  s.e1 = shape[kE1];
  s.e2 = shape[kE2];
  s.T_W_S = MakePose(Eigen::Vector3d(t[0], t[1], t[2]), Eigen::Quaterniond(q[0], q[1], q[2], q[3]));
  return s;
}

FitResult Fail(FitOutcome outcome, std::string message, const Superellipsoid& shape) {
  FitResult r;
  r.outcome = outcome;
  r.message = std::move(message);
  r.shape = shape;
  return r;
}

}  // namespace

const char* FitOutcomeName(FitOutcome outcome) {
  switch (outcome) {
    case FitOutcome::kConverged:
      return "converged";
    case FitOutcome::kNoConvergence:
      return "no_convergence";
    case FitOutcome::kTooFewPoints:
      return "too_few_points";
    case FitOutcome::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

FitResult FitSuperellipsoid(const std::vector<Eigen::Vector3d>& points_W,
                            const Eigen::Vector3d& center_estimate_W, const FitConfig& config,
                            const Superellipsoid* warm_start) {
  // The baseline's start, also what failures return.
  Superellipsoid start;
  start.semi_axes_m = Eigen::Vector3d::Constant(0.05);
  start.e1 = 0.5;
  start.e2 = 0.5;
  if (const std::string error = CheckConfig(config); !error.empty()) {
    return Fail(FitOutcome::kInvalidInput, "invalid FitConfig: " + error, start);
  }
  if (!center_estimate_W.allFinite()) {
    return Fail(FitOutcome::kInvalidInput, "centre estimate is not finite", start);
  }
  start.T_W_S.translation() = center_estimate_W;
  if (points_W.size() < static_cast<size_t>(kMinFitPoints)) {
    return Fail(FitOutcome::kTooFewPoints,
                std::to_string(points_W.size()) + " points, a fit needs at least " +
                    std::to_string(kMinFitPoints),
                start);
  }
  for (size_t i = 0; i < points_W.size(); ++i) {
    if (!points_W[i].allFinite()) {
      return Fail(FitOutcome::kInvalidInput, "point " + std::to_string(i) + " is not finite",
                  start);
    }
  }
  if (const std::string error = CheckSpread(points_W); !error.empty()) {
    return Fail(FitOutcome::kInvalidInput, error, start);
  }

  // Initial parameters, clamped into the bounds (Ceres needs a feasible start).
  const auto clamp_axis = [&](double v) {
    return std::clamp(v, config.axis_min_m, config.axis_max_m);
  };
  const auto clamp_exponent = [&](double v) {
    return std::clamp(v, config.exponent_min, config.exponent_max);
  };
  std::string note;
  Superellipsoid initial = start;
  if (warm_start != nullptr) {
    const bool usable = warm_start->semi_axes_m.allFinite() && std::isfinite(warm_start->e1) &&
                        std::isfinite(warm_start->e2) && warm_start->T_W_S.matrix().allFinite() &&
                        warm_start->T_W_S.linear().determinant() > 0.0;
    if (usable) {
      initial = *warm_start;
    } else {
      note = " (warm start ignored: not a finite proper rigid shape)";
    }
  }
  double shape[kShapeSize] = {
      clamp_axis(initial.semi_axes_m.x()), clamp_axis(initial.semi_axes_m.y()),
      clamp_axis(initial.semi_axes_m.z()), clamp_exponent(initial.e1), clamp_exponent(initial.e2)};
  const Eigen::Vector3d t0 = initial.T_W_S.translation();
  double t[3] = {t0.x(), t0.y(), t0.z()};
  const Eigen::Quaterniond q0n = Eigen::Quaterniond(initial.T_W_S.linear()).normalized();
  double q[4] = {q0n.w(), q0n.x(), q0n.y(), q0n.z()};
  start = ToShape(shape, t, q);

  ceres::Problem problem;
  for (const auto& p : points_W) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RadialResidual, 1, kShapeSize, 3, 4>(new RadialResidual(p)),
        nullptr, shape, t, q);
  }
  // priors_per_point: the baseline's n copies of each prior, as one block of weight w * sqrt(n).
  const double prior_scale =
      config.priors_per_point ? std::sqrt(static_cast<double>(points_W.size())) : 1.0;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CenterPrior, 1, 3>(new CenterPrior(
                               center_estimate_W, config.center_prior_weight * prior_scale)),
                           nullptr, t);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ShapePrior, 1, kShapeSize>(
                               new ShapePrior(config.shape_prior_weight * prior_scale)),
                           nullptr, shape);
  problem.SetManifold(q, new ceres::QuaternionManifold);
  for (int i = kA; i <= kC; ++i) {
    problem.SetParameterLowerBound(shape, i, config.axis_min_m);
    problem.SetParameterUpperBound(shape, i, config.axis_max_m);
  }
  for (int i = kE1; i <= kE2; ++i) {
    problem.SetParameterLowerBound(shape, i, config.exponent_min);
    problem.SetParameterUpperBound(shape, i, config.exponent_max);
  }

  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = config.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  FitResult result;
  // Ceres' iteration count: summary.iterations also holds the evaluation at the start.
  result.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  const bool finite = AllFinite(shape, kShapeSize) && AllFinite(t, 3) && AllFinite(q, 4) &&
                      std::isfinite(summary.final_cost);
  if (!finite) {
    result.outcome = FitOutcome::kNoConvergence;
    result.message = "solver produced non-finite parameters; returning the start shape" + note;
    result.shape = start;
    result.final_cost = std::isfinite(summary.initial_cost) ? summary.initial_cost : 0.0;
    return result;
  }
  result.shape = ToShape(shape, t, q);
  result.final_cost = summary.final_cost;
  std::ostringstream message;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      result.outcome = FitOutcome::kConverged;
      message << "converged";
      break;
    case ceres::NO_CONVERGENCE:
      result.outcome = FitOutcome::kNoConvergence;
      message << "no convergence";
      break;
    default:
      result.outcome = FitOutcome::kNoConvergence;
      message << "solver failed";
      break;
  }
  message << " after " << result.iterations << " iterations, cost " << summary.initial_cost
          << " -> " << summary.final_cost << " (" << summary.message << ")" << note;
  result.message = message.str();
  return result;
}

Eigen::Vector3d EstimateCenter(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Eigen::Vector3d>& normals, double lambda) {
  NBV_CHECK_MSG(normals.size() == points.size(), "one normal per point");
  NBV_CHECK_MSG(lambda >= 0.0, "lambda must be >= 0");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int count = 0;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    mean += p;
    ++count;
  }
  if (count == 0) return Eigen::Vector3d::Zero();
  mean /= count;
  // With y = x - mean: (sum P_i + lambda I) y = sum P_i (p_i - mean). Centring also keeps the
  // system well scaled for clusters far from the origin.
  Eigen::Matrix3d lhs = lambda * Eigen::Matrix3d::Identity();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || !normals[i].allFinite()) continue;
    const double length = normals[i].norm();
    if (!(length > 1e-12)) continue;
    const Eigen::Vector3d n = normals[i] / length;
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - n * n.transpose();
    lhs += projector;
    rhs += projector * (points[i] - mean);
  }
  // Minimum-norm solution: unconstrained directions keep the mean's coordinate.
  const Eigen::Vector3d offset = lhs.completeOrthogonalDecomposition().solve(rhs);
  if (!offset.allFinite()) return mean;
  return mean + offset;
}

}  // namespace nbv::completion
