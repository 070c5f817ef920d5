// Cost of each per-view stage of a trial in scenario 3, on a trial's own data. The fixture runs
// the start of a trial with fixed views instead of planned ones: the home view, then views around
// the plant nearest to the home camera (0.45 m from its fruit zone, as bench/plan_bench.cc aims
// them; the next plants' views follow should some be unreachable), each reached by the arm's IK
// from the previous joints against the static world and the occupied cells perceived so far, and
// sensed through the trial's ViewPipeline (render, fruit mask, cloud, self-filter, TSDF,
// occupancy, shape completion). The maps and shapes after the recorded views are the state every
// benchmark starts from; the view after them is the "next view" whose stages are timed.
// Single-threaded, like a trial.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/view_ring.h"
#include "core/common/eigen_blocking.h"
#include "core/common/radix_sort.h"
#include "core/common/rng.h"
#include "core/completion/shape_tracker.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"
#include "core/mapping/occupancy_map.h"
#include "core/mapping/occupied_voxels.h"
#include "core/mapping/tsdf_map.h"
#include "core/motion/self_filter.h"
#include "core/perception/depth_to_cloud.h"
#include "core/perception/fruit_mask.h"
#include "core/perception/outlier_filter.h"
#include "core/planning/planner.h"
#include "core/planning/planner_config.h"
#include "core/planning/planners.h"
#include "core/planning/viewpoint.h"
#include "experiments/harness/arm_motion.h"
#include "experiments/harness/reconstruction.h"
#include "experiments/harness/trial_config.h"
#include "experiments/harness/view_pipeline.h"
#include "sim/renderer.h"
#include "sim/rgbd_sensor.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace {

using nbv::Pose;
namespace harness = nbv::harness;
namespace planning = nbv::planning;

// Views sensed before the timed one: the home view and five more, a trial after a few views.
constexpr int kRecordedViews = 6;
// Simulated plan length added per move: about the median trajectory duration of scenario 3's
// trials. It decides which inactive shapes are due for a refit.
constexpr double kMoveSeconds = 2.0;
// The planners' seed, the same in every iteration so that every iteration plans the same thing.
constexpr std::uint64_t kPlannerSeed = 11;

struct View {
  Eigen::VectorXd q;  // the arm's joints
  Pose T_W_C;         // the wrist camera at q
  double plan_length_s = 0.0;
};

struct Fixture {
  std::unique_ptr<nbv::sim::World> world;
  harness::TrialConfig config;  // the trial defaults
  std::unique_ptr<harness::ViewPipeline> pipeline;
  std::unique_ptr<nbv::sim::RgbdSensor> sensor;  // on the pipeline's renderer (one per process)
  std::unique_ptr<nbv::motion::SelfFilter> self_filter;
  std::vector<View> recorded;             // the views sensed into the pipeline, in order
  std::vector<planning::Viewpoint> past;  // the same as the planners see them
  View next;                              // the view after them
  // The next view through the trial's path up to the maps: its frame, its world-frame cloud
  // after the self-filter, and the cloud's fruit points (what the TSDF integrates).
  nbv::sim::RgbdFrame next_frame;
  nbv::PointCloud next_cloud;
  std::vector<Eigen::Vector3d> next_fruit_W;
  // The recorded TSDF with the next view integrated, and its surface (shape completion's input).
  std::unique_ptr<nbv::mapping::TsdfMap> next_tsdf;
  nbv::PointCloud next_surface;
};

// ViewPipeline::Sense from the captured frame up to the maps: the fruit mask, the valid depth
// back-projected into the world, the robot's own points (at the view's joints) removed.
nbv::PointCloud PerceptionCloud(const Fixture& f, const View& view,
                                const nbv::sim::RgbdFrame& frame) {
  const nbv::sim::ScenarioConfig& sc = f.world->scenario().config;
  const nbv::MaskImage mask = nbv::perception::FruitMask(frame.rgb, sc.fruit_mask);
  nbv::PointCloud cloud =
      nbv::perception::DepthToCloud(frame.depth, frame.intrinsics, view.T_W_C,
                                    sc.camera.min_range_m, sc.camera.max_range_m, nullptr, &mask);
  return f.self_filter->Apply(view.q, std::move(cloud)).cloud_W;
}

