#include "sim/execution.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"
#include "sim/scenario.h"
#include "sim/world.h"
#include "test_world.h"

namespace nbv::sim {
namespace {

using testing::InlineScenario;
using testing::RandomJoints;
using testing::RepoPath;

Eigen::VectorXd Arm(double q1, double q2, double q3, double q4, double q5, double q6) {
  Eigen::VectorXd q(6);
  q << q1, q2, q3, q4, q5, q6;
  return q;
}

// The arm's limits: pi rad/s (the URDF) and pi rad/s^2 (TrajectoryConfig's default).
motion::Trajectory Timed(const std::vector<Eigen::VectorXd>& path) {
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(path.front().size(), M_PI);
  return motion::Trajectory::FromPath(path, motion::MotionLimits{limit, limit});
}

// The stretched static arm (tool 0.85 m from the pole) swept about the pole at full speed, and a
// fruitless plant whose pot sits 6 cm below the tool at pan 0: the tool crosses the plant's main
// stem (1.2 - 1.6 cm thick) just above the pot, below its lowest leaves' attachment.
Eigen::VectorXd Stretched(double pan) { return Arm(pan, 0, 0, 0, 0, 0); }

class ExecutionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario1_ = World::Create(LoadScenario(RepoPath("scenarios/scenario1.yaml"))).release();
    const motion::RobotModel robot = motion::RobotModel::Load(
        RepoPath("models/ur5e/static_mount.urdf"), RepoPath("models/ur5e/ur5e.urdf"));
    const Eigen::Vector3d tool =
        robot.LinkPose(Stretched(0.0), robot.LinkIndex("tool0")).translation();
    std::ostringstream yaml;
    yaml << "arm: {mount: static, mount_urdf: ur5e/static_mount.urdf}\nplants:\n"
         << "  - {name: stem, template: capsicum_6_no_fruits, position_m: [" << tool.x() << ", "
         << tool.y() << ", " << tool.z() - 0.06 << "]}\n";
    stem_world_ =
        World::Create(InlineScenario("stem_" + std::to_string(getpid()), yaml.str())).release();
  }
  static void TearDownTestSuite() {
    delete scenario1_;
    delete stem_world_;
  }
  static World* scenario1_;
  static World* stem_world_;
};
World* ExecutionTest::scenario1_ = nullptr;
World* ExecutionTest::stem_world_ = nullptr;

TEST_F(ExecutionTest, SweepThroughThePlantsCountsContacts) {
  // Pan across the +y side, where all four plants stand, with the arm reaching down into them.
  const motion::Trajectory sweep =
      Timed({Arm(-1.5, 0.5, 0.5, 0, 0, 0), Arm(1.5, 0.5, 0.5, 0, 0, 0)});
  const ExecutionResult r = ExecuteTrajectory(*scenario1_, sweep);
  EXPECT_GT(r.contact_events, 0);
  EXPECT_EQ(r.leaf_events + r.stem_events + r.fruit_events, r.contact_events);
  EXPECT_GT(r.leaf_events, 0) << "the canopy is mostly leaves";
  EXPECT_EQ(r.fruit_events > 0, !r.touched_fruit_ids.empty());
  EXPECT_DOUBLE_EQ(r.duration_s, sweep.duration_s());
  ASSERT_EQ(r.final_joints.size(), 6);
  EXPECT_LT((r.final_joints - Arm(1.5, 0.5, 0.5, 0, 0, 0)).norm(), 1e-9);
}

TEST_F(ExecutionTest, SweepFarFromEveryPlantCountsNone) {
  // The same arm on the -y side, away from the plants (all at y > 0.25 m).
  const motion::Trajectory sweep =
      Timed({Arm(3.4, 0.5, 0.5, 0, 0, 0), Arm(4.8, 0.5, 0.5, 0, 0, 0)});
  const int tool = scenario1_->robot().LinkIndex("tool0");
  for (double pan = 3.4; pan <= 4.8; pan += 0.05) {
    ASSERT_LT(scenario1_->robot().LinkPose(Arm(pan, 0.5, 0.5, 0, 0, 0), tool).translation().y(),
              -0.2)
        << "precondition: the tool stays on the far side, pan " << pan;
  }
  const ExecutionResult r = ExecuteTrajectory(*scenario1_, sweep);
  EXPECT_EQ(r.contact_events, 0);
  EXPECT_TRUE(r.touched_fruit_ids.empty());
  EXPECT_GE(r.samples, 2) << "start and end at least";
  EXPECT_LT((r.final_joints - Arm(4.8, 0.5, 0.5, 0, 0, 0)).norm(), 1e-9);
}

