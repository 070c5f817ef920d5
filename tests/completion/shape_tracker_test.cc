#include "core/completion/shape_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "core/common/rng.h"
#include "core/config/yaml_archive.h"

namespace nbv::completion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A pepper-like truth at `center`.
Superellipsoid Fruit(const Eigen::Vector3d& center, double size_m = 0.035) {
  Superellipsoid s;
  s.semi_axes_m = Eigen::Vector3d(size_m, 0.9 * size_m, 1.1 * size_m);
  s.e1 = 0.7;
  s.e2 = 0.8;
  s.T_W_S = MakePose(center, Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())));
  return s;
}

// `samples` noise-free Fibonacci samples of `s` with their outward normals, as the TSDF surface
// cloud carries them (the default clustering needs them).
PointCloud Sampled(const Superellipsoid& s, int samples) {
  PointCloud cloud;
  cloud.points = s.SampleSurface(samples);
  for (const Eigen::Vector3d& p : cloud.points) cloud.normals.push_back(s.OutwardNormal(p));
  return cloud;
}

// The part of `s` facing -x (a camera at smaller x), from `samples` Fibonacci samples, with
// 0.5 mm Gaussian noise on the points (the normals are those of the noise-free samples): about
// samples / 2 points.
PointCloud SeenSurface(const Superellipsoid& s, int samples, Rng& rng) {
  PointCloud seen;
  const PointCloud all = Sampled(s, samples);
  for (size_t i = 0; i < all.size(); ++i) {
    const Eigen::Vector3d& p = all.points[i];
    if (p.x() > s.center_W().x()) continue;
    seen.points.push_back(
        p + Eigen::Vector3d(rng.Normal(0, 5e-4), rng.Normal(0, 5e-4), rng.Normal(0, 5e-4)));
    seen.normals.push_back(all.normals[i]);
  }
  return seen;
}

void Append(const PointCloud& part, PointCloud* cloud) {
  cloud->points.insert(cloud->points.end(), part.points.begin(), part.points.end());
  cloud->normals.insert(cloud->normals.end(), part.normals.begin(), part.normals.end());
}

// A cloud of points that all share one normal (degenerate inputs: a line, a speck, one point).
PointCloud WithNormal(std::vector<Eigen::Vector3d> points, const Eigen::Vector3d& normal) {
  PointCloud cloud;
  cloud.normals.assign(points.size(), normal);
  cloud.points = std::move(points);
  return cloud;
}

// `part` with its points (and their normals) in reverse order.
PointCloud Reversed(PointCloud part) {
  std::reverse(part.points.begin(), part.points.end());
  std::reverse(part.normals.begin(), part.normals.end());
  return part;
}

// Centres of fruit k on a 15 cm grid, 4 per row.
Eigen::Vector3d GridCenter(int k) {
  return Eigen::Vector3d(0.6, -0.2 + 0.15 * (k % 4), 0.5 + 0.15 * (k / 4));
}

// A cloud of the given parts, in order.
PointCloud CloudOf(std::initializer_list<PointCloud> parts) {
  PointCloud cloud;
  for (const auto& part : parts) Append(part, &cloud);
  return cloud;
}

// The seen surfaces of fruits 0 .. n - 1 on the grid (300 samples each).
std::vector<PointCloud> SeenFruits(int n, Rng& rng) {
  std::vector<PointCloud> seen;
  for (int k = 0; k < n; ++k) seen.push_back(SeenSurface(Fruit(GridCenter(k)), 300, rng));
  return seen;
}

// The index of the truth centre nearest to p.
int Nearest(const std::vector<Eigen::Vector3d>& centers, const Eigen::Vector3d& p) {
  int best = 0;
  for (int k = 1; k < static_cast<int>(centers.size()); ++k) {
    if ((centers[k] - p).norm() < (centers[best] - p).norm()) best = k;
  }
  return best;
}

bool AllFinite(const TrackedShape& t) {
  bool ok = t.centroid_W.allFinite() && t.center_estimate_W.allFinite() &&
            t.shape.semi_axes_m.allFinite() && std::isfinite(t.shape.e1) &&
            std::isfinite(t.shape.e2) && t.shape.T_W_S.matrix().allFinite() &&
            t.missing.missing_centroid_W.allFinite() && t.missing.complete_center_W.allFinite();
  for (const auto& p : t.points_W) ok = ok && p.allFinite();
  for (const auto& p : t.missing.missing_points_W) ok = ok && p.allFinite();
  return ok;
}

