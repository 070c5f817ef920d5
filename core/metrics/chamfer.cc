#include "core/metrics/chamfer.h"

#include <cmath>

#include "core/geometry/kd_tree.h"

namespace nbv::metrics {
namespace {

std::vector<Eigen::Vector3d> FinitePoints(const std::vector<Eigen::Vector3d>& points,
                                          size_t* dropped) {
  std::vector<Eigen::Vector3d> finite;
  finite.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    if (p.allFinite()) {
      finite.push_back(p);
    } else {
      ++*dropped;
    }
  }
  return finite;
}

constexpr double kMmPerM = 1000.0;

// (1/|from|) sum over `from` of the Euclidean (not squared) distance to the nearest point of
// `to`, in the input's unit. Both sets are non-empty. (*within)[k]: the points of `from` nearer
// than thresholds_mm[k] / 1000 to `to`.
double MeanNearestDistance(const std::vector<Eigen::Vector3d>& from,
                           const std::vector<Eigen::Vector3d>& to,
                           const std::vector<double>& thresholds_mm, std::vector<size_t>* within) {
  const KdTree tree(to);  // exact search
  within->assign(thresholds_mm.size(), 0);
  double sum = 0.0;
  for (const Eigen::Vector3d& p : from) {
    size_t index = 0;
    double distance_sq = 0.0;
    tree.Nearest(p, &index, &distance_sq);
    const double distance = std::sqrt(distance_sq);
    sum += distance;
    for (size_t k = 0; k < thresholds_mm.size(); ++k) {
      if (kMmPerM * distance < thresholds_mm[k]) ++(*within)[k];
    }
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace

ChamferResult Chamfer(const std::vector<Eigen::Vector3d>& reconstruction_m,
                      const std::vector<Eigen::Vector3d>& truth_m,
                      const std::vector<double>& thresholds_mm) {
  ChamferResult result;
  const std::vector<Eigen::Vector3d> reconstruction =
      FinitePoints(reconstruction_m, &result.n_nonfinite_dropped);
  const std::vector<Eigen::Vector3d> truth = FinitePoints(truth_m, &result.n_nonfinite_dropped);
  result.n_reconstruction = reconstruction.size();
  result.n_truth = truth.size();
  if (reconstruction.empty() || truth.empty()) return result;

  result.valid = true;
  std::vector<size_t> precise, recalled;
  result.reconstruction_to_truth_mm =
      kMmPerM * MeanNearestDistance(reconstruction, truth, thresholds_mm, &precise);
  result.truth_to_reconstruction_mm =
      kMmPerM * MeanNearestDistance(truth, reconstruction, thresholds_mm, &recalled);
  result.mean_mm = 0.5 * (result.reconstruction_to_truth_mm + result.truth_to_reconstruction_mm);
  for (size_t k = 0; k < thresholds_mm.size(); ++k) {
    const double p = 100.0 * static_cast<double>(precise[k]) / reconstruction.size();
    const double r = 100.0 * static_cast<double>(recalled[k]) / truth.size();
    result.precision_pct.push_back(p);
    result.recall_pct.push_back(r);
    result.f_score_pct.push_back(p == 0.0 || r == 0.0 ? 0.0 : 2.0 * p * r / (p + r));
  }
  return result;
}

}  // namespace nbv::metrics
