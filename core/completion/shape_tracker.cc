#include "core/completion/shape_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <utility>

#include "core/common/check.h"
#include "core/completion/normals.h"

namespace nbv::completion {
namespace {

// Whether a semi-axis of `s` lies at `bound` (within 1e-9 m: Ceres keeps a bounded parameter
// exactly on its bound).
bool AtAxisBound(const Superellipsoid& s, double bound) {
  return ((s.semi_axes_m.array() - bound).abs() <= 1e-9).any();
}

// At most `max_points` of `points` (all when max_points is 0 or not exceeded), taken at evenly
// spaced indices so the subset spreads like the whole (the TSDF surface comes in spatial order).
std::vector<Eigen::Vector3d> StridedSubset(const std::vector<Eigen::Vector3d>& points,
                                           int max_points) {
  if (max_points <= 0 || points.size() <= static_cast<size_t>(max_points)) return points;
  std::vector<Eigen::Vector3d> subset;
  subset.reserve(max_points);
  for (int i = 0; i < max_points; ++i) {
    subset.push_back(points[static_cast<size_t>(i) * points.size() / max_points]);
  }
  return subset;
}

bool IsUsable(FitOutcome outcome) {
  return outcome == FitOutcome::kConverged || outcome == FitOutcome::kNoConvergence;
}

Eigen::Vector3d Mean(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return points.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(points.size()));
}

bool IsFiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// A candidate match of new cluster `cluster` with previous shape number `previous`.
struct Match {
  double distance_m;
  int cluster;
  int previous;
};

}  // namespace

ShapeTracker::ShapeTracker(const ShapeCompletionConfig& config) : config_(config) {
  const ClusteringConfig& c = config_.clustering;
  NBV_CHECK_MSG(c.tolerance_m > 0.0 && std::isfinite(c.tolerance_m) && c.min_points >= 1 &&
                    c.min_points <= c.max_points,
                "invalid ShapeCompletionConfig::clustering");
  NBV_CHECK_MSG(config_.normal_radius_m > 0.0 && std::isfinite(config_.normal_radius_m),
                "ShapeCompletionConfig::normal_radius_m must be finite and > 0");
  NBV_CHECK_MSG(IsFiniteNonNegative(config_.center_lambda),
                "ShapeCompletionConfig::center_lambda must be finite and >= 0");
  const MissingSurfaceConfig& m = config_.missing;
  NBV_CHECK_MSG(m.num_samples >= 1 && m.missing_distance_m > 0.0 &&
                    std::isfinite(m.missing_distance_m) && m.min_missing >= 0,
                "invalid ShapeCompletionConfig::missing");
  NBV_CHECK_MSG(config_.active_set_size >= 0, "ShapeCompletionConfig::active_set_size >= 0");
  NBV_CHECK_MSG(IsFiniteNonNegative(config_.inactive_refit_interval_s),
                "ShapeCompletionConfig::inactive_refit_interval_s must be finite and >= 0");
  NBV_CHECK_MSG(IsFiniteNonNegative(config_.association_distance_m),
                "ShapeCompletionConfig::association_distance_m must be finite and >= 0");
}

ShapeTracker::UpdateSummary ShapeTracker::Update(const PointCloud& surface_W,
                                                 double plan_length_s) {
  UpdateSummary summary = UpdateActive(surface_W, plan_length_s);
  RefitInactive(&summary);
  return summary;
}