TEST(ShapeTrackerTest, IdsFollowSlightlyMovedClustersWhateverTheirOrderInTheCloud) {
  Rng rng(11);
  std::vector<Eigen::Vector3d> centers = {GridCenter(0), GridCenter(1), GridCenter(2)};
  PointCloud first;
  for (const auto& c : centers) Append(SeenSurface(Fruit(c), 400, rng), &first);
  ShapeCompletionConfig warm_config;
  warm_config.warm_start = true;
  ShapeTracker tracker(warm_config);
  tracker.Update(first, 0.0);
  std::map<int, int> fruit_of_id;
  for (const auto& t : tracker.shapes()) fruit_of_id[t.id] = Nearest(centers, t.centroid_W);
  ASSERT_EQ(fruit_of_id.size(), 3u);

  // Move every fruit by 5-8 mm and list them in reverse order, so the cluster order changes.
  const Eigen::Vector3d moves[] = {{0.005, 0, 0}, {0, -0.006, 0.003}, {-0.004, 0.004, 0.005}};
  PointCloud second;
  for (int k = 2; k >= 0; --k) {
    centers[k] += moves[k];
    Append(SeenSurface(Fruit(centers[k]), 400, rng), &second);
  }
  const auto summary = tracker.Update(second, 1.0);
  EXPECT_EQ(summary.new_ids, 0) << "every moved cluster is within the 3 cm association gate";
  ASSERT_EQ(tracker.shapes().size(), 3u);
  for (const auto& t : tracker.shapes()) {
    ASSERT_EQ(fruit_of_id.count(t.id), 1u) << "id " << t.id << " is new";
    EXPECT_EQ(Nearest(centers, t.centroid_W), fruit_of_id[t.id]) << "id " << t.id << " moved fruit";
    EXPECT_EQ(t.fits, 2) << "id " << t.id << " was fitted before";
  }
  EXPECT_EQ(summary.warm_fits, 3) << "every shape also started from its previous fit";
}

TEST(ShapeTrackerTest, NewClusterGetsAFreshIdAndVanishedIdsAreNotReused) {
  Rng rng(12);
  PointCloud ab;
  Append(SeenSurface(Fruit(GridCenter(0)), 400, rng), &ab);
  Append(SeenSurface(Fruit(GridCenter(1)), 400, rng), &ab);
  ShapeTracker tracker({});
  tracker.Update(ab, 0.0);
  PointCloud ac;
  Append(SeenSurface(Fruit(GridCenter(0)), 400, rng), &ac);
  Append(SeenSurface(Fruit(GridCenter(5)), 400, rng), &ac);
  const auto summary = tracker.Update(ac, 1.0);
  EXPECT_EQ(summary.new_ids, 1);
  ASSERT_EQ(tracker.shapes().size(), 2u);
  EXPECT_EQ(tracker.shapes()[0].id, 0) << "fruit 0 kept its id";
  EXPECT_EQ(tracker.shapes()[1].id, 2) << "the new fruit must not take the vanished fruit's id 1";
  EXPECT_LT((tracker.shapes()[1].centroid_W - GridCenter(5)).norm(), 0.03);
}

TEST(ShapeTrackerTest, ASplitClusterHandsItsIdToOnePartOnly) {
  // Two 3 cm spheres, closest points 8 mm apart (one cluster), then 12 mm apart (two clusters),
  // with the paper's plain clustering (the default's normal rule would keep them apart at 8 mm).
  // Both parts lie within the widened gate of the merged cluster, but association is one-to-one.
  const auto spheres = [](double gap_m) {
    PointCloud cloud;
    for (const double side : {-1.0, 1.0}) {
      Superellipsoid s;
      s.semi_axes_m = Eigen::Vector3d::Constant(0.03);
      s.T_W_S = MakePose(Eigen::Vector3d(0.6 + side * (0.03 + gap_m / 2), 0.0, 0.5),
                         Eigen::Quaterniond::Identity());
      Append(Sampled(s, 600), &cloud);
    }
    return cloud;
  };
  ShapeCompletionConfig config;
  config.clustering.max_normal_angle_rad = 0.0;
  config.association_distance_m = 0.05;
  config.fit.max_iterations = 20;  // the two-sphere cluster fits badly and slowly; not the point
  ShapeTracker tracker(config);
  ASSERT_EQ(tracker.Update(spheres(0.008), 0.0).clusters, 1);
  const auto summary = tracker.Update(spheres(0.012), 1.0);
  ASSERT_EQ(summary.clusters, 2);
  EXPECT_EQ(summary.new_ids, 1);
  ASSERT_EQ(tracker.shapes().size(), 2u);
  EXPECT_EQ(tracker.shapes()[0].id, 0) << "one part keeps the merged cluster's id";
  EXPECT_EQ(tracker.shapes()[1].id, 1) << "the other part must get a new id, not a duplicate";
}

