#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config/archive.h"
#include "experiments/harness/evaluation_metrics.h"
#include "experiments/harness/provenance.h"
#include "experiments/harness/trial_config.h"
#include "sim/scenario.h"

// The records a trial and the runner write, each declared once: its Serialize field list writes
// the CSV header and rows (core/config/csv_archive.h) or the JSON (json_archive.h), and reads them
// back (the runner's resume, the report, tests). docs/outputs.md describes every column.
//
// A metric with no data (no fruit detected, no Chamfer pair) is an absent optional: an empty CSV
// cell, null in JSON. It is never 0, which would read as a perfect score.

namespace nbv::harness {

// One executed view: a row of views.csv.
struct ViewRecord {
  int view = 0;
  double plan_length_s = 0.0;   // after the move to this view
  double trajectory_s = 0.0;    // the move to this view (0 for the home view)
  std::string branch = "home";  // targeted / exploration / roi / home
  int sampled = 0;              // candidates the planner drew in the iteration that chose it
  int kept = 0;                 // of those, the ones that passed every filter
  // Of the candidates of that iteration that reached the VpD filter (RVP+VPD and NBV-SC; absent
  // for RVP and the home view), and of those, the ones it dropped.
  std::optional<double> vpd_checked;
  std::optional<double> vpd_dropped;
  int attempts = 0;  // candidates tried with the motion planner
  double x_m = 0.0;  // camera position in the world
  double y_m = 0.0;
  double z_m = 0.0;
  // Targeted (NBV-SC) views: the id of the shape whose missing surface the view was aimed at and
  // its number of missing points then; absent for the other branches.
  std::optional<double> target_shape_id;
  std::optional<double> target_missing_points;
  int contacts = 0;  // robot-plant contact events of the move
  // The move's joint-space path length: the sum over its waypoints of |dq| of every revolute
  // joint (rad) and, apart, of every prismatic joint (m); the waypoints are joined by straight
  // moves in joint space, so this is the length of the executed path (0 for the home view).
  std::optional<double> joint_travel_rad;
  std::optional<double> prismatic_travel_m;
  int clusters = 0;       // clusters (tracked shapes) after this view
  int active_shapes = 0;  // of those, in the active set
  // Since the previous view: planning iterations that executed nothing, and the candidates whose
  // IK or path failed (in those and in the iteration that chose this view), with the validity
  // checks their path searches spent.
  int failed_iterations = 0;
  int failed_attempts = 0;
  int failed_checks = 0;
  // Since the previous view: path searches that the planner's wall-clock safety net ended
  // (motion.planner.time_limit_s) instead of its check budget. Not 0: this row and every later
  // one may differ between runs of the trial (docs/determinism.md).
  int clock_limited_searches = 0;
  EvaluationMetrics metrics;  // after this view (flattened into the row)
  // Wall time (milliseconds): the only columns that vary between runs of the same trial. They
  // partition the trial's wall time up to this view (docs/outputs.md), except failed_motion_ms,
  // which is the failed attempts' share of motion_planning_ms and retry_ms.
  double setup_ms = 0.0;            // the home view only: world, renderer, maps, planner
  double retry_ms = 0.0;            // the iterations that executed nothing (planning + motion)
  double planning_ms = 0.0;         // viewpoint planning of the iteration that chose this view
  double motion_planning_ms = 0.0;  // IK + paths of the candidates that iteration tried
  double failed_motion_ms = 0.0;    // of retry_ms and motion_planning_ms: the failed attempts
  double execution_ms = 0.0;        // playing the trajectory against the true plants
  double render_ms = 0.0;
  double mapping_ms = 0.0;     // fruit mask, cloud, self-filter, TSDF, occupancy, completion
  double evaluation_ms = 0.0;  // matching the fits to the ground truth, the metrics
  double obstacles_ms = 0.0;   // the occupied-cell snapshot for the motion planner
  double output_ms = 0.0;      // writing views.csv after the previous view, the progress line
  // Parts of mapping_ms (not counted again in the partition): the stages of Reconstruction's
  // AddView (ViewTiming); the rest of mapping_ms is the fruit mask, the cloud and the self-filter.
  double mapping_outlier_filter_ms = 0.0;  // the fruit points' statistical outlier filter
  double mapping_tsdf_ms = 0.0;            // TSDF integration of the kept fruit points
  double mapping_occupancy_ms = 0.0;       // occupancy insertion
  double mapping_surface_ms = 0.0;         // TSDF surface extraction
  double mapping_completion_ms = 0.0;      // shape completion of the active set (the 1 s loop)
  double mapping_refit_ms = 0.0;           // the inactive set's refits that were due (the 4 s loop)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("view", &view);
    a->Visit("plan_length_s", &plan_length_s);
    a->Visit("trajectory_s", &trajectory_s);
    a->Visit("branch", &branch);
    a->Visit("sampled", &sampled);
    a->Visit("kept", &kept);
    a->Visit("vpd_checked", &vpd_checked);
    a->Visit("vpd_dropped", &vpd_dropped);
    a->Visit("attempts", &attempts);
    a->Visit("x_m", &x_m);
    a->Visit("y_m", &y_m);
    a->Visit("z_m", &z_m);
    a->Visit("target_shape_id", &target_shape_id);
    a->Visit("target_missing_points", &target_missing_points);
    a->Visit("contacts", &contacts);
    a->Visit("joint_travel_rad", &joint_travel_rad);
    a->Visit("prismatic_travel_m", &prismatic_travel_m);
    a->Visit("clusters", &clusters);
    a->Visit("active_shapes", &active_shapes);
    a->Visit("failed_iterations", &failed_iterations);
    a->Visit("failed_attempts", &failed_attempts);
    a->Visit("failed_checks", &failed_checks);
    a->Visit("clock_limited_searches", &clock_limited_searches);
    metrics.Serialize(a);
    a->Visit("setup_ms", &setup_ms);
    a->Visit("retry_ms", &retry_ms);
    a->Visit("planning_ms", &planning_ms);
    a->Visit("motion_planning_ms", &motion_planning_ms);
    a->Visit("failed_motion_ms", &failed_motion_ms);
    a->Visit("execution_ms", &execution_ms);
    a->Visit("render_ms", &render_ms);
    a->Visit("mapping_ms", &mapping_ms);
    a->Visit("evaluation_ms", &evaluation_ms);
    a->Visit("obstacles_ms", &obstacles_ms);
    a->Visit("output_ms", &output_ms);
    a->Visit("mapping_outlier_filter_ms", &mapping_outlier_filter_ms);
    a->Visit("mapping_tsdf_ms", &mapping_tsdf_ms);
    a->Visit("mapping_occupancy_ms", &mapping_occupancy_ms);
    a->Visit("mapping_surface_ms", &mapping_surface_ms);
    a->Visit("mapping_completion_ms", &mapping_completion_ms);
    a->Visit("mapping_refit_ms", &mapping_refit_ms);
  }
};

