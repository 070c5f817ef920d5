#include "core/motion/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/motion/ur_kinematics.h"
#include "tests/harness/test_files.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

std::array<double, 6> ArmJoints(const Eigen::VectorXd& q) {
  std::array<double, 6> arm;
  for (int i = 0; i < 6; ++i) arm[i] = q[q.size() - 6 + i];
  return arm;
}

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

TEST(RobotModelTest, StaticArmHasSixJointsWithUr5eLimits) {
  const RobotModel robot = RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf");
  ASSERT_EQ(robot.num_dofs(), 6);
  const char* names[] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                         "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(robot.dof_name(i), names[i]);
    const double limit = i == 2 ? M_PI : 2 * M_PI;
    EXPECT_NEAR(robot.upper_limit(i), limit, 1e-12) << names[i];
    EXPECT_NEAR(robot.lower_limit(i), -limit, 1e-12) << names[i];
    EXPECT_NEAR(robot.velocity_limit(i), M_PI, 1e-12) << names[i];
  }
}

// The model's tool0 against the DH formula T06 composed with the mount: the URDF joint origins
// are the DH parameters, so they must agree to rounding.
TEST(RobotModelTest, StaticArmForwardKinematicsEqualsDhFormula) {
  const RobotModel robot = RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf");
  const int tool0 = robot.LinkIndex("tool0");
  ASSERT_GE(tool0, 0);
  Pose T_W_base = Pose::Identity();
  T_W_base.translate(Eigen::Vector3d(0, 0, 0.86))
      .rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  Rng rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::VectorXd q = RandomJoints(robot, rng);
    const Pose expected = T_W_base * UrForwardKinematics(DhParameters::Ur5e(), ArmJoints(q));
    const Pose actual = robot.LinkPose(q, tool0);
    ASSERT_LT((actual.translation() - expected.translation()).norm(), 1e-9) << "trial " << trial;
    ASSERT_LT(RotationErrorRad(actual, expected), 1e-9) << "trial " << trial;
  }
}