ShapeTracker::UpdateSummary ShapeTracker::UpdateActive(const PointCloud& surface_W,
                                                       double plan_length_s) {
  NBV_CHECK_MSG(std::isfinite(plan_length_s), "plan length must be finite");
  NBV_CHECK_MSG(!updated_ || plan_length_s >= last_plan_length_s_,
                "plan length must not decrease between updates");
  updated_ = true;
  last_plan_length_s_ = plan_length_s;

  UpdateSummary summary;
  for (const Eigen::Vector3d& p : surface_W.points) {
    if (!p.allFinite()) ++summary.non_finite_points;
  }

  // 1. Clusters, in EuclideanClusters' order.
  const std::vector<std::vector<int>> clusters =
      EuclideanClusters(surface_W.points, config_.clustering, surface_W.normals);
  const int num_clusters = static_cast<int>(clusters.size());
  summary.clusters = num_clusters;
  std::vector<TrackedShape> next(clusters.size());
  for (int i = 0; i < num_clusters; ++i) {
    TrackedShape& shape = next[i];
    shape.points_W.reserve(clusters[i].size());
    for (const int index : clusters[i]) shape.points_W.push_back(surface_W.points[index]);
    shape.centroid_W = Mean(shape.points_W);
  }

  // 2. Association, greedy by distance over all pairs within the gate.
  std::vector<Match> matches;
  for (int i = 0; i < num_clusters; ++i) {
    for (int j = 0; j < static_cast<int>(shapes_.size()); ++j) {
      const TrackedShape& old = shapes_[j];
      double distance = (next[i].centroid_W - old.centroid_W).norm();
      if (old.has_fit)
        distance = std::min(distance, (next[i].centroid_W - old.shape.center_W()).norm());
      if (distance <= config_.association_distance_m) matches.push_back({distance, i, j});
    }
  }
  std::sort(matches.begin(), matches.end(), [](const Match& x, const Match& y) {
    return std::tie(x.distance_m, x.cluster, x.previous) <
           std::tie(y.distance_m, y.cluster, y.previous);
  });
  std::vector<int> previous_of(clusters.size(), -1);
  std::vector<char> previous_taken(shapes_.size(), 0);
  for (const Match& match : matches) {
    if (previous_of[match.cluster] >= 0 || previous_taken[match.previous]) continue;
    previous_of[match.cluster] = match.previous;
    previous_taken[match.previous] = 1;
  }
  for (int i = 0; i < num_clusters; ++i) {
    TrackedShape& shape = next[i];
    if (previous_of[i] < 0) {
      shape.id = next_id_++;
      ++summary.new_ids;
      continue;
    }
    // Keep the id and the fit state; points, centroid and set membership are new.
    TrackedShape& old = shapes_[previous_of[i]];
    shape.id = old.id;
    shape.has_fit = old.has_fit;
    shape.shape = old.shape;
    shape.outcome = old.outcome;
    shape.fit_message = std::move(old.fit_message);
    shape.fit_iterations = old.fit_iterations;
    shape.fit_cost = old.fit_cost;
    shape.warm_started = old.warm_started;
    shape.center_estimate_W = old.center_estimate_W;
    shape.fit_points = old.fit_points;
    shape.last_fit_plan_length_s = old.last_fit_plan_length_s;
    shape.fits = old.fits;
    shape.fit_on_latest_points = old.fit_on_latest_points && old.points_W == shape.points_W;
  }

  // 3. Sets: the smallest clusters are active.
  std::vector<int> by_size(clusters.size());
  for (int i = 0; i < num_clusters; ++i) by_size[i] = i;
  std::sort(by_size.begin(), by_size.end(), [&](int x, int y) {
    return std::make_pair(next[x].points_W.size(), next[x].id) <
           std::make_pair(next[y].points_W.size(), next[y].id);
  });
  const int num_active = std::min(config_.active_set_size, num_clusters);
  for (int k = 0; k < num_active; ++k) next[by_size[k]].active = true;
  summary.active = num_active;

  // Everything below goes in id order.
  std::sort(next.begin(), next.end(),
            [](const TrackedShape& x, const TrackedShape& y) { return x.id < y.id; });

  // 4. Fits of the active set and 5. missing surfaces.
  for (TrackedShape& shape : next) {
    if (!shape.active) continue;
    Fit(&shape, &summary);
    if (shape.has_fit) {
      shape.missing = EstimateMissingSurface(shape.shape, shape.points_W, config_.missing);
      if (shape.missing.enters_planning) ++summary.entering_planning;
    }
  }
  shapes_ = std::move(next);
  return summary;
}

