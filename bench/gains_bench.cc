// Cost of the planners' ray gains (MultiRayUnknownGain, RoiVicinityGain) against a synthetic map
// like the ones trials build: four plants at the positions of scenario 1 (stem, leaves, fruits on
// two of them, fruit points flagged for the ROI layer) and the floor, 1 cm cells, inserted from
// four camera positions around the plants. The viewpoints are aimed like the samplers aim them:
// 0.3-0.5 m from an occupied cell of a plant, looking at it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/common/rng.h"
#include "core/mapping/occupancy_map.h"
#include "core/planning/gains.h"
#include "core/planning/viewpoint.h"

namespace {

using nbv::Rng;
using nbv::mapping::CellKey;
using nbv::mapping::CellState;
using nbv::mapping::OccupancyMap;
using nbv::planning::RayBundleConfig;
using nbv::planning::Viewpoint;

Eigen::Vector3d RandomUnit(Rng& rng) {
  return Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
}

// A plant: a stem, 40 tilted leaf discs around it and num_fruits spheres of 4 cm.
void AddPlant(const Eigen::Vector3d& base, int num_fruits, Rng& rng,
              std::vector<Eigen::Vector3d>* points, std::vector<std::uint8_t>* is_fruit) {
  const double height = 1.3;
  for (int i = 0; i < 3000; ++i) {
    const double a = rng.Uniform(0.0, 2 * M_PI);
    points->push_back(
        base + Eigen::Vector3d(0.01 * std::cos(a), 0.01 * std::sin(a), rng.Uniform(0.0, height)));
    is_fruit->push_back(0);
  }
  for (int leaf = 0; leaf < 40; ++leaf) {
    const double a = rng.Uniform(0.0, 2 * M_PI);
    const double d = rng.Uniform(0.05, 0.25);
    const Eigen::Vector3d centre =
        base + Eigen::Vector3d(d * std::cos(a), d * std::sin(a), rng.Uniform(0.2, height));
    const Eigen::Vector3d n = (Eigen::Vector3d::UnitZ() + 0.6 * RandomUnit(rng)).normalized();
    const Eigen::Vector3d u = n.unitOrthogonal();
    const Eigen::Vector3d v = n.cross(u);
    const double radius = rng.Uniform(0.04, 0.06);
    for (int i = 0; i < 300; ++i) {
      const double r = radius * std::sqrt(rng.Uniform());
      const double b = rng.Uniform(0.0, 2 * M_PI);
      points->push_back(centre + r * (std::cos(b) * u + std::sin(b) * v));
      is_fruit->push_back(0);
    }
  }
  for (int fruit = 0; fruit < num_fruits; ++fruit) {
    const double a = rng.Uniform(0.0, 2 * M_PI);
    const Eigen::Vector3d centre =
        base + Eigen::Vector3d(0.08 * std::cos(a), 0.08 * std::sin(a), rng.Uniform(0.4, 1.1));
    for (int i = 0; i < 1500; ++i) {
      points->push_back(centre + 0.04 * RandomUnit(rng));
      is_fruit->push_back(1);
    }
  }
}

struct Fixture {
  OccupancyMap map;
  std::vector<Viewpoint> views;
  std::vector<Eigen::Vector3d> targets_W;  // the aimed-at cells (for the ROI-vicinity ray)
};

Fixture& Get() {
  static Fixture* fixture = [] {
    auto* f = new Fixture;
    Rng rng(1);
    std::vector<Eigen::Vector3d> points;
    std::vector<std::uint8_t> is_fruit;
    const Eigen::Vector3d bases[] = {{0.233, 0.551, 0.081},
                                     {-0.296, 0.568, -0.047},
                                     {0.606, 0.626, -0.072},
                                     {0.798, 0.257, -0.180}};
    for (int p = 0; p < 4; ++p) AddPlant(bases[p], p < 2 ? 7 : 0, rng, &points, &is_fruit);
    for (double x = -0.6; x < 1.1; x += 0.005) {
      for (double y = 0.0; y < 1.0; y += 0.005) {
        points.emplace_back(x, y, -0.19);
        is_fruit.push_back(0);
      }
    }
    for (const Eigen::Vector3d& camera :
         {Eigen::Vector3d(0.1, 0.1, 1.6), Eigen::Vector3d(0.0, -0.1, 0.9),
          Eigen::Vector3d(0.6, -0.1, 0.7), Eigen::Vector3d(-0.4, 0.1, 1.2)}) {
      f->map.Insert(points, is_fruit, camera);
    }
    // Viewpoints aimed at occupied plant cells (above the floor), as the samplers aim them.
    const std::vector<CellKey> occupied = f->map.CellKeys(
        CellState::kOccupied,
        Eigen::AlignedBox3d(Eigen::Vector3d(-0.6, 0.2, -0.1), Eigen::Vector3d(1.1, 1.0, 1.3)));
    const Eigen::Matrix3d R_current =
        nbv::planning::OrientedPose(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, -0.5),
                                    Eigen::Matrix3d::Identity())
            .linear();
    while (f->views.size() < 200) {
      const Eigen::Vector3d target = f->map.CenterOf(occupied[rng.UniformIndex(occupied.size())]);
      const Eigen::Vector3d n = RandomUnit(rng);
      Viewpoint v;
      v.origin_W = target + rng.Uniform(0.3, 0.5) * n;
      if (f->map.State(v.origin_W) == CellState::kOccupied) continue;
      v.direction_W = -n;
      v.target_W = target;
      v.T_W_C = nbv::planning::OrientedPose(v.origin_W, v.direction_W, R_current);
      f->views.push_back(v);
      f->targets_W.push_back(target);
    }
    return f;
  }();
  return *fixture;
}

