#include "core/planning/dissimilarity.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nbv::planning {

double Dissimilarity(const Viewpoint& a, const Viewpoint& b, const VpdConfig& config) {
  NBV_DCHECK(std::abs(a.direction_W.norm() - 1.0) < 1e-6);
  NBV_DCHECK(std::abs(b.direction_W.norm() - 1.0) < 1e-6);
  const double dist_m = (a.origin_W - b.origin_W).norm();
  // Clamped: unit vectors may have a dot product just outside [-1, 1] by rounding.
  const double cos_angle = std::clamp(a.direction_W.dot(b.direction_W), -1.0, 1.0);
  const double angle_rad = std::acos(cos_angle);
  if (angle_rad > config.theta_thresh_rad || dist_m > config.dist_thresh_m) return 1.0;
  return (1.0 - cos_angle) * dist_m / config.dist_thresh_m;
}

double MinDissimilarity(const Viewpoint& candidate, const std::vector<Viewpoint>& past,
                        const VpdConfig& config) {
  double min_vpd = 1.0;
  for (const Viewpoint& view : past) {
    min_vpd = std::min(min_vpd, Dissimilarity(candidate, view, config));
    if (min_vpd == 0.0) break;  // cannot get lower
  }
  return min_vpd;
}

}  // namespace nbv::planning
