#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/common/rng.h"

namespace nbv {

// An indexed triangle mesh; a closed mesh has its faces wound counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
};

// Enclosed volume by the divergence theorem (sum of signed tetrahedra). Exact for a closed,
// consistently wound mesh; positive when the faces point outwards.
double MeshVolume(const TriangleMesh& mesh);
double MeshArea(const TriangleMesh& mesh);
Eigen::Vector3d MeshCentroidOfVolume(const TriangleMesh& mesh);
void MeshBounds(const TriangleMesh& mesh, Eigen::Vector3d* min, Eigen::Vector3d* max);

// `count` points uniformly distributed over the surface area (triangle chosen by area, then a
// uniform barycentric point).
std::vector<Eigen::Vector3d> SampleSurfaceUniform(const TriangleMesh& mesh, int count, Rng& rng);

// True if every edge is shared by exactly two faces with opposite orientation.
bool IsClosedManifold(const TriangleMesh& mesh);

}  // namespace nbv
