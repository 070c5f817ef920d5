#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace nbv {

// Fixed-radius neighbours among a fixed set of 3-D points: for each point, the points of the set
// closer than the radius. A grid of cubic cells with the radius as edge, points stored in cell
// order, so that a query scans nine contiguous runs of points (the 3 x 3 columns of cells around
// it, three cells each). For the many self-queries of clustering and normal estimation this is
// several times faster than KdTree::RadiusSearch with the same results (as sets). AnyWithin asks,
// for any query point, whether some point lies within a distance, stopping at the first hit.
class RadiusGrid {
 public:
  // Copies the points; the caller drops non-finite ones first (checked). radius > 0 and finite.
  RadiusGrid(const std::vector<Eigen::Vector3d>& points, double radius);

  size_t size() const { return index_of_.size(); }
  double radius() const { return radius_; }

  // Indices of the points q with ||q - points[i]||^2 < radius^2 (strict), i itself included.
  // The order is deterministic (by cell, then by index) but otherwise unspecified.
  void Neighbours(size_t i, std::vector<size_t>* indices) const;

  // Whether some point q of the set has ||q - query||^2 <= max_distance^2 (inclusive), for any
  // finite query. Requires 0 <= max_distance < radius. The answer is exact when max_distance is
  // below radius by a relative 1e-9 or more: that margin keeps every such point inside the
  // 3 x 3 x 3 cells around the query's cell despite rounding in the cell coordinates.
  bool AnyWithin(const Eigen::Vector3d& query, double max_distance) const;

  // Calls visit(i, j) once for every unordered pair of points with ||p_i - p_j||^2 < radius^2
  // (strict), i != j, as constructor indices: the pairs Neighbours would give, each seen once
  // instead of twice. The order is deterministic but otherwise unspecified.
  template <typename Visit>
  void ForEachPair(Visit&& visit) const;

 private:
  double radius_ = 0.0;
  double squared_radius_ = 0.0;
  double inverse_cell_ = 0.0;
  // The points in cell order, and each one's index in the constructor's vector.
  std::vector<Eigen::Vector3d> sorted_points_;
  std::vector<size_t> index_of_;
  // Position in the sorted order of each original point, and the cell at each position.
  std::vector<uint32_t> position_of_;
  std::vector<uint32_t> cell_at_;
  // The occupied cells' keys, ascending, and the sorted position where each cell begins (one more
  // entry: the end).
  std::vector<uint64_t> cell_keys_;
  std::vector<uint32_t> cell_begin_;
  // Per cell: nine [begin, end) runs of sorted positions, one per neighbouring column.
  std::vector<std::array<uint32_t, 18>> runs_;

  // Writes value(j) to `out` for every sorted position j >= first in the nine runs around sorted
  // position k whose point is closer than the radius to k's (k itself when first <= k).
  template <typename Value>
  void HitsFrom(size_t k, uint32_t first, std::vector<size_t>* out, Value&& value) const;
};

template <typename Value>
void RadiusGrid::HitsFrom(size_t k, uint32_t first, std::vector<size_t>* out, Value&& value) const {
  const Eigen::Vector3d& p = sorted_points_[k];
  const std::array<uint32_t, 18>& runs = runs_[cell_at_[k]];
  size_t candidates = 0;
  for (int run = 0; run < 9; ++run) candidates += runs[2 * run + 1] - runs[2 * run];
  // Branch-free: every candidate is written and the count advances only for hits (about a third
  // of the candidates on a surface, which a branch would mispredict).
  out->resize(candidates);
  size_t* written = out->data();
  size_t count = 0;
  for (int run = 0; run < 9; ++run) {
    for (uint32_t j = std::max(runs[2 * run], first); j < runs[2 * run + 1]; ++j) {
      written[count] = value(j);
      count += (sorted_points_[j] - p).squaredNorm() < squared_radius_ ? 1 : 0;
    }
  }
  out->resize(count);
}

template <typename Visit>
void RadiusGrid::ForEachPair(Visit&& visit) const {
  // In sorted order a cell's key, and so its positions, grow with the cell; a pair is visited
  // from its lower position, over the same nine runs Neighbours scans, restricted to later
  // positions.
  std::vector<size_t> hits;
  for (size_t k = 0; k < sorted_points_.size(); ++k) {
    HitsFrom(k, static_cast<uint32_t>(k + 1), &hits, [this](uint32_t j) { return index_of_[j]; });
    for (const size_t j : hits) visit(index_of_[k], j);
  }
}

}  // namespace nbv