TEST(ShapeTrackerTest, ActiveSetIsTheTenSmallestOfTwelveClusters) {
  Rng rng(13);
  PointCloud cloud;
  // Fruit k has about 100 + 10 k points; listed largest first so size order != id order.
  for (int k = 11; k >= 0; --k) {
    Append(SeenSurface(Fruit(GridCenter(k)), 200 + 20 * k, rng), &cloud);
  }
  ShapeTracker tracker({});
  const auto summary = tracker.Update(cloud, 0.0);
  ASSERT_EQ(summary.clusters, 12);
  EXPECT_EQ(summary.active, 10);
  EXPECT_EQ(summary.fitted, 12) << "inactive shapes are fitted on first sight";
  EXPECT_EQ(summary.refit_inactive, 2);
  std::vector<size_t> sizes;
  for (const auto& t : tracker.shapes()) sizes.push_back(t.points_W.size());
  std::sort(sizes.begin(), sizes.end());
  ASSERT_LT(sizes[9], sizes[10]) << "test geometry: sizes must separate the two sets";
  for (const auto& t : tracker.shapes()) {
    EXPECT_EQ(t.active, t.points_W.size() <= sizes[9])
        << "id " << t.id << ", " << t.points_W.size() << " points";
    if (t.active) {
      EXPECT_EQ(t.missing.num_samples, 500) << "active shapes get a missing surface";
      EXPECT_TRUE(t.missing.enters_planning) << "half-seen fruit, id " << t.id;
    } else {
      EXPECT_EQ(t.missing.num_samples, 0) << "inactive shapes get no missing surface";
      EXPECT_FALSE(t.missing.enters_planning);
    }
  }
}

TEST(ShapeTrackerTest, EqualSizedClustersEnterTheActiveSetByLowerId) {
  Rng rng(14);
  PointCloud cloud;
  for (int k = 0; k < 3; ++k) {
    // The same noise-free sample at three places: exactly equal sizes.
    Append(Sampled(Fruit(GridCenter(k)), 300), &cloud);
  }
  ShapeCompletionConfig config;
  config.active_set_size = 2;
  ShapeTracker tracker(config);
  tracker.Update(cloud, 0.0);
  ASSERT_EQ(tracker.shapes().size(), 3u);
  EXPECT_TRUE(tracker.shapes()[0].active);
  EXPECT_TRUE(tracker.shapes()[1].active);
  EXPECT_FALSE(tracker.shapes()[2].active) << "tie in size: the higher id is left out";
}

TEST(ShapeTrackerTest, InactiveShapeIsRefitOnlyAfterFourSecondsOfPlanLength) {
  Rng rng(15);
  ShapeCompletionConfig config;
  config.active_set_size = 0;  // everything inactive
  ShapeTracker tracker(config);
  const Superellipsoid truth = Fruit(GridCenter(0));
  PointCloud cloud;
  Append(SeenSurface(truth, 400, rng), &cloud);
  const struct {
    double plan_length_s;
    bool refit;
  } steps[] = {{0.0, true}, {1.0, false}, {3.99, false}, {4.0, true}, {7.9, false}, {8.0, true}};
  int expected_fits = 0;
  for (const auto& step : steps) {
    // New points every time (another noise draw), as a growing TSDF would give.
    PointCloud moved;
    Append(SeenSurface(truth, 400, rng), &moved);
    const Superellipsoid before = tracker.shapes().empty() ? truth : tracker.shapes()[0].shape;
    const auto summary = tracker.Update(moved, step.plan_length_s);
    expected_fits += step.refit;
    ASSERT_EQ(tracker.shapes().size(), 1u);
    const TrackedShape& t = tracker.shapes()[0];
    EXPECT_EQ(summary.refit_inactive, step.refit ? 1 : 0) << "at " << step.plan_length_s << " s";
    EXPECT_EQ(t.fits, expected_fits) << "at " << step.plan_length_s << " s";
    EXPECT_EQ(t.fitted_this_update, step.refit);
    EXPECT_TRUE(t.has_fit);
    EXPECT_EQ(t.points_W, moved.points) << "the points are always the latest";
    if (!step.refit) {
      EXPECT_TRUE(t.shape.T_W_S.isApprox(before.T_W_S, 0.0)) << "the previous fit is kept";
      EXPECT_EQ(t.shape.semi_axes_m, before.semi_axes_m);
    }
  }
  EXPECT_EQ(tracker.shapes()[0].last_fit_plan_length_s, 8.0);
}