void ShapeTracker::RefitInactive(UpdateSummary* summary) {
  NBV_CHECK_MSG(updated_, "RefitInactive needs a preceding UpdateActive");
  for (TrackedShape& shape : shapes_) {
    if (shape.active || shape.fitted_this_update) continue;
    const bool due = shape.fits == 0 || last_plan_length_s_ - shape.last_fit_plan_length_s >=
                                            config_.inactive_refit_interval_s;
    if (due) Fit(&shape, summary);
  }
}

void ShapeTracker::Fit(TrackedShape* shape, UpdateSummary* summary) const {
  if (config_.reuse_unchanged_fits && shape->fit_on_latest_points && shape->has_fit &&
      shape->outcome == FitOutcome::kConverged) {
    shape->fitted_this_update = true;
    ++summary->reused_fits;
    return;
  }
  // Normals and the centre estimate are functions of the points alone: a cluster that is point for
  // point the one of its last fit keeps that estimate (exactly what recomputing would give).
  if (!shape->fit_on_latest_points) {
    const std::vector<Eigen::Vector3d> normals =
        EstimateNormals(shape->points_W, config_.normal_radius_m);
    shape->center_estimate_W = EstimateCenter(shape->points_W, normals, config_.center_lambda);
    ++summary->center_estimates;
  }
  bool warm = config_.warm_start && shape->has_fit;
  const std::vector<Eigen::Vector3d> fit_points =
      StridedSubset(shape->points_W, config_.max_fit_points);
  FitResult fit;
  if (!config_.warm_start && shape->fit_on_latest_points && shape->fits > 0) {
    // Without warm starts every fit starts from the start shape, so a fit is a function of its
    // points and centre estimate alone (Ceres is deterministic single-threaded), and both are
    // those of the stored fit: the stored result is what fitting again would return. Everything
    // below (counts, fit time) proceeds as after a fit.
    fit.outcome = shape->outcome;
    fit.message = shape->fit_message;
    fit.shape = shape->shape;
    fit.iterations = shape->fit_iterations;
    fit.final_cost = shape->fit_cost;
    ++summary->repeated_fits;
  } else {
    fit = FitSuperellipsoid(fit_points, shape->center_estimate_W, config_.fit,
                            warm ? &shape->shape : nullptr);
  }
  if (warm) {
    // The previous fit is only a second start: a warm refit of an ill-posed cluster continues
    // from wherever the last one stopped and can stay far from the fit the same points get from
    // the start shape. The start shape is always tried too; the lower cost wins.
    ++summary->warm_fits;
    FitResult cold = FitSuperellipsoid(fit_points, shape->center_estimate_W, config_.fit);
    if (IsUsable(cold.outcome) && (!IsUsable(fit.outcome) || cold.final_cost < fit.final_cost)) {
      fit = std::move(cold);
      warm = false;
      ++summary->cold_fits_kept;
    }
  }
  if (IsUsable(fit.outcome)) {
    if (AtAxisBound(fit.shape, config_.fit.axis_max_m)) ++summary->fits_at_axis_max;
    if (AtAxisBound(fit.shape, config_.fit.axis_min_m)) ++summary->fits_at_axis_min;
  }
  shape->has_fit = IsUsable(fit.outcome);
  shape->shape = fit.shape;
  shape->outcome = fit.outcome;
  shape->fit_message = fit.message;
  shape->fit_iterations = fit.iterations;
  shape->fit_cost = fit.final_cost;
  shape->warm_started = warm;
  shape->fit_points = static_cast<int>(fit_points.size());
  shape->last_fit_plan_length_s = last_plan_length_s_;
  ++shape->fits;
  shape->fitted_this_update = true;
  shape->fit_on_latest_points = true;
  ++summary->fitted;
  if (!shape->active) ++summary->refit_inactive;
  if (!shape->has_fit) ++summary->failed_fits;
}

}  // namespace nbv::completion
