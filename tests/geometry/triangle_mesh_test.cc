#include "core/geometry/triangle_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nbv {
namespace {

// Axis-aligned box [0, a] x [0, b] x [0, c] with outward faces.
TriangleMesh Box(double a, double b, double c) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? a : 0, i & 2 ? b : 0, i & 4 ? c : 0);
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(TriangleMeshTest, BoxVolumeAreaAndCentroidAreExact) {
  const TriangleMesh box = Box(0.1, 0.2, 0.3);
  EXPECT_NEAR(MeshVolume(box), 0.006, 1e-15);
  EXPECT_NEAR(MeshArea(box), 2 * (0.02 + 0.03 + 0.06), 1e-15);
  EXPECT_TRUE(MeshCentroidOfVolume(box).isApprox(Eigen::Vector3d(0.05, 0.1, 0.15), 1e-12));
  EXPECT_TRUE(IsClosedManifold(box));
}

TEST(TriangleMeshTest, OpenMeshIsNotClosed) {
  TriangleMesh box = Box(1, 1, 1);
  box.faces.pop_back();
  EXPECT_FALSE(IsClosedManifold(box));
}

TEST(TriangleMeshTest, UniformSamplesSpreadByArea) {
  // Faces of the 1 x 1 x 4 box: the four long sides hold 16 of its 18 square units.
  const TriangleMesh box = Box(1, 1, 4);
  Rng rng(1);
  const auto samples = SampleSurfaceUniform(box, 36000, rng);
  int on_ends = 0;
  for (const auto& p : samples) on_ends += (p.z() < 1e-12 || p.z() > 4 - 1e-12);
  EXPECT_NEAR(on_ends / 36000.0, 2.0 / 18.0, 0.01);
}

}  // namespace
}  // namespace nbv
