#include "sim/robot_collision.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "tests/harness/test_files.h"

#include "sim/execution.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"
#include "sim/scenario.h"
#include "sim/world.h"
#include "test_world.h"

namespace nbv::sim {
namespace {

using testing::BareStaticScenario;
using testing::InlineScenario;
using testing::RandomJoints;
using testing::RepoPath;

std::string Join(const std::vector<std::string>& pairs) {
  std::string s;
  for (const auto& p : pairs) s += (s.empty() ? "" : "; ") + p;
  return s.empty() ? "(none)" : s;
}

bool Mentions(const std::vector<std::string>& pairs, const std::string& name) {
  return std::any_of(pairs.begin(), pairs.end(),
                     [&](const std::string& p) { return p.find(name) != std::string::npos; });
}

Eigen::VectorXd Arm(double q1, double q2, double q3, double q4, double q5, double q6) {
  Eigen::VectorXd q(6);
  q << q1, q2, q3, q4, q5, q6;
  return q;
}

// A scenario file without its plants: the checker never sees plants, and plants cost time.
Scenario WithoutPlants(Scenario scenario) {
  scenario.config.plants.clear();
  scenario.plant_templates.clear();
  return scenario;
}

TEST(RobotCollisionHomeTest, HomeOfEveryScenarioIsFree) {
  for (int i = 1; i <= 3; ++i) {
    const std::string file = "scenarios/scenario" + std::to_string(i) + ".yaml";
    const auto world = World::Create(WithoutPlants(LoadScenario(RepoPath(file))));
    const RobotCollisionChecker checker(*world);
    EXPECT_FALSE(checker.InCollision(world->HomeJoints()))
        << file << ": home collides: " << Join(checker.CollidingPairs(world->HomeJoints()));
  }
}

// The static arm of scenario 1 with its plants, shared by the suite.
class StaticArmCollisionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = World::Create(LoadScenario(RepoPath("scenarios/scenario1.yaml"))).release();
    checker_ = new RobotCollisionChecker(*world_);
  }
  static void TearDownTestSuite() {
    delete checker_;
    delete world_;
  }
  // World position of a link's origin at q.
  static Eigen::Vector3d LinkOrigin(const Eigen::VectorXd& q, const std::string& link) {
    return world_->robot().LinkPose(q, world_->robot().LinkIndex(link)).translation();
  }
  static World* world_;
  static RobotCollisionChecker* checker_;
};
World* StaticArmCollisionTest::world_ = nullptr;
RobotCollisionChecker* StaticArmCollisionTest::checker_ = nullptr;

TEST_F(StaticArmCollisionTest, IsTheStaticWorldChecker) {
  EXPECT_EQ(checker_->name(), "static world");
  const motion::CollisionChecker& base = *checker_;
  EXPECT_FALSE(base.InCollision(world_->HomeJoints()));
}

TEST_F(StaticArmCollisionTest, GivenLinkPosesGiveTheSameAnswerAsTheJoints) {
  const motion::RobotModel& robot = world_->robot();
  ASSERT_TRUE(checker_->UsesLinkPoses());
  Rng rng(3);
  int num_colliding = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = RandomJoints(robot, rng);
    const bool expected = checker_->InCollision(q);
    ASSERT_EQ(checker_->InCollisionAt(q, robot.LinkPoses(q)), expected) << q.transpose();
    num_colliding += expected ? 1 : 0;
  }
  EXPECT_GT(num_colliding, 10) << "too few colliding states to mean anything";
  EXPECT_LT(num_colliding, 190) << "too few free states to mean anything";
}

TEST_F(StaticArmCollisionTest, HomeWithPlantsAroundIsFree) {
  const Eigen::VectorXd home = world_->HomeJoints();
  EXPECT_FALSE(checker_->InCollision(home)) << Join(checker_->CollidingPairs(home));
}

