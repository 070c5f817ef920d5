// The sweep section of the report (report.h, "Sweeps"): an experiment's grid read back from its
// manifest, every grid point's cells, and each grid point tested against the paper's setting.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "core/config/json_archive.h"
#include "core/metrics/statistics.h"
#include "experiments/harness/format.h"
#include "experiments/harness/report.h"

namespace nbv::harness {
namespace {

// The default trial config's value at a dotted key, as text; "" when the key names no value.
std::string DefaultValue(const std::string& key) {
  static const nlohmann::json defaults = nlohmann::json::parse(config::ToJson(TrialConfig{}));
  const nlohmann::json* node = &defaults;
  std::istringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node->is_object() || !node->contains(part)) return "";
    node = &(*node)[part];
  }
  if (node->is_string()) return node->get<std::string>();
  if (node->is_number() || node->is_boolean()) return node->dump();
  return "";
}

// Two values of a key are the same setting: equal as numbers (to 1e-9 relative) or as text.
bool SameValue(const std::string& a, const std::string& b) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a);
  const double y = std::strtod(b.c_str(), &end_b);
  if (!a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0') {
    return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x));
  }
  return a == b;
}

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string joined;
  for (const std::string& p : parts) joined += (joined.empty() ? "" : separator) + p;
  return joined;
}

// The last component of a dotted key, for column headers.
std::string ShortKey(const std::string& key) {
  const size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// A grid value for the tables: a number to 4 significant digits ("0.5236"), other text as it is.
std::string ShortValue(const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') return text;
  std::ostringstream out;
  out << std::setprecision(4) << x;
  return out.str();
}

// The grid point's values, one per axis, from its cells.csv grid string, for the tables.
std::vector<std::string> PointValues(const std::string& grid) {
  std::vector<std::string> values;
  std::istringstream parts(grid);
  std::string part;
  while (std::getline(parts, part, ';')) {
    values.push_back(ShortValue(part.substr(part.find('=') + 1)));
  }
  return values;
}

using CellKey = std::tuple<std::string, std::string, std::string, std::string>;  // metric, s, p, g

std::string MeanSe(const std::map<CellKey, const CellRow*>& cells, const CellKey& key,
                   int decimals) {
  const auto it = cells.find(key);
  if (it == cells.end() || !it->second->mean) return "n/a";
  const CellRow& c = *it->second;
  return Fixed(*c.mean, decimals) + " ± " + Fixed(c.se.value_or(0.0), decimals) + " (" +
         std::to_string(c.n) + ")";
}

}  // namespace

const std::vector<std::string>& SweepMetrics() {
  static const std::vector<std::string> metrics = {
      "volume_accuracy_fitted", "chamfer_r2t", "detected",
      "planning_time",          "views",       "vpd_dropped_share"};
  return metrics;
}

std::optional<SweepInfo> SweepOf(const Manifest& manifest) {
  SweepInfo info;
  std::set<std::string> grid_planners, other_planners;
  for (const TrialSpec& spec : manifest.trials) {
    if (spec.grid.empty()) {
      other_planners.insert(spec.planner);
      continue;
    }
    grid_planners.insert(spec.planner);
    if (info.axes.empty()) {
      for (const std::string& g : spec.grid) info.axes.push_back({SplitOverride(g).first, {}, ""});
    }
    for (size_t i = 0; i < spec.grid.size() && i < info.axes.size(); ++i) {
      const std::string value = SplitOverride(spec.grid[i]).second;
      std::vector<std::string>& values = info.axes[i].values;
      if (std::find(values.begin(), values.end(), value) == values.end()) values.push_back(value);
    }
  }
  if (info.axes.empty()) return std::nullopt;
  std::vector<std::string> reference;
  for (SweepAxis& axis : info.axes) {
    const std::string fallback = DefaultValue(axis.key);
    for (const std::string& v : axis.values) {
      if (SameValue(v, fallback)) axis.reference = v;
    }
    reference.push_back(axis.key + "=" + axis.reference);
  }
  const bool complete = std::all_of(info.axes.begin(), info.axes.end(),
                                    [](const SweepAxis& a) { return !a.reference.empty(); });
  info.reference_grid = complete ? Join(reference, ";") : "";
  info.metrics = SweepMetrics();
  for (const std::string& name : info.metrics) {
    info.metric_labels.push_back(MetricCaption(ReportMetric(name)));
  }
  for (const std::string& p : grid_planners) {
    if (p == "nbvsc")
      info.grid_planners.insert(info.grid_planners.begin(), p);
    else
      info.grid_planners.push_back(p);
  }
  info.other_planners.assign(other_planners.begin(), other_planners.end());
  return info;
}

