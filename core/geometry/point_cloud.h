#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace nbv {

// Points in one frame (the name of the variable says which), with optional per-point colour and a
// per-point fruit flag set by the fruit mask.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;  // empty or one per point
  std::vector<std::uint8_t> is_fruit;                     // empty or one per point
  std::vector<Eigen::Vector3d> normals;                   // empty or one unit vector per point

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

}  // namespace nbv
