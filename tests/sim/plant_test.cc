#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/geometry/triangle_mesh.h"
#include "sim/plant.h"
#include "tests/harness/test_files.h"

namespace nbv::sim {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

std::string TemplatePath(const std::string& name) {
  return std::string(NBV_SOURCE_DIR) + "/models/plants/" + name + ".yaml";
}

// Distance along the ray o + t d (t > 0) to the nearest triangle (Moller-Trumbore), or +inf.
double RayHit(const TriangleMesh& mesh, const Vector3d& o, const Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : mesh.faces) {
    const Vector3d& a = mesh.vertices[f[0]];
    const Vector3d e1 = mesh.vertices[f[1]] - a;
    const Vector3d e2 = mesh.vertices[f[2]] - a;
    const Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-20) continue;
    const Vector3d s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(q) / det;
    if (t > 0.0) best = std::min(best, t);
  }
  return best;
}

// Point-in-mesh by the parity of the crossings of a ray towards +z. The triangles are binned by
// their footprint in xy so that a query looks at a handful of them.
class ParityInside {
 public:
  ParityInside(const TriangleMesh& mesh, int bins) : mesh_(mesh), bins_(bins) {
    Vector3d hi;
    MeshBounds(mesh, &lo_, &hi);
    cell_ = (hi - lo_).head<2>() / bins;
    cells_.resize(bins * bins);
    for (int i = 0; i < static_cast<int>(mesh.faces.size()); ++i) {
      Eigen::Vector2d flo = mesh.vertices[mesh.faces[i][0]].head<2>();
      Eigen::Vector2d fhi = flo;
      for (int k = 1; k < 3; ++k) {
        flo = flo.cwiseMin(mesh.vertices[mesh.faces[i][k]].head<2>());
        fhi = fhi.cwiseMax(mesh.vertices[mesh.faces[i][k]].head<2>());
      }
      const int x0 = Bin(flo.x(), 0);
      const int x1 = Bin(fhi.x(), 0);
      const int y0 = Bin(flo.y(), 1);
      const int y1 = Bin(fhi.y(), 1);
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) cells_[y * bins_ + x].push_back(i);
      }
    }
  }

  bool Inside(const Vector3d& p) const {
    int crossings = 0;
    for (const int i : cells_[Bin(p.y(), 1) * bins_ + Bin(p.x(), 0)]) {
      const auto& f = mesh_.faces[i];
      const Vector3d a = mesh_.vertices[f[0]] - p;
      const Vector3d b = mesh_.vertices[f[1]] - p;
      const Vector3d c = mesh_.vertices[f[2]] - p;
      // Signed areas of the sub-triangles around the query in xy: all of one sign means the
      // vertical line through p crosses the triangle.
      const double wa = b.x() * c.y() - b.y() * c.x();
      const double wb = c.x() * a.y() - c.y() * a.x();
      const double wc = a.x() * b.y() - a.y() * b.x();
      const bool positive = wa > 0.0 && wb > 0.0 && wc > 0.0;
      const bool negative = wa < 0.0 && wb < 0.0 && wc < 0.0;
      if (!positive && !negative) continue;
      const double z = (wa * a.z() + wb * b.z() + wc * c.z()) / (wa + wb + wc);
      if (z > 0.0) ++crossings;
    }
    return crossings % 2 == 1;
  }

 private:
  int Bin(double value, int axis) const {
    return std::clamp(static_cast<int>((value - lo_[axis]) / cell_[axis]), 0, bins_ - 1);
  }

  const TriangleMesh& mesh_;
  int bins_;
  Vector3d lo_;
  Eigen::Vector2d cell_;
  std::vector<std::vector<int>> cells_;
};

// Squared distance from p to the segment ab.
double SegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Distance from p to the triangle abc: to the plane if the projection falls inside, else to the
// nearest edge.
double TriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                        const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const Vector3d q = p - n.dot(p - a) / n.squaredNorm() * n;
  const bool inside = n.dot((b - a).cross(q - a)) >= 0.0 && n.dot((c - b).cross(q - b)) >= 0.0 &&
                      n.dot((a - c).cross(q - c)) >= 0.0;
  if (inside) return (p - q).norm();
  return std::min({SegmentDistance(p, a, b), SegmentDistance(p, b, c), SegmentDistance(p, c, a)});
}

double MeshDistance(const TriangleMesh& mesh, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : mesh.faces) {
    best = std::min(
        best, TriangleDistance(p, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]));
  }
  return best;
}

