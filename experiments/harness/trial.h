#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "experiments/harness/records.h"
#include "experiments/harness/trial_config.h"
#include "sim/scenario.h"

namespace nbv::harness {

struct TrialResult {
  // False when the trial failed inside (an exception): `failure` says why, and summary.json has
  // status "failed".
  bool ok = true;
  std::string failure;
  std::vector<ViewRecord> views;
  std::string end_reason;  // "budget", "no executable viewpoint", ...
  double plan_length_s = 0.0;
  double wall_time_s = 0.0;
  int failed_iterations = 0;  // iterations in which no candidate executed
  int contacts = 0;
  // Candidates the motion stage could not execute, by cause, and the last such reason in words.
  MotionFailures motion_failures;
  std::string last_motion_failure;
  // Occupied cells the arm touched where it stood, dropped from the motion planner's obstacles.
  int cleared_cells = 0;
  // Path searches the planner's wall-clock safety net ended (PlanResult::clock_limited).
  int clock_limited_searches = 0;
  // Path queries whose straight segment was blocked, so that RRTConnect searched
  // (PlanResult::searched): the ones the check budget ends.
  int path_searches = 0;
  std::vector<double> planning_ms;           // every planning iteration
  std::vector<double> targeted_planning_ms;  // NBV-SC iterations that used the targeted branch
};

// A test-only fault: the trial aborts (SIGABRT) or throws after sensing view `view`.
struct TrialFault {
  enum class Kind { kNone, kAbort, kThrow };
  Kind kind = Kind::kNone;
  int view = 0;
};

// The fault named by the environment variable NBVSC_FAULT for the trial `trial_id`:
// "abort:ID:K" or "throw:ID:K", ID a trial id or '*' for every trial, K the view index.
// Anything else (or no variable) is no fault. For the runner's crash tests only.
TrialFault FaultFromEnvironment(const std::string& trial_id);

struct TrialOptions {
  std::uint64_t seed = 0;
  std::string out_dir;  // views.csv, fruits.csv, summary.json (+ PLYs) are written here
  // Called after every executed view (for a progress line); may be empty.
  std::function<void(const ViewRecord&, const TrialConfig&)> progress;
  // Recorded in summary.json.
  std::string scenario_path;
  std::string trial_id;
  std::string config_hash;
  // Where the trials of an experiment keep what they share (cache_dir.h): the ground truth's fits
  // (MakeFruitTruth) and the compiled MuJoCo model (World::Create); empty for none. `nbvsc
  // run-trial` uses DIR/cache of its experiment folder.
  std::string cache_dir;
  TrialFault fault;
};

// Runs one trial: sense at the current pose -> map -> shape completion -> evaluate -> plan ->
// move, the first view at home, until the next trajectory would exceed the budget or no
// viewpoint executes max_consecutive_failures times in a row. views.csv is rewritten atomically
// after every view; at the end fruits.csv, shapes.csv, the PLYs (write_ply) and, last,
// summary.json, so that a summary.json with status "ok" marks a complete trial. An exception
// inside the trial is caught: summary.json is written with status "failed" and the reason
// (the views so far stay in views.csv), and the result says so. Only a failure to create the
// output folder throws.
TrialResult RunTrial(const sim::Scenario& scenario, const TrialConfig& config,
                     const TrialOptions& options);

}  // namespace nbv::harness