// Built once and never destroyed: tearing the renderer's GL context and the world down in static
// destruction order at exit crashed (SIGSEGV after the results were printed).
Fixture& Get() {
  static Fixture& f = *new Fixture;
  if (f.world) return f;
  nbv::PinEigenBlocking();  // the trial's own numbers, as nbvsc computes them
  f.world = nbv::sim::World::Create(
      nbv::sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario3.yaml"));
  f.pipeline = std::make_unique<harness::ViewPipeline>(*f.world, f.config.reconstruction,
                                                       f.config.self_filter);
  f.sensor = std::make_unique<nbv::sim::RgbdSensor>(*f.world, f.pipeline->renderer());
  f.self_filter = std::make_unique<nbv::motion::SelfFilter>(f.world->robot(), f.config.self_filter);
  harness::ArmMotion arm(*f.world, f.config.motion);

  // Candidate views around the plants, nearest to the home camera (horizontally) first.
  const Eigen::VectorXd home = f.world->HomeJoints();
  const Eigen::Vector3d home_camera = f.world->CameraPose(home).translation();
  std::vector<Eigen::Vector3d> plants;
  for (const auto& p : f.world->scenario().config.plants) plants.push_back(p.position_m);
  std::stable_sort(plants.begin(), plants.end(),
                   [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                     return (a - home_camera).head<2>().norm() < (b - home_camera).head<2>().norm();
                   });

  // The trial's order: sense, hand the perceived occupied cells to the arm (without those the
  // robot touches where it stands), then reach the next view from the current joints.
  nbv::Rng sensor_rng(nbv::DeriveSeed(0, "sensor"));
  nbv::Rng reach_rng(nbv::DeriveSeed(0, "reachability"));
  auto sense = [&](const View& view) {
    f.pipeline->Sense(view.q, view.T_W_C, view.plan_length_s, sensor_rng);
    f.recorded.push_back(view);
    f.past.push_back(planning::ExecutedView(view.T_W_C));
    arm.SetOccupied(nbv::mapping::OccupiedVoxels(f.pipeline->reconstruction().occupancy()), view.q);
  };
  sense({home, f.world->CameraPose(home), 0.0});
  bool have_next = false;
  for (size_t i = 0; i < plants.size() && !have_next; ++i) {
    for (const Pose& candidate : nbv::bench::ViewRing(plants[i])) {
      const View& current = f.recorded.back();
      const auto reach = arm.Reach(candidate, current.q, reach_rng);
      if (!reach.reachable()) continue;
      const View view{reach.q, f.world->CameraPose(reach.q), current.plan_length_s + kMoveSeconds};
      if (static_cast<int>(f.recorded.size()) < kRecordedViews) {
        sense(view);
      } else {
        f.next = view;
        have_next = true;
        break;
      }
    }
  }
  if (!have_next) {
    std::fprintf(stderr, "only %zu views reachable, %d needed\n", f.recorded.size(),
                 kRecordedViews + 1);
    std::abort();
  }

  f.pipeline->renderer().SetJoints(f.next.q);
  f.next_frame = f.sensor->Capture(f.next.T_W_C, sensor_rng);
  f.next_cloud = PerceptionCloud(f, f.next, f.next_frame);
  for (size_t i = 0; i < f.next_cloud.size(); ++i) {
    if (f.next_cloud.is_fruit[i]) f.next_fruit_W.push_back(f.next_cloud.points[i]);
  }
  f.next_tsdf = std::make_unique<nbv::mapping::TsdfMap>(f.pipeline->reconstruction().tsdf());
  f.next_tsdf->Integrate(f.next_fruit_W, f.next.T_W_C);
  f.next_surface = f.next_tsdf->ExtractSurface();
  return f;
}

// What the recorded state holds, on every benchmark's line.
void SetStateCounters(benchmark::State& state, const Fixture& f) {
  const harness::Reconstruction& r = f.pipeline->reconstruction();
  state.counters["views"] = static_cast<double>(f.recorded.size());
  state.counters["observed_cells"] = static_cast<double>(r.occupancy().NumObservedCells());
  state.counters["shapes"] = static_cast<double>(r.tracker().shapes().size());
}

// One noisy RGB-D frame of the next view as the trial's sensor produces it: the robot posed at
// the view's joints, colour and depth in one pass, and the scenario's noise (the paper profile:
// sines, blur, Gaussian, salt and pepper; no projector shadow). What a trial's render_ms
// measures. (render_bench.cc's BM_SensorFrame times the same capture from a free-flying view with
// the robot left at home.)
void BM_SensorCapture(benchmark::State& state) {
  Fixture& f = Get();
  nbv::Rng rng(1);
  for (auto _ : state) {
    f.pipeline->renderer().SetJoints(f.next.q);
    benchmark::DoNotOptimize(f.sensor->Capture(f.next.T_W_C, rng));
  }
  SetStateCounters(state, f);
}
BENCHMARK(BM_SensorCapture)->Unit(benchmark::kMillisecond);

// The fixture's scenario with the projector shadowing of the paper noise profile switched on (the
// profile leaves it off), with its own renderer and sensor; built on first use, never destroyed
// (as Get's fixture).
struct Shadowed {
  std::unique_ptr<nbv::sim::World> world;
  std::unique_ptr<nbv::sim::Renderer> renderer;
  std::unique_ptr<nbv::sim::RgbdSensor> sensor;
};

Shadowed& GetShadowed(const Fixture& f) {
  static Shadowed& s = *new Shadowed;
  if (s.world) return s;
  nbv::sim::Scenario scenario = f.world->scenario();
  scenario.config.noise.paper.shadowing.enabled = true;
  s.world = nbv::sim::World::Create(scenario);
  s.renderer = nbv::sim::Renderer::Create(*s.world);
  s.sensor = std::make_unique<nbv::sim::RgbdSensor>(*s.world, *s.renderer);
  return s;
}

// The same capture with the projector shadowing on: the projector's depth pass, 5 cm beside the
// camera, and the shadow test of every pixel against it come on top.
void BM_SensorCaptureWithShadowing(benchmark::State& state) {
  Fixture& f = Get();
  Shadowed& shadowed = GetShadowed(f);
  nbv::Rng rng(1);
  for (auto _ : state) {
    shadowed.renderer->SetJoints(f.next.q);
    benchmark::DoNotOptimize(shadowed.sensor->Capture(f.next.T_W_C, rng));
  }
  SetStateCounters(state, f);
}
BENCHMARK(BM_SensorCaptureWithShadowing)->Unit(benchmark::kMillisecond);

// From the next view's frame to its world-frame cloud: fruit mask (HSV), back-projection of the
// valid depth, self-filter at the view's joints. The part of a trial's mapping_ms before the maps.
void BM_PerceptionCloud(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) benchmark::DoNotOptimize(PerceptionCloud(f, f.next, f.next_frame));
  state.counters["points"] = static_cast<double>(f.next_cloud.size());
  state.counters["fruit_points"] = static_cast<double>(f.next_fruit_W.size());
}
BENCHMARK(BM_PerceptionCloud)->Unit(benchmark::kMillisecond);

