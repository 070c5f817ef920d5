// The planner against the perceived map: OMPL RRTConnect with the validity of a MapCollisionChecker
// built from a real OccupancyMap.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/mapping/occupancy_map.h"
#include "core/mapping/occupied_voxels.h"
#include "core/motion/map_collision.h"
#include "core/motion/path_planner.h"
#include "core/motion/robot_model.h"
#include "core/motion/validity.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

Eigen::VectorXd Q(double q0, double q1, double q2, double q3, double q4, double q5) {
  Eigen::VectorXd q(6);
  q << q0, q1, q2, q3, q4, q5;
  return q;
}

// A square wall of occupied cells, `half_size_m` to each side of `centre_W`, perpendicular to
// `normal_W`, seen from 1 m along the normal: one view marks its cells occupied.
mapping::OccupancyMap WallMap(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& normal_W,
                              double half_size_m) {
  const Eigen::Vector3d n = normal_W.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  std::vector<Eigen::Vector3d> points_W;
  for (double a = -half_size_m; a <= half_size_m; a += 0.004) {
    for (double b = -half_size_m; b <= half_size_m; b += 0.004) {
      points_W.push_back(centre_W + a * u + b * v);
    }
  }
  mapping::OccupancyMap map;
  map.Insert(points_W, {}, centre_W + 1.0 * n);
  return map;
}

// Every state at most `resolution` apart along the path is valid (checked here by plain
// interpolation, independently of the planner's own segment checks).
void ExpectPathValidAtResolution(const StateValidity& validity,
                                 const std::vector<Eigen::VectorXd>& path, double resolution) {
  ASSERT_GE(path.size(), 2u);
  for (size_t i = 1; i < path.size(); ++i) {
    const double length = (path[i] - path[i - 1]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution)));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::VectorXd q = path[i - 1] + (path[i] - path[i - 1]) * (double(k) / steps);
      ASSERT_TRUE(validity.IsValid(q))
          << "segment " << i << ", step " << k << "/" << steps << ": " << validity.Reason(q);
    }
  }
}

class PlanningMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = std::make_unique<RobotModel>(
        RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf"));
    tool0_ = robot_->LinkIndex("tool0");
    // The arm swings from one side to the other at shoulder height; the wall stands where the
    // straight joint-space motion takes the tool half way.
    start_ = Q(-0.9, -0.3, 0.6, -1.8, -1.57, 0.0);
    goal_ = Q(0.9, -0.3, 0.6, -1.8, -1.57, 0.0);
    const Eigen::Vector3d p_start = robot_->LinkPose(start_, tool0_).translation();
    const Eigen::Vector3d p_goal = robot_->LinkPose(goal_, tool0_).translation();
    const Eigen::Vector3d p_mid = robot_->LinkPose(0.5 * (start_ + goal_), tool0_).translation();
    const mapping::OccupancyMap map = WallMap(p_mid, p_goal - p_start, 0.12);
    occupied_cells_ = mapping::OccupiedVoxels(map).count();
    checker_ = std::make_unique<MapCollisionChecker>(*robot_, mapping::OccupiedVoxels(map));
    validity_ = std::make_unique<StateValidity>(*robot_);
    validity_->Add(checker_.get());
  }

  std::unique_ptr<RobotModel> robot_;
  int tool0_ = -1;
  Eigen::VectorXd start_, goal_;
  size_t occupied_cells_ = 0;
  std::unique_ptr<MapCollisionChecker> checker_;
  std::unique_ptr<StateValidity> validity_;
};

TEST_F(PlanningMapTest, WallBlocksTheStraightMotionButNotItsEnds) {
  EXPECT_GT(occupied_cells_, 400u) << "the wall should be a 24 x 24 cm slab of 1 cm cells";
  EXPECT_TRUE(validity_->IsValid(start_)) << validity_->Reason(start_);
  EXPECT_TRUE(validity_->IsValid(goal_)) << validity_->Reason(goal_);
  EXPECT_FALSE(SegmentValid(*validity_, start_, goal_, 0.01))
      << "the wall must block the straight joint-space segment, or the test proves nothing";
}

TEST_F(PlanningMapTest, PathGoesAroundTheWallAndIsValidAtOneCentimetre) {
  PathPlannerConfig config;
  const PlanResult result = PlanPath(*validity_, start_, goal_, config, 7);
  ASSERT_TRUE(result.solved()) << PlanOutcomeName(result.outcome) << ": " << result.message;
  EXPECT_GT(result.path.size(), 2u) << "a detour needs at least one intermediate waypoint";
  EXPECT_EQ(result.path.front(), start_);
  EXPECT_EQ(result.path.back(), goal_);
  ExpectPathValidAtResolution(*validity_, result.path, 0.01);
}

TEST_F(PlanningMapTest, SameSeedGivesTheSamePathAroundTheWall) {
  const PathPlannerConfig config;
  const PlanResult first = PlanPath(*validity_, start_, goal_, config, 11);
  const PlanResult second = PlanPath(*validity_, start_, goal_, config, 11);
  ASSERT_TRUE(first.solved()) << first.message;
  ASSERT_EQ(first.path.size(), second.path.size());
  for (size_t i = 0; i < first.path.size(); ++i) {
    EXPECT_EQ(first.path[i], second.path[i]) << "waypoint " << i;
  }
}

}  // namespace
}  // namespace nbv::motion
