#pragma once

#include <Eigen/Geometry>

namespace nbv {

// A rigid transform. Names carry frames: T_W_C is the camera C expressed in the world W, so that
// p_W = T_W_C * p_C.
using Pose = Eigen::Isometry3d;

inline Pose MakePose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  Pose T = Pose::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = translation;
  return T;
}

}  // namespace nbv
