// Rendering cost per frame, single-threaded llvmpipe, 640x480: the sensor's capture as the
// scenario configures it (the paper noise profile: colour + depth in one pass, then the noise),
// the colour + depth pass with the projector depth pass of the shadow model (the stereo profile's
// shadowing), and each pass alone. Labels (evaluation only) are measured separately.
#include <benchmark/benchmark.h>

#include <cmath>

#include <map>
#include <memory>
#include <string>

#include "core/common/rng.h"
#include "sim/renderer.h"
#include "sim/rgbd_sensor.h"
#include "sim/scenario.h"
#include "sim/sensor_noise.h"
#include "sim/world.h"

namespace {

using nbv::sim::LoadScenario;

struct Fixture {
  std::unique_ptr<nbv::sim::World> world;
  std::unique_ptr<nbv::sim::Renderer> renderer;
};

Fixture& Get(const std::string& scenario_file) {
  // Never destroyed: with two scenarios' renderers, destroying them from the exit handlers
  // crashed in OSMesaMakeCurrent (Mesa's own exit-time cleanup, registered after this map was
  // made, apparently runs first).
  static auto* const fixtures = new std::map<std::string, Fixture>();
  Fixture& f = (*fixtures)[scenario_file];
  if (!f.world) {
    f.world =
        nbv::sim::World::Create(LoadScenario(std::string(NBV_SOURCE_DIR) + "/" + scenario_file));
    f.renderer = nbv::sim::Renderer::Create(*f.world);
  }
  return f;
}

// A view of the plants from the side, typical of what planners choose (the home view of the
// gantry looks at the floor).
nbv::Pose SideView(const nbv::sim::World& world) {
  const auto& plants = world.scenario().config.plants;
  const Eigen::Vector3d target = plants.front().position_m + Eigen::Vector3d(0, 0, 0.4);
  return nbv::sim::LookAt(target + Eigen::Vector3d(0.55, -0.35, 0.2), target);
}

void BM_SensorFrame(benchmark::State& state, const std::string& scenario_file) {
  Fixture& f = Get(scenario_file);
  nbv::sim::RgbdSensor sensor(*f.world, *f.renderer);
  nbv::Rng rng(1);
  const nbv::Pose T_W_C = SideView(*f.world);
  for (auto _ : state) benchmark::DoNotOptimize(sensor.Capture(T_W_C, rng));
  state.SetLabel(f.renderer->Description().substr(0, 32));
}

// The rendering the sensor needs per view: colour + depth in one pass, then the projector depth.
void BM_RenderPasses(benchmark::State& state, const std::string& scenario_file) {
  Fixture& f = Get(scenario_file);
  const nbv::Pose T_W_C = SideView(*f.world);
  nbv::sim::RgbdSensor sensor(*f.world, *f.renderer);
  const auto k = sensor.intrinsics();
  const auto projector = sensor.projector_intrinsics();
  const nbv::Pose T_W_P =
      T_W_C * Eigen::Translation3d(f.world->scenario().config.noise.shadowing().baseline_m, 0, 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.renderer->Render(T_W_C, k));
    benchmark::DoNotOptimize(f.renderer->RenderDepth(T_W_P, projector));
  }
}

void BM_ColorDepthPass(benchmark::State& state, const std::string& scenario_file) {
  Fixture& f = Get(scenario_file);
  const nbv::Pose T_W_C = SideView(*f.world);
  const auto k = f.world->CameraIntrinsics();
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer->Render(T_W_C, k));
}

void BM_DepthPass(benchmark::State& state, const std::string& scenario_file) {
  Fixture& f = Get(scenario_file);
  const nbv::Pose T_W_C = SideView(*f.world);
  const int width = static_cast<int>(state.range(0));
  const auto k = nbv::Intrinsics::FromHorizontalFov(width, width * 3 / 4, 80.0 * M_PI / 180.0);
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer->RenderDepth(T_W_C, k));
}

void BM_LabelPass(benchmark::State& state, const std::string& scenario_file) {
  Fixture& f = Get(scenario_file);
  const nbv::Pose T_W_C = SideView(*f.world);
  const auto k = f.world->CameraIntrinsics();
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer->RenderLabels(T_W_C, k));
}

// The noise model of the scenario alone on a rendered frame.
void BM_SensorNoise(benchmark::State& state, const std::string& scenario_file) {
  Fixture& f = Get(scenario_file);
  const nbv::Pose T_W_C = SideView(*f.world);
  const auto k = f.world->CameraIntrinsics();
  const auto& c = f.world->scenario().config;
  const auto projector = nbv::Intrinsics::FromHorizontalFov(
      k.width, k.height, c.noise.shadowing().projector_hfov_deg * M_PI / 180.0);
  const nbv::DepthImage depth = f.renderer->RenderDepth(T_W_C, k);
  const nbv::DepthImage projector_depth = f.renderer->RenderDepth(
      T_W_C * Eigen::Translation3d(c.noise.shadowing().baseline_m, 0, 0), projector);
  nbv::Rng rng(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(nbv::sim::ApplySensorNoise(c.noise, k, projector, depth,
                                                        &projector_depth, 0.15, 3.0, 0, rng));
  }
}

BENCHMARK_CAPTURE(BM_SensorNoise, scenario3, std::string("scenarios/scenario3.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SensorFrame, scenario1, std::string("scenarios/scenario1.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SensorFrame, scenario3, std::string("scenarios/scenario3.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderPasses, scenario1, std::string("scenarios/scenario1.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderPasses, scenario3, std::string("scenarios/scenario3.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ColorDepthPass, scenario3, std::string("scenarios/scenario3.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DepthPass, scenario3, std::string("scenarios/scenario3.yaml"))
    ->Arg(640)
    ->Arg(320)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LabelPass, scenario3, std::string("scenarios/scenario3.yaml"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