// The fruit's bounding ellipsoid as the generator defines it: the ellipsoid of the bounding box,
// grown about the box centre until it contains every vertex.
Vector3d BoundingSemiAxes(const Fruit& fruit) {
  const Vector3d half = 0.5 * fruit.size_m;
  double grow = 1.0;
  for (const auto& v : fruit.mesh_W.vertices) {
    grow = std::max(grow, (v - fruit.center_W).cwiseQuotient(half).norm());
  }
  return grow * half;
}

// ------------------------------------------------------------------------------------------------
// The pepper mesh.

TEST(PepperMeshTest, ClosedOutwardWithTheExactBox) {
  const std::vector<Vector3d> sizes = {
      {0.078, 0.081, 0.090}, {0.07, 0.07, 0.08}, {0.021, 0.023, 0.034}, {0.083, 0.085, 0.089}};
  for (int seed = 0; seed < 8; ++seed) {
    for (const auto& size : sizes) {
      Rng rng(seed);
      const TriangleMesh mesh = MakePepperMesh(size, rng);
      EXPECT_TRUE(IsClosedManifold(mesh));
      EXPECT_GE(mesh.faces.size(), 1500u);
      EXPECT_LE(mesh.faces.size(), 3000u);
      EXPECT_GT(MeshVolume(mesh), 0.0);
      Vector3d lo;
      Vector3d hi;
      MeshBounds(mesh, &lo, &hi);
      EXPECT_LT(((hi - lo) - size).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((0.5 * (lo + hi)).cwiseAbs().maxCoeff(), 1e-12);
      // Every face points away from the centre on average: outward winding.
      for (const auto& f : mesh.faces) {
        const Vector3d& a = mesh.vertices[f[0]];
        const Vector3d n = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
        const Vector3d m = (a + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0;
        ASSERT_GT(n.dot(m.cwiseQuotient(size)), 0.0);
      }
    }
  }
}

// A centred, axis-aligned superellipsoid (or ellipsoid) reaches its bounding box on the z axis
// and its equator is mirror-symmetric in x and in y. The pepper has lobes (the equator radius
// varies and is not mirror-symmetric) and dimples (the axis stops short of the box).
TEST(PepperMeshTest, IsNotASuperellipsoid) {
  const Vector3d size(0.07, 0.07, 0.08);
  for (int seed = 0; seed < 6; ++seed) {
    Rng rng(seed);
    const TriangleMesh mesh = MakePepperMesh(size, rng);
    constexpr int kRays = 360;
    std::vector<double> r(kRays);
    for (int i = 0; i < kRays; ++i) {
      const double a = 2.0 * kPi * i / kRays;
      r[i] = RayHit(mesh, Vector3d::Zero(), Vector3d(std::cos(a), std::sin(a), 0.0));
      ASSERT_TRUE(std::isfinite(r[i]));
    }
    double mean = 0.0;
    for (const double x : r) mean += x / kRays;
    const auto [min_r, max_r] = std::minmax_element(r.begin(), r.end());
    EXPECT_GT((*max_r - *min_r) / mean, 0.02) << "seed " << seed;
    double asymmetry = 0.0;
    for (int i = 0; i < kRays; ++i) {
      asymmetry = std::max(asymmetry, std::abs(r[i] - r[(kRays - i) % kRays]));  // y -> -y
      asymmetry = std::max(asymmetry, std::abs(r[i] - r[(kRays / 2 - i + kRays) % kRays]));  // x
    }
    EXPECT_GT(asymmetry / mean, 0.01) << "seed " << seed;

    const double half_height = 0.5 * size.z();
    const double stem_dimple =
        1.0 - RayHit(mesh, Vector3d::Zero(), Vector3d::UnitZ()) / half_height;
    const double blossom_dimple =
        1.0 - RayHit(mesh, Vector3d::Zero(), -Vector3d::UnitZ()) / half_height;
    EXPECT_GT(stem_dimple, 0.02) << "seed " << seed;
    EXPECT_GT(blossom_dimple, 0.0) << "seed " << seed;
    EXPECT_GT(stem_dimple, blossom_dimple) << "seed " << seed;
  }
}

TEST(PepperMeshTest, VolumeAgreesWithMonteCarlo) {
  Rng shape_rng(3);
  const Vector3d size(0.078, 0.081, 0.090);
  const TriangleMesh mesh = MakePepperMesh(size, shape_rng);
  const ParityInside inside(mesh, 48);
  Rng rng(20240611);
  constexpr int kSamples = 200000;
  int hits = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Vector3d p(rng.Uniform(-0.5, 0.5) * size.x(), rng.Uniform(-0.5, 0.5) * size.y(),
                     rng.Uniform(-0.5, 0.5) * size.z());
    if (inside.Inside(p)) ++hits;
  }
  const double monte_carlo = size.prod() * hits / kSamples;
  const double exact = MeshVolume(mesh);
  EXPECT_NEAR(monte_carlo / exact, 1.0, 0.01) << monte_carlo << " vs " << exact;
}

TEST(PepperMeshTest, DeterministicInTheRng) {
  const Vector3d size(0.07, 0.07, 0.08);
  Rng a(5);
  Rng b(5);
  Rng c(6);
  const TriangleMesh ma = MakePepperMesh(size, a);
  const TriangleMesh mb = MakePepperMesh(size, b);
  const TriangleMesh mc = MakePepperMesh(size, c);
  ASSERT_EQ(ma.vertices.size(), mb.vertices.size());
  EXPECT_EQ(ma.vertices, mb.vertices);
  EXPECT_EQ(ma.faces, mb.faces);
  EXPECT_NE(ma.vertices, mc.vertices);
}

// ------------------------------------------------------------------------------------------------
// Templates.

// Rows of the reference fruit layout (models/plants/README.md): the fruit offset is centre - plant
// position.
struct CsvRow {
  const char* template_name;
  int fruit_index;
  Vector3d plant;
  Vector3d center;
  Vector3d size;
};

const std::vector<CsvRow>& CsvRows() {
  static const std::vector<CsvRow> rows = {
      {"capsicum_6", 0, {0.233, 0.551, 0.081}, {0.086, 0.641, 0.300}, {0.078, 0.081, 0.090}},
      {"capsicum_6", 3, {0.750, -0.750, 0.031}, {0.627, -0.756, 0.409}, {0.076, 0.079, 0.090}},
      {"capsicum_6", 6, {0.750, 0.250, 0.000}, {0.668, 0.130, 0.486}, {0.061, 0.064, 0.074}},
      {"capsicum_5", 0, {-0.750, 0.750, 0.000}, {-0.943, 0.774, 0.601}, {0.076, 0.084, 0.089}},
      {"capsicum_5", 4, {0.750, -1.250, 0.000}, {0.633, -1.224, 0.752}, {0.070, 0.062, 0.074}},
      {"capsicum_7", 4, {-0.750, 0.250, 0.000}, {-0.890, 0.223, 0.347}, {0.083, 0.085, 0.089}},
      {"capsicum_7", 7, {0.750, -0.250, 0.000}, {0.635, -0.374, 0.413}, {0.070, 0.069, 0.074}},
      {"capsicum_8", 1, {-0.750, -0.250, 0.000}, {-0.919, -0.129, 0.388}, {0.068, 0.068, 0.082}},
      {"capsicum_9", 0, {-0.750, -0.750, 0.000}, {-0.695, -0.777, 0.319}, {0.021, 0.023, 0.034}},
      {"capsicum_4", 2, {-0.750, -1.250, 0.000}, {-0.836, -1.306, 0.487}, {0.063, 0.067, 0.074}},
      {"capsicum_3", 3, {0.750, 1.250, 0.000}, {0.752, 1.258, 0.588}, {0.047, 0.048, 0.054}},
  };
  return rows;
}

TEST(PlantTemplateTest, AllTemplatesLoadAndReproduceTheReferenceFruits) {
  const std::array<int, 9> fruit_counts = {0, 0, 4, 4, 5, 7, 8, 5, 1};
  for (int n = 1; n <= 9; ++n) {
    const std::string name = "capsicum_" + std::to_string(n);
    SCOPED_TRACE(name);
    const PlantTemplate t = LoadPlantTemplate(TemplatePath(name));
    EXPECT_EQ(t.name, name);
    EXPECT_EQ(static_cast<int>(t.fruits.size()), fruit_counts[n - 1]);
    EXPECT_GE(t.height_m, 0.4);
    EXPECT_LE(t.height_m, 1.1);
    EXPECT_GE(t.leaf_count, 20);
    EXPECT_LE(t.leaf_count, 75);
    for (const auto& f : t.fruits) {
      EXPECT_LT(f.offset_m.head<2>().norm(), t.canopy_radius_m);
      EXPECT_LE(f.offset_m.z() + 0.5 * f.size_m.z() + 0.05, t.height_m);
    }
  }
  // The CSV rounds to 1 mm and a template serves several rows, so offsets agree within 1.5 mm.
  for (const auto& row : CsvRows()) {
    SCOPED_TRACE(std::string(row.template_name) + " fruit " + std::to_string(row.fruit_index));
    const PlantTemplate t = LoadPlantTemplate(TemplatePath(row.template_name));
    ASSERT_LT(row.fruit_index, static_cast<int>(t.fruits.size()));
    const FruitTemplate& f = t.fruits[row.fruit_index];
    EXPECT_LT((f.offset_m - (row.center - row.plant)).cwiseAbs().maxCoeff(), 0.0015);
    EXPECT_LT((f.size_m - row.size).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// This test's own temporary folder, and the path of <name>.yaml in it.
std::string TempPath(const std::string& name) {
  static const std::string dir = harness::testing::MakeTempDir("plant_test");
  return dir + "/" + name + ".yaml";
}

// Writes `text` to TempPath(name) and returns the path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

void ExpectInputError(const std::string& path, const std::vector<std::string>& parts) {
  try {
    LoadPlantTemplate(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

TEST(PlantTemplateTest, BadTemplatesNameFileLineAndKey) {
  const std::string head =
      "name: bad\n"
      "height_m: 0.8\n"
      "leaf_count: 40\n";
  ExpectInputError(WriteTemp("unknown_key", head + "leaf_colour: green\n"),
                   {TempPath("unknown_key") + ":4:", "leaf_colour", "unknown key"});
  ExpectInputError(WriteTemp("negative_size", head + "fruits:\n"
                                                     "  - offset_m: [0.1, 0.0, 0.3]\n"
                                                     "    size_m: [0.07, -0.07, 0.08]\n"),
                   {TempPath("negative_size") + ":6:", "fruits[0].size_m", "-0.07"});
  ExpectInputError(WriteTemp("leaf_range", head + "leaf_length_min_m: 0.2\n"
                                                  "leaf_length_max_m: 0.1\n"),
                   {TempPath("leaf_range") + ":5:", "leaf_length_max_m"});
  ExpectInputError(WriteTemp("outside_canopy", head + "canopy_radius_m: 0.2\n"
                                                      "fruits:\n"
                                                      "  - offset_m: [0.3, 0.0, 0.3]\n"),
                   {TempPath("outside_canopy"), "fruits[0].offset_m", "canopy_radius_m"});
  ExpectInputError(TempPath("does_not_exist"), {TempPath("does_not_exist")});
}

// ------------------------------------------------------------------------------------------------
// Generated plants.

double PlantTop(const Plant& plant) {
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& c : plant.stems) top = std::max({top, c.from_W.z(), c.to_W.z()});
  for (const auto& leaf : plant.leaves) {
    for (const auto& v : leaf.vertices) top = std::max(top, v.z());
  }
  return top;
}

TEST(PlantTest, GeneratedPlantsMeetTheSpecification) {
  const Vector3d origin(0.75, -0.25, 0.031);
  int first_id = 3;
  for (int n = 1; n <= 9; ++n) {
    const std::string name = "capsicum_" + std::to_string(n);
    SCOPED_TRACE(name);
    const PlantTemplate t = LoadPlantTemplate(TemplatePath(name));
    const Plant plant = GeneratePlant(t, name + "_a", origin, 0.0, 100 + n, first_id, 2000);
    EXPECT_EQ(plant.name, name + "_a");

    EXPECT_GE(plant.leaves.size(), 20u);
    EXPECT_LE(plant.leaves.size(), 75u);
    EXPECT_GE(static_cast<int>(plant.leaves.size()), t.leaf_count - 3);
    for (const auto& leaf : plant.leaves) {
      EXPECT_TRUE(IsClosedManifold(leaf));
      EXPECT_GT(MeshVolume(leaf), 0.0);
    }
    const double height = PlantTop(plant) - origin.z();
    EXPECT_GE(height, 0.4);
    EXPECT_LE(height, 1.1 + 1e-9);
    EXPECT_NEAR(height, t.height_m, 1e-9);
    for (const auto& c : plant.stems) {
      EXPECT_GE(c.radius_m, 0.002);
      EXPECT_LE(c.radius_m, 0.008);
    }

    ASSERT_EQ(plant.fruits.size(), t.fruits.size());
    for (size_t i = 0; i < plant.fruits.size(); ++i) {
      const Fruit& f = plant.fruits[i];
      EXPECT_EQ(f.id, first_id + static_cast<int>(i));
      EXPECT_EQ(f.index_in_plant, static_cast<int>(i));
      EXPECT_LT((f.center_W - (origin + t.fruits[i].offset_m)).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((f.size_m - t.fruits[i].size_m).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_TRUE(IsClosedManifold(f.mesh_W));
      EXPECT_DOUBLE_EQ(f.volume_m3, MeshVolume(f.mesh_W));
      EXPECT_GT(f.volume_m3, 0.0);
      ASSERT_GE(f.surface_samples_W.size(), 2000u);
      for (const auto& s : f.surface_samples_W) {
        ASSERT_LT(((s - f.center_W).cwiseAbs() - 0.5 * f.size_m).maxCoeff(), 1e-9);
      }
      // Leaves keep clear of the fruit (the generator asks for 1 cm from its surface): no leaf
      // vertex inside it or within 5 mm of its surface.
      const Vector3d semi = BoundingSemiAxes(f) + Vector3d::Constant(0.005);
      const ParityInside inside(f.mesh_W, 16);
      for (const auto& leaf : plant.leaves) {
        for (const auto& v : leaf.vertices) {
          if ((v - f.center_W).cwiseQuotient(semi).norm() > 1.0) continue;  // far: skip the mesh
          ASSERT_FALSE(inside.Inside(v)) << "leaf vertex inside fruit " << i;
          ASSERT_GT(MeshDistance(f.mesh_W, v), 0.005) << "fruit " << i;
        }
      }
    }
    first_id += static_cast<int>(plant.fruits.size());
  }
}

// No capsule (stem, branch, petiole, peduncle) enters a fruit; a peduncle starts on its own
// fruit's surface and is not checked against that fruit.
TEST(PlantTest, NoCapsuleEntersAFruit) {
  for (const char* name : {"capsicum_6", "capsicum_7"}) {
    SCOPED_TRACE(name);
    const PlantTemplate t = LoadPlantTemplate(TemplatePath(name));
    const Plant plant = GeneratePlant(t, name, Vector3d(-0.75, 1.25, 0.05), 0.0, 9, 0, 0);
    std::vector<ParityInside> inside;
    inside.reserve(plant.fruits.size());
    for (const auto& f : plant.fruits) inside.emplace_back(f.mesh_W, 24);
    for (const auto& c : plant.stems) {
      const double length = (c.to_W - c.from_W).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.001)));
      for (size_t i = 0; i < plant.fruits.size(); ++i) {
        const Fruit& f = plant.fruits[i];
        const bool own = std::any_of(f.mesh_W.vertices.begin(), f.mesh_W.vertices.end(),
                                     [&](const Vector3d& v) { return v == c.from_W; });
        if (own) continue;
        for (int k = 0; k <= steps; ++k) {
          const Vector3d p = c.from_W + (c.to_W - c.from_W) * (static_cast<double>(k) / steps);
          if (((p - f.center_W).cwiseAbs() - 0.5 * f.size_m).maxCoeff() > c.radius_m) continue;
          ASSERT_FALSE(inside[i].Inside(p)) << "fruit " << i;
          ASSERT_GT(MeshDistance(f.mesh_W, p), c.radius_m) << "fruit " << i;
        }
      }
    }
  }
}

void ExpectIdentical(const Plant& a, const Plant& b) {
  ASSERT_EQ(a.stems.size(), b.stems.size());
  for (size_t i = 0; i < a.stems.size(); ++i) {
    EXPECT_EQ(a.stems[i].from_W, b.stems[i].from_W);
    EXPECT_EQ(a.stems[i].to_W, b.stems[i].to_W);
    EXPECT_EQ(a.stems[i].radius_m, b.stems[i].radius_m);
  }
  ASSERT_EQ(a.leaves.size(), b.leaves.size());
  for (size_t i = 0; i < a.leaves.size(); ++i) {
    EXPECT_EQ(a.leaves[i].vertices, b.leaves[i].vertices);
    EXPECT_EQ(a.leaves[i].faces, b.leaves[i].faces);
  }
  ASSERT_EQ(a.fruits.size(), b.fruits.size());
  for (size_t i = 0; i < a.fruits.size(); ++i) {
    EXPECT_EQ(a.fruits[i].mesh_W.vertices, b.fruits[i].mesh_W.vertices);
    EXPECT_EQ(a.fruits[i].mesh_W.faces, b.fruits[i].mesh_W.faces);
    EXPECT_EQ(a.fruits[i].surface_samples_W, b.fruits[i].surface_samples_W);
    EXPECT_EQ(a.fruits[i].center_W, b.fruits[i].center_W);
    EXPECT_EQ(a.fruits[i].volume_m3, b.fruits[i].volume_m3);
  }
}

TEST(PlantTest, SameSeedGivesTheSamePlantBitForBit) {
  const PlantTemplate t = LoadPlantTemplate(TemplatePath("capsicum_6"));
  const Vector3d origin(0.233, 0.551, 0.081);
  const Plant a = GeneratePlant(t, "p", origin, 0.3, 77, 0, 500);
  const Plant b = GeneratePlant(t, "p", origin, 0.3, 77, 0, 500);
  ExpectIdentical(a, b);
}

TEST(PlantTest, DifferentSeedGivesDifferentLeaves) {
  const PlantTemplate t = LoadPlantTemplate(TemplatePath("capsicum_6"));
  const Plant a = GeneratePlant(t, "p", Vector3d::Zero(), 0.0, 77, 0, 10);
  const Plant b = GeneratePlant(t, "p", Vector3d::Zero(), 0.0, 78, 0, 10);
  ASSERT_FALSE(a.leaves.empty());
  ASSERT_FALSE(b.leaves.empty());
  EXPECT_NE(a.leaves.front().vertices, b.leaves.front().vertices);
  EXPECT_NE(a.fruits.front().mesh_W.vertices, b.fruits.front().mesh_W.vertices);
}

TEST(PlantTest, FruitShapesDoNotDependOnTheFoliage) {
  PlantTemplate t = LoadPlantTemplate(TemplatePath("capsicum_7"));
  t.leaf_count = 20;
  const Plant sparse = GeneratePlant(t, "p", Vector3d::Zero(), 0.0, 5, 0, 100);
  t.leaf_count = 60;
  t.leaf_length_max_m = 0.24;
  const Plant dense = GeneratePlant(t, "p", Vector3d::Zero(), 0.0, 5, 0, 100);
  EXPECT_GE(sparse.leaves.size(), 18u);
  EXPECT_GT(dense.leaves.size(), sparse.leaves.size());
  ASSERT_EQ(sparse.fruits.size(), dense.fruits.size());
  for (size_t i = 0; i < sparse.fruits.size(); ++i) {
    EXPECT_EQ(sparse.fruits[i].mesh_W.vertices, dense.fruits[i].mesh_W.vertices);
    EXPECT_EQ(sparse.fruits[i].surface_samples_W, dense.fruits[i].surface_samples_W);
  }
}

TEST(PlantTest, YawTurnsThePlantAboutItsOrigin) {
  const PlantTemplate t = LoadPlantTemplate(TemplatePath("capsicum_5"));
  const Vector3d origin(1.0, 2.0, 0.05);
  const Plant plant = GeneratePlant(t, "p", origin, kPi / 2.0, 4, 0, 10);
  const Plant straight = GeneratePlant(t, "p", origin, 0.0, 4, 0, 10);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi / 2.0, Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_EQ(plant.fruits.size(), t.fruits.size());
  for (size_t i = 0; i < plant.fruits.size(); ++i) {
    const Fruit& f = plant.fruits[i];
    EXPECT_LT((f.center_W - (origin + R * t.fruits[i].offset_m)).norm(), 1e-9);
    const Vector3d swapped(t.fruits[i].size_m.y(), t.fruits[i].size_m.x(), t.fruits[i].size_m.z());
    EXPECT_LT((f.size_m - swapped).cwiseAbs().maxCoeff(), 1e-9);
  }
  ASSERT_EQ(plant.leaves.size(), straight.leaves.size());
  for (size_t i = 0; i < plant.leaves.size(); ++i) {
    for (size_t k = 0; k < plant.leaves[i].vertices.size(); ++k) {
      const Vector3d expected = origin + R * (straight.leaves[i].vertices[k] - origin);
      ASSERT_LT((plant.leaves[i].vertices[k] - expected).norm(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace nbv::sim