// One view of `nbvsc reconstruct` (a free-flying camera): a row of its views.csv, with the
// pipeline's stage timings.
struct ReconstructViewRecord {
  int view = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  int fruit_points = 0;       // of the view's cloud, after the self-filter
  int surface_points = 0;     // of the TSDF surface cloud after the view
  int shapes = 0;             // tracked shapes (clusters)
  EvaluationMetrics metrics;  // after this view (flattened into the row)
  double render_ms = 0.0;
  double outlier_filter_ms = 0.0;
  double tsdf_ms = 0.0;
  double surface_ms = 0.0;
  double occupancy_ms = 0.0;
  double completion_ms = 0.0;
  double inactive_refit_ms = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("view", &view);
    a->Visit("x_m", &x_m);
    a->Visit("y_m", &y_m);
    a->Visit("z_m", &z_m);
    a->Visit("fruit_points", &fruit_points);
    a->Visit("surface_points", &surface_points);
    a->Visit("shapes", &shapes);
    metrics.Serialize(a);
    a->Visit("render_ms", &render_ms);
    a->Visit("outlier_filter_ms", &outlier_filter_ms);
    a->Visit("tsdf_ms", &tsdf_ms);
    a->Visit("surface_ms", &surface_ms);
    a->Visit("occupancy_ms", &occupancy_ms);
    a->Visit("completion_ms", &completion_ms);
    a->Visit("inactive_refit_ms", &inactive_refit_ms);
  }
};

