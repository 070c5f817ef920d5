#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/completion/clustering.h"
#include "core/completion/missing_surface.h"
#include "core/completion/superellipsoid_fit.h"
#include "core/config/archive.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/superellipsoid.h"

namespace nbv::completion {

// The whole shape-completion step: clustering, normals and centre, fit, active and inactive sets,
// missing surfaces.
struct ShapeCompletionConfig {
  ClusteringConfig clustering;
  // Neighbourhood radius of the normals (EstimateNormals).
  double normal_radius_m = 0.015;
  // Pull of the centre estimate toward the cluster mean (EstimateCenter).
  double center_lambda = 2.5;
  FitConfig fit;
  MissingSurfaceConfig missing;
  // The this-many smallest clusters form the active set.
  int active_set_size = 10;
  // An inactive shape is refitted once this much plan length has passed since its last fit.
  double inactive_refit_interval_s = 4.0;
  // A new cluster keeps the id of a previous shape whose cluster centroid or fitted centre is
  // within this distance of the new cluster's centroid.
  double association_distance_m = 0.03;
  // The fit uses at most this many of a cluster's points, an evenly strided subset (0 = all). The
  // fit's cost is linear in the points and a 1000-3000 point TSDF cluster is oversampled for 12
  // parameters; normals, centre estimate and missing surfaces always use every point. With 500
  // on the paper protocol, completion took 37 % less time and the cells' mean volume accuracy
  // moved by -0.2 to +2.7 points (experiments/speed_fit_subset.yaml, docs/performance.md).
  int max_fit_points = 0;
  // true: a shape whose cluster is point for point the one of its last fit, and whose last fit
  // converged, keeps that fit instead of being refitted. Normals, centre estimate and prior are
  // functions of the points, and most clusters are untouched by a given view (a view updates the
  // TSDF only where it sees fruit), so this skips most of the fitting work (ring: active-set
  // completion 36 -> 21-23 ms median). But Ceres' "converged" is a small relative cost change,
  // not a stationary point: a warm refit of the same points usually runs more than 3 iterations
  // and moves on. Well-posed fits barely move (< 0.2 % in volume), ill-posed ones (merged
  // clusters) creep from view to view: in scenario 1's RVP+VPD trial, whose views do not depend
  // on fits, keeping fits turned one merged fit's 744 ml into 1094 ml and the trial's mean volume
  // accuracy from 69.1 % into 59.4 %. So the default, false, refits every due shape, as the
  // paper does; true is for speed studies. Since then the default takes the stored result of an
  // unchanged cluster itself when fits start cold (`repeated_fits`: fitting again gives it), so
  // true saves work only with warm_start. A kept fit keeps the plan length it was made at, so an
  // inactive shape stays due and is refitted as soon as its cluster changes: on the paper
  // protocol with cold starts, true took 7 % more completion time
  // (experiments/speed_reuse_fits.yaml, docs/performance.md).
  bool reuse_unchanged_fits = false;
  // Start each fit of a shape from its previous fit as well (true), not only from the fixed start
  // shape (a = b = c = 0.05 m, e1 = e2 = 0.5, centre at the estimate) as the baseline matcher
  // does every time (false, the default); the fit of lower cost is kept. A warm fit alone would be
  // a defect: Ceres' "converged" is a small relative cost change, so a warm refit of an ill-posed
  // cluster (one-sided, few points, or two merged fruits) continues from where the last one
  // stopped, and such fits crept from view to view to 8-12 times the fruit's volume where a fit
  // of the same points from the start shape was within 3 % (docs/fits.md). Costs a second fit.
  bool warm_start = false;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("clustering", &clustering);
    a->Visit("normal_radius_m", &normal_radius_m, config::Range::Positive());
    a->Visit("center_lambda", &center_lambda, config::Range::NonNegative());
    a->Visit("fit", &fit);
    a->Visit("missing", &missing);
    a->Visit("active_set_size", &active_set_size, config::Range::NonNegative());
    a->Visit("inactive_refit_interval_s", &inactive_refit_interval_s, config::Range::NonNegative());
    a->Visit("association_distance_m", &association_distance_m, config::Range::NonNegative());
    a->Visit("max_fit_points", &max_fit_points, config::Range::NonNegative());
    a->Visit("reuse_unchanged_fits", &reuse_unchanged_fits);
    a->Visit("warm_start", &warm_start);
    a->Require(max_fit_points == 0 || max_fit_points >= 10, "max_fit_points",
               "must be 0 (all points) or at least 10");
  }
};

// One fruit hypothesis: a cluster of the latest update and its (possibly older) fit.
struct TrackedShape {
  // Stable across updates while the cluster can be associated (ShapeTracker::Update); never
  // reused for another cluster.
  int id = -1;
  // The cluster's points from the latest update, and their mean.
  std::vector<Eigen::Vector3d> points_W;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  // In the active set of the latest update.
  bool active = false;

