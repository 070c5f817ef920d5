// Closed-form UR IK, solution selection and the reachability query planners call for every
// candidate view. Inputs are precomputed; each iteration handles one pose.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/motion/reachability.h"
#include "core/motion/robot_model.h"
#include "core/motion/ur_ik.h"
#include "core/motion/ur_kinematics.h"

namespace nbv::motion {
namespace {

constexpr int kPoses = 1024;
const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

UrJoints RandomArmJoints(Rng& rng) {
  const UrJointLimits limits = UrJointLimits::Ur5e();
  UrJoints q;
  for (size_t j = 0; j < 6; ++j) q[j] = rng.Uniform(limits.lower[j], limits.upper[j]);
  return q;
}

Eigen::VectorXd RandomJoints(const RobotModel& robot, Rng& rng) {
  Eigen::VectorXd q(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    q[i] = rng.Uniform(robot.lower_limit(i), robot.upper_limit(i));
  }
  return q;
}

void BM_UrIk(benchmark::State& state) {
  const DhParameters dh = DhParameters::Ur5e();
  Rng rng(1);
  std::vector<Pose> poses;
  for (int i = 0; i < kPoses; ++i) poses.push_back(UrForwardKinematics(dh, RandomArmJoints(rng)));
  size_t i = 0;
  int solutions = 0;
  for (auto _ : state) {
    const UrIkSolutions s = SolveUrIk(dh, poses[i++ % poses.size()]);
    solutions += s.size();
    benchmark::DoNotOptimize(s);
  }
  state.counters["solutions_per_call"] =
      benchmark::Counter(solutions / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_UrIk);

void BM_SelectNearestUrSolution(benchmark::State& state) {
  const DhParameters dh = DhParameters::Ur5e();
  const UrJointLimits limits = UrJointLimits::Ur5e();
  Rng rng(2);
  std::vector<UrIkSolutions> solutions;
  std::vector<UrJoints> currents;
  for (int i = 0; i < kPoses; ++i) {
    solutions.push_back(SolveUrIk(dh, UrForwardKinematics(dh, RandomArmJoints(rng))));
    currents.push_back(RandomArmJoints(rng));
  }
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % solutions.size();
    benchmark::DoNotOptimize(SelectNearestUrSolution(solutions[k], limits, currents[k]));
  }
}
BENCHMARK(BM_SelectNearestUrSolution);

// Camera poses from the forward kinematics at random joints (all reachable), queried from other
// random joints.
void QueryBenchmark(benchmark::State& state, const std::string& mount_urdf, bool reachable_poses) {
  const RobotModel robot = RobotModel::Load(kModels + mount_urdf, kModels + "ur5e.urdf");
  const Reachability reachability(robot);
  const int camera = robot.LinkIndex("camera_optical");
  Rng rng(3);
  std::vector<Pose> poses;
  std::vector<Eigen::VectorXd> currents;
  for (int i = 0; i < kPoses; ++i) {
    Pose T_W_C = robot.LinkPose(RandomJoints(robot, rng), camera);
    if (!reachable_poses) T_W_C.translation() += Eigen::Vector3d(4.0, 0.0, 0.0);
    poses.push_back(T_W_C);
    currents.push_back(RandomJoints(robot, rng));
  }
  size_t i = 0;
  int reachable = 0;
  for (auto _ : state) {
    const size_t k = i++ % poses.size();
    const ReachabilityResult result = reachability.Query(poses[k], currents[k], rng);
    reachable += result.reachable();
    benchmark::DoNotOptimize(result);
  }
  state.counters["reachable_fraction"] =
      benchmark::Counter(reachable / static_cast<double>(state.iterations()));
}

void BM_ReachabilityStatic(benchmark::State& state) {
  QueryBenchmark(state, "static_mount.urdf", true);
}
BENCHMARK(BM_ReachabilityStatic);

void BM_ReachabilityRetractable(benchmark::State& state) {
  QueryBenchmark(state, "retractable_mount.urdf", true);
}
BENCHMARK(BM_ReachabilityRetractable);

// Poses 4 m out of reach: every mount candidate is solved and fails (the worst case).
void BM_ReachabilityRetractableUnreachable(benchmark::State& state) {
  QueryBenchmark(state, "retractable_mount.urdf", false);
}
BENCHMARK(BM_ReachabilityRetractableUnreachable);

}  // namespace
}  // namespace nbv::motion

BENCHMARK_MAIN();
