#include "experiments/harness/experiment.h"

#include <algorithm>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/json_archive.h"
#include "core/config/yaml_archive.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

// FNV-1a, 64 bit: a stable content hash (the same bytes give the same value on every machine).
class Fnv1a {
 public:
  void Add(const std::string& bytes) {
    for (const char c : bytes) {
      hash_ ^= static_cast<unsigned char>(c);
      hash_ *= 1099511628211ull;
    }
    // A separator, so that ("ab", "c") and ("a", "bc") differ.
    hash_ ^= 0xff;
    hash_ *= 1099511628211ull;
  }
  std::string Hex() const { return HashHex(hash_); }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

// The plant templates as one struct for hashing.
struct Templates {
  std::vector<sim::PlantTemplate> list;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("templates", &list);
  }
};

std::string FileBytes(const std::string& path) {
  try {
    return config::ReadTextFile(path);
  } catch (const InputError&) {
    return "";  // LoadScenario checked that it exists; a vanished file hashes as empty
  }
}

// Characters that are safe in a folder name on every file system the runner targets.
std::string SafeForPath(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_' || c == '=' || c == '+';
    out += ok ? c : '_';
  }
  return out;
}

// Every combination of the axes' values, the first axis slowest; one empty point without axes.
std::vector<std::vector<std::string>> GridPoints(const std::vector<GridAxis>& grid) {
  std::vector<std::vector<std::string>> points = {{}};
  for (const GridAxis& axis : grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& point : points) {
      for (const std::string& value : axis.values) {
        auto extended = point;
        extended.push_back(axis.key + "=" + value);
        next.push_back(std::move(extended));
      }
    }
    points = std::move(next);
  }
  return points;
}

// A double as text that reads back to the same value.
std::string ExactText(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

}  // namespace

std::pair<std::string, std::string> SplitOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("expected key.path=value, got '" + text + "'");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

ResolvedTrial ResolveTrial(const std::string& scenario_path, const std::string& planner,
                           std::uint64_t seed, const std::optional<std::string>& budget_s,
                           const Overrides& overrides, const std::string& config_file) {
  Overrides scenario_overrides, trial_overrides;
  for (const auto& [key, value] : overrides) {
    if (key.rfind("scenario.", 0) == 0) {
      scenario_overrides.emplace_back(key.substr(9), value);
    } else {
      trial_overrides.emplace_back(key, value);
    }
  }
  trial_overrides.emplace_back("planner.type", planner);
  if (budget_s) trial_overrides.emplace_back("budget_s", *budget_s);

  ResolvedTrial resolved;
  resolved.seed = seed;
  resolved.scenario = sim::LoadScenario(scenario_path, scenario_overrides);
  std::unique_ptr<config::YamlReader> reader =
      config_file.empty() ? config::YamlReader::FromString("{}", "<trial defaults>")
                          : config::YamlReader::FromFile(config_file);
  for (const auto& [key, value] : trial_overrides) reader->Override(key, value);
  resolved.config.Serialize(reader.get());
  reader->Finish();

  Fnv1a hash;
  hash.Add(config::ToJson(resolved.config, 0));
  hash.Add(config::ToJson(resolved.scenario.config, 0));
  hash.Add(config::ToJson(Templates{resolved.scenario.plant_templates}, 0));
  hash.Add(FileBytes(resolved.scenario.arm_urdf_path));
  hash.Add(FileBytes(resolved.scenario.mount_urdf_path));
  hash.Add(std::to_string(seed));
  resolved.hash = hash.Hex();
  return resolved;
}

