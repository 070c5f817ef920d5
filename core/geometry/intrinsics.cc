#include "core/geometry/intrinsics.h"

#include <cmath>

#include "core/common/check.h"

namespace nbv {

Intrinsics Intrinsics::FromHorizontalFov(int width, int height, double hfov_rad) {
  NBV_CHECK(width > 0 && height > 0 && hfov_rad > 0.0 && hfov_rad < M_PI);
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = (width / 2.0) / std::tan(hfov_rad / 2.0);
  k.fy = k.fx;
  k.cx = width / 2.0;
  k.cy = height / 2.0;
  return k;
}

double Intrinsics::VerticalFovRad() const { return 2.0 * std::atan((height / 2.0) / fy); }

}  // namespace nbv
