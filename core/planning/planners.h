#pragma once

#include <memory>

#include "core/planning/planner.h"
#include "core/planning/planner_config.h"

namespace nbv::planning {

// The one registry of planners: NBV-SC, RVP or RVP+VPD by config.type, each a composition of the
// shared samplers (samplers.h), filters and gains (gains.h, dissimilarity.h); none includes
// another. The config must satisfy PlannerConfig::Serialize's rules and nbvsc.n_min >= 1
// (NBV_CHECK).
//
// Every planner evaluates a sampled candidate in this order, so that no gain is computed for a
// candidate that does not count: the sampler's own rules (workspace membership, ...), then, for
// the planners with VpD, VpD = MinDissimilarity(candidate, input.past) and the drop below
// vpd.min_vpd, then input.reachable(T_W_C); then the gain (times VpD where VpD applies) and the
// utility Utility(gain, origin, camera position, alpha). Both ray gains take config.gain. Lists are
// ranked by utility, best first, ties in draw order.
//
// nbvsc: when some shape is active, fitted and enters planning, the missing-surface sampler
//   (nbvsc.targeted) with gain MissingSurfaceGain(n_missing, n_min, ...) of the candidate's shape;
//   the candidates with utility > nbvsc.min_utility, branch kTargeted. When none qualifies (or
//   no shape has a missing surface): exploration contours with MultiRayUnknownGain, all that
//   pass the filters, branch kExploration.
// rvp / rvp_vpd: every iteration both the ROI contours (rvp.roi) with RoiVicinityGain and the
//   exploration contours with RoiVicinityGain towards each contour target (rvp.exploration_gain
//   roi_vicinity, the default) or MultiRayUnknownGain (multi_ray); the whole ROI list (branch kRoi)
//   when it is not empty and its best utility > rvp.roi_min_best_utility, else the exploration list
//   (branch kExploration). rvp_vpd applies the VpD filter and weighting to both lists.
// An empty final list gives branch kNone. input.map and input.reachable must be set
// (NBV_CHECK); input.shapes may be null (no shapes).
//
// PlanningOutput.sampled, .kept, .vpd_checked and .vpd_dropped count over every list evaluated
// in the call (the samplers' draws; the candidates that passed every filter before any utility
// threshold; the candidates VpD was computed for, and those it dropped); .note says per list what
// happened.
std::unique_ptr<ViewpointPlanner> MakePlanner(const PlannerConfig& config);

}  // namespace nbv::planning
