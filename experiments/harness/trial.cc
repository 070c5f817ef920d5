#include "experiments/harness/trial.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "core/common/rng.h"
#include "core/common/timer.h"
#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "core/mapping/occupied_voxels.h"
#include "core/metrics/statistics.h"
#include "core/planning/planners.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cache_dir.h"
#include "experiments/harness/evaluation.h"
#include "experiments/harness/format.h"
#include "experiments/harness/ply_io.h"
#include "experiments/harness/provenance.h"
#include "experiments/harness/view_pipeline.h"
#include "sim/world.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

std::optional<double> MeanOf(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return metrics::ComputeMeanSe(values).mean;
}
std::optional<double> MedianOf(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return metrics::Median(values);
}

// Targets of exploration and ROI sampling: the workspace's footprint, from the floor up (the
// workspace bounds camera origins; the plants stand below its lower face in scenarios 2 and 3).
Eigen::AlignedBox3d SamplingBox(const sim::WorkspaceConfig& workspace) {
  Eigen::Vector3d min = workspace.min_m;
  min.z() = std::min(min.z(), 0.0);
  return Eigen::AlignedBox3d(min, workspace.max_m);
}

void CountFailure(const MovePlan& move, MotionFailures* failures) {
  if (move.outcome == MoveOutcome::kUnreachable) {
    ++failures->unreachable;
    return;
  }
  switch (move.plan.outcome) {
    case motion::PlanOutcome::kStartInvalid:
      ++failures->start_invalid;
      break;
    case motion::PlanOutcome::kGoalInvalid:
      ++failures->goal_invalid;
      break;
    case motion::PlanOutcome::kNoPath:
      ++failures->no_path;
      break;
    case motion::PlanOutcome::kInvalidInput:
    case motion::PlanOutcome::kSolved:
      ++failures->invalid_input;
      break;
  }
}