TEST_F(ExecutionTest, LeverArmsBoundTheMotionOfEveryGeomPoint) {
  // The sampling bound: a joint step dq moves no point of any moving collision geom (its
  // bounding sphere) more than sum_j w_j |dq_j|, and the bound is not loose by much.
  const TrajectoryExecutor executor(*scenario1_);
  const internal::CollisionScene scene(*scenario1_);
  const motion::RobotModel& robot = scenario1_->robot();
  const mjModel* m = scene.model();
  auto points = [&](const Eigen::VectorXd& q) {
    const std::vector<Pose> T_W_L = robot.LinkPoses(q);
    std::vector<Eigen::Vector3d> out;
    for (const auto& rg : scene.robot_geoms()) {
      if (!rg.moving) continue;
      const Pose T_W_G = T_W_L[rg.link] * rg.T_L_G;
      for (int axis = 0; axis < 3; ++axis) {
        for (double s : {-1.0, 1.0}) {
          out.push_back(T_W_G * (s * m->geom_rbound[rg.geom] * Eigen::Vector3d::Unit(axis)));
        }
      }
    }
    return out;
  };
  Rng rng(7);
  double tightest = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(6), dq(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = rng.Uniform(-M_PI, M_PI);
      dq[j] = trial % 2 == 0 ? rng.Uniform(-0.05, 0.05) : (j == 0 ? 0.05 : 0.0);
    }
    const double bound = executor.lever_arms().dot(dq.cwiseAbs());
    const auto a = points(q), b = points(q + dq);
    double moved = 0.0;
    for (size_t i = 0; i < a.size(); ++i) moved = std::max(moved, (b[i] - a[i]).norm());
    EXPECT_LE(moved, bound * (1 + 1e-9)) << "trial " << trial;
    tightest = std::max(tightest, moved / bound);
  }
  EXPECT_GT(tightest, 0.6) << "the bound should be near the truth for a pure pan";
  EXPECT_NEAR(executor.max_point_speed_mps(), M_PI * executor.lever_arms().sum(), 1e-9);
}

TEST_F(ExecutionTest, ThinStemCrossedAtFullSpeedIsCaught) {
  const Plant& plant = stem_world_->plants().front();
  const double diameter = 2 * plant.stems.front().radius_m;
  ASSERT_LT(diameter, 0.017) << "precondition: a thin obstacle";
  // Sweep pan over 4 rad: at pan 0 the arm turns at its full pi rad/s, the tool at ~2.7 m/s.
  const motion::Trajectory sweep = Timed({Stretched(-2.0), Stretched(2.0)});
  const double mid_s = 0.5 * sweep.duration_s();
  ASSERT_NEAR(sweep.Velocity(mid_s)[0], M_PI, 1e-6) << "precondition: full speed at the stem";
  const ExecutionResult r = ExecuteTrajectory(*stem_world_, sweep);
  EXPECT_GE(r.stem_events, 1) << "the " << diameter << " m stem was crossed unseen";
  // Near the plant no point moves more than 5 mm per sample: the tool alone travels `inside`
  // metres within the plant's bounding box, so at least inside / 5 mm samples are evaluated.
  Eigen::AlignedBox3d box;
  for (const Capsule& c : plant.stems) box.extend(c.from_W).extend(c.to_W);
  for (const TriangleMesh& leaf : plant.leaves) {
    for (const auto& v : leaf.vertices) box.extend(v);
  }
  const int tool = stem_world_->robot().LinkIndex("tool0");
  double inside = 0.0;
  Eigen::Vector3d last = stem_world_->robot().LinkPose(Stretched(-2.0), tool).translation();
  for (double pan = -2.0; pan <= 2.0; pan += 1e-4) {
    const Eigen::Vector3d p = stem_world_->robot().LinkPose(Stretched(pan), tool).translation();
    if (box.contains(p)) inside += (p - last).norm();
    last = p;
  }
  ASSERT_GT(inside, 0.1) << "precondition: the tool crosses the plant";
  EXPECT_GE(r.samples, inside / 0.005);
  // Analytic spacing near the stem: 5 mm per sample at the fastest point speed.
  const TrajectoryExecutor executor(*stem_world_);
  EXPECT_LT(0.005 / executor.max_point_speed_mps(), diameter / (M_PI * 0.9))
      << "a sample every 5 mm of the fastest point must land inside a stem crossing";
}

