// Candidate camera views around one plant, shared by the benchmarks that need views a planner
// would choose: 0.45 m from the plant's fruit zone (0.4 m above its base), 8 azimuths, alternating
// 0.1 and 0.3 m above that zone, each looking at it.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "sim/world.h"

namespace nbv::bench {

inline std::vector<Pose> ViewRing(const Eigen::Vector3d& plant_W) {
  std::vector<Pose> views;
  const Eigen::Vector3d target = plant_W + Eigen::Vector3d(0, 0, 0.4);
  for (int k = 0; k < 8; ++k) {
    const double azimuth = 2.0 * M_PI * k / 8.0;
    const double height = (k % 2 == 0) ? 0.1 : 0.3;
    const Eigen::Vector3d eye =
        target + Eigen::Vector3d(0.45 * std::cos(azimuth), 0.45 * std::sin(azimuth), height);
    views.push_back(sim::LookAt(eye, target));
  }
  return views;
}

}  // namespace nbv::bench