// Inserting the next view's whole cloud (with its fruit flags, from the camera centre) into the
// recorded occupancy map, as Reconstruction::AddView does. The map is copied before each
// insertion with the timer paused; copying and freeing it are not timed. The assignment keeps the
// destination's insertion scratch (its visited-cell bitset and lists), so every timed insertion
// after the first reuses it, as a trial's map does from view to view.
void BM_OccupancyInsert(benchmark::State& state) {
  Fixture& f = Get();
  const nbv::mapping::OccupancyMap& recorded = f.pipeline->reconstruction().occupancy();
  nbv::mapping::OccupancyMap map;
  nbv::mapping::OccupancyInsertionSummary summary;
  for (auto _ : state) {
    state.PauseTiming();
    map = recorded;
    state.ResumeTiming();
    summary = map.Insert(f.next_cloud, f.next.T_W_C.translation());
  }
  SetStateCounters(state, f);
  state.counters["points"] = static_cast<double>(f.next_cloud.size());
  state.counters["free_cells"] = static_cast<double>(summary.num_free_cells);
  state.counters["hit_cells"] = static_cast<double>(summary.num_hit_cells);
  state.counters["new_cells"] = static_cast<double>(summary.num_new_cells);
}
BENCHMARK(BM_OccupancyInsert)->Unit(benchmark::kMillisecond);