// A configuration in contact with the stem world's plant, and the parts touched there.
Eigen::VectorXd TouchingStem(const TrajectoryExecutor& executor, std::vector<int>* touched) {
  for (double pan = -0.2; pan <= 0.2; pan += 0.005) {
    *touched = executor.TouchedPlantGeoms(Stretched(pan));
    if (!touched->empty()) return Stretched(pan);
  }
  return Eigen::VectorXd();
}

TEST_F(ExecutionTest, PersistentContactCountsOnce) {
  const TrajectoryExecutor executor(*stem_world_);
  std::vector<int> touched;
  const Eigen::VectorXd q = TouchingStem(executor, &touched);
  ASSERT_EQ(q.size(), 6) << "precondition: the tool touches the plant near pan 0";
  // Turn the last wrist joint a little: the contact set stays the same all the way.
  Eigen::VectorXd q_end = q;
  q_end[5] += 0.05;
  for (int i = 0; i <= 50; ++i) {
    ASSERT_EQ(executor.TouchedPlantGeoms(q + (q_end - q) * (i / 50.0)), touched)
        << "precondition: same contacts along the motion, step " << i;
  }
  const ExecutionResult r = executor.Execute(Timed({q, q_end}));
  EXPECT_GT(r.samples, 2);
  EXPECT_EQ(r.contact_events, static_cast<int>(touched.size()));
}

TEST_F(ExecutionTest, LettingGoAndTouchingAgainCountsAgain) {
  const TrajectoryExecutor executor(*stem_world_);
  std::vector<int> touched;
  const Eigen::VectorXd q = TouchingStem(executor, &touched);
  ASSERT_EQ(q.size(), 6);
  const Eigen::VectorXd away = Stretched(-1.0);
  ASSERT_TRUE(executor.TouchedPlantGeoms(away).empty());
  const ExecutionResult once = executor.Execute(Timed({away, q}));
  const ExecutionResult twice = executor.Execute(Timed({away, q, away, q}));
  EXPECT_GT(once.contact_events, 0);
  EXPECT_EQ(twice.contact_events, 2 * once.contact_events);
}

// Every (moving robot geom, plant geom) pair MuJoCo can collide, tested with no culling at all.
std::vector<int> TouchedByEveryPair(const World& world, const Eigen::VectorXd& q) {
  internal::CollisionScene scene(world);
  scene.SetJoints(q);
  const mjModel* m = scene.model();
  const std::vector<int>& labels = internal::GeomLabels(world);
  std::vector<int> touched;
  for (int p = 0; p < m->ngeom; ++p) {
    const int label = labels[p];
    if (label != labels::kStem && label != labels::kLeaf && !labels::IsFruit(label)) continue;
    for (const internal::RobotGeom& rg : scene.robot_geoms()) {
      if (!rg.moving) continue;
      const int r = rg.geom;
      const bool collidable = (m->geom_contype[r] & m->geom_conaffinity[p]) ||
                              (m->geom_contype[p] & m->geom_conaffinity[r]);
      if (collidable && scene.Touching(r, p, 0.0)) {
        touched.push_back(p);
        break;
      }
    }
  }
  return touched;  // in geom id order, each once
}

