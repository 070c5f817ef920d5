// Procedural sweet-pepper plants: a main stem that winds around the fruits, side shoots, fruit
// stalks, and drooping leaves (golden-angle phyllotaxis on the stem, pairs on the branches) that
// never touch a fruit. Everything is built in the plant frame (origin at the pot, z up) and moved
// to the world frame at the end. Sub-seeds per part keep the fruits independent of the foliage.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/yaml_archive.h"
#include "core/geometry/triangle_mesh.h"
#include "sim/plant.h"

namespace nbv::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Structure.
constexpr double kGoldenAngleRad = 137.5 * kDeg;
constexpr double kPhyllotaxisJitterRad = 15.0 * kDeg;
constexpr double kLeafSpanLow = 0.15;   // leaves from 15 % ...
constexpr double kLeafSpanHigh = 0.98;  // ... to the top of the stem
constexpr double kLeafThicknessM = 0.002;
constexpr double kPetioleRadiusM = 0.0025;
constexpr double kPetioleMinM = 0.02;
constexpr double kPetioleMaxM = 0.06;
constexpr double kLeafLowestM = 0.03;  // above the pot origin
constexpr int kLeafAttempts = 10;
constexpr int kBranchAttempts = 8;

// Clearances. Capsules are checked at sample points at most kSampleStepM apart, so their true
// clearance is at least the requested one minus half a step.
constexpr double kSampleStepM = 0.002;
constexpr double kLeafToFruitM = 0.01;  // blade to a fruit's bounding ellipsoid
constexpr double kCapsuleGapM = 0.002;  // capsule surface to a fruit's mesh
constexpr double kStemLevelM = 0.02;    // main-stem path: one node per 2 cm of height
constexpr double kStemCellM = 0.005;    // lateral grid of the path search
constexpr int kStemCellsHalf = 18;      // the grid reaches 9 cm from the axis
constexpr int kStemMaxStepCells = 2;    // lateral move per level, per axis
// A node this far from every bounding ellipsoid (beyond the stem radius) keeps the whole segment
// to the next node clear: half a segment is at most 1.22 cm, the simplification moves 2 mm.
constexpr double kStemNodeMarginM = 0.016;
constexpr double kStemSimplifyM = 0.002;

Eigen::Matrix3d RotZ(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Vector3d::UnitZ()).toRotationMatrix();
}

Vector3d Horizontal(double azimuth_rad) {
  return {std::cos(azimuth_rad), std::sin(azimuth_rad), 0.0};
}

// ------------------------------------------------------------------------------------------------
// Fruit geometry for clearance checks, in the plant frame.

struct FruitBody {
  Vector3d center = Vector3d::Zero();     // bounding-box centre
  Vector3d semi_axes = Vector3d::Zero();  // bounding ellipsoid: the box's ellipsoid, grown to
                                          // contain every vertex
  Vector3d stem_pole = Vector3d::Zero();  // the vertex at the stem end (bottom of the dimple)
  TriangleMesh mesh;
  std::vector<Vector3d> face_centers;
  std::vector<double> face_radii;
};

FruitBody MakeFruitBody(const TriangleMesh& local_mesh, const Vector3d& size_m,
                        const Vector3d& offset_m) {
  FruitBody body;
  body.center = offset_m;
  const Vector3d half = 0.5 * size_m;
  double grow = 1.0;
  for (const auto& v : local_mesh.vertices) grow = std::max(grow, v.cwiseQuotient(half).norm());
  body.semi_axes = grow * half;
  body.mesh = local_mesh;
  for (auto& v : body.mesh.vertices) v += offset_m;
  body.stem_pole = body.mesh.vertices.front();  // MakePepperMesh writes the stem pole first
  body.face_centers.reserve(body.mesh.faces.size());
  body.face_radii.reserve(body.mesh.faces.size());
  for (const auto& f : body.mesh.faces) {
    const Vector3d& a = body.mesh.vertices[f[0]];
    const Vector3d& b = body.mesh.vertices[f[1]];
    const Vector3d& c = body.mesh.vertices[f[2]];
    const Vector3d m = (a + b + c) / 3.0;
    body.face_centers.push_back(m);
    body.face_radii.push_back(std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()}));
  }
  return body;
}

// A lower bound of the distance from p to the bounding ellipsoid (0 inside): the ellipsoid is the
// unit sphere stretched by the semi-axes, which stretches no distance by less than the smallest.
double EllipsoidDistanceLowerBound(const FruitBody& f, const Vector3d& p) {
  const double k = (p - f.center).cwiseQuotient(f.semi_axes).norm();
  return k <= 1.0 ? 0.0 : (k - 1.0) * f.semi_axes.minCoeff();
}

// Squared distance from p to the triangle abc (closest point by Voronoi regions).
double PointTriangleDistanceSquared(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                    const Vector3d& c) {
  const Vector3d ab = b - a;
  const Vector3d ac = c - a;
  const Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    return (ap - (d1 / (d1 - d3)) * ab).squaredNorm();
  }
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    return (ap - (d2 / (d2 - d6)) * ac).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return (bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)).squaredNorm();
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator;
  const double w = vc * denominator;
  return (ap - v * ab - w * ac).squaredNorm();
}

