#include "sim/renderer.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/motion/self_filter.h"
#include "core/motion/ur_kinematics.h"
#include "core/perception/depth_to_cloud.h"
#include "core/perception/fruit_mask.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"
#include "sim/rgbd_sensor.h"
#include "sim/scenario.h"
#include "sim/world.h"
#include "test_world.h"

namespace nbv::sim {
namespace {

using testing::BareStaticScenario;
using testing::RepoPath;
using testing::SetPaperStages;

// Depth of the floor plane z = 0 seen from T_W_C, per pixel, from the ray-plane intersection.
double FloorDepth(const Pose& T_W_C, const Intrinsics& k, int u, int v) {
  const Eigen::Vector3d ray_W = T_W_C.linear() * k.Unproject(u, v);  // z_C = 1
  if (ray_W.z() >= 0.0) return 0.0;
  return -T_W_C.translation().z() / ray_W.z();
}

TEST(RenderTest, FloorAtOneMetreReadsOneMetreWithNoiseOff) {
  const Scenario scenario = BareStaticScenario();
  const auto world = World::Create(scenario);
  auto renderer = Renderer::Create(*world);
  const Intrinsics k = world->CameraIntrinsics();
  // Straight down from 1 m, away from the pole and arm.
  const Pose T_W_C = LookAt(Eigen::Vector3d(-2.0, -2.0, 1.0), Eigen::Vector3d(-2.0, -2.0001, 0.0));
  const DepthImage depth = renderer->RenderDepth(T_W_C, k);
  double worst = 0.0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      worst = std::max(worst, std::abs(depth.at(u, v) - FloorDepth(T_W_C, k, u, v)));
    }
  }
  EXPECT_LT(worst, 1e-3) << "worst depth error on a plane at 1 m, metres";
}

TEST(RenderTest, ObliqueFloorDepthMatchesRayPlaneIntersection) {
  const Scenario scenario = BareStaticScenario();
  const auto world = World::Create(scenario);
  auto renderer = Renderer::Create(*world);
  const Intrinsics k = world->CameraIntrinsics();
  const Pose T_W_C = LookAt(Eigen::Vector3d(-2.5, -2.0, 0.8), Eigen::Vector3d(-1.5, -3.0, 0.0));
  const DepthImage depth = renderer->RenderDepth(T_W_C, k);
  int checked = 0;
  double worst_relative = 0.0;
  for (int v = 0; v < k.height; v += 3) {
    for (int u = 0; u < k.width; u += 3) {
      const double expected = FloorDepth(T_W_C, k, u, v);
      if (expected <= 0.0 || expected > 3.0) continue;
      worst_relative = std::max(worst_relative, std::abs(depth.at(u, v) - expected) / expected);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst_relative, 1e-3);
}

TEST(RenderTest, MujocoKinematicsAgreeWithDhFormula) {
  const Scenario scenario = BareStaticScenario();
  const auto world = World::Create(scenario);
  const mjModel* m = internal::Model(*world);
  mjData* d = mj_makeData(m);
  const int tool0 = mj_name2id(m, mjOBJ_BODY, "tool0");
  ASSERT_GE(tool0, 0);
  Pose T_W_base = Pose::Identity();
  T_W_base.translate(Eigen::Vector3d(0, 0, 0.86))
      .rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  Rng rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<double, 6> q;
    for (int i = 0; i < 6; ++i) {
      q[i] = rng.Uniform(-M_PI, M_PI);
      d->qpos[i] = q[i];
    }
    mj_kinematics(m, d);
    const Pose expected = T_W_base * motion::UrForwardKinematics(motion::DhParameters::Ur5e(), q);
    const Eigen::Vector3d position(d->xpos[3 * tool0], d->xpos[3 * tool0 + 1],
                                   d->xpos[3 * tool0 + 2]);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = d->xmat[9 * tool0 + 3 * r + c];
    }
    ASSERT_LT((position - expected.translation()).norm(), 1e-3) << "trial " << trial;
    ASSERT_LT(Eigen::AngleAxisd(R.transpose() * expected.linear()).angle(), 1e-3)
        << "trial " << trial;
  }
  mj_deleteData(d);
}