TEST_F(ExecutionTest, CullingKeepsEveryTouchingPair) {
  // Along the sweep through scenario 1's canopy, the plant and chunk boxes may skip only pairs
  // that do not touch: the executor's contacts are exactly those of all pairs.
  const TrajectoryExecutor executor(*scenario1_);
  int configurations_in_contact = 0;
  for (double pan = -1.5; pan <= 1.5; pan += 0.02) {
    const Eigen::VectorXd q = Arm(pan, 0.5, 0.5, 0, 0, 0);
    const std::vector<int> expected = TouchedByEveryPair(*scenario1_, q);
    configurations_in_contact += !expected.empty();
    EXPECT_EQ(executor.TouchedPlantGeoms(q), expected) << "pan " << pan;
  }
  EXPECT_GT(configurations_in_contact, 10) << "precondition: the sweep reaches into the plants";
}

// The clearance that sets the playback's step, from every moving robot geom and every plant's
// box with no culling: min over geoms and plants of sqrt(squaredExteriorDistance) - radius.
double ClearanceOfEveryPair(const World& world, const Eigen::VectorXd& q) {
  internal::CollisionScene scene(world);
  scene.SetJoints(q);
  const mjModel* m = scene.model();
  const std::vector<int>& labels = internal::GeomLabels(world);
  std::map<int, Eigen::AlignedBox3d> plant_boxes;  // by body
  for (int p = 0; p < m->ngeom; ++p) {
    const int label = labels[p];
    if (label != labels::kStem && label != labels::kLeaf && !labels::IsFruit(label)) continue;
    bool collidable = false;
    for (const internal::RobotGeom& rg : scene.robot_geoms()) {
      collidable =
          collidable || (rg.moving && ((m->geom_contype[rg.geom] & m->geom_conaffinity[p]) ||
                                       (m->geom_contype[p] & m->geom_conaffinity[rg.geom])));
    }
    if (!collidable) continue;
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(m->geom_rbound[p]);
    plant_boxes[m->geom_bodyid[p]].extend(scene.GeomCenter(p) - r);
    plant_boxes[m->geom_bodyid[p]].extend(scene.GeomCenter(p) + r);
  }
  double clearance = std::numeric_limits<double>::infinity();
  for (const internal::RobotGeom& rg : scene.robot_geoms()) {
    if (!rg.moving) continue;
    for (const auto& [body, box] : plant_boxes) {
      clearance =
          std::min(clearance, std::sqrt(box.squaredExteriorDistance(scene.GeomCenter(rg.geom))) -
                                  scene.GeomRadius(rg.geom));
    }
  }
  return clearance;
}

TEST_F(ExecutionTest, PlantClearanceIsTheLeastOverEveryGeomAndPlant) {
  // Random arm states, near the plants and far from them, among scenario 1's plants and beside
  // the single plant of the stem world (where the whole arm is often out of every plant's
  // reach): the culled clearance must be the brute-force one bit for bit (it sets every step of
  // the playback).
  for (const World* world : {scenario1_, stem_world_}) {
    const TrajectoryExecutor executor(*world);
    const motion::RobotModel& robot = world->robot();
    Rng rng(37);
    int near = 0, far = 0;
    for (int state = 0; state < 400; ++state) {
      const Eigen::VectorXd q = RandomJoints(robot, rng);
      const double expected = ClearanceOfEveryPair(*world, q);
      ASSERT_EQ(executor.PlantClearance(q), expected)
          << (world == scenario1_ ? "scenario 1" : "stem world") << ", state " << state;
      near += expected < 0.005;
      far += expected > 0.1;
    }
    EXPECT_GT(near, 10) << "too few states near the plants";
    EXPECT_GT(far, 20) << "too few states far from the plants";
  }
}

TEST_F(ExecutionTest, EmptyTrajectoryEvaluatesNothing) {
  const ExecutionResult r = ExecuteTrajectory(*scenario1_, motion::Trajectory());
  EXPECT_EQ(r.samples, 0);
  EXPECT_EQ(r.contact_events, 0);
  EXPECT_EQ(r.final_joints.size(), 0);
}

}  // namespace
}  // namespace nbv::sim
