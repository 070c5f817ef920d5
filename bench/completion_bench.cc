// Cost of the shape-completion steps (clustering, normals, fit, tracker) on synthetic fruit
// surface clouds shaped like the TSDF clouds of a trial: superellipsoids of pepper size
// (semi-axes 3-4.5 cm), the surface sampled at ~0.08 points per mm^2 (a 4 mm TSDF's zero
// crossings) on the 60 % of it that faces a camera, with 1 mm noise. One fruit is ~1500 points,
// fourteen fruits ~20 000: the numbers of the scenario-1 ring (`nbvsc reconstruct` reports the
// per-view totals).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/common/rng.h"
#include "core/completion/clustering.h"
#include "core/completion/normals.h"
#include "core/completion/radial_residual.h"
#include "core/completion/shape_tracker.h"
#include "core/completion/superellipsoid_fit.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/superellipsoid.h"

namespace {

using nbv::Rng;
using nbv::Superellipsoid;
namespace completion = nbv::completion;

Superellipsoid RandomFruit(const Eigen::Vector3d& centre, Rng& rng) {
  Superellipsoid s;
  s.semi_axes_m =
      Eigen::Vector3d(rng.Uniform(0.03, 0.04), rng.Uniform(0.03, 0.04), rng.Uniform(0.035, 0.045));
  s.e1 = rng.Uniform(0.4, 0.8);
  s.e2 = rng.Uniform(0.4, 0.8);
  s.T_W_S = nbv::MakePose(centre, Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(-0.3, 0.3),
                                                                       Eigen::Vector3d::UnitX())));
  return s;
}

// The observed part of a fruit: samples whose outward direction faces +x or +y within ~100 deg.
std::vector<Eigen::Vector3d> ObservedSurface(const Superellipsoid& s, Rng& rng) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d view = Eigen::Vector3d(1.0, 1.0, 0.3).normalized();
  for (const Eigen::Vector3d& p : s.SampleSurface(2500)) {
    if ((p - s.center_W()).normalized().dot(view) < -0.2) continue;
    points.push_back(p + 0.001 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
  }
  return points;
}

// Fourteen fruits on two "plants", at least 3 cm apart surface to surface.
std::vector<std::vector<Eigen::Vector3d>> FourteenFruits(std::vector<Superellipsoid>* truth) {
  Rng rng(7);
  std::vector<std::vector<Eigen::Vector3d>> fruits;
  for (int plant = 0; plant < 2; ++plant) {
    for (int i = 0; i < 7; ++i) {
      const Eigen::Vector3d centre(0.5 * plant + 0.12 * (i % 2), 0.6, 0.25 + 0.12 * i);
      truth->push_back(RandomFruit(centre, rng));
      fruits.push_back(ObservedSurface(truth->back(), rng));
    }
  }
  return fruits;
}

// The fourteen fruits as one cloud with outward normals (the gradient direction of each truth's F
// at the noisy point), as the TSDF surface cloud carries them.
nbv::PointCloud FourteenFruitsCloud(std::vector<Superellipsoid>* truth) {
  const auto fruits = FourteenFruits(truth);
  nbv::PointCloud cloud;
  for (size_t k = 0; k < fruits.size(); ++k) {
    const Superellipsoid& s = (*truth)[k];
    for (const Eigen::Vector3d& p : fruits[k]) {
      cloud.points.push_back(p);
      cloud.normals.push_back(s.OutwardNormal(p));
    }
  }
  return cloud;
}

