#pragma once

#include <vector>

#include "core/completion/shape_tracker.h"
#include "core/config/archive.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"
#include "core/mapping/occupancy_map.h"
#include "core/mapping/tsdf_map.h"
#include "core/perception/outlier_filter.h"
#include "experiments/harness/evaluation.h"

namespace nbv::harness {

// Mapping and shape completion settings; the defaults are the paper's system (docs/defaults.md).
struct ReconstructionConfig {
  // The fruit points of each view pass this filter before the TSDF, as the baseline's cloud
  // passed PCL's StatisticalOutlierRemoval on its way to Voxblox.
  perception::StatisticalOutlierConfig fruit_outlier_filter;
  // The occupancy map (and RVP's ROI layer in it) is built from the rendered depth before the
  // sensor noise (true), as in the baseline, whose planner mapped the simulator's own point cloud
  // while the noise node fed only the fruit pipeline; false maps the noisy frame too.
  bool occupancy_from_ideal_depth = true;
  mapping::TsdfConfig tsdf;
  mapping::OccupancyConfig occupancy;
  completion::ShapeCompletionConfig completion;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("fruit_outlier_filter", &fruit_outlier_filter);
    a->Visit("occupancy_from_ideal_depth", &occupancy_from_ideal_depth);
    a->Visit("tsdf", &tsdf);
    a->Visit("occupancy", &occupancy);
    a->Visit("completion", &completion);
  }
};

// Wall time of each stage of one view, milliseconds.
struct ViewTiming {
  double outlier_filter_ms = 0.0;  // the statistical outlier filter of the fruit points
  double tsdf_ms = 0.0;            // integration of the kept fruit points
  double surface_ms = 0.0;         // TSDF surface extraction
  double occupancy_ms = 0.0;
  // Shape completion, the paper's 1 s loop: clustering, fits of the active set, missing surfaces.
  double completion_ms = 0.0;
  // The inactive set's fits that were due (the 4 s loop; 0 in most views).
  double inactive_refit_ms = 0.0;
};

// The superellipsoid fits of a whole trial, summed over its views (ShapeTracker::UpdateSummary):
// how many ran, failed, also started warm and were won by the start shape, and how many ended
// with a semi-axis at the upper or lower bound (a fit grown to axis_max_m is a runaway), and how
// many were of unchanged points and took the stored result instead of computing it again.
struct FitCounts {
  int fits = 0;
  int failed = 0;
  int warm = 0;
  int cold_kept = 0;
  int at_axis_max = 0;
  int at_axis_min = 0;
  int repeated = 0;

  void Add(const completion::ShapeTracker::UpdateSummary& s) {
    fits += s.fitted;
    failed += s.failed_fits;
    warm += s.warm_fits;
    cold_kept += s.cold_fits_kept;
    at_axis_max += s.fits_at_axis_max;
    at_axis_min += s.fits_at_axis_min;
    repeated += s.repeated_fits;
  }

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("fits", &fits);
    a->Visit("failed", &failed);
    a->Visit("warm", &warm);
    a->Visit("cold_kept", &cold_kept);
    a->Visit("at_axis_max", &at_axis_max);
    a->Visit("at_axis_min", &at_axis_min);
    a->Visit("repeated", &repeated);
  }
};

// What a trial knows about the world: the fruit TSDF, the occupancy map and the tracked shapes.
// Each executed view goes through AddView, in this order: fruit points through the outlier
// filter into the TSDF, the whole cloud into the occupancy map, then shape completion on the
// TSDF surface.
class Reconstruction {
 public:
  explicit Reconstruction(const ReconstructionConfig& config);

  // `cloud_W` is the view's world-frame cloud with per-point fruit flags; T_W_C the camera pose;
  // plan_length_s the simulated time so far (drives the inactive-set refits).
  ViewTiming AddView(const PointCloud& cloud_W, const Pose& T_W_C, double plan_length_s);
  // The same, with the fruit points taken from `cloud_W` and the occupancy map built from
  // `occupancy_cloud_W` (another cloud of the same view, e.g. from the noiseless depth).
  ViewTiming AddView(const PointCloud& cloud_W, const PointCloud& occupancy_cloud_W,
                     const Pose& T_W_C, double plan_length_s);

  const mapping::TsdfMap& tsdf() const { return tsdf_; }
  const mapping::OccupancyMap& occupancy() const { return occupancy_; }
  const completion::ShapeTracker& tracker() const { return tracker_; }
  const PointCloud& surface() const { return surface_; }
  // The fits of every AddView so far.
  const FitCounts& fit_counts() const { return fit_counts_; }

  // The fitted shapes with the surface points they were fitted to (for evaluation).
  std::vector<Detection> Detections() const;

  // Per point of surface(), the id of the tracked shape whose cluster holds it; -1 for points in
  // no cluster (clusters outside the size bounds).
  std::vector<int> SurfaceClusterIds() const;

 private:
  mapping::TsdfMap tsdf_;
  mapping::OccupancyMap occupancy_;
  completion::ShapeTracker tracker_;
  PointCloud surface_;
  FitCounts fit_counts_;
  perception::StatisticalOutlierConfig fruit_filter_;
};

}  // namespace nbv::harness
