#include "core/completion/clustering.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "core/common/check.h"
#include "core/geometry/radius_grid.h"

namespace nbv::completion {
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3d>& points,
                                                const ClusteringConfig& config) {
  NBV_CHECK_MSG(config.tolerance_m > 0.0 && std::isfinite(config.tolerance_m),
                "ClusteringConfig::tolerance_m must be finite and > 0");
  NBV_CHECK_MSG(config.min_points >= 1 && config.min_points <= config.max_points,
                "ClusteringConfig needs 1 <= min_points <= max_points");

  // The tree holds only finite points; `original` maps its indices back.
  std::vector<Eigen::Vector3d> finite;
  std::vector<int> original;
  finite.reserve(points.size());
  original.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    finite.push_back(points[i]);
    original.push_back(static_cast<int>(i));
  }
  std::vector<std::vector<int>> clusters;
  if (finite.empty()) return clusters;

  const RadiusGrid grid(finite, config.tolerance_m);  // links are d < tolerance, strictly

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
      grid.Neighbours(frontier[head], &neighbours);
      for (const size_t index : neighbours) {
        if (visited[index]) continue;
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
