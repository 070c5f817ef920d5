#include "core/motion/reachability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/common/rng.h"
#include "core/motion/validity.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

Eigen::VectorXd RandomJoints(const RobotModel& robot, Rng& rng) {
  Eigen::VectorXd q(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    q[i] = rng.Uniform(robot.lower_limit(i), robot.upper_limit(i));
  }
  return q;
}

double RotationErrorRad(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Optical frame at eye looking at target, image x horizontal (as sim::LookAt).
Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// A camera in the aisle looking at a plant's upper part, as planners ask for.
Pose PlantView() { return LookAt(Eigen::Vector3d(0.2, 0.1, 0.8), Eigen::Vector3d(0.7, 0.0, 0.6)); }

bool WithinLimits(const RobotModel& robot, const Eigen::VectorXd& q) {
  for (int i = 0; i < robot.num_dofs(); ++i) {
    if (q[i] < robot.lower_limit(i) || q[i] > robot.upper_limit(i)) return false;
  }
  return true;
}

class RejectAll final : public CollisionChecker {
 public:
  bool InCollision(const Eigen::VectorXd&) const override { return true; }
  std::string name() const override { return "everything"; }
};

// Rejects one configuration (within 1e-9 per joint).
class RejectOne final : public CollisionChecker {
 public:
  explicit RejectOne(Eigen::VectorXd q) : q_(std::move(q)) {}
  bool InCollision(const Eigen::VectorXd& q) const override {
    return (q - q_).cwiseAbs().maxCoeff() < 1e-9;
  }
  std::string name() const override { return "one configuration"; }

 private:
  Eigen::VectorXd q_;
};

class ReachabilityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    static_robot_ =
        new RobotModel(RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf"));
    gantry_robot_ =
        new RobotModel(RobotModel::Load(kModels + "retractable_mount.urdf", kModels + "ur5e.urdf"));
  }
  static void TearDownTestSuite() {
    delete static_robot_;
    delete gantry_robot_;
  }

  // The camera pose reached by q.
  static Pose CameraPose(const RobotModel& robot, const Eigen::VectorXd& q) {
    return robot.LinkPose(q, robot.LinkIndex("camera_optical"));
  }

  static ::testing::AssertionResult Reproduces(const RobotModel& robot, const Eigen::VectorXd& q,
                                               const Pose& T_W_C) {
    const Pose T = CameraPose(robot, q);
    const double position_error = (T.translation() - T_W_C.translation()).norm();
    const double rotation_error = RotationErrorRad(T, T_W_C);
    if (position_error > 1e-9 || rotation_error > 1e-9) {
      return ::testing::AssertionFailure()
             << "the returned joints put the camera " << position_error << " m and "
             << rotation_error << " rad off the queried pose";
    }
    return ::testing::AssertionSuccess();
  }

  static RobotModel* static_robot_;
  static RobotModel* gantry_robot_;
};

RobotModel* ReachabilityTest::static_robot_ = nullptr;
RobotModel* ReachabilityTest::gantry_robot_ = nullptr;

TEST_F(ReachabilityTest, StaticCameraPosesFromForwardKinematicsAreReachedExactly) {
  const Reachability reachability(*static_robot_);
  Rng rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Pose T_W_C = CameraPose(*static_robot_, RandomJoints(*static_robot_, rng));
    const Eigen::VectorXd q_current = RandomJoints(*static_robot_, rng);
    const ReachabilityResult result = reachability.Query(T_W_C, q_current, rng);
    ASSERT_EQ(result.outcome, ReachabilityResult::Outcome::kReachable)
        << "trial " << trial << ": " << result.reason;
    EXPECT_TRUE(result.reason.empty());
    ASSERT_EQ(result.q.size(), 6);
    ASSERT_TRUE(Reproduces(*static_robot_, result.q, T_W_C)) << "trial " << trial;
    ASSERT_TRUE(WithinLimits(*static_robot_, result.q)) << "trial " << trial;
    EXPECT_EQ(result.candidates, 1) << "a static mount has one base pose";
  }
}

TEST_F(ReachabilityTest, StaticQueryReturnsTheCurrentJointsWhenTheyAlreadyReachThePose) {
  const Reachability reachability(*static_robot_);
  Rng rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomJoints(*static_robot_, rng);
    const ReachabilityResult result = reachability.Query(CameraPose(*static_robot_, q), q, rng);
    ASSERT_TRUE(result.reachable()) << result.reason;
    EXPECT_LT((result.q - q).cwiseAbs().maxCoeff(), 1e-7)
        << "trial " << trial << ": the nearest solution is the current configuration";
  }
}