// min(distance from p to the fruit's surface, cap).
double MeshDistanceCapped(const FruitBody& f, const Vector3d& p, double cap) {
  if (EllipsoidDistanceLowerBound(f, p) >= cap) return cap;
  double best_squared = cap * cap;
  for (size_t i = 0; i < f.mesh.faces.size(); ++i) {
    const double reach = std::sqrt(best_squared) + f.face_radii[i];
    if ((p - f.face_centers[i]).squaredNorm() >= reach * reach) continue;
    const auto& face = f.mesh.faces[i];
    best_squared = std::min(best_squared, PointTriangleDistanceSquared(p, f.mesh.vertices[face[0]],
                                                                       f.mesh.vertices[face[1]],
                                                                       f.mesh.vertices[face[2]]));
  }
  return std::sqrt(best_squared);
}

// The free space between the capsule (a, b, radius) and the fruit meshes, except fruit `skip`,
// capped at `want` (so a clear capsule returns `want` quickly).
double CapsuleGap(const std::vector<FruitBody>& fruits, const Vector3d& a, const Vector3d& b,
                  double radius, int skip, double want) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / kSampleStepM)));
  const Vector3d middle = 0.5 * (a + b);
  double gap = want;
  for (int i = 0; i < static_cast<int>(fruits.size()); ++i) {
    if (i == skip) continue;
    const FruitBody& f = fruits[i];
    if (EllipsoidDistanceLowerBound(f, middle) >= 0.5 * length + radius + want) continue;
    for (int k = 0; k <= steps; ++k) {
      const Vector3d p = a + (b - a) * (static_cast<double>(k) / steps);
      gap = std::min(gap, MeshDistanceCapped(f, p, radius + gap) - radius);
    }
  }
  return gap;
}

// ------------------------------------------------------------------------------------------------
// Main stem: a least-cost path through a lateral grid, level by level, that follows a gently
// bending target curve and keeps its distance from every fruit.

// The point of the polyline (z increasing) at height z, clamped to its ends.
Vector3d PointAtHeight(const std::vector<Vector3d>& nodes, double z) {
  if (z <= nodes.front().z()) return nodes.front();
  if (z >= nodes.back().z()) return nodes.back();
  const auto upper = std::upper_bound(nodes.begin(), nodes.end(), z,
                                      [](double h, const Vector3d& n) { return h < n.z(); });
  const Vector3d& b = *upper;
  const Vector3d& a = *(upper - 1);
  const double t = (z - a.z()) / (b.z() - a.z());
  return a + t * (b - a);
}

