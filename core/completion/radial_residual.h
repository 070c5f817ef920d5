#pragma once

#include <vector>

#include <Eigen/Core>

namespace nbv::completion::internal {

// The fit's per-point residual (superellipsoid_fit.h) with its analytic gradient, for all points
// at once, exposed so that the derivatives can be tested against finite differences. Parameters
// as the fit holds them: shape = (a, b, c, e1, e2), t = centre (3), q = rotation S -> W as a unit
// quaternion (w, x, y, z). residuals[i] = ||p_S|| * (1 - F(p_S)^(-e1/2)) with
// p_S = R(q)^T (p_W[i] - t), where |u|^k is smoothed as (u^2 + 1e-12)^(k/2) and ||p_S|| as
// sqrt(||p_S||^2 + 1e-18) so that both stay differentiable. Each gradient pointer may be null;
// otherwise it receives, row-major with one row per point (Ceres' Jacobian layout), dr/d(shape)
// (n x 5), dr/dt (n x 3) and dr/dq (n x 4, in the ambient coordinates; exact along the unit
// sphere's tangent directions, which is what Ceres' QuaternionManifold uses).
void RadialResiduals(const std::vector<Eigen::Vector3d>& points_W, const double* shape,
                     const double* t, const double* q, double* residuals, double* d_shape,
                     double* d_t, double* d_q);

// The same for one point.
double RadialResidual(const Eigen::Vector3d& p_W, const double* shape, const double* t,
                      const double* q, double* d_shape, double* d_t, double* d_q);

}  // namespace nbv::completion::internal
