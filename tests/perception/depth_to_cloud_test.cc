#include "core/perception/depth_to_cloud.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace nbv::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A small camera: 16x12, 60 degrees horizontal.
Intrinsics SmallCamera() { return Intrinsics::FromHorizontalFov(16, 12, 60.0 * kPi / 180.0); }

// Camera-frame point of pixel (u, v) at depth z, written out from the pinhole model.
Eigen::Vector3d PixelPoint(const Intrinsics& k, int u, int v, double z) {
  return {(u + 0.5 - k.cx) / k.fx * z, (v + 0.5 - k.cy) / k.fy * z, z};
}

TEST(DepthToCloudTest, PlaneAtKnownDepthInCameraFrame) {
  const Intrinsics k = SmallCamera();
  const DepthImage depth(k.width, k.height, 1, 1.5f);
  const PointCloud cloud = DepthToCloud(depth, k, Pose::Identity(), 0.15, 3.0);
  ASSERT_EQ(cloud.size(), static_cast<size_t>(k.width * k.height)) << "every pixel is valid";
  EXPECT_TRUE(cloud.colors.empty()) << "no colour image given";
  EXPECT_TRUE(cloud.is_fruit.empty()) << "no fruit mask given";
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d& p = cloud.points[v * k.width + u];  // row-major, nothing skipped
      const Eigen::Vector3d expected = PixelPoint(k, u, v, 1.5);
      EXPECT_NEAR(p.z(), 1.5, 1e-12) << "pixel (" << u << ", " << v << "): z is the depth";
      EXPECT_NEAR((p - expected).norm(), 0.0, 1e-12) << "pixel (" << u << ", " << v << ")";
    }
  }
}

// Camera at t, rotated +90 degrees about the world x axis: camera x -> world x, camera y ->
// world z, camera z (forward) -> world -y. So p_W = t + (x_C, -z_C, y_C).
TEST(DepthToCloudTest, AxisAlignedRotationAndTranslation) {
  const Intrinsics k = SmallCamera();
  const DepthImage depth(k.width, k.height, 1, 1.5f);
  const Eigen::Vector3d t(1.0, 2.0, 3.0);
  const Pose T_W_C =
      MakePose(t, Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())));
  const PointCloud cloud_W = DepthToCloud(depth, k, T_W_C, 0.15, 3.0);
  ASSERT_EQ(cloud_W.size(), static_cast<size_t>(k.width * k.height));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d p_C = PixelPoint(k, u, v, 1.5);
      const Eigen::Vector3d expected_W = t + Eigen::Vector3d(p_C.x(), -p_C.z(), p_C.y());
      const Eigen::Vector3d& p_W = cloud_W.points[v * k.width + u];
      EXPECT_NEAR((p_W - expected_W).norm(), 0.0, 1e-12)
          << "pixel (" << u << ", " << v << "): world point " << p_W.transpose() << ", expected "
          << expected_W.transpose();
    }
  }
}

// A general pose: the fronto-parallel plane z_C = 1.5 becomes the world plane with normal R e_z at
// distance 1.5 from the camera centre, and ranges from the centre are preserved.
TEST(DepthToCloudTest, GeneralPoseKeepsPlaneAndRanges) {
  const Intrinsics k = SmallCamera();
  const DepthImage depth(k.width, k.height, 1, 1.5f);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()));
  const Eigen::Vector3d t(-0.4, 0.9, 1.3);
  const PointCloud cloud_W = DepthToCloud(depth, k, MakePose(t, q), 0.15, 3.0);
  const Eigen::Vector3d normal_W = q.toRotationMatrix().col(2);
  ASSERT_EQ(cloud_W.size(), static_cast<size_t>(k.width * k.height));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d& p_W = cloud_W.points[v * k.width + u];
      EXPECT_NEAR(normal_W.dot(p_W - t), 1.5, 1e-12)
          << "pixel (" << u << ", " << v << ") off plane";
      EXPECT_NEAR((p_W - t).norm(), PixelPoint(k, u, v, 1.5).norm(), 1e-12)
          << "pixel (" << u << ", " << v << "): range from the camera centre changed";
    }
  }
}

TEST(DepthToCloudTest, SkipsInvalidAndOutOfRangePixels) {
  const Intrinsics k = Intrinsics::FromHorizontalFov(9, 1, 60.0 * kPi / 180.0);
  DepthImage depth(9, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float in[9] = {0.0f, 0.1f, 0.15f, 1.0f, 3.0f, 3.5f, nan, inf, -1.0f};
  for (int u = 0; u < 9; ++u) depth.at(u, 0) = in[u];
  const PointCloud cloud = DepthToCloud(depth, k, Pose::Identity(), 0.15, 3.0);
  ASSERT_EQ(cloud.size(), 3u) << "only 0.15, 1.0 and 3.0 lie in [0.15, 3.0]";
  EXPECT_NEAR(cloud.points[0].z(), 0.15, 1e-6);
  EXPECT_NEAR(cloud.points[1].z(), 1.0, 1e-12);
  EXPECT_NEAR(cloud.points[2].z(), 3.0, 1e-12);
  EXPECT_NEAR(cloud.points[1].x(), PixelPoint(k, 3, 0, 1.0).x(), 1e-12) << "pixel 3 kept";
}

TEST(DepthToCloudTest, ZeroDepthSkippedEvenWithZeroMinRange) {
  const Intrinsics k = SmallCamera();
  const DepthImage depth(k.width, k.height, 1, 0.0f);
  EXPECT_TRUE(DepthToCloud(depth, k, Pose::Identity(), 0.0, 3.0).empty())
      << "0 marks an invalid pixel, not a point at the camera centre";
}

// Each pixel's colour encodes its own (u, v); the point's position tells which pixel it came from.
TEST(DepthToCloudTest, ColoursAndFruitFlagsLineUpWithPixels) {
  const Intrinsics k = SmallCamera();
  DepthImage depth(k.width, k.height, 1, 1.0f);
  RgbImage rgb(k.width, k.height, 3);
  MaskImage mask(k.width, k.height, 1, 0);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      rgb.at(u, v, 0) = static_cast<std::uint8_t>(u);
      rgb.at(u, v, 1) = static_cast<std::uint8_t>(v);
      rgb.at(u, v, 2) = 200;
      mask.at(u, v) = (u * 3 + v) % 4 == 0 ? 1 : 0;
      if ((u + 2 * v) % 5 == 0) depth.at(u, v) = 0.0f;  // holes shift later points' indices
    }
  }
  const PointCloud cloud = DepthToCloud(depth, k, Pose::Identity(), 0.15, 3.0, &rgb, &mask);
  ASSERT_EQ(cloud.colors.size(), cloud.size());
  ASSERT_EQ(cloud.is_fruit.size(), cloud.size());
  ASSERT_LT(cloud.size(), static_cast<size_t>(k.width * k.height)) << "holes were skipped";
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    const int u = static_cast<int>(std::floor(p.x() / p.z() * k.fx + k.cx));
    const int v = static_cast<int>(std::floor(p.y() / p.z() * k.fy + k.cy));
    EXPECT_EQ(cloud.colors[i].x(), u) << "point " << i << " got another pixel's colour";
    EXPECT_EQ(cloud.colors[i].y(), v) << "point " << i << " got another pixel's colour";
    EXPECT_EQ(cloud.colors[i].z(), 200);
    EXPECT_EQ(cloud.is_fruit[i], mask.at(u, v))
        << "point " << i << " from pixel (" << u << ", " << v << ") got another pixel's fruit flag";
  }
}

}  // namespace
}  // namespace nbv::perception