TEST_F(StaticArmCollisionTest, WristDrivenIntoThePoleCollides) {
  // Upper arm tilted 1 rad below horizontal, elbow bent back towards the pole.
  const Eigen::VectorXd q = Arm(0, 1.0, 1.0, M_PI / 2, 0, 0);
  const Eigen::Vector3d wrist = LinkOrigin(q, "wrist_1_link");
  ASSERT_LT(wrist.head<2>().norm(), 0.16)
      << "precondition: the wrist (4.5 cm radius) is at the pole";
  ASSERT_LT(wrist.z(), 0.82) << "precondition: below the pole's top";
  const auto pairs = checker_->CollidingPairs(q);
  EXPECT_TRUE(checker_->InCollision(q));
  EXPECT_TRUE(Mentions(pairs, "pole")) << Join(pairs);
}

TEST_F(StaticArmCollisionTest, ForearmFoldedOntoUpperArmCollides) {
  const Eigen::VectorXd folded = Arm(0, -M_PI / 2, 3.0, 0, 0, 0);
  const auto pairs = checker_->CollidingPairs(folded);
  EXPECT_TRUE(checker_->InCollision(folded));
  EXPECT_TRUE(Mentions(pairs, "upper_arm_link")) << Join(pairs);
  EXPECT_FALSE(Mentions(pairs, "pole") || Mentions(pairs, "floor")) << Join(pairs);
  // Less folded, the same arm is free: the collision is the fold, not the pose.
  const Eigen::VectorXd bent = Arm(0, -M_PI / 2, 2.0, 0, 0, 0);
  EXPECT_FALSE(checker_->InCollision(bent)) << Join(checker_->CollidingPairs(bent));
}

TEST_F(StaticArmCollisionTest, ParentAndChildTouchingAtTheirJointIsNoCollision) {
  // The elbow housings of the upper arm and the forearm are coaxial and overlap at every q.
  internal::CollisionScene scene(*world_);
  const Eigen::VectorXd q = world_->HomeJoints();
  scene.SetJoints(q);
  const auto& links = world_->robot().links();
  bool overlap = false;
  for (const auto& a : scene.robot_geoms()) {
    for (const auto& b : scene.robot_geoms()) {
      if (links[a.link].name == "upper_arm_link" && links[b.link].name == "forearm_link") {
        overlap = overlap || scene.Touching(a.geom, b.geom, 0.0);
      }
    }
  }
  ASSERT_TRUE(overlap) << "precondition: the two links' geometry overlaps at the elbow";
  EXPECT_FALSE(checker_->InCollision(q));
}

TEST_F(StaticArmCollisionTest, MarginMakesNearMissesCollide) {
  // Bend the elbow towards the pole until the wrist first touches it, then back off a little.
  double first = -1.0;
  for (double elbow = 0.0; elbow < 1.2 && first < 0; elbow += 0.01) {
    if (checker_->InCollision(Arm(0, 1.0, elbow, M_PI / 2, 0, 0))) first = elbow;
  }
  ASSERT_GT(first, 0.0) << "precondition: the wrist reaches the pole";
  const Eigen::VectorXd near = Arm(0, 1.0, first - 0.03, M_PI / 2, 0, 0);
  EXPECT_FALSE(checker_->InCollision(near));
  RobotCollisionConfig config;
  config.margin_m = 0.05;
  const RobotCollisionChecker cautious(*world_, config);
  EXPECT_TRUE(cautious.InCollision(near)) << "a 3e-2 rad back-off is well within 5 cm";
  EXPECT_FALSE(cautious.InCollision(world_->HomeJoints()))
      << Join(cautious.CollidingPairs(world_->HomeJoints()));
}

// Neither scenario mount lets the arm reach the floor, so this world puts the arm on a 0.2 m pole
// (with `extra` scenario YAML, e.g. walls).
std::unique_ptr<World> LowPoleWorld(const std::string& extra = "") {
  const std::string urdf = harness::testing::MakeTempDir("low_pole") + "/low_pole.urdf";
  std::ofstream(urdf) << R"(<?xml version="1.0"?>
<robot name="low_mount">
  <link name="world"/>
  <joint name="pole_fixed_joint" type="fixed"><parent link="world"/><child link="pole"/></joint>
  <link name="pole">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.1 0.1 0.2"/></geometry></collision>
  </link>
  <joint name="arm_mount_fixed_joint" type="fixed">
    <parent link="pole"/><child link="arm_mount"/><origin xyz="0 0 0.24" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="arm_mount"/>
</robot>
)";
  return World::Create(InlineScenario("low_pole_" + std::to_string(getpid()),
                                      "arm: {mount: static, mount_urdf: " + urdf + "}\n" + extra));
}

