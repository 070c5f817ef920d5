#include "core/geometry/superellipsoid.h"

#include <algorithm>
#include <cmath>

namespace nbv {
namespace {

// F of the superellipsoid with semi-axes (1, 1, 1) at the already scaled point (x/a, y/b, z/c).
double UnitInsideOutside(const Eigen::Vector3d& q, double e1, double e2) {
  const double xy = std::pow(std::abs(q.x()), 2.0 / e2) + std::pow(std::abs(q.y()), 2.0 / e2);
  return std::pow(xy, e2 / e1) + std::pow(std::abs(q.z()), 2.0 / e1);
}

}  // namespace

double Superellipsoid::InsideOutside(const Eigen::Vector3d& p_W) const {
  return InsideOutsideLocal(T_W_S.inverse() * p_W);
}

double Superellipsoid::InsideOutsideLocal(const Eigen::Vector3d& p_S) const {
  return UnitInsideOutside(p_S.cwiseQuotient(semi_axes_m), e1, e2);
}

double Superellipsoid::RadialDistance(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_S = T_W_S.inverse() * p_W;
  const double f = InsideOutsideLocal(p_S);
  // F underflows to 0 only at (or within ~1e-150 m of) the centre.
  if (!(f > 0.0)) return semi_axes_m.minCoeff();
  return p_S.norm() * std::abs(1.0 - std::pow(f, -0.5 * e1));
}

Eigen::Vector3d Superellipsoid::OutwardNormal(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d u = (T_W_S.inverse() * p_W).cwiseQuotient(semi_axes_m);  // unit shape
  // F = (X + Y)^(e2/e1) + Z with X = |u_x|^(2/e2), Y = |u_y|^(2/e2), Z = |u_z|^(2/e1), so
  // dF/du_x = (2/e1) (X + Y)^(e2/e1 - 1) |u_x|^(2/e2 - 1) sign(u_x), likewise for y, and
  // dF/du_z = (2/e1) |u_z|^(2/e1 - 1) sign(u_z); the common factor 2/e1 drops out.
  const auto signed_power = [](double v, double exponent) {
    return std::copysign(std::pow(std::abs(v), exponent), v);
  };
  const double xy = std::pow(std::abs(u.x()), 2.0 / e2) + std::pow(std::abs(u.y()), 2.0 / e2);
  const double xy_factor = xy > 0.0 ? std::pow(xy, e2 / e1 - 1.0) : 0.0;
  const Eigen::Vector3d gradient_unit(xy_factor * signed_power(u.x(), 2.0 / e2 - 1.0),
                                      xy_factor * signed_power(u.y(), 2.0 / e2 - 1.0),
                                      signed_power(u.z(), 2.0 / e1 - 1.0));
  // Back through the scaling (d/dp_S = d/du / semi_axes) and the rotation.
  const Eigen::Vector3d gradient_W = T_W_S.linear() * gradient_unit.cwiseQuotient(semi_axes_m);
  const double norm = gradient_W.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return Eigen::Vector3d::Zero();
  return gradient_W / norm;
}

double Superellipsoid::Volume() const {
  return 2.0 * semi_axes_m.prod() * e1 * e2 * std::beta(0.5 * e1 + 1.0, e1) *
         std::beta(0.5 * e2, 0.5 * e2);
}

std::vector<Eigen::Vector3d> Superellipsoid::SampleSurface(int n) const {
  std::vector<Eigen::Vector3d> points_W;
  if (n <= 0) return points_W;
  points_W.reserve(n);
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = n == 1 ? 0.0 : 1.0 - 2.0 * i / (n - 1.0);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double theta = golden_angle * i;
    const Eigen::Vector3d u(r * std::cos(theta), r * std::sin(theta), z);
    // |u| = 1, so F(u) > 0: (x, y) and z cannot vanish together.
    const Eigen::Vector3d on_unit = u * std::pow(UnitInsideOutside(u, e1, e2), -0.5 * e1);
    points_W.push_back(T_W_S * on_unit.cwiseProduct(semi_axes_m));
  }
  return points_W;
}

}  // namespace nbv
