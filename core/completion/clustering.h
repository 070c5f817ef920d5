#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"

namespace nbv::completion {

// Euclidean clustering of the TSDF surface cloud (SPEC section 4.1; the baseline uses PCL's
// EuclideanClusterExtraction with the same three numbers, min 100 there).
struct ClusteringConfig {
  // Two points belong to one cluster when a chain of points links them with every step shorter
  // than this (strictly).
  double tolerance_m = 0.01;
  // Clusters with fewer or more points are dropped (not split).
  int min_points = 50;
  int max_points = 10000;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("tolerance_m", &tolerance_m, config::Range::Positive());
    a->Visit("min_points", &min_points, config::Range::AtLeast(1));
    a->Visit("max_points", &max_points, config::Range::AtLeast(1));
    a->Require(min_points <= max_points, "max_points", "must be >= min_points");
  }
};

// The connected components of the graph linking points closer than config.tolerance_m (RadiusGrid
// neighbourhoods, breadth-first), as indices into `points`. Points with a non-finite coordinate
// belong to no cluster. Components with fewer than min_points or more than max_points points are
// dropped. Each cluster's indices are sorted ascending and the clusters are ordered by their
// smallest index, so the result depends only on the input, not on the search's visiting order.
// Requires a valid config (tolerance_m > 0 and finite, 1 <= min_points <= max_points).
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3d>& points,
                                                const ClusteringConfig& config);

}  // namespace nbv::completion
