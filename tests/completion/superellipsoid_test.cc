#include "core/geometry/superellipsoid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/rng.h"

namespace nbv {
namespace {

Superellipsoid MakeShape(double a, double b, double c, double e1, double e2,
                         const Pose& T_W_S = Pose::Identity()) {
  Superellipsoid s;
  s.semi_axes_m = Eigen::Vector3d(a, b, c);
  s.e1 = e1;
  s.e2 = e2;
  s.T_W_S = T_W_S;
  return s;
}

Pose SomePose() {
  return MakePose(Eigen::Vector3d(0.3, 0.6, 0.4),
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
}

// Fraction of uniform samples of the bounding box [-a, a] x [-b, b] x [-c, c] with F <= 1, times
// the box volume.
double MonteCarloVolume(const Superellipsoid& s, int samples, Rng& rng) {
  const Eigen::Vector3d& h = s.semi_axes_m;
  int inside = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d p(rng.Uniform(-h.x(), h.x()), rng.Uniform(-h.y(), h.y()),
                            rng.Uniform(-h.z(), h.z()));
    inside += s.InsideOutsideLocal(p) <= 1.0;
  }
  return 8.0 * h.prod() * inside / samples;
}

TEST(SuperellipsoidTest, EllipsoidVolumeIsFourThirdsPiAbc) {
  const Superellipsoid s = MakeShape(0.03, 0.04, 0.05, 1.0, 1.0);
  const double expected = 4.0 / 3.0 * M_PI * 0.03 * 0.04 * 0.05;
  EXPECT_NEAR(s.Volume(), expected, 1e-12 * expected);
}

TEST(SuperellipsoidTest, VolumeAgreesWithMonteCarlo) {
  // 4e5 samples: the relative standard error of the estimate is sqrt((1 - p) / (p N)) <= 0.15 %
  // for the inside fractions p >= 0.5 here, so 0.5 % is more than 3 sigma.
  const double exponents[][2] = {{0.5, 0.5}, {0.3, 0.8}, {0.9, 0.4}, {1.0, 1.0}};
  Rng rng(20240611);
  for (const auto& e : exponents) {
    const Superellipsoid s = MakeShape(0.04, 0.035, 0.045, e[0], e[1]);
    const double monte_carlo = MonteCarloVolume(s, 400000, rng);
    EXPECT_NEAR(s.Volume() / monte_carlo, 1.0, 0.005)
        << "e1 = " << e[0] << ", e2 = " << e[1] << ": closed form " << s.Volume()
        << " m^3, Monte Carlo " << monte_carlo << " m^3";
  }
}

TEST(SuperellipsoidTest, PepperExampleVolumes) {
  // Worked values of the closed-form volume: 467 ml for the superellipsoid, 302 ml for the
  // ellipsoid (4/3 pi abc), 280 ml for the smaller one.
  EXPECT_NEAR(MakeShape(0.04, 0.04, 0.045, 0.5, 0.5).Volume(), 4.67e-4, 0.005e-4);
  EXPECT_NEAR(MakeShape(0.04, 0.04, 0.045, 1.0, 1.0).Volume(), 3.02e-4, 0.005e-4);
  EXPECT_NEAR(MakeShape(0.035, 0.035, 0.04, 0.7, 0.6).Volume(), 2.80e-4, 0.005e-4);
}

TEST(SuperellipsoidTest, VolumeDoesNotDependOnPose) {
  EXPECT_DOUBLE_EQ(MakeShape(0.04, 0.03, 0.05, 0.6, 0.7, SomePose()).Volume(),
                   MakeShape(0.04, 0.03, 0.05, 0.6, 0.7).Volume());
}

TEST(SuperellipsoidTest, InsideOutsideIsOneAtTheAxisTipsAndZeroAtTheCentre) {
  const Superellipsoid s = MakeShape(0.04, 0.03, 0.05, 0.6, 0.7, SomePose());
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d tip_S = sign * s.semi_axes_m(axis) * Eigen::Vector3d::Unit(axis);
      EXPECT_NEAR(s.InsideOutside(s.T_W_S * tip_S), 1.0, 1e-12) << "axis " << axis;
    }
  }
  EXPECT_EQ(s.InsideOutside(s.center_W()), 0.0);
}

TEST(SuperellipsoidTest, InsideOutsideIsHomogeneousOfDegreeTwoOverE1) {
  const Superellipsoid s = MakeShape(0.04, 0.03, 0.05, 0.6, 0.7);
  const Eigen::Vector3d p_S(0.01, -0.02, 0.015);
  EXPECT_NEAR(s.InsideOutsideLocal(2.0 * p_S), std::pow(2.0, 2.0 / 0.6) * s.InsideOutsideLocal(p_S),
              1e-12);
}

TEST(SuperellipsoidTest, RadialDistanceIsTheDistanceAlongTheRayFromTheCentre) {
  const Superellipsoid s = MakeShape(0.04, 0.03, 0.05, 0.6, 0.7, SomePose());
  for (const Eigen::Vector3d& q_W : s.SampleSurface(50)) {
    const Eigen::Vector3d ray = q_W - s.center_W();
    EXPECT_NEAR(s.RadialDistance(q_W), 0.0, 1e-12);
    EXPECT_NEAR(s.RadialDistance(s.center_W() + 1.5 * ray), 0.5 * ray.norm(), 1e-12);
    EXPECT_NEAR(s.RadialDistance(s.center_W() + 0.25 * ray), 0.75 * ray.norm(), 1e-12);
  }
}

