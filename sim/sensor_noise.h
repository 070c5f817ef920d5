#pragma once

#include "core/common/rng.h"
#include "core/config/archive.h"
#include "core/geometry/image.h"
#include "core/geometry/intrinsics.h"

namespace nbv::sim {

// z <- z + z * N(0, relative_sigma) + N(0, absolute_sigma_m) on valid pixels.
struct GaussianNoiseConfig {
  bool enabled = true;
  double relative_sigma = 0.003;
  double absolute_sigma_m = 0.001;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("relative_sigma", &relative_sigma, config::Range::Closed(0.0, 0.1));
    a->Visit("absolute_sigma_m", &absolute_sigma_m, config::Range::Closed(0.0, 0.1));
  }
};

// Each invalid (zero) pixel becomes a uniform random depth in [0, max_depth_m) with probability
// `probability` (a closed [0, 10 m] would be the same: the upper end has probability zero).
struct SaltPepperNoiseConfig {
  bool enabled = true;
  double probability = 0.003;
  double max_depth_m = 10.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("probability", &probability, config::Range::Closed(0.0, 1.0));
    a->Visit("max_depth_m", &max_depth_m, config::Range::Positive());
  }
};

// Geometric projector shadow: a projector at +baseline_m along the camera's x axis, with the same
// orientation and its own horizontal field of view, lights the scene; camera pixels it cannot see
// are invalid. A pixel is shadowed when the projector's depth at its projection is nearer than
// z * (1 - tolerance_rel) - tolerance_abs_m, or when it projects outside the projector image.
struct ShadowingConfig {
  bool enabled = true;
  double baseline_m = 0.05;
  double projector_hfov_deg = 90.0;
  // The projector image is rendered at this fraction of the camera resolution. 0.5 saves about
  // 5 ms per frame but adds 1-2 px dropouts on the far side of silhouettes (nearest-pixel lookup
  // in a coarser image), so the exact geometric shadow (1.0) is the default.
  double projector_resolution_scale = 1.0;
  double tolerance_rel = 0.01;
  double tolerance_abs_m = 0.003;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("baseline_m", &baseline_m, config::Range::Closed(-0.5, 0.5));
    a->Visit("projector_hfov_deg", &projector_hfov_deg, config::Range::Closed(10.0, 170.0));
    a->Visit("projector_resolution_scale", &projector_resolution_scale,
             config::Range::Closed(0.1, 2.0));
    a->Visit("tolerance_rel", &tolerance_rel, config::Range::Closed(0.0, 0.5));
    a->Visit("tolerance_abs_m", &tolerance_abs_m, config::Range::Closed(0.0, 0.1));
  }
};

// The baseline code's "shadowing": a 3x3 Gaussian blur of the depth over valid pixels.
struct BlurConfig {
  bool enabled = false;
  double sigma_px = 0.5;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("sigma_px", &sigma_px, config::Range::Positive());
  }
};

struct NoiseConfig {
  GaussianNoiseConfig gaussian;
  SaltPepperNoiseConfig salt_pepper;
  ShadowingConfig shadowing;
  BlurConfig blur;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("gaussian", &gaussian);
    a->Visit("salt_pepper", &salt_pepper);
    a->Visit("shadowing", &shadowing);
    a->Visit("blur", &blur);
  }
};

// Sets pixels outside [min_m, max_m], z <= 0 and NaN/inf to 0.
void ApplyRangeLimits(double min_m, double max_m, DepthImage* depth);

// Invalidates (sets to 0) the camera pixels that the projector cannot see. `projector_depth` is
// the metric depth rendered from the projector pose with `projector` intrinsics (the caller builds
// them from config.projector_hfov_deg, see sim/rgbd_sensor.cc). Like every stage below, does
// nothing when disabled.
void ApplyProjectorShadow(const ShadowingConfig& config, const Intrinsics& camera,
                          const Intrinsics& projector, const DepthImage& projector_depth,
                          DepthImage* depth);

void ApplyBlur(const BlurConfig& config, DepthImage* depth);
void ApplyGaussianNoise(const GaussianNoiseConfig& config, Rng& rng, DepthImage* depth);
void ApplySaltPepperNoise(const SaltPepperNoiseConfig& config, Rng& rng, DepthImage* depth);

// The whole sensor model, in this order: range limits on the ideal depth, projector shadow (if
// enabled; needs projector_depth), blur, Gaussian noise, range limits again, salt and pepper on
// the invalid pixels. Never writes NaN or inf.
DepthImage ApplySensorNoise(const NoiseConfig& config, const Intrinsics& camera,
                            const Intrinsics& projector, const DepthImage& ideal_depth,
                            const DepthImage* projector_depth, double min_range_m,
                            double max_range_m, Rng& rng);

}  // namespace nbv::sim