TEST(RobotCollisionRoomTest, WristDrivenIntoTheFloorCollides) {
  const auto world = LowPoleWorld();
  const RobotCollisionChecker checker(*world);
  const Eigen::VectorXd up = Arm(0, -M_PI / 2, 0, -M_PI / 2, 0, 0);
  EXPECT_FALSE(checker.InCollision(up)) << Join(checker.CollidingPairs(up));
  const Eigen::VectorXd down = Arm(0, 1.2, -0.4, 0, 0, 0);
  const int tool = world->robot().LinkIndex("tool0");
  ASSERT_LT(world->robot().LinkPose(down, tool).translation().z(), 0.0)
      << "precondition: the tool is below the floor";
  const auto pairs = checker.CollidingPairs(down);
  EXPECT_TRUE(Mentions(pairs, "floor")) << Join(pairs);
}

TEST(RobotCollisionRoomTest, ArmStretchedIntoAWallCollides) {
  // Walls 1 m from the pole: their inner faces are 0.9 m away, inside the stretched arm's reach.
  const auto world =
      World::Create(BareStaticScenario("room: {walls: true, wall_distance_m: 1.0}\n"));
  const RobotCollisionChecker checker(*world);
  EXPECT_FALSE(checker.InCollision(world->HomeJoints()));
  // Arm stretched along +x with the wrist turned out: the camera is 0.92 m from the pole.
  const Eigen::VectorXd stretched = Arm(0, 0, 0, -M_PI / 2, 0, 0);
  const auto pairs = checker.CollidingPairs(stretched);
  EXPECT_TRUE(Mentions(pairs, "wall")) << Join(pairs);
}

// InCollision skips pairs whose bounding spheres lie apart before asking Touching (planes
// excepted); CollidingPairs asks Touching for every pair. On random states of an arm that reaches
// the floor (a plane) and the walls, with and without a margin, both must agree.
TEST(RobotCollisionRoomTest, InCollisionIsWhetherAnyPairTouches) {
  const auto world = LowPoleWorld("room: {walls: true, wall_distance_m: 1.0}\n");
  const motion::RobotModel& robot = world->robot();
  for (const double margin_m : {0.0, 0.03}) {
    RobotCollisionConfig config;
    config.margin_m = margin_m;
    const RobotCollisionChecker checker(*world, config);
    Rng rng(29);
    int colliding = 0, floor = 0, wall = 0;
    for (int state = 0; state < 3000; ++state) {
      const Eigen::VectorXd q = RandomJoints(robot, rng);
      const std::vector<std::string> pairs = checker.CollidingPairs(q);
      ASSERT_EQ(checker.InCollision(q), !pairs.empty())
          << "state " << state << ", margin " << margin_m << ": " << Join(pairs);
      colliding += !pairs.empty();
      floor += Mentions(pairs, "floor");
      wall += Mentions(pairs, "wall");
    }
    EXPECT_GT(colliding, 100) << "margin " << margin_m;
    EXPECT_GT(floor, 100) << "margin " << margin_m << ": the floor (a plane) was hardly tested";
    EXPECT_GT(wall, 10) << "margin " << margin_m << ": the walls were hardly tested";
    EXPECT_LT(colliding, 2900) << "margin " << margin_m << ": nearly every state collides";
  }
}

