#include "core/perception/depth_to_cloud.h"

#include <cmath>

#include "core/common/check.h"

namespace nbv::perception {

PointCloud DepthToCloud(const DepthImage& depth, const Intrinsics& intrinsics, const Pose& T_W_C,
                        double min_range_m, double max_range_m, const RgbImage* rgb,
                        const MaskImage* fruit_mask) {
  NBV_CHECK_MSG(depth.channels() == 1, "depth image must have one channel");
  NBV_CHECK_MSG(depth.width() == intrinsics.width && depth.height() == intrinsics.height,
                "depth image size differs from the intrinsics");
  if (rgb != nullptr) {
    NBV_CHECK_MSG(
        rgb->width() == depth.width() && rgb->height() == depth.height() && rgb->channels() == 3,
        "colour image must be three-channel and the size of the depth image");
  }
  if (fruit_mask != nullptr) {
    NBV_CHECK_MSG(fruit_mask->width() == depth.width() && fruit_mask->height() == depth.height() &&
                      fruit_mask->channels() == 1,
                  "fruit mask must be one-channel and the size of the depth image");
  }

  // z > 0 as well: 0 marks an invalid pixel even when min_range_m is 0.
  const auto valid = [&](float z) {
    return std::isfinite(z) && z > 0.0f && z >= min_range_m && z <= max_range_m;
  };
  // The points counted first, so that each vector is allocated once at its size: grown point by
  // point, a cloud's vectors doubled up to twice its size, and the old and the new buffer were
  // both alive at the last doubling (heaptrack: the peak of a scenario-3 trial's heap fell there).
  size_t count = 0;
  for (int v = 0; v < depth.height(); ++v) {
    for (int u = 0; u < depth.width(); ++u) count += valid(depth.at(u, v)) ? 1 : 0;
  }
  PointCloud cloud_W;
  cloud_W.points.reserve(count);
  if (rgb != nullptr) cloud_W.colors.reserve(count);
  if (fruit_mask != nullptr) cloud_W.is_fruit.reserve(count);
  for (int v = 0; v < depth.height(); ++v) {
    for (int u = 0; u < depth.width(); ++u) {
      const float z = depth.at(u, v);
      if (!valid(z)) continue;
      const Eigen::Vector3d p_C = static_cast<double>(z) * intrinsics.Unproject(u, v);
      cloud_W.points.push_back(T_W_C * p_C);
      if (rgb != nullptr) {
        cloud_W.colors.emplace_back(rgb->at(u, v, 0), rgb->at(u, v, 1), rgb->at(u, v, 2));
      }
      if (fruit_mask != nullptr) cloud_W.is_fruit.push_back(fruit_mask->at(u, v) != 0 ? 1 : 0);
    }
  }
  return cloud_W;
}

}  // namespace nbv::perception