// The final state of one ground-truth fruit: a row of fruits.csv.
struct FruitRecord {
  int fruit_id = 0;
  std::string plant;
  bool matched = false;
  std::optional<double> shape_id;  // the matched shape (shapes.csv); absent when not matched
  std::optional<double> center_error_mm;
  std::optional<double> v_detected_ml;
  double v_gt_fitted_ml = 0.0;  // the superellipsoid fitted to the true surface
  double v_gt_mesh_ml = 0.0;    // the exact mesh volume
  std::optional<double> accuracy_fitted;
  std::optional<double> accuracy_mesh;
  std::optional<double> chamfer_reconstruction_to_truth_mm;
  std::optional<double> chamfer_truth_to_reconstruction_mm;
  std::optional<double> chamfer_mean_mm;
  // Surface F-score, precision and recall (%) at 1, 2, ..., 10 mm (FScoreThresholdsMm): of the
  // fruit's TSDF surface points against its true surface; absent when not matched.
  std::array<std::optional<double>, 10> f_score_pct;
  std::array<std::optional<double>, 10> precision_pct;
  std::array<std::optional<double>, 10> recall_pct;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("fruit_id", &fruit_id);
    a->Visit("plant", &plant);
    a->Visit("matched", &matched);
    a->Visit("shape_id", &shape_id);
    a->Visit("center_error_mm", &center_error_mm);
    a->Visit("v_detected_ml", &v_detected_ml);
    a->Visit("v_gt_fitted_ml", &v_gt_fitted_ml);
    a->Visit("v_gt_mesh_ml", &v_gt_mesh_ml);
    a->Visit("accuracy_fitted", &accuracy_fitted);
    a->Visit("accuracy_mesh", &accuracy_mesh);
    a->Visit("chamfer_reconstruction_to_truth_mm", &chamfer_reconstruction_to_truth_mm);
    a->Visit("chamfer_truth_to_reconstruction_mm", &chamfer_truth_to_reconstruction_mm);
    a->Visit("chamfer_mean_mm", &chamfer_mean_mm);
    for (size_t k = 0; k < f_score_pct.size(); ++k) {
      a->Visit("f_score_" + std::to_string(k + 1) + "mm", &f_score_pct[k]);
    }
    for (size_t k = 0; k < precision_pct.size(); ++k) {
      a->Visit("precision_" + std::to_string(k + 1) + "mm", &precision_pct[k]);
    }
    for (size_t k = 0; k < recall_pct.size(); ++k) {
      a->Visit("recall_" + std::to_string(k + 1) + "mm", &recall_pct[k]);
    }
  }
};

// One fitted superellipsoid at the end of a trial: a row of shapes.csv. The shape's frame S sits
// at the centre, rotated by the unit quaternion (qw, qx, qy, qz) from the world; its surface is
// F = (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1 in S.
struct ShapeRecord {
  int shape_id = 0;  // the tracker's id (the `cluster` property of tsdf_surface.ply)
  bool active = false;
  std::string fit_outcome;  // converged / no_convergence (a usable fit either way)
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  double center_z_m = 0.0;
  double a_m = 0.0;  // semi-axes along S's x, y, z
  double b_m = 0.0;
  double c_m = 0.0;
  double e1 = 0.0;  // exponents: e1 along z, e2 in the xy plane
  double e2 = 0.0;
  double qw = 1.0;
  double qx = 0.0;
  double qy = 0.0;
  double qz = 0.0;
  double volume_ml = 0.0;
  int points = 0;          // cluster points at the end
  int missing_points = 0;  // active shapes: Fibonacci samples with no observed point near them
  std::optional<double> matched_fruit_id;  // the ground-truth fruit it was matched to

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("shape_id", &shape_id);
    a->Visit("active", &active);
    a->Visit("fit_outcome", &fit_outcome);
    a->Visit("center_x_m", &center_x_m);
    a->Visit("center_y_m", &center_y_m);
    a->Visit("center_z_m", &center_z_m);
    a->Visit("a_m", &a_m);
    a->Visit("b_m", &b_m);
    a->Visit("c_m", &c_m);
    a->Visit("e1", &e1);
    a->Visit("e2", &e2);
    a->Visit("qw", &qw);
    a->Visit("qx", &qx);
    a->Visit("qy", &qy);
    a->Visit("qz", &qz);
    a->Visit("volume_ml", &volume_ml);
    a->Visit("points", &points);
    a->Visit("missing_points", &missing_points);
    a->Visit("matched_fruit_id", &matched_fruit_id);
  }
};