// Douglas-Peucker: the kept indices of `points` such that no point is farther than `tolerance`
// from the simplified polyline.
void Simplify(const std::vector<Vector3d>& points, int first, int last, double tolerance,
              std::vector<int>* kept) {
  double worst = 0.0;
  int worst_index = -1;
  const Vector3d& a = points[first];
  const Vector3d ab = points[last] - a;
  for (int i = first + 1; i < last; ++i) {
    const double t = std::clamp((points[i] - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d = (points[i] - (a + t * ab)).norm();
    if (d > worst) {
      worst = d;
      worst_index = i;
    }
  }
  if (worst > tolerance) {
    Simplify(points, first, worst_index, tolerance, kept);
    Simplify(points, worst_index, last, tolerance, kept);
  } else {
    kept->push_back(last);
  }
}

struct Stem {
  std::vector<Vector3d> nodes;  // simplified polyline, z increasing from the origin to the top
  double base_radius_m = 0.007;
  double top_radius_m = 0.004;
  double RadiusAt(double z, double height) const {
    const double t = std::clamp(z / height, 0.0, 1.0);
    return base_radius_m + t * (top_radius_m - base_radius_m);
  }
};

Stem MakeStem(const PlantTemplate& t, const std::vector<FruitBody>& fruits, Rng& rng) {
  Stem stem;
  stem.base_radius_m = rng.Uniform(0.006, 0.008);
  stem.top_radius_m = rng.Uniform(0.004, 0.0045);
  const double height = t.height_m;

  // The target: a slight lean plus a slow wobble, starting at the pot origin.
  const double lean_azimuth = rng.Uniform(0.0, 2.0 * kPi);
  const Vector2d lean =
      rng.Uniform(0.0, 0.02) * Vector2d(std::cos(lean_azimuth), std::sin(lean_azimuth));
  const double wobble = rng.Uniform(0.005, 0.012);
  const double wavelength = rng.Uniform(0.3, 0.6);
  const double phase_x = rng.Uniform(0.0, 2.0 * kPi);
  const double phase_y = rng.Uniform(0.0, 2.0 * kPi);
  auto target = [&](double z) -> Vector2d {
    const double w = 2.0 * kPi * z / wavelength;
    return (z / height) * lean + wobble * Vector2d(std::sin(w + phase_x) - std::sin(phase_x),
                                                   std::sin(w + phase_y) - std::sin(phase_y));
  };

  const int levels = std::max(4, static_cast<int>(std::ceil(height / kStemLevelM)));
  const double dz = height / levels;
  const int side = 2 * kStemCellsHalf + 1;
  std::vector<int> cell_at(side * side, -1);
  std::vector<Eigen::Vector2i> cell_index;
  for (int iy = -kStemCellsHalf; iy <= kStemCellsHalf; ++iy) {
    for (int ix = -kStemCellsHalf; ix <= kStemCellsHalf; ++ix) {
      if (ix * ix + iy * iy > kStemCellsHalf * kStemCellsHalf) continue;
      cell_at[(iy + kStemCellsHalf) * side + ix + kStemCellsHalf] =
          static_cast<int>(cell_index.size());
      cell_index.emplace_back(ix, iy);
    }
  }
  const int cells = static_cast<int>(cell_index.size());
  auto position = [&](int c) -> Vector2d { return kStemCellM * cell_index[c].cast<double>(); };
  const double need = stem.base_radius_m + kStemNodeMarginM;
  auto feasible = [&](const Vector2d& xy, double z) {
    const Vector3d p(xy.x(), xy.y(), z);
    for (const auto& f : fruits) {
      if (EllipsoidDistanceLowerBound(f, p) < need) return false;
    }
    return true;
  };

  // Cost: squared deviation from the target (sigma 1 cm) and squared lateral step (sigma 3 mm
  // per level); an infeasible node costs so much that it is used only if nothing else exists.
  constexpr double kInfeasible = 1e9;
  const double inf = std::numeric_limits<double>::infinity();
  const double target_weight = 1.0 / (0.01 * 0.01);
  const double step_weight = 1.0 / (0.003 * 0.003);
  const int origin_cell = cell_at[kStemCellsHalf * side + kStemCellsHalf];
  std::vector<double> previous(cells, inf);
  std::vector<double> current(cells, inf);
  std::vector<std::vector<int>> parent(levels + 1, std::vector<int>(cells, -1));
  previous[origin_cell] = 0.0;
  for (int level = 1; level <= levels; ++level) {
    const double z = level * dz;
    const Vector2d goal = target(z);
    for (int c = 0; c < cells; ++c) {
      const Vector2d xy = position(c);
      double best = inf;
      int best_parent = -1;
      const Eigen::Vector2i& ic = cell_index[c];
      for (int dy = -kStemMaxStepCells; dy <= kStemMaxStepCells; ++dy) {
        for (int dx = -kStemMaxStepCells; dx <= kStemMaxStepCells; ++dx) {
          const int ix = ic.x() + dx;
          const int iy = ic.y() + dy;
          if (std::abs(ix) > kStemCellsHalf || std::abs(iy) > kStemCellsHalf) continue;
          const int p = cell_at[(iy + kStemCellsHalf) * side + ix + kStemCellsHalf];
          if (p < 0 || previous[p] == inf) continue;
          const double cost =
              previous[p] + step_weight * kStemCellM * kStemCellM * (dx * dx + dy * dy);
          if (cost < best) {
            best = cost;
            best_parent = p;
          }
        }
      }
      if (best_parent < 0) {
        current[c] = inf;
        continue;
      }
      current[c] =
          best + target_weight * (xy - goal).squaredNorm() + (feasible(xy, z) ? 0.0 : kInfeasible);
      parent[level][c] = best_parent;
    }
    std::swap(previous, current);
  }
  int c = static_cast<int>(std::min_element(previous.begin(), previous.end()) - previous.begin());
  std::vector<Vector3d> path(levels + 1);
  for (int level = levels; level >= 0; --level) {
    const Vector2d xy = position(c);
    path[level] = Vector3d(xy.x(), xy.y(), level * dz);
    if (level > 0) c = parent[level][c];
  }

  // Smooth the grid steps away, keeping every node clear.
  for (int iteration = 0; iteration < 30; ++iteration) {
    for (int level = 1; level < levels; ++level) {
      const Vector2d smooth = 0.25 * (path[level - 1].head<2>() + path[level + 1].head<2>()) +
                              0.5 * path[level].head<2>();
      if (feasible(smooth, path[level].z())) path[level].head<2>() = smooth;
    }
  }

  std::vector<int> kept = {0};
  Simplify(path, 0, levels, kStemSimplifyM, &kept);
  for (const int i : kept) stem.nodes.push_back(path[i]);
  return stem;
}

// ------------------------------------------------------------------------------------------------
// Leaves.

struct BladeShape {
  double length_m = 0.12;
  double width_m = 0.054;
  double heading_rad = 0.0;  // azimuth the blade points to
  double pitch_rad = 0.1;    // initial elevation of the midrib
  double droop_rad = 0.9;    // how much the midrib bends down towards the tip
  double roll_rad = 0.0;     // rotation of the lamina about the midrib
  double cup = 0.1;          // the edges hang below the midrib by cup * half-width
};

// Relative half-width along the blade, u in [0, 1]: ovate, widest at u = 0.39, pointed tip.
double OvateProfile(double u) {
  constexpr double kA = 0.7;
  constexpr double kB = 1.1;
  const double peak = kA / (kA + kB);
  const double norm = std::pow(peak, kA) * std::pow(1.0 - peak, kB);
  return std::pow(u, kA) * std::pow(1.0 - u, kB) / norm;
}

// A closed blade with its base at the origin: top and bottom sheets `thickness` apart, joined by
// a rim. The sheets are an (along x across) grid whose first and last rows collapse to points.
TriangleMesh MakeBlade(const BladeShape& s, double thickness) {
  const int along = std::clamp(static_cast<int>(std::ceil(s.length_m / 0.01)), 10, 20);
  constexpr int kAcross = 6;
  const Vector3d heading = Horizontal(s.heading_rad);
  const Vector3d side0 = Vector3d::UnitZ().cross(heading);  // horizontal, to the left

  // Midrib by the midpoint rule, and the frame (tangent, lateral, normal) at each row.
  std::vector<Vector3d> rib(along + 1);
  std::vector<Vector3d> lateral(along + 1);
  std::vector<Vector3d> normal(along + 1);
  auto pitch = [&](double u) { return s.pitch_rad - s.droop_rad * std::pow(u, 1.6); };
  rib[0] = Vector3d::Zero();
  for (int i = 0; i <= along; ++i) {
    const double u = static_cast<double>(i) / along;
    if (i > 0) {
      const double mid = pitch((i - 0.5) / along);
      rib[i] = rib[i - 1] +
               (s.length_m / along) * (std::cos(mid) * heading + std::sin(mid) * Vector3d::UnitZ());
    }
    const Vector3d tangent = std::cos(pitch(u)) * heading + std::sin(pitch(u)) * Vector3d::UnitZ();
    lateral[i] = Eigen::AngleAxisd(s.roll_rad, tangent) * side0;
    normal[i] = tangent.cross(lateral[i]);
  }

  // The mid-surface grid: rows 1 .. along-1 with kAcross + 1 points, plus base and tip points.
  std::vector<Vector3d> mid;
  std::vector<Vector3d> mid_normal;
  auto row_vertex = [&](int i, int j) { return 1 + (i - 1) * (kAcross + 1) + j; };
  mid.push_back(rib[0]);
  mid_normal.push_back(normal[0]);
  for (int i = 1; i < along; ++i) {
    const double u = static_cast<double>(i) / along;
    const double half_width = 0.5 * s.width_m * OvateProfile(u);
    for (int j = 0; j <= kAcross; ++j) {
      const double v = -1.0 + 2.0 * j / kAcross;
      mid.push_back(rib[i] + v * half_width * lateral[i] - s.cup * half_width * v * v * normal[i]);
      mid_normal.push_back(normal[i]);
    }
  }
  const int base = 0;
  const int tip = static_cast<int>(mid.size());
  mid.push_back(rib[along]);
  mid_normal.push_back(normal[along]);

  // Top sheet, counter-clockwise in (along, across), which faces along tangent x lateral = normal.
  std::vector<std::array<int, 3>> sheet;
  for (int j = 0; j < kAcross; ++j) {
    sheet.push_back({base, row_vertex(1, j), row_vertex(1, j + 1)});
    sheet.push_back({tip, row_vertex(along - 1, j + 1), row_vertex(along - 1, j)});
  }
  for (int i = 1; i + 1 < along; ++i) {
    for (int j = 0; j < kAcross; ++j) {
      const int a = row_vertex(i, j);
      const int b = row_vertex(i + 1, j);
      const int c = row_vertex(i + 1, j + 1);
      const int d = row_vertex(i, j + 1);
      sheet.push_back({a, b, c});
      sheet.push_back({a, c, d});
    }
  }
  // Its boundary, walked in the sheet's own direction: base, left edge, tip, right edge.
  std::vector<std::pair<int, int>> rim;
  rim.emplace_back(base, row_vertex(1, 0));
  for (int i = 1; i + 1 < along; ++i) rim.emplace_back(row_vertex(i, 0), row_vertex(i + 1, 0));
  rim.emplace_back(row_vertex(along - 1, 0), tip);
  rim.emplace_back(tip, row_vertex(along - 1, kAcross));
  for (int i = along - 1; i > 1; --i) {
    rim.emplace_back(row_vertex(i, kAcross), row_vertex(i - 1, kAcross));
  }
  rim.emplace_back(row_vertex(1, kAcross), base);

  const int n = static_cast<int>(mid.size());
  TriangleMesh mesh;
  mesh.vertices.reserve(2 * n);
  for (int k = 0; k < n; ++k) mesh.vertices.push_back(mid[k] + 0.5 * thickness * mid_normal[k]);
  for (int k = 0; k < n; ++k) mesh.vertices.push_back(mid[k] - 0.5 * thickness * mid_normal[k]);
  for (const auto& f : sheet) {
    mesh.faces.push_back(f);
    mesh.faces.push_back({f[2] + n, f[1] + n, f[0] + n});
  }
  // Each boundary edge a -> b of the top sheet meets the bottom sheet's b' -> a' through a quad.
  for (const auto& [a, b] : rim) {
    mesh.faces.push_back({b, a, a + n});
    mesh.faces.push_back({b, a + n, b + n});
  }
  return mesh;
}

// The pepper mesh is star-shaped about its centre (a latitude/longitude grid): p is inside when
// the ray from the centre through p meets the surface beyond p.
bool InsideFruit(const FruitBody& f, const Vector3d& p) {
  const Vector3d d = p - f.center;
  const double length = d.norm();
  if (length < 1e-12) return true;
  const Vector3d dir = d / length;
  for (const auto& face : f.mesh.faces) {
    // Moller-Trumbore from the centre along dir.
    const Vector3d& a = f.mesh.vertices[face[0]];
    const Vector3d e1 = f.mesh.vertices[face[1]] - a;
    const Vector3d e2 = f.mesh.vertices[face[2]] - a;
    const Vector3d h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Vector3d s = f.center - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(q) / det;
    if (t > 0.0) return t > length;
  }
  return false;
}

// True if every vertex and face centre of the blade is at least `clearance` from each fruit's
// surface and outside it. Blade vertices lie at most ~2 cm apart, so a blade that crossed a fruit
// would have a vertex within `clearance` (1 cm) of its surface. Testing the mesh rather than the
// fruit's bounding ellipsoid lets leaves hug the fruits, which is what makes them occlude.
bool BladeClear(const std::vector<FruitBody>& fruits, const TriangleMesh& blade, double clearance) {
  Vector3d lo;
  Vector3d hi;
  MeshBounds(blade, &lo, &hi);
  const Vector3d center = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm();
  for (const auto& f : fruits) {
    if (EllipsoidDistanceLowerBound(f, center) >= radius + clearance) continue;
    auto clear = [&](const Vector3d& p) {
      if (EllipsoidDistanceLowerBound(f, p) >= clearance) return true;
      return MeshDistanceCapped(f, p, clearance) >= clearance && !InsideFruit(f, p);
    };
    for (const auto& v : blade.vertices) {
      if (!clear(v)) return false;
    }
    for (const auto& face : blade.faces) {
      const Vector3d m =
          (blade.vertices[face[0]] + blade.vertices[face[1]] + blade.vertices[face[2]]) / 3.0;
      if (!clear(m)) return false;
    }
  }
  return true;
}

// ------------------------------------------------------------------------------------------------
// Assembly.

class PlantBuilder {
 public:
  PlantBuilder(const PlantTemplate& plant_template, std::uint64_t seed)
      : t_(plant_template), seed_(seed) {}

  void Build(std::vector<FruitBody>* fruits, std::vector<Capsule>* stems,
             std::vector<TriangleMesh>* leaves) {
    MakeFruits();
    Rng stem_rng(DeriveSeed(seed_, "stem"));
    stem_ = MakeStem(t_, fruits_, stem_rng);
    AddStemCapsules();
    AddSideBranches();
    for (int i = 0; i < static_cast<int>(fruits_.size()); ++i) AddFruitStalk(i);
    AddLeaves();
    *fruits = std::move(fruits_);
    *stems = std::move(stems_);
    *leaves = std::move(leaves_);
  }

 private:
  void MakeFruits() {
    for (size_t i = 0; i < t_.fruits.size(); ++i) {
      const FruitTemplate& ft = t_.fruits[i];
      Rng rng(DeriveSeed(seed_, "fruit_shape_" + std::to_string(i)));
      fruits_.push_back(MakeFruitBody(MakePepperMesh(ft.size_m, rng), ft.size_m, ft.offset_m));
    }
  }

  Vector3d StemAt(double z) const { return PointAtHeight(stem_.nodes, z); }

  void AddStemCapsules() {
    for (size_t i = 0; i + 1 < stem_.nodes.size(); ++i) {
      const Vector3d& a = stem_.nodes[i];
      const Vector3d& b = stem_.nodes[i + 1];
      stems_.push_back({a, b, stem_.RadiusAt(0.5 * (a.z() + b.z()), t_.height_m)});
    }
  }

  // Two or three side shoots from the lower half of the stem (the pepper forks near its base),
  // each a slightly bent pair of capsules that later carries leaves, kept clear of the fruits
  // (re-drawn, then skipped).
  void AddSideBranches() {
    Rng rng(DeriveSeed(seed_, "side_branches"));
    const int count = 2 + static_cast<int>(rng.UniformIndex(2));
    const double azimuth0 = rng.Uniform(0.0, 2.0 * kPi);
    const double height = t_.height_m;
    for (int b = 0; b < count; ++b) {
      for (int attempt = 0; attempt < kBranchAttempts; ++attempt) {
        const double z = height * rng.Uniform(0.15, 0.45);
        const double azimuth = azimuth0 + 2.0 * kPi * b / count + rng.Uniform(-0.5, 0.5);
        const double tilt = rng.Uniform(25.0, 45.0) * kDeg;
        double length = height * rng.Uniform(0.3, 0.45);
        const double radius = rng.Uniform(0.004, 0.005);
        const Vector3d start = StemAt(z);
        const Vector3d d1 =
            std::sin(tilt) * Horizontal(azimuth) + std::cos(tilt) * Vector3d::UnitZ();
        const Vector3d d2 =
            std::sin(0.6 * tilt) * Horizontal(azimuth) + std::cos(0.6 * tilt) * Vector3d::UnitZ();
        // Keep the tip below the top and inside most of the canopy.
        const Vector3d reach = 0.5 * (d1 + d2);
        const double rise_room = height - 0.03 - start.z();
        if (rise_room <= 0.0) continue;
        length = std::min(length, rise_room / reach.z());
        length = std::min(length, 0.85 * t_.canopy_radius_m / reach.head<2>().norm());
        const Vector3d elbow = start + 0.5 * length * d1;
        const Vector3d end = elbow + 0.5 * length * d2;
        if (CapsuleGap(fruits_, start, elbow, radius, -1, kCapsuleGapM) < kCapsuleGapM ||
            CapsuleGap(fruits_, elbow, end, radius, -1, kCapsuleGapM) < kCapsuleGapM) {
          continue;
        }
        stems_.push_back({start, elbow, radius});
        stems_.push_back({elbow, end, radius});
        shoots_.push_back({start, elbow, radius});
        shoots_.push_back({elbow, end, radius});
        break;
      }
    }
  }

  // A peduncle from the fruit's stem end up and out, then a branch rising to the main stem. The
  // candidates are tried from the most natural (thick, steep, towards the stem) to the least; the
  // first that keeps clear of every fruit wins, else the one with the most room. A fruit hanging
  // just below another has only a narrow slot above it: there the peduncle gets thinner, and as a
  // last resort longer and pointing down, so that it leaves through the fruit's own side.
  void AddFruitStalk(int index) {
    const FruitBody& fruit = fruits_[index];
    Rng rng(DeriveSeed(seed_, "fruit_stalk_" + std::to_string(index)));
    const double peduncle_length = rng.Uniform(0.01, 0.03);
    const double natural_elevation = rng.Uniform(60.0, 80.0) * kDeg;
    const double natural_rise = rng.Uniform(0.02, 0.06);
    const double top_limit = t_.height_m - 0.02;

    const Vector3d start = fruit.stem_pole;
    Vector3d inward = StemAt(start.z()) - start;
    inward.z() = 0.0;
    const double inward_azimuth =
        inward.norm() > 1e-6 ? std::atan2(inward.y(), inward.x()) : rng.Uniform(0.0, 2.0 * kPi);

    struct Plan {
      double radius_m;
      double length_m;
      std::vector<double> elevations_rad;
    };
    const std::vector<double> up = {natural_elevation, 45.0 * kDeg, 88.0 * kDeg,
                                    30.0 * kDeg,       15.0 * kDeg, 3.0 * kDeg};
    const std::vector<double> down = {-15.0 * kDeg, -35.0 * kDeg, -60.0 * kDeg};
    const std::vector<Plan> plans = {{0.004, peduncle_length, up},  {0.003, peduncle_length, up},
                                     {0.0025, peduncle_length, up}, {0.002, peduncle_length, up},
                                     {0.003, 0.05, down},           {0.003, 0.065, down}};
    const double turns[] = {0.0, 0.7, -0.7, 1.4, -1.4, kPi};
    const double rises[] = {natural_rise, natural_rise + 0.04, 0.0, natural_rise + 0.08};
    double best_gap = -std::numeric_limits<double>::infinity();
    Capsule best_peduncle;
    Capsule best_branch;
    for (const Plan& plan : plans) {
      const double radius = plan.radius_m;
      for (const double elevation : plan.elevations_rad) {
        for (const double turn : turns) {
          const Vector3d direction = std::cos(elevation) * Horizontal(inward_azimuth + turn) +
                                     std::sin(elevation) * Vector3d::UnitZ();
          const Vector3d knot = start + plan.length_m * direction;
          if (knot.z() > top_limit) continue;
          const double own = MeshDistanceCapped(fruit, knot, radius + kCapsuleGapM) - radius;
          const double peduncle_gap =
              std::min(own, CapsuleGap(fruits_, start, knot, radius, index, kCapsuleGapM));
          if (peduncle_gap <= best_gap) continue;
          for (const double rise : rises) {
            const Vector3d joint = StemAt(std::min(knot.z() + rise, top_limit));
            const double gap =
                std::min(peduncle_gap, CapsuleGap(fruits_, knot, joint, radius, -1, kCapsuleGapM));
            if (gap > best_gap) {
              best_gap = gap;
              best_peduncle = {start, knot, radius};
              best_branch = {knot, joint, radius};
            }
            if (best_gap >= kCapsuleGapM) break;
          }
          if (best_gap >= kCapsuleGapM) break;
        }
        if (best_gap >= kCapsuleGapM) break;
      }
      if (best_gap >= kCapsuleGapM) break;
    }
    stems_.push_back(best_peduncle);
    stems_.push_back(best_branch);
    // The branch runs from the fruit to the stem; its leaves grow from the stem end outwards.
    shoots_.push_back({best_branch.to_W, best_branch.from_W, best_branch.radius_m});
  }

  // Leaves: two on each fruit branch and each side-shoot segment, one to either side (a pepper
  // node carries leaves with its fruit or shoot, and these, reaching out beside and over the
  // fruits, are what hides them), the rest in golden-angle phyllotaxis up the main stem. Shoot
  // leaves take at most half of the count; one that finds no room hands its place back to the
  // main stem.
  void AddLeaves() {
    const int n = t_.leaf_count;
    const int shoot_slots = std::min(2 * static_cast<int>(shoots_.size()), n / 2);
    int placed = 0;
    for (int k = 0; k < shoot_slots; ++k) {
      const Capsule& shoot = shoots_[k / 2];
      Rng rng(DeriveSeed(seed_, "shoot_leaf_" + std::to_string(k)));
      Vector3d out = shoot.to_W - shoot.from_W;
      out.z() = 0.0;
      const double shoot_azimuth = out.norm() > 1e-6 ? std::atan2(out.y(), out.x()) : 0.0;
      const double side = k % 2 ? 1.0 : -1.0;
      for (int attempt = 0; attempt < kLeafAttempts; ++attempt) {
        const Vector3d attach = shoot.from_W + rng.Uniform(0.3, 0.95) * (shoot.to_W - shoot.from_W);
        const double azimuth = shoot_azimuth + side * rng.Uniform(15.0, 75.0) * kDeg;
        if (TryLeaf(attach, /*on_main_stem=*/false, azimuth, rng)) {
          ++placed;
          break;
        }
      }
    }

    Rng rng(DeriveSeed(seed_, "leaves"));
    const double azimuth0 = rng.Uniform(0.0, 2.0 * kPi);
    const int m = n - placed;
    const double height = t_.height_m;
    const double low = kLeafSpanLow * height;
    const double spacing = (kLeafSpanHigh - kLeafSpanLow) * height / std::max(m, 1);
    for (int k = 0; k < m; ++k) {
      Rng leaf_rng(DeriveSeed(seed_, "leaf_" + std::to_string(k)));
      const double z_nominal = low + (k + 0.5) * spacing;
      const double azimuth_nominal = azimuth0 + k * kGoldenAngleRad;
      for (int attempt = 0; attempt < kLeafAttempts; ++attempt) {
        // Later attempts wander further in height to find room between the fruits.
        const double wander = 0.3 + 0.4 * attempt;
        const double z = z_nominal + leaf_rng.Uniform(-wander, wander) * spacing;
        const double azimuth =
            azimuth_nominal + leaf_rng.Uniform(-kPhyllotaxisJitterRad, kPhyllotaxisJitterRad);
        if (TryLeaf(StemAt(z), /*on_main_stem=*/true, azimuth, leaf_rng)) break;
      }
    }
  }

  // Draws one leaf attached at `attach`, pointing to `azimuth`: a petiole 30-60 degrees from the
  // vertical, long enough (within 2-6 cm) for the blade to reach about the canopy radius, then a
  // drooping ovate blade. A main-stem leaf slides along the stem to stay between 3 cm above the
  // pot and the top of the stem; a shoot leaf must fit where it is. Adds it and returns true unless
  // it would come near a fruit.
  bool TryLeaf(const Vector3d& attach_nominal, bool on_main_stem, double azimuth, Rng& rng) {
    const double height = t_.height_m;
    BladeShape shape;
    shape.length_m = rng.Uniform(t_.leaf_length_min_m, t_.leaf_length_max_m);
    shape.width_m = 0.45 * shape.length_m * rng.Uniform(0.9, 1.1);
    shape.heading_rad = azimuth;
    shape.pitch_rad = rng.Uniform(-5.0, 20.0) * kDeg;
    shape.droop_rad = rng.Uniform(40.0, 90.0) * kDeg;
    shape.roll_rad = rng.Uniform(-15.0, 15.0) * kDeg;
    shape.cup = rng.Uniform(0.05, 0.2);
    const double tilt = rng.Uniform(30.0, 60.0) * kDeg;
    const double reach_target = t_.canopy_radius_m * rng.Uniform(0.8, 1.0);
    TriangleMesh blade = MakeBlade(shape, kLeafThicknessM);

    const Vector3d out = Horizontal(azimuth);
    double blade_reach = 0.0;
    double blade_low = 0.0;
    double blade_high = 0.0;
    for (const auto& v : blade.vertices) {
      blade_reach = std::max(blade_reach, v.dot(out));
      blade_low = std::min(blade_low, v.z());
      blade_high = std::max(blade_high, v.z());
    }
    const double attach_offset = attach_nominal.dot(out);
    const double petiole_length = std::clamp(
        (reach_target - attach_offset - blade_reach) / std::sin(tilt), kPetioleMinM, kPetioleMaxM);
    const Vector3d petiole =
        petiole_length * (std::sin(tilt) * out + std::cos(tilt) * Vector3d::UnitZ());
    const double top = std::max(petiole.z(), petiole.z() + blade_high);
    const double bottom = petiole.z() + blade_low;
    Vector3d attach = attach_nominal;
    if (on_main_stem) {
      const double z = std::min(std::max(attach_nominal.z(), kLeafLowestM - bottom), height - top);
      attach = StemAt(z);
    } else if (attach.z() + top > height || attach.z() + bottom < kLeafLowestM) {
      return false;
    }
    const Vector3d base = attach + petiole;
    for (auto& v : blade.vertices) v += base;

    if (CapsuleGap(fruits_, attach, base, kPetioleRadiusM, -1, kCapsuleGapM) < kCapsuleGapM) {
      return false;
    }
    if (!BladeClear(fruits_, blade, kLeafToFruitM)) return false;
    stems_.push_back({attach, base, kPetioleRadiusM});
    leaves_.push_back(std::move(blade));
    return true;
  }

  const PlantTemplate& t_;
  const std::uint64_t seed_;
  std::vector<FruitBody> fruits_;
  Stem stem_;
  std::vector<Capsule> stems_;
  std::vector<Capsule> shoots_;  // fruit branches and side-shoot segments, which carry leaves
  std::vector<TriangleMesh> leaves_;
};

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

Plant GeneratePlant(const PlantTemplate& plant_template, const std::string& name,
                    const Eigen::Vector3d& origin_W, double yaw_rad, std::uint64_t seed,
                    int first_fruit_id, int surface_samples) {
  NBV_CHECK(plant_template.height_m > 0.0 && plant_template.leaf_count >= 0);
  NBV_CHECK(plant_template.leaf_length_min_m > 0.0 &&
            plant_template.leaf_length_min_m <= plant_template.leaf_length_max_m);
  NBV_CHECK(surface_samples >= 0 && origin_W.allFinite() && std::isfinite(yaw_rad));

  std::vector<FruitBody> bodies;
  std::vector<Capsule> stems_P;  // Capsule's _W fields hold plant-frame points here
  std::vector<TriangleMesh> leaves_P;
  PlantBuilder(plant_template, seed).Build(&bodies, &stems_P, &leaves_P);

  // Plant frame P -> world W.
  const Eigen::Matrix3d R_W_P = RotZ(yaw_rad);
  auto to_world = [&](const Vector3d& p_P) -> Vector3d { return origin_W + R_W_P * p_P; };

  Plant plant;
  plant.name = name;
  plant.stems.reserve(stems_P.size());
  for (const auto& c : stems_P) {
    plant.stems.push_back({to_world(c.from_W), to_world(c.to_W), c.radius_m});
  }
  plant.leaves.reserve(leaves_P.size());
  for (auto& leaf : leaves_P) {
    for (auto& v : leaf.vertices) v = to_world(v);
    plant.leaves.push_back(std::move(leaf));
  }
  for (size_t i = 0; i < bodies.size(); ++i) {
    Fruit fruit;
    fruit.id = first_fruit_id + static_cast<int>(i);
    fruit.index_in_plant = static_cast<int>(i);
    fruit.mesh_W = std::move(bodies[i].mesh);
    for (auto& v : fruit.mesh_W.vertices) v = to_world(v);
    Vector3d lo;
    Vector3d hi;
    MeshBounds(fruit.mesh_W, &lo, &hi);
    fruit.center_W = 0.5 * (lo + hi);
    fruit.size_m = hi - lo;
    fruit.volume_m3 = MeshVolume(fruit.mesh_W);
    Rng rng(DeriveSeed(seed, "fruit_samples_" + std::to_string(i)));
    fruit.surface_samples_W = SampleSurfaceUniform(fruit.mesh_W, surface_samples, rng);
    plant.fruits.push_back(std::move(fruit));
  }
  return plant;
}

PlantTemplate LoadPlantTemplate(const std::string& path) {
  PlantTemplate t = config::LoadYamlFile<PlantTemplate>(path);
  // Checks across fields that the field list cannot state: each fruit hangs inside the canopy,
  // above the pot and below the top of the stem.
  for (size_t i = 0; i < t.fruits.size(); ++i) {
    const FruitTemplate& f = t.fruits[i];
    const std::string key = "fruits[" + std::to_string(i) + "].offset_m";
    const double horizontal = f.offset_m.head<2>().norm();
    if (horizontal > t.canopy_radius_m) {
      throw InputError(Where(path) + key + ": the fruit is " + Format(horizontal) +
                       " m from the stem, outside canopy_radius_m = " + Format(t.canopy_radius_m));
    }
    const double bottom = f.offset_m.z() - 0.5 * f.size_m.z();
    const double top = f.offset_m.z() + 0.5 * f.size_m.z();
    if (bottom <= 0.0) {
      throw InputError(Where(path) + key + ": the fruit reaches down to z = " + Format(bottom) +
                       " m, below the plant origin");
    }
    if (top > t.height_m - 0.03) {
      throw InputError(Where(path) + key + ": the fruit's top at z = " + Format(top) +
                       " m leaves less than 3 cm to height_m = " + Format(t.height_m));
    }
  }
  return t;
}

}  // namespace nbv::sim
