#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/geometry/superellipsoid.h"

namespace nbv::completion {

// Missing-surface estimation of one fitted fruit (baseline estimateMissingSurfaces with N = 500 and
// tau = 0.015 m as in the NBV-SC service node).
struct MissingSurfaceConfig {
  // Fibonacci samples projected onto the fitted surface.
  int num_samples = 500;
  // A sample is missing when its nearest observed point is farther than this (strictly).
  double missing_distance_m = 0.015;
  // A shape enters planning when at least this many samples are missing.
  int min_missing = 30;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("num_samples", &num_samples, config::Range::Closed(1, 1000000));
    a->Visit("missing_distance_m", &missing_distance_m, config::Range::Positive());
    a->Visit("min_missing", &min_missing, config::Range::NonNegative());
  }
};

// What is missing of one shape. Every vector is finite.
struct MissingSurface {
  // The missing samples, in the world frame, in sample order.
  std::vector<Eigen::Vector3d> missing_points_W;
  // Mean of missing_points_W; the fitted centre when nothing is missing.
  Eigen::Vector3d missing_centroid_W = Eigen::Vector3d::Zero();
  // The centre of the fitted (completed) shape.
  Eigen::Vector3d complete_center_W = Eigen::Vector3d::Zero();
  int num_missing = 0;           // missing_points_W.size()
  int num_samples = 0;           // the samples tested (config.num_samples)
  bool enters_planning = false;  // num_missing >= config.min_missing
};

// Samples config.num_samples points on `fit` (Superellipsoid::SampleSurface, the exact Fibonacci
// projection) and keeps those whose nearest point of observed_W is farther than
// config.missing_distance_m. Non-finite observed points are ignored; with no finite observed
// point every sample is missing. Requires a finite fit with positive semi-axes and exponents (what
// FitSuperellipsoid returns) and a valid config.
MissingSurface EstimateMissingSurface(const Superellipsoid& fit,
                                      const std::vector<Eigen::Vector3d>& observed_W,
                                      const MissingSurfaceConfig& config);

}  // namespace nbv::completion
