#pragma once

#include <vector>

#include <Eigen/Core>

namespace nbv::metrics {

// One detected fruit paired with one ground-truth fruit.
struct Match {
  int detected = -1;        // index into the detected centres
  int truth = -1;           // index into the ground-truth centres
  double distance_m = 0.0;  // Euclidean distance between the two centres
};

// Greedy global one-to-one matching of centres (the RVP evaluator's scheme, with a default of 10 cm
// instead of RVP's 20 cm): every (detected, truth) pair is ordered by distance, ties broken by the
// lower detected index, then the lower truth index; pairs are taken in that order while both ends
// are still unused and the distance is strictly below `max_distance_m`.
//
// Returns the matches in the order they were taken (non-decreasing distance). Empty inputs give
// no matches. A centre with a non-finite coordinate is never matched (its distances are not
// finite). `max_distance_m` must be >= 0 (checked).
std::vector<Match> GreedyMatch(const std::vector<Eigen::Vector3d>& detected_centers,
                               const std::vector<Eigen::Vector3d>& truth_centers,
                               double max_distance_m = 0.10);

// Volume accuracy acc_V = 1 - |v_detected - v_truth| / v_truth (as in the RVP evaluator):
// 1 for an exact volume, 0 for a zero or doubled volume, negative when v_detected > 2 v_truth.
// Volumes are computed by our own code, so bad values are programmer errors: v_truth must be
// finite and > 0, v_detected finite and >= 0 (checked; a failed check aborts with a message).
double VolumeAccuracy(double v_detected, double v_truth);

}  // namespace nbv::metrics
