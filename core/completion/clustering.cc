#include "core/completion/clustering.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/common/check.h"
#include "core/geometry/radius_grid.h"

namespace nbv::completion {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3d>& points,
                                                const ClusteringConfig& config,
                                                const std::vector<Eigen::Vector3d>& normals) {
  NBV_CHECK_MSG(config.tolerance_m > 0.0 && std::isfinite(config.tolerance_m),
                "ClusteringConfig::tolerance_m must be finite and > 0");
  NBV_CHECK_MSG(config.min_points >= 1 && config.min_points <= config.max_points,
                "ClusteringConfig needs 1 <= min_points <= max_points");
  NBV_CHECK_MSG(config.max_normal_angle_rad >= 0.0 && config.max_normal_angle_rad <= kPi,
                "ClusteringConfig::max_normal_angle_rad must lie in [0, pi]");
  const bool use_normals = config.max_normal_angle_rad > 0.0;
  NBV_CHECK_MSG(!use_normals || normals.size() == points.size(),
                "EuclideanClusters with max_normal_angle_rad > 0 needs one normal per point");

  // The grid holds only finite points; `original` maps its indices back. `normal_of` holds their
  // normals (with the angle rule only; a zero normal links to nothing).
  std::vector<Eigen::Vector3d> finite;
  std::vector<int> original;
  std::vector<Eigen::Vector3d> normal_of;
  finite.reserve(points.size());
  original.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    finite.push_back(points[i]);
    original.push_back(static_cast<int>(i));
    if (use_normals) {
      const Eigen::Vector3d& n = normals[i];
      normal_of.push_back(n.allFinite() ? n : Eigen::Vector3d::Zero());
    }
  }
  std::vector<std::vector<int>> clusters;
  if (finite.empty()) return clusters;

  const RadiusGrid grid(finite, config.tolerance_m);  // links are d < tolerance, strictly

  // The small slack keeps angles at the limit inside despite rounding (pi links everything).
  const double min_dot = std::cos(config.max_normal_angle_rad) - 1e-12;
  const auto linked = [&](size_t a, size_t b) {
    if (!use_normals) return true;
    const Eigen::Vector3d& na = normal_of[a];
    const Eigen::Vector3d& nb = normal_of[b];
    return !na.isZero(0.0) && !nb.isZero(0.0) && na.dot(nb) >= min_dot;
  };
  // Union-find over the linked pairs (each pair once), with path halving; the smaller index
  // becomes the root, so roots are the components' smallest members.
  std::vector<uint32_t> parent(finite.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<uint32_t>(i);
  const auto root_of = [&parent](uint32_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  grid.ForEachPair([&](size_t a, size_t b) {
    if (!linked(a, b)) return;
    const uint32_t ra = root_of(static_cast<uint32_t>(a));
    const uint32_t rb = root_of(static_cast<uint32_t>(b));
    if (ra < rb) {
      parent[rb] = ra;
    } else if (rb < ra) {
      parent[ra] = rb;
    }
  });
  // Components in order of their smallest (root) index, members ascending.
  std::vector<uint32_t> size_of(finite.size(), 0);
  for (size_t i = 0; i < finite.size(); ++i) {
    parent[i] = root_of(static_cast<uint32_t>(i));
    ++size_of[parent[i]];
  }
  std::vector<int> cluster_of(finite.size(), -1);
  for (size_t i = 0; i < finite.size(); ++i) {
    const uint32_t root = parent[i];
    if (size_of[root] < static_cast<uint32_t>(config.min_points) ||
        size_of[root] > static_cast<uint32_t>(config.max_points)) {
      continue;
    }
    if (root == i) {
      cluster_of[i] = static_cast<int>(clusters.size());
      clusters.emplace_back();
      clusters.back().reserve(size_of[root]);
    }
    clusters[cluster_of[root]].push_back(original[i]);
  }
  return clusters;
}

}  // namespace nbv::completion
