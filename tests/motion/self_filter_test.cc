#include "core/motion/self_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/common/error.h"
#include "core/config/yaml_archive.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

RobotModel StaticUr5e() {
  return RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf");
}

// The upper-arm cylinder (radius 0.054 m, length 0.31 m) at q = 0, worked out from the URDFs:
// base_link sits at z = 0.86 m turned 180 deg about z; upper_arm_link is 0.1625 m above it and
// turned +90 deg about x, so its (x, y, z) is (x, -z, y) of base_link; the cylinder centre
// (-0.2125, 0, 0.138) in the link is (-0.2125, -0.138, 0.1625) in base_link and
// (0.2125, 0.138, 1.0225) in the world, its axis (link x, turned by pitch 90 deg) is world -x.
const Eigen::Vector3d kUpperArmCentre_W(0.2125, 0.138, 1.0225);
constexpr double kUpperArmRadius = 0.054;

PointCloud CloudOf(const std::vector<Eigen::Vector3d>& points_W) {
  PointCloud cloud;
  cloud.points = points_W;
  return cloud;
}

SelfFilterConfig Padding(double padding_m) {
  SelfFilterConfig config;
  config.padding_m = padding_m;
  return config;
}

// The URDF derivation above, checked against the model, so that a change of the URDF shows here
// and not as a puzzling filter failure.
TEST(SelfFilterTest, UpperArmCylinderIsWhereTheTestsExpectIt) {
  const RobotModel robot = StaticUr5e();
  const int link = robot.LinkIndex("upper_arm_link");
  ASSERT_GE(link, 0);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  bool found = false;
  for (const RobotShape& shape : robot.links()[static_cast<size_t>(link)].collisions) {
    if (shape.type != RobotShape::Type::kCylinder || shape.size.x() != kUpperArmRadius) continue;
    const Pose T_W_S = robot.LinkPose(q, link) * shape.T_L_S;
    EXPECT_LT((T_W_S.translation() - kUpperArmCentre_W).norm(), 1e-12)
        << T_W_S.translation().transpose();
    EXPECT_LT((T_W_S.linear().col(2) + Eigen::Vector3d::UnitX()).norm(), 1e-12)
        << "axis " << T_W_S.linear().col(2).transpose();
    EXPECT_DOUBLE_EQ(shape.size.y(), 0.31);
    found = true;
  }
  EXPECT_TRUE(found) << "no cylinder of radius 0.054 m on upper_arm_link";
}

TEST(SelfFilterTest, PointInsideUpperArmIsRemoved) {
  const RobotModel robot = StaticUr5e();
  const SelfFilter filter(robot);
  const Eigen::Vector3d inside = kUpperArmCentre_W + Eigen::Vector3d(0.05, 0.0, 0.03);
  const SelfFilterResult result = filter.Apply(Eigen::VectorXd::Zero(6), CloudOf({inside}));
  EXPECT_EQ(result.num_removed, 1u);
  EXPECT_TRUE(result.cloud_W.empty());
}

TEST(SelfFilterTest, PointThreeCentimetresOutsideUpperArmStays) {
  const RobotModel robot = StaticUr5e();
  const SelfFilter filter(robot, Padding(0.02));
  // Straight up from the axis (world +z), 3 cm beyond the surface.
  const Eigen::Vector3d outside = kUpperArmCentre_W + Eigen::Vector3d(0, 0, kUpperArmRadius + 0.03);
  const SelfFilterResult result = filter.Apply(Eigen::VectorXd::Zero(6), CloudOf({outside}));
  EXPECT_EQ(result.num_removed, 0u);
  ASSERT_EQ(result.cloud_W.size(), 1u);
  EXPECT_EQ(result.cloud_W.points[0], outside);
}

TEST(SelfFilterTest, PaddingDecidesAPointOneCentimetreOutside) {
  const RobotModel robot = StaticUr5e();
  const Eigen::Vector3d near = kUpperArmCentre_W + Eigen::Vector3d(0, 0, kUpperArmRadius + 0.01);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(SelfFilter(robot, Padding(0.0)).Apply(q, CloudOf({near})).num_removed, 0u)
      << "padding 0 removes only points inside the robot";
  EXPECT_EQ(SelfFilter(robot, Padding(0.02)).Apply(q, CloudOf({near})).num_removed, 1u)
      << "padding 2 cm removes a point 1 cm from the surface";
}

