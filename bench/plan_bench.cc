// View-to-view motion planning in scenario 2, single-threaded: the gantry arm moves between camera
// views around the four plants, whose surfaces it has perceived into the occupancy map from those
// views. Reports the median and maximum planning time over the queries (target: median <= 50 ms)
// and the time of one reachability query (IK with validity).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench/view_ring.h"
#include "core/common/rng.h"
#include "core/mapping/occupancy_map.h"
#include "core/mapping/occupied_voxels.h"
#include "core/perception/depth_to_cloud.h"
#include "experiments/harness/arm_motion.h"
#include "sim/renderer.h"
#include "sim/rgbd_sensor.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace {

using nbv::Pose;

struct Fixture {
  std::unique_ptr<nbv::sim::World> world;
  std::unique_ptr<nbv::harness::ArmMotion> arm;
  std::vector<Pose> views;             // reachable views, in visiting order
  std::vector<Eigen::VectorXd> goals;  // their joints, each nearest to the previous view's
  size_t occupied_cells = 0;
  int unreachable_views = 0;
};

// Views typical of the planners: 0.45 m from a plant's fruit zone, 8 azimuths and two
// heights per plant, plants in turn.
std::vector<Pose> CandidateViews(const nbv::sim::World& world) {
  std::vector<Pose> views;
  for (const auto& plant : world.scenario().config.plants) {
    for (const Pose& view : nbv::bench::ViewRing(plant.position_m)) views.push_back(view);
  }
  return views;
}

Fixture& Get() {
  static Fixture f;
  if (f.world) return f;
  f.world = nbv::sim::World::Create(
      nbv::sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario2.yaml"));
  f.arm = std::make_unique<nbv::harness::ArmMotion>(*f.world, nbv::harness::MotionConfig{});
  // Perceive the plants from every candidate view (free-flying camera), then plan against that.
  auto renderer = nbv::sim::Renderer::Create(*f.world);
  nbv::sim::RgbdSensor sensor(*f.world, *renderer);
  nbv::Rng noise(3);
  nbv::mapping::OccupancyMap map;
  const auto& camera = f.world->scenario().config.camera;
  const std::vector<Pose> candidates = CandidateViews(*f.world);
  for (const Pose& T_W_C : candidates) {
    const auto frame = sensor.Capture(T_W_C, noise);
    const nbv::PointCloud cloud = nbv::perception::DepthToCloud(
        frame.depth, frame.intrinsics, T_W_C, camera.min_range_m, camera.max_range_m);
    map.Insert(cloud, T_W_C.translation());
  }
  nbv::VoxelSet occupied = nbv::mapping::OccupiedVoxels(map);
  f.occupied_cells = occupied.count();
  f.arm->SetOccupied(std::move(occupied));
  nbv::Rng rng(5);
  Eigen::VectorXd q = f.world->HomeJoints();
  for (const Pose& T_W_C : candidates) {
    const auto reach = f.arm->Reach(T_W_C, q, rng);
    if (!reach.reachable()) {
      ++f.unreachable_views;
      continue;
    }
    f.views.push_back(T_W_C);
    f.goals.push_back(reach.q);
    q = reach.q;
  }
  return f;
}

void BM_ViewToViewPlanning(benchmark::State& state) {
  Fixture& f = Get();
  std::vector<double> times_ms;
  int failures = 0;
  for (auto _ : state) {
    times_ms.clear();
    failures = 0;
    Eigen::VectorXd q = f.world->HomeJoints();
    for (size_t i = 0; i < f.goals.size(); ++i) {
      const auto plan = f.arm->PlanBetween(q, f.goals[i], /*seed=*/i);
      times_ms.push_back(plan.plan.planning_time_s * 1e3);
      if (!plan.planned()) {
        ++failures;
        std::fprintf(stderr, "query %zu failed: %s\n", i, plan.reason.c_str());
      }
      q = f.goals[i];
    }
  }
  std::sort(times_ms.begin(), times_ms.end());
  state.counters["queries"] = static_cast<double>(times_ms.size());
  state.counters["median_ms"] = times_ms.empty() ? 0.0 : times_ms[times_ms.size() / 2];
  state.counters["max_ms"] = times_ms.empty() ? 0.0 : times_ms.back();
  state.counters["failed"] = failures;
  state.counters["unreachable_views"] = f.unreachable_views;
  state.counters["occupied_cells"] = static_cast<double>(f.occupied_cells);
}
BENCHMARK(BM_ViewToViewPlanning)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

// One reachability query with validity (IK, mount candidates, static world and map checks).
void BM_ReachWithValidity(benchmark::State& state) {
  Fixture& f = Get();
  nbv::Rng rng(9);
  size_t i = 0;
  Eigen::VectorXd q = f.world->HomeJoints();
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.arm->Reach(f.views[i % f.views.size()], q, rng));
    ++i;
  }
}
BENCHMARK(BM_ReachWithValidity)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
