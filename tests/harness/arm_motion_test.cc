// ArmMotion with the IK already solved: the move goes to the solution it is given.
#include "experiments/harness/arm_motion.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/common/rng.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace nbv::harness {
namespace {

// Scenario 2 mounts the arm on a gantry: IK draws mount positions from the Rng, so two solves of
// one pose with different Rng states can give different joint vectors.
std::unique_ptr<sim::World> Scenario2World() {
  return sim::World::Create(
      sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario2.yaml"));
}

TEST(ArmMotionTest, PlanToASolvedGoalEndsAtThatGoalWithoutSolvingAgain) {
  const std::unique_ptr<sim::World> world = Scenario2World();
  const ArmMotion arm(*world, MotionConfig());
  const Eigen::VectorXd q0 = world->HomeJoints();
  Pose T_W_C = world->CameraPose(q0);
  T_W_C.translation() += Eigen::Vector3d(0.1, -0.1, 0.05);
  Rng filter_rng(1);
  const motion::ReachabilityResult reach = arm.Reach(T_W_C, q0, filter_rng);
  ASSERT_TRUE(reach.reachable()) << reach.reason;
  Rng motion_rng(2);
  const MovePlan move = arm.PlanTo(reach, q0, motion_rng);
  ASSERT_TRUE(move.planned()) << move.reason;
  EXPECT_EQ(move.reach.q, reach.q) << "the move must keep the given solution";
  ASSERT_FALSE(move.plan.path.empty());
  EXPECT_EQ(move.plan.path.back(), reach.q) << "the path must end at the given solution";
  EXPECT_EQ(move.plan.path.front(), q0);
}

TEST(ArmMotionTest, PlanToAnUnreachableResultStaysUnreachableWithItsReason) {
  const std::unique_ptr<sim::World> world = Scenario2World();
  const ArmMotion arm(*world, MotionConfig());
  const Eigen::VectorXd q0 = world->HomeJoints();
  Pose T_W_C = world->CameraPose(q0);
  T_W_C.translation() += Eigen::Vector3d(0.0, 0.0, 5.0);  // far above anything the arm reaches
  Rng rng(1);
  const motion::ReachabilityResult reach = arm.Reach(T_W_C, q0, rng);
  ASSERT_FALSE(reach.reachable());
  const MovePlan move = arm.PlanTo(reach, q0, rng);
  EXPECT_EQ(move.outcome, MoveOutcome::kUnreachable);
  EXPECT_EQ(move.reason, reach.reason);
  EXPECT_EQ(move.trajectory.duration_s(), 0.0) << "no trajectory";
}

}  // namespace
}  // namespace nbv::harness