  // The latest fit attempt (possibly from an earlier update, for inactive shapes):
  // has_fit: the solver returned a usable solution (kConverged or kNoConvergence, i.e. Ceres'
  // IsSolutionUsable), and `shape` is it; otherwise `shape` is FitSuperellipsoid's start shape
  // and must not be used. Always finite.
  bool has_fit = false;
  Superellipsoid shape;
  FitOutcome outcome = FitOutcome::kInvalidInput;
  std::string fit_message;
  int fit_iterations = 0;     // Levenberg-Marquardt iterations
  double fit_cost = 0.0;      // FitResult::final_cost of the kept fit
  bool warm_started = false;  // started from this id's previous fit (and kept that fit)
  Eigen::Vector3d center_estimate_W = Eigen::Vector3d::Zero();  // EstimateCenter's, the prior
  int fit_points = 0;                                           // cluster size when fitted
  double last_fit_plan_length_s = 0.0;
  int fits = 0;                     // fit attempts for this id over all updates
  bool fitted_this_update = false;  // the fit fields above are from the latest update
  // The latest points are exactly (same points, same order) those of the latest fit attempt.
  bool fit_on_latest_points = false;

  // Active shapes with a fit: the missing surface against the latest points. Otherwise empty,
  // with enters_planning false.
  MissingSurface missing;
};

// Keeps the fruit hypotheses of one trial across views: association, active and inactive sets,
// fits, missing surfaces. Deterministic: the same sequence of inputs gives the same shapes, ids and
// fits; time is the simulated plan length passed in, never the clock. Single-threaded.
class ShapeTracker {
 public:
  // Requires a valid config (what loading through Serialize guarantees).
  explicit ShapeTracker(const ShapeCompletionConfig& config);

  struct UpdateSummary {
    int clusters = 0;        // clusters found (= shapes() after the update)
    int active = 0;          // shapes in the active set
    int fitted = 0;          // fits run in this update, active and inactive
    int refit_inactive = 0;  // of those, for inactive shapes
    int failed_fits = 0;     // fits of this update without a usable solution
    int warm_fits = 0;       // fits also started from the shape's previous fit (warm_start)
    int cold_fits_kept = 0;  // of those, the fit from the start shape had the lower cost
    // Usable fits of this update with a semi-axis at fit.axis_max_m (within 1e-9 m), and those
    // with one at fit.axis_min_m.
    int fits_at_axis_max = 0;
    int fits_at_axis_min = 0;
    int reused_fits = 0;  // due shapes that kept their converged fit (unchanged cluster)
    // Of `fitted`: fits of a cluster that is point for point the one of its last fit, without
    // warm starts, whose result is the stored one (the same as fitting again, not computed).
    int repeated_fits = 0;
    int center_estimates = 0;   // normals + centre estimates computed (not kept from the last fit)
    int entering_planning = 0;  // active shapes whose missing surface enters planning
    int new_ids = 0;            // clusters that could not be associated with a previous shape
    int non_finite_points = 0;  // input points ignored
  };

  // One update on the TSDF surface cloud (surface_W.points, and surface_W.normals when
  // clustering.max_normal_angle_rad > 0: then one per point is required), at the trial's plan
  // length so far. In this order:
  // 1. Euclidean clustering of the points (EuclideanClusters); shapes() is rebuilt from these
  //    clusters (shapes whose cluster is gone are dropped).
  // 2. Association: the distance of a new cluster to a previous shape is the smaller of
  //    ||centroid_new - centroid_old|| and, when the old shape has a fit, ||centroid_new -
  //    centre_fit||. Pairs within association_distance_m are matched one-to-one, greedily by
  //    increasing distance (ties: lower cluster index, then lower id). A matched cluster keeps
  //    the id and its fit state; the others get new ids in cluster order.
  // 3. Sets: the active_set_size clusters with the fewest points (ties: lower id) are active.
  // 4. Fits: every active shape, and every inactive one that was never fitted or whose last fit
  //    is at least inactive_refit_interval_s of plan length old; the others keep their previous
  //    fit (with the new points). A fit estimates normals and the centre on the new points (kept
  //    from the last fit when the points are exactly those of the last fit: the same values) and,
  //    with warm_start, also starts from the previous fit of the same id. Without warm_start, the
  //    fit of such unchanged points is the stored one (repeated_fits), which is what fitting again
  //    gives. A failed fit is
  //    recorded in the shape's outcome and message. With reuse_unchanged_fits, a due shape whose
  //    points are exactly those of its last fit, which converged, keeps it (reused_fits; its
  //    fits count and last fit time stay).
  // 5. Missing surfaces of the active shapes with a fit.
  // plan_length_s must be finite and not less than in the previous update.
  // Update is UpdateActive followed by RefitInactive; the two are separate so that callers can
  // time the paper's two loops (the active set after every view, the inactive set every 4 s)
  // apart. Fits of different shapes are independent, so the split changes no result.
  UpdateSummary Update(const PointCloud& surface_W, double plan_length_s);
  // Steps 1-3, the fits of step 4 for the active shapes, and step 5.
  UpdateSummary UpdateActive(const PointCloud& surface_W, double plan_length_s);
  // The fits of step 4 for the inactive shapes that are due at the plan length of the latest
  // UpdateActive; adds them to *summary (fitted, refit_inactive, failed_fits). Requires a
  // preceding UpdateActive; calling it twice fits nothing the second time.
  void RefitInactive(UpdateSummary* summary);

  // The shapes of the latest update, ordered by id.
  const std::vector<TrackedShape>& shapes() const { return shapes_; }
  const ShapeCompletionConfig& config() const { return config_; }

 private:
  // Step 4 for one shape at the latest plan length.
  void Fit(TrackedShape* shape, UpdateSummary* summary) const;

  ShapeCompletionConfig config_;
  std::vector<TrackedShape> shapes_;
  int next_id_ = 0;
  double last_plan_length_s_ = 0.0;
  bool updated_ = false;
};

}  // namespace nbv::completion