Manifest ExpandExperiment(const std::string& path) {
  std::unique_ptr<config::YamlReader> reader = config::YamlReader::FromFile(path);
  ExperimentConfig experiment;
  experiment.Serialize(reader.get());
  reader->Finish();
  // Errors found after loading point at the key of the experiment file that caused them.
  const auto fail_at = [&](const std::string& key_path, const std::string& what) {
    throw InputError(reader->Locate(key_path) + key_path + ": " + what);
  };

  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen_seeds;
  for (size_t i = 0; i < experiment.seeds.size(); ++i) {
    const double s = experiment.seeds[i];
    const std::string key = "seeds[" + std::to_string(i) + "]";
    if (s != std::floor(s)) fail_at(key, "a seed must be a whole number");
    if (!seen_seeds.insert(static_cast<std::uint64_t>(s)).second) fail_at(key, "repeated seed");
    seeds.push_back(static_cast<std::uint64_t>(s));
  }
  Overrides fixed;
  for (size_t i = 0; i < experiment.overrides.size(); ++i) {
    try {
      fixed.push_back(SplitOverride(experiment.overrides[i]));
    } catch (const InputError& e) {
      fail_at("overrides[" + std::to_string(i) + "]", e.what());
    }
  }
  const std::vector<std::vector<std::string>> points = GridPoints(experiment.grid);
  const fs::path base = fs::path(path).parent_path();

  // Every trial is resolved here, before any runs, with errors attributed to the experiment's key
  // that caused them (`resolve`); its hash comes from that resolution.
  std::vector<std::string> scenario_paths;
  for (size_t i = 0; i < experiment.scenarios.size(); ++i) {
    const fs::path p = fs::path(experiment.scenarios[i]);
    scenario_paths.push_back((p.is_absolute() ? p : (base / p).lexically_normal()).string());
    if (!fs::is_regular_file(scenario_paths.back())) {
      fail_at("scenarios[" + std::to_string(i) + "]",
              "no such scenario file: " + scenario_paths.back());
    }
  }
  const auto resolve = [&](size_t s, size_t p, const std::vector<std::string>& point,
                           std::uint64_t seed) {
    Overrides overrides = fixed;
    for (const std::string& o : point) overrides.push_back(SplitOverride(o));
    try {
      return ResolveTrial(scenario_paths[s], experiment.planners[p], seed,
                          ExactText(experiment.budget_s), overrides);
    } catch (const InputError& e) {
      std::string what = e.what();
      // The trial config has no file: the override's own key path says it all.
      const std::string no_file = "<trial defaults> (--set): ";
      if (what.rfind(no_file, 0) == 0) what = what.substr(no_file.size());
      // Which key of the experiment caused it: the planner, a grid value, an override or the
      // scenario file itself.
      if (what.find("planner.type") != std::string::npos) {
        fail_at("planners[" + std::to_string(p) + "]",
                "'" + experiment.planners[p] + "' is not a planner: " + what);
      }
      for (size_t a = 0; a < experiment.grid.size(); ++a) {
        if (what.find(experiment.grid[a].key) != std::string::npos) {
          fail_at("grid[" + std::to_string(a) + "]", what);
        }
      }
      for (size_t o = 0; o < fixed.size(); ++o) {
        if (what.find(fixed[o].first) != std::string::npos) {
          fail_at("overrides[" + std::to_string(o) + "]", what);
        }
      }
      fail_at("scenarios[" + std::to_string(s) + "]", what);
    }
    return ResolvedTrial{};  // not reached
  };

  Manifest manifest;
  manifest.experiment = experiment.name;
  manifest.experiment_file = path;
  std::map<std::string, std::string> names;  // scenario name -> its file, to catch duplicates
  std::vector<std::string> scenario_names(scenario_paths.size());
  for (size_t s = 0; s < scenario_paths.size(); ++s) {
    scenario_names[s] = resolve(s, 0, points.front(), seeds.front()).scenario.config.name;
    const auto [it, inserted] = names.emplace(scenario_names[s], scenario_paths[s]);
    if (!inserted) {
      fail_at("scenarios[" + std::to_string(s) + "]", "scenario name '" + scenario_names[s] +
                                                          "' is also that of " + it->second +
                                                          " (trial ids must be unique)");
    }
  }
  std::set<std::string> planners_seen;
  for (size_t p = 0; p < experiment.planners.size(); ++p) {
    if (!planners_seen.insert(experiment.planners[p]).second) {
      fail_at("planners[" + std::to_string(p) + "]", "repeated planner");
    }
  }
  for (size_t i = 0; i < experiment.grid_planners.size(); ++i) {
    if (planners_seen.count(experiment.grid_planners[i]) == 0) {
      fail_at("grid_planners[" + std::to_string(i) + "]",
              "'" + experiment.grid_planners[i] + "' is not one of the experiment's planners");
    }
  }
  // The grid points of a planner: all of them, or only the empty point for a planner the grid
  // does not apply to (grid_planners).
  const std::vector<std::vector<std::string>> no_grid = {{}};
  const auto points_of = [&](size_t p) -> const std::vector<std::vector<std::string>>& {
    const auto& only = experiment.grid_planners;
    const bool applies =
        only.empty() || std::find(only.begin(), only.end(), experiment.planners[p]) != only.end();
    return applies ? points : no_grid;
  };

  for (const std::uint64_t seed : seeds) {
    for (size_t s = 0; s < scenario_paths.size(); ++s) {
      for (size_t p = 0; p < experiment.planners.size(); ++p) {
        const std::vector<std::vector<std::string>>& planner_points = points_of(p);
        for (const std::vector<std::string>& point : planner_points) {
          TrialSpec spec;
          spec.index = static_cast<int>(manifest.trials.size());
          spec.scenario = scenario_names[s];
          spec.scenario_path = scenario_paths[s];
          spec.planner = experiment.planners[p];
          spec.seed = seed;
          spec.budget_s = experiment.budget_s;
          for (const std::string& o : experiment.overrides) spec.overrides.push_back(o);
          for (const std::string& o : point) {
            spec.overrides.push_back(o);
            spec.grid.push_back(o);
          }
          spec.id = spec.scenario + "_" + spec.planner + "_s" + std::to_string(seed);
          for (const std::string& o : point) spec.id += "_" + SafeForPath(o);
          spec.config_hash = resolve(s, p, point, seed).hash;
          manifest.trials.push_back(std::move(spec));
        }
      }
    }
  }
  std::set<std::string> ids;
  for (const TrialSpec& spec : manifest.trials) {
    if (!ids.insert(spec.id).second) fail_at("grid", "two trials have the id " + spec.id);
  }
  return manifest;
}

ResolvedTrial ResolveSpec(const TrialSpec& spec) {
  Overrides overrides;
  for (const std::string& o : spec.overrides) overrides.push_back(SplitOverride(o));
  return ResolveTrial(spec.scenario_path, spec.planner, spec.seed, ExactText(spec.budget_s),
                      overrides);
}

}  // namespace nbv::harness
