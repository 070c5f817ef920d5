#pragma once

#include <Eigen/Core>

namespace nbv::completion::internal {

// The rotation part of the residual, which depends on q only: computed once per evaluation of
// all points instead of once per point.
struct RadialRotation {
  explicit RadialRotation(const double* q);
  double q[4];            // (w, x, y, z), not necessarily unit
  double squared_norm;    // |q|^2
  Eigen::Matrix3d R;      // rotation of q / |q|, S -> W
  Eigen::Matrix3d dR[4];  // d R_unnormalised / d q_k, halved
};

// The fit's per-point residual (superellipsoid_fit.h) with its analytic gradient, exposed so that
// the derivatives can be tested against finite differences. Parameters as the fit holds them:
// shape = (a, b, c, e1, e2), t = centre (3), q = rotation S -> W as a unit quaternion (w, x, y,
// z). Returns r = ||p_S|| * (1 - F(p_S)^(-e1/2)) with p_S = R(q)^T (p_W - t), where |u|^k is
// smoothed as (u^2 + 1e-12)^(k/2) and ||p_S|| as sqrt(||p_S||^2 + 1e-18) so that both stay
// differentiable. When the gradient pointers are not null they receive dr/d(shape) (5), dr/dt (3)
// and dr/dq (4, in the ambient coordinates; exact along the unit sphere's tangent directions,
// which is what Ceres' QuaternionManifold uses).
double RadialResidual(const Eigen::Vector3d& p_W, const double* shape, const double* t,
                      const RadialRotation& rotation, double* d_shape, double* d_t, double* d_q);

// The same with the rotation computed from q for this one point.
double RadialResidual(const Eigen::Vector3d& p_W, const double* shape, const double* t,
                      const double* q, double* d_shape, double* d_t, double* d_q);

}  // namespace nbv::completion::internal
