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

// (1/|from|) sum over `from` of the Euclidean (not squared) distance to the nearest point of
// `to`, in the input's unit. Both sets are non-empty.
double MeanNearestDistance(const std::vector<Eigen::Vector3d>& from,
                           const std::vector<Eigen::Vector3d>& to) {
  const KdTree tree(to);  // exact search
  double sum = 0.0;
  for (const Eigen::Vector3d& p : from) {
    size_t index = 0;
    double distance_sq = 0.0;
    tree.Nearest(p, &index, &distance_sq);
    sum += std::sqrt(distance_sq);
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace

ChamferResult Chamfer(const std::vector<Eigen::Vector3d>& reconstruction_m,
                      const std::vector<Eigen::Vector3d>& truth_m) {
  ChamferResult result;
  const std::vector<Eigen::Vector3d> reconstruction =
      FinitePoints(reconstruction_m, &result.n_nonfinite_dropped);
  const std::vector<Eigen::Vector3d> truth = FinitePoints(truth_m, &result.n_nonfinite_dropped);
  result.n_reconstruction = reconstruction.size();
  result.n_truth = truth.size();
  if (reconstruction.empty() || truth.empty()) return result;

  constexpr double kMmPerM = 1000.0;
  result.valid = true;
  result.reconstruction_to_truth_mm = kMmPerM * MeanNearestDistance(reconstruction, truth);
  result.truth_to_reconstruction_mm = kMmPerM * MeanNearestDistance(truth, reconstruction);
  result.mean_mm = 0.5 * (result.reconstruction_to_truth_mm + result.truth_to_reconstruction_mm);
  return result;
}

}  // namespace nbv::metrics