TEST(ShapeTrackerTest, UpdateActiveLeavesInactiveFitsToRefitInactive) {
  // Twelve clusters, ten active: UpdateActive fits only those ten; RefitInactive fits the two
  // new inactive ones; the pair gives exactly what Update gives.
  Rng rng(21);
  std::vector<PointCloud> clouds(2);
  for (auto& cloud : clouds) {
    for (int k = 11; k >= 0; --k)
      Append(SeenSurface(Fruit(GridCenter(k)), 200 + 20 * k, rng), &cloud);
  }
  ShapeTracker split({}), whole({});
  for (int i = 0; i < 2; ++i) {
    const double plan_length_s = 4.0 * i;  // the second update is due for the inactive shapes
    ShapeTracker::UpdateSummary summary = split.UpdateActive(clouds[i], plan_length_s);
    EXPECT_EQ(summary.fitted, 10) << "update " << i << ": the active set only";
    EXPECT_EQ(summary.refit_inactive, 0);
    for (const TrackedShape& t : split.shapes()) {
      EXPECT_EQ(t.fitted_this_update, t.active) << "update " << i << ", id " << t.id;
    }
    split.RefitInactive(&summary);
    EXPECT_EQ(summary.fitted, 12) << "update " << i;
    EXPECT_EQ(summary.refit_inactive, 2) << "update " << i;
    split.RefitInactive(&summary);
    EXPECT_EQ(summary.fitted, 12) << "a second call fits nothing";

    const ShapeTracker::UpdateSummary expected = whole.Update(clouds[i], plan_length_s);
    EXPECT_EQ(expected.fitted, summary.fitted);
    ASSERT_EQ(split.shapes().size(), whole.shapes().size());
    for (size_t j = 0; j < split.shapes().size(); ++j) {
      const TrackedShape& a = split.shapes()[j];
      const TrackedShape& b = whole.shapes()[j];
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.shape.T_W_S.matrix(), b.shape.T_W_S.matrix()) << "id " << a.id;
      EXPECT_EQ(a.shape.semi_axes_m, b.shape.semi_axes_m) << "id " << a.id;
      EXPECT_EQ(a.missing.missing_points_W, b.missing.missing_points_W) << "id " << a.id;
    }
  }
}

TEST(ShapeTrackerTest, WarmStartKeepsTheBetterOfTheTwoFits) {
  // Scans of one fruit (independent noise) and of it moved by a few mm: with warm_start every
  // refit also starts from the previous fit, and the kept fit never costs more than the fit from
  // the start shape alone (what a tracker without warm_start computes on the same points).
  Rng rng(16);
  ShapeCompletionConfig warm_config;
  warm_config.warm_start = true;
  ShapeTracker tracker(warm_config);
  for (int k = 0; k < 4; ++k) {
    const Superellipsoid truth =
        Fruit(GridCenter(0) + Eigen::Vector3d(0.002 * k, -0.001 * k, 0.0), 0.04);
    PointCloud scan;
    Append(SeenSurface(truth, 1200, rng), &scan);
    const auto summary = tracker.Update(scan, k);
    ShapeTracker fresh({});
    fresh.Update(scan, k);
    ASSERT_EQ(tracker.shapes().size(), 1u);
    ASSERT_EQ(fresh.shapes().size(), 1u);
    const TrackedShape& kept = tracker.shapes()[0];
    const TrackedShape& cold = fresh.shapes()[0];
    ASSERT_TRUE(kept.has_fit) << kept.fit_message;
    EXPECT_EQ(summary.warm_fits, k == 0 ? 0 : 1) << "update " << k;
    EXPECT_LE(kept.fit_cost, cold.fit_cost) << "update " << k;
    EXPECT_LT((kept.shape.center_W() - cold.shape.center_W()).norm(), 5e-4)
        << "a well-posed fit reaches the same optimum from either start, update " << k;
  }
}

TEST(ShapeTrackerTest, UnchangedClustersKeepTheirConvergedFits) {
  // Three fruits; in the second update only the last one has new points (a view that saw only
  // it). The other two are point for point the clusters of their converged fits: kept, not refit.
  Rng rng(23);
  const auto seen = SeenFruits(3, rng);
  const PointCloud first = CloudOf({seen[0], seen[1], seen[2]});
  const PointCloud second =
      CloudOf({seen[0], seen[1], SeenSurface(Fruit(GridCenter(2)), 300, rng)});

  ShapeCompletionConfig config;
  config.reuse_unchanged_fits = true;  // off by default
  ShapeTracker tracker(config);
  const auto summary1 = tracker.Update(first, 0.0);
  ASSERT_EQ(summary1.fitted, 3);
  ASSERT_EQ(summary1.reused_fits, 0) << "nothing to reuse in the first update";
  const std::vector<TrackedShape> before = tracker.shapes();
  for (const TrackedShape& t : before) ASSERT_EQ(t.outcome, FitOutcome::kConverged) << t.id;

  const auto summary2 = tracker.Update(second, 1.0);
  EXPECT_EQ(summary2.reused_fits, 2) << "fruits 0 and 1 did not change";
  EXPECT_EQ(summary2.fitted, 1) << "only fruit 2 is refit";
  EXPECT_EQ(summary2.center_estimates, 1) << "and only its centre is estimated again";
  ASSERT_EQ(tracker.shapes().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const TrackedShape& t = tracker.shapes()[k];
    ASSERT_EQ(t.id, before[k].id);
    EXPECT_TRUE(t.fitted_this_update) << "id " << t.id << ": its fit holds for the latest points";
    EXPECT_EQ(t.fits, k < 2 ? 1 : 2) << "id " << t.id;
    if (k < 2) {
      EXPECT_EQ(t.shape.T_W_S.matrix(), before[k].shape.T_W_S.matrix()) << "id " << t.id;
      EXPECT_EQ(t.shape.semi_axes_m, before[k].shape.semi_axes_m) << "id " << t.id;
      EXPECT_EQ(t.last_fit_plan_length_s, 0.0) << "the kept fit is the one made at 0 s";
      EXPECT_FALSE(t.missing.missing_points_W.empty()) << "active: the missing surface is there";
    }
  }
}

