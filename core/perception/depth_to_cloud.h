#pragma once

#include "core/geometry/image.h"
#include "core/geometry/intrinsics.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"

namespace nbv::perception {

// World-frame points of the valid depth pixels (finite, in [min_range_m, max_range_m]), with
// T_W_C the pose of the optical frame (x right, y down, z forward). `rgb` (optional) colours the
// points; `fruit_mask` (optional) sets is_fruit. Both must match the depth size when given.
PointCloud DepthToCloud(const DepthImage& depth, const Intrinsics& intrinsics, const Pose& T_W_C,
                        double min_range_m, double max_range_m, const RgbImage* rgb = nullptr,
                        const MaskImage* fruit_mask = nullptr);

}  // namespace nbv::perception
