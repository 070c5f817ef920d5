#include "experiments/harness/arm_motion.h"

#include <utility>

namespace nbv::harness {

const char* MoveOutcomeName(MoveOutcome outcome) {
  switch (outcome) {
    case MoveOutcome::kPlanned:
      return "planned";
    case MoveOutcome::kUnreachable:
      return "unreachable";
    case MoveOutcome::kPlanningFailed:
      return "planning_failed";
  }
  return "unknown";
}

ArmMotion::ArmMotion(const sim::World& world, const MotionConfig& config)
    : world_(&world),
      config_(config),
      limits_(motion::LimitsFor(world.robot(), config.timing)),
      reachability_(world.robot(), config.reachability),
      static_world_(std::make_unique<sim::RobotCollisionChecker>(world, config.static_collision)),
      validity_(world.robot()),
      executor_(std::make_unique<sim::TrajectoryExecutor>(world, config.execution)) {
  SetOccupied(VoxelSet());
}

void ArmMotion::SetOccupied(VoxelSet occupied) {
  map_ = std::make_unique<motion::MapCollisionChecker>(world_->robot(), std::move(occupied),
                                                       config_.map_collision);
  validity_ = motion::StateValidity(world_->robot());
  validity_.Add(static_world_.get());
  validity_.Add(map_.get());
}

int ArmMotion::SetOccupied(VoxelSet occupied, const Eigen::VectorXd& q_robot) {
  SetOccupied(std::move(occupied));
  return map_->ClearCellsTouching(q_robot);
}

motion::ReachabilityResult ArmMotion::Reach(const Pose& T_W_C, const Eigen::VectorXd& q_current,
                                            Rng& rng) const {
  return reachability_.Query(T_W_C, q_current, rng, &validity_);
}

MovePlan ArmMotion::PlanTo(const Pose& T_W_C, const Eigen::VectorXd& q_start, Rng& rng) const {
  return PlanTo(Reach(T_W_C, q_start, rng), q_start, rng);
}

MovePlan ArmMotion::PlanTo(motion::ReachabilityResult reach, const Eigen::VectorXd& q_start,
                           Rng& rng) const {
  if (!reach.reachable()) {
    MovePlan result;
    result.outcome = MoveOutcome::kUnreachable;
    result.reason = reach.reason;
    result.reach = std::move(reach);
    return result;
  }
  MovePlan result = PlanBetween(q_start, reach.q, rng.NextU64());
  result.reach = std::move(reach);
  return result;
}

MovePlan ArmMotion::PlanBetween(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                std::uint64_t seed) const {
  MovePlan result;
  result.plan = motion::PlanPath(validity_, q_start, q_goal, config_.planner, seed);
  if (!result.plan.solved()) {
    result.outcome = MoveOutcome::kPlanningFailed;
    result.reason =
        std::string(motion::PlanOutcomeName(result.plan.outcome)) + ": " + result.plan.message;
    return result;
  }
  result.outcome = MoveOutcome::kPlanned;
  result.trajectory = motion::Trajectory::FromPath(result.plan.path, limits_);
  return result;
}

sim::ExecutionResult ArmMotion::Execute(const motion::Trajectory& trajectory) const {
  return executor_->Execute(trajectory);
}

}  // namespace nbv::harness