TEST(ShapeTrackerTest, ARepeatedFitIsWhatFittingAgainGives) {
  // Without warm starts (the default) the fit of unchanged points is taken from the last one
  // instead of being computed: it must equal, bit for bit, a fit computed afresh from the same
  // points and centre estimate, and count as a fit in every respect.
  Rng rng(26);
  PointCloud cloud;
  for (int k = 0; k < 3; ++k) Append(SeenSurface(Fruit(GridCenter(k)), 300, rng), &cloud);
  ShapeCompletionConfig config;
  ASSERT_FALSE(config.warm_start);
  ShapeTracker tracker(config);
  tracker.Update(cloud, 0.0);
  const auto summary = tracker.Update(cloud, 1.0);
  EXPECT_EQ(summary.repeated_fits, 3) << "every cluster is unchanged";
  EXPECT_EQ(summary.fitted, 3) << "a repeated fit is a fit";
  EXPECT_EQ(summary.reused_fits, 0) << "reuse_unchanged_fits is off by default";
  for (const TrackedShape& t : tracker.shapes()) {
    const FitResult fresh = FitSuperellipsoid(t.points_W, t.center_estimate_W, config.fit);
    EXPECT_EQ(t.outcome, fresh.outcome) << "id " << t.id;
    EXPECT_EQ(t.fit_message, fresh.message) << "id " << t.id;
    EXPECT_EQ(t.fit_iterations, fresh.iterations) << "id " << t.id;
    EXPECT_EQ(t.fit_cost, fresh.final_cost) << "id " << t.id;
    EXPECT_EQ(t.shape.T_W_S.matrix(), fresh.shape.T_W_S.matrix()) << "id " << t.id;
    EXPECT_EQ(t.shape.semi_axes_m, fresh.shape.semi_axes_m) << "id " << t.id;
    EXPECT_EQ(t.shape.e1, fresh.shape.e1) << "id " << t.id;
    EXPECT_EQ(t.shape.e2, fresh.shape.e2) << "id " << t.id;
    EXPECT_EQ(t.fits, 2) << "id " << t.id;
    EXPECT_EQ(t.last_fit_plan_length_s, 1.0) << "id " << t.id << ": fitted at the latest update";
  }
}

TEST(ShapeTrackerTest, AChangedClusterIsFittedAgain) {
  // Fruit 1's points come in reverse order the second time: not the points of its last fit, so
  // its fit is computed, while the other two are repeated.
  Rng rng(27);
  const auto seen = SeenFruits(3, rng);
  ShapeTracker tracker({});
  tracker.Update(CloudOf({seen[0], seen[1], seen[2]}), 0.0);
  const auto summary = tracker.Update(CloudOf({seen[0], Reversed(seen[1]), seen[2]}), 1.0);
  EXPECT_EQ(summary.fitted, 3);
  EXPECT_EQ(summary.repeated_fits, 2) << "fruits 0 and 2 are unchanged, fruit 1 is not";
}

TEST(ShapeTrackerTest, WarmRefittingAnUnchangedClusterReturnsItsConvergedFit) {
  // With warm starts, unchanged clusters are fitted again, and for well-posed fits the refit from
  // the converged fit lands on it again, to well below anything a metric resolves (0.1 % of
  // volume, 50 um), which is what makes reuse_unchanged_fits a fair speed option for such fits.
  // With the baseline's per-point priors (the default) the cost is n times larger and Ceres'
  // relative tolerances stop within ~0.05 % and ~20 um.
  Rng rng(24);
  PointCloud cloud;
  for (int k = 0; k < 3; ++k) Append(SeenSurface(Fruit(GridCenter(k)), 300, rng), &cloud);
  ShapeCompletionConfig config;
  config.warm_start = true;
  ShapeTracker tracker(config);
  tracker.Update(cloud, 0.0);
  const std::vector<TrackedShape> before = tracker.shapes();
  const auto summary = tracker.Update(cloud, 1.0);
  EXPECT_EQ(summary.reused_fits, 0) << "reuse is off by default";
  EXPECT_EQ(summary.repeated_fits, 0) << "a warm fit is computed";
  EXPECT_EQ(summary.fitted, 3) << "every active shape is refit";
  EXPECT_EQ(summary.center_estimates, 0) << "unchanged points keep their normals and centre";
  for (size_t k = 0; k < before.size(); ++k) {
    const TrackedShape& t = tracker.shapes()[k];
    ASSERT_EQ(t.outcome, FitOutcome::kConverged) << t.fit_message;
    EXPECT_NEAR(t.shape.Volume() / before[k].shape.Volume(), 1.0, 1e-3) << "id " << t.id;
    EXPECT_LT((t.shape.center_W() - before[k].shape.center_W()).norm(), 5e-5) << "id " << t.id;
  }
}