void AddMapCounters(benchmark::State& state, const OccupancyMap& map) {
  state.counters["observed_cells"] = static_cast<double>(map.NumObservedCells());
  state.counters["roi_cells"] = static_cast<double>(map.NumRoiCells());
}

// One MultiRayUnknownGain call: the default 8 x 6 bundle, 3 m.
void BM_MultiRayUnknownGain(benchmark::State& state) {
  Fixture& f = Get();
  const RayBundleConfig config;
  size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const double gain = nbv::planning::MultiRayUnknownGain(f.map, f.views[i], config);
    benchmark::DoNotOptimize(gain);
    sum += gain;
    i = (i + 1) % f.views.size();
  }
  AddMapCounters(state, f.map);
  state.counters["mean_gain"] = sum / static_cast<double>(state.iterations());
}

// The same gain written literally (State and IsBlocking per key of RayKeys: two octree searches
// per cell, none skipped), for comparison.
void BM_MultiRayUnknownGain_Literal(benchmark::State& state) {
  Fixture& f = Get();
  const RayBundleConfig config;
  const std::vector<Eigen::Vector3d> directions_C = nbv::planning::RayBundleDirections_C(config);
  size_t i = 0;
  size_t walked = 0;
  for (auto _ : state) {
    const Viewpoint& v = f.views[i];
    double sum = 0.0;
    for (const Eigen::Vector3d& d_C : directions_C) {
      const Eigen::Vector3d end = v.origin_W + config.max_range_m * (v.T_W_C.linear() * d_C);
      int n_all = 0;
      int n_unknown = 0;
      for (const CellKey& key : f.map.RayKeys(v.origin_W, end)) {
        ++n_all;
        ++walked;
        if (f.map.IsBlocking(key)) break;
        if (f.map.State(key) == CellState::kUnknown) ++n_unknown;
      }
      if (n_all > 0) sum += static_cast<double>(n_unknown) / n_all;
    }
    benchmark::DoNotOptimize(sum);
    i = (i + 1) % f.views.size();
  }
  // Cells up to the first blocking one (those a gain looks at).
  state.counters["walked_cells_per_ray"] =
      static_cast<double>(walked) / static_cast<double>(state.iterations() * directions_C.size());
}

// The ray keys alone (48 RayKeys calls of 3 m), the floor under the cost above.
void BM_BundleRayKeys(benchmark::State& state) {
  Fixture& f = Get();
  const RayBundleConfig config;
  const std::vector<Eigen::Vector3d> directions_C = nbv::planning::RayBundleDirections_C(config);
  size_t i = 0;
  size_t cells = 0;
  for (auto _ : state) {
    const Viewpoint& v = f.views[i];
    for (const Eigen::Vector3d& d_C : directions_C) {
      const Eigen::Vector3d end = v.origin_W + config.max_range_m * (v.T_W_C.linear() * d_C);
      cells += f.map.RayKeys(v.origin_W, end).size();
    }
    i = (i + 1) % f.views.size();
  }
  state.counters["cells_per_ray"] =
      static_cast<double>(cells) / static_cast<double>(state.iterations() * directions_C.size());
}

// One RoiVicinityGain call: the ray from the viewpoint to its target.
void BM_RoiVicinityGain(benchmark::State& state) {
  Fixture& f = Get();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        nbv::planning::RoiVicinityGain(f.map, f.views[i].origin_W, f.targets_W[i]));
    i = (i + 1) % f.views.size();
  }
  AddMapCounters(state, f.map);
}

BENCHMARK(BM_MultiRayUnknownGain)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MultiRayUnknownGain_Literal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BundleRayKeys)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RoiVicinityGain)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