TEST(SelfFilterTest, FilterFollowsTheJoints) {
  const RobotModel robot = StaticUr5e();
  const SelfFilter filter(robot);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[0] = M_PI;  // the shoulder pan turns the upper arm to the other side of the pole
  const SelfFilterResult result = filter.Apply(q, CloudOf({kUpperArmCentre_W}));
  EXPECT_EQ(result.num_removed, 0u);
}

TEST(SelfFilterTest, PoleIsFilteredUnlessFixedLinksAreExcluded) {
  const RobotModel robot = StaticUr5e();
  const Eigen::Vector3d in_pole(0.0, 0.0, 0.4);  // pole: 0.1 x 0.1 x 0.82 m box centred at 0.43 m
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(SelfFilter(robot).Apply(q, CloudOf({in_pole})).num_removed, 1u);
  SelfFilterConfig moving_only;
  moving_only.include_fixed_links = false;
  const SelfFilter filter(robot, moving_only);
  EXPECT_EQ(filter.Apply(q, CloudOf({in_pole})).num_removed, 0u);
  EXPECT_LT(filter.num_shapes(), SelfFilter(robot).num_shapes());
  EXPECT_EQ(filter.Apply(q, CloudOf({kUpperArmCentre_W})).num_removed, 1u)
      << "moving links are still filtered";
}

TEST(SelfFilterTest, ColorsAndFruitFlagsStayWithTheirPoints) {
  const RobotModel robot = StaticUr5e();
  const SelfFilter filter(robot);
  PointCloud cloud;
  const Eigen::Vector3d far(1.0, 1.0, 1.0);
  // Points 0, 2, 3 are on the robot, 1, 4, 5 are not.
  cloud.points = {kUpperArmCentre_W,
                  far,
                  kUpperArmCentre_W + Eigen::Vector3d(0.1, 0, 0),
                  Eigen::Vector3d(0, 0, 0.2),
                  far + Eigen::Vector3d(0, 0, 0.1),
                  far + Eigen::Vector3d(0, 0, 0.2)};
  for (int i = 0; i < 6; ++i) {
    cloud.colors.emplace_back(static_cast<std::uint8_t>(10 * i), static_cast<std::uint8_t>(i), 0);
    cloud.is_fruit.push_back(static_cast<std::uint8_t>(i % 2));
  }
  const SelfFilterResult result = filter.Apply(Eigen::VectorXd::Zero(6), cloud);
  EXPECT_EQ(result.num_removed, 3u);
  ASSERT_EQ(result.cloud_W.size(), 3u);
  ASSERT_EQ(result.cloud_W.colors.size(), 3u);
  ASSERT_EQ(result.cloud_W.is_fruit.size(), 3u);
  const int kept[] = {1, 4, 5};
  for (int k = 0; k < 3; ++k) {
    const size_t i = static_cast<size_t>(kept[k]);
    EXPECT_EQ(result.cloud_W.points[static_cast<size_t>(k)], cloud.points[i]) << "kept point " << k;
    EXPECT_EQ(result.cloud_W.colors[static_cast<size_t>(k)], cloud.colors[i]) << "kept point " << k;
    EXPECT_EQ(result.cloud_W.is_fruit[static_cast<size_t>(k)], cloud.is_fruit[i])
        << "kept point " << k;
  }
}

TEST(SelfFilterTest, CloudWithoutAttributesKeepsThemEmpty) {
  const RobotModel robot = StaticUr5e();
  const SelfFilterResult result = SelfFilter(robot).Apply(
      Eigen::VectorXd::Zero(6), CloudOf({kUpperArmCentre_W, Eigen::Vector3d(1, 1, 1)}));
  EXPECT_EQ(result.cloud_W.size(), 1u);
  EXPECT_TRUE(result.cloud_W.colors.empty());
  EXPECT_TRUE(result.cloud_W.is_fruit.empty());
}

