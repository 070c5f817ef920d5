#include "core/geometry/intrinsics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nbv {
namespace {

TEST(IntrinsicsTest, EightyDegreeCameraHasBaselineFocalLength) {
  const Intrinsics k = Intrinsics::FromHorizontalFov(640, 480, 80.0 * M_PI / 180.0);
  EXPECT_NEAR(k.fx, 381.36, 0.01)
      << "baseline camera: fx = fy = 320 / tan(40 deg) ~ 381.4 px for 640 px and HFOV 80 deg";
  EXPECT_DOUBLE_EQ(k.fx, k.fy);
  EXPECT_DOUBLE_EQ(k.cx, 320.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
  EXPECT_NEAR(k.VerticalFovRad() * 180.0 / M_PI, 64.4, 0.1);
}

TEST(IntrinsicsTest, ProjectInvertsUnproject) {
  const Intrinsics k = Intrinsics::FromHorizontalFov(640, 480, 1.2);
  const Eigen::Vector3d p = 2.5 * k.Unproject(17, 301);
  const Eigen::Vector2d uv = k.Project(p);
  EXPECT_NEAR(uv.x(), 17.5, 1e-12);
  EXPECT_NEAR(uv.y(), 301.5, 1e-12);
}

}  // namespace
}  // namespace nbv