TEST(ShapeTrackerTest, AKeptCentreEstimateEqualsARecomputedOne) {
  // From a common first update, `keeping` sees the same cloud again and keeps every centre
  // estimate; `recomputing` first sees fruit 1's points in reverse order, so when the original
  // cloud comes back its points differ from its last fit's and its centre is estimated anew. The
  // kept estimate must be exactly the recomputed one.
  Rng rng(25);
  const auto seen = SeenFruits(3, rng);
  const PointCloud cloud = CloudOf({seen[0], seen[1], seen[2]});
  const PointCloud shuffled = CloudOf({seen[0], Reversed(seen[1]), seen[2]});
  ShapeTracker keeping({});
  keeping.Update(cloud, 0.0);
  ShapeTracker recomputing = keeping;
  recomputing.Update(shuffled, 0.5);
  const auto kept = keeping.Update(cloud, 1.0);
  const auto recomputed = recomputing.Update(cloud, 1.0);
  EXPECT_EQ(kept.center_estimates, 0);
  EXPECT_EQ(recomputed.center_estimates, 1) << "fruit 1 differs from its last fit's points";
  ASSERT_EQ(keeping.shapes().size(), 3u);
  const TrackedShape& a = keeping.shapes()[1];
  const TrackedShape& b = recomputing.shapes()[1];
  EXPECT_EQ(a.center_estimate_W, b.center_estimate_W) << "a kept estimate is the recomputed one";
}

TEST(ShapeTrackerTest, SameInputsGiveIdenticalShapes) {
  std::vector<PointCloud> clouds(2);
  Rng rng(17);
  for (auto& cloud : clouds) {
    for (int k = 0; k < 3; ++k) Append(SeenSurface(Fruit(GridCenter(k)), 300, rng), &cloud);
  }
  ShapeTracker a({}), b({});
  for (int i = 0; i < 2; ++i) {
    a.Update(clouds[i], i);
    b.Update(clouds[i], i);
  }
  ASSERT_EQ(a.shapes().size(), b.shapes().size());
  for (size_t i = 0; i < a.shapes().size(); ++i) {
    EXPECT_EQ(a.shapes()[i].id, b.shapes()[i].id);
    EXPECT_EQ(a.shapes()[i].shape.T_W_S.matrix(), b.shapes()[i].shape.T_W_S.matrix());
    EXPECT_EQ(a.shapes()[i].shape.semi_axes_m, b.shapes()[i].shape.semi_axes_m);
    EXPECT_EQ(a.shapes()[i].missing.missing_points_W, b.shapes()[i].missing.missing_points_W);
  }
}

TEST(ShapeTrackerTest, EmptyAndOnePointCloudsGiveNoShapes) {
  ShapeTracker tracker({});
  const auto empty = tracker.Update(PointCloud{}, 0.0);
  EXPECT_EQ(empty.clusters, 0);
  EXPECT_EQ(empty.fitted, 0);
  EXPECT_TRUE(tracker.shapes().empty());
  const PointCloud one = WithNormal({Eigen::Vector3d(0.1, 0.2, 0.3)}, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(tracker.Update(one, 1.0).clusters, 0);
  EXPECT_TRUE(tracker.shapes().empty());
}

TEST(ShapeTrackerTest, CollinearClusterIsAFailedFitNotACrash) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i) points.push_back(Eigen::Vector3d(0.5 + 0.002 * i, 0.1, 0.7));
  const PointCloud line = WithNormal(points, Eigen::Vector3d::UnitZ());
  ShapeCompletionConfig warm_config;
  warm_config.warm_start = true;
  ShapeTracker tracker(warm_config);
  const auto summary = tracker.Update(line, 0.0);
  ASSERT_EQ(summary.clusters, 1);
  EXPECT_EQ(summary.failed_fits, 1);
  const TrackedShape& t = tracker.shapes()[0];
  EXPECT_EQ(t.outcome, FitOutcome::kInvalidInput) << t.fit_message;
  EXPECT_FALSE(t.has_fit);
  EXPECT_FALSE(t.missing.enters_planning) << "no fit, no missing surface";
  EXPECT_TRUE(AllFinite(t));
  // The next update must not warm-start from the failed start shape.
  tracker.Update(line, 1.0);
  EXPECT_FALSE(tracker.shapes()[0].warm_started);
}

TEST(ShapeTrackerTest, EveryFitStartsFromTheStartShapeByDefault) {
  // The baseline matcher fits from a = b = c = 0.05 m every time: a second update of the same
  // points gives exactly the first update's fit.
  Rng rng(31);
  PointCloud cloud;
  Append(SeenSurface(Fruit(GridCenter(0), 0.04), 1200, rng), &cloud);
  ShapeTracker tracker({});
  tracker.Update(cloud, 0.0);
  const Superellipsoid first = tracker.shapes().at(0).shape;
  const auto summary = tracker.Update(cloud, 1.0);
  EXPECT_EQ(summary.warm_fits, 0) << "warm_start is off by default";
  EXPECT_FALSE(tracker.shapes().at(0).warm_started);
  EXPECT_EQ(tracker.shapes().at(0).shape.semi_axes_m, first.semi_axes_m);
  EXPECT_EQ(tracker.shapes().at(0).shape.center_W(), first.center_W());
}