// What the trial relies on: with the renderer posed at the arm's joints, every robot pixel the
// camera sees lies on the robot model at those joints, so the self-filter removes it; filtering
// at other joints (the renderer's home pose) leaves most of it.
TEST(RenderTest, RobotRenderedAtPosedJointsIsRemovedByTheSelfFilterThere) {
  const Scenario scenario = BareStaticScenario();
  const auto world = World::Create(scenario);
  auto renderer = Renderer::Create(*world);
  const Intrinsics k = world->CameraIntrinsics();
  Eigen::VectorXd q = world->HomeJoints();
  q[0] += 1.2;  // shoulder pan: the arm swings well away from home
  q[1] -= 0.4;
  renderer->SetJoints(q);
  const Pose T_W_C = LookAt(Eigen::Vector3d(1.6, 1.4, 1.5), Eigen::Vector3d(0.0, 0.0, 1.0));
  DepthImage depth = renderer->RenderDepth(T_W_C, k);
  const LabelImage labels = renderer->RenderLabels(T_W_C, k);
  for (int v = 0; v < depth.height(); ++v) {
    for (int u = 0; u < depth.width(); ++u) {
      if (labels.at(u, v) != labels::kRobot) depth.at(u, v) = 0.0f;
    }
  }
  const PointCloud robot =
      perception::DepthToCloud(depth, k, T_W_C, scenario.config.camera.min_range_m,
                               scenario.config.camera.max_range_m, nullptr, nullptr);
  ASSERT_GT(robot.size(), 500u) << "test geometry: the camera must see the arm";
  const motion::SelfFilter filter(world->robot());
  const size_t left_at_q = filter.Apply(q, robot).cloud_W.size();
  EXPECT_LE(left_at_q, robot.size() / 100)
      << left_at_q << " of " << robot.size() << " robot points are not on the robot at q";
  const size_t left_at_home = filter.Apply(world->HomeJoints(), robot).cloud_W.size();
  EXPECT_GT(left_at_home, robot.size() / 2) << "the arm at q is not where it is at home";
}

// Scenario 1 with its plants, one renderer, and two views of it: from home, and from the side.
class DepthPassTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = World::Create(LoadScenario(RepoPath("scenarios/scenario1.yaml"))).release();
    renderer_ = Renderer::Create(*world_).release();
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete world_;
  }
  const Intrinsics k_ = world_->CameraIntrinsics();
  const Pose home_ = world_->CameraPose(world_->HomeJoints());
  const Pose oblique_ = LookAt(Eigen::Vector3d(1.6, 1.4, 1.5), Eigen::Vector3d(0.0, 0.0, 0.8));
  static World* world_;
  static Renderer* renderer_;
};
World* DepthPassTest::world_ = nullptr;
Renderer* DepthPassTest::renderer_ = nullptr;

// The depth-only pass (the projector's) renders without colour writes and lights; its depth must
// be the colour pass's, bit for bit, on plants, fruits, floor and arm.
TEST_F(DepthPassTest, GivesTheColourPassDepth) {
  for (const Pose& T_W_C : {home_, oblique_}) {
    const DepthImage colour_pass = renderer_->Render(T_W_C, k_).depth;
    const DepthImage depth_pass = renderer_->RenderDepth(T_W_C, k_);
    long differ = 0, seen = 0;
    for (int v = 0; v < k_.height; ++v) {
      for (int u = 0; u < k_.width; ++u) {
        seen += colour_pass.at(u, v) > 0.0f;
        differ += colour_pass.at(u, v) != depth_pass.at(u, v);
      }
    }
    EXPECT_GT(seen, k_.width * k_.height / 4) << "test geometry: the view must show the scene";
    EXPECT_EQ(differ, 0) << differ << " pixels' depth differs between the two passes";
  }
}

// The depth-only pass switches colour writes and lights off for itself only: the next colour pass
// draws as if it had not run.
TEST_F(DepthPassTest, LeavesTheNextColourPassUnchanged) {
  const RgbImage oblique_alone = renderer_->Render(oblique_, k_).rgb;
  const RgbImage home_before = renderer_->Render(home_, k_).rgb;
  ASSERT_FALSE(home_before == oblique_alone) << "test geometry: the two views must differ";
  renderer_->RenderDepth(oblique_, k_);
  EXPECT_TRUE(renderer_->Render(oblique_, k_).rgb == oblique_alone)
      << "a colour pass after a depth-only pass must draw colour, lit as before";
}

