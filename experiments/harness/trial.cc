#include "experiments/harness/trial.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <utility>

#include "core/common/rng.h"
#include "core/common/timer.h"
#include "core/config/json_writer.h"
#include "core/mapping/occupied_voxels.h"
#include "core/metrics/statistics.h"
#include "core/perception/depth_to_cloud.h"
#include "core/perception/fruit_mask.h"
#include "core/planning/planners.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/evaluation.h"
#include "experiments/harness/format.h"
#include "experiments/harness/ply_io.h"
#include "experiments/harness/provenance.h"
#include "sim/renderer.h"
#include "sim/rgbd_sensor.h"
#include "sim/world.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

void Record(const Evaluation& evaluation, ViewRecord* row) {
  const EvaluationSummary& s = evaluation.summary;
  row->detected = s.detected;
  row->fruits = s.fruits;
  row->mean_accuracy_fitted = s.mean_accuracy_fitted;
  row->mean_accuracy_mesh = s.mean_accuracy_mesh;
  row->mean_center_error_mm = s.mean_center_error_m * 1e3;
  row->chamfer_reconstruction_to_truth_mm = s.mean_chamfer_reconstruction_to_truth_mm;
  row->chamfer_truth_to_reconstruction_mm = s.mean_chamfer_truth_to_reconstruction_mm;
  row->chamfer_mean_mm = s.mean_chamfer_mm;
}

// Targets of exploration and ROI sampling: the workspace's footprint, from the floor up (the
// workspace bounds camera origins; the plants stand below its lower face in scenarios 2 and 3).
Eigen::AlignedBox3d SamplingBox(const sim::WorkspaceConfig& workspace) {
  Eigen::Vector3d min = workspace.min_m;
  min.z() = std::min(min.z(), 0.0);
  return Eigen::AlignedBox3d(min, workspace.max_m);
}

planning::Viewpoint ExecutedView(const Pose& T_W_C) {
  planning::Viewpoint v;
  v.origin_W = T_W_C.translation();
  v.direction_W = T_W_C.linear().col(2);
  v.target_W = v.origin_W + v.direction_W;
  v.T_W_C = T_W_C;
  return v;
}

}  // namespace

std::string ViewsCsv(const std::vector<ViewRecord>& views) {
  std::string csv =
      "view,plan_length_s,trajectory_s,branch,sampled,kept,attempts,x_m,y_m,z_m,contacts,"
      "detected,fruits,mean_accuracy_fitted,mean_accuracy_mesh,mean_center_error_mm,"
      "chamfer_reconstruction_to_truth_mm,chamfer_truth_to_reconstruction_mm,chamfer_mean_mm,"
      "planning_ms,motion_planning_ms,render_ms,mapping_ms\n";
  for (const ViewRecord& r : views) {
    csv += std::to_string(r.view) + "," + Fixed(r.plan_length_s, 4) + "," +
           Fixed(r.trajectory_s, 4) + "," + r.branch + "," + std::to_string(r.sampled) + "," +
           std::to_string(r.kept) + "," + std::to_string(r.attempts) + "," +
           Fixed(r.camera_W.x(), 4) + "," + Fixed(r.camera_W.y(), 4) + "," +
           Fixed(r.camera_W.z(), 4) + "," + std::to_string(r.contacts) + "," +
           std::to_string(r.detected) + "," + std::to_string(r.fruits) + "," +
           Fixed(r.mean_accuracy_fitted, 4) + "," + Fixed(r.mean_accuracy_mesh, 4) + "," +
           Fixed(r.mean_center_error_mm, 2) + "," + Fixed(r.chamfer_reconstruction_to_truth_mm, 3) +
           "," + Fixed(r.chamfer_truth_to_reconstruction_mm, 3) + "," +
           Fixed(r.chamfer_mean_mm, 3) + "," + Fixed(r.planning_ms, 2) + "," +
           Fixed(r.motion_planning_ms, 2) + "," + Fixed(r.render_ms, 2) + "," +
           Fixed(r.mapping_ms, 2) + "\n";
  }
  return csv;
}

