#include "experiments/harness/commands/cli_options.h"

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <ostream>

#include "core/config/json_archive.h"
#include "core/metrics/statistics.h"
#include "core/planning/planners.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/format.h"
#include "experiments/harness/runner.h"
#include "experiments/harness/trial.h"

// nbvsc trial (one trial by hand) and nbvsc run-trial (one trial of an experiment's manifest).

namespace nbv::harness::cli {
namespace {

const char* kTrialHelp =
    "Usage: nbvsc trial --scenario FILE --planner nbvsc|rvp|rvp_vpd [--seed N] [--budget S]\n"
    "                   [--config FILE] [--set key=value]... --out DIR\n"
    "\n"
    "Runs one trial: the first view at home, then sense -> map -> shape completion ->\n"
    "evaluate -> plan -> move until the next trajectory would exceed the plan-length budget\n"
    "or no viewpoint executes max_consecutive_failures times in a row. Writes into DIR,\n"
    "each file atomically: views.csv (a row per executed view, rewritten after each),\n"
    "fruits.csv, shapes.csv (every fitted superellipsoid), tsdf_surface.ply (with cluster ids) /\n"
    "superellipsoids.ply, and last summary.json (status, metrics, timings, provenance, the\n"
    "resolved config). docs/outputs.md describes every column. Prints a progress line on a\n"
    "terminal and a summary. Exit code 1 when the trial fails inside (summary.json then has\n"
    "status \"failed\" and the reason).\n"
    "Options:\n"
    "  --scenario FILE   scenario YAML\n"
    "  --planner NAME    nbvsc, rvp or rvp_vpd (sets planner.type)\n"
    "  --seed N          trial seed: sensor noise, samplers, mount candidates, paths (default 0)\n"
    "  --budget S        plan-length budget in seconds (sets budget_s; default 120)\n"
    "  --config FILE     trial settings (keys budget_s, max_consecutive_failures,\n"
    "                    max_motion_attempts, write_ply, planner, reconstruction, motion,\n"
    "                    self_filter; absent keys keep the defaults)\n"
    "  --set key=value   override a trial key (e.g. planner.vpd.min_vpd=0.2), or a scenario key\n"
    "                    with the prefix scenario. (e.g. scenario.noise.profile=stereo)\n"
    "  --out DIR         output directory (created)\n";

const char* kRunTrialHelp =
    "Usage: nbvsc run-trial --manifest FILE --index I --out DIR\n"
    "\n"
    "Runs trial I (0-based) of a manifest written by `nbvsc run` into DIR/trials/<trial id>/,\n"
    "the layout `nbvsc run` uses, so that any scheduler can run the trials of an experiment\n"
    "and `nbvsc run` (or the report) sees them. The trial's config is resolved again from its\n"
    "manifest row and must have the hash recorded there (exit code 2 otherwise: the scenario,\n"
    "its plant templates or the robot files changed since the manifest was written).\n";

// The progress line of a trial on a terminal.
std::function<void(const ViewRecord&, const TrialConfig&)> TerminalProgress(std::ostream& err) {
  return [&err](const ViewRecord& row, const TrialConfig& c) {
    err << "\rplan length " << Fixed(row.plan_length_s, 1) << " / " << Fixed(c.budget_s, 0)
        << " s, " << row.view + 1 << " views, " << row.metrics.detected << "/" << row.metrics.fruits
        << " fruits detected   " << std::flush;
  };
}

// Runs the trial and prints its outcome; the exit code (0 ok, 1 failed inside).
int RunAndReport(const ResolvedTrial& resolved, TrialOptions options, std::ostream& out,
                 std::ostream& err) {
  const bool terminal = &err == &std::cerr && isatty(STDERR_FILENO);
  if (terminal) options.progress = TerminalProgress(err);
  options.config_hash = resolved.hash;
  options.fault = FaultFromEnvironment(options.trial_id);
  const TrialResult result = RunTrial(resolved.scenario, resolved.config, options);
  if (terminal) err << "\n";
  const std::string planner = planning::MakePlanner(resolved.config.planner)->name();
  if (!result.ok) {
    err << resolved.scenario.config.name << ", " << planner << ", seed " << options.seed
        << ": trial failed after " << result.views.size() << " views: " << result.failure << "\n";
    return 1;
  }
  const EvaluationMetrics& last = result.views.back().metrics;
  out << resolved.scenario.config.name << ", " << planner << ", seed " << options.seed << ": "
      << result.views.size() << " views, plan length " << Fixed(result.plan_length_s, 1) << " s ("
      << result.end_reason << ")\n"
      << "detected " << last.detected << " of " << last.fruits << " fruits, volume accuracy "
      << Percent(last.mean_accuracy_fitted) << " (fitted GT), Chamfer r->t "
      << Millimetres(last.chamfer_reconstruction_to_truth_mm) << ", contacts " << result.contacts
      << "\n";
  out << "viewpoint planning median " << Fixed(metrics::Median(result.planning_ms), 1)
      << " ms over " << result.planning_ms.size() << " iterations; wall time "
      << Fixed(result.wall_time_s, 1) << " s\nwrote " << options.out_dir
      << "/{views.csv,fruits.csv,shapes.csv,summary.json"
      << (resolved.config.write_ply ? ",tsdf_surface.ply,superellipsoids.ply" : "") << "}\n";
  if (result.clock_limited_searches > 0) {
    err << "warning: the wall-clock safety net (motion.planner.time_limit_s) ended "
        << result.clock_limited_searches
        << " path searches: this trial's results depend on the machine and its load\n";
  }
  return 0;
}

}  // namespace

int RunTrialCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options options =
      ParseOptions(args, 1, {"scenario", "planner", "seed", "budget", "config", "out"});
  if (options.help) {
    out << kTrialHelp;
    return 0;
  }
  NoPositional(options);
  const std::string scenario_path = Require(options, "scenario");
  const std::string planner = Require(options, "planner");
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed = options.Has("seed") ? ParseSeed(options.values.at("seed")) : 0;
  const std::optional<std::string> budget =
      options.Has("budget") ? std::optional<std::string>(options.values.at("budget"))
                            : std::nullopt;
  const ResolvedTrial resolved =
      ResolveTrial(scenario_path, planner, seed, budget, options.overrides,
                   options.Has("config") ? options.values.at("config") : "");
  TrialOptions trial_options;
  trial_options.seed = seed;
  trial_options.out_dir = out_dir;
  trial_options.scenario_path = scenario_path;
  return RunAndReport(resolved, trial_options, out, err);
}