// The insertion's sort of its update words (RadixSort48 of 48-bit Morton codes above 2 kind
// bits), on synthetic words of the benchmark frame's size: 1.4 million cells drawn uniformly from a
// 6 x 6 x 3 m box of 1 cm keys around the key space's centre, as a trial's box straddles it. The
// Morton codes are spread here because core/mapping's own are internal to it (lint_includes.sh).
// The words are copied back before each sort with the timer paused. Needs no scene.
void BM_RadixSortUpdateWords(benchmark::State& state) {
  const auto spread = [](std::uint64_t v) {
    std::uint64_t r = 0;
    for (int bit = 0; bit < 16; ++bit) r |= (v >> bit & 1) << (3 * bit);
    return r;
  };
  nbv::Rng rng(1);
  std::vector<std::uint64_t> words;
  for (int i = 0; i < 1400000; ++i) {
    const std::uint64_t x = 32768 - 300 + rng.UniformIndex(600);
    const std::uint64_t y = 32768 - 300 + rng.UniformIndex(600);
    const std::uint64_t z = 32768 - 150 + rng.UniformIndex(300);
    words.push_back((spread(x) | spread(y) << 1 | spread(z) << 2) << 2 | rng.UniformIndex(4));
  }
  std::vector<std::uint64_t> sorted, scratch;
  for (auto _ : state) {
    state.PauseTiming();
    sorted = words;
    state.ResumeTiming();
    nbv::RadixSort48(&sorted, &scratch, 2);
    benchmark::DoNotOptimize(sorted.data());
  }
  state.counters["words"] = static_cast<double>(words.size());
}
BENCHMARK(BM_RadixSortUpdateWords)->Unit(benchmark::kMillisecond);

// The motion planner's obstacles after the recorded views, built as a trial builds them after
// each view (its obstacles_ms): the map's occupied cells, the map collision checker over them
// (cells with too few occupied neighbours dropped, the 4x4x4 block index), and the cells the arm
// touches at the last view's joints cleared.
void BM_ObstacleSnapshot(benchmark::State& state) {
  Fixture& f = Get();
  harness::ArmMotion arm(*f.world, f.config.motion);
  const nbv::mapping::OccupancyMap& map = f.pipeline->reconstruction().occupancy();
  int cleared = 0;
  for (auto _ : state) {
    cleared = arm.SetOccupied(nbv::mapping::OccupiedVoxels(map), f.recorded.back().q);
  }
  SetStateCounters(state, f);
  state.counters["occupied_cells"] =
      static_cast<double>(map.CellKeys(nbv::mapping::CellState::kOccupied).size());
  state.counters["cleared"] = cleared;
}
BENCHMARK(BM_ObstacleSnapshot)->Unit(benchmark::kMillisecond);

// The statistical outlier filter Reconstruction::AddView runs on the next view's fruit points
// before the TSDF (a k-nearest-neighbour query per point), with the trial's default settings.
void BM_FruitOutlierFilter(benchmark::State& state) {
  Fixture& f = Get();
  const nbv::perception::StatisticalOutlierConfig config =
      harness::ReconstructionConfig{}.fruit_outlier_filter;
  size_t kept = 0;
  for (auto _ : state) {
    kept = nbv::perception::StatisticalOutlierFilter(f.next_fruit_W, config).size();
  }
  state.counters["fruit_points"] = static_cast<double>(f.next_fruit_W.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_FruitOutlierFilter)->Unit(benchmark::kMillisecond);

// Integrating the next view's fruit points into the recorded TSDF, as Reconstruction::AddView
// does (fruit points only). The TSDF is copied before each integration with the timer paused.
void BM_TsdfIntegrate(benchmark::State& state) {
  Fixture& f = Get();
  const nbv::mapping::TsdfMap& recorded = f.pipeline->reconstruction().tsdf();
  nbv::mapping::TsdfMap tsdf;
  nbv::mapping::TsdfIntegrationSummary summary;
  for (auto _ : state) {
    state.PauseTiming();
    tsdf = recorded;
    state.ResumeTiming();
    summary = tsdf.Integrate(f.next_fruit_W, f.next.T_W_C);
  }
  SetStateCounters(state, f);
  state.counters["fruit_points"] = static_cast<double>(f.next_fruit_W.size());
  state.counters["voxel_updates"] = static_cast<double>(summary.num_voxel_updates);
}
BENCHMARK(BM_TsdfIntegrate)->Unit(benchmark::kMillisecond);

// The surface extraction Reconstruction::AddView runs after the maps, on the recorded TSDF with
// the next view integrated.
void BM_SurfaceExtraction(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) benchmark::DoNotOptimize(f.next_tsdf->ExtractSurface());
  state.counters["surface_points"] = static_cast<double>(f.next_surface.size());
}
BENCHMARK(BM_SurfaceExtraction)->Unit(benchmark::kMillisecond);

