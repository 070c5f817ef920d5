#include "sim/sensor_noise.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/config/yaml_archive.h"
#include "test_world.h"

namespace nbv::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// The baseline camera: 640x480, 80 degrees horizontal (fx = fy ~ 381.4 px).
Intrinsics Camera() { return Intrinsics::FromHorizontalFov(640, 480, 80.0 * kPi / 180.0); }
// The default projector: the same image size, 90 degrees horizontal.
Intrinsics Projector() { return Intrinsics::FromHorizontalFov(640, 480, 90.0 * kPi / 180.0); }

struct Moments {
  double mean = 0.0;
  double stddev = 0.0;
  int count = 0;
};

// Mean and standard deviation of the valid (non-zero) pixels.
Moments MeasureValid(const DepthImage& depth) {
  Moments m;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const float z : depth.values()) {
    if (z == 0.0f) continue;
    sum += z;
    sum_sq += static_cast<double>(z) * z;
    ++m.count;
  }
  if (m.count == 0) return m;
  m.mean = sum / m.count;
  m.stddev = std::sqrt(std::max(0.0, sum_sq / m.count - m.mean * m.mean));
  return m;
}

// RecordProperty would truncate a double to an integer; write it out in full.
std::string Format(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

bool AllFinite(const DepthImage& depth) {
  for (const float z : depth.values()) {
    if (!std::isfinite(z)) return false;
  }
  return true;
}

int CountZeros(const DepthImage& depth) {
  int n = 0;
  for (const float z : depth.values()) n += z == 0.0f ? 1 : 0;
  return n;
}

GaussianNoiseConfig GaussianOnly() { return GaussianNoiseConfig{}; }

// The paper profile with every stage off.
NoiseConfig AllOff() {
  NoiseConfig config;
  config.profile = SensorProfile::kPaper;
  testing::SetPaperStages(&config.paper, false);
  return config;
}

// The paper profile with every stage on, the projector shadow included.
NoiseConfig AllOn() {
  NoiseConfig config;
  config.profile = SensorProfile::kPaper;
  testing::SetPaperStages(&config.paper, true);
  return config;
}

// A fronto-parallel wall at `z_far` with, for camera-frame x >= edge_x_m, a near plane at `z_near`
// (both span all y). Ray-cast exactly from a viewpoint at (origin_x_m, 0, 0) with the camera's
// orientation: this is the depth a renderer would give the camera (origin 0) or the projector
// (origin = baseline).
DepthImage StepScene(const Intrinsics& k, double origin_x_m, double edge_x_m, double z_near,
                     double z_far) {
  DepthImage depth(k.width, k.height);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray = k.Unproject(u, v);
      const double x_at_near = origin_x_m + ray.x() * z_near;
      depth.at(u, v) = static_cast<float>(x_at_near >= edge_x_m ? z_near : z_far);
    }
  }
  return depth;
}

