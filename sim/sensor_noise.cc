#include "sim/sensor_noise.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/common/check.h"

namespace nbv::sim {
namespace {

// A depth value is a measurement when it is a finite, positive number; 0 marks "no measurement" and
// NaN, inf and negative values are treated the same way.
bool IsValidDepth(float z) { return std::isfinite(z) && z > 0.0f; }

// std::floor(x) for x > 0 (NaN excluded). Below 2^31 the truncation to an int is the floor and
// exact, and needs no call: the x86-64 baseline build has no rounding instruction, so std::floor
// is a call into libm there.
double FloorOfPositive(double x) {
  return x < 2147483648.0 ? static_cast<double>(static_cast<std::int32_t>(x)) : std::floor(x);
}

// Writes `z` as a float depth, or 0 when it is not a valid depth (negative, NaN, inf, or out of
// float range).
float ToDepth(double z) {
  const float f = static_cast<float>(z);
  return IsValidDepth(f) ? f : 0.0f;
}

}  // namespace

void ApplyRangeLimits(double min_m, double max_m, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  // A select rather than a branch per pixel (not vectorised by GCC: floats compared with doubles).
  for (float& z : depth->values()) {
    const bool keep = IsValidDepth(z) & (z >= min_m) & (z <= max_m);
    z = keep ? z : 0.0f;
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

namespace {

// z <- z + N(0, sigma(z)) on every valid pixel, invalid ones set to 0; one draw per valid pixel,
// in pixel order, taken for kNormalBlock pixels at a time (Rng::NormalParts: the numbers of one
// Rng::Normal per pixel, however the draws are split into blocks).
template <typename Sigma>
void AddNormalDepthNoise(Rng& rng, DepthImage* depth, Sigma&& sigma) {
  constexpr size_t kNormalBlock = 1024;
  std::array<double, kNormalBlock> a, b;
  float* z = depth->data();
  const size_t size = depth->values().size();
  // Pixel i with draw k: what z + Normal(0, sigma(z)) gives.
  const auto add_draw = [&](size_t i, size_t k) {
    const double z0 = z[i];
    z[i] = ToDepth(z0 + (0.0 + sigma(z0) * a[k] * b[k]));
  };
  for (size_t begin = 0; begin < size; begin += kNormalBlock) {
    const size_t end = std::min(size, begin + kNormalBlock);
    size_t draws = 0;
    for (size_t i = begin; i < end; ++i) draws += IsValidDepth(z[i]) ? 1 : 0;
    rng.NormalParts(draws, a.data(), b.data());
    if (draws == end - begin) {
      // Every pixel valid (always so in the paper chain, which fills the holes): draw k is pixel
      // begin + k, and no pixel needs its test again.
      for (size_t k = 0; k < draws; ++k) add_draw(begin + k, k);
      continue;
    }
    size_t k = 0;
    for (size_t i = begin; i < end; ++i) {
      if (IsValidDepth(z[i])) {
        add_draw(i, k++);
      } else {
        z[i] = 0.0f;
      }
    }
  }
}

}  // namespace

void ApplyGaussianNoise(const GaussianNoiseConfig& config, Rng& rng, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  // z * N(0, rel) + N(0, abs) is one normal with variance (z * rel)^2 + abs^2: one draw per
  // valid pixel (half the cost of two, the same distribution).
  AddNormalDepthNoise(rng, depth, [&](double z0) {
    return std::hypot(z0 * config.relative_sigma, config.absolute_sigma_m);
  });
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

std::vector<double> SinePhases(const std::vector<SineWaveConfig>& waves, std::int64_t frame_index) {
  NBV_CHECK(frame_index >= 0);
  constexpr double kTwoPi = 2.0 * M_PI;
  std::vector<double> phases(waves.size(), 0.0);
  for (size_t i = 0; i < waves.size(); ++i) {
    if (waves[i].phase_update == PhaseUpdate::kLinear) {
      phases[i] = std::fmod(static_cast<double>(frame_index) * waves[i].phase_step_rad, kTwoPi);
      continue;
    }
    double phi = 0.0;
    for (std::int64_t n = 0; n <= frame_index; ++n) {
      const double wrapped = std::fmod(phi + waves[i].phase_step_rad, kTwoPi);
      phi = waves[i].phase_update == PhaseUpdate::kWrap ? wrapped : phi + wrapped;
    }
    phases[i] = phi;
  }
  return phases;
}

void ApplySines(const SineNoiseConfig& config, std::int64_t frame_index, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  NBV_CHECK(depth->channels() == 1);
  const int width = depth->width();
  const int height = depth->height();
  // sin(a + b) = sin a cos b + cos a sin b with a the row part (phase included) and b the column
  // part: per wave one table per row and one per column instead of a sine per pixel.
  struct Tables {
    std::vector<double> sin_row, cos_row, sin_col, cos_col;
  };
  auto tables = [&](const SineWaveConfig& w, double phase) {
    Tables t;
    for (int v = 0; v < height; ++v) {
      t.sin_row.push_back(std::sin(w.freq_row_rad_per_px * v + phase));
      t.cos_row.push_back(std::cos(w.freq_row_rad_per_px * v + phase));
    }
    for (int u = 0; u < width; ++u) {
      t.sin_col.push_back(std::sin(w.freq_col_rad_per_px * u));
      t.cos_col.push_back(std::cos(w.freq_col_rad_per_px * u));
    }
    return t;
  };
  const std::vector<double> add_phase = SinePhases(config.additive, frame_index);
  const std::vector<double> mul_phase = SinePhases(config.multiplicative, frame_index);
  std::vector<Tables> add, mul;
  for (size_t i = 0; i < config.additive.size(); ++i) {
    add.push_back(tables(config.additive[i], add_phase[i]));
  }
  for (size_t i = 0; i < config.multiplicative.size(); ++i) {
    mul.push_back(tables(config.multiplicative[i], mul_phase[i]));
  }
  // Per pixel: offset = 0; offset += each additive wave's term, then each multiplicative wave's
  // z0 * amplitude * (...), in wave order; z = z0 + offset. Computed a row at a time, one wave
  // after the other over the row, so that the loops over u are vectorised; each pixel's sums are
  // the same, in the same order.
  std::vector<double> z0(static_cast<size_t>(width));
  std::vector<double> offset(static_cast<size_t>(width));
  for (int v = 0; v < height; ++v) {
    float* row = depth->data() + static_cast<size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      z0[u] = row[u];
      offset[u] = 0.0;
    }
    for (size_t i = 0; i < add.size(); ++i) {
      const double a = config.additive[i].amplitude;
      const double s = add[i].sin_row[v], c = add[i].cos_row[v];
      const double* cos_col = add[i].cos_col.data();
      const double* sin_col = add[i].sin_col.data();
      for (int u = 0; u < width; ++u) offset[u] += a * (s * cos_col[u] + c * sin_col[u]);
    }
    for (size_t i = 0; i < mul.size(); ++i) {
      const double a = config.multiplicative[i].amplitude;
      const double s = mul[i].sin_row[v], c = mul[i].cos_row[v];
      const double* cos_col = mul[i].cos_col.data();
      const double* sin_col = mul[i].sin_col.data();
      for (int u = 0; u < width; ++u) offset[u] += z0[u] * a * (s * cos_col[u] + c * sin_col[u]);
    }
    for (int u = 0; u < width; ++u) row[u] = static_cast<float>(z0[u] + offset[u]);
  }
}

namespace {

// OpenCV's BORDER_REFLECT_101: index -1 reads 1, index n reads n - 2 (n = 1 reads 0), repeated
// for offsets beyond the image (a 5-tap blur on a 2-pixel image).
int Reflect101(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * n - 2;
  i = std::abs(i) % period;
  return i < n ? i : period - i;
}

}  // namespace

void ApplyBlur(const BlurConfig& config, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  NBV_CHECK(depth->channels() == 1);
  NBV_CHECK(config.sigma_px >= 0.0);
  NBV_CHECK(config.radius_px >= 1 && (config.sigma_px > 0.0 || config.radius_px == 1));
  // One direction's taps at -r..r.
  const int r = config.radius_px;
  std::vector<double> taps(static_cast<size_t>(2 * r + 1));
  if (config.sigma_px > 0.0) {
    double sum = 0.0;
    for (int d = -r; d <= r; ++d) {
      taps[d + r] = std::exp(-(d * d) / (2.0 * config.sigma_px * config.sigma_px));
      sum += taps[d + r];
    }
    for (double& t : taps) t /= sum;
  } else {
    taps = {0.25, 0.5, 0.25};
  }
  const int width = depth->width();
  const int height = depth->height();
  const int taps_n = 2 * r + 1;
  // The mirrored source index of every tap of every column and row, once per call rather than
  // per pixel and tap.
  auto reflected = [&](int n) {
    std::vector<int> index(static_cast<size_t>(n) * taps_n);
    for (int i = 0; i < n; ++i) {
      for (int d = -r; d <= r; ++d)
        index[static_cast<size_t>(i) * taps_n + d + r] = Reflect101(i + d, n);
    }
    return index;
  };
  const std::vector<int> column = reflected(width);
  const std::vector<int> row = reflected(height);
  // Separable: rows into `horizontal`, then columns back into `depth`. Per pixel, s = 0 and
  // s += taps[t] * source[t] for t = 0 .. 2r; the passes go one tap at a time over a whole row,
  // so that the loops over u are vectorised, with each pixel's sum in the same order. Columns
  // whose taps all lie inside the row read it directly; the others through the mirrored indices.
  const int inner_lo = std::min(r, width);
  const int inner_hi = std::max(inner_lo, width - r);
  std::vector<double> horizontal(static_cast<size_t>(width) * height);
  for (int v = 0; v < height; ++v) {
    const float* source = depth->data() + static_cast<size_t>(v) * width;
    double* out = horizontal.data() + static_cast<size_t>(v) * width;
    const auto mirrored = [&](int u) {
      const int* index = &column[static_cast<size_t>(u) * taps_n];
      double s = 0.0;
      for (int t = 0; t < taps_n; ++t) s += taps[t] * source[index[t]];
      out[u] = s;
    };
    for (int u = 0; u < inner_lo; ++u) mirrored(u);
    for (int u = inner_hi; u < width; ++u) mirrored(u);
    for (int u = inner_lo; u < inner_hi; ++u) out[u] = 0.0;
    for (int t = 0; t < taps_n; ++t) {
      const double w = taps[t];
      for (int u = inner_lo; u < inner_hi; ++u) out[u] += w * source[u + t - r];
    }
  }
  std::vector<double> sum(static_cast<size_t>(width));
  for (int v = 0; v < height; ++v) {
    const int* source = &row[static_cast<size_t>(v) * taps_n];
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int t = 0; t < taps_n; ++t) {
      const double w = taps[t];
      const double* in = horizontal.data() + static_cast<size_t>(source[t]) * width;
      for (int u = 0; u < width; ++u) sum[u] += w * in[u];
    }
    float* out = depth->data() + static_cast<size_t>(v) * width;
    for (int u = 0; u < width; ++u) out[u] = static_cast<float>(sum[u]);
  }
}

void ApplyMixedPixels(const MixedPixelsConfig& config, Rng& rng, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  NBV_CHECK(depth->channels() == 1);
  const DepthImage input = *depth;
  const int width = input.width();
  const int height = input.height();
  constexpr int kDu[4] = {-1, 1, 0, 0};
  constexpr int kDv[4] = {0, 0, -1, 1};
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float z = input.at(u, v);
      if (!IsValidDepth(z)) continue;
      double largest = 0.0;
      double across = 0.0;
      for (int k = 0; k < 4; ++k) {
        const int uu = u + kDu[k];
        const int vv = v + kDv[k];
        if (uu < 0 || uu >= width || vv < 0 || vv >= height) continue;
        const float zn = input.at(uu, vv);
        if (!IsValidDepth(zn)) continue;
        const double jump = std::abs(static_cast<double>(zn) - z);
        if (jump > largest) {
          largest = jump;
          across = zn;
        }
      }
      if (!(largest > config.min_jump_m) || !rng.Bernoulli(config.probability)) continue;
      const double t = rng.Uniform();
      depth->at(u, v) = ToDepth(z + t * (across - z));
    }
  }
}

