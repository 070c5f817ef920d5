#pragma once

#include <Eigen/Core>

namespace nbv {

// Pinhole camera in the optical convention: x right, y down, z forward; pixel (u, v) has its centre
// at (u + 0.5, v + 0.5).
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  // Square pixels, principal point at the image centre, the given horizontal field of view.
  static Intrinsics FromHorizontalFov(int width, int height, double hfov_rad);

  double VerticalFovRad() const;
  // Ray through the centre of pixel (u, v) with z = 1.
  Eigen::Vector3d Unproject(int u, int v) const {
    return {(u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1.0};
  }
  // Continuous pixel coordinates of a point with z > 0.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
};

}  // namespace nbv
