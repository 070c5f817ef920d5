#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"

namespace nbv {

// A superellipsoid (Jaklic, Leonardis, Solina, "Segmentation and Recovery of Superquadrics",
// 2000), the fruit shape model of the paper and the baseline.
// In its local frame S the inside-outside function is
//   F(x, y, z) = (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1),
// F < 1 inside, F = 1 on the surface, F > 1 outside. e1 is the north-south (z) exponent, e2 the
// east-west (xy) one; e1 = e2 = 1 is an ellipsoid, smaller exponents are boxier.
// T_W_S places the local frame in the world: p_W = T_W_S * p_S, its translation is the centre.
// The functions below expect positive semi-axes and exponents (not checked).
struct Superellipsoid {
  Eigen::Vector3d semi_axes_m = Eigen::Vector3d::Constant(0.05);  // (a, b, c)
  double e1 = 1.0;
  double e2 = 1.0;
  Pose T_W_S = Pose::Identity();

  Eigen::Vector3d center_W() const { return T_W_S.translation(); }

  // F at a world point. F is 0 at the centre and grows without bound; it is homogeneous:
  // F(s * p_S) = s^(2/e1) * F(p_S).
  double InsideOutside(const Eigen::Vector3d& p_W) const;
  // F at a point given in the local frame S.
  double InsideOutsideLocal(const Eigen::Vector3d& p_S) const;

  // The radial Euclidean distance of the fitting cost, ||p_S|| * |1 - F(p_S)^(-e1/2)|: the distance
  // from p to the surface along the ray from the centre through p (exact, by homogeneity).
  // At the centre itself the ray is undefined (0 * inf); there it returns the smallest semi-axis,
  // which is the distance to the surface along that axis.
  double RadialDistance(const Eigen::Vector3d& p_W) const;

  // The outward unit normal at a world point: the normalised gradient of F (analytic, rotated to
  // the world frame). Points on a symmetry axis get the axis direction; the centre, where the
  // gradient vanishes, gets the zero vector.
  Eigen::Vector3d OutwardNormal(const Eigen::Vector3d& p_W) const;

  // Closed-form volume V = 2abc * e1 * e2 * B(e1/2 + 1, e1) * B(e2/2, e2/2), B the beta function.
  double Volume() const;

  // n near-uniform surface points in the world frame: a Fibonacci sphere (golden angle, rings
  // around the local z axis, y_i = 1 - 2i/(n-1) as in the baseline; n = 1 gives one point on the
  // equator) projected exactly onto the unit superellipsoid (a = b = c = 1) along rays from the
  // centre, p* = p * F(p)^(-e1/2), then scaled by (a, b, c) and moved by T_W_S. Every point has
  // |F - 1| within rounding (< 1e-9). Empty for n <= 0.
  std::vector<Eigen::Vector3d> SampleSurface(int n) const;
};

}  // namespace nbv