// The default clustering (state.range(0) = 1: outward normals within 45 degrees) or the paper's
// plain Euclidean rule (0).
void BM_EuclideanClusters(benchmark::State& state) {
  std::vector<Superellipsoid> truth;
  const nbv::PointCloud cloud = FourteenFruitsCloud(&truth);
  completion::ClusteringConfig config;
  if (state.range(0) == 0) config.max_normal_angle_rad = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(completion::EuclideanClusters(cloud.points, config, cloud.normals));
  }
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_EuclideanClusters)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_EstimateNormals(benchmark::State& state) {
  std::vector<Superellipsoid> truth;
  const auto fruits = FourteenFruits(&truth);
  for (auto _ : state) benchmark::DoNotOptimize(completion::EstimateNormals(fruits[0], 0.015));
  state.counters["points"] = static_cast<double>(fruits[0].size());
}
BENCHMARK(BM_EstimateNormals)->Unit(benchmark::kMillisecond);

// A fit from the baseline's start (state.range(0) = 0) or warm from a shape 5 mm and 10 % off.
void BM_FitSuperellipsoid(benchmark::State& state) {
  std::vector<Superellipsoid> truth;
  const auto fruits = FourteenFruits(&truth);
  const std::vector<Eigen::Vector3d>& points = fruits[0];
  const Eigen::Vector3d centre =
      completion::EstimateCenter(points, completion::EstimateNormals(points, 0.015), 2.5);
  Superellipsoid warm = truth[0];
  warm.semi_axes_m *= 1.1;
  warm.T_W_S.translation() += Eigen::Vector3d(0.005, 0.0, 0.0);
  const bool warm_start = state.range(0) != 0;
  int iterations = 0;
  for (auto _ : state) {
    const completion::FitResult fit = completion::FitSuperellipsoid(
        points, centre, completion::FitConfig{}, warm_start ? &warm : nullptr);
    iterations = fit.iterations;
    benchmark::DoNotOptimize(fit);
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_FitSuperellipsoid)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The fit's residuals of one fruit's points, with (state.range(0) = 1) or without the Jacobian:
// the work of one Ceres evaluation, without Ceres.
void BM_RadialResiduals(benchmark::State& state) {
  std::vector<Superellipsoid> truth;
  const auto fruits = FourteenFruits(&truth);
  const std::vector<Eigen::Vector3d>& points = fruits[0];
  const Superellipsoid& s = truth[0];
  const double shape[5] = {s.semi_axes_m.x(), s.semi_axes_m.y(), s.semi_axes_m.z(), s.e1, s.e2};
  const Eigen::Vector3d t = s.center_W();
  const Eigen::Quaterniond r(s.T_W_S.linear());
  const double q[4] = {r.w(), r.x(), r.y(), r.z()};
  const size_t n = points.size();
  std::vector<double> residuals(n), d_shape(5 * n), d_t(3 * n), d_q(4 * n);
  const bool jacobian = state.range(0) != 0;
  for (auto _ : state) {
    completion::internal::RadialResiduals(
        points, shape, t.data(), q, residuals.data(), jacobian ? d_shape.data() : nullptr,
        jacobian ? d_t.data() : nullptr, jacobian ? d_q.data() : nullptr);
    benchmark::DoNotOptimize(residuals.data());
    benchmark::ClobberMemory();
  }
  state.counters["points"] = static_cast<double>(n);
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}
BENCHMARK(BM_RadialResiduals)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One ShapeTracker update of all fourteen fruits after a first one on the same cloud (ten
// active): state.range(0) = 0 refits them (warm, reuse_unchanged_fits off), 1 keeps their
// converged fits, as for clusters a view did not touch.
void BM_ShapeTrackerUpdate(benchmark::State& state) {
  std::vector<Superellipsoid> truth;
  const nbv::PointCloud cloud = FourteenFruitsCloud(&truth);
  double plan_length_s = 0.0;
  completion::ShapeCompletionConfig config;
  config.reuse_unchanged_fits = state.range(0) != 0;
  completion::ShapeTracker tracker{config};
  tracker.Update(cloud, plan_length_s);
  for (auto _ : state) {
    plan_length_s += 1.0;
    benchmark::DoNotOptimize(tracker.Update(cloud, plan_length_s));
  }
  state.counters["points"] = static_cast<double>(cloud.points.size());
}
BENCHMARK(BM_ShapeTrackerUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