TEST(SelfFilterTest, EmptyCloudGivesEmptyResult) {
  const RobotModel robot = StaticUr5e();
  const SelfFilterResult result = SelfFilter(robot).Apply(Eigen::VectorXd::Zero(6), PointCloud{});
  EXPECT_TRUE(result.cloud_W.empty());
  EXPECT_EQ(result.num_removed, 0u);
}

// Documented behaviour: non-finite points are never the robot's, so they are kept in place.
TEST(SelfFilterTest, NonFinitePointsAreKeptInPlace) {
  const RobotModel robot = StaticUr5e();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Eigen::Vector3d> points = {
      Eigen::Vector3d(nan, kUpperArmCentre_W.y(), kUpperArmCentre_W.z()), kUpperArmCentre_W,
      Eigen::Vector3d(kUpperArmCentre_W.x(), inf, kUpperArmCentre_W.z()),
      Eigen::Vector3d(-inf, -inf, -inf), Eigen::Vector3d(nan, nan, nan)};
  const SelfFilterResult result =
      SelfFilter(robot).Apply(Eigen::VectorXd::Zero(6), CloudOf(points));
  EXPECT_EQ(result.num_removed, 1u) << "only the finite point inside the upper arm goes";
  ASSERT_EQ(result.cloud_W.size(), 4u);
  EXPECT_TRUE(std::isnan(result.cloud_W.points[0].x()));
  EXPECT_TRUE(std::isinf(result.cloud_W.points[1].y()));
  EXPECT_TRUE(std::isinf(result.cloud_W.points[2].x()));
  EXPECT_TRUE(result.cloud_W.points[3].array().isNaN().all());
}

TEST(SelfFilterTest, RobotMaskMarksWhatApplyRemoves) {
  const RobotModel robot = StaticUr5e();
  const SelfFilter filter(robot);
  const std::vector<Eigen::Vector3d> points = {Eigen::Vector3d(1, 1, 1), kUpperArmCentre_W,
                                               Eigen::Vector3d(0, 0, 0.2)};
  EXPECT_EQ(filter.RobotMask(Eigen::VectorXd::Zero(6), points),
            (std::vector<std::uint8_t>{0, 1, 1}));
}

TEST(SelfFilterTest, ConfigReadsFromYamlWithRanges) {
  const SelfFilterConfig config =
      config::LoadYamlString<SelfFilterConfig>("padding_m: 0.05\ninclude_fixed_links: false\n");
  EXPECT_DOUBLE_EQ(config.padding_m, 0.05);
  EXPECT_FALSE(config.include_fixed_links);
  EXPECT_THROW(config::LoadYamlString<SelfFilterConfig>("padding_m: -0.01\n"), InputError);
}

TEST(SelfFilterDeathTest, NegativePaddingAborts) {
  const RobotModel robot = StaticUr5e();
  EXPECT_DEATH(SelfFilter(robot, Padding(-0.01)), "padding_m");
}

// A hand-made robot with one primitive of each kind at known world poses: on the fixed mount a
// 0.2 m cube at (0, 1, 0.5) turned 45 deg about z and a cylinder (radius 0.05 m, length 0.4 m,
// along z) at (-1, 0, 0.5); on a prismatic slider along x that starts at (1, 0, 0.5) a sphere of
// radius 0.1 m.
class PrimitiveRobotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One file pair per process: ctest -j runs the tests of this suite as concurrent processes,
    // and a shared path let one read the file while another was rewriting it.
    const std::string stem =
        ::testing::TempDir() + "nbvsc_self_filter_" + std::to_string(getpid()) + "_";
    mount_path_ = new std::string(stem + "mount.urdf");
    arm_path_ = new std::string(stem + "arm.urdf");
    std::ofstream(*mount_path_) << R"(<?xml version="1.0"?>
<robot name="fixture">
  <link name="world"/>
  <joint name="fixture_joint" type="fixed">
    <parent link="world"/><child link="fixture"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="fixture">
    <collision><origin xyz="0 1 0.5" rpy="0 0 0.7853981633974483"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
    <collision><origin xyz="-1 0 0.5" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="fixture"/><child link="arm_mount"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_mount"/>
