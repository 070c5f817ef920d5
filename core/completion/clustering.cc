#include "core/completion/clustering.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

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
  std::vector<char> visited(finite.size(), 0);
  std::vector<size_t> frontier;
  std::vector<size_t> neighbours;
  // Seeds are taken in ascending index order, so clusters come out ordered by smallest index.
  for (size_t seed = 0; seed < finite.size(); ++seed) {
    if (visited[seed]) continue;
    visited[seed] = 1;
    frontier.assign(1, seed);
    // `frontier` doubles as the member list: entries before `head` are expanded.
    for (size_t head = 0; head < frontier.size(); ++head) {
      const size_t at = frontier[head];
      grid.Neighbours(at, &neighbours);
      for (const size_t index : neighbours) {
        if (visited[index] || !linked(at, index)) continue;
        visited[index] = 1;
        frontier.push_back(index);
      }
    }
    const size_t size = frontier.size();
    if (size < static_cast<size_t>(config.min_points) ||
        size > static_cast<size_t>(config.max_points)) {
      continue;
    }
    std::vector<int> cluster;
    cluster.reserve(size);
    for (const size_t member : frontier) cluster.push_back(original[member]);
    std::sort(cluster.begin(), cluster.end());
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace nbv::completion
