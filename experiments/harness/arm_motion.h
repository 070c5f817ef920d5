#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/common/rng.h"
#include "core/geometry/pose.h"
#include "core/geometry/voxel_set.h"
#include "core/motion/map_collision.h"
#include "core/motion/path_planner.h"
#include "core/motion/reachability.h"
#include "core/motion/trajectory.h"
#include "core/motion/validity.h"
#include "sim/execution.h"
#include "sim/robot_collision.h"
#include "sim/world.h"

namespace nbv::harness {

// Everything about moving the arm, one field list.
struct MotionConfig {
  motion::ReachabilityConfig reachability;
  motion::PathPlannerConfig planner;
  motion::TrajectoryConfig timing;
  motion::MapCollisionConfig map_collision;
  sim::RobotCollisionConfig static_collision;
  sim::ExecutionConfig execution;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("reachability", &reachability);
    a->Visit("planner", &planner);
    a->Visit("timing", &timing);
    a->Visit("map_collision", &map_collision);
    a->Visit("static_collision", &static_collision);
    a->Visit("execution", &execution);
  }
};

enum class MoveOutcome {
  kPlanned,         // a timed trajectory to the goal exists
  kUnreachable,     // no valid IK solution for the camera pose
  kPlanningFailed,  // IK found a goal, the planner found no path (see plan.outcome)
};
const char* MoveOutcomeName(MoveOutcome outcome);

struct MovePlan {
  MoveOutcome outcome = MoveOutcome::kUnreachable;
  std::string reason;  // empty when planned
  motion::ReachabilityResult reach;
  motion::PlanResult plan;
  motion::Trajectory trajectory;  // empty unless planned
  bool planned() const { return outcome == MoveOutcome::kPlanned; }
};

// The arm of one world: IK, validity (joint limits, the known static world, the perceived
// occupied cells), planning, time parameterisation and execution against the true plants,
// composed. Not thread-safe (the MuJoCo-backed parts own one mjData each). The world must
// outlive it.
class ArmMotion {
 public:
  ArmMotion(const sim::World& world, const MotionConfig& config);

  // Replaces the perceived obstacles with a new snapshot of occupied cells (empty: none).
  void SetOccupied(VoxelSet occupied);
  // The same, without the cells the robot at q_robot touches (MapCollisionChecker::
  // ClearCellsTouching); returns how many were dropped.
  int SetOccupied(VoxelSet occupied, const Eigen::VectorXd& q_robot);

  // Valid joints that put the camera at T_W_C, nearest to q_current.
  motion::ReachabilityResult Reach(const Pose& T_W_C, const Eigen::VectorXd& q_current,
                                   Rng& rng) const;
  // IK, then a path from q_start to the IK goal, then its trajectory. The planner's seed is
  // drawn from rng after the IK candidates.
  MovePlan PlanTo(const Pose& T_W_C, const Eigen::VectorXd& q_start, Rng& rng) const;
  // The same with the IK already solved (a Reach from q_start against the current obstacles):
  // unreachable stays unreachable, a reachable goal gets its path; the planner's seed is drawn
  // from rng.
  MovePlan PlanTo(motion::ReachabilityResult reach, const Eigen::VectorXd& q_start, Rng& rng) const;
  // A path between two joint vectors and its trajectory (no IK).
  MovePlan PlanBetween(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                       std::uint64_t seed) const;
  // Plays the trajectory against the true plants (contacts are counted, nothing stops).
  sim::ExecutionResult Execute(const motion::Trajectory& trajectory) const;

  const motion::StateValidity& validity() const { return validity_; }
  const motion::Reachability& reachability() const { return reachability_; }
  const sim::RobotCollisionChecker& static_world() const { return *static_world_; }
  const MotionConfig& config() const { return config_; }

 private:
  const sim::World* world_;
  MotionConfig config_;
  motion::MotionLimits limits_;
  motion::Reachability reachability_;
  std::unique_ptr<sim::RobotCollisionChecker> static_world_;
  std::unique_ptr<motion::MapCollisionChecker> map_;
  motion::StateValidity validity_;
  std::unique_ptr<sim::TrajectoryExecutor> executor_;
};

}  // namespace nbv::harness
