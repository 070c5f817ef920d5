#include "core/geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <Eigen/Geometry>

#include "core/common/check.h"

namespace nbv {

double MeshVolume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d& b = mesh.vertices[f[1]];
    const Eigen::Vector3d& c = mesh.vertices[f[2]];
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

double MeshArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    area += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
  }
  return area;
}

Eigen::Vector3d MeshCentroidOfVolume(const TriangleMesh& mesh) {
  // Each face and the origin span a tetrahedron whose centroid is (a + b + c) / 4.
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double six_volume = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d& b = mesh.vertices[f[1]];
    const Eigen::Vector3d& c = mesh.vertices[f[2]];
    const double v = a.dot(b.cross(c));
    six_volume += v;
    weighted += v * (a + b + c) / 4.0;
  }
  NBV_CHECK(std::abs(six_volume) > 0.0);
  return weighted / six_volume;
}

void MeshBounds(const TriangleMesh& mesh, Eigen::Vector3d* min, Eigen::Vector3d* max) {
  NBV_CHECK(!mesh.vertices.empty());
  *min = mesh.vertices.front();
  *max = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    *min = min->cwiseMin(v);
    *max = max->cwiseMax(v);
  }
}

std::vector<Eigen::Vector3d> SampleSurfaceUniform(const TriangleMesh& mesh, int count, Rng& rng) {
  NBV_CHECK(count >= 0 && !mesh.faces.empty());
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0.0;
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    total += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
    cumulative[i] = total;
  }
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.Uniform() * total;
    const size_t face = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        mesh.faces.size() - 1);
    double r1 = rng.Uniform();
    double r2 = rng.Uniform();
    if (r1 + r2 > 1.0) {  // fold the square onto the triangle
      r1 = 1.0 - r1;
      r2 = 1.0 - r2;
    }
    const auto& f = mesh.faces[face];
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    samples.push_back(a + r1 * (mesh.vertices[f[1]] - a) + r2 * (mesh.vertices[f[2]] - a));
  }
  return samples;
}

bool IsClosedManifold(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const int a = f[k];
      const int b = f[(k + 1) % 3];
      if (a == b) return false;
      if (++directed[{a, b}] > 1) return false;
    }
  }
  for (const auto& [edge, n] : directed) {
    if (directed.find({edge.second, edge.first}) == directed.end()) return false;
  }
  return true;
}

}  // namespace nbv
