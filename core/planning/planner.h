#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/rng.h"
#include "core/completion/shape_tracker.h"
#include "core/config/archive.h"
#include "core/geometry/pose.h"
#include "core/mapping/occupancy_map.h"
#include "core/planning/dissimilarity.h"
#include "core/planning/gains.h"
#include "core/planning/viewpoint.h"

namespace nbv::planning {

// Which list a planner's ranked candidates came from (views.csv's "branch").
enum class Branch { kTargeted, kExploration, kRoi, kNone };
const char* BranchName(Branch branch);

// What a planner sees in one iteration. Everything is borrowed for the call.
struct PlanningInput {
  const mapping::OccupancyMap* map = nullptr;
  // The tracker's shapes after the latest update (active ones carry their missing surface).
  const std::vector<completion::TrackedShape>* shapes = nullptr;
  Pose T_W_camera = Pose::Identity();  // where the camera is now
  std::vector<Viewpoint> past;         // executed views, oldest first (origin and direction)
  Eigen::AlignedBox3d workspace_W;     // allowed camera origins
  Eigen::AlignedBox3d sampling_box_W;  // where exploration/ROI targets may lie
  // IK reachability (with validity) of a camera pose; the harness provides it.
  std::function<bool(const Pose& T_W_C)> reachable;
};

struct PlanningOutput {
  Branch branch = Branch::kNone;
  std::vector<Viewpoint> ranked;  // best utility first; empty when nothing qualifies
  int sampled = 0;                // candidates drawn by the samplers of this iteration
  int kept = 0;                   // candidates that passed every filter (before the threshold)
  int vpd_checked = 0;            // candidates the VpD filter was applied to (0 without VpD)
  int vpd_dropped = 0;            // of those, the ones it dropped (VpD below vpd.min_vpd)
  std::string note;               // why the list is what it is, for logs
};

// A viewpoint planner: a composition of the shared samplers, filters and gains (no planner
// includes another). Plan must be deterministic given the input and the Rng state.
class ViewpointPlanner {
 public:
  virtual ~ViewpointPlanner() = default;
  virtual PlanningOutput Plan(const PlanningInput& input, Rng& rng) const = 0;
  virtual std::string name() const = 0;
};

}  // namespace nbv::planning