// The box test before the narrowphase only saves time: on random arm states in a walled room,
// every pair the static-world checker can test (moving arm geoms against the robot's other geoms
// and the room), with no margin and with 2 cm, gets the narrowphase's own answer.
TEST(CollisionSceneTest, BoxTestKeepsTheNarrowphasesAnswerForEveryPair) {
  const auto world =
      World::Create(BareStaticScenario("room: {walls: true, wall_distance_m: 1.0}\n"));
  internal::CollisionScene scene(*world);
  const mjModel* m = scene.model();
  const auto& labels = internal::GeomLabels(*world);
  std::vector<int> others;
  for (const auto& rg : scene.robot_geoms()) others.push_back(rg.geom);
  for (int g = 0; g < m->ngeom; ++g) {
    if (labels[g] == labels::kRoom) others.push_back(g);
  }
  const motion::RobotModel& robot = world->robot();
  Rng rng(17);
  int ruled_out = 0, touching = 0, apart = 0;
  for (int state = 0; state < 400; ++state) {
    const Eigen::VectorXd q = RandomJoints(robot, rng);
    scene.SetJoints(q);
    for (const auto& rg : scene.robot_geoms()) {
      if (!rg.moving) continue;
      for (const int other : others) {
        if (other == rg.geom) continue;
        for (const double margin_m : {0.0, 0.02}) {
          const bool narrowphase = scene.NarrowphaseTouching(rg.geom, other, margin_m);
          ASSERT_EQ(scene.Touching(rg.geom, other, margin_m), narrowphase)
              << "geoms " << rg.geom << " and " << other << ", margin " << margin_m << ", state "
              << state;
          (narrowphase ? touching : apart) += 1;
          ruled_out += scene.BoxesApartBy(rg.geom, other,
                                          margin_m + internal::CollisionScene::kBoxTestSlackM);
        }
      }
    }
  }
  EXPECT_GT(touching, 0) << "no pair touched: the comparison would not test the box test";
  EXPECT_GT(ruled_out, apart / 4) << "the box test should rule out most pairs that are apart";
}

// A moving geom's centre is posed at once and its rotation when first asked for; both must be
// the link pose times the geom's pose in the link, bit for bit, at every state, whether the scene
// computed the link poses (SetJoints) or was given them (SetLinkPoses), and however many states
// ago a geom's rotation was last asked for.
TEST(CollisionSceneTest, PosesEveryMovingGeomAsItsLinkPoseTimesItsOffset) {
  const auto world = World::Create(BareStaticScenario());
  internal::CollisionScene scene(*world);
  const motion::RobotModel& robot = world->robot();
  Rng rng(23);
  int checked = 0;
  for (int state = 0; state < 50; ++state) {
    const Eigen::VectorXd q = RandomJoints(robot, rng);
    const std::vector<Pose> T_W_L = robot.LinkPoses(q);
    if (state % 2 == 0) {
      scene.SetJoints(q);
    } else {
      scene.SetLinkPoses(q, T_W_L);
    }
    int index = 0;
    for (const auto& rg : scene.robot_geoms()) {
      if (!rg.moving) continue;
      const Pose T_W_G = T_W_L[rg.link] * rg.T_L_G;
      // Each geom's rotation is left unasked at every third state, and asked for at the next.
      if ((index++ + state) % 3 != 0) {
        EXPECT_TRUE(scene.GeomRotation(rg.geom) == T_W_G.linear())
            << "geom " << rg.geom << ", state " << state << ": rotation\n"
            << scene.GeomRotation(rg.geom) << "\nexpected\n"
            << T_W_G.linear();
        ++checked;
      }
      EXPECT_TRUE(scene.GeomCenter(rg.geom) == T_W_G.translation())
          << "geom " << rg.geom << ", state " << state << ": centre "
          << scene.GeomCenter(rg.geom).transpose() << ", expected "
          << T_W_G.translation().transpose();
    }
  }
  EXPECT_GT(checked, 100) << "too few rotations compared";
}

// Before any SetJoints the scene is MuJoCo's own kinematics of the model (qpos0), rotations too.
TEST(CollisionSceneTest, BeforeAnyJointsGeomsAreWhereMujocoPutsThem) {
  const auto world = World::Create(BareStaticScenario());
  const internal::CollisionScene scene(*world);
  const mjModel* m = scene.model();
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  int moving = 0;
  for (const auto& rg : scene.robot_geoms()) {
    if (!rg.moving) continue;
    ++moving;
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> expected(d->geom_xmat + 9 * rg.geom);
    EXPECT_TRUE(scene.GeomRotation(rg.geom) == Eigen::Matrix3d(expected))
        << "geom " << rg.geom << ":\n"
        << scene.GeomRotation(rg.geom) << "\nMuJoCo\n"
        << expected;
    EXPECT_TRUE(scene.GeomCenter(rg.geom) == Eigen::Vector3d(d->geom_xpos + 3 * rg.geom))
        << "geom " << rg.geom;
  }
  mj_deleteData(d);
  EXPECT_GT(moving, 0);
}

