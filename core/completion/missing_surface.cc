#include "core/completion/missing_surface.h"

#include <cmath>
#include <cstddef>

#include "core/common/check.h"
#include "core/geometry/radius_grid.h"

namespace nbv::completion {
namespace {

bool IsValidShape(const Superellipsoid& s) {
  return s.semi_axes_m.allFinite() && (s.semi_axes_m.array() > 0.0).all() && std::isfinite(s.e1) &&
         s.e1 > 0.0 && std::isfinite(s.e2) && s.e2 > 0.0 && s.T_W_S.matrix().allFinite();
}

}  // namespace

MissingSurface EstimateMissingSurface(const Superellipsoid& fit,
                                      const std::vector<Eigen::Vector3d>& observed_W,
                                      const MissingSurfaceConfig& config) {
  NBV_CHECK_MSG(IsValidShape(fit), "the fit must be finite with positive axes and exponents");
  NBV_CHECK_MSG(config.num_samples >= 1, "MissingSurfaceConfig::num_samples must be >= 1");
  NBV_CHECK_MSG(config.missing_distance_m > 0.0 && std::isfinite(config.missing_distance_m),
                "MissingSurfaceConfig::missing_distance_m must be finite and > 0");
  NBV_CHECK_MSG(config.min_missing >= 0, "MissingSurfaceConfig::min_missing must be >= 0");

  MissingSurface result;
  result.complete_center_W = fit.center_W();
  result.num_samples = config.num_samples;
  std::vector<Eigen::Vector3d> finite;
  finite.reserve(observed_W.size());
  for (const Eigen::Vector3d& p : observed_W) {
    if (p.allFinite()) finite.push_back(p);
  }

  const std::vector<Eigen::Vector3d> samples = fit.SampleSurface(config.num_samples);
  if (finite.empty()) {
    result.missing_points_W = samples;
  } else {
    // "Nearest farther than the threshold" is "none within it": a fixed-radius existence query,
    // which a grid answers without building a kd-tree. Cells a relative 1e-9 wider than the
    // threshold keep the answer exact (RadiusGrid::AnyWithin).
    const RadiusGrid grid(finite, config.missing_distance_m * (1.0 + 1e-9));
    for (const Eigen::Vector3d& sample : samples) {
      if (!sample.allFinite()) continue;  // never kept: every output vector is finite
      if (!grid.AnyWithin(sample, config.missing_distance_m)) {
        result.missing_points_W.push_back(sample);
      }
    }
  }

  result.num_missing = static_cast<int>(result.missing_points_W.size());
  result.enters_planning = result.num_missing >= config.min_missing;
  if (result.num_missing == 0) {
    result.missing_centroid_W = result.complete_center_W;
  } else {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : result.missing_points_W) sum += p;
    result.missing_centroid_W = sum / static_cast<double>(result.num_missing);
  }
  return result;
}

}  // namespace nbv::completion