SweepReport MakeSweepReport(const ExperimentResults& results, const SweepInfo& info,
                            const std::vector<CellRow>& cells) {
  SweepReport sweep;
  sweep.info = info;
  std::map<CellKey, const CellRow*> cell_of;
  for (const CellRow& c : cells) cell_of[{c.metric, c.scenario, c.planner, c.grid}] = &c;
  // The grid points in manifest order, the scenarios in name order, the trials per cell.
  std::vector<std::string> grids, scenarios;
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<const CompletedTrial*>>
      trials;
  std::set<std::string> scenario_set;
  for (const TrialSpec& spec : results.manifest.trials) {
    scenario_set.insert(spec.scenario);
    if (spec.grid.empty()) continue;
    const std::string grid = Join(spec.grid, ";");
    if (std::find(grids.begin(), grids.end(), grid) == grids.end()) grids.push_back(grid);
  }
  scenarios.assign(scenario_set.begin(), scenario_set.end());
  for (const CompletedTrial& t : results.complete) {
    trials[{t.spec.scenario, t.spec.planner, Join(t.spec.grid, ";")}].push_back(&t);
  }
  auto values = [&](const std::string& scenario, const std::string& planner,
                    const std::string& grid, const std::string& metric) {
    std::vector<double> v;
    const auto it = trials.find({scenario, planner, grid});
    if (it == trials.end()) return v;
    for (const CompletedTrial* t : it->second) v.push_back(TrialValue(*t, metric));
    return v;
  };

  // Tests of every grid point against the reference point.
  if (!info.reference_grid.empty()) {
    for (const std::string& metric_name : info.metrics) {
      const MetricDef& metric = ReportMetric(metric_name);
      if (metric.better == Better::kNone) continue;
      const metrics::Alternative alternative = metric.better == Better::kHigher
                                                   ? metrics::Alternative::kGreater
                                                   : metrics::Alternative::kLess;
      for (const std::string& scenario : scenarios) {
        for (const std::string& planner : info.grid_planners) {
          const std::vector<double> reference =
              values(scenario, planner, info.reference_grid, metric_name);
          std::vector<SweepTestRow> family;
          for (const std::string& grid : grids) {
            SweepTestRow row;
            row.metric = metric_name;
            row.scenario = scenario;
            row.planner = planner;
            row.grid = grid;
            row.alternative = metric.better == Better::kHigher ? "greater" : "less";
            const auto c = cell_of.find({metric_name, scenario, planner, grid});
            const auto r = cell_of.find({metric_name, scenario, planner, info.reference_grid});
            if (c == cell_of.end() || !c->second->mean) continue;
            row.mean = c->second->mean;
            if (r != cell_of.end()) row.reference_mean = r->second->mean;
            if (grid != info.reference_grid) {
              const metrics::MannWhitneyResult mw = metrics::MannWhitney(
                  values(scenario, planner, grid, metric_name), reference, alternative);
              if (!mw.valid) continue;
              SetTestResult(mw, &row);
            } else {
              row.n_x = row.n_y = c->second->n;
            }
            family.push_back(row);
          }
          // Holm over the grid points other than the reference.
          std::vector<double> p;
          std::vector<size_t> tested;
          for (size_t i = 0; i < family.size(); ++i) {
            if (family[i].grid == info.reference_grid) continue;
            p.push_back(family[i].p);
            tested.push_back(i);
          }
          const std::vector<double> adjusted = HolmAdjust(p);
          for (size_t k = 0; k < tested.size(); ++k) family[tested[k]].p_holm = adjusted[k];
          // The best mean; ties keep the reference, then grid order.
          size_t best = family.size();
          for (size_t i = 0; i < family.size(); ++i) {
            if (best == family.size()) {
              best = i;
              continue;
            }
            const double m = *family[i].mean, b = *family[best].mean;
            const bool better = metric.better == Better::kHigher ? m > b : m < b;
            if (better || (m == b && family[i].grid == info.reference_grid)) best = i;
          }
          if (best < family.size()) family[best].best = true;
          sweep.tests.insert(sweep.tests.end(), family.begin(), family.end());
        }
      }
    }
  }

  // Markdown.
  std::ostringstream m;
  m << "## Sweep\n\n" << grids.size() << " grid points over " << info.axes.size() << " axes";
  m << " for "
    << Join(
           [&] {
             std::vector<std::string> names;
             for (const std::string& p : info.grid_planners) names.push_back(PlannerName(p));
             return names;
           }(),
           ", ");
  if (!info.other_planners.empty()) {
    std::vector<std::string> names;
    for (const std::string& p : info.other_planners) names.push_back(PlannerName(p));
    m << "; " << Join(names, ", ") << " once per scenario and seed, without the grid";
  }
  m << ". The axes (the tables give their values to 4 significant digits) and the paper's "
       "setting, the default config's value of each key:\n\n";
  for (const SweepAxis& axis : info.axes) {
    m << "- `" << axis.key << "`: " << Join(axis.values, ", ")
      << "; paper: " << (axis.reference.empty() ? "not on the grid" : axis.reference) << "\n";
  }
  m << "\n";
  if (info.reference_grid.empty()) {
    m << "The paper's setting is not a grid point, so no grid point is tested against it.\n\n";
  } else {
    m << "### Best setting per planner\n\nFor each metric with a better direction, the grid "
         "point with the best mean, against the paper's setting: one-sided Mann–Whitney U of its "
         "trials against the paper's setting's (H1: the best setting is better), p and, in "
         "parentheses, Holm-adjusted over the planner's "
      << (grids.size() > 0 ? grids.size() - 1 : 0)
      << " other grid points (picking the best of many inflates the raw p); * p < 0.05. The "
         "paper's setting itself when no grid point has a better mean.\n\n";
    m << "| Scenario | Planner | Metric | Paper's setting | Best setting | Its value | p (Holm) "
         "|\n|---|---|---|---|---|---|---|\n";
    for (const SweepTestRow& t : sweep.tests) {
      if (!t.best) continue;
      const MetricDef& metric = ReportMetric(t.metric);
      const bool is_reference = t.grid == info.reference_grid;
      std::vector<std::string> point;
      const std::vector<std::string> v = PointValues(t.grid);
      for (size_t i = 0; i < v.size() && i < info.axes.size(); ++i) {
        point.push_back(ShortKey(info.axes[i].key) + " " + v[i]);
      }
      m << "| " << ScenarioName(t.scenario) << " | " << PlannerName(t.planner) << " | "
        << MetricCaption(metric) << " | "
        << MeanSe(cell_of, {t.metric, t.scenario, t.planner, info.reference_grid}, metric.decimals)
        << " | " << (is_reference ? "the paper's" : Join(point, ", ")) << " | "
        << MeanSe(cell_of, {t.metric, t.scenario, t.planner, t.grid}, metric.decimals) << " | "
        << (is_reference
                ? "—"
                : PValueText(t.p) + (t.significant ? "*" : "") + " (" + PValueText(t.p_holm) + ")")
        << " |\n";
    }
    m << "\n";
  }
  for (const std::string& metric_name : info.metrics) {
    const MetricDef& metric = ReportMetric(metric_name);
    m << "### " << MetricCaption(metric)
      << ": every grid point\n\nMean ± SE (n) at the end of the budget";
    if (metric.better == Better::kHigher) m << "; higher is better";
    if (metric.better == Better::kLower) m << "; lower is better";
    m << "; the paper's setting marked *paper*.\n\n|";
    for (const SweepAxis& axis : info.axes) m << " " << ShortKey(axis.key) << " |";
    for (const std::string& s : scenarios) {
      for (const std::string& p : info.grid_planners) {
        m << " " << PlannerName(p) << (scenarios.size() > 1 ? ", " + ScenarioName(s) : "") << " |";
      }
    }
    m << "\n|";
    for (size_t i = 0; i < info.axes.size() + scenarios.size() * info.grid_planners.size(); ++i) {
      m << "---|";
    }
    m << "\n";
    for (const std::string& grid : grids) {
      m << "|";
      const std::vector<std::string> v = PointValues(grid);
      for (size_t i = 0; i < info.axes.size(); ++i) {
        std::string value = i < v.size() ? v[i] : "";
        if (i + 1 == info.axes.size() && grid == info.reference_grid) value += " *paper*";
        m << " " << value << " |";
      }
      for (const std::string& s : scenarios) {
        for (const std::string& p : info.grid_planners) {
          m << " " << MeanSe(cell_of, {metric_name, s, p, grid}, metric.decimals) << " |";
        }
      }
      m << "\n";
    }
    m << "\n";
    for (const std::string& other : info.other_planners) {
      std::vector<std::string> parts;
      for (const std::string& s : scenarios) {
        parts.push_back((scenarios.size() > 1 ? ScenarioName(s) + " " : "") +
                        MeanSe(cell_of, {metric_name, s, other, ""}, metric.decimals));
      }
      m << PlannerName(other) << ", without the grid: " << Join(parts, "; ") << ".\n";
    }
    m << "\n";
  }
  m << "Heatmaps of these metrics over each pair of axes, the other axes at the paper's setting: "
       "`figures/sweep_<metric>.png`.\n\n";
  sweep.markdown = m.str();
  return sweep;
}

}  // namespace nbv::harness
