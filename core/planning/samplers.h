#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/rng.h"
#include "core/completion/shape_tracker.h"
#include "core/config/archive.h"
#include "core/mapping/occupancy_map.h"
#include "core/planning/viewpoint.h"

namespace nbv::planning {

// The viewpoint samplers: exploration contours and ROI contours (RVP's samplers 7 and 3) and
// NBV-SC's missing-surface targets. Each sampler finds its candidate targets in the map, draws
// viewpoints from them with the Rng (the same map, inputs and Rng state give the same samples) and
// drops the samples its own rule rejects (workspace, occupied origin). The reachability and VpD
// filters and the gains are the planner's (planners.h).
//
// Every returned Viewpoint has origin_W, a unit direction_W, target_W and T_W_C = OrientedPose(
// origin_W, direction_W, R_W_current); gain, vpd and utility keep their defaults.

// How many samples one sampler draws per planning iteration and how far from its target a
// sampled origin lies (uniform in [min_distance_m, max_distance_m], the sensor's 0.3-0.5 m).
struct SamplerConfig {
  int num_samples = 100;
  double min_distance_m = 0.3;
  double max_distance_m = 0.5;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("num_samples", &num_samples, config::Range::Closed(0, 100000));
    a->Visit("min_distance_m", &min_distance_m, config::Range::Positive());
    a->Visit("max_distance_m", &max_distance_m, config::Range::Positive());
    a->Require(min_distance_m <= max_distance_m, "max_distance_m", "must be >= min_distance_m");
  }
};

// What one sampler drew.
struct SampleSet {
  // The samples that passed the sampler's own rejection rules, in draw order.
  std::vector<Viewpoint> viewpoints;
  // Missing-surface sampler only (empty otherwise): per viewpoint, the index into the shapes
  // vector of the shape whose missing surface it targets.
  std::vector<int> shape_indices;
  size_t num_targets = 0;  // candidate targets found in the map
  int drawn = 0;           // samples drawn (<= num_samples; fewer only for the contours)
  int rejected = 0;        // of those, rejected by the sampler (drawn - viewpoints.size())
};

// --- Exploration contours (RVP's CONTOUR sampler) ---

// The free cells whose centre lies in sampling_box_W (closed) and that have both an unknown and
// an occupied 6-neighbour, sorted by CellKey. Found from the occupied cells (a target lies next
// to one), so the cost grows with the occupied surface near the box, not with its free volume.
std::vector<mapping::CellKey> ContourTargets(const mapping::OccupancyMap& map,
                                             const Eigen::AlignedBox3d& sampling_box_W);

// The surface normal of a cell: minus the normalised sum of the offsets to its occupied
// 18-neighbours; zero when there is none or they cancel.
Eigen::Vector3d ContourNormal(const mapping::OccupancyMap& map, const mapping::CellKey& key);

// Draws min(num_samples, targets) distinct ContourTargets, in target order (selection sampling:
// every subset of that size equally likely, as the baseline's std::sample). Per target: normal n
// (ContourNormal), r ~ U[min_distance_m, max_distance_m], origin = centre + n r, direction -n.
// Rejected: a zero normal, an origin outside workspace_W (closed) or in an occupied cell.
SampleSet SampleContours(const mapping::OccupancyMap& map,
                         const Eigen::AlignedBox3d& sampling_box_W,
                         const Eigen::AlignedBox3d& workspace_W, const Eigen::Matrix3d& R_W_current,
                         const SamplerConfig& config, Rng& rng);

// --- ROI contours (RVP's ROI_CONTOUR sampler) ---

// The free, non-ROI 6-neighbours of ROI cells that themselves have an unknown 6-neighbour, with
// their centre in sampling_box_W (closed), sorted by CellKey.
std::vector<mapping::CellKey> RoiContourTargets(const mapping::OccupancyMap& map,
                                                const Eigen::AlignedBox3d& sampling_box_W);

// Draws num_samples targets uniformly with replacement from RoiContourTargets (none when there
// are none). Per draw: r ~ U[min_distance_m, max_distance_m], origin = target + r u with u an
// isotropic Gaussian vector normalised (a uniform point on the sphere), direction target -
// origin. Rejected: an origin outside workspace_W.
SampleSet SampleRoiContours(const mapping::OccupancyMap& map,
                            const Eigen::AlignedBox3d& sampling_box_W,
                            const Eigen::AlignedBox3d& workspace_W,
                            const Eigen::Matrix3d& R_W_current, const SamplerConfig& config,
                            Rng& rng);

// --- NBV-SC missing-surface targets and the viewpoints aimed at them ---

// The targets of one shape.
struct MissingSurfaceTargets {
  int shape_index = -1;  // into the shapes vector
  // Free 6-neighbours of the predicted fruit cells: the cells of the missing points that are
  // unknown in the map. Sorted by CellKey, no duplicates.
  std::vector<mapping::CellKey> targets;
};

// True for a shape whose missing surface the planner uses: active, fitted, entering planning.
bool UsesMissingSurface(const completion::TrackedShape& shape);

// For each shape with UsesMissingSurface, in shapes order, its targets; shapes without any target
// are left out.
std::vector<MissingSurfaceTargets> MissingSurfaceTargetCells(
    const mapping::OccupancyMap& map, const std::vector<completion::TrackedShape>& shapes);

// Draws num_samples targets spread over the shapes with targets: draw i goes to the
// (i mod k)-th of the k shapes, and the target is uniform (with replacement) among that shape's.
// direction = (c_complete - p_target) / |.|, origin = p_target - direction d with d ~
// U[min_distance_m, max_distance_m]. Rejected: a target at c_complete, an origin outside
// workspace_W. shape_indices gives each viewpoint's shape.
SampleSet SampleMissingSurface(const mapping::OccupancyMap& map,
                               const std::vector<completion::TrackedShape>& shapes,
                               const Eigen::AlignedBox3d& workspace_W,
                               const Eigen::Matrix3d& R_W_current, const SamplerConfig& config,
                               Rng& rng);

}  // namespace nbv::planning
