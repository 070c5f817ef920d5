#include "experiments/harness/commands/cli_options.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "core/common/rng.h"
#include "core/common/timer.h"
#include "core/config/yaml_archive.h"
#include "core/motion/ur_ik.h"
#include "experiments/harness/arm_motion.h"
#include "experiments/harness/format.h"
#include "experiments/harness/image_io.h"
#include "sim/renderer.h"
#include "sim/scenario.h"

// nbvsc move: inverse kinematics, a planned path and its execution to one camera pose.

namespace nbv::harness::cli {
namespace {

namespace fs = std::filesystem;

const char* kMoveHelp =
    "Usage: nbvsc move --scenario FILE --camera-pose x,y,z,qw,qx,qy,qz [--from q1,q2,...]\n"
    "                  [--config FILE] [--seed N] [--set key=value]... --out DIR\n"
    "\n"
    "Moves the arm from --from (default: the scenario's home) to the camera (optical frame) pose:\n"
    "prints the IK solutions at the chosen mount position with their validity, plans a path in\n"
    "joint space against the known static world (no perceived map: the plants are unknown),\n"
    "time-parameterises it, plays it against the true plants and prints its duration, joint-space\n"
    "length and contacts. Writes DIR/overview.png: the scene at the start (left) and the goal\n"
    "(right). Exit code 3 when the pose is unreachable or no path is found.\n"
    "Options:\n"
    "  --scenario FILE     scenario YAML\n"
    "  --camera-pose LIST  position (m) and unit quaternion (w, x, y, z) of the camera in the "
    "world\n"
    "  --from LIST         start joints in the robot's order (mount joints first)\n"
    "  --config FILE       motion settings (keys reachability, planner, timing, map_collision,\n"
    "                      static_collision, execution; absent keys keep the defaults)\n"
    "  --seed N            seed of the mount candidates and the planner (default 0)\n"
    "  --set key=value     override a scenario key\n"
    "  --out DIR           output directory (created)\n";

Pose ParseCameraPose(const std::string& text) {
  const std::vector<double> values = ParseNumberList(text, "--camera-pose");
  if (values.size() != 7) {
    throw UsageError("--camera-pose: expected 7 values x,y,z,qw,qx,qy,qz, got " +
                     std::to_string(values.size()));
  }
  for (const double v : values) {
    if (!std::isfinite(v)) throw UsageError("--camera-pose: values must be finite");
  }
  const Eigen::Quaterniond q(values[3], values[4], values[5], values[6]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    throw UsageError("--camera-pose: the quaternion must have unit length (got " +
                     Fixed(q.norm(), 6) + ")");
  }
  return MakePose(Eigen::Vector3d(values[0], values[1], values[2]), q.normalized());
}

std::string JointsText(const Eigen::VectorXd& q) {
  std::string text;
  for (int i = 0; i < q.size(); ++i) text += (i ? "," : "") + Fixed(q[i], 4);
  return text;
}

// Two pictures side by side.
RgbImage SideBySide(const RgbImage& left, const RgbImage& right) {
  RgbImage out(left.width() + right.width(), std::max(left.height(), right.height()), 3);
  for (int v = 0; v < left.height(); ++v)
    for (int u = 0; u < left.width(); ++u)
      for (int k = 0; k < 3; ++k) out.at(u, v, k) = left.at(u, v, k);
  for (int v = 0; v < right.height(); ++v)
    for (int u = 0; u < right.width(); ++u)
      for (int k = 0; k < 3; ++k) out.at(left.width() + u, v, k) = right.at(u, v, k);
  return out;
}

}  // namespace

int RunMove(const std::vector<std::string>& args, std::ostream& out, std::ostream&) {
  const Options options =
      ParseOptions(args, 1, {"scenario", "camera-pose", "from", "config", "seed", "out"});
  if (options.help) {
    out << kMoveHelp;
    return 0;
  }
  NoPositional(options);
  const std::string scenario_path = Require(options, "scenario");
  const Pose T_W_C = ParseCameraPose(Require(options, "camera-pose"));
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed =
      options.values.count("seed") ? ParseSeed(options.values.at("seed")) : 0;
  const sim::Scenario scenario = sim::LoadScenario(scenario_path, options.overrides);
  const MotionConfig config = options.values.count("config")
                                  ? config::LoadYamlFile<MotionConfig>(options.values.at("config"))
                                  : MotionConfig{};
  const auto world = sim::World::Create(scenario);
  const Eigen::VectorXd q_start = options.values.count("from")
                                      ? ParseJoints(options.values.at("from"), *world, "--from")
                                      : world->HomeJoints();
  CreateOutputDir(out_dir);

  const ArmMotion arm(*world, config);
  const motion::StateValidity& validity = arm.validity();
  const motion::RobotModel& robot = world->robot();
  const std::string start_reason = validity.Reason(q_start);
  out << "start joints " << JointsText(q_start) << ": "
      << (start_reason.empty() ? "valid" : start_reason) << "\n";
  const Eigen::Vector3d p = T_W_C.translation();
  out << "goal camera position " << Fixed(p.x(), 3) << ", " << Fixed(p.y(), 3) << ", "
      << Fixed(p.z(), 3) << " m\n";

  Rng rng(DeriveSeed(seed, "move"));
  Stopwatch stopwatch;
  const MovePlan plan = arm.PlanTo(T_W_C, q_start, rng);
  const double plan_ms = stopwatch.ElapsedMs();

  // The IK solutions at the chosen mount position (the static mount has only one).
  const motion::Reachability& reach = arm.reachability();
  const int mount_dofs = reach.num_mount_dofs();
  if (plan.reach.reachable() || mount_dofs == 0) {
    const Eigen::VectorXd mount_q =
        plan.reach.reachable() ? Eigen::VectorXd(plan.reach.q.head(mount_dofs)) : Eigen::VectorXd();
    const Pose T06 = reach.BasePose(mount_q).inverse() * T_W_C * reach.T_tool0_C().inverse();
    const motion::UrIkSolutions solutions =
        motion::SolveUrIk(motion::DhParameters::Ur5e(), T06, q_start[q_start.size() - 1]);
    out << "IK: " << solutions.size() << " solutions";
    if (mount_dofs > 0) out << " with the mount at " << JointsText(mount_q);
    out << "\n";
    for (const motion::UrJoints& arm_q : solutions) {
      Eigen::VectorXd q(robot.num_dofs());
      q.head(mount_dofs) = mount_q;
      for (int j = 0; j < 6; ++j) q[mount_dofs + j] = arm_q[j];
      const std::string reason = validity.Reason(q);
      out << "  " << JointsText(q.tail(6)) << "  " << (reason.empty() ? "valid" : reason) << "\n";
    }
  }
  if (plan.reach.reachable()) {
    out << "chosen goal joints " << JointsText(plan.reach.q) << " (" << plan.reach.candidates
        << " mount candidate(s), " << plan.reach.solutions << " solution(s) in limits)\n";
  }

  const ArmMotion* arm_ptr = &arm;
  Eigen::VectorXd q_goal = q_start;
  int code = 0;
  if (!plan.planned()) {
    out << "no motion: " << MoveOutcomeName(plan.outcome) << ": " << plan.reason << "\n";
    code = 3;
  } else {
    double length = 0.0;
    for (size_t i = 1; i < plan.plan.path.size(); ++i)
      length += (plan.plan.path[i] - plan.plan.path[i - 1]).norm();
    out << "plan: " << plan.plan.path.size() << " waypoints, joint-space length "
        << Fixed(length, 3) << ", " << plan.plan.validity_checks << " validity checks, planning "
        << Fixed(plan.plan.planning_time_s * 1e3, 1) << " ms (IK + planning " << Fixed(plan_ms, 1)
        << " ms)\n";
    out << "trajectory: " << Fixed(plan.trajectory.duration_s(), 3) << " s\n";
    const sim::ExecutionResult executed = arm_ptr->Execute(plan.trajectory);
    out << "execution: " << executed.contact_events << " plant contacts (" << executed.leaf_events
        << " leaf, " << executed.stem_events << " stem, " << executed.fruit_events << " fruit), "
        << executed.samples << " samples\n";
    q_goal = executed.final_joints;
  }

  auto renderer = sim::Renderer::Create(*world);
  const Intrinsics overview_k = Intrinsics::FromHorizontalFov(800, 600, 60.0 * M_PI / 180.0);
  renderer->SetJoints(q_start);
  const RgbImage start_image = renderer->Render(world->OverviewCameraPose(), overview_k).rgb;
  renderer->SetJoints(q_goal);
  const RgbImage goal_image = renderer->Render(world->OverviewCameraPose(), overview_k).rgb;
  WritePngRgb((fs::path(out_dir) / "overview.png").string(), SideBySide(start_image, goal_image));
  out << "wrote " << out_dir << "/overview.png (start left, goal right)\n";
  return code;
}

}  // namespace nbv::harness::cli
