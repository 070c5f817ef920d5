#pragma once

#include <array>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/check.h"

namespace nbv {

// Axis-aligned boxes stored axis by axis, for the squared distances from one point to all of
// them at once: loops over the boxes without branches, which the compiler vectorises.
class BoxSet {
 public:
  // The box must not be empty (min <= max on every axis).
  void Add(const Eigen::AlignedBox3d& box) {
    NBV_CHECK_MSG((box.min().array() <= box.max().array()).all(), "BoxSet: an empty box");
    const Eigen::Index n = size();
    for (int k = 0; k < 3; ++k) {
      lo_[k].conservativeResize(n + 1);
      hi_[k].conservativeResize(n + 1);
      lo_[k][n] = box.min()[k];
      hi_[k][n] = box.max()[k];
    }
  }

  Eigen::Index size() const { return lo_[0].size(); }

  // (*out)[i] = the i-th box's squaredExteriorDistance(p), bit for bit; returns the least of them
  // (infinity without boxes). Eigen adds the square of each axis's distance outside the box
  // (lo - x below it, x - hi above it) in axis order and skips the axes where the point lies
  // inside, where this adds 0 (s + 0 = s for s >= 0). In a box at most one of lo - x and x - hi
  // is positive, so the larger of the two and 0 is that distance.
  double SquaredDistances(const Eigen::Vector3d& p, Eigen::ArrayXd* out) const {
    if (size() == 0) {
      out->resize(0);
      return std::numeric_limits<double>::infinity();
    }
    for (int k = 0; k < 3; ++k) {
      const double x = p[k];
      const auto outside = (lo_[k] - x).max(x - hi_[k]).max(0.0);
      if (k == 0) {
        *out = outside * outside;
      } else {
        *out += outside * outside;
      }
    }
    return out->minCoeff();
  }

 private:
  std::array<Eigen::ArrayXd, 3> lo_, hi_;
};

}  // namespace nbv