// The ground truth of one fruit as `nbvsc scenario FILE --export DIR` writes it: a row of
// truth.csv, beside fruit_<id>_mesh.ply and fruit_<id>_surface.ply. All in the world frame.
// The fitted superellipsoid (the paper's V_gt) is in the convention of ShapeRecord.
struct TruthRecord {
  int fruit_id = 0;
  std::string plant;
  double center_x_m = 0.0;  // centre of the mesh's bounding box (the matching target)
  double center_y_m = 0.0;
  double center_z_m = 0.0;
  double size_x_m = 0.0;  // bounding-box size
  double size_y_m = 0.0;
  double size_z_m = 0.0;
  double mesh_volume_ml = 0.0;
  int surface_samples = 0;  // points in fruit_<id>_surface.ply (the Chamfer reference)
  std::string fit_outcome;
  double fit_center_x_m = 0.0;
  double fit_center_y_m = 0.0;
  double fit_center_z_m = 0.0;
  double fit_a_m = 0.0;
  double fit_b_m = 0.0;
  double fit_c_m = 0.0;
  double fit_e1 = 0.0;
  double fit_e2 = 0.0;
  double fit_qw = 1.0;
  double fit_qx = 0.0;
  double fit_qy = 0.0;
  double fit_qz = 0.0;
  double fit_volume_ml = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("fruit_id", &fruit_id);
    a->Visit("plant", &plant);
    a->Visit("center_x_m", &center_x_m);
    a->Visit("center_y_m", &center_y_m);
    a->Visit("center_z_m", &center_z_m);
    a->Visit("size_x_m", &size_x_m);
    a->Visit("size_y_m", &size_y_m);
    a->Visit("size_z_m", &size_z_m);
    a->Visit("mesh_volume_ml", &mesh_volume_ml);
    a->Visit("surface_samples", &surface_samples);
    a->Visit("fit_outcome", &fit_outcome);
    a->Visit("fit_center_x_m", &fit_center_x_m);
    a->Visit("fit_center_y_m", &fit_center_y_m);
    a->Visit("fit_center_z_m", &fit_center_z_m);
    a->Visit("fit_a_m", &fit_a_m);
    a->Visit("fit_b_m", &fit_b_m);
    a->Visit("fit_c_m", &fit_c_m);
    a->Visit("fit_e1", &fit_e1);
    a->Visit("fit_e2", &fit_e2);
    a->Visit("fit_qw", &fit_qw);
    a->Visit("fit_qx", &fit_qx);
    a->Visit("fit_qy", &fit_qy);
    a->Visit("fit_qz", &fit_qz);
    a->Visit("fit_volume_ml", &fit_volume_ml);
  }
};