TEST(RobotModelTest, DhToolPointAtZeroMatchesPublishedValue) {
  const Pose T06 = UrForwardKinematics(DhParameters::Ur5e(), {0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(T06.translation().isApprox(Eigen::Vector3d(-0.8172, -0.2329, 0.0628), 1e-9))
      << T06.translation().transpose();
}

TEST(RobotModelTest, CameraSitsTwoCentimetresAlongToolZ) {
  const RobotModel robot = RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf");
  Rng rng(5);
  const Eigen::VectorXd q = RandomJoints(robot, rng);
  const auto poses = robot.LinkPoses(q);
  const Pose& tool0 = poses[robot.LinkIndex("tool0")];
  const Pose& camera = poses[robot.LinkIndex("camera_optical")];
  EXPECT_TRUE(
      (camera.translation() - tool0.translation()).isApprox(0.02 * tool0.linear().col(2), 1e-12));
  EXPECT_TRUE(camera.linear().col(2).isApprox(tool0.linear().col(2), 1e-12))
      << "optical z = tool z";
  EXPECT_TRUE(camera.linear().col(0).isApprox(-tool0.linear().col(0), 1e-12))
      << "optical x = -tool x";
}

TEST(RobotModelTest, RetractableArmHangsFromGantryAtWorldCoordinates) {
  const RobotModel robot =
      RobotModel::Load(kModels + "retractable_mount.urdf", kModels + "ur5e.urdf");
  ASSERT_EQ(robot.num_dofs(), 9);
  EXPECT_EQ(robot.dof_name(0), "x_move_joint");
  EXPECT_EQ(robot.dof_type(2), JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(robot.lower_limit(2), 0.0);
  EXPECT_DOUBLE_EQ(robot.upper_limit(2), 0.5);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(9);
  q.head<3>() << 0.3, -0.6, 0.4;
  const Pose base = robot.LinkPose(q, robot.LinkIndex("base_link"));
  EXPECT_TRUE(base.translation().isApprox(Eigen::Vector3d(0.3, -0.6, 1.69 - 0.4), 1e-12))
      << base.translation().transpose();
  EXPECT_NEAR(base.linear().col(2).z(), -1.0, 1e-12) << "the arm must point down";
  // And the arm itself is still the DH chain.
  Rng rng(2);
  const Eigen::VectorXd r = RandomJoints(robot, rng);
  const auto poses = robot.LinkPoses(r);
  const Pose relative =
      poses[robot.LinkIndex("base_link")].inverse() * poses[robot.LinkIndex("tool0")];
  const Pose expected = UrForwardKinematics(DhParameters::Ur5e(), ArmJoints(r));
  EXPECT_LT((relative.translation() - expected.translation()).norm(), 1e-9);
}

// Each link pose as the composition of Eigen isometries: the parent's pose times the joint frame
// times the joint's rotation or translation.
std::vector<Pose> ComposedLinkPoses(const RobotModel& robot, const Eigen::VectorXd& q) {
  std::vector<Pose> T_W_L;
  for (const RobotLink& link : robot.links()) {
    Pose T_P_L = link.T_P_J;
    if (link.joint_type == JointType::kRevolute) {
      T_P_L = T_P_L * Eigen::AngleAxisd(q[link.dof], link.axis);
    } else if (link.joint_type == JointType::kPrismatic) {
      T_P_L = T_P_L * Eigen::Translation3d(q[link.dof] * link.axis);
    }
    T_W_L.push_back(link.parent >= 0 ? T_W_L[static_cast<size_t>(link.parent)] * T_P_L : T_P_L);
  }
  return T_W_L;
}

// LinkPoses computes the composition's operations without its temporaries: the poses must be
// those of the composition bit for bit (results depend on them), on both mounts, whether the
// output vector is new or reused.
TEST(RobotModelTest, LinkPosesAreTheComposedIsometriesBitForBit) {
  for (const std::string mount : {"static_mount.urdf", "retractable_mount.urdf"}) {
    const RobotModel robot = RobotModel::Load(kModels + mount, kModels + "ur5e.urdf");
    Rng rng(31);
    std::vector<Pose> reused;
    for (int trial = 0; trial < 20000; ++trial) {
      const Eigen::VectorXd q = RandomJoints(robot, rng);
      const std::vector<Pose> expected = ComposedLinkPoses(robot, q);
      robot.LinkPoses(q, &reused);
      const std::vector<Pose> fresh = robot.LinkPoses(q);
      ASSERT_EQ(fresh.size(), expected.size());
      ASSERT_EQ(reused.size(), expected.size());
      for (size_t i = 0; i < expected.size(); ++i) {
        ASSERT_TRUE(fresh[i].matrix() == expected[i].matrix())
            << mount << ", link " << robot.links()[i].name << ", trial " << trial << ":\n"
            << fresh[i].matrix() << "\nexpected\n"
            << expected[i].matrix();
        ASSERT_TRUE(reused[i].matrix() == expected[i].matrix())
            << mount << ", link " << robot.links()[i].name << ", trial " << trial
            << " (reused output)";
      }
    }
  }
}

TEST(RobotModelTest, MissingUrdfIsInputErrorNamingTheFile) {
  try {
    RobotModel::Load("/nonexistent/mount.urdf", kModels + "ur5e.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/mount.urdf: cannot open URDF file");
  }
}

TEST(RobotModelTest, MountWithoutArmMountLinkIsRejected) {
  const std::string path =
      harness::testing::MakeTempDir("mount_without_attachment") + "/mount.urdf";
  std::ofstream(path) << "<robot name=\"m\"><link name=\"world\"/></robot>\n";
  try {
    RobotModel::Load(path, kModels + "ur5e.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": the mount has no link named 'arm_mount'");
  }
}

}  // namespace
}  // namespace nbv::motion