TEST_F(ReachabilityTest, StaticPoseFarOutsideTheWorkspaceHasNoIkSolution) {
  const Reachability reachability(*static_robot_);
  Rng rng(9);
  const Pose T_W_C = MakePose(Eigen::Vector3d(3.0, 0.5, 1.0), Eigen::Quaterniond::Identity());
  const ReachabilityResult result = reachability.Query(T_W_C, Eigen::VectorXd::Zero(6), rng);
  EXPECT_EQ(result.outcome, ReachabilityResult::Outcome::kNoIkSolution);
  EXPECT_FALSE(result.reachable());
  EXPECT_EQ(result.q.size(), 0);
  EXPECT_EQ(result.reason.rfind("no IK solution for the camera at (3.000, 0.500, 1.000)", 0), 0u)
      << result.reason;
  EXPECT_NE(result.reason.find(" m from the shoulder"), std::string::npos) << result.reason;
  EXPECT_STREQ(ToString(result.outcome), "no IK solution");
}

TEST_F(ReachabilityTest, NonFinitePoseHasNoIkSolution) {
  const Reachability reachability(*static_robot_);
  Rng rng(9);
  Pose T_W_C = Pose::Identity();
  T_W_C.translation().z() = std::numeric_limits<double>::quiet_NaN();
  const ReachabilityResult result = reachability.Query(T_W_C, Eigen::VectorXd::Zero(6), rng);
  EXPECT_EQ(result.outcome, ReachabilityResult::Outcome::kNoIkSolution);
  EXPECT_NE(result.reason.find("not finite"), std::string::npos) << result.reason;
}

TEST_F(ReachabilityTest, ValidityRejectingEverythingGivesAllSolutionsInvalid) {
  const Reachability reachability(*static_robot_);
  const RejectAll reject_all;
  StateValidity validity(*static_robot_);
  validity.Add(&reject_all);
  Rng rng(10);
  const Pose T_W_C = CameraPose(*static_robot_, RandomJoints(*static_robot_, rng));
  const ReachabilityResult result =
      reachability.Query(T_W_C, Eigen::VectorXd::Zero(6), rng, &validity);
  EXPECT_EQ(result.outcome, ReachabilityResult::Outcome::kAllSolutionsInvalid);
  EXPECT_GT(result.solutions, 0);
  EXPECT_EQ(result.validity_checks, result.solutions) << "every solution must have been tried";
  EXPECT_NE(result.reason.find("in collision with everything"), std::string::npos) << result.reason;
  EXPECT_EQ(result.q.size(), 0);
}

TEST_F(ReachabilityTest, ValidityRejectingTheNearestSolutionGivesTheNextOne) {
  const Reachability reachability(*static_robot_);
  Rng rng(11);
  const Eigen::VectorXd q = RandomJoints(*static_robot_, rng);
  const Pose T_W_C = CameraPose(*static_robot_, q);
  const ReachabilityResult nearest = reachability.Query(T_W_C, q, rng);
  ASSERT_TRUE(nearest.reachable()) << nearest.reason;
  const RejectOne reject(nearest.q);
  StateValidity validity(*static_robot_);
  validity.Add(&reject);
  const ReachabilityResult result = reachability.Query(T_W_C, q, rng, &validity);
  ASSERT_TRUE(result.reachable()) << result.reason;
  EXPECT_EQ(result.validity_checks, 2);
  EXPECT_GT((result.q - nearest.q).norm(), 1e-3) << "must be another solution";
  EXPECT_TRUE(Reproduces(*static_robot_, result.q, T_W_C));
  EXPECT_GE((result.q - q).norm(), (nearest.q - q).norm());
}

TEST_F(ReachabilityTest, GantryBasePoseFollowsTheModelsForwardKinematics) {
  const Reachability reachability(*gantry_robot_);
  ASSERT_EQ(reachability.num_mount_dofs(), 3);
  const int base = gantry_robot_->LinkIndex("base_link");
  Rng rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomJoints(*gantry_robot_, rng);
    const Pose expected = gantry_robot_->LinkPose(q, base);
    const Pose actual = reachability.BasePose(q.head(3));
    EXPECT_TRUE(actual.matrix().isApprox(expected.matrix(), 1e-12)) << "trial " << trial;
  }
}

