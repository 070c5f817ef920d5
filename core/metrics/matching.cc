#include "core/metrics/matching.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/common/check.h"

namespace nbv::metrics {

std::vector<Match> GreedyMatch(const std::vector<Eigen::Vector3d>& detected_centers,
                               const std::vector<Eigen::Vector3d>& truth_centers,
                               double max_distance_m) {
  NBV_CHECK_MSG(max_distance_m >= 0.0, "GreedyMatch: max_distance_m must be >= 0");
  std::vector<Match> candidates;
  for (size_t d = 0; d < detected_centers.size(); ++d) {
    for (size_t t = 0; t < truth_centers.size(); ++t) {
      const double distance = (detected_centers[d] - truth_centers[t]).norm();
      // A NaN distance fails this comparison, so a non-finite centre never enters.
      if (distance < max_distance_m) {
        candidates.push_back({static_cast<int>(d), static_cast<int>(t), distance});
      }
    }
  }
  // All distances are finite here, so this is a strict total order and the result does not
  // depend on the sort algorithm.
  std::sort(candidates.begin(), candidates.end(), [](const Match& a, const Match& b) {
    return std::tie(a.distance_m, a.detected, a.truth) <
           std::tie(b.distance_m, b.detected, b.truth);
  });

  std::vector<bool> detected_used(detected_centers.size(), false);
  std::vector<bool> truth_used(truth_centers.size(), false);
  std::vector<Match> matches;
  for (const Match& candidate : candidates) {
    if (detected_used[candidate.detected] || truth_used[candidate.truth]) continue;
    detected_used[candidate.detected] = true;
    truth_used[candidate.truth] = true;
    matches.push_back(candidate);
  }
  return matches;
}

double VolumeAccuracy(double v_detected, double v_truth) {
  NBV_CHECK_MSG(std::isfinite(v_truth) && v_truth > 0.0,
                "VolumeAccuracy: v_truth must be finite and > 0");
  NBV_CHECK_MSG(std::isfinite(v_detected) && v_detected >= 0.0,
                "VolumeAccuracy: v_detected must be finite and >= 0");
  return 1.0 - std::abs(v_detected - v_truth) / v_truth;
}

}  // namespace nbv::metrics