TEST(ShapeTrackerTest, FitsAtTheAxisBoundsAreCounted) {
  // A sphere of 18 cm radius, seen whole, cannot fit inside the 0.15 m bound; a 4 cm fruit
  // touches neither bound.
  ShapeTracker tracker({});
  PointCloud big;
  Append(Sampled(Fruit(GridCenter(0), 0.18), 9000), &big);
  const auto at_bound = tracker.Update(big, 0.0);
  ASSERT_EQ(at_bound.clusters, 1);
  EXPECT_EQ(at_bound.fits_at_axis_max, 1) << tracker.shapes()[0].shape.semi_axes_m.transpose();
  EXPECT_EQ(at_bound.fits_at_axis_min, 0);
  ShapeTracker other({});
  PointCloud small;
  Append(Sampled(Fruit(GridCenter(0), 0.04), 1500), &small);
  const auto inside = other.Update(small, 0.0);
  EXPECT_EQ(inside.fits_at_axis_max, 0);
  EXPECT_EQ(inside.fits_at_axis_min, 0);
}

// With warm starts the kept fit is the lower-cost one of the fit from the previous shape and the
// fit from the start shape, each computed here on the tracked points and centre estimate.
TEST(ShapeTrackerTest, WarmStartKeepsTheLowerCostOfTheTwoStarts) {
  Rng rng(33);
  ShapeCompletionConfig config;
  config.warm_start = true;
  ShapeTracker tracker(config);
  for (int k = 0; k < 4; ++k) {
    PointCloud scan;
    Append(
        SeenSurface(Fruit(GridCenter(0) + Eigen::Vector3d(0.003 * k, 0.0, 0.0), 0.04), 1200, rng),
        &scan);
    const std::vector<TrackedShape> before = tracker.shapes();
    const auto summary = tracker.Update(scan, k);
    ASSERT_EQ(tracker.shapes().size(), 1u);
    const TrackedShape& t = tracker.shapes()[0];
    ASSERT_TRUE(t.has_fit) << t.fit_message;
    if (k == 0) {
      EXPECT_EQ(summary.warm_fits, 0) << "nothing to start from";
      continue;
    }
    ASSERT_EQ(before.size(), 1u);
    EXPECT_EQ(summary.warm_fits, 1);
    const FitResult warm =
        FitSuperellipsoid(t.points_W, t.center_estimate_W, config.fit, &before[0].shape);
    const FitResult cold = FitSuperellipsoid(t.points_W, t.center_estimate_W, config.fit);
    const bool cold_wins = cold.final_cost < warm.final_cost;
    const FitResult& expected = cold_wins ? cold : warm;
    EXPECT_EQ(t.warm_started, !cold_wins) << "update " << k;
    EXPECT_EQ(summary.cold_fits_kept, cold_wins ? 1 : 0) << "update " << k;
    EXPECT_EQ(t.fit_cost, expected.final_cost) << "update " << k;
    EXPECT_EQ(t.shape.semi_axes_m, expected.shape.semi_axes_m) << "update " << k;
  }
}

TEST(ShapeTrackerTest, TinyClusterIsTooFewPointsNotACrash) {
  ShapeCompletionConfig config;
  config.clustering.min_points = 3;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5; ++i) {
    points.push_back(Eigen::Vector3d(0.002 * i, 0.003 * (i % 2), 0.001 * (i % 3)));
  }
  const PointCloud tiny = WithNormal(points, Eigen::Vector3d::UnitZ());
  ShapeTracker tracker(config);
  const auto summary = tracker.Update(tiny, 0.0);
  ASSERT_EQ(summary.clusters, 1);
  EXPECT_EQ(tracker.shapes()[0].outcome, FitOutcome::kTooFewPoints);
  EXPECT_EQ(summary.failed_fits, 1);
  EXPECT_TRUE(AllFinite(tracker.shapes()[0]));
}

TEST(ShapeTrackerTest, NaNPointsAreIgnored) {
  Rng rng(18);
  PointCloud cloud;
  Append(SeenSurface(Fruit(GridCenter(0)), 400, rng), &cloud);
  for (int i = 0; i < 7; ++i) {
    cloud.points.insert(cloud.points.begin() + 10 * i, {kNaN, 0.0, 0.0});
    cloud.normals.insert(cloud.normals.begin() + 10 * i, Eigen::Vector3d::UnitZ());
  }
  ShapeTracker tracker({});
  const auto summary = tracker.Update(cloud, 0.0);
  EXPECT_EQ(summary.non_finite_points, 7);
  ASSERT_EQ(summary.clusters, 1);
  EXPECT_TRUE(tracker.shapes()[0].has_fit) << tracker.shapes()[0].fit_message;
  EXPECT_TRUE(AllFinite(tracker.shapes()[0]));
}

