// The retractable gantry arm of scenario 3 against the views a planner asks for around its 12
// plants. Kinematics only (no collision checking): the scenario is loaded, no World is built.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/motion/reachability.h"
#include "core/motion/robot_model.h"
#include "core/motion/ur_ik.h"
#include "core/motion/ur_kinematics.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace nbv::sim {
namespace {

struct View {
  std::string plant;
  Eigen::Vector3d eye_W;
  Eigen::Vector3d target_W;
};

class ReachabilityScenarioTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ =
        new Scenario(LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario3.yaml"));
    robot_ = new motion::RobotModel(
        motion::RobotModel::Load(scenario_->mount_urdf_path, scenario_->arm_urdf_path));
  }
  static void TearDownTestSuite() {
    delete robot_;
    delete scenario_;
  }

  // Views of every plant's upper part (70 % of its height): 8 azimuths x 2 distances (0.4,
  // 0.5 m) x 2 elevations (level, 30 degrees from above).
  static std::vector<View> PlantViews() {
    std::vector<View> views;
    for (size_t i = 0; i < scenario_->config.plants.size(); ++i) {
      const PlantPlacement& plant = scenario_->config.plants[i];
      const double height_m = scenario_->plant_templates[i].height_m;
      const Eigen::Vector3d target = plant.position_m + Eigen::Vector3d(0, 0, 0.7 * height_m);
      for (int a = 0; a < 8; ++a) {
        const double azimuth = a * M_PI / 4;
        for (double distance : {0.4, 0.5}) {
          for (double elevation : {0.0, M_PI / 6}) {
            const Eigen::Vector3d direction(std::cos(azimuth) * std::cos(elevation),
                                            std::sin(azimuth) * std::cos(elevation),
                                            std::sin(elevation));
            views.push_back({plant.name, target + distance * direction, target});
          }
        }
      }
    }
    return views;
  }

  // Whether any gantry position on a 5 cm grid over the joint ranges gives an IK solution.
  static bool ReachableFromAnyGantryPosition(const motion::Reachability& reachability,
                                             const Pose& T_W_C) {
    const Pose T_W_tool0 = T_W_C * reachability.T_tool0_C().inverse(Eigen::Isometry);
    const int steps[3] = {40, 40, 10};
    Eigen::Vector3d s;
    for (int i = 0; i <= steps[0]; ++i) {
      for (int j = 0; j <= steps[1]; ++j) {
        for (int k = 0; k <= steps[2]; ++k) {
          const int index[3] = {i, j, k};
          for (int d = 0; d < 3; ++d) {
            s[d] = robot_->lower_limit(d) +
                   (robot_->upper_limit(d) - robot_->lower_limit(d)) * index[d] / steps[d];
          }
          const Pose T06 = reachability.BasePose(s).inverse(Eigen::Isometry) * T_W_tool0;
          if (!motion::SolveUrIk(motion::DhParameters::Ur5e(), T06).empty()) return true;
        }
      }
    }
    return false;
  }

  static Scenario* scenario_;
  static motion::RobotModel* robot_;
};

Scenario* ReachabilityScenarioTest::scenario_ = nullptr;
motion::RobotModel* ReachabilityScenarioTest::robot_ = nullptr;

TEST_F(ReachabilityScenarioTest, ModelIsTheRetractableArm) {
  EXPECT_EQ(scenario_->config.arm.mount, MountType::kRetractable);
  ASSERT_EQ(robot_->num_dofs(), 9);
  EXPECT_EQ(scenario_->config.plants.size(), 12u);
}

// Every view whose camera lies over the gantry's footprint (x, y in [-1, 1]) must be reachable;
// views beyond it (outer sides of the end plants) may not be, because the base cannot follow
// them, but then no gantry position on a 5 cm grid may reach them either (the sampled
// candidates must not miss a solution). The summary line reports the fraction.
TEST_F(ReachabilityScenarioTest, ViewsAroundEveryPlantAreReachable) {
  const motion::Reachability reachability(*robot_);
  Eigen::VectorXd q_current = Eigen::VectorXd::Zero(robot_->num_dofs());
  for (size_t i = 0; i < scenario_->config.arm.home_joints.size(); ++i) {
    q_current[static_cast<int>(i)] = scenario_->config.arm.home_joints[i];
  }
  const int camera = robot_->LinkIndex("camera_optical");
  Rng rng(DeriveSeed(3, "reachability_scenario_test"));
  const std::vector<View> views = PlantViews();
  int reachable = 0, inside = 0, inside_reachable = 0;
  std::ostringstream failures;
  for (const View& view : views) {
    const Pose T_W_C = LookAt(view.eye_W, view.target_W);
    const motion::ReachabilityResult result = reachability.Query(T_W_C, q_current, rng);
    const bool over_gantry = view.eye_W.head<2>().cwiseAbs().maxCoeff() <= 1.0;
    inside += over_gantry;
    if (result.reachable()) {
      ++reachable;
      inside_reachable += over_gantry;
      const Pose T = robot_->LinkPose(result.q, camera);
      ASSERT_LT((T.translation() - T_W_C.translation()).norm(), 1e-9) << view.plant;
      ASSERT_TRUE(T.linear().isApprox(T_W_C.linear(), 1e-9)) << view.plant;
      q_current = result.q;  // as a planner moving from view to view
    } else {
      failures << view.plant << " eye " << view.eye_W.transpose() << ": " << result.reason << "\n";
      EXPECT_FALSE(over_gantry) << view.plant << " eye " << view.eye_W.transpose() << ": "
                                << result.reason;
      EXPECT_FALSE(ReachableFromAnyGantryPosition(reachability, T_W_C))
          << view.plant << " eye " << view.eye_W.transpose()
          << ": the sampled mount candidates missed a gantry position that reaches the view";
    }
  }
  std::cout << "[ reachability ] scenario3: " << reachable << " of " << views.size()
            << " plant views reachable (" << inside_reachable << " of " << inside
            << " with the camera over the gantry footprint)\n"
            << failures.str();
  RecordProperty("reachable_views", reachable);
  RecordProperty("views", static_cast<int>(views.size()));
  EXPECT_GT(reachable, static_cast<int>(views.size()) * 3 / 4);
}

}  // namespace
}  // namespace nbv::sim