// The rows of shapes.csv: every shape with a usable fit.
std::vector<ShapeRecord> ShapeRecords(const std::vector<completion::TrackedShape>& shapes,
                                      const Evaluation& evaluation,
                                      const std::vector<Detection>& detections) {
  std::unordered_map<int, int> fruit_of_shape;  // lookup only, never iterated
  for (const FruitEvaluation& e : evaluation.fruits) {
    if (e.matched)
      fruit_of_shape[detections[static_cast<size_t>(e.detection)].shape_id] = e.fruit_id;
  }
  std::vector<ShapeRecord> rows;
  for (const completion::TrackedShape& shape : shapes) {
    if (!shape.has_fit) continue;
    const Superellipsoid& s = shape.shape;
    ShapeRecord r;
    r.shape_id = shape.id;
    r.active = shape.active;
    r.fit_outcome = completion::FitOutcomeName(shape.outcome);
    const Eigen::Vector3d t = s.T_W_S.translation();
    r.center_x_m = t.x();
    r.center_y_m = t.y();
    r.center_z_m = t.z();
    r.a_m = s.semi_axes_m.x();
    r.b_m = s.semi_axes_m.y();
    r.c_m = s.semi_axes_m.z();
    r.e1 = s.e1;
    r.e2 = s.e2;
    const Eigen::Quaterniond q(s.T_W_S.linear());
    r.qw = q.w();
    r.qx = q.x();
    r.qy = q.y();
    r.qz = q.z();
    r.volume_ml = s.Volume() * 1e6;
    r.points = static_cast<int>(shape.points_W.size());
    r.missing_points = shape.missing.num_missing;
    const auto it = fruit_of_shape.find(shape.id);
    if (it != fruit_of_shape.end()) r.matched_fruit_id = it->second;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TrialFault FaultFromEnvironment(const std::string& trial_id) {
  TrialFault fault;
  const char* value = std::getenv("NBVSC_FAULT");
  if (value == nullptr) return fault;
  const std::string text(value);
  const size_t first = text.find(':');
  const size_t last = text.rfind(':');
  if (first == std::string::npos || last == first) return fault;
  const std::string kind = text.substr(0, first);
  const std::string id = text.substr(first + 1, last - first - 1);
  if (id != "*" && id != trial_id) return fault;
  const int view = std::atoi(text.c_str() + last + 1);
  if (kind == "abort") fault.kind = TrialFault::Kind::kAbort;
  if (kind == "throw") fault.kind = TrialFault::Kind::kThrow;
  fault.view = view;
  return fault;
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

  TrialResult result;
  TrialSummary summary;
  summary.trial_id = options.trial_id;
  summary.config_hash = options.config_hash;
  summary.scenario = scenario.config.name;
  summary.scenario_path = options.scenario_path;
  summary.planner = planning::MakePlanner(config.planner)->name();
  summary.seed = options.seed;
  summary.config = config;
  summary.scenario_config = scenario.config;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<ViewPipeline> pipeline;
  try {
    CompiledModelCache model_cache(options.cache_dir);
    world = sim::World::Create(scenario, options.cache_dir.empty() ? nullptr : &model_cache);
    if (!model_cache.warning().empty()) {
      std::cerr << "warning: the compiled world model was not cached: " << model_cache.warning()
                << "\n";
    }
    pipeline = std::make_unique<ViewPipeline>(*world, config.reconstruction, config.self_filter,
                                              options.cache_dir);
    if (!pipeline->truth_cache().warning.empty()) {
      std::cerr << "warning: the ground truth's fits were not cached: "
                << pipeline->truth_cache().warning << "\n";
    }
    summary.renderer = pipeline->renderer().Description();
    const Reconstruction& reconstruction = pipeline->reconstruction();
    ArmMotion arm(*world, config.motion);
    // One n_min drives both when a shape enters planning and NBV-SC's IG_missing.
    planning::PlannerConfig planner_config = config.planner;
    planner_config.nbvsc.n_min = config.reconstruction.completion.missing.min_missing;
    const std::unique_ptr<planning::ViewpointPlanner> planner =
        planning::MakePlanner(planner_config);
    const sim::ScenarioConfig& sc = scenario.config;
    Rng sensor_rng(DeriveSeed(options.seed, "sensor"));
    Rng planner_rng(DeriveSeed(options.seed, "planner"));
    Rng reach_rng(DeriveSeed(options.seed, "reachability"));
    Rng motion_rng(DeriveSeed(options.seed, "motion"));

    std::vector<planning::Viewpoint> past;
    Eigen::VectorXd q = world->HomeJoints();
    double plan_length_s = 0.0;
    int consecutive_failures = 0;
    ViewRecord pending;              // how the robot got to the next view
    pending.joint_travel_rad = 0.0;  // the home view: no move
    pending.prismatic_travel_m = 0.0;
    pending.setup_ms = wall.ElapsedMs();
    bool sense = true;
    const Eigen::AlignedBox3d workspace(sc.workspace.min_m, sc.workspace.max_m);
    const Eigen::AlignedBox3d sampling_box = SamplingBox(sc.workspace);
    // What the iterations since the last view that executed nothing cost.
    Stopwatch since_view;

    while (true) {
      const Pose T_W_C = world->CameraPose(q);
      if (sense) {
        ViewRecord row = pending;
        row.view = static_cast<int>(result.views.size());
        row.plan_length_s = plan_length_s;
        row.x_m = T_W_C.translation().x();
        row.y_m = T_W_C.translation().y();
        row.z_m = T_W_C.translation().z();
        const SensedView sensed = pipeline->Sense(q, T_W_C, plan_length_s, sensor_rng);
        row.render_ms = sensed.render_ms;
        row.mapping_ms = sensed.mapping_ms;
        row.mapping_outlier_filter_ms = sensed.stages.outlier_filter_ms;
        row.mapping_tsdf_ms = sensed.stages.tsdf_ms;
        row.mapping_occupancy_ms = sensed.stages.occupancy_ms;
        row.mapping_surface_ms = sensed.stages.surface_ms;
        row.mapping_completion_ms = sensed.stages.completion_ms;
        row.mapping_refit_ms = sensed.stages.inactive_refit_ms;
        row.evaluation_ms = sensed.evaluation_ms;
        row.metrics = pipeline->evaluation().summary;
        row.clusters = static_cast<int>(reconstruction.tracker().shapes().size());
        row.active_shapes = 0;
        for (const auto& shape : reconstruction.tracker().shapes())
          row.active_shapes += shape.active;
        // The perceived obstacles for the motion planner (not viewpoint planning time).
        // Cells the arm touches where it stands are dropped: they cannot keep it from leaving.
        Stopwatch obstacles_watch;
        result.cleared_cells +=
            arm.SetOccupied(mapping::OccupiedVoxels(reconstruction.occupancy()), q);
        row.obstacles_ms = obstacles_watch.ElapsedMs();
        past.push_back(planning::ExecutedView(T_W_C));
        result.views.push_back(row);
        Stopwatch output_watch;
        WriteTextFile((dir / "views.csv").string(), config::ToCsv(result.views));
        if (options.progress) options.progress(row, config);
        pending = ViewRecord();
        pending.output_ms = output_watch.ElapsedMs();
        if (options.fault.kind != TrialFault::Kind::kNone && row.view == options.fault.view) {
          if (options.fault.kind == TrialFault::Kind::kAbort) std::abort();
          throw std::runtime_error("injected fault (NBVSC_FAULT) at view " +
                                   std::to_string(row.view));
        }
        since_view.Restart();
      }
      Stopwatch iteration_watch;

      // Plan: from "map updated" to "ranked candidate list ready".
      planning::PlanningInput input;
      input.map = &reconstruction.occupancy();
      input.shapes = &reconstruction.tracker().shapes();
      input.T_W_camera = T_W_C;
      input.past = past;
      input.workspace_W = workspace;
      input.sampling_box_W = sampling_box;
      // The IK solutions of the planner's reachability filter, kept for the move: solving again
      // would draw other mount positions on a gantry, and a candidate that passed the filter
      // could come back unreachable.
      std::vector<std::pair<Pose, motion::ReachabilityResult>> reached;
      input.reachable = [&](const Pose& T_W_candidate) {
        reached.emplace_back(T_W_candidate, arm.Reach(T_W_candidate, q, reach_rng));
        return reached.back().second.reachable();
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
        Stopwatch attempt_watch;
        const auto solved = std::find_if(reached.begin(), reached.end(), [&](const auto& entry) {
          return entry.first.matrix() == candidate.T_W_C.matrix();
        });
        const MovePlan move = solved != reached.end() ? arm.PlanTo(solved->second, q, motion_rng)
                                                      : arm.PlanTo(candidate.T_W_C, q, motion_rng);
        result.path_searches += move.plan.searched;
        if (move.plan.clock_limited) {
          ++result.clock_limited_searches;
          ++pending.clock_limited_searches;
        }
        if (!move.planned()) {
          CountFailure(move, &result.motion_failures);
          result.last_motion_failure = move.reason;
          ++pending.failed_attempts;
          pending.failed_checks += static_cast<int>(move.plan.validity_checks);
          pending.failed_motion_ms += attempt_watch.ElapsedMs();
          continue;
        }
        const double duration_s = move.trajectory.duration_s();
        if (plan_length_s + duration_s > config.budget_s) {
          over_budget = true;
          break;
        }
        const double motion_ms = motion_watch.ElapsedMs();
        Stopwatch execution_watch;
        const sim::ExecutionResult executed = arm.Execute(move.trajectory);
        pending.execution_ms = execution_watch.ElapsedMs();
        plan_length_s += duration_s;
        q = executed.final_joints;
        result.contacts += executed.contact_events;
        pending.trajectory_s = duration_s;
        pending.planning_ms = planning_ms;
        pending.motion_planning_ms = motion_ms;
        pending.branch = planning::BranchName(plan.branch);
        pending.sampled = plan.sampled;
        pending.kept = plan.kept;
        if (config.planner.type != planning::PlannerType::kRvp) {
          pending.vpd_checked = plan.vpd_checked;
          pending.vpd_dropped = plan.vpd_dropped;
        }
        pending.attempts = attempts;
        pending.contacts = executed.contact_events;
        const std::vector<Eigen::VectorXd>& waypoints = move.trajectory.waypoints();
        double revolute_rad = 0.0, prismatic_m = 0.0;
        for (size_t w = 1; w < waypoints.size(); ++w) {
          for (int dof = 0; dof < world->robot().num_dofs(); ++dof) {
            const double step = std::abs(waypoints[w][dof] - waypoints[w - 1][dof]);
            (world->robot().dof_type(dof) == motion::JointType::kPrismatic ? prismatic_m
                                                                           : revolute_rad) += step;
          }
        }
        pending.joint_travel_rad = revolute_rad;
        pending.prismatic_travel_m = prismatic_m;
        if (candidate.shape_index >= 0) {
          const completion::TrackedShape& target =
              (*input.shapes)[static_cast<size_t>(candidate.shape_index)];
          pending.target_shape_id = target.id;
          pending.target_missing_points = target.missing.num_missing;
        }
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
      ++pending.failed_iterations;
      pending.retry_ms += iteration_watch.ElapsedMs();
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
    summary.timing.after_last_view_failed_attempts = pending.failed_attempts;
    summary.timing.after_last_view_failed_checks = pending.failed_checks;
    result.plan_length_s = plan_length_s;

    const Evaluation& evaluation = pipeline->evaluation();
    const std::vector<Detection> detections = reconstruction.Detections();
    std::vector<int> shape_ids;
    for (const Detection& d : detections) shape_ids.push_back(d.shape_id);
    WriteTextFile((dir / "fruits.csv").string(),
                  config::ToCsv(FruitRecords(evaluation, pipeline->truth(), *world, shape_ids)));
    WriteTextFile(
        (dir / "shapes.csv").string(),
        config::ToCsv(ShapeRecords(reconstruction.tracker().shapes(), evaluation, detections)));
    if (config.write_ply) {
      const std::vector<int> clusters = reconstruction.SurfaceClusterIds();
      WritePly((dir / "tsdf_surface.ply").string(), reconstruction.surface(), &clusters);
      PointCloud shapes;
      for (const Detection& d : detections) {
        for (const auto& p : d.shape.SampleSurface(500)) {
          shapes.points.push_back(p);
          shapes.colors.push_back({230, 120, 30});
        }
      }
      WritePly((dir / "superellipsoids.ply").string(), shapes);
    }
    summary.metrics = evaluation.summary;
    summary.fits = pipeline->reconstruction().fit_counts();
    summary.timing.after_last_view_ms = since_view.ElapsedMs();
  } catch (const std::exception& e) {
    result.ok = false;
    result.failure = e.what();
    result.plan_length_s = result.views.empty() ? 0.0 : result.views.back().plan_length_s;
    result.end_reason = "failed: " + result.failure;
    if (pipeline) {
      summary.metrics = pipeline->evaluation().summary;
      summary.fits = pipeline->reconstruction().fit_counts();
    }
  }
  result.wall_time_s = wall.ElapsedMs() * 1e-3;

  summary.status = result.ok ? "ok" : "failed";
  summary.failure = result.failure;
  summary.end_reason = result.end_reason;
  summary.views = static_cast<int>(result.views.size());
  summary.plan_length_s = result.plan_length_s;
  summary.failed_iterations = result.failed_iterations;
  summary.contacts = result.contacts;
  summary.cleared_cells = result.cleared_cells;
  summary.clock_limited_searches = result.clock_limited_searches;
  summary.motion_failures = result.motion_failures;
  summary.timing.planning_mean_ms = MeanOf(result.planning_ms);
  summary.timing.planning_median_ms = MedianOf(result.planning_ms);
  summary.timing.targeted_planning_mean_ms = MeanOf(result.targeted_planning_ms);
  summary.timing.targeted_planning_median_ms = MedianOf(result.targeted_planning_ms);
  summary.timing.planning_iterations = static_cast<int>(result.planning_ms.size());
  summary.timing.targeted_iterations = static_cast<int>(result.targeted_planning_ms.size());
  summary.wall_time_s = result.wall_time_s;
  summary.peak_rss_mb = PeakRssMb();
  summary.provenance = GatherProvenance();
  WriteTextFile((dir / "summary.json").string(), config::ToJson(summary) + "\n");
  return result;
}

}  // namespace nbv::harness
