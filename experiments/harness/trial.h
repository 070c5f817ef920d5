#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/config/archive.h"
#include "core/motion/self_filter.h"
#include "core/planning/planner_config.h"
#include "experiments/harness/arm_motion.h"
#include "experiments/harness/reconstruction.h"
#include "sim/scenario.h"

namespace nbv::harness {

// Everything one trial runs with (SPEC section 7), one field list: what summary.json records as
// the resolved config besides the scenario.
struct TrialConfig {
  double budget_s = 120.0;            // plan length: the sum of executed trajectory durations
  int max_consecutive_failures = 10;  // iterations in a row in which no viewpoint executes
  // Candidates tried best-first with the motion planner per iteration; 0 = all (SPEC: until one
  // executes).
  int max_motion_attempts = 0;
  bool write_ply = true;  // tsdf_surface.ply and superellipsoids.ply at the end
  planning::PlannerConfig planner;
  ReconstructionConfig reconstruction;
  MotionConfig motion;
  motion::SelfFilterConfig self_filter;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("budget_s", &budget_s, config::Range::Positive());
    a->Visit("max_consecutive_failures", &max_consecutive_failures,
             config::Range::Closed(1, 100000));
    a->Visit("max_motion_attempts", &max_motion_attempts, config::Range::Closed(0, 100000));
    a->Visit("write_ply", &write_ply);
    a->Visit("planner", &planner);
    a->Visit("reconstruction", &reconstruction);
    a->Visit("motion", &motion);
    a->Visit("self_filter", &self_filter);
  }
};

// One executed view: a row of views.csv.
struct ViewRecord {
  int view = 0;
  double plan_length_s = 0.0;       // after the move to this view
  double trajectory_s = 0.0;        // the move to this view (0 for the home view)
  double planning_ms = 0.0;         // viewpoint planning of the iteration that chose it (wall)
  double motion_planning_ms = 0.0;  // IK + paths of the candidates tried (wall)
  std::string branch = "home";      // targeted / exploration / roi / home
  int sampled = 0;
  int kept = 0;
  int attempts = 0;  // candidates tried with the motion planner
  Eigen::Vector3d camera_W = Eigen::Vector3d::Zero();
  int contacts = 0;  // robot-plant contact events of the move
  int detected = 0;
  int fruits = 0;
  double mean_accuracy_fitted = 0.0;
  double mean_accuracy_mesh = 0.0;
  double mean_center_error_mm = 0.0;
  double chamfer_reconstruction_to_truth_mm = 0.0;
  double chamfer_truth_to_reconstruction_mm = 0.0;
  double chamfer_mean_mm = 0.0;
  double render_ms = 0.0;   // wall
  double mapping_ms = 0.0;  // wall: TSDF, occupancy, surface, shape completion
};

struct TrialResult {
  std::vector<ViewRecord> views;
  std::string end_reason;  // "budget", "no executable viewpoint", ...
  double plan_length_s = 0.0;
  double wall_time_s = 0.0;
  int failed_iterations = 0;  // iterations in which no candidate executed
  int contacts = 0;
  // Candidates the motion stage could not execute, by cause ("unreachable", "start_invalid",
  // "goal_invalid", "no_path", "invalid_input"), and the last such reason in words.
  std::map<std::string, int> motion_failures;
  std::string last_motion_failure;
  // Occupied cells the arm touched where it stood, dropped from the motion planner's obstacles.
  int cleared_cells = 0;
  std::vector<double> planning_ms;           // every planning iteration
  std::vector<double> targeted_planning_ms;  // NBV-SC iterations that used the targeted branch
};

struct TrialOptions {
  std::uint64_t seed = 0;
  std::string out_dir;  // views.csv, fruits.csv, summary.json (+ PLYs) are written here
  // Called after every executed view (for a progress line); may be empty.
  std::function<void(const ViewRecord&, const TrialConfig&)> progress;
  // Recorded in summary.json.
  std::string scenario_path;
};

// Runs one trial: sense at the current pose -> map -> shape completion -> evaluate -> plan ->
// move, the first view at home, until the next trajectory would exceed the budget or no
// viewpoint executes max_consecutive_failures times in a row. views.csv is rewritten atomically
// after every view; fruits.csv and summary.json at the end.
TrialResult RunTrial(const sim::Scenario& scenario, const TrialConfig& config,
                     const TrialOptions& options);

// views.csv of the given rows.
std::string ViewsCsv(const std::vector<ViewRecord>& views);

}  // namespace nbv::harness