</robot>
)";
    std::ofstream(*arm_path_) << R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="base"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="slider"/><origin xyz="1 0 0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="slider">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
</robot>
)";
  }
  static void TearDownTestSuite() {
    delete mount_path_;
    delete arm_path_;
  }

  RobotModel Robot() const { return RobotModel::Load(*mount_path_, *arm_path_); }

  // Whether p_W is removed at slider position `slide_m`.
  bool Removed(const Eigen::Vector3d& p_W, double padding_m, double slide_m = 0.0) const {
    const RobotModel robot = Robot();
    Eigen::VectorXd q(1);
    q[0] = slide_m;
    return SelfFilter(robot, Padding(padding_m)).Apply(q, CloudOf({p_W})).num_removed == 1;
  }

  // A point in the frame of the turned cube.
  static Eigen::Vector3d Cube(double x, double y, double z) {
    return Eigen::Vector3d(0, 1, 0.5) +
           Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(x, y, z);
  }

  static std::string* mount_path_;
  static std::string* arm_path_;
};

std::string* PrimitiveRobotTest::mount_path_ = nullptr;
std::string* PrimitiveRobotTest::arm_path_ = nullptr;

TEST_F(PrimitiveRobotTest, SphereRemovesWithinRadiusPlusPadding) {
  const Eigen::Vector3d centre(1, 0, 0.5);
  const Eigen::Vector3d direction = Eigen::Vector3d(1, -2, 2).normalized();
  EXPECT_TRUE(Removed(centre + (0.1 + 0.019) * direction, 0.02));
  EXPECT_FALSE(Removed(centre + (0.1 + 0.021) * direction, 0.02));
}

TEST_F(PrimitiveRobotTest, SphereMovesWithThePrismaticJoint) {
  EXPECT_FALSE(Removed(Eigen::Vector3d(1, 0, 0.5), 0.02, 0.5)) << "the sphere moved to x = 1.5";
  EXPECT_TRUE(Removed(Eigen::Vector3d(1.5, 0, 0.61), 0.02, 0.5));
}

TEST_F(PrimitiveRobotTest, TurnedBoxIsTestedInItsOwnFrame) {
  // On the cube's diagonal, 0.13 m from its centre: inside the turned cube (corner at 0.141 m),
  // outside the cube if it were not turned (face at 0.1 m, + padding 0).
  EXPECT_TRUE(Removed(Eigen::Vector3d(0.13, 1, 0.5), 0.0));
  // 1.5 cm in front of a face of the turned cube.
  EXPECT_TRUE(Removed(Cube(0.115, 0.0, 0.05), 0.02));
  EXPECT_FALSE(Removed(Cube(0.115, 0.0, 0.05), 0.01));
}

TEST_F(PrimitiveRobotTest, PaddedBoxHasRoundedEdges) {
  // 1.5 cm beyond two faces: 2.12 cm from the edge, outside a 2 cm padding although it lies
  // inside the box grown by 2 cm per face.
  EXPECT_FALSE(Removed(Cube(0.115, 0.115, 0.0), 0.02));
  // 1.3 cm beyond two faces: 1.84 cm from the edge.
  EXPECT_TRUE(Removed(Cube(0.113, 0.113, 0.0), 0.02));
}

TEST_F(PrimitiveRobotTest, CylinderCapsArePadded) {
  EXPECT_TRUE(Removed(Eigen::Vector3d(-1, 0, 0.5 + 0.2 + 0.019), 0.02));
  EXPECT_FALSE(Removed(Eigen::Vector3d(-1, 0, 0.5 + 0.2 + 0.021), 0.02));
  EXPECT_TRUE(Removed(Eigen::Vector3d(-1, 0, 0.5 - 0.2 - 0.019), 0.02));
  // Beyond the rim: 1.5 cm out radially and 1.5 cm beyond the cap, 2.12 cm from the rim.
  EXPECT_FALSE(Removed(Eigen::Vector3d(-1 + 0.065, 0, 0.5 + 0.215), 0.02));
  EXPECT_TRUE(Removed(Eigen::Vector3d(-1 + 0.063, 0, 0.5 + 0.213), 0.02));
}

}  // namespace
}  // namespace nbv::motion