TEST(RenderTest, ShadowingLeavesAFlatFloorIntact) {
  const Scenario scenario = BareStaticScenario();
  Scenario shadowed = scenario;
  shadowed.config.noise.paper.shadowing.enabled = true;
  const auto world = World::Create(shadowed);
  auto renderer = Renderer::Create(*world);
  RgbdSensor sensor(*world, *renderer);
  Rng rng(1);
  const Pose T_W_C = LookAt(Eigen::Vector3d(-2.0, -2.0, 1.0), Eigen::Vector3d(-2.0, -2.0001, 0.0));
  const RgbdFrame frame = sensor.Capture(T_W_C, rng);
  int invalid = 0;
  for (const float z : frame.depth.values()) invalid += z == 0.0f;
  EXPECT_EQ(invalid, 0) << "pixels shadowed on a flat floor";
}

// The real scene of scenario 1 from home, noise off but for the projector shadow.
class Scenario1HomeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Scenario scenario = LoadScenario(RepoPath("scenarios/scenario1.yaml"));
    NoiseConfig& noise = scenario.config.noise;
    noise.profile = SensorProfile::kPaper;
    SetPaperStages(&noise.paper, false);
    noise.paper.shadowing.enabled = true;
    world_ = World::Create(scenario).release();
    renderer_ = Renderer::Create(*world_).release();
    RgbdSensor sensor(*world_, *renderer_);
    Rng rng(1);
    frame_ = new RgbdFrame(sensor.Capture(world_->CameraPose(world_->HomeJoints()), rng, true));
  }
  static void TearDownTestSuite() {
    delete frame_;
    delete renderer_;
    delete world_;
  }
  static World* world_;
  static Renderer* renderer_;
  static RgbdFrame* frame_;
};
World* Scenario1HomeTest::world_ = nullptr;
Renderer* Scenario1HomeTest::renderer_ = nullptr;
RgbdFrame* Scenario1HomeTest::frame_ = nullptr;

TEST_F(Scenario1HomeTest, HsvMaskFindsFruitsAndNothingElse) {
  const MaskImage mask = perception::FruitMask(frame_->rgb, world_->scenario().config.fruit_mask);
  long true_positive = 0, false_positive = 0, fruit_pixels = 0;
  std::map<int, long> false_by_label;
  for (int v = 0; v < mask.height(); ++v) {
    for (int u = 0; u < mask.width(); ++u) {
      const bool fruit = labels::IsFruit(frame_->labels.at(u, v));
      fruit_pixels += fruit;
      if (mask.at(u, v)) {
        (fruit ? true_positive : false_positive)++;
        if (!fruit) ++false_by_label[frame_->labels.at(u, v)];
      }
    }
  }
  ASSERT_GT(fruit_pixels, 2000) << "the home view must show fruits";
  const double precision = static_cast<double>(true_positive) / (true_positive + false_positive);
  const double recall = static_cast<double>(true_positive) / fruit_pixels;
  std::string confusions;
  for (const auto& [label, n] : false_by_label)
    confusions += " label " + std::to_string(label) + ": " + std::to_string(n);
  EXPECT_GE(precision, 0.98) << "false positives by label:" << confusions;
  EXPECT_GE(recall, 0.9) << fruit_pixels << " visible fruit pixels";
  RecordProperty("precision", std::to_string(precision));
  RecordProperty("recall", std::to_string(recall));
}

TEST_F(Scenario1HomeTest, FruitPixelsLieOnGroundTruthSurfaces) {
  const PointCloud cloud =
      perception::DepthToCloud(frame_->ideal_depth, frame_->intrinsics, frame_->T_W_C, 0.15, 3.0);
  // Same pixel order as the depth image: walk both together.
  std::vector<double> errors;
  size_t i = 0;
  for (int v = 0; v < frame_->ideal_depth.height(); ++v) {
    for (int u = 0; u < frame_->ideal_depth.width(); ++u) {
      const float z = frame_->ideal_depth.at(u, v);
      if (!(z >= 0.15f && z <= 3.0f)) continue;
      const Eigen::Vector3d& p = cloud.points[i++];
      const int label = frame_->labels.at(u, v);
      if (!labels::IsFruit(label) || (u + v) % 7 != 0) continue;
      const Fruit& fruit = *world_->fruits()[labels::FruitId(label)];
      double best = 1e9;
      for (const auto& s : fruit.surface_samples_W) best = std::min(best, (s - p).norm());
      errors.push_back(best);
    }
  }
  ASSERT_EQ(i, cloud.size());
  ASSERT_GT(errors.size(), 100u);
  std::sort(errors.begin(), errors.end());
  // Samples are ~2000 per fruit, a few mm apart: a point on the surface is within their spacing.
  EXPECT_LT(errors[errors.size() / 2], 0.003) << "median distance of fruit pixels to their fruit";
}