int RunTrialOfManifest(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options options = ParseOptions(args, 1, {"manifest", "index", "out"});
  if (options.help) {
    out << kRunTrialHelp;
    return 0;
  }
  NoPositional(options);
  const std::string manifest_path = Require(options, "manifest");
  const std::string out_dir = Require(options, "out");
  const Manifest manifest = config::LoadJsonFile<Manifest>(manifest_path);
  const std::string index_text = Require(options, "index");
  const std::uint64_t index = ParseSeed(index_text);
  if (index >= manifest.trials.size()) {
    throw UsageError("--index " + index_text + ": the manifest has " +
                     std::to_string(manifest.trials.size()) + " trials (0 to " +
                     std::to_string(manifest.trials.size() - 1) + ")");
  }
  const TrialSpec& spec = manifest.trials[index];
  const ResolvedTrial resolved = ResolveSpec(spec);
  if (resolved.hash != spec.config_hash) {
    throw InputError(manifest_path + ": trial " + spec.id + " resolves to config hash " +
                     resolved.hash + ", the manifest recorded " + spec.config_hash +
                     " (a scenario, plant template or robot file changed; run the experiment "
                     "again to rewrite the manifest)");
  }
  TrialOptions trial_options;
  trial_options.seed = spec.seed;
  trial_options.out_dir = TrialDir(out_dir, spec.id);
  trial_options.scenario_path = spec.scenario_path;
  trial_options.trial_id = spec.id;
  trial_options.cache_dir = (std::filesystem::path(out_dir) / "cache").string();
  return RunAndReport(resolved, trial_options, out, err);
}

}  // namespace nbv::harness::cli