TEST_F(ReachabilityTest, GantryCameraPosesFromForwardKinematicsAreReachedExactly) {
  const Reachability reachability(*gantry_robot_);
  Rng rng(13);
  int reachable = 0;
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd q = RandomJoints(*gantry_robot_, rng);
    const Pose T_W_C = CameraPose(*gantry_robot_, q);
    const ReachabilityResult result = reachability.Query(T_W_C, q, rng);
    if (!result.reachable()) continue;
    ++reachable;
    ASSERT_EQ(result.q.size(), 9);
    ASSERT_TRUE(Reproduces(*gantry_robot_, result.q, T_W_C)) << "trial " << trial;
    ASSERT_TRUE(WithinLimits(*gantry_robot_, result.q)) << "trial " << trial;
  }
  // The sampled gantry positions need not contain the one that generated the pose, but most
  // random arm poses are reachable from some candidate near the wrist.
  EXPECT_GE(reachable, trials * 95 / 100) << reachable << " of " << trials;
}

TEST_F(ReachabilityTest, GantrySameSeedGivesTheSameAnswer) {
  const Reachability reachability(*gantry_robot_);
  const Pose T_W_C = PlantView();
  Eigen::VectorXd q_current = Eigen::VectorXd::Zero(9);
  q_current.tail(6) << 0.0, -1.0, 1.2, 0.4, 1.5, 0.0;
  Rng rng_a(99), rng_b(99);
  const ReachabilityResult a = reachability.Query(T_W_C, q_current, rng_a);
  const ReachabilityResult b = reachability.Query(T_W_C, q_current, rng_b);
  ASSERT_TRUE(a.reachable()) << a.reason;
  ASSERT_TRUE(b.reachable()) << b.reason;
  EXPECT_EQ(a.q, b.q) << "bitwise identical joints";
  EXPECT_EQ(rng_a.NextU64(), rng_b.NextU64()) << "and the same number of draws";
}

TEST_F(ReachabilityTest, GantryFirstCandidatePutsTheBaseAboveAndBehindTheCamera) {
  ReachabilityConfig config;
  config.num_mount_candidates = 1;
  const Reachability reachability(*gantry_robot_, config);
  const Pose T_W_C = PlantView();
  Rng rng(5), untouched(5);
  const ReachabilityResult result = reachability.Query(T_W_C, Eigen::VectorXd::Zero(9), rng);
  ASSERT_TRUE(result.reachable()) << result.reason;
  EXPECT_TRUE(Reproduces(*gantry_robot_, result.q, T_W_C));
  const Eigen::Vector3d base = reachability.BasePose(result.q.head(3)).translation();
  const Eigen::Vector3d view = T_W_C.linear().col(2);
  EXPECT_LT((base - T_W_C.translation()).head<2>().dot(view.head<2>()), 0.0)
      << "base " << base.transpose() << " is not behind the camera";
  EXPECT_GT(base.z(), T_W_C.translation().z());
  EXPECT_EQ(rng.NextU64(), untouched.NextU64()) << "the first candidate draws nothing";
}

TEST_F(ReachabilityTest, GantryValidityRejectingEverythingNamesTheMountCandidates) {
  const Reachability reachability(*gantry_robot_);
  const RejectAll reject_all;
  StateValidity validity(*gantry_robot_);
  validity.Add(&reject_all);
  Rng rng(6);
  const ReachabilityResult result =
      reachability.Query(PlantView(), Eigen::VectorXd::Zero(9), rng, &validity);
  EXPECT_EQ(result.outcome, ReachabilityResult::Outcome::kAllSolutionsInvalid);
  EXPECT_EQ(result.candidates, ReachabilityConfig().num_mount_candidates);
  EXPECT_NE(result.reason.find("mount positions are invalid"), std::string::npos) << result.reason;
}

TEST_F(ReachabilityTest, GantryPoseBeyondEveryCandidateHasNoIkSolution) {
  const Reachability reachability(*gantry_robot_);
  Rng rng(14);
  const Pose T_W_C = LookAt(Eigen::Vector3d(3.5, 0.0, 0.5), Eigen::Vector3d(4.0, 0.0, 0.5));
  const ReachabilityResult result = reachability.Query(T_W_C, Eigen::VectorXd::Zero(9), rng);
  EXPECT_EQ(result.outcome, ReachabilityResult::Outcome::kNoIkSolution);
  EXPECT_NE(result.reason.find("from any of 12 mount positions"), std::string::npos)
      << result.reason;
}

TEST_F(ReachabilityTest, ConfigOutsideItsRangesIsAProgrammerError) {
  ReachabilityConfig config;
  config.num_mount_candidates = 0;
  EXPECT_DEATH(Reachability(*gantry_robot_, config), "num_mount_candidates");
}

}  // namespace
}  // namespace nbv::motion
