#include "sim/sensor_noise.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nbv::sim {
namespace {

// A depth value is a measurement when it is a finite, positive number; 0 marks "no measurement" and
// NaN, inf and negative values are treated the same way.
bool IsValidDepth(float z) { return std::isfinite(z) && z > 0.0f; }

// Writes `z` as a float depth, or 0 when it is not a valid depth (negative, NaN, inf, or out of
// float range).
float ToDepth(double z) {
  const float f = static_cast<float>(z);
  return IsValidDepth(f) ? f : 0.0f;
}

}  // namespace

void ApplyRangeLimits(double min_m, double max_m, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  for (float& z : depth->values()) {
    if (!IsValidDepth(z) || z < min_m || z > max_m) z = 0.0f;
  }
}

void ApplyProjectorShadow(const ShadowingConfig& config, const Intrinsics& camera,
                          const Intrinsics& projector, const DepthImage& projector_depth,
                          DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  NBV_CHECK_MSG(depth->width() == camera.width && depth->height() == camera.height,
                "depth image size differs from the camera intrinsics");
  NBV_CHECK_MSG(
      projector_depth.width() == projector.width && projector_depth.height() == projector.height,
      "projector depth image size differs from the projector intrinsics");
  NBV_CHECK(depth->channels() == 1 && projector_depth.channels() == 1);

  const Eigen::Vector3d p_C_P(config.baseline_m, 0.0, 0.0);  // projector origin in camera frame
  for (int v = 0; v < depth->height(); ++v) {
    for (int u = 0; u < depth->width(); ++u) {
      float& z = depth->at(u, v);
      if (!IsValidDepth(z)) {
        z = 0.0f;
        continue;
      }
      const Eigen::Vector3d p_C = static_cast<double>(z) * camera.Unproject(u, v);
      // Same orientation: only the origin moves, so the depth along the projector's axis is z.
      const Eigen::Vector3d p_P = p_C - p_C_P;
      const Eigen::Vector2d uv_P = projector.Project(p_P);
      // Nearest pixel: pixel (i, j) covers [i, i + 1) x [j, j + 1).
      const double up = std::floor(uv_P.x());
      const double vp = std::floor(uv_P.y());
      if (!(up >= 0.0 && up < projector.width && vp >= 0.0 && vp < projector.height)) {
        z = 0.0f;  // the projector does not light this direction at all
        continue;
      }
      const float d = projector_depth.at(static_cast<int>(up), static_cast<int>(vp));
      if (!IsValidDepth(d)) continue;  // nothing rendered there: no evidence of an occluder
      const double z_P = p_P.z();
      if (d < z_P * (1.0 - config.tolerance_rel) - config.tolerance_abs_m) z = 0.0f;
    }
  }
}

void ApplyBlur(const BlurConfig& config, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  NBV_CHECK(depth->channels() == 1);
  NBV_CHECK(config.sigma_px > 0.0);

  double kernel[3][3];
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      kernel[dy + 1][dx + 1] =
          std::exp(-(dx * dx + dy * dy) / (2.0 * config.sigma_px * config.sigma_px));
    }
  }

  const DepthImage input = *depth;
  const int width = input.width();
  const int height = input.height();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (!IsValidDepth(input.at(u, v))) {
        depth->at(u, v) = 0.0f;
        continue;
      }
      double weighted_sum = 0.0;
      double weight_sum = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int vv = v + dy;
        if (vv < 0 || vv >= height) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int uu = u + dx;
          if (uu < 0 || uu >= width) continue;
          const float zn = input.at(uu, vv);
          if (!IsValidDepth(zn)) continue;
          const double w = kernel[dy + 1][dx + 1];
          weighted_sum += w * zn;
          weight_sum += w;
        }
      }
      // weight_sum > 0: the centre pixel itself is valid and has weight 1.
      depth->at(u, v) = ToDepth(weighted_sum / weight_sum);
    }
  }
}

void ApplyGaussianNoise(const GaussianNoiseConfig& config, Rng& rng, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  for (float& z : depth->values()) {
    if (!IsValidDepth(z)) {
      z = 0.0f;
      continue;
    }
    const double z0 = z;
    // z * N(0, rel) + N(0, abs) is one normal with variance (z * rel)^2 + abs^2: one draw per
    // valid pixel (half the cost of two, the same distribution).
    const double sigma = std::hypot(z0 * config.relative_sigma, config.absolute_sigma_m);
    z = ToDepth(z0 + rng.Normal(0.0, sigma));
  }
}

void ApplySaltPepperNoise(const SaltPepperNoiseConfig& config, Rng& rng, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  NBV_CHECK(config.max_depth_m > 0.0);
  // The largest float below max_depth_m: a double just under the limit may round up to it.
  const float max_depth = static_cast<float>(config.max_depth_m);
  const float largest = static_cast<double>(max_depth) < config.max_depth_m
                            ? max_depth
                            : std::nextafter(max_depth, 0.0f);
  for (float& z : depth->values()) {
    if (IsValidDepth(z)) continue;
    z = 0.0f;
    if (!rng.Bernoulli(config.probability)) continue;
    const float salt = static_cast<float>(rng.Uniform(0.0, config.max_depth_m));
    z = std::min(salt, largest);
  }
}

DepthImage ApplySensorNoise(const NoiseConfig& config, const Intrinsics& camera,
                            const Intrinsics& projector, const DepthImage& ideal_depth,
                            const DepthImage* projector_depth, double min_range_m,
                            double max_range_m, Rng& rng) {
  DepthImage depth = ideal_depth;
  ApplyRangeLimits(min_range_m, max_range_m, &depth);
  if (config.shadowing.enabled) {
    NBV_CHECK_MSG(projector_depth != nullptr,
                  "projector shadowing is enabled but no projector depth was rendered");
    ApplyProjectorShadow(config.shadowing, camera, projector, *projector_depth, &depth);
  }
  ApplyBlur(config.blur, &depth);
  ApplyGaussianNoise(config.gaussian, rng, &depth);
  ApplyRangeLimits(min_range_m, max_range_m, &depth);
  ApplySaltPepperNoise(config.salt_pepper, rng, &depth);
  return depth;
}

}  // namespace nbv::sim