TEST_F(Scenario1HomeTest, LeavesOccludeSomeFruitSurfaceFromHome) {
  const Intrinsics& k = frame_->intrinsics;
  const Pose T_C_W = frame_->T_W_C.inverse();
  int fruits_partly_hidden = 0;
  for (const Fruit* fruit : world_->fruits()) {
    int in_view = 0, behind_leaf = 0;
    for (const auto& s_W : fruit->surface_samples_W) {
      const Eigen::Vector3d s_C = T_C_W * s_W;
      if (s_C.z() < 0.15) continue;
      const Eigen::Vector2d uv = k.Project(s_C);
      const int u = static_cast<int>(uv.x()), v = static_cast<int>(uv.y());
      if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
      ++in_view;
      if (frame_->labels.at(u, v) == labels::kLeaf &&
          frame_->ideal_depth.at(u, v) < s_C.z() - 0.01) {
        ++behind_leaf;
      }
    }
    if (in_view > 0 && behind_leaf > in_view / 10) ++fruits_partly_hidden;
  }
  EXPECT_GE(fruits_partly_hidden, 3) << "leaves must hide part of several fruits from home";
}

TEST_F(Scenario1HomeTest, ShadowedPixelsLieBesideANearerSurface) {
  // With the projector at +x, a shadowed pixel has a nearer occluder to its right (+u).
  int shadowed = 0, explained = 0;
  const DepthImage& ideal = frame_->ideal_depth;
  for (int v = 0; v < ideal.height(); ++v) {
    for (int u = 0; u < ideal.width(); ++u) {
      const float z = ideal.at(u, v);
      if (!(z >= 0.15f && z <= 3.0f) || frame_->depth.at(u, v) != 0.0f) continue;
      ++shadowed;
      for (int du = 1; du <= 80 && u + du < ideal.width(); ++du) {
        const float other = ideal.at(u + du, v);
        if (other > 0.0f && other < z - 0.01f) {
          ++explained;
          break;
        }
      }
    }
  }
  EXPECT_GT(shadowed, 100) << "the plants should cast projector shadows from home";
  EXPECT_GE(explained, 0.99 * shadowed) << explained << " of " << shadowed << " shadowed pixels";
}

TEST(RenderDeterminismTest, SameSeedSameNoisyDepth) {
  const Scenario scenario = LoadScenario(RepoPath("scenarios/scenario1.yaml"));
  const auto world = World::Create(scenario);
  auto renderer = Renderer::Create(*world);
  const Pose T_W_C = world->CameraPose(world->HomeJoints());
  Rng a(17), b(17), c(18);
  // Each capture is the first frame of its own sensor: the paper sines move from frame to frame.
  const RgbdFrame first = RgbdSensor(*world, *renderer).Capture(T_W_C, a);
  const RgbdFrame second = RgbdSensor(*world, *renderer).Capture(T_W_C, b);
  const RgbdFrame other = RgbdSensor(*world, *renderer).Capture(T_W_C, c);
  EXPECT_TRUE(first.depth == second.depth) << "same seed must give the same noisy depth";
  RgbdSensor sensor(*world, *renderer);
  Rng d(17), e(17);
  const RgbdFrame frame0 = sensor.Capture(T_W_C, d);
  const RgbdFrame frame1 = sensor.Capture(T_W_C, e);
  EXPECT_EQ(sensor.frames_captured(), 2);
  EXPECT_TRUE(frame0.depth == first.depth) << "a sensor's first frame is frame 0";
  EXPECT_FALSE(frame1.depth == frame0.depth) << "the paper sines must move to the next frame";
  EXPECT_TRUE(first.rgb == second.rgb);
  EXPECT_FALSE(first.depth == other.depth) << "another seed must give other noise";
}

}  // namespace
}  // namespace nbv::sim
