#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace nbv::metrics {

// Chamfer distances between a reconstructed surface sample and a ground-truth surface sample.
//
// Variant: NON-SQUARED Euclidean nearest-neighbour distances, averaged per direction ("one-sided"
// or directed Chamfer):
//   reconstruction_to_truth = (1/|P|) sum_{p in P} min_{q in Q} |p - q|   (accuracy, table default)
//   truth_to_reconstruction = (1/|Q|) sum_{q in Q} min_{p in P} |q - p|   (completeness)
//   mean                    = (reconstruction_to_truth + truth_to_reconstruction) / 2  ("CD-l1")
// Inputs are in metres, outputs in millimetres.
struct ChamferResult {
  // False when either set has no finite point; then every distance is 0 (never NaN).
  bool valid = false;
  double reconstruction_to_truth_mm = 0.0;
  double truth_to_reconstruction_mm = 0.0;
  double mean_mm = 0.0;
  // Points that entered the computation (finite points only).
  size_t n_reconstruction = 0;
  size_t n_truth = 0;
  // Points dropped from both inputs together because a coordinate was NaN or infinite.
  size_t n_nonfinite_dropped = 0;
  // At each of the thresholds passed (mm), in percent: precision, the share of reconstruction
  // points nearer than the threshold to the truth; recall, the share of truth points nearer than
  // it to the reconstruction; and their F-score 2 P R / (P + R) (0 when either is 0). As the
  // sweet-pepper shape-completion benchmark of Magistri et al. (ICRA 2025) computes them: strict
  // "<", percentages. Empty when no thresholds were passed or the result is not valid.
  std::vector<double> precision_pct;
  std::vector<double> recall_pct;
  std::vector<double> f_score_pct;
};

// Exact nearest neighbours (kd-tree, no approximation). Points with a non-finite coordinate are
// dropped and counted in n_nonfinite_dropped; if a set is then empty the result is not valid.
// The distances are computed once for the Chamfer means and every threshold.
ChamferResult Chamfer(const std::vector<Eigen::Vector3d>& reconstruction_m,
                      const std::vector<Eigen::Vector3d>& truth_m,
                      const std::vector<double>& thresholds_mm = {});

}  // namespace nbv::metrics
