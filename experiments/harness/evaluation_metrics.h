#pragma once

#include <optional>

#include "core/config/archive.h"

namespace nbv::harness {

// The evaluation of a reconstruction over the detected fruits. A mean over nothing (no fruit
// detected, or no detected fruit with a Chamfer pair) is absent: no data is not a perfect score. It
// is a block of columns of views.csv (the record's Serialize visits it in place, so the row stays
// flat) and summary.json's "metrics".
struct EvaluationMetrics {
  int detected = 0;                            // ground-truth fruits matched by a fitted shape
  int fruits = 0;                              // all ground-truth fruits
  std::optional<double> mean_accuracy_fitted;  // over detected fruits; absent when none
  std::optional<double> mean_accuracy_mesh;
  std::optional<double> mean_center_error_mm;
  // Over detected fruits with a Chamfer pair.
  std::optional<double> chamfer_reconstruction_to_truth_mm;
  std::optional<double> chamfer_truth_to_reconstruction_mm;
  std::optional<double> chamfer_mean_mm;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("detected", &detected);
    a->Visit("fruits", &fruits);
    a->Visit("mean_accuracy_fitted", &mean_accuracy_fitted);
    a->Visit("mean_accuracy_mesh", &mean_accuracy_mesh);
    a->Visit("mean_center_error_mm", &mean_center_error_mm);
    a->Visit("chamfer_reconstruction_to_truth_mm", &chamfer_reconstruction_to_truth_mm);
    a->Visit("chamfer_truth_to_reconstruction_mm", &chamfer_truth_to_reconstruction_mm);
    a->Visit("chamfer_mean_mm", &chamfer_mean_mm);
  }
};

}  // namespace nbv::harness