// Viewpoint planning time per iteration (wall), summary.json "timing".
struct TrialTiming {
  std::optional<double> planning_mean_ms;
  std::optional<double> planning_median_ms;
  std::optional<double> targeted_planning_mean_ms;  // NBV-SC iterations of the targeted branch
  std::optional<double> targeted_planning_median_ms;
  int planning_iterations = 0;
  int targeted_iterations = 0;
  // After the last view's row: the iterations that did not lead to a view (the one whose next
  // trajectory exceeded the budget, or the failed ones that ended the trial) and the final files.
  double after_last_view_ms = 0.0;
  int after_last_view_failed_attempts = 0;
  int after_last_view_failed_checks = 0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("planning_mean_ms", &planning_mean_ms);
    a->Visit("planning_median_ms", &planning_median_ms);
    a->Visit("targeted_planning_mean_ms", &targeted_planning_mean_ms);
    a->Visit("targeted_planning_median_ms", &targeted_planning_median_ms);
    a->Visit("planning_iterations", &planning_iterations);
    a->Visit("targeted_iterations", &targeted_iterations);
    a->Visit("after_last_view_ms", &after_last_view_ms);
    a->Visit("after_last_view_failed_attempts", &after_last_view_failed_attempts);
    a->Visit("after_last_view_failed_checks", &after_last_view_failed_checks);
  }
};

// Candidates the motion stage could not execute, by cause.
struct MotionFailures {
  int unreachable = 0;  // no IK solution within limits and valid
  int start_invalid = 0;
  int goal_invalid = 0;
  int no_path = 0;
  int invalid_input = 0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("unreachable", &unreachable);
    a->Visit("start_invalid", &start_invalid);
    a->Visit("goal_invalid", &goal_invalid);
    a->Visit("no_path", &no_path);
    a->Visit("invalid_input", &invalid_input);
  }
};

// summary.json: written last, so that its presence with status "ok" marks a complete trial.
struct TrialSummary {
  std::string status = "ok";  // ok / failed
  std::string failure;        // failed: what went wrong
  std::string trial_id;       // the runner's id ("" for a trial run by hand)
  std::string config_hash;    // of the resolved trial (ResolvedTrial::hash)
  std::string scenario;
  std::string scenario_path;
  std::string planner;
  std::uint64_t seed = 0;
  std::string end_reason;  // "budget: ...", "no executable viewpoint ...", or the failure
  int views = 0;
  double plan_length_s = 0.0;
  int failed_iterations = 0;  // iterations in which no candidate executed
  int contacts = 0;
  int cleared_cells = 0;  // occupied cells the arm touched where it stood, not obstacles
  // Path searches of the whole trial that the wall-clock safety net ended, not the check budget:
  // 0 means the results are a function of the build, the config and the seed alone.
  int clock_limited_searches = 0;
  MotionFailures motion_failures;
  FitCounts fits;             // every superellipsoid fit of the trial
  EvaluationMetrics metrics;  // at the end
  TrialTiming timing;
  double wall_time_s = 0.0;
  double peak_rss_mb = 0.0;
  std::string renderer;
  Provenance provenance;
  TrialConfig config;
  sim::ScenarioConfig scenario_config;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("status", &status, {"ok", "failed"});
    a->Visit("failure", &failure);
    a->Visit("trial_id", &trial_id);
    a->Visit("config_hash", &config_hash);
    a->Visit("scenario", &scenario);
    a->Visit("scenario_path", &scenario_path);
    a->Visit("planner", &planner);
    a->Visit("seed", &seed);
    a->Visit("end_reason", &end_reason);
    a->Visit("views", &views);
    a->Visit("plan_length_s", &plan_length_s);
    a->Visit("failed_iterations", &failed_iterations);
    a->Visit("contacts", &contacts);
    a->Visit("cleared_cells", &cleared_cells);
    a->Visit("clock_limited_searches", &clock_limited_searches);
    a->Visit("motion_failures", &motion_failures);
    a->Visit("fits", &fits);
    a->Visit("metrics", &metrics);
    a->Visit("timing", &timing);
    a->Visit("wall_time_s", &wall_time_s);
    a->Visit("peak_rss_mb", &peak_rss_mb);
    a->Visit("renderer", &renderer);
    a->Visit("provenance", &provenance);
    a->Visit("config", &config);
    a->Visit("scenario_config", &scenario_config);
  }
};

}  // namespace nbv::harness
