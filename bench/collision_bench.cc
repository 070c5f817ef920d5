// Cost of one static-world validity check (what the OMPL planner calls thousands of times per
// query) and of executing a trajectory with plant-contact counting, single-threaded.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/geometry/voxel_set.h"
#include "core/motion/map_collision.h"
#include "core/motion/trajectory.h"
#include "core/motion/validity.h"
#include "sim/execution.h"
#include "sim/robot_collision.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace {

nbv::sim::World& Get(const std::string& scenario_file) {
  static std::map<std::string, std::unique_ptr<nbv::sim::World>> worlds;
  auto& w = worlds[scenario_file];
  if (!w) {
    w = nbv::sim::World::Create(
        nbv::sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/" + scenario_file));
  }
  return *w;
}

// Uniformly random configurations within the joint limits (about half of them collide).
void BM_StaticWorldCheck(benchmark::State& state, const std::string& scenario_file) {
  const nbv::sim::World& world = Get(scenario_file);
  const nbv::sim::RobotCollisionChecker checker(world);
  const auto& robot = world.robot();
  nbv::Rng rng(1);
  std::vector<Eigen::VectorXd> qs(1024, Eigen::VectorXd(robot.num_dofs()));
  for (auto& q : qs) {
    for (int j = 0; j < robot.num_dofs(); ++j) {
      q[j] = rng.Uniform(robot.lower_limit(j), robot.upper_limit(j));
    }
  }
  size_t i = 0, colliding = 0;
  for (auto _ : state) {
    const bool hit = checker.InCollision(qs[i++ % qs.size()]);
    colliding += hit;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["colliding"] = static_cast<double>(colliding) / static_cast<double>(i);
}
BENCHMARK_CAPTURE(BM_StaticWorldCheck, scenario1, "scenarios/scenario1.yaml")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StaticWorldCheck, scenario3, "scenarios/scenario3.yaml")
    ->Unit(benchmark::kMicrosecond);

// One validity check as the motion planner makes it: the joint limits, the static world, then the
// occupancy map (here the cells of every fruit's true surface, 1 cm), for joint values within 0.6
// rad of home, where the arm works among the plants. Arg 0: each checker from q alone (each
// computes the robot's link poses); arg 1: StateValidity::IsValid, which computes them once and
// hands them to both checkers (CollisionChecker::InCollisionAt).
void BM_ValidityCheck(benchmark::State& state, const std::string& scenario_file) {
  const nbv::sim::World& world = Get(scenario_file);
  const auto& robot = world.robot();
  const nbv::sim::RobotCollisionChecker static_world(world);
  std::vector<Eigen::Vector3i> cells;
  for (const nbv::sim::Fruit* fruit : world.fruits()) {
    for (const Eigen::Vector3d& p : fruit->surface_samples_W) {
      cells.push_back((p / 0.01).array().floor().cast<int>().matrix());
    }
  }
  const nbv::motion::MapCollisionChecker map(robot, nbv::VoxelSet::FromCells(0.01, cells));
  nbv::motion::StateValidity validity(robot);
  validity.Add(&static_world);
  validity.Add(&map);
  nbv::Rng rng(1);
  const Eigen::VectorXd home = world.HomeJoints();
  std::vector<Eigen::VectorXd> qs(1024, home);
  for (auto& q : qs) {
    for (int j = 0; j < robot.num_dofs(); ++j) {
      q[j] =
          std::clamp(home[j] + rng.Uniform(-0.6, 0.6), robot.lower_limit(j), robot.upper_limit(j));
    }
  }
  const bool shared = state.range(0) == 1;
  size_t i = 0, valid = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = qs[i++ % qs.size()];
    const bool ok =
        shared ? validity.IsValid(q)
               : validity.WithinLimits(q) && !static_world.InCollision(q) && !map.InCollision(q);
    valid += ok;
    benchmark::DoNotOptimize(ok);
  }
  state.counters["valid"] = static_cast<double>(valid) / static_cast<double>(i);
}
BENCHMARK_CAPTURE(BM_ValidityCheck, scenario1, "scenarios/scenario1.yaml")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ValidityCheck, scenario3, "scenarios/scenario3.yaml")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

