#include "core/completion/normals.h"

#include <cmath>
#include <cstddef>
#include <utility>

#include <Eigen/Eigenvalues>

#include "core/common/check.h"
#include "core/geometry/radius_grid.h"

namespace nbv::completion {
namespace {

// A neighbourhood whose middle eigenvalue is below this fraction of the largest is treated as a
// line: its "normal" would be any direction perpendicular to it.
constexpr double kMinPlanarity = 1e-6;

}  // namespace

std::vector<Eigen::Vector3d> EstimateNormals(const std::vector<Eigen::Vector3d>& points,
                                             double radius_m,
                                             const std::optional<Eigen::Vector3d>& viewpoint_W) {
  NBV_CHECK_MSG(radius_m > 0.0 && std::isfinite(radius_m), "normal radius must be finite and > 0");
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());

  std::vector<Eigen::Vector3d> finite;
  std::vector<size_t> original;
  finite.reserve(points.size());
  original.reserve(points.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    finite.push_back(points[i]);
    original.push_back(i);
    centroid += points[i];
  }
  if (finite.size() < 3) return normals;
  centroid /= static_cast<double>(finite.size());
  const bool toward_viewpoint = viewpoint_W.has_value() && viewpoint_W->allFinite();

  const RadiusGrid grid(finite, radius_m);
  std::vector<size_t> neighbours;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  for (size_t i = 0; i < finite.size(); ++i) {
    const Eigen::Vector3d& p = finite[i];
    grid.Neighbours(i, &neighbours);
    if (neighbours.size() < 3) continue;
    // Covariance about the neighbourhood mean, with coordinates relative to p so that clusters
    // far from the origin keep their precision.
    // Scalar sums of the six distinct products: Eigen's d * d^T here compiles to partial stores
    // and wide reloads that stall, at twice the cost of the whole loop below.
    double sx = 0.0, sy = 0.0, sz = 0.0;
    double sxx = 0.0, sxy = 0.0, sxz = 0.0, syy = 0.0, syz = 0.0, szz = 0.0;
    for (const size_t neighbour : neighbours) {
      const Eigen::Vector3d& q = finite[neighbour];
      const double dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
      sx += dx;
      sy += dy;
      sz += dz;
      sxx += dx * dx;
      sxy += dx * dy;
      sxz += dx * dz;
      syy += dy * dy;
      syz += dy * dz;
      szz += dz * dz;
    }
    const double n = static_cast<double>(neighbours.size());
    const Eigen::Vector3d mean = Eigen::Vector3d(sx, sy, sz) / n;
    Eigen::Matrix3d sum_outer;
    sum_outer << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
    const Eigen::Matrix3d covariance = sum_outer / n - mean * mean.transpose();
    // Closed form, like PCL's eigen33 behind the baseline's NormalEstimation; the iterative
    // solver cost ~10 % more here for no difference in the ring's result.
    solver.computeDirect(covariance);
    if (solver.info() != Eigen::Success) continue;
    const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
    if (!(eigenvalues(2) > 0.0) || !(eigenvalues(1) > kMinPlanarity * eigenvalues(2))) continue;
    Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
    if (!normal.allFinite()) continue;
    const Eigen::Vector3d outward =
        toward_viewpoint ? Eigen::Vector3d(*viewpoint_W - p) : Eigen::Vector3d(p - centroid);
    if (normal.dot(outward) < 0.0) normal = -normal;
    normals[original[i]] = normal;
  }
  return normals;
}

}  // namespace nbv::completion
