#pragma once

#include <vector>

#include "core/config/archive.h"
#include "core/planning/viewpoint.h"

namespace nbv::planning {

// Viewpoint dissimilarity (VpD; NBV-SC and RVP+VPD use it). All three thresholds are swept, so
// all are config.
struct VpdConfig {
  double theta_thresh_rad = 0.5235987755982988;  // pi / 6
  double dist_thresh_m = 0.1;
  double min_vpd = 0.1;  // candidates below are dropped before any gain is computed

  template <typename Archive>
  void Serialize(Archive* a) {
    // At most pi/2, so that (1 - cos angle) <= 1 and VpD stays in [0, 1].
    a->Visit("theta_thresh_rad", &theta_thresh_rad, config::Range::Closed(0.0, 1.5707963267948966));
    a->Visit("dist_thresh_m", &dist_thresh_m, config::Range::Positive());
    a->Visit("min_vpd", &min_vpd, config::Range::Closed(0.0, 1.0));
  }
};

// dist = |p1 - p2| (origins), angle = acos(dir1 . dir2) (unit directions; the dot product is
// clamped to [-1, 1]): 1 when angle > theta_thresh or dist > dist_thresh, else
// (1 - cos angle) * dist / dist_thresh. Symmetric; in [0, 1] for theta_thresh <= pi/2. Note the
// jump at the thresholds: just inside them the value is at most 1 - cos(theta_thresh).
double Dissimilarity(const Viewpoint& a, const Viewpoint& b, const VpdConfig& config);
// The minimum over the past views; 1 when there are none.
double MinDissimilarity(const Viewpoint& candidate, const std::vector<Viewpoint>& past,
                        const VpdConfig& config);

}  // namespace nbv::planning
