#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config/archive.h"
#include "experiments/harness/trial_config.h"
#include "sim/scenario.h"

namespace nbv::harness {

// ------------------------------------------------------------------------------------------------
// One trial, resolved: what `nbvsc trial` and every trial of an experiment run.

// "key.path=value" overrides; keys that start with "scenario." go to the scenario, the others to
// the trial config (TrialConfig).
using Overrides = std::vector<std::pair<std::string, std::string>>;

struct ResolvedTrial {
  sim::Scenario scenario;
  TrialConfig config;
  std::uint64_t seed = 0;
  // FNV-1a (64 bit, 16 hex digits) of everything that decides the trial's result besides the
  // build: the resolved trial config, the resolved scenario config, the plant templates it
  // loaded, the robot description files and the seed.
  std::string hash;
};

// Loads the scenario with the "scenario."-prefixed overrides, then the trial config: defaults,
// the optional config file, the other overrides in order, planner.type = planner and, when given,
// budget_s. Bad input is an nbv::InputError naming file, line and key (or "(--set)").
ResolvedTrial ResolveTrial(const std::string& scenario_path, const std::string& planner,
                           std::uint64_t seed, const std::optional<std::string>& budget_s,
                           const Overrides& overrides, const std::string& config_file = "");

// "key=value" split at the first '='; an InputError without one.
std::pair<std::string, std::string> SplitOverride(const std::string& text);

// ------------------------------------------------------------------------------------------------
// Experiment files (experiments/*.yaml): scenarios x planners x seeds x budget, with optional
// overrides for every trial and a grid of override values.

// One axis of a grid: a config key (as for --set) and the values it takes.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("key", &key);
    a->Visit("values", &values);
    a->Require(!key.empty(), "key", "must name a config key");
    a->Require(!values.empty(), "values", "must hold at least one value");
  }
};

// A tolerance band of the regression gate (`nbvsc report --compare`): a cell's mean of `metric`
// (a report metric, docs/report.md) may differ from the reference's by at most
// max(abs, rel * |reference|).
struct GateBand {
  std::string metric;
  double abs = 0.0;
  double rel = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("metric", &metric);
    a->Visit("abs", &abs, config::Range::NonNegative());
    a->Visit("rel", &rel, config::Range::NonNegative());
    a->Require(!metric.empty(), "metric", "must name a report metric");
    a->Require(abs > 0.0 || rel > 0.0, "abs", "a band needs abs or rel > 0");
  }
};

struct ExperimentConfig {
  std::string name;
  std::string description;
  // Scenario files, relative to the experiment file's folder (or absolute).
  std::vector<std::string> scenarios;
  std::vector<std::string> planners;  // nbvsc, rvp, rvp_vpd
  std::vector<double> seeds;          // non-negative integers
  double budget_s = 120.0;
  std::vector<std::string> overrides;  // "key.path=value", applied to every trial in order
  // Every combination of the axes' values is a variant (the first axis varies slowest); its
  // overrides come after `overrides`.
  std::vector<GridAxis> grid;
  // The planners the grid applies to (all when empty); the others run once per scenario and
  // seed, without grid overrides (e.g. RVP, which has no VpD, in a sweep of the VpD thresholds).
  std::vector<std::string> grid_planners;
  // The regression gate's bands (experiments/ci.yaml); empty for other experiments.
  std::vector<GateBand> gate;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("description", &description);
    a->Visit("scenarios", &scenarios);
    a->Visit("planners", &planners);
    a->Visit("seeds", &seeds, config::Range::Closed(0, 9007199254740992.0));
    a->Visit("budget_s", &budget_s, config::Range::Positive());
    a->Visit("overrides", &overrides);
    a->Visit("grid", &grid);
    a->Visit("grid_planners", &grid_planners);
    a->Visit("gate", &gate);
    a->Require(!name.empty(), "name", "must not be empty");
    a->Require(!scenarios.empty(), "scenarios", "must list at least one scenario file");
    a->Require(!planners.empty(), "planners", "must list at least one planner");
    a->Require(!seeds.empty(), "seeds", "must list at least one seed");
  }
};

// One trial of an experiment: a row of the manifest.
struct TrialSpec {
  int index = 0;
  // <scenario>_<planner>_s<seed>, then _<key>=<value> for each grid axis: stable across runs and
  // machines (a function of the experiment file only); the trial's folder under trials/.
  std::string id;
  std::string scenario;       // the scenario's name
  std::string scenario_path;  // as the runner opens it (relative to its working directory)
  std::string planner;
  std::uint64_t seed = 0;
  double budget_s = 120.0;
  std::vector<std::string> overrides;  // "key=value", the experiment's then the grid point's
  std::vector<std::string> grid;       // the grid point's "key=value" only (for reports)
  std::string config_hash;             // ResolvedTrial::hash

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("index", &index);
    a->Visit("id", &id);
    a->Visit("scenario", &scenario);
    a->Visit("scenario_path", &scenario_path);
    a->Visit("planner", &planner);
    a->Visit("seed", &seed);
    a->Visit("budget_s", &budget_s);
    a->Visit("overrides", &overrides);
    a->Visit("grid", &grid);
    a->Visit("config_hash", &config_hash);
  }
};

// manifest.json: the experiment expanded, written first into the output folder.
struct Manifest {
  std::string experiment;       // its name
  std::string experiment_file;  // the path it was read from
  std::vector<TrialSpec> trials;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("experiment", &experiment);
    a->Visit("experiment_file", &experiment_file);
    a->Visit("trials", &trials);
  }
};

// Loads an experiment file strictly and resolves every trial (scenario, planner, overrides), so
// that any bad input fails here, before a trial starts, naming the experiment file's line and key.
// Trials are ordered seed (slowest), scenario, planner, grid point: an experiment stopped early
// holds whole seeds of every cell.
Manifest ExpandExperiment(const std::string& path);

// Resolves a manifest row as ExpandExperiment did.
ResolvedTrial ResolveSpec(const TrialSpec& spec);

}  // namespace nbv::harness