// The robot's velocity limits and pi rad/s^2 (or m/s^2) of acceleration for every dof.
nbv::motion::MotionLimits PlaybackLimits(const nbv::motion::RobotModel& robot) {
  nbv::motion::MotionLimits limits{Eigen::VectorXd(robot.num_dofs()),
                                   Eigen::VectorXd(robot.num_dofs())};
  for (int j = 0; j < robot.num_dofs(); ++j) {
    limits.velocity[j] = robot.velocity_limit(j);
    limits.acceleration[j] = M_PI;
  }
  return limits;
}

// Times the playback of `trajectory`, with its samples, contact events and duration as counters.
void TimePlayback(benchmark::State& state, const nbv::sim::TrajectoryExecutor& executor,
                  const nbv::motion::Trajectory& trajectory) {
  nbv::sim::ExecutionResult result;
  for (auto _ : state) result = executor.Execute(trajectory);
  state.counters["samples"] = result.samples;
  state.counters["contacts"] = result.contact_events;
  state.counters["duration_s"] = result.duration_s;
}

// Home to a view among the plants and back: every joint of the arm moves.
void BM_ExecuteTrajectory(benchmark::State& state, const std::string& scenario_file) {
  const nbv::sim::World& world = Get(scenario_file);
  const nbv::sim::TrajectoryExecutor executor(world);
  const Eigen::VectorXd home = world.HomeJoints();
  Eigen::VectorXd view = home;
  view.tail<6>() += Eigen::Matrix<double, 6, 1>(1.2, 0.5, 0.6, -0.4, 0.8, 1.0);
  const auto& robot = world.robot();
  const nbv::motion::MotionLimits limits = PlaybackLimits(robot);
  TimePlayback(state, executor, nbv::motion::Trajectory::FromPath({home, view, home}, limits));
}
BENCHMARK_CAPTURE(BM_ExecuteTrajectory, scenario1, "scenarios/scenario1.yaml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ExecuteTrajectory, scenario3, "scenarios/scenario3.yaml")
    ->Unit(benchmark::kMillisecond);

// Through the canopy: of 64 seeded random views (the arm's joints within 1.2 rad of home, any
// gantry position), the home -> view -> home trajectory with the most contact events.
// BM_ExecuteTrajectory's path touches no plant; here the arm's geoms reach leaves and stems, so the
// narrowphase of touching pairs (MuJoCo's penetration depth) is part of what is timed, as in a
// trial that pushes into the plants.
void BM_ExecuteTrajectoryThroughCanopy(benchmark::State& state, const std::string& scenario_file) {
  const nbv::sim::World& world = Get(scenario_file);
  const nbv::sim::TrajectoryExecutor executor(world);
  const auto& robot = world.robot();
  const Eigen::VectorXd home = world.HomeJoints();
  const nbv::motion::MotionLimits limits = PlaybackLimits(robot);
  nbv::Rng rng(3);
  nbv::motion::Trajectory trajectory;
  int most = -1;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd view = home;
    for (int j = 0; j < robot.num_dofs(); ++j) {
      view[j] = j < robot.num_dofs() - 6 ? rng.Uniform(robot.lower_limit(j), robot.upper_limit(j))
                                         : std::clamp(home[j] + rng.Uniform(-1.2, 1.2),
                                                      robot.lower_limit(j), robot.upper_limit(j));
    }
    auto candidate = nbv::motion::Trajectory::FromPath({home, view, home}, limits);
    const int events = executor.Execute(candidate).contact_events;
    if (events > most) {
      most = events;
      trajectory = std::move(candidate);
    }
  }
  TimePlayback(state, executor, trajectory);
}
BENCHMARK_CAPTURE(BM_ExecuteTrajectoryThroughCanopy, scenario3, "scenarios/scenario3.yaml")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