TEST(ShapeTrackerTest, NormalRuleKeepsFruitsCloserThanTheToleranceApart) {
  // Two 3 cm spheres whose closest points are 6 mm apart, seen whole with outward normals: the
  // normal rule (normals within 45 degrees) gives two shapes, the paper's plain rule (the
  // default) one.
  PointCloud cloud;
  for (const double side : {-1.0, 1.0}) {
    Superellipsoid s;
    s.semi_axes_m = Eigen::Vector3d::Constant(0.03);
    s.T_W_S =
        MakePose(Eigen::Vector3d(0.6 + side * 0.033, 0.0, 0.5),
                 Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, side * Eigen::Vector3d::UnitY())));
    Append(Sampled(s, 1500), &cloud);
  }
  ShapeCompletionConfig with_rule;
  with_rule.clustering.max_normal_angle_rad = M_PI / 4;
  ShapeTracker normal_rule(with_rule);
  EXPECT_EQ(normal_rule.Update(cloud, 0.0).clusters, 2) << "facing surfaces do not link";
  ShapeCompletionConfig plain;
  ASSERT_EQ(plain.clustering.max_normal_angle_rad, 0.0) << "plain clustering is the default";
  plain.fit.max_iterations = 5;  // the two-sphere fit is not the point
  ShapeTracker merged(plain);
  EXPECT_EQ(merged.Update(cloud, 0.0).clusters, 1) << "a 6 mm gap is bridged by 1 cm";
}

TEST(ShapeTrackerDeathTest, NormalRuleNeedsTheCloudsNormals) {
  PointCloud cloud;
  cloud.points.assign(60, Eigen::Vector3d(0.1, 0.2, 0.3));
  ShapeCompletionConfig with_rule;
  with_rule.clustering.max_normal_angle_rad = M_PI / 4;
  ShapeTracker tracker(with_rule);
  EXPECT_DEATH(tracker.Update(cloud, 0.0), "needs one normal per point");
}

TEST(ShapeCompletionConfigTest, NestedYamlLoadsAndRoundTrips) {
  const auto config = config::LoadYamlString<ShapeCompletionConfig>(
      "clustering: {min_points: 20, max_normal_angle_rad: 0.785}\nmissing: {num_samples: 300}\n"
      "fit: {max_iterations: 50, linear_solver: dense_qr}\nactive_set_size: 5\n");
  EXPECT_EQ(config.clustering.min_points, 20);
  EXPECT_EQ(config.clustering.max_points, 10000) << "absent keys keep their defaults";
  EXPECT_EQ(config.missing.num_samples, 300);
  EXPECT_EQ(config.fit.max_iterations, 50);
  EXPECT_EQ(config.fit.linear_solver, LinearSolver::kDenseQr);
  EXPECT_EQ(config.clustering.max_normal_angle_rad, 0.785);
  EXPECT_EQ(config.active_set_size, 5);
  const auto again = config::LoadYamlString<ShapeCompletionConfig>(config::ToYaml(config));
  EXPECT_EQ(config::ToYaml(again), config::ToYaml(config));
}

}  // namespace
}  // namespace nbv::completion

namespace nbv::completion {
namespace {

TEST(ShapeTrackerFitSubsetTest, FitUsesAtMostMaxFitPointsAndStillRecoversTheShape) {
  Rng rng(21);
  const Superellipsoid truth = Fruit(Eigen::Vector3d(0.3, 0.6, 0.4), 0.04);
  PointCloud scan;
  Append(SeenSurface(truth, 2400, rng), &scan);
  ShapeCompletionConfig config;
  config.max_fit_points = 300;
  ShapeTracker subset(config);
  subset.Update(scan, 0.0);
  ShapeTracker all({});
  all.Update(scan, 0.0);
  ASSERT_EQ(subset.shapes().size(), 1u);
  ASSERT_EQ(all.shapes().size(), 1u);
  const TrackedShape& s = subset.shapes()[0];
  const TrackedShape& a = all.shapes()[0];
  ASSERT_TRUE(s.has_fit) << s.fit_message;
  EXPECT_EQ(s.fit_points, 300);
  EXPECT_EQ(a.fit_points, static_cast<int>(a.points_W.size())) << "0 means every point";
  EXPECT_EQ(s.points_W.size(), a.points_W.size()) << "the shape keeps all its points";
  EXPECT_LT((s.shape.center_W() - truth.center_W()).norm(), 0.003);
  EXPECT_NEAR(s.shape.Volume() / a.shape.Volume(), 1.0, 0.03)
      << "a 300-point subset fits about the same shape as all " << a.points_W.size();
}

}  // namespace
}  // namespace nbv::completion