// The shape-completion update of the next view, as Reconstruction::AddView runs it after the
// TSDF and the surface: the recorded tracker's UpdateActive on the next view's surface at the
// next view's plan length (clustering, association, fits of the active set, missing surfaces),
// then RefitInactive (the inactive shapes that are due). The tracker is copied before each update
// with the timer paused; surface extraction is timed apart (BM_SurfaceExtraction).
void BM_ShapeCompletion(benchmark::State& state) {
  Fixture& f = Get();
  const nbv::completion::ShapeTracker& recorded = f.pipeline->reconstruction().tracker();
  nbv::completion::ShapeTracker tracker(recorded.config());
  nbv::completion::ShapeTracker::UpdateSummary summary;
  for (auto _ : state) {
    state.PauseTiming();
    tracker = recorded;
    state.ResumeTiming();
    summary = tracker.UpdateActive(f.next_surface, f.next.plan_length_s);
    tracker.RefitInactive(&summary);
  }
  SetStateCounters(state, f);
  state.counters["surface_points"] = static_cast<double>(f.next_surface.size());
  state.counters["clusters"] = summary.clusters;
  state.counters["active"] = summary.active;
  state.counters["fitted"] = summary.fitted;
  state.counters["refit_inactive"] = summary.refit_inactive;
  state.counters["repeated"] = summary.repeated_fits;
}
BENCHMARK(BM_ShapeCompletion)->Unit(benchmark::kMillisecond);

// One Plan() call of a planner with the trial's default config (full sample counts, n_min from
// shape completion as the trial sets it) on the recorded state: the occupancy map, the tracked
// shapes, the camera at the latest recorded view and the recorded views as the past. The
// reachability callback accepts every candidate, so IK is excluded (bench/plan_bench.cc's
// BM_ReachWithValidity times one query). The Rng is seeded afresh in each iteration, so every
// iteration plans the same thing.
void PlanIteration(benchmark::State& state, planning::PlannerType type) {
  Fixture& f = Get();
  const harness::Reconstruction& r = f.pipeline->reconstruction();
  planning::PlannerConfig config = f.config.planner;
  config.type = type;
  config.nbvsc.n_min = f.config.reconstruction.completion.missing.min_missing;
  const std::unique_ptr<planning::ViewpointPlanner> planner = planning::MakePlanner(config);
  const nbv::sim::WorkspaceConfig& workspace = f.world->scenario().config.workspace;
  planning::PlanningInput input;
  input.map = &r.occupancy();
  input.shapes = &r.tracker().shapes();
  input.T_W_camera = f.recorded.back().T_W_C;
  input.past = f.past;
  input.workspace_W = Eigen::AlignedBox3d(workspace.min_m, workspace.max_m);
  // The trial's sampling box: the workspace's footprint, from the floor up (trial.cc).
  Eigen::Vector3d sampling_min = workspace.min_m;
  sampling_min.z() = std::min(sampling_min.z(), 0.0);
  input.sampling_box_W = Eigen::AlignedBox3d(sampling_min, workspace.max_m);
  input.reachable = [](const Pose&) { return true; };
  planning::PlanningOutput output;
  for (auto _ : state) {
    nbv::Rng rng(kPlannerSeed);
    output = planner->Plan(input, rng);
  }
  SetStateCounters(state, f);
  state.counters["sampled"] = output.sampled;
  state.counters["kept"] = output.kept;
  state.counters["ranked"] = static_cast<double>(output.ranked.size());
  state.SetLabel(std::string("branch ") + planning::BranchName(output.branch));
}

void BM_RvpPlanIteration(benchmark::State& state) {
  PlanIteration(state, planning::PlannerType::kRvp);
}
BENCHMARK(BM_RvpPlanIteration)->Unit(benchmark::kMillisecond);

void BM_NbvscPlanIteration(benchmark::State& state) {
  PlanIteration(state, planning::PlannerType::kNbvsc);
}
BENCHMARK(BM_NbvscPlanIteration)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