void ApplyStereoDepthNoise(const StereoDepthNoiseConfig& config, Rng& rng, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled) return;
  AddNormalDepthNoise(rng, depth, [&](double z0) { return config.SigmaAt(z0); });
}

void ApplyRegistrationOffset(const RegistrationConfig& config, DepthImage* depth) {
  NBV_CHECK(depth != nullptr);
  if (!config.enabled || (config.offset_u_px == 0 && config.offset_v_px == 0)) return;
  NBV_CHECK(depth->channels() == 1);
  const DepthImage input = *depth;
  for (int v = 0; v < input.height(); ++v) {
    for (int u = 0; u < input.width(); ++u) {
      const int us = u - config.offset_u_px;
      const int vs = v - config.offset_v_px;
      const bool inside = us >= 0 && us < input.width() && vs >= 0 && vs < input.height();
      depth->at(u, v) = inside ? input.at(us, vs) : 0.0f;
    }
  }
}

namespace {

void ApplyShadowIfEnabled(const ShadowingConfig& shadowing, const Intrinsics& camera,
                          const Intrinsics& projector, const DepthImage* projector_depth,
                          DepthImage* depth) {
  if (!shadowing.enabled) return;
  NBV_CHECK_MSG(projector_depth != nullptr,
                "projector shadowing is enabled but no projector depth was rendered");
  ApplyProjectorShadow(shadowing, camera, projector, *projector_depth, depth);
}

DepthImage PaperChain(const PaperProfileConfig& config, const Intrinsics& camera,
                      const Intrinsics& projector, const DepthImage& ideal_depth,
                      const DepthImage* projector_depth, double min_range_m, double max_range_m,
                      std::int64_t frame_index, Rng& rng) {
  DepthImage depth = ideal_depth;
  ApplyRangeLimits(min_range_m, max_range_m, &depth);
  ApplyShadowIfEnabled(config.shadowing, camera, projector, projector_depth, &depth);
  // The loops over every pixel select rather than branch: GCC vectorises the hole fill; the far
  // limit's cut compares floats with a double and stays scalar.
  const float fill = static_cast<float>(config.invalid_fill_m);
  for (float& z : depth.values()) z = IsValidDepth(z) ? z : fill;
  ApplySines(config.sines, frame_index, &depth);
  ApplyBlur(config.blur, &depth);
  ApplyGaussianNoise(config.gaussian, rng, &depth);
  for (float& z : depth.values()) {
    const bool keep = IsValidDepth(z) & !(z > config.far_limit_m);
    z = keep ? z : 0.0f;
  }
  ApplySaltPepperNoise(config.salt_pepper, rng, &depth);
  if (config.quantize_mm) {
    for (float& z : depth.values()) {
      if (z > 0.0f)
        z = static_cast<float>(FloorOfPositive(static_cast<double>(z) * 1000.0) / 1000.0);
    }
  }
  return depth;
}

DepthImage StereoChain(const StereoProfileConfig& config, const Intrinsics& camera,
                       const Intrinsics& projector, const DepthImage& ideal_depth,
                       const DepthImage* projector_depth, double min_range_m, double max_range_m,
                       Rng& rng) {
  DepthImage depth = ideal_depth;
  ApplyRangeLimits(min_range_m, max_range_m, &depth);
  ApplyMixedPixels(config.mixed_pixels, rng, &depth);
  ApplyShadowIfEnabled(config.shadowing, camera, projector, projector_depth, &depth);
  ApplyStereoDepthNoise(config.depth_noise, rng, &depth);
  ApplyRegistrationOffset(config.registration, &depth);
  ApplyRangeLimits(min_range_m, max_range_m, &depth);
  ApplySaltPepperNoise(config.salt_pepper, rng, &depth);
  return depth;
}

}  // namespace

DepthImage ApplySensorNoise(const NoiseConfig& config, const Intrinsics& camera,
                            const Intrinsics& projector, const DepthImage& ideal_depth,
                            const DepthImage* projector_depth, double min_range_m,
                            double max_range_m, std::int64_t frame_index, Rng& rng) {
  NBV_CHECK(ideal_depth.channels() == 1);
  DepthImage depth = config.profile == SensorProfile::kPaper
                         ? PaperChain(config.paper, camera, projector, ideal_depth, projector_depth,
                                      min_range_m, max_range_m, frame_index, rng)
                         : StereoChain(config.stereo, camera, projector, ideal_depth,
                                       projector_depth, min_range_m, max_range_m, rng);
  // Whatever the parameters: 0 or a finite positive depth.
  for (float& z : depth.values()) z = IsValidDepth(z) ? z : 0.0f;
  return depth;
}

}  // namespace nbv::sim
