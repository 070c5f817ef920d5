#include "core/planning/viewpoint.h"

#include <cmath>

#include "core/common/check.h"

namespace nbv::planning {

namespace {

// Below this 1 + cos(angle) the directions count as exactly opposite: the minimal rotation's axis
// is then undefined (and ill-conditioned just before), so the documented pi about x is used.
constexpr double kOppositeTolerance = 1e-9;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace

Pose OrientedPose(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                  const Eigen::Matrix3d& R_W_current) {
  NBV_CHECK_MSG(origin_W.allFinite(), "OrientedPose: origin is not finite");
  NBV_CHECK_MSG(R_W_current.allFinite(), "OrientedPose: current orientation is not finite");
  const double norm = direction_W.norm();
  NBV_CHECK_MSG(std::isfinite(norm) && norm > 1e-12,
                "OrientedPose: the view direction must be finite and non-zero");
  const Eigen::Vector3d d = direction_W / norm;
  const Eigen::Vector3d z_current = R_W_current.col(2);
  const double c = z_current.dot(d);

  Eigen::Matrix3d R_W_new;
  if (1.0 + c > kOppositeTolerance) {
    // Rodrigues with the unnormalised axis v = z x d (|v| = sin, v.v / (1 + c) = 1 - c):
    // R = I + [v]x + [v]x^2 / (1 + c), the rotation about v by the angle between z and d.
    const Eigen::Matrix3d V = Skew(z_current.cross(d));
    const Eigen::Matrix3d R_min = Eigen::Matrix3d::Identity() + V + V * V / (1.0 + c);
    R_W_new = R_min * R_W_current;
  } else {
    // Exactly opposite: pi about the current optical x keeps x and flips y and z.
    R_W_new = R_W_current;
    R_W_new.col(1) = -R_W_current.col(1);
    R_W_new.col(2) = -R_W_current.col(2);
  }

  // Make z the requested direction to rounding and the frame orthonormal and right-handed
  // (R_W_current may carry rounding; the Rodrigues step loses digits near the opposite case).
  Eigen::Vector3d x = R_W_new.col(0) - R_W_new.col(0).dot(d) * d;
  if (x.norm() < 1e-6) {
    // Only for a current orientation far from a rotation: any x perpendicular to d.
    x = d.unitOrthogonal();
  }
  x.normalize();
  Pose T_W_C = Pose::Identity();
  T_W_C.linear().col(0) = x;
  T_W_C.linear().col(1) = d.cross(x);
  T_W_C.linear().col(2) = d;
  T_W_C.translation() = origin_W;
  return T_W_C;
}

Viewpoint ExecutedView(const Pose& T_W_C) {
  Viewpoint v;
  v.origin_W = T_W_C.translation();
  v.direction_W = T_W_C.linear().col(2);
  v.target_W = v.origin_W + v.direction_W;
  v.T_W_C = T_W_C;
  return v;
}

}  // namespace nbv::planning
