// Cost of one occupancy-map collision check of the static-mount UR5e (MapCollisionChecker), and of
// taking the snapshot (OccupiedVoxels), against a synthetic map like the ones trials build:
// four plants at the positions of scenario 1 (stem, 40 leaves each, fruits on two of them) and
// the floor under them, 1 cm cells, seen from one camera position above the arm.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/common/rng.h"
#include "core/mapping/occupancy_map.h"
#include "core/mapping/occupied_voxels.h"
#include "core/motion/map_collision.h"
#include "core/motion/robot_model.h"

namespace {

using nbv::Rng;
using nbv::mapping::OccupancyMap;
using nbv::motion::MapCollisionChecker;
using nbv::motion::RobotModel;

// A unit vector orthogonal to n.
Eigen::Vector3d Orthogonal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(a).normalized();
}

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.normalized();
}

void AddPlant(const Eigen::Vector3d& base, int num_fruits, Rng& rng,
              std::vector<Eigen::Vector3d>* points) {
  const double height = 1.3;
  // Stem: radius 1 cm.
  for (int i = 0; i < 4000; ++i) {
    const double a = rng.Uniform(0.0, 2 * M_PI);
    points->push_back(
        base + Eigen::Vector3d(0.01 * std::cos(a), 0.01 * std::sin(a), rng.Uniform(0.0, height)));
  }
  // Leaves: discs of radius 4-6 cm on short petioles around the stem, tilted at random.
  for (int leaf = 0; leaf < 40; ++leaf) {
    const double z = rng.Uniform(0.2, height);
    const double a = rng.Uniform(0.0, 2 * M_PI);
    const double d = rng.Uniform(0.05, 0.25);
    const Eigen::Vector3d centre = base + Eigen::Vector3d(d * std::cos(a), d * std::sin(a), z);
    const Eigen::Vector3d n = (Eigen::Vector3d::UnitZ() + 0.6 * RandomUnit(rng)).normalized();
    const Eigen::Vector3d u = Orthogonal(n);
    const Eigen::Vector3d v = n.cross(u);
    const double radius = rng.Uniform(0.04, 0.06);
    for (int i = 0; i < 300; ++i) {
      const double r = radius * std::sqrt(rng.Uniform());
      const double b = rng.Uniform(0.0, 2 * M_PI);
      points->push_back(centre + r * (std::cos(b) * u + std::sin(b) * v));
    }
  }
  // Fruits: spheres of radius 4 cm hanging near the stem.
  for (int fruit = 0; fruit < num_fruits; ++fruit) {
    const double a = rng.Uniform(0.0, 2 * M_PI);
    const Eigen::Vector3d centre =
        base + Eigen::Vector3d(0.08 * std::cos(a), 0.08 * std::sin(a), rng.Uniform(0.4, 1.1));
    for (int i = 0; i < 1500; ++i) points->push_back(centre + 0.04 * RandomUnit(rng));
  }
}

struct Fixture {
  RobotModel robot;
  OccupancyMap map;
  // Joint values drawn uniformly within the limits, split by the outcome of the check.
  std::vector<Eigen::VectorXd> free_q, colliding_q, all_q;
  // Free, but within 5 cm of the map: many occupied cells in the shapes' boxes, no early exit.
  std::vector<Eigen::VectorXd> near_miss_q;
};

Fixture& Get() {
  static Fixture* fixture = [] {
    const std::string models = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";
    auto* f = new Fixture{RobotModel::Load(models + "static_mount.urdf", models + "ur5e.urdf"),
                          OccupancyMap(),
                          {},
                          {},
                          {},
                          {}};
    Rng rng(1);
    std::vector<Eigen::Vector3d> points;
    const Eigen::Vector3d bases[] = {{0.233, 0.551, 0.081},
                                     {-0.296, 0.568, -0.047},
                                     {0.606, 0.626, -0.072},
                                     {0.798, 0.257, -0.180}};
    for (int p = 0; p < 4; ++p) AddPlant(bases[p], p < 2 ? 7 : 0, rng, &points);
    for (double x = -0.6; x < 1.1; x += 0.005) {
      for (double y = 0.0; y < 1.0; y += 0.005) points.emplace_back(x, y, -0.19);
    }
    f->map.Insert(points, {}, Eigen::Vector3d(0.1, 0.1, 1.6));
    const MapCollisionChecker checker(f->robot, nbv::mapping::OccupiedVoxels(f->map));
    nbv::motion::MapCollisionConfig padded;
    padded.padding_m = 0.05;
    const MapCollisionChecker padded_checker(f->robot, nbv::mapping::OccupiedVoxels(f->map),
                                             padded);
    while (f->free_q.size() < 1000 || f->colliding_q.size() < 1000 ||
           f->near_miss_q.size() < 1000) {
      Eigen::VectorXd q(f->robot.num_dofs());
      for (int i = 0; i < q.size(); ++i) {
        q[i] = rng.Uniform(f->robot.lower_limit(i), f->robot.upper_limit(i));
      }
      if (f->all_q.size() < 1000) f->all_q.push_back(q);
      const bool hit = checker.InCollision(q);
      auto& bucket = hit ? f->colliding_q : f->free_q;
      if (bucket.size() < 1000) bucket.push_back(q);
      if (!hit && f->near_miss_q.size() < 1000 && padded_checker.InCollision(q)) {
        f->near_miss_q.push_back(q);
      }
    }
    return f;
  }();
  return *fixture;
}

void RunChecks(benchmark::State& state, const std::vector<Eigen::VectorXd>& qs) {
  Fixture& f = Get();
  const MapCollisionChecker checker(f.robot, nbv::mapping::OccupiedVoxels(f.map));
  size_t i = 0;
  size_t hits = 0;
  for (auto _ : state) {
    const bool hit = checker.InCollision(qs[i]);
    benchmark::DoNotOptimize(hit);
    hits += hit ? 1 : 0;
    i = (i + 1) % qs.size();
  }
  state.counters["occupied_cells"] = static_cast<double>(checker.occupied().count());
  state.counters["colliding_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}

// Uniform joint values: the mix a sampling planner asks about.
void BM_MapCollisionCheck_UniformQ(benchmark::State& state) { RunChecks(state, Get().all_q); }
// Collision-free configurations only: every shape scans its whole box (the slow case).
void BM_MapCollisionCheck_FreeQ(benchmark::State& state) { RunChecks(state, Get().free_q); }
// Colliding configurations only: the first hit ends the check.
void BM_MapCollisionCheck_CollidingQ(benchmark::State& state) {
  RunChecks(state, Get().colliding_q);
}

// Collision-free configurations within 5 cm of occupied cells.
void BM_MapCollisionCheck_NearMissQ(benchmark::State& state) {
  RunChecks(state, Get().near_miss_q);
}

// Forward kinematics alone (part of every check), for comparison.
void BM_LinkPoses(benchmark::State& state) {
  Fixture& f = Get();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.robot.LinkPoses(f.all_q[i]));
    i = (i + 1) % f.all_q.size();
  }
}

// Taking the snapshot of the whole map.
void BM_OccupiedVoxels(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) {
    const nbv::VoxelSet set = nbv::mapping::OccupiedVoxels(f.map);
    benchmark::DoNotOptimize(set.count());
    state.counters["occupied_cells"] = static_cast<double>(set.count());
  }
}

BENCHMARK(BM_MapCollisionCheck_UniformQ)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapCollisionCheck_FreeQ)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapCollisionCheck_CollidingQ)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapCollisionCheck_NearMissQ)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LinkPoses)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OccupiedVoxels)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
