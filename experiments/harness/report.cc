#include "experiments/harness/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "core/metrics/statistics.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/format.h"

namespace nbv::harness {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr char kReference[] = "nbvsc";

double OrNaN(const std::optional<double>& v) { return v ? *v : kNaN; }

std::string JoinGrid(const std::vector<std::string>& grid) {
  std::string joined;
  for (const std::string& g : grid) joined += (joined.empty() ? "" : ";") + g;
  return joined;
}

// A cell of the experiment: one scenario, planner and grid point.
struct CellId {
  std::string scenario, planner, grid;
  friend bool operator<(const CellId& a, const CellId& b) {
    return std::tie(a.scenario, a.planner, a.grid) < std::tie(b.scenario, b.planner, b.grid);
  }
};

CellId CellOf(const TrialSpec& spec) { return {spec.scenario, spec.planner, JoinGrid(spec.grid)}; }

// The area under a step curve over [0, budget], divided by the budget.
double StepArea(const CompletedTrial& trial, const std::string& metric) {
  const double budget = trial.spec.budget_s;
  if (trial.views.empty() || !(budget > 0.0)) return kNaN;
  double area = 0.0;
  for (size_t i = 0; i < trial.views.size(); ++i) {
    const double start = std::min(trial.views[i].plan_length_s, budget);
    const double end =
        i + 1 < trial.views.size() ? std::min(trial.views[i + 1].plan_length_s, budget) : budget;
    const double value = metric == "detected"
                             ? trial.views[i].metrics.detected
                             : trial.views[i].metrics.mean_accuracy_fitted.value_or(0.0);
    area += value * std::max(0.0, end - start);
  }
  return area / budget;
}

double ShareAt80(const CompletedTrial& trial) {
  int detected = 0, good = 0;
  for (const FruitRecord& f : trial.fruits) {
    if (!f.matched || !f.accuracy_fitted) continue;
    ++detected;
    if (*f.accuracy_fitted >= 0.8) ++good;
  }
  return detected == 0 ? kNaN : 100.0 * good / detected;
}

// The mean of a per-fruit value over the trial's detected fruits that have it (NaN if none).
template <typename Get>
double MeanOverFruits(const CompletedTrial& trial, Get get) {
  double sum = 0.0;
  int n = 0;
  for (const FruitRecord& f : trial.fruits) {
    const std::optional<double> v = get(f);
    if (!f.matched || !v) continue;
    sum += *v;
    ++n;
  }
  return n == 0 ? kNaN : sum / n;
}

// --- Aggregation ---

struct Cells {
  std::map<CellId, std::vector<const CompletedTrial*>> complete;
  std::map<CellId, int> failed, pending;
  std::vector<std::string> scenarios, planners, grids;  // sorted, distinct
  // The table rows: every (grid point, planner) the manifest has trials of, grid points slowest
  // (in a sweep, a planner without the grid has only the empty grid point).
  std::vector<std::pair<std::string, std::string>> rows;
};

Cells GroupCells(const ExperimentResults& results) {
  Cells cells;
  std::set<std::string> scenarios, planners, grids;
  for (const TrialSpec& spec : results.manifest.trials) {
    const CellId id = CellOf(spec);
    cells.complete[id];
    scenarios.insert(id.scenario);
    planners.insert(id.planner);
    grids.insert(id.grid);
  }
  for (const CompletedTrial& t : results.complete) cells.complete[CellOf(t.spec)].push_back(&t);
  for (const TrialSpec& s : results.failed) ++cells.failed[CellOf(s)];
  for (const TrialSpec& s : results.pending) ++cells.pending[CellOf(s)];
  cells.scenarios.assign(scenarios.begin(), scenarios.end());
  cells.planners.assign(planners.begin(), planners.end());
  // The reference first, then the others in id order.
  std::stable_partition(cells.planners.begin(), cells.planners.end(),
                        [](const std::string& p) { return p == kReference; });
  cells.grids.assign(grids.begin(), grids.end());
  for (const std::string& grid : cells.grids) {
    for (const std::string& planner : cells.planners) {
      for (const std::string& scenario : cells.scenarios) {
        if (cells.complete.count({scenario, planner, grid}) == 0) continue;
        cells.rows.emplace_back(grid, planner);
        break;
      }
    }
  }
  return cells;
}

std::vector<double> Values(const std::vector<const CompletedTrial*>& trials,
                           const std::string& metric) {
  std::vector<double> values;
  for (const CompletedTrial* t : trials) values.push_back(TrialValue(*t, metric));
  return values;
}

CellRow MakeCellRow(const CellId& id, const std::string& metric,
                    const std::vector<const CompletedTrial*>& trials) {
  CellRow row;
  row.scenario = id.scenario;
  row.planner = id.planner;
  row.grid = id.grid;
  row.metric = metric;
  std::vector<double> finite;
  for (double v : Values(trials, metric)) {
    if (std::isfinite(v)) {
      finite.push_back(v);
    } else {
      ++row.n_excluded;
    }
  }
  row.n = static_cast<int>(finite.size());
  if (finite.empty()) return row;
  const metrics::MeanSe ms = metrics::ComputeMeanSe(finite);
  row.mean = ms.mean;
  row.se = ms.standard_error;
  row.median = metrics::Median(finite);
  row.min = *std::min_element(finite.begin(), finite.end());
  row.max = *std::max_element(finite.begin(), finite.end());
  return row;
}

FruitCellRow MakeFruitCellRow(const CellId& id, const std::vector<const CompletedTrial*>& trials) {
  FruitCellRow row;
  row.scenario = id.scenario;
  row.planner = id.planner;
  row.grid = id.grid;
  std::vector<double> fitted, mesh;
  for (const CompletedTrial* t : trials) {
    for (const FruitRecord& f : t->fruits) {
      if (!f.matched) continue;
      ++row.fruits;
      if (f.accuracy_fitted) fitted.push_back(100.0 * *f.accuracy_fitted);
      if (f.accuracy_mesh) mesh.push_back(100.0 * *f.accuracy_mesh);
    }
  }
  auto share = [](const std::vector<double>& v) {
    return 100.0 * std::count_if(v.begin(), v.end(), [](double x) { return x >= 80.0; }) /
           static_cast<double>(v.size());
  };
  if (!fitted.empty()) {
    row.median_accuracy_fitted_pct = metrics::Median(fitted);
    row.share_at_80_fitted_pct = share(fitted);
  }
  if (!mesh.empty()) {
    row.median_accuracy_mesh_pct = metrics::Median(mesh);
    row.share_at_80_mesh_pct = share(mesh);
  }
  return row;
}

std::vector<CurveRow> MakeCurveRows(const CellId& id,
                                    const std::vector<const CompletedTrial*>& trials) {
  std::vector<CurveRow> rows;
  double budget = 0.0;
  for (const CompletedTrial* t : trials) budget = std::max(budget, t->spec.budget_s);
  const int steps = static_cast<int>(std::floor(budget + 1e-9));
  for (const std::string metric : {"detected", "mean_accuracy_fitted"}) {
    for (int k = 0; k <= steps; ++k) {
      CurveRow row;
      row.scenario = id.scenario;
      row.planner = id.planner;
      row.grid = id.grid;
      row.metric = metric;
      row.t_s = k;
      std::vector<double> values;
      for (const CompletedTrial* t : trials) {
        if (k > t->spec.budget_s + 1e-9) continue;
        const std::optional<double> v = CurveValueAt(*t, metric, k);
        if (v) values.push_back(*v);
      }
      row.n = static_cast<int>(values.size());
      if (!values.empty()) {
        const metrics::MeanSe ms = metrics::ComputeMeanSe(values);
        row.mean = ms.mean;
        row.se = ms.standard_error;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

// --- Tests ---

std::vector<TestRow> MakeTests(const Cells& cells) {
  std::vector<TestRow> tests;
  if (std::find(cells.planners.begin(), cells.planners.end(), kReference) == cells.planners.end()) {
    return tests;
  }
  for (const MetricDef& metric : ReportMetrics()) {
    if (metric.better == Better::kNone) continue;
    std::vector<TestRow> family;
    for (const std::string& grid : cells.grids) {
      for (const std::string& scenario : cells.scenarios) {
        const auto ref = cells.complete.find({scenario, kReference, grid});
        if (ref == cells.complete.end()) continue;
        for (const std::string& baseline : cells.planners) {
          if (baseline == kReference) continue;
          const auto other = cells.complete.find({scenario, baseline, grid});
          if (other == cells.complete.end()) continue;
          const metrics::Alternative alternative = metric.better == Better::kHigher
                                                       ? metrics::Alternative::kGreater
                                                       : metrics::Alternative::kLess;
          // Trials without a value (NaN) are left out by the test itself.
          const metrics::MannWhitneyResult mw = metrics::MannWhitney(
              Values(ref->second, metric.name), Values(other->second, metric.name), alternative);
          if (!mw.valid) continue;
          TestRow row;
          row.metric = metric.name;
          row.scenario = scenario;
          row.grid = grid;
          row.planner = kReference;
          row.baseline = baseline;
          row.alternative = metric.better == Better::kHigher ? "greater" : "less";
          SetTestResult(mw, &row);
          family.push_back(row);
        }
      }
    }
    std::vector<double> p;
    for (const TestRow& t : family) p.push_back(t.p);
    const std::vector<double> adjusted = HolmAdjust(p);
    for (size_t i = 0; i < family.size(); ++i) family[i].p_holm = adjusted[i];
    tests.insert(tests.end(), family.begin(), family.end());
  }
  return tests;
}

// --- Formatting ---

struct Lookup {
  std::map<std::tuple<std::string, CellId>, CellRow> cells;
  std::map<CellId, FruitCellRow> fruit_cells;
  std::map<std::tuple<std::string, std::string, std::string, std::string>, TestRow> tests;

  const CellRow* Cell(const std::string& metric, const CellId& id) const {
    const auto it = cells.find({metric, id});
    return it == cells.end() ? nullptr : &it->second;
  }
  const TestRow* Test(const std::string& metric, const std::string& scenario,
                      const std::string& grid, const std::string& baseline) const {
    const auto it = tests.find({metric, scenario, grid, baseline});
    return it == tests.end() ? nullptr : &it->second;
  }
};

std::string RowLabel(const std::string& planner, const std::string& grid) {
  return grid.empty() ? PlannerName(planner) : PlannerName(planner) + " [" + grid + "]";
}

// The best mean of a scenario's cells (NaN when the metric has no direction or no values).
double BestMean(const Lookup& lookup, const Cells& cells, const MetricDef& metric,
                const std::string& scenario) {
  double best = kNaN;
  if (metric.better == Better::kNone) return best;
  for (const auto& [grid, planner] : cells.rows) {
    const CellRow* row = lookup.Cell(metric.name, {scenario, planner, grid});
    if (row == nullptr || !row->mean) continue;
    const double m = std::round(*row->mean * std::pow(10.0, metric.decimals));
    if (std::isnan(best) || (metric.better == Better::kHigher ? m > best : m < best)) best = m;
  }
  return best;
}

// "mean ± se" at the metric's decimals, bold when it rounds to the scenario's best mean.
struct CellText {
  std::string value, se;
  bool bold = false;
  int n = 0;
  bool present = false;
};

CellText FormatCell(const Lookup& lookup, const Cells& cells, const MetricDef& metric,
                    const CellId& id) {
  CellText text;
  const CellRow* row = lookup.Cell(metric.name, id);
  if (row == nullptr || !row->mean) return text;
  text.present = true;
  text.value = Fixed(*row->mean, metric.decimals);
  text.se = Fixed(*row->se, metric.decimals);
  text.n = row->n;
  const double best = BestMean(lookup, cells, metric, id.scenario);
  text.bold = std::round(*row->mean * std::pow(10.0, metric.decimals)) == best;
  return text;
}

// "mean ± se" in Markdown, the mean in bold when it is the best; "n/a" without a value.
std::string MarkdownValue(const CellText& c) {
  if (!c.present) return "n/a";
  return (c.bold ? "**" + c.value + "**" : c.value) + " ± " + c.se;
}

// Text for LaTeX: its special characters escaped, >= and ± as math.
std::string Tex(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (text.compare(i, 2, ">=") == 0) {
      out += "$\\geq$";
      ++i;
    } else if (text.compare(i, 2, "\xc2\xb1") == 0) {  // ±
      out += "$\\pm$";
      ++i;
    } else if (c == '%' || c == '&' || c == '_' || c == '#' || c == '$') {
      out += std::string("\\") + c;
    } else {
      out += c;
    }
  }
  return out;
}

std::string DirectionNote(const MetricDef& metric) {
  if (metric.better == Better::kHigher) return "higher is better";
  if (metric.better == Better::kLower) return "lower is better";
  return "";
}

// A metric's table: planners (x grid points) as rows, scenarios as columns, then its tests.
void MetricTable(const Lookup& lookup, const Cells& cells, const MetricDef& metric,
                 const std::string& note, std::string* md, std::string* tex) {
  std::ostringstream m, t;
  m << "### " << MetricCaption(metric) << "\n\n";
  m << "Mean ± SE over the cell's trials at the end of the budget (n per cell in parentheses)";
  if (!DirectionNote(metric).empty()) m << "; " << DirectionNote(metric) << ", best in bold";
  m << ". " << note << "\n\n| Planner |";
  for (const std::string& s : cells.scenarios) m << " " << ScenarioName(s) << " |";
  m << "\n|---|";
  for (size_t i = 0; i < cells.scenarios.size(); ++i) m << "---|";
  m << "\n";
  t << "\\begin{table}[t]\n\\centering\n\\caption{" << Tex(MetricCaption(metric))
    << ": mean $\\pm$ SE over the trials";
  if (!DirectionNote(metric).empty()) t << "; " << DirectionNote(metric) << ", best in bold";
  t << ". " << Tex(note) << "}\n\\begin{tabular}{l" << std::string(cells.scenarios.size(), 'r')
    << "}\n\\toprule\nPlanner";
  for (const std::string& s : cells.scenarios) t << " & " << ScenarioName(s);
  t << " \\\\\n\\midrule\n";
  for (const auto& [grid, planner] : cells.rows) {
    m << "| " << RowLabel(planner, grid) << " |";
    t << Tex(RowLabel(planner, grid));
    for (const std::string& scenario : cells.scenarios) {
      const CellText c = FormatCell(lookup, cells, metric, {scenario, planner, grid});
      if (!c.present) {
        m << " n/a |";
        t << " & n/a";
        continue;
      }
      m << " " << MarkdownValue(c) << " (" << c.n << ") |";
      t << " & $" << (c.bold ? "\\mathbf{" + c.value + "}" : c.value) << " \\pm " << c.se << "$";
    }
    m << "\n";
    t << " \\\\\n";
  }
  t << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  m << "\n";
  // Tests.
  std::vector<std::string> baselines;
  for (const std::string& p : cells.planners) {
    if (p != kReference) baselines.push_back(p);
  }
  bool any = false;
  std::ostringstream tm;
  tm << "One-sided Mann–Whitney U of NBV-SC against each baseline (H1: NBV-SC "
     << (metric.better == Better::kHigher ? "greater" : "less")
     << "); p, then Holm-adjusted over this table's comparisons; * p < 0.05.\n\n| Scenario |";
  for (const std::string& b : baselines) tm << " vs " << PlannerName(b) << ": p (Holm) |";
  tm << "\n|---|";
  for (size_t i = 0; i < baselines.size(); ++i) tm << "---|";
  tm << "\n";
  for (const std::string& grid : cells.grids) {
    for (const std::string& scenario : cells.scenarios) {
      tm << "| " << ScenarioName(scenario) << (grid.empty() ? "" : " [" + grid + "]") << " |";
      for (const std::string& b : baselines) {
        const TestRow* test = lookup.Test(metric.name, scenario, grid, b);
        if (test == nullptr) {
          tm << " n/a |";
          continue;
        }
        any = true;
        tm << " " << PValueText(test->p) << (test->significant ? "*" : "") << " ("
           << PValueText(test->p_holm) << ") |";
      }
      tm << "\n";
    }
  }
  if (any) m << tm.str() << "\n";
  *md += m.str();
  *tex += t.str();
}

// The robust view of the volume accuracy: pooled medians and shares at >= 80 %.
void RobustAccuracyTable(const Lookup& lookup, const Cells& cells, std::string* md,
                         std::string* tex) {
  std::ostringstream m, t;
  m << "### Volume accuracy, robust view\n\nOver every detected fruit of the cell's trials "
       "(pooled): the median volume accuracy and the share of fruits at >= 80 %, against the "
       "fitted ground truth (mesh in parentheses). A single runaway fit moves a mean by tens of "
       "points but these by little.\n\n| Planner |";
  for (const std::string& s : cells.scenarios)
    m << " " << ScenarioName(s) << ": median | >= 80 % |";
  m << "\n|---|";
  for (size_t i = 0; i < cells.scenarios.size(); ++i) m << "---|---|";
  m << "\n";
  t << "\\begin{table}[t]\n\\centering\n\\caption{Volume accuracy over all detected fruits "
       "(pooled): median [\\%] and share at $\\geq 80$\\,\\% [\\%], against the fitted ground "
       "truth.}\n\\begin{tabular}{l"
    << std::string(2 * cells.scenarios.size(), 'r') << "}\n\\toprule\nPlanner";
  for (const std::string& s : cells.scenarios)
    t << " & \\multicolumn{2}{c}{" << ScenarioName(s) << "}";
  t << " \\\\\n";
  for (size_t i = 0; i < cells.scenarios.size(); ++i) t << " & median & $\\geq 80$\\,\\%";
  t << " \\\\\n\\midrule\n";
  auto opt = [](const std::optional<double>& v) { return v ? Fixed(*v, 1) : std::string("n/a"); };
  for (const auto& [grid, planner] : cells.rows) {
    m << "| " << RowLabel(planner, grid) << " |";
    t << Tex(RowLabel(planner, grid));
    for (const std::string& scenario : cells.scenarios) {
      const auto it = lookup.fruit_cells.find({scenario, planner, grid});
      if (it == lookup.fruit_cells.end()) {
        m << " n/a | n/a |";
        t << " & n/a & n/a";
        continue;
      }
      const FruitCellRow& r = it->second;
      m << " " << opt(r.median_accuracy_fitted_pct) << " (" << opt(r.median_accuracy_mesh_pct)
        << ") | " << opt(r.share_at_80_fitted_pct) << " (" << opt(r.share_at_80_mesh_pct) << ") |";
      t << " & " << opt(r.median_accuracy_fitted_pct) << " & " << opt(r.share_at_80_fitted_pct);
    }
    m << "\n";
    t << " \\\\\n";
  }
  t << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  m << "\n";
  *md += m.str();
  *tex += t.str();
}

// The F-score at every threshold: one row per scenario and planner, one column per threshold.
void FScoreTable(const Lookup& lookup, const Cells& cells, std::string* md, std::string* tex) {
  std::ostringstream m, t;
  m << "### Surface F-score at 1-10 mm [%]\n\nMean ± SE over the trials (n as above).\n\n"
       "| Scenario | Planner |";
  t << "\\begin{table}[t]\n\\centering\n\\caption{Surface F-score [\\%] of the detected "
       "fruits at thresholds of 1 to 10\\,mm, mean over the trials.}\n\\begin{tabular}{ll"
    << std::string(10, 'r') << "}\n\\toprule\nScenario & Planner";
  for (int k = 1; k <= 10; ++k) {
    m << " " << k << " mm |";
    t << " & " << k << "\\,mm";
  }
  m << "\n|---|---|" <<
      [] {
        std::string s;
        for (int k = 0; k < 10; ++k) s += "---|";
        return s;
      }()
    << "\n";
  t << " \\\\\n\\midrule\n";
  for (const std::string& scenario : cells.scenarios) {
    for (const auto& [grid, planner] : cells.rows) {
      m << "| " << ScenarioName(scenario) << " | " << RowLabel(planner, grid) << " |";
      t << Tex(ScenarioName(scenario)) << " & " << Tex(RowLabel(planner, grid));
      for (int k = 1; k <= 10; ++k) {
        const CellText c =
            FormatCell(lookup, cells, ReportMetric("f_score_" + std::to_string(k) + "mm"),
                       {scenario, planner, grid});
        m << " " << MarkdownValue(c) << " |";
        t << " & " << (c.present ? (c.bold ? "\\textbf{" + c.value + "}" : c.value) : "n/a");
      }
      m << "\n";
      t << " \\\\\n";
    }
  }
  t << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  *md += m.str() + "\n";
  *tex += t.str();
}

void TrialsTable(const Cells& cells, std::string* md) {
  std::ostringstream m;
  m << "### Trials\n\nComplete / failed / not run, per cell.\n\n| Planner |";
  for (const std::string& s : cells.scenarios) m << " " << ScenarioName(s) << " |";
  m << "\n|---|";
  for (size_t i = 0; i < cells.scenarios.size(); ++i) m << "---|";
  m << "\n";
  auto count = [](const std::map<CellId, int>& map, const CellId& id) {
    const auto it = map.find(id);
    return it == map.end() ? 0 : it->second;
  };
  for (const auto& [grid, planner] : cells.rows) {
    m << "| " << RowLabel(planner, grid) << " |";
    for (const std::string& scenario : cells.scenarios) {
      const CellId id{scenario, planner, grid};
      const auto it = cells.complete.find(id);
      const size_t complete = it == cells.complete.end() ? 0 : it->second.size();
      m << " " << complete << " / " << count(cells.failed, id) << " / " << count(cells.pending, id)
        << " |";
    }
    m << "\n";
  }
  *md += m.str() + "\n";
}

// The paper's values beside ours.
void PaperTable(const Lookup& lookup, const Cells& cells, const std::vector<PaperValue>& paper,
                std::string* md) {
  if (paper.empty()) return;
  std::ostringstream m;
  m << "## The paper side by side\n\nThe paper's published mean ± SE (its simulator, n = 10 per "
       "cell; `data/paper_results.csv` names the table of each) and ours. Absolute values are "
       "not expected to agree; the orderings are what the claims table above tests.\n\n"
       "| Metric | Scenario | Planner | Paper | Ours (n) |\n|---|---|---|---|---|\n";
  for (const PaperValue& v : paper) {
    const MetricDef& metric = ReportMetric(v.metric);
    std::string ours = "n/a";
    for (const std::string& grid : cells.grids) {
      const CellRow* row = lookup.Cell(v.metric, {v.scenario, v.planner, grid});
      if (row != nullptr && row->mean) {
        ours = Fixed(*row->mean, metric.decimals) + " ± " + Fixed(*row->se, metric.decimals) +
               " (" + std::to_string(row->n) + ")";
      }
    }
    m << "| " << MetricCaption(metric) << " | " << ScenarioName(v.scenario) << " | "
      << PlannerName(v.planner) << " | " << Fixed(v.mean, metric.decimals)
      << (v.se ? " ± " + Fixed(*v.se, metric.decimals) : "") << " | " << ours << " |\n";
  }
  *md += m.str() + "\n";
}

// --- Findings ---

std::optional<double> MeanOf(const Lookup& lookup, const std::string& metric,
                             const std::string& scenario, const std::string& planner) {
  const CellRow* row = lookup.Cell(metric, {scenario, planner, ""});
  return row == nullptr ? std::nullopt : row->mean;
}

// "a vs b" at `decimals`, "n/a" for a missing value.
std::string Versus(const std::optional<double>& a, const std::optional<double>& b, int decimals) {
  const auto text = [&](const std::optional<double>& v) {
    return v ? Fixed(*v, decimals) : std::string("n/a");
  };
  return text(a) + " vs " + text(b);
}

std::vector<FindingRow> MakeFindings(const Lookup& lookup, const Cells& cells) {
  std::vector<FindingRow> findings;
  const bool has_all =
      std::find(cells.planners.begin(), cells.planners.end(), "nbvsc") != cells.planners.end() &&
      std::find(cells.planners.begin(), cells.planners.end(), "rvp") != cells.planners.end() &&
      std::find(cells.planners.begin(), cells.planners.end(), "rvp_vpd") != cells.planners.end();
  const std::vector<std::string>& scenarios = cells.scenarios;
  auto add = [&](const std::string& claim, const std::string& test, const std::string& evidence,
                 bool ok) {
    findings.push_back({claim, test, evidence, ok ? "reproduced" : "not reproduced"});
  };
  auto scenario_short = [](const std::string& s) {
    return s.rfind("scenario", 0) == 0 ? "S" + s.substr(8) : s;
  };
  // One-sided test of NBV-SC against `baseline` for `metric` in every scenario of `which`.
  auto significant_in = [&](const std::string& metric, const std::string& baseline,
                            const std::vector<std::string>& which, std::string* evidence) {
    bool ok = !which.empty();
    for (const std::string& s : which) {
      const TestRow* t = lookup.Test(metric, s, "", baseline);
      const std::optional<double> a = MeanOf(lookup, metric, s, "nbvsc");
      const std::optional<double> b = MeanOf(lookup, metric, s, baseline);
      *evidence += (evidence->empty() ? "" : "; ") + scenario_short(s) + ": " +
                   Versus(a, b, ReportMetric(metric).decimals) +
                   ", p = " + (t ? PValueText(t->p) : "n/a");
      ok = ok && t != nullptr && t->significant;
    }
    return ok;
  };
  // The detected fruits of a cell's trials (none for a cell the experiment lacks).
  auto detected = [&](const std::string& scenario, const std::string& planner) {
    const auto it = cells.complete.find({scenario, planner, ""});
    return it == cells.complete.end() ? std::vector<double>{} : Values(it->second, "detected");
  };
  std::vector<std::string> s23;
  for (const std::string& s : scenarios) {
    if (s == "scenario2" || s == "scenario3") s23.push_back(s);
  }
  const std::vector<std::string> claims = {
      "NBV-SC's volume accuracy is higher than RVP's in every scenario (p < 0.05)",
      "NBV-SC's volume accuracy is higher than RVP+VPD's in every scenario",
      "NBV-SC's Chamfer distance is lower than RVP's in every scenario (p < 0.05)",
      "NBV-SC's Chamfer distance is lower than RVP+VPD's in scenarios 2 and 3 (p < 0.05)",
      "NBV-SC plans 80-90 % faster than RVP in scenarios 2 and 3, significantly faster than both "
      "baselines there (p < 0.05)",
      "RVP+VPD lies between: it plans faster than RVP in scenarios 2 and 3, and is more accurate "
      "than RVP in every scenario",
      "NBV-SC detects a similar or higher number of fruits than both baselines in every scenario"};
  if (!has_all || cells.grids.size() != 1 || !cells.grids[0].empty()) {
    for (const std::string& c : claims) {
      findings.push_back(
          {c, "", "the experiment lacks a planner or has grid points", "not testable"});
    }
    return findings;
  }
  {
    std::string e;
    const bool ok = significant_in("volume_accuracy_fitted", "rvp", scenarios, &e);
    add(claims[0], "one-sided Mann-Whitney U, p < 0.05 in each scenario", e, ok);
  }
  {
    std::string e;
    bool ok = true;
    for (const std::string& s : scenarios) {
      const auto a = MeanOf(lookup, "volume_accuracy_fitted", s, "nbvsc");
      const auto b = MeanOf(lookup, "volume_accuracy_fitted", s, "rvp_vpd");
      const TestRow* t = lookup.Test("volume_accuracy_fitted", s, "", "rvp_vpd");
      e += (e.empty() ? "" : "; ") + scenario_short(s) + ": " + Versus(a, b, 1) +
           ", p = " + (t ? PValueText(t->p) : "n/a");
      ok = ok && a && b && *a > *b;
    }
    add(claims[1], "higher mean in each scenario (the paper claims no significance here)", e, ok);
  }
  {
    std::string e;
    const bool ok = significant_in("chamfer_r2t", "rvp", scenarios, &e);
    add(claims[2], "reconstruction-to-truth Chamfer, one-sided Mann-Whitney U, p < 0.05 in each", e,
        ok);
  }
  {
    std::string e;
    const bool ok = significant_in("chamfer_r2t", "rvp_vpd", s23, &e);
    add(claims[3], "reconstruction-to-truth Chamfer, one-sided Mann-Whitney U, p < 0.05 in each", e,
        ok);
  }
  {
    std::string e;
    bool ok = !s23.empty();
    for (const std::string& s : s23) {
      const auto a = MeanOf(lookup, "planning_time", s, "nbvsc");
      const auto b = MeanOf(lookup, "planning_time", s, "rvp");
      const double reduction = a && b && *b > 0.0 ? 100.0 * (1.0 - *a / *b) : kNaN;
      e += (e.empty() ? "" : "; ") + scenario_short(s) + ": " +
           (std::isfinite(reduction) ? Fixed(reduction, 1) + " % less than RVP" : "n/a");
      ok = ok && std::isfinite(reduction) && reduction >= 80.0;
    }
    std::string e_rvp, e_vpd;
    ok = significant_in("planning_time", "rvp", s23, &e_rvp) && ok;
    ok = significant_in("planning_time", "rvp_vpd", s23, &e_vpd) && ok;
    add(claims[4],
        "mean planning time per iteration at least 80 % below RVP's, and one-sided Mann-Whitney U "
        "p < 0.05 against both, in scenarios 2 and 3",
        e + "; vs RVP: " + e_rvp + "; vs RVP+VPD: " + e_vpd, ok);
  }
  {
    std::string e;
    bool ok = true;
    for (const std::string& s : s23) {
      const auto a = MeanOf(lookup, "planning_time", s, "rvp_vpd");
      const auto b = MeanOf(lookup, "planning_time", s, "rvp");
      e += (e.empty() ? "" : "; ") + scenario_short(s) + " planning " + Versus(a, b, 3) + " s";
      ok = ok && a && b && *a < *b;
    }
    for (const std::string& s : scenarios) {
      const auto a = MeanOf(lookup, "volume_accuracy_fitted", s, "rvp_vpd");
      const auto b = MeanOf(lookup, "volume_accuracy_fitted", s, "rvp");
      e += "; " + scenario_short(s) + " accuracy " + Versus(a, b, 1) + " %";
      ok = ok && a && b && *a > *b;
    }
    add(claims[5], "RVP+VPD's means: planning time below RVP's (S2, S3), accuracy above (all)", e,
        ok);
  }
  {
    std::string e;
    bool ok = true;
    for (const std::string& s : scenarios) {
      for (const std::string b : {"rvp", "rvp_vpd"}) {
        // "Not fewer": NBV-SC is not significantly below the baseline (one-sided, p >= 0.05).
        const metrics::MannWhitneyResult fewer =
            metrics::MannWhitney(detected(s, "nbvsc"), detected(s, b), metrics::Alternative::kLess);
        e += (e.empty() ? "" : "; ") + scenario_short(s) + " vs " + PlannerName(b) + ": " +
             Versus(MeanOf(lookup, "detected", s, "nbvsc"), MeanOf(lookup, "detected", s, b), 1) +
             ", p(fewer) = " + PValueText(fewer.p_value);
        ok = ok && fewer.valid && fewer.p_value >= kSignificanceLevel;
      }
    }
    add(claims[6],
        "not significantly fewer: one-sided Mann-Whitney U of NBV-SC below the baseline has "
        "p >= 0.05, in every scenario",
        e, ok);
  }
  return findings;
}

// --- Provenance ---

struct Meta {
  std::string experiment;
  std::string commit;
  bool dirty = false;
  std::string machine;
  std::string date;
  int trials = 0;
  int failed = 0;
  int pending = 0;
  double wall_time_min = 0.0;
  int jobs = 0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("experiment", &experiment);
    a->Visit("commit", &commit);
    a->Visit("dirty", &dirty);
    a->Visit("machine", &machine);
    a->Visit("date", &date);
    a->Visit("trials", &trials);
    a->Visit("failed", &failed);
    a->Visit("pending", &pending);
    a->Visit("wall_time_min", &wall_time_min);
    a->Visit("jobs", &jobs);
  }
};

Meta MakeMeta(const ExperimentResults& results) {
  Meta meta;
  meta.experiment = results.manifest.experiment;
  meta.trials = static_cast<int>(results.complete.size());
  meta.failed = static_cast<int>(results.failed.size());
  meta.pending = static_cast<int>(results.pending.size());
  std::set<std::string> commits, machines;
  for (const CompletedTrial& t : results.complete) {
    const Provenance& p = t.summary.provenance;
    commits.insert(p.git_revision.substr(0, 7));
    machines.insert(p.cpu_model);
    meta.dirty = meta.dirty || p.git_dirty;
  }
  for (const std::string& c : commits) meta.commit += (meta.commit.empty() ? "" : "+") + c;
  for (const std::string& m : machines) meta.machine += (meta.machine.empty() ? "" : "; ") + m;
  if (meta.dirty) meta.commit += " (uncommitted changes)";
  // The date of the last trial's summary when no invocation is recorded yet (a running one).
  fs::file_time_type newest = fs::file_time_type::min();
  for (const CompletedTrial& t : results.complete) {
    const fs::path p = fs::path(TrialDir(results.dir, t.spec.id)) / "summary.json";
    std::error_code error;
    const fs::file_time_type when = fs::last_write_time(p, error);
    if (!error) newest = std::max(newest, when);
  }
  if (newest != fs::file_time_type::min()) {
    const auto system = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
        newest - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
    const std::time_t time = std::chrono::system_clock::to_time_t(system);
    char text[16];
    std::tm utc{};
    gmtime_r(&time, &utc);
    std::strftime(text, sizeof(text), "%Y-%m-%d", &utc);
    meta.date = text;
  }
  for (const InvocationRecord& r : results.invocations) {
    meta.wall_time_min += r.wall_time_s / 60.0;
    meta.date = r.started_utc.substr(0, 10);
    meta.jobs = std::max(meta.jobs, r.jobs);
  }
  return meta;
}

std::string ReadmeSnippet(const Lookup& lookup, const Cells& cells, const Meta& meta,
                          const std::string& dir) {
  std::ostringstream m;
  const std::vector<std::pair<std::string, std::string>> columns = {
      {"volume_accuracy_fitted", "Volume accuracy [%]"},
      {"chamfer_r2t", "Chamfer rec.→truth [mm]"},
      {"detected_pct", "Detected fruits [%]"},
      {"planning_time", "Planning per iteration [s]"}};
  m << "| Scenario | Planner |";
  for (const auto& c : columns) m << " " << c.second << " |";
  m << "\n|---|---|";
  for (size_t i = 0; i < columns.size(); ++i) m << "---|";
  m << "\n";
  for (const std::string& scenario : cells.scenarios) {
    for (const auto& [grid, planner] : cells.rows) {
      m << "| " << ScenarioName(scenario) << " | " << RowLabel(planner, grid) << " |";
      for (const auto& c : columns) {
        const CellText t =
            FormatCell(lookup, cells, ReportMetric(c.first), {scenario, planner, grid});
        m << " " << MarkdownValue(t) << " |";
      }
      m << "\n";
    }
  }
  m << "\nMean ± SE over " << meta.trials << " trials (" << meta.experiment << ", commit "
    << meta.commit << ", " << meta.machine << ", " << meta.date << "; best per scenario in bold). "
    << "Regenerate: `./build/release/nbvsc report " << dir << "` (into " << dir << "/report).\n";
  return m.str();
}

}  // namespace

// --- Public ---

const std::vector<MetricDef>& ReportMetrics() {
  static const std::vector<MetricDef> metrics = [] {
    std::vector<MetricDef> m = {
        {"volume_accuracy_fitted", "Volume accuracy (fitted ground truth)", "%", Better::kHigher,
         1},
        {"volume_accuracy_mesh", "Volume accuracy (mesh ground truth)", "%", Better::kHigher, 1},
        {"share_at_80_fitted", "Detected fruits at >= 80 % volume accuracy", "%", Better::kHigher,
         1},
        {"chamfer_r2t", "Chamfer distance, reconstruction to truth", "mm", Better::kLower, 2},
        {"chamfer_t2r", "Chamfer distance, truth to reconstruction", "mm", Better::kLower, 2},
        {"chamfer_mean", "Chamfer distance, mean of both directions", "mm", Better::kLower, 2},
        {"center_error", "Centre error of detected fruits", "mm", Better::kLower, 1},
        {"detected", "Detected fruits", "", Better::kHigher, 1},
        {"detected_pct", "Detected fruits, share of the scenario's", "%", Better::kHigher, 1},
        {"planning_time", "Viewpoint planning time per iteration", "s", Better::kLower, 3},
        {"targeted_planning_time", "Planning time per targeted iteration (NBV-SC)", "s",
         Better::kNone, 3},
        {"accuracy_area", "Volume accuracy averaged over the plan length", "%", Better::kHigher, 1},
        {"detected_area", "Detected fruits averaged over the plan length", "", Better::kHigher, 1},
        {"precision_5mm", "Surface precision at 5 mm", "%", Better::kHigher, 1},
        {"recall_5mm", "Surface recall at 5 mm", "%", Better::kHigher, 1},
        {"joint_travel", "Joint-space path length, revolute joints", "rad", Better::kNone, 1},
        {"prismatic_travel", "Joint-space path length, prismatic joints", "m", Better::kNone, 2},
        {"views", "Views", "", Better::kNone, 1},
        {"plan_length", "Plan length used", "s", Better::kNone, 1},
        {"contacts", "Robot-plant contact events", "", Better::kNone, 1},
        {"vpd_dropped_share", "Candidates VpD dropped", "%", Better::kNone, 1},
    };
    // The F-score at every threshold (FScoreThresholdsMm: 1 to 10 mm), before precision_5mm.
    auto at = std::find_if(m.begin(), m.end(),
                           [](const MetricDef& d) { return d.name == "precision_5mm"; });
    for (int k = 1; k <= 10; ++k, ++at) {
      const std::string mm = std::to_string(k) + "mm";
      at = m.insert(at, {"f_score_" + mm, "Surface F-score at " + std::to_string(k) + " mm", "%",
                         Better::kHigher, 1});
    }
    return m;
  }();
  return metrics;
}

std::string MetricCaption(const MetricDef& metric) {
  return metric.unit.empty() ? metric.label : metric.label + " [" + metric.unit + "]";
}

const MetricDef& ReportMetric(const std::string& name) {
  for (const MetricDef& m : ReportMetrics()) {
    if (m.name == name) return m;
  }
  throw InputError("unknown report metric '" + name + "'");
}

double TrialValue(const CompletedTrial& trial, const std::string& metric) {
  const TrialSummary& s = trial.summary;
  const EvaluationMetrics& m = s.metrics;
  if (metric == "volume_accuracy_fitted") return 100.0 * OrNaN(m.mean_accuracy_fitted);
  if (metric == "volume_accuracy_mesh") return 100.0 * OrNaN(m.mean_accuracy_mesh);
  if (metric == "share_at_80_fitted") return ShareAt80(trial);
  if (metric == "chamfer_r2t") return OrNaN(m.chamfer_reconstruction_to_truth_mm);
  if (metric == "chamfer_t2r") return OrNaN(m.chamfer_truth_to_reconstruction_mm);
  if (metric == "chamfer_mean") return OrNaN(m.chamfer_mean_mm);
  if (metric == "center_error") return OrNaN(m.mean_center_error_mm);
  if (metric == "detected") return m.detected;
  if (metric == "detected_pct") return m.fruits > 0 ? 100.0 * m.detected / m.fruits : kNaN;
  if (metric == "planning_time") return OrNaN(s.timing.planning_mean_ms) / 1000.0;
  if (metric == "targeted_planning_time") {
    return OrNaN(s.timing.targeted_planning_mean_ms) / 1000.0;
  }
  if (metric == "accuracy_area") return 100.0 * StepArea(trial, "mean_accuracy_fitted");
  if (metric == "detected_area") return StepArea(trial, "detected");
  for (const char* prefix : {"f_score_", "precision_", "recall_"}) {
    const std::string p = prefix;
    if (metric.rfind(p, 0) != 0 || metric.size() < p.size() + 3) continue;
    const int k = std::stoi(metric.substr(p.size())) - 1;
    if (k < 0 || k >= 10) break;
    return MeanOverFruits(trial, [&](const FruitRecord& f) {
      return (p == "f_score_"     ? f.f_score_pct
              : p == "precision_" ? f.precision_pct
                                  : f.recall_pct)[k];
    });
  }
  if (metric == "joint_travel" || metric == "prismatic_travel") {
    // NaN for a trial whose views.csv predates the columns (every value absent).
    double sum = 0.0;
    bool any = false;
    for (const ViewRecord& v : trial.views) {
      const std::optional<double>& travel =
          metric == "joint_travel" ? v.joint_travel_rad : v.prismatic_travel_m;
      if (!travel) continue;
      sum += *travel;
      any = true;
    }
    return any ? sum : kNaN;
  }
  if (metric == "views") return s.views;
  if (metric == "plan_length") return s.plan_length_s;
  if (metric == "contacts") return s.contacts;
  if (metric == "vpd_dropped_share") {
    // Over the iterations that chose a view; NaN without VpD (RVP) or without the columns.
    double checked = 0.0, dropped = 0.0;
    for (const ViewRecord& v : trial.views) {
      checked += v.vpd_checked.value_or(0.0);
      dropped += v.vpd_dropped.value_or(0.0);
    }
    return checked > 0.0 ? 100.0 * dropped / checked : kNaN;
  }
  throw InputError("unknown report metric '" + metric + "'");
}

std::optional<double> CurveValueAt(const CompletedTrial& trial, const std::string& metric,
                                   double t_s) {
  const ViewRecord* held = nullptr;
  for (const ViewRecord& v : trial.views) {
    if (v.plan_length_s > t_s + 1e-9) break;
    held = &v;
  }
  if (held == nullptr) return std::nullopt;
  if (metric == "detected") return held->metrics.detected;
  if (metric == "mean_accuracy_fitted") return held->metrics.mean_accuracy_fitted;
  throw InputError("unknown curve metric '" + metric + "'");
}

std::vector<double> HolmAdjust(const std::vector<double>& p_values) {
  const size_t m = p_values.size();
  std::vector<size_t> order(m);
  for (size_t i = 0; i < m; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m);
  double running = 0.0;
  for (size_t k = 0; k < m; ++k) {
    const double p = std::min(1.0, static_cast<double>(m - k) * p_values[order[k]]);
    running = std::max(running, p);
    adjusted[order[k]] = running;
  }
  return adjusted;
}

ExperimentResults LoadExperimentResults(const std::string& dir) {
  ExperimentResults results;
  results.dir = dir;
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": no such folder");
  const fs::path manifest = root / "manifest.json";
  if (!fs::exists(manifest)) {
    throw InputError(dir +
                     ": not a runner output folder (no manifest.json; `nbvsc run` writes "
                     "one)");
  }
  results.manifest = config::LoadJsonFile<Manifest>(manifest.string());
  if (results.manifest.trials.empty()) throw InputError(manifest.string() + ": no trials");
  const fs::path invocations = root / "invocations.csv";
  if (fs::exists(invocations)) {
    results.invocations = config::FromCsv<InvocationRecord>(
        config::ReadTextFile(invocations.string()), invocations.string());
  }
  for (const TrialSpec& spec : results.manifest.trials) {
    const std::string trial_dir = TrialDir(dir, spec.id);
    const fs::path summary_path = fs::path(trial_dir) / "summary.json";
    if (fs::exists(summary_path)) {
      CompletedTrial t;
      t.spec = spec;
      t.summary = config::LoadJsonFile<TrialSummary>(summary_path.string());
      if (t.summary.status == "ok" && t.summary.config_hash == spec.config_hash) {
        const std::string views = (fs::path(trial_dir) / "views.csv").string();
        const std::string fruits = (fs::path(trial_dir) / "fruits.csv").string();
        // Tables of an older build may lack the newer columns (their measures are then absent).
        t.views =
            config::FromCsvAllowingAbsentColumns<ViewRecord>(config::ReadTextFile(views), views);
        t.fruits =
            config::FromCsvAllowingAbsentColumns<FruitRecord>(config::ReadTextFile(fruits), fruits);
        results.complete.push_back(std::move(t));
        continue;
      }
      if (t.summary.status == "failed" && t.summary.config_hash == spec.config_hash) {
        results.failed.push_back(spec);
        continue;
      }
    }
    const fs::path run = fs::path(trial_dir) / "run.json";
    if (fs::exists(run) && config::LoadJsonFile<RunRecord>(run.string()).status == "failed") {
      results.failed.push_back(spec);
    } else {
      results.pending.push_back(spec);
    }
  }
  return results;
}

Report MakeReport(const ExperimentResults& results, const std::vector<PaperValue>& paper) {
  Report report;
  const Cells cells = GroupCells(results);
  Lookup lookup;
  for (const auto& [id, trials] : cells.complete) {
    for (const MetricDef& metric : ReportMetrics()) {
      report.cells.push_back(MakeCellRow(id, metric.name, trials));
      lookup.cells[{metric.name, id}] = report.cells.back();
    }
    report.fruit_cells.push_back(MakeFruitCellRow(id, trials));
    lookup.fruit_cells[id] = report.fruit_cells.back();
    const std::vector<CurveRow> curves = MakeCurveRows(id, trials);
    report.curves.insert(report.curves.end(), curves.begin(), curves.end());
    for (const CompletedTrial* t : trials) {
      for (const FruitRecord& f : t->fruits) {
        if (!f.matched) continue;
        report.fruit_accuracy.push_back({id.scenario, id.planner, id.grid, t->spec.seed, f.fruit_id,
                                         f.accuracy_fitted, f.accuracy_mesh});
      }
      for (const ViewRecord& v : t->views) {
        if (v.branch == "home") continue;
        report.iterations.push_back({id.scenario, id.planner, id.grid, t->spec.seed, v.view,
                                     v.branch, v.planning_ms / 1000.0});
      }
    }
  }
  report.tests = MakeTests(cells);
  for (const TestRow& t : report.tests) {
    lookup.tests[{t.metric, t.scenario, t.grid, t.baseline}] = t;
  }
  report.paper = paper;
  if (const std::optional<SweepInfo> sweep = SweepOf(results.manifest)) {
    report.sweep = MakeSweepReport(results, *sweep, report.cells);
  }

  // Warnings: a partial experiment.
  std::set<int> sizes;
  for (const auto& [id, trials] : cells.complete) sizes.insert(static_cast<int>(trials.size()));
  if (!results.failed.empty() || !results.pending.empty()) {
    report.warnings.push_back("partial experiment: " + std::to_string(results.complete.size()) +
                              " of " + std::to_string(results.manifest.trials.size()) +
                              " trials complete (" + std::to_string(results.failed.size()) +
                              " failed, " + std::to_string(results.pending.size()) +
                              " not run); every cell states its n");
  }
  if (results.complete.empty()) report.warnings.push_back("no complete trial: nothing to report");

  const Meta meta = MakeMeta(results);
  report.meta_json = config::ToJson(meta) + "\n";
  report.findings = paper.empty() ? std::vector<FindingRow>{} : MakeFindings(lookup, cells);

  // report.md and tables.tex.
  std::string md, tex;
  md += "# Report: " + results.manifest.experiment + "\n\n";
  md += std::to_string(meta.trials) + " complete trials";
  if (meta.failed + meta.pending > 0) {
    md += " (" + std::to_string(meta.failed) + " failed, " + std::to_string(meta.pending) +
          " not run)";
  }
  md += "; commit " + meta.commit + "; " + meta.machine + "; " + meta.date;
  if (meta.wall_time_min > 0.0) {
    md += "; " + Fixed(meta.wall_time_min, 1) + " min of wall time with -j " +
          std::to_string(meta.jobs);
  }
  md += ".\n\n";
  for (const std::string& w : report.warnings) md += "> **Warning:** " + w + ".\n\n";
  md +=
      "Generated by `nbvsc report` from the trials' `summary.json`, `views.csv` and "
      "`fruits.csv`; the numbers of every table are in `cells.csv`, `fruit_cells.csv` and "
      "`tests.csv`, the curves in `curves.csv`. Definitions: docs/report.md.\n\n";
  tex += "% Generated by nbvsc report (" + results.manifest.experiment + ", commit " + meta.commit +
         "). Needs \\usepackage{booktabs}.\n\n";
  if (!report.findings.empty()) {
    md += "## The paper's claims\n\n| Claim | Test | Evidence | Verdict |\n|---|---|---|---|\n";
    for (const FindingRow& f : report.findings) {
      md += "| " + f.claim + " | " + f.test + " | " + f.evidence + " | **" + f.verdict + "** |\n";
    }
    md += "\n";
  }
  if (report.sweep) md += report.sweep->markdown;
  md += "## Tables\n\n";
  // The tables in order: a metric and its caption's note; "robust" and "f_scores" are the two
  // tables of several values per cell.
  const std::string end = "At the end of the budget.";
  const std::vector<std::pair<std::string, std::string>> tables = {
      {"volume_accuracy_fitted",
       "Against the superellipsoid fitted to each fruit's true surface (the paper's Table I), "
       "mean over the detected fruits of each trial."},
      {"volume_accuracy_mesh", "Against each fruit's exact mesh volume."},
      {"robust", ""},
      {"share_at_80_fitted",
       "Per trial: the share of its detected fruits at >= 80 % (fitted ground truth)."},
      {"chamfer_r2t",
       "Variant: reconstruction to truth (each detected fruit's TSDF surface points to its true "
       "surface; the paper's Table II), mean over the detected fruits."},
      {"chamfer_t2r", "Variant: truth to reconstruction (completeness)."},
      {"chamfer_mean", "Variant: the mean of the two directions."},
      {"detected", "Matched within 10 cm."},
      {"detected_pct", end},
      {"center_error", end},
      {"planning_time",
       "Wall time of one viewpoint-planning iteration, the mean per trial (the paper's Table "
       "III); machine-dependent."},
      {"targeted_planning_time", "NBV-SC's iterations of the targeted branch only."},
      {"accuracy_area",
       "The mean volume-accuracy curve's area over [0, budget] divided by the budget (0 before "
       "the first detection)."},
      {"detected_area", "The detected-fruit curve's area over [0, budget] divided by the budget."},
      {"f_score_5mm",
       "Of each detected fruit's TSDF surface points against its true surface: the harmonic mean "
       "of precision (its points within 5 mm of the truth) and recall (true points within 5 mm of "
       "it), mean over the detected fruits; every threshold from 1 to 10 mm in the next table "
       "and in cells.csv."},
      {"f_scores", ""},
      {"joint_travel",
       "The executed paths' length in joint space, revolute joints, over the whole trial."},
      {"prismatic_travel", "The same for the prismatic joints (the gantry scenarios)."},
      {"views", end},
      {"plan_length", "Trajectory time executed when the trial ended."},
      {"contacts", "Over the whole trial."},
  };
  for (const auto& [metric, note] : tables) {
    if (metric == "robust") {
      RobustAccuracyTable(lookup, cells, &md, &tex);
    } else if (metric == "f_scores") {
      FScoreTable(lookup, cells, &md, &tex);
    } else {
      MetricTable(lookup, cells, ReportMetric(metric), note, &md, &tex);
    }
  }
  TrialsTable(cells, &md);
  PaperTable(lookup, cells, paper, &md);
  md +=
      "## Figures\n\n`figures/curves.png` (detected fruits and mean volume accuracy over plan "
      "length; each trial held at its last view's value on a 1 s grid, mean ± SE over the "
      "trials with a value), `figures/planning_time.png` (planning time per iteration, the "
      "paper's means as markers), `figures/fruit_accuracy.png` (every detected fruit's volume "
      "accuracy). PDFs beside them.\n";
  report.markdown = md;
  report.latex = tex;
  report.readme_snippet = ReadmeSnippet(lookup, cells, meta, results.dir);
  return report;
}

std::vector<GateRow> CompareCells(const std::vector<CellRow>& reference,
                                  const std::vector<CellRow>& current,
                                  const std::vector<GateBand>& bands) {
  std::map<std::tuple<std::string, std::string, std::string, std::string>, const CellRow*> now;
  for (const CellRow& c : current) now[{c.scenario, c.planner, c.grid, c.metric}] = &c;
  std::vector<GateRow> rows;
  for (const GateBand& band : bands) {
    ReportMetric(band.metric);  // an unknown metric is an error
    for (const CellRow& ref : reference) {
      if (ref.metric != band.metric) continue;
      GateRow row;
      row.scenario = ref.scenario;
      row.planner = ref.planner;
      row.grid = ref.grid;
      row.metric = ref.metric;
      row.reference = ref.mean;
      const auto it = now.find({ref.scenario, ref.planner, ref.grid, ref.metric});
      if (it != now.end()) row.value = it->second->mean;
      row.band = std::max(band.abs, band.rel * std::abs(ref.mean.value_or(0.0)));
      bool pass = false;
      if (it == now.end()) {
        pass = false;  // the cell is gone
      } else if (!row.reference && !row.value) {
        pass = true;
      } else if (row.reference && row.value) {
        pass = std::abs(*row.value - *row.reference) <= row.band;
      }
      row.verdict = pass ? "pass" : "FAIL";
      rows.push_back(row);
    }
  }
  return rows;
}

std::vector<CellRow> LoadReferenceCells(const std::string& dir) {
  for (const fs::path& p : {fs::path(dir) / "cells.csv", fs::path(dir) / "report" / "cells.csv"}) {
    if (fs::exists(p))
      return config::FromCsv<CellRow>(config::ReadTextFile(p.string()), p.string());
  }
  return MakeReport(LoadExperimentResults(dir), {}).cells;
}

void WriteReport(const Report& report, const std::string& out_dir) {
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  WriteTextFile((dir / "cells.csv").string(), config::ToCsv(report.cells));
  WriteTextFile((dir / "fruit_cells.csv").string(), config::ToCsv(report.fruit_cells));
  WriteTextFile((dir / "curves.csv").string(), config::ToCsv(report.curves));
  WriteTextFile((dir / "fruit_accuracy.csv").string(), config::ToCsv(report.fruit_accuracy));
  WriteTextFile((dir / "iterations.csv").string(), config::ToCsv(report.iterations));
  WriteTextFile((dir / "tests.csv").string(), config::ToCsv(report.tests));
  WriteTextFile((dir / "paper.csv").string(), config::ToCsv(report.paper));
  WriteTextFile((dir / "findings.csv").string(), config::ToCsv(report.findings));
  WriteTextFile((dir / "meta.json").string(), report.meta_json);
  WriteTextFile((dir / "report.md").string(), report.markdown);
  WriteTextFile((dir / "tables.tex").string(), report.latex);
  WriteTextFile((dir / "readme_snippet.md").string(), report.readme_snippet);
  if (report.sweep) {
    WriteTextFile((dir / "sweep.json").string(), config::ToJson(report.sweep->info) + "\n");
    WriteTextFile((dir / "sweep_tests.csv").string(), config::ToCsv(report.sweep->tests));
  }
}

}  // namespace nbv::harness