// Shadowed wall pixels in row v: wall depth in the ideal image, 0 after the shadow.
int ShadowedWallPixelsInRow(const DepthImage& ideal, const DepthImage& shadowed, int v,
                            float z_far) {
  int n = 0;
  for (int u = 0; u < ideal.width(); ++u) {
    if (ideal.at(u, v) == z_far && shadowed.at(u, v) == 0.0f) ++n;
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Gaussian noise

TEST(GaussianNoiseTest, SigmaMatchesModelAtOneMetre) {
  const GaussianNoiseConfig config = GaussianOnly();
  DepthImage depth(640, 480, 1, 1.0f);
  Rng rng(1);
  ApplyGaussianNoise(config, rng, &depth);
  const Moments m = MeasureValid(depth);
  const double expected = std::hypot(1.0 * config.relative_sigma, config.absolute_sigma_m);
  ASSERT_EQ(m.count, 640 * 480) << "Gaussian noise must not invalidate pixels at 1 m";
  RecordProperty("sigma_m", Format(m.stddev));
  EXPECT_NEAR(m.stddev, expected, 0.1 * expected)
      << "measured sigma " << m.stddev << " m vs sqrt((z*rel)^2 + abs^2) = " << expected << " m";
}

TEST(GaussianNoiseTest, SigmaMatchesModelAtTwoMetres) {
  const GaussianNoiseConfig config = GaussianOnly();
  DepthImage depth(640, 480, 1, 2.0f);
  Rng rng(2);
  ApplyGaussianNoise(config, rng, &depth);
  const Moments m = MeasureValid(depth);
  const double expected = std::hypot(2.0 * config.relative_sigma, config.absolute_sigma_m);
  RecordProperty("sigma_m", Format(m.stddev));
  EXPECT_NEAR(m.stddev, expected, 0.1 * expected)
      << "measured sigma " << m.stddev << " m vs sqrt((z*rel)^2 + abs^2) = " << expected << " m";
}

// sigma(z)^2 = (rel z)^2 + abs^2: two depths give both parts.
TEST(GaussianNoiseTest, RelativeAndAbsolutePartsSeparateWithTwoDepths) {
  GaussianNoiseConfig config = GaussianOnly();
  config.relative_sigma = 0.003;
  config.absolute_sigma_m = 0.002;  // comparable to the relative part, so both are measurable
  DepthImage near(640, 480, 1, 1.0f);
  DepthImage far(640, 480, 1, 2.0f);
  Rng rng(3);
  ApplyGaussianNoise(config, rng, &near);
  ApplyGaussianNoise(config, rng, &far);
  const double var_near = std::pow(MeasureValid(near).stddev, 2);
  const double var_far = std::pow(MeasureValid(far).stddev, 2);
  const double rel = std::sqrt((var_far - var_near) / (4.0 - 1.0));
  const double abs = std::sqrt(var_near - rel * rel);
  RecordProperty("relative_sigma", Format(rel));
  RecordProperty("absolute_sigma_m", Format(abs));
  EXPECT_NEAR(rel, config.relative_sigma, 0.1 * config.relative_sigma)
      << "relative sigma recovered from the 1 m and 2 m images";
  EXPECT_NEAR(abs, config.absolute_sigma_m, 0.1 * config.absolute_sigma_m)
      << "absolute sigma recovered from the 1 m and 2 m images";
}

TEST(GaussianNoiseTest, MeanIsUnbiased) {
  const GaussianNoiseConfig config = GaussianOnly();
  DepthImage depth(640, 480, 1, 1.5f);
  Rng rng(4);
  ApplyGaussianNoise(config, rng, &depth);
  const Moments m = MeasureValid(depth);
  const double sigma = std::hypot(1.5 * config.relative_sigma, config.absolute_sigma_m);
  const double standard_error = sigma / std::sqrt(static_cast<double>(m.count));
  RecordProperty("mean_error_m", Format(m.mean - 1.5));
  EXPECT_NEAR(m.mean, 1.5, 5.0 * standard_error)
      << "mean of the noisy depth should stay at the true 1.5 m (5 standard errors)";
}

TEST(GaussianNoiseTest, InvalidPixelsStayInvalid) {
  DepthImage depth(64, 48, 1, 0.0f);
  Rng rng(5);
  ApplyGaussianNoise(GaussianOnly(), rng, &depth);
  EXPECT_EQ(CountZeros(depth), 64 * 48) << "Gaussian noise acts on valid pixels only";
}

TEST(GaussianNoiseTest, NonFiniteInputBecomesInvalid) {
  DepthImage depth(4, 1, 1, 1.0f);
  depth.at(0, 0) = kNaN;
  depth.at(1, 0) = kInf;
  depth.at(2, 0) = -kInf;
  Rng rng(6);
  ApplyGaussianNoise(GaussianOnly(), rng, &depth);
  EXPECT_EQ(depth.at(0, 0), 0.0f) << "NaN in, 0 out";
  EXPECT_EQ(depth.at(1, 0), 0.0f) << "+inf in, 0 out";
  EXPECT_EQ(depth.at(2, 0), 0.0f) << "-inf in, 0 out";
  EXPECT_GT(depth.at(3, 0), 0.9f) << "a valid pixel stays valid";
}

// Every valid pixel gets the next Rng::Normal draw, in pixel order, and an invalid one none and 0:
// over blocks of valid pixels only, blocks with invalid ones and a short last block (the noise
// takes its draws for 1024 pixels at a time).
TEST(GaussianNoiseTest, IsOneNormalDrawPerValidPixelInPixelOrder) {
  const GaussianNoiseConfig config = GaussianOnly();
  DepthImage depth(1000, 3, 1, 0.0f);
  Rng depths(7);
  for (size_t i = 0; i < depth.values().size(); ++i) {
    const bool valid = i < 1500 || i % 3 != 0;  // the first 1500 pixels, then two in three
    depth.values()[i] =
        valid ? static_cast<float>(depths.Uniform(0.2, 3.0)) : (i % 2 == 0 ? 0.0f : kNaN);
  }
  DepthImage expected = depth;
  Rng reference(8);
  for (float& z : expected.values()) {
    if (!(std::isfinite(z) && z > 0.0f)) {
      z = 0.0f;
      continue;
    }
    const double z0 = z;
    const double sigma = std::hypot(z0 * config.relative_sigma, config.absolute_sigma_m);
    const float noisy = static_cast<float>(z0 + reference.Normal(0.0, sigma));
    z = std::isfinite(noisy) && noisy > 0.0f ? noisy : 0.0f;
  }
  Rng rng(8);
  ApplyGaussianNoise(config, rng, &depth);
  int differ = 0;
  for (size_t i = 0; i < depth.values().size(); ++i) {
    differ += depth.values()[i] != expected.values()[i] ? 1 : 0;
  }
  EXPECT_EQ(differ, 0) << differ << " of 3000 pixels differ from one Normal() per valid pixel";
  EXPECT_EQ(rng.Normal(0.0, 1.0), reference.Normal(0.0, 1.0))
      << "the noise must leave the generator where one draw per valid pixel does";
}

// ---------------------------------------------------------------------------------------------
// Salt and pepper

TEST(SaltPepperNoiseTest, RateOnInvalidPixelsMatchesProbability) {
  const SaltPepperNoiseConfig config;  // probability 0.003, values in [0, 10)
  DepthImage depth(640, 480, 1, 0.0f);
  Rng rng(7);
  ApplySaltPepperNoise(config, rng, &depth);
  const int n = static_cast<int>(depth.size());
  const double rate = static_cast<double>(n - CountZeros(depth)) / n;
  RecordProperty("rate", Format(rate));
  EXPECT_NEAR(rate, config.probability, 0.2 * config.probability)
      << "fraction of invalid pixels turned into salt";
}

TEST(SaltPepperNoiseTest, ValuesLieInZeroToMaxDepth) {
  SaltPepperNoiseConfig config;
  config.probability = 0.5;  // many samples in a small image
  DepthImage depth(200, 100, 1, 0.0f);
  Rng rng(8);
  ApplySaltPepperNoise(config, rng, &depth);
  float lo = std::numeric_limits<float>::max();
  float hi = 0.0f;
  for (const float z : depth.values()) {
    ASSERT_GE(z, 0.0f);
    ASSERT_LT(z, static_cast<float>(config.max_depth_m)) << "salt must be < max_depth_m";
    if (z == 0.0f) continue;
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  EXPECT_LT(lo, 0.1f) << "uniform over [0, 10): the smallest of ~10^4 draws is near 0";
  EXPECT_GT(hi, 9.9f) << "uniform over [0, 10): the largest of ~10^4 draws is near 10";
}

TEST(SaltPepperNoiseTest, ValidPixelsUntouched) {
  SaltPepperNoiseConfig config;
  config.probability = 1.0;
  DepthImage depth(64, 48, 1, 1.25f);
  const DepthImage before = depth;
  Rng rng(9);
  ApplySaltPepperNoise(config, rng, &depth);
  EXPECT_EQ(depth, before) << "salt and pepper may only replace invalid (zero) pixels";
}

TEST(SaltPepperNoiseTest, NonFiniteInputCountsAsInvalid) {
  SaltPepperNoiseConfig config;
  config.probability = 0.0;
  DepthImage depth(3, 1, 1, kNaN);
  depth.at(1, 0) = kInf;
  Rng rng(10);
  ApplySaltPepperNoise(config, rng, &depth);
  EXPECT_EQ(CountZeros(depth), 3) << "NaN/inf are invalid pixels and come out as 0";
}

// ---------------------------------------------------------------------------------------------
// Projector shadow

// The projector at +b sees past the near plane's left edge (x = 0) onto less of the wall than the
// camera does: the wall band just left of the edge is lit by nobody. Its width in pixels is
// f * b * (1 / z_near - 1 / z_far).
TEST(ProjectorShadowTest, StepCastsBandOfAnalyticWidth) {
  const Intrinsics camera = Camera();
  const Intrinsics projector = Projector();
  ShadowingConfig config;  // b = 0.05 m
  const double z_near = 0.5;
  const double z_far = 1.0;
  const double edge_x = 0.013;  // off the pixel grid, so no ray grazes the edge exactly
  const DepthImage ideal = StepScene(camera, 0.0, edge_x, z_near, z_far);
  const DepthImage projector_depth = StepScene(projector, config.baseline_m, edge_x, z_near, z_far);
  DepthImage depth = ideal;
  ApplyProjectorShadow(config, camera, projector, projector_depth, &depth);

  const double analytic_px = camera.fx * config.baseline_m * (1.0 / z_near - 1.0 / z_far);
  for (const int v : {0, camera.height / 2, camera.height - 1}) {
    const int band = ShadowedWallPixelsInRow(ideal, depth, v, static_cast<float>(z_far));
    RecordProperty("band_px_row_" + std::to_string(v), band);
    EXPECT_NEAR(band, analytic_px, 2.0)
        << "row " << v << ": " << band
        << " wall pixels shadowed, analytic f*b*(1/zn - 1/zf) = " << analytic_px << " px";
  }
}

TEST(ProjectorShadowTest, BandLiesNextToTheNearEdgeOnTheWallSide) {
  const Intrinsics camera = Camera();
  const Intrinsics projector = Projector();
  ShadowingConfig config;
  const double edge_x = 0.013;
  const DepthImage ideal = StepScene(camera, 0.0, edge_x, 0.5, 1.0);
  const DepthImage projector_depth = StepScene(projector, config.baseline_m, edge_x, 0.5, 1.0);
  DepthImage depth = ideal;
  ApplyProjectorShadow(config, camera, projector, projector_depth, &depth);

  const int v = camera.height / 2;
  int first_near = 0;
  while (ideal.at(first_near, v) != 0.5f) ++first_near;
  const double analytic_px = camera.fx * config.baseline_m * (1.0 / 0.5 - 1.0 / 1.0);
  const int band_start = first_near - static_cast<int>(std::round(analytic_px));
  for (int u = 0; u < camera.width; ++u) {
    const bool shadowed = depth.at(u, v) == 0.0f;
    if (u >= first_near) {
      EXPECT_FALSE(shadowed) << "pixel " << u << " on the near plane is lit";
    } else if (u < band_start - 2) {
      EXPECT_FALSE(shadowed) << "wall pixel " << u << " far from the edge is lit";
    } else if (u >= band_start + 2) {
      EXPECT_TRUE(shadowed) << "wall pixel " << u << " just left of the edge (" << first_near
                            << ") is in the projector's shadow";
    }
  }
}

TEST(ProjectorShadowTest, FlatWallHasNoShadow) {
  const Intrinsics camera = Camera();
  const Intrinsics projector = Projector();
  const ShadowingConfig config;
  DepthImage depth(camera.width, camera.height, 1, 1.0f);
  const DepthImage projector_depth(projector.width, projector.height, 1, 1.0f);
  ApplyProjectorShadow(config, camera, projector, projector_depth, &depth);
  EXPECT_EQ(CountZeros(depth), 0)
      << "a fronto-parallel wall seen by a wider projector is lit everywhere";
}

// With the camera's own field of view, the projector at +b misses the leftmost f * b / z columns.
TEST(ProjectorShadowTest, OutsideProjectorImageIsShadowed) {
  const Intrinsics camera = Camera();
  const ShadowingConfig config;
  const double z = 1.0;
  DepthImage depth(camera.width, camera.height, 1, static_cast<float>(z));
  const DepthImage projector_depth(camera.width, camera.height, 1, static_cast<float>(z));
  ApplyProjectorShadow(config, camera, camera, projector_depth, &depth);
  const double analytic_px = camera.fx * config.baseline_m / z;
  const int v = camera.height / 2;
  int shadowed = 0;
  for (int u = 0; u < camera.width; ++u) shadowed += depth.at(u, v) == 0.0f ? 1 : 0;
  RecordProperty("outside_px", shadowed);
  EXPECT_NEAR(shadowed, analytic_px, 1.0) << "columns outside the projector image, analytic f*b/z";
  EXPECT_EQ(depth.at(0, v), 0.0f) << "the leftmost column is outside the projector image";
  EXPECT_NE(depth.at(camera.width - 1, v), 0.0f) << "the rightmost column is inside it";
}

TEST(ProjectorShadowTest, DisabledLeavesDepthUntouched) {
  const Intrinsics camera = Camera();
  ShadowingConfig config;
  config.enabled = false;
  const DepthImage ideal = StepScene(camera, 0.0, 0.013, 0.5, 1.0);
  DepthImage depth = ideal;
  ApplyProjectorShadow(config, camera, camera, DepthImage(), &depth);
  EXPECT_EQ(depth, ideal);
}

// ---------------------------------------------------------------------------------------------
// Blur

// The baseline C++ node's blur: OpenCV's fixed 3x3 kernel.
BlurConfig BlurOn() {
  BlurConfig config;
  config.enabled = true;
  config.sigma_px = 0.0;
  config.radius_px = 1;
  return config;
}

TEST(BlurTest, ConstantImageStaysConstant) {
  DepthImage depth(64, 48, 1, 1.7f);
  ApplyBlur(BlurOn(), &depth);
  for (const float z : depth.values()) {
    ASSERT_NEAR(z, 1.7f, 1e-6f) << "a blur with normalised weights keeps a constant depth";
  }
}

// A symmetric kernel reproduces a linear ramp away from the border.
TEST(BlurTest, InteriorOfLinearRampIsUnchanged) {
  DepthImage depth(32, 24);
  for (int v = 0; v < 24; ++v) {
    for (int u = 0; u < 32; ++u) depth.at(u, v) = 1.0f + 0.01f * u + 0.02f * v;
  }
  const DepthImage before = depth;
  ApplyBlur(BlurOn(), &depth);
  for (int v = 1; v < 23; ++v) {
    for (int u = 1; u < 31; ++u) {
      ASSERT_NEAR(depth.at(u, v), before.at(u, v), 1e-5f) << "pixel (" << u << ", " << v << ")";
    }
  }
}

// sigma_px = 0 is OpenCV's fixed 3x3 table: an impulse spreads as [1, 2, 1] x [1, 2, 1] / 16.
TEST(BlurTest, ImpulseGivesOpenCvFixedKernel) {
  DepthImage depth(9, 9, 1, 0.0f);
  depth.at(4, 4) = 16.0f;
  ApplyBlur(BlurOn(), &depth);
  const float taps[3] = {1.0f, 2.0f, 1.0f};
  for (int v = 0; v < 9; ++v) {
    for (int u = 0; u < 9; ++u) {
      const bool near = std::abs(u - 4) <= 1 && std::abs(v - 4) <= 1;
      const float expected = near ? taps[u - 3] * taps[v - 3] : 0.0f;
      ASSERT_NEAR(depth.at(u, v), expected, 1e-6f) << "pixel (" << u << ", " << v << ")";
    }
  }
}

// sigma_px > 0: side tap exp(-1 / (2 sigma^2)) relative to the centre.
TEST(BlurTest, PositiveSigmaSamplesTheGaussian) {
  BlurConfig config = BlurOn();
  config.sigma_px = 0.8;
  config.radius_px = 1;
  DepthImage depth(5, 1, 1, 0.0f);
  depth.at(2, 0) = 1.0f;
  ApplyBlur(config, &depth);
  const double e = std::exp(-1.0 / (2.0 * 0.8 * 0.8));
  // One row: the vertical pass reflects the row onto itself, so only the horizontal taps remain.
  EXPECT_NEAR(depth.at(2, 0), 1.0 / (1.0 + 2.0 * e), 1e-6);
  EXPECT_NEAR(depth.at(1, 0), e / (1.0 + 2.0 * e), 1e-6);
  EXPECT_NEAR(depth.at(0, 0), 0.0, 1e-9);
}

// The default, the baseline Python node's scipy gaussian_filter(sigma = 0.5): taps at -2..2
// proportional to exp(-d^2 / 0.5), i.e. [e^-8, e^-2, 1, e^-2, e^-8] normalised, in each direction.
TEST(BlurTest, DefaultIsSigmaHalfOverFiveTaps) {
  const BlurConfig config;
  ASSERT_EQ(config.sigma_px, 0.5);
  ASSERT_EQ(config.radius_px, 2);
  DepthImage depth(11, 11, 1, 0.0f);
  depth.at(5, 5) = 1.0f;
  ApplyBlur(config, &depth);
  const double t[5] = {std::exp(-8.0), std::exp(-2.0), 1.0, std::exp(-2.0), std::exp(-8.0)};
  const double sum = t[0] + t[1] + t[2] + t[3] + t[4];
  for (int v = 0; v < 11; ++v) {
    for (int u = 0; u < 11; ++u) {
      const bool near = std::abs(u - 5) <= 2 && std::abs(v - 5) <= 2;
      const double expected = near ? t[u - 3] * t[v - 3] / (sum * sum) : 0.0;
      ASSERT_NEAR(depth.at(u, v), expected, 1e-7) << "pixel (" << u << ", " << v << ")";
    }
  }
}

TEST(BlurTest, SigmaZeroNeedsRadiusOne) {
  EXPECT_THROW(config::LoadYamlString<BlurConfig>("sigma_px: 0\nradius_px: 2\n", "b.yaml"),
               InputError);
  EXPECT_NO_THROW(config::LoadYamlString<BlurConfig>("sigma_px: 0\nradius_px: 1\n", "b.yaml"));
}

// OpenCV's default border (BORDER_REFLECT_101): the pixel beyond column 0 is column 1.
TEST(BlurTest, BorderMirrorsWithoutRepeatingTheEdge) {
  DepthImage depth(4, 1, 1, 0.0f);
  depth.at(1, 0) = 4.0f;
  ApplyBlur(BlurOn(), &depth);
  // Column 0 sees (col 1, col 0, col 1) = (4, 0, 4): 0.25 * 4 + 0.25 * 4.
  EXPECT_NEAR(depth.at(0, 0), 2.0f, 1e-6f);
  EXPECT_NEAR(depth.at(1, 0), 2.0f, 1e-6f);
  EXPECT_NEAR(depth.at(2, 0), 1.0f, 1e-6f);
  EXPECT_NEAR(depth.at(3, 0), 0.0f, 1e-6f);
}

// ---------------------------------------------------------------------------------------------
// Registration offset

TEST(RegistrationOffsetTest, ShiftsByWholePixelsAndInvalidatesTheUncoveredBorder) {
  DepthImage depth(6, 4);
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 6; ++u) depth.at(u, v) = 1.0f + u + 10.0f * v;
  }
  const DepthImage before = depth;
  RegistrationConfig config;
  config.enabled = true;
  config.offset_u_px = 2;
  config.offset_v_px = -1;
  ApplyRegistrationOffset(config, &depth);
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 6; ++u) {
      const int us = u - 2;
      const int vs = v + 1;
      const float expected = us >= 0 && vs < 4 ? before.at(us, vs) : 0.0f;
      EXPECT_EQ(depth.at(u, v), expected) << "pixel (" << u << ", " << v << ")";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Range limits

TEST(RangeLimitsTest, KeepsClosedIntervalAndZeroesTheRest) {
  DepthImage depth(8, 1);
  const float in[8] = {0.1f, 0.15f, 1.0f, 3.0f, 3.1f, kNaN, kInf, -1.0f};
  for (int u = 0; u < 8; ++u) depth.at(u, 0) = in[u];
  ApplyRangeLimits(0.15, 3.0, &depth);
  const float expected[8] = {0.0f, 0.15f, 1.0f, 3.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  for (int u = 0; u < 8; ++u) {
    EXPECT_EQ(depth.at(u, 0), expected[u]) << "input " << in[u] << " with range [0.15, 3.0]";
  }
}

// ---------------------------------------------------------------------------------------------
// The whole sensor model

TEST(SensorNoiseTest, EverythingOffEqualsRangeLimitedInput) {
  const Intrinsics camera = Camera();
  DepthImage ideal = StepScene(camera, 0.0, 0.013, 0.5, 4.0);  // wall beyond max range
  ideal.at(3, 3) = 0.05f;                                      // below min range
  ideal.at(4, 4) = kNaN;
  Rng rng(11);
  const DepthImage out =
      ApplySensorNoise(AllOff(), camera, camera, ideal, nullptr, 0.15, 3.0, 0, rng);
  DepthImage expected = ideal;
  ApplyRangeLimits(0.15, 3.0, &expected);
  EXPECT_EQ(out, expected);
}

TEST(SensorNoiseTest, SameSeedSameImageDifferentSeedDifferentImage) {
  const Intrinsics camera = Camera();
  const Intrinsics projector = Projector();
  const NoiseConfig config = AllOn();
  const DepthImage ideal = StepScene(camera, 0.0, 0.013, 0.5, 3.5);
  const DepthImage projector_depth =
      StepScene(projector, config.paper.shadowing.baseline_m, 0.013, 0.5, 3.5);
  Rng a(42), b(42), c(43);
  const DepthImage out_a =
      ApplySensorNoise(config, camera, projector, ideal, &projector_depth, 0.15, 3.0, 0, a);
  const DepthImage out_b =
      ApplySensorNoise(config, camera, projector, ideal, &projector_depth, 0.15, 3.0, 0, b);
  const DepthImage out_c =
      ApplySensorNoise(config, camera, projector, ideal, &projector_depth, 0.15, 3.0, 0, c);
  EXPECT_EQ(out_a, out_b) << "the same seed must give the same noisy image";
  EXPECT_FALSE(out_a == out_c) << "a different seed must give a different noisy image";
}

TEST(SensorNoiseTest, NonFiniteInputNeverGivesNonFiniteOutput) {
  const Intrinsics camera = Camera();
  const Intrinsics projector = Projector();
  const NoiseConfig config = AllOn();
  DepthImage ideal(camera.width, camera.height, 1, 1.0f);
  DepthImage projector_depth(projector.width, projector.height, 1, 1.0f);
  for (int v = 0; v < camera.height; v += 7) {
    for (int u = 0; u < camera.width; u += 5) {
      ideal.at(u, v) = (u + v) % 2 == 0 ? kNaN : ((u / 5) % 2 == 0 ? kInf : -kInf);
      projector_depth.at(u, v) = (u + v) % 3 == 0 ? kNaN : kInf;
    }
  }
  Rng rng(12);
  const DepthImage out =
      ApplySensorNoise(config, camera, projector, ideal, &projector_depth, 0.15, 3.0, 0, rng);
  EXPECT_TRUE(AllFinite(out)) << "NaN/inf in the ideal or projector depth leaked into the output";
  EXPECT_GT(out.size() - CountZeros(out), out.size() / 2) << "most of the wall should survive";
}

// The stereo chain cuts to the camera range after its noise.
TEST(SensorNoiseTest, StereoNoiseStaysInsideCameraRange) {
  const Intrinsics camera = Camera();
  NoiseConfig config;
  config.profile = SensorProfile::kStereo;
  config.stereo.mixed_pixels.enabled = false;
  config.stereo.shadowing.enabled = false;
  config.stereo.depth_noise.subpixel_px = 2.0;  // the largest allowed: sigma ~1 m at 2.9 m
  DepthImage ideal(camera.width, camera.height, 1, 2.9f);
  Rng rng(13);
  const DepthImage out =
      ApplySensorNoise(config, camera, camera, ideal, nullptr, 0.15, 3.0, 0, rng);
  int cut = 0;
  for (const float z : out.values()) {
    ASSERT_TRUE(z == 0.0f || (z >= 0.15f && z <= 3.0f)) << z << " m is outside [0.15, 3.0]";
    cut += z == 0.0f ? 1 : 0;
  }
  EXPECT_GT(cut, 0) << "noise past the maximum range must be cut";
}

// quantize_mm floors every depth to whole millimetres, std::floor(z * 1000) / 1000, near and far
// (beyond 2^31 mm too), and a depth under 1 mm becomes 0, no measurement.
TEST(SensorNoiseTest, QuantizationFloorsToWholeMillimetres) {
  NoiseConfig config = AllOff();
  config.paper.quantize_mm = true;
  config.paper.far_limit_m = 1e8;
  const Intrinsics camera = Intrinsics::FromHorizontalFov(400, 1, 1.0);
  DepthImage ideal(400, 1, 1, 0.0f);
  Rng depths(9);
  for (int u = 0; u < 400; ++u) {
    ideal.at(u, 0) =
        static_cast<float>(u < 200 ? depths.Uniform(0.0, 6.0) : depths.Uniform(1e6, 1e7));
  }
  ideal.at(0, 0) = 1.0f;
  ideal.at(1, 0) = 0.0015f;
  ideal.at(2, 0) = 0.0004f;
  ideal.at(3, 0) = 2147483.5f;   // 2147483500 mm, just under 2^31
  ideal.at(4, 0) = 2147483.75f;  // 2147483750 mm, just over
  Rng rng(10);
  const DepthImage out =
      ApplySensorNoise(config, camera, camera, ideal, nullptr, 1e-4, 1e8, 0, rng);
  EXPECT_EQ(out.at(0, 0), 1.0f);
  EXPECT_EQ(out.at(1, 0), 0.001f);
  EXPECT_EQ(out.at(2, 0), 0.0f) << "under a millimetre: no measurement";
  for (int u = 0; u < 400; ++u) {
    const double z = ideal.at(u, 0);
    const float floored = static_cast<float>(std::floor(z * 1000.0) / 1000.0);
    EXPECT_EQ(out.at(u, 0), floored > 0.0f ? floored : 0.0f) << "pixel " << u << ": " << z << " m";
  }
}

// The paper chain cuts at its own far limit (the baseline's 5 m), not at the camera range.
TEST(SensorNoiseTest, PaperNoiseIsCutAtTheFarLimit) {
  const Intrinsics camera = Camera();
  NoiseConfig config = AllOff();
  config.paper.gaussian.enabled = true;
  config.paper.gaussian.relative_sigma = 0.1;
  config.paper.far_limit_m = 3.1;
  DepthImage ideal(camera.width, camera.height, 1, 2.9f);
  Rng rng(13);
  const DepthImage out =
      ApplySensorNoise(config, camera, camera, ideal, nullptr, 0.15, 3.0, 0, rng);
  int cut = 0;
  int above_camera_max = 0;
  for (const float z : out.values()) {
    ASSERT_LE(z, 3.1f) << "a depth above far_limit_m survived";
    cut += z == 0.0f ? 1 : 0;
    above_camera_max += z > 3.0f ? 1 : 0;
  }
  EXPECT_GT(cut, 0) << "noise past the far limit must be cut";
  EXPECT_GT(above_camera_max, 0) << "noise between the camera maximum and the far limit stays";
}

}  // namespace
}  // namespace nbv::sim
