#pragma once

// The index of ROI cell centres behind OccupancyMap::InflatedRoi. For core/mapping only.

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mapping/occupancy_map.h"

namespace nbv::mapping::internal {

// ROI cell centres grouped in buckets of 8^3 cells, each with the tight box of its centres, for
// distance-to-nearest queries within a radius.
class RoiIndex {
 public:
  void Build(std::vector<CellKey> keys,
             const std::function<Eigen::Vector3d(const CellKey&)>& center);

  // Squared distance from p_W to the nearest centre if it is < radius_m^2, else radius_m^2.
  double NearestSquaredDistance(const Eigen::Vector3d& p_W, double radius_m) const;

  size_t MemoryBytes() const {
    return buckets_.capacity() * sizeof(Bucket) + centers_W_.capacity() * sizeof(Eigen::Vector3d);
  }

 private:
  struct Bucket {
    Eigen::AlignedBox3d box_W;
    size_t begin;
    size_t end;
  };

  void Scan(const Bucket& bucket, const Eigen::Vector3d& p_W, double* best2) const;

  std::vector<Bucket> buckets_;
  std::vector<Eigen::Vector3d> centers_W_;
};

}  // namespace nbv::mapping::internal