TrialResult RunTrial(const sim::Scenario& scenario, const TrialConfig& config,
                     const TrialOptions& options) {
  Stopwatch wall;
  const fs::path dir(options.out_dir);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) {
    throw std::runtime_error(options.out_dir + ": cannot create directory: " + error.message());
  }

  const auto world = sim::World::Create(scenario);
  auto renderer = sim::Renderer::Create(*world);
  sim::RgbdSensor sensor(*world, *renderer);
  const std::vector<FruitTruth> truth =
      MakeFruitTruth(*world, config.reconstruction.completion.fit);
  Reconstruction reconstruction(config.reconstruction);
  ArmMotion arm(*world, config.motion);
  // One n_min drives both when a shape enters planning and NBV-SC's IG_missing.
  planning::PlannerConfig planner_config = config.planner;
  planner_config.nbvsc.n_min = config.reconstruction.completion.missing.min_missing;
  const std::unique_ptr<planning::ViewpointPlanner> planner = planning::MakePlanner(planner_config);
  const motion::SelfFilter self_filter(world->robot(), config.self_filter);
  const sim::ScenarioConfig& sc = scenario.config;
  Rng sensor_rng(DeriveSeed(options.seed, "sensor"));
  Rng planner_rng(DeriveSeed(options.seed, "planner"));
  Rng reach_rng(DeriveSeed(options.seed, "reachability"));
  Rng motion_rng(DeriveSeed(options.seed, "motion"));

  TrialResult result;
  std::vector<planning::Viewpoint> past;
  Eigen::VectorXd q = world->HomeJoints();
  double plan_length_s = 0.0;
  int consecutive_failures = 0;
  Evaluation evaluation;
  ViewRecord pending;  // how the robot got to the next view
  bool sense = true;
  const Eigen::AlignedBox3d workspace(sc.workspace.min_m, sc.workspace.max_m);
  const Eigen::AlignedBox3d sampling_box = SamplingBox(sc.workspace);

  while (true) {
    const Pose T_W_C = world->CameraPose(q);
    if (sense) {
      ViewRecord row = pending;
      row.view = static_cast<int>(result.views.size());
      row.plan_length_s = plan_length_s;
      row.camera_W = T_W_C.translation();
      Stopwatch stopwatch;
      // The rendered robot stands where the arm is, so that the camera sees it (and the self-filter
      // removes it) there, not at the renderer's initial home pose.
      renderer->SetJoints(q);
      const sim::RgbdFrame frame = sensor.Capture(T_W_C, sensor_rng);
      row.render_ms = stopwatch.ElapsedMs();
      stopwatch.Restart();
      const MaskImage mask = perception::FruitMask(frame.rgb, sc.fruit_mask);
      const PointCloud cloud =
          self_filter
              .Apply(q, perception::DepthToCloud(frame.depth, frame.intrinsics, T_W_C,
                                                 sc.camera.min_range_m, sc.camera.max_range_m,
                                                 nullptr, &mask))
              .cloud_W;
      reconstruction.AddView(cloud, T_W_C, plan_length_s);
      row.mapping_ms = stopwatch.ElapsedMs();
      evaluation = Evaluate(truth, reconstruction.Detections());
      Record(evaluation, &row);
      past.push_back(ExecutedView(T_W_C));
      result.views.push_back(row);
      WriteTextFile((dir / "views.csv").string(), ViewsCsv(result.views));
      if (options.progress) options.progress(row, config);
      // The perceived obstacles for the motion planner (not viewpoint planning time).
      // Cells the arm touches where it stands are dropped: they cannot keep it from leaving.
      result.cleared_cells +=
          arm.SetOccupied(mapping::OccupiedVoxels(reconstruction.occupancy()), q);
    }

    // Plan: from "map updated" to "ranked candidate list ready".
    planning::PlanningInput input;
    input.map = &reconstruction.occupancy();
    input.shapes = &reconstruction.tracker().shapes();
    input.T_W_camera = T_W_C;
    input.past = past;
    input.workspace_W = workspace;
    input.sampling_box_W = sampling_box;
    input.reachable = [&](const Pose& T_W_candidate) {
      return arm.Reach(T_W_candidate, q, reach_rng).reachable();
    };
    Stopwatch planning_watch;
    const planning::PlanningOutput plan = planner->Plan(input, planner_rng);
    const double planning_ms = planning_watch.ElapsedMs();
    result.planning_ms.push_back(planning_ms);
    if (plan.branch == planning::Branch::kTargeted)
      result.targeted_planning_ms.push_back(planning_ms);

    // Move: best-first until one candidate executes.
    Stopwatch motion_watch;
    int attempts = 0;
    bool moved = false;
    bool over_budget = false;
    for (const planning::Viewpoint& candidate : plan.ranked) {
      if (config.max_motion_attempts > 0 && attempts >= config.max_motion_attempts) break;
      ++attempts;
      const MovePlan move = arm.PlanTo(candidate.T_W_C, q, motion_rng);
      if (!move.planned()) {
        ++result.motion_failures[move.outcome == MoveOutcome::kUnreachable
                                     ? "unreachable"
                                     : motion::PlanOutcomeName(move.plan.outcome)];
        result.last_motion_failure = move.reason;
        continue;
      }
      const double duration_s = move.trajectory.duration_s();
      if (plan_length_s + duration_s > config.budget_s) {
        over_budget = true;
        break;
      }
      const double motion_ms = motion_watch.ElapsedMs();
      const sim::ExecutionResult executed = arm.Execute(move.trajectory);
      plan_length_s += duration_s;
      q = executed.final_joints;
      result.contacts += executed.contact_events;
      pending = ViewRecord();
      pending.trajectory_s = duration_s;
      pending.planning_ms = planning_ms;
      pending.motion_planning_ms = motion_ms;
      pending.branch = planning::BranchName(plan.branch);
      pending.sampled = plan.sampled;
      pending.kept = plan.kept;
      pending.attempts = attempts;
      pending.contacts = executed.contact_events;
      moved = true;
      break;
    }
    if (over_budget) {
      result.end_reason =
          "budget: the next trajectory would exceed " + Fixed(config.budget_s, 1) + " s";
      break;
    }
    if (moved) {
      consecutive_failures = 0;
      sense = true;
      continue;
    }
    ++result.failed_iterations;
    sense = false;
    if (++consecutive_failures >= config.max_consecutive_failures) {
      result.end_reason =
          "no executable viewpoint in " + std::to_string(config.max_consecutive_failures) +
          " iterations in a row (last: " +
          (plan.ranked.empty() ? "no candidate: " + plan.note
                               : std::to_string(attempts) + " candidates failed, the last with " +
                                     result.last_motion_failure) +
          ")";
      break;
    }
  }
  result.plan_length_s = plan_length_s;

  WriteTextFile((dir / "fruits.csv").string(), FruitsCsv(evaluation, truth, *world));
  if (config.write_ply) {
    WritePly((dir / "tsdf_surface.ply").string(), reconstruction.surface());
    PointCloud shapes;
    for (const Detection& d : reconstruction.Detections()) {
      for (const auto& p : d.shape.SampleSurface(500)) {
        shapes.points.push_back(p);
        shapes.colors.push_back({230, 120, 30});
      }
    }
    WritePly((dir / "superellipsoids.ply").string(), shapes);
  }
  result.wall_time_s = wall.ElapsedMs() * 1e-3;

  const EvaluationSummary& s = evaluation.summary;
  config::JsonObject metrics;
  metrics.Add("detected", s.detected);
  metrics.Add("fruits", s.fruits);
  metrics.Add("mean_accuracy_fitted", s.mean_accuracy_fitted);
  metrics.Add("mean_accuracy_mesh", s.mean_accuracy_mesh);
  metrics.Add("mean_center_error_mm", s.mean_center_error_m * 1e3);
  metrics.Add("chamfer_reconstruction_to_truth_mm", s.mean_chamfer_reconstruction_to_truth_mm);
  metrics.Add("chamfer_truth_to_reconstruction_mm", s.mean_chamfer_truth_to_reconstruction_mm);
  metrics.Add("chamfer_mean_mm", s.mean_chamfer_mm);
  config::JsonObject timing;
  timing.Add("planning_mean_ms", metrics::ComputeMeanSe(result.planning_ms).mean);
  timing.Add("planning_median_ms", metrics::Median(result.planning_ms));
  timing.Add("targeted_planning_median_ms", metrics::Median(result.targeted_planning_ms));
  timing.Add("targeted_iterations", static_cast<int>(result.targeted_planning_ms.size()));
  timing.Add("planning_iterations", static_cast<int>(result.planning_ms.size()));
  config::JsonObject summary;
  summary.Add("scenario", sc.name);
  summary.Add("scenario_path", options.scenario_path);
  summary.Add("planner", planner->name());
  summary.Add("seed", options.seed);
  summary.Add("end_reason", result.end_reason);
  summary.Add("views", static_cast<int>(result.views.size()));
  summary.Add("plan_length_s", result.plan_length_s);
  summary.Add("failed_iterations", result.failed_iterations);
  summary.Add("contacts", result.contacts);
  summary.Add("cleared_cells", result.cleared_cells);
  config::JsonObject failures;
  for (const auto& [cause, count] : result.motion_failures) failures.Add(cause, count);
  summary.Add("motion_failures", failures);
  summary.Add("metrics", metrics);
  summary.Add("timing", timing);
  summary.Add("wall_time_s", result.wall_time_s);
  summary.Add("peak_rss_mb", PeakRssMb());
  summary.Add("renderer", renderer->Description());
  summary.Add("provenance", ToJsonObject(GatherProvenance()));
  summary.Add("config", config::ToJsonObject(config));
  summary.Add("scenario_config", config::ToJsonObject(sc));
  WriteTextFile((dir / "summary.json").string(), summary.Text() + "\n");
  return result;
}

}  // namespace nbv::harness