TEST(SuperellipsoidTest, RadialDistanceAtTheCentreIsTheSmallestSemiAxis) {
  const Superellipsoid s = MakeShape(0.04, 0.03, 0.05, 0.6, 0.7, SomePose());
  const double d = s.RadialDistance(s.center_W());
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_DOUBLE_EQ(d, 0.03);
}

TEST(SuperellipsoidTest, SurfaceSamplesLieExactlyOnTheSurface) {
  const Superellipsoid shapes[] = {
      MakeShape(0.04, 0.04, 0.045, 0.5, 0.5),
      MakeShape(0.035, 0.045, 0.04, 0.3, 0.9, SomePose()),
      MakeShape(0.02, 0.15, 0.05, 0.9, 0.3, SomePose()),
      MakeShape(1.0, 2.0, 0.5, 0.1, 1.9,
                MakePose(Eigen::Vector3d(-1, 2, 3), Eigen::Quaterniond(0.3, -0.5, 0.2, 0.7))),
  };
  for (const Superellipsoid& s : shapes) {
    const auto points_W = s.SampleSurface(500);
    ASSERT_EQ(points_W.size(), 500u);
    double worst = 0.0;
    for (const auto& p : points_W) worst = std::max(worst, std::abs(s.InsideOutside(p) - 1.0));
    EXPECT_LT(worst, 1e-9) << "axes " << s.semi_axes_m.transpose() << ", e1 = " << s.e1
                           << ", e2 = " << s.e2;
  }
}

TEST(SuperellipsoidTest, SurfaceSamplesAreSpreadOut) {
  // On the unit sphere the Fibonacci spacing is about sqrt(4 pi / n) = 0.16 for n = 500; the
  // projection and scaling to a fruit-sized shape keep the nearest neighbours millimetres apart.
  const Superellipsoid s = MakeShape(0.04, 0.035, 0.045, 0.5, 0.6, SomePose());
  const auto points = s.SampleSurface(500);
  double closest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      closest = std::min(closest, (points[i] - points[j]).norm());
    }
  }
  EXPECT_GT(closest, 1e-3) << "two surface samples are nearly identical";
}

TEST(SuperellipsoidTest, SurfaceSamplesAreCentredOnTheShape) {
  const Superellipsoid s = MakeShape(0.04, 0.035, 0.045, 0.5, 0.6, SomePose());
  const auto points = s.SampleSurface(1000);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= points.size();
  EXPECT_LT((mean - s.center_W()).norm(), 1e-4) << "mean " << mean.transpose();
}

TEST(SuperellipsoidTest, SampleSurfaceHandlesTinyCounts) {
  const Superellipsoid s = MakeShape(0.04, 0.035, 0.045, 0.5, 0.6, SomePose());
  EXPECT_TRUE(s.SampleSurface(0).empty());
  EXPECT_TRUE(s.SampleSurface(-3).empty());
  const auto one = s.SampleSurface(1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(s.InsideOutside(one[0]), 1.0, 1e-12);
  const auto two = s.SampleSurface(2);  // the two poles
  ASSERT_EQ(two.size(), 2u);
  EXPECT_NEAR((two[0] - two[1]).norm(), 2 * 0.045, 1e-12);
}

TEST(SuperellipsoidTest, OutwardNormalOfASphereIsRadial) {
  const Superellipsoid s = MakeShape(0.04, 0.04, 0.04, 1.0, 1.0, SomePose());
  for (const Eigen::Vector3d& p : s.SampleSurface(200)) {
    const Eigen::Vector3d radial = (p - s.center_W()).normalized();
    EXPECT_LT((s.OutwardNormal(p) - radial).norm(), 1e-12) << "at " << p.transpose();
  }
}

TEST(SuperellipsoidTest, OutwardNormalIsTheNormalisedGradientOfF) {
  // Against central differences of F on a boxy, rotated pepper shape, away from the symmetry
  // planes (where F is smooth but a difference straddles a kink of |.|^(2/e - 1)).
  const Superellipsoid s = MakeShape(0.04, 0.035, 0.045, 0.5, 0.6, SomePose());
  int checked = 0;
  for (const Eigen::Vector3d& p : s.SampleSurface(300)) {
    const Eigen::Vector3d u = (s.T_W_S.inverse() * p).cwiseQuotient(s.semi_axes_m);
    if ((u.cwiseAbs().array() < 0.05).any()) continue;
    Eigen::Vector3d gradient;
    const double h = 1e-7;
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(axis);
      gradient(axis) = s.InsideOutside(p + step) - s.InsideOutside(p - step);
    }
    const Eigen::Vector3d n = s.OutwardNormal(p);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_LT((n - gradient.normalized()).norm(), 1e-5) << "at " << p.transpose();
    EXPECT_GT(n.dot(p - s.center_W()), 0.0) << "outward";
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(SuperellipsoidTest, OutwardNormalOnTheAxesAndAtTheCentre) {
  const Superellipsoid s = MakeShape(0.04, 0.035, 0.045, 0.5, 0.6, SomePose());
  const Eigen::Matrix3d R = s.T_W_S.linear();
  EXPECT_LT((s.OutwardNormal(s.T_W_S * Eigen::Vector3d(0, 0, 0.045)) - R.col(2)).norm(), 1e-12)
      << "the z tip: the axis";
  EXPECT_LT((s.OutwardNormal(s.T_W_S * Eigen::Vector3d(-0.04, 0, 0)) + R.col(0)).norm(), 1e-12)
      << "the -x tip: minus the axis";
  EXPECT_EQ(s.OutwardNormal(s.center_W()), Eigen::Vector3d::Zero()) << "no normal at the centre";
}

}  // namespace
}  // namespace nbv
