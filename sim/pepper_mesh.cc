// A procedural bell-pepper mesh: a latitude/longitude grid around the origin whose radius follows
// a blocky profile with 3 or 4 lobes and dimples at both ends, rescaled to an exact bounding box.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/common/check.h"
#include "core/common/rng.h"
#include "core/geometry/triangle_mesh.h"
#include "sim/plant.h"

namespace nbv::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Latitude bands between the poles (kBands - 1 rings of vertices) and azimuth segments
// (divisible by 3 and 4 so that either lobe count gets whole segments per lobe). The mesh has
// 2 * kSegments * (kBands - 1) triangles: 2520.
constexpr int kBands = 22;
constexpr int kSegments = 60;

// The random parameters of one fruit's shape, in a unit-sized frame (rescaled at the end).
struct PepperShape {
  int lobes = 4;
  double lobe_phase = 0.0;  // azimuth of the first crease
  double lobe_depth = 0.1;  // relative radius lost at a crease at full weight
  double warp = 0.0;        // unequal lobe widths: azimuth warp amplitude (< 1)
  double warp_phase = 0.0;
  double depth_var1 = 0.0;  // lobe depth varies around the fruit (first and second harmonic)
  double depth_phase1 = 0.0;
  double depth_var2 = 0.0;
  double depth_phase2 = 0.0;
  double blockiness = 3.0;   // exponent of the meridional profile (2 = round, larger = boxier)
  double stem_depth = 0.18;  // relative depression at the stem end (+z)
  double stem_width_rad = 0.42;
  double blossom_depth = 0.08;  // shallower depression at the blossom end (-z)
  double blossom_width_rad = 0.42;
  double taper = 0.06;  // shoulders wider than the blossom end
};

PepperShape DrawShape(Rng& rng) {
  PepperShape s;
  s.lobes = 3 + static_cast<int>(rng.UniformIndex(2));
  s.lobe_phase = rng.Uniform(0.0, 2.0 * kPi);
  s.lobe_depth = rng.Uniform(0.07, 0.12);
  s.warp = rng.Uniform(-0.25, 0.25);
  s.warp_phase = rng.Uniform(0.0, 2.0 * kPi);
  s.depth_var1 = rng.Uniform(0.0, 0.3);
  s.depth_phase1 = rng.Uniform(0.0, 2.0 * kPi);
  s.depth_var2 = rng.Uniform(0.0, 0.2);
  s.depth_phase2 = rng.Uniform(0.0, 2.0 * kPi);
  s.blockiness = rng.Uniform(2.6, 3.4);
  s.stem_depth = rng.Uniform(0.14, 0.22);
  s.stem_width_rad = rng.Uniform(0.35, 0.5);
  s.blossom_depth = rng.Uniform(0.05, 0.1);
  s.blossom_width_rad = rng.Uniform(0.35, 0.5);
  s.taper = rng.Uniform(0.03, 0.1);
  return s;
}

// Radius of the surface in the direction (theta from +z, phi azimuth from +x).
double Radius(const PepperShape& s, double theta, double phi) {
  const double st = std::sin(theta);
  const double ct = std::cos(theta);
  const double p = s.blockiness;
  // Blocky meridional profile: a superellipse in (horizontal, vertical).
  const double base = std::pow(std::pow(std::abs(st), p) + std::pow(std::abs(ct), p), -1.0 / p);
  // Lobes: broad bulges with narrow creases. `crease` is 0 on a crease and 1 mid-lobe; the warp
  // (monotone for |warp| < 1) makes the lobes unequal in width.
  const double psi = phi - s.lobe_phase + s.warp * std::sin(phi - s.warp_phase);
  const double crease = 0.5 * (1.0 - std::cos(s.lobes * psi));
  const double lobe = 1.0 - std::pow(1.0 - crease, 3.0);
  const double depth = s.lobe_depth * (1.0 + s.depth_var1 * std::cos(phi - s.depth_phase1) +
                                       s.depth_var2 * std::cos(2.0 * phi - s.depth_phase2));
  // Strongest in the lower and middle part, fading to nothing at both poles.
  const double weight = st * (0.4 + 0.3 * (1.0 - ct));
  double r = base * (1.0 - depth * weight * (1.0 - lobe));
  // Dimples: the stem end is pulled in deeper than the blossom end.
  const double ts = theta / s.stem_width_rad;
  const double tb = (kPi - theta) / s.blossom_width_rad;
  r *= 1.0 - s.stem_depth * std::exp(-ts * ts);
  r *= 1.0 - s.blossom_depth * std::exp(-tb * tb);
  return r;
}

// Surface point for (theta, phi). The horizontal taper 1 + taper * cos(theta) keeps every
// meridian star-shaped (its polar angle stays monotone in theta), so the mesh cannot fold.
Eigen::Vector3d SurfacePoint(const PepperShape& s, double theta, double phi) {
  const double r = Radius(s, theta, phi);
  const double horizontal = r * std::sin(theta) * (1.0 + s.taper * std::cos(theta));
  return {horizontal * std::cos(phi), horizontal * std::sin(phi), r * std::cos(theta)};
}

}  // namespace

TriangleMesh MakePepperMesh(const Eigen::Vector3d& size_m, Rng& rng) {
  NBV_CHECK(size_m.minCoeff() > 0.0 && size_m.allFinite());
  const PepperShape shape = DrawShape(rng);

  TriangleMesh mesh;
  const int rings = kBands - 1;
  mesh.vertices.reserve(2 + rings * kSegments);
  mesh.faces.reserve(2 * kSegments * rings);

  // Vertex 0: stem pole; 1 .. rings * kSegments: the rings from top to bottom; last: blossom pole.
  mesh.vertices.push_back(SurfacePoint(shape, 0.0, 0.0));
  for (int i = 1; i <= rings; ++i) {
    const double theta = kPi * i / kBands;
    for (int j = 0; j < kSegments; ++j) {
      mesh.vertices.push_back(SurfacePoint(shape, theta, 2.0 * kPi * j / kSegments));
    }
  }
  mesh.vertices.push_back(SurfacePoint(shape, kPi, 0.0));
  const int top = 0;
  const int bottom = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring = [](int i, int j) { return 1 + (i - 1) * kSegments + (j % kSegments); };

  // Counter-clockwise seen from outside: azimuth grows counter-clockwise seen from +z.
  for (int j = 0; j < kSegments; ++j) {
    mesh.faces.push_back({top, ring(1, j), ring(1, j + 1)});
  }
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      const int a = ring(i, j);
      const int b = ring(i, j + 1);
      const int c = ring(i + 1, j);
      const int d = ring(i + 1, j + 1);
      mesh.faces.push_back({a, c, b});
      mesh.faces.push_back({b, c, d});
    }
  }
  for (int j = 0; j < kSegments; ++j) {
    mesh.faces.push_back({bottom, ring(rings, j + 1), ring(rings, j)});
  }

  // Rescale each axis so that the bounding box is exactly size_m, centred at the origin.
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
  MeshBounds(mesh, &lo, &hi);
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  const Eigen::Vector3d scale = size_m.cwiseQuotient(hi - lo);
  for (auto& v : mesh.vertices) v = (v - center).cwiseProduct(scale);
  return mesh;
}

}  // namespace nbv::sim