TEST(RobotCollisionPlantTest, FruitRightAtTheToolIsNoCollision) {
  // A plant placed so that its first fruit's centre is at the camera of the arm at q.
  const Eigen::VectorXd q = Arm(-M_PI / 4, -0.3, 0.8, -0.5, -M_PI / 2, 0);
  const Scenario bare = BareStaticScenario();
  const auto bare_world = World::Create(bare);
  const Eigen::Vector3d camera_W = bare_world->CameraPose(q).translation();
  const PlantTemplate capsicum = LoadPlantTemplate(RepoPath("models/plants/capsicum_6.yaml"));
  const Eigen::Vector3d origin = camera_W - capsicum.fruits[0].offset_m;
  std::ostringstream plants;
  plants << "plants:\n  - {name: at_tool, template: capsicum_6, position_m: [" << origin.x() << ", "
         << origin.y() << ", " << origin.z() << "]}\n";
  const auto world = World::Create(InlineScenario("fruit_at_tool_" + std::to_string(getpid()),
                                                  "arm: {mount: static, mount_urdf: "
                                                  "ur5e/static_mount.urdf}\n" +
                                                      plants.str()));
  ASSERT_LT((world->fruits()[0]->center_W - camera_W).norm(), 0.02)
      << "precondition: the fruit is at the camera";
  const TrajectoryExecutor executor(*world);
  const auto touched = executor.TouchedLabels(q);
  ASSERT_NE(std::find(touched.begin(), touched.end(), labels::kFruitBase + 0), touched.end())
      << "precondition: the robot really touches the fruit at q";

  const RobotCollisionChecker checker(*world);
  EXPECT_FALSE(checker.InCollision(q)) << Join(checker.CollidingPairs(q));
  EXPECT_EQ(checker.num_pairs(), RobotCollisionChecker(*bare_world).num_pairs())
      << "plants must add no pairs";
}

// The gantry of scenario 2 without plants.
class GantryCollisionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ =
        World::Create(WithoutPlants(LoadScenario(RepoPath("scenarios/scenario2.yaml")))).release();
    checker_ = new RobotCollisionChecker(*world_);
  }
  static void TearDownTestSuite() {
    delete checker_;
    delete world_;
  }
  static World* world_;
  static RobotCollisionChecker* checker_;
};
World* GantryCollisionTest::world_ = nullptr;
RobotCollisionChecker* GantryCollisionTest::checker_ = nullptr;

TEST_F(GantryCollisionTest, ExtensionThroughTheCarriageIsByDesign) {
  internal::CollisionScene scene(*world_);
  const Eigen::VectorXd home = world_->HomeJoints();
  scene.SetJoints(home);
  const auto& links = world_->robot().links();
  bool through = false;
  for (const auto& a : scene.robot_geoms()) {
    for (const auto& b : scene.robot_geoms()) {
      if (links[a.link].name == "z_extension" && links[b.link].name == "x_carriage") {
        through = through || scene.Touching(a.geom, b.geom, 0.0);
      }
    }
  }
  ASSERT_TRUE(through) << "precondition: the extension cylinder overlaps the carriage beam";
  EXPECT_FALSE(checker_->InCollision(home)) << Join(checker_->CollidingPairs(home));
}

TEST_F(GantryCollisionTest, ForearmFoldedUpIntoTheExtensionCollides) {
  // The hanging arm's upper arm raised towards the ceiling and the forearm bent back in.
  Eigen::VectorXd q = world_->HomeJoints();
  q.tail<6>() << 0, M_PI / 2, -0.4, 0, 0, 0;
  const auto pairs = checker_->CollidingPairs(q);
  EXPECT_TRUE(checker_->InCollision(q));
  EXPECT_TRUE(Mentions(pairs, "z_extension")) << Join(pairs);
}

}  // namespace
}  // namespace nbv::sim
