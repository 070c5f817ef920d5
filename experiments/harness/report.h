#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/config/archive.h"
#include "core/metrics/statistics.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/records.h"
#include "experiments/harness/runner.h"

// The report of an experiment (`nbvsc report`): the runner's output folder read back, aggregated
// per cell (scenario, planner, grid point), tested, and written as tables (Markdown, LaTeX, CSV)
// and as the CSV files the figures are drawn from (docs/report.md). Every number of the tables and
// figures comes from MakeReport; scripts/report-figures.py only draws its CSV files.

namespace nbv::harness {

// One complete trial read back. (Not trial.h's TrialResult, what a running trial returns: two
// classes of one name in this namespace would break the one-definition rule.)
struct CompletedTrial {
  TrialSpec spec;
  TrialSummary summary;
  std::vector<ViewRecord> views;
  std::vector<FruitRecord> fruits;
};

// A runner output folder: the manifest, its complete trials (manifest order), and the ones that
// failed or have not run.
struct ExperimentResults {
  std::string dir;
  Manifest manifest;
  std::vector<CompletedTrial> complete;
  std::vector<TrialSpec> failed;
  std::vector<TrialSpec> pending;
  std::vector<InvocationRecord> invocations;  // empty when invocations.csv is absent
};

// Reads DIR/manifest.json and every trial folder it names. A folder without a manifest, or a
// manifest without trials, is an nbv::InputError saying so; a trial file that does not read back
// is an InputError naming the file (and line and key).
ExperimentResults LoadExperimentResults(const std::string& dir);

// Which direction of a metric is better (for the bold best value and the one-sided tests).
enum class Better { kHigher, kLower, kNone };

// A per-trial measure of the report.
struct MetricDef {
  std::string name;   // the `metric` column of cells.csv
  std::string label;  // for table captions
  std::string unit;   // "%", "mm", "s", "" (a count)
  Better better = Better::kNone;
  int decimals = 1;
};
// The report's metrics, in table order (docs/report.md defines each).
const std::vector<MetricDef>& ReportMetrics();
const MetricDef& ReportMetric(const std::string& name);
// "label [unit]", or the label alone for a count.
std::string MetricCaption(const MetricDef& metric);

// The value of one metric for one trial; NaN where it is undefined (e.g. the accuracy of a trial
// that detected nothing). Curve areas integrate the trial's views as a step function (each
// view's value held until the next view, the last one until the budget) over [0, budget] and
// divide by the budget; an undefined accuracy counts as 0 there.
double TrialValue(const CompletedTrial& trial, const std::string& metric);

// The value a trial holds at plan length t_s on a curve: that of its last view at or before t_s
// (views are in plan-length order, the first at 0). metric: "detected" or
// "mean_accuracy_fitted"; nullopt where the view has none (accuracy before the first detection).
std::optional<double> CurveValueAt(const CompletedTrial& trial, const std::string& metric,
                                   double t_s);

// Holm's step-down adjustment of a family of p-values (same order as given; each <= 1).
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

// --- The report's records (its CSV files) ---

// cells.csv: one row per cell and metric, over the cell's complete trials.
struct CellRow {
  std::string scenario;
  std::string planner;
  std::string grid;  // the grid point's "key=value" joined by ";", empty without a grid
  std::string metric;
  int n = 0;           // trials with a value
  int n_excluded = 0;  // complete trials without one (NaN)
  std::optional<double> mean;
  std::optional<double> se;  // sample SD / sqrt(n); 0 for n = 1
  std::optional<double> median;
  std::optional<double> min;
  std::optional<double> max;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("metric", &metric);
    a->Visit("n", &n);
    a->Visit("n_excluded", &n_excluded);
    a->Visit("mean", &mean);
    a->Visit("se", &se);
    a->Visit("median", &median);
    a->Visit("min", &min);
    a->Visit("max", &max);
  }
};

// fruit_cells.csv: the cell's detected fruits pooled over its trials (fruits.csv at the end).
struct FruitCellRow {
  std::string scenario;
  std::string planner;
  std::string grid;
  int fruits = 0;  // detected fruits, all trials
  std::optional<double> median_accuracy_fitted_pct;
  std::optional<double> median_accuracy_mesh_pct;
  std::optional<double> share_at_80_fitted_pct;  // of the detected fruits, accuracy >= 80 %
  std::optional<double> share_at_80_mesh_pct;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("fruits", &fruits);
    a->Visit("median_accuracy_fitted_pct", &median_accuracy_fitted_pct);
    a->Visit("median_accuracy_mesh_pct", &median_accuracy_mesh_pct);
    a->Visit("share_at_80_fitted_pct", &share_at_80_fitted_pct);
    a->Visit("share_at_80_mesh_pct", &share_at_80_mesh_pct);
  }
};

// curves.csv: the mean curve of a cell on the 1 s grid, over the trials with a value there.
struct CurveRow {
  std::string scenario;
  std::string planner;
  std::string grid;
  std::string metric;  // detected / mean_accuracy_fitted
  double t_s = 0.0;
  int n = 0;
  std::optional<double> mean;
  std::optional<double> se;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("metric", &metric);
    a->Visit("t_s", &t_s);
    a->Visit("n", &n);
    a->Visit("mean", &mean);
    a->Visit("se", &se);
  }
};

// fruit_accuracy.csv: every detected fruit at the end of every complete trial.
struct FruitAccuracyRow {
  std::string scenario;
  std::string planner;
  std::string grid;
  std::uint64_t seed = 0;
  int fruit_id = 0;
  std::optional<double> accuracy_fitted;
  std::optional<double> accuracy_mesh;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("seed", &seed);
    a->Visit("fruit_id", &fruit_id);
    a->Visit("accuracy_fitted", &accuracy_fitted);
    a->Visit("accuracy_mesh", &accuracy_mesh);
  }
};

// iterations.csv: every planning iteration that led to a view (views.csv's planning_ms).
struct IterationRow {
  std::string scenario;
  std::string planner;
  std::string grid;
  std::uint64_t seed = 0;
  int view = 0;
  std::string branch;
  double planning_s = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("seed", &seed);
    a->Visit("view", &view);
    a->Visit("branch", &branch);
    a->Visit("planning_s", &planning_s);
  }
};

// tests.csv: one-sided Mann-Whitney U of the reference planner (NBV-SC) against each other
// planner, per scenario, grid point and tested metric, in the direction the metric is better;
// p_holm is Holm-adjusted over the metric's comparisons (its table).
struct TestRow {
  std::string metric;
  std::string scenario;
  std::string grid;
  std::string planner;      // the reference, "nbvsc"
  std::string baseline;     // the other planner
  std::string alternative;  // greater / less: H1 of the reference against the baseline
  int n_x = 0;
  int n_y = 0;
  double u = 0.0;
  double p = 1.0;
  double p_holm = 1.0;
  bool exact = false;
  bool significant = false;  // p < 0.05 (unadjusted, as the paper marks)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("metric", &metric);
    a->Visit("scenario", &scenario);
    a->Visit("grid", &grid);
    a->Visit("planner", &planner);
    a->Visit("baseline", &baseline);
    a->Visit("alternative", &alternative);
    a->Visit("n_x", &n_x);
    a->Visit("n_y", &n_y);
    a->Visit("u", &u);
    a->Visit("p", &p);
    a->Visit("p_holm", &p_holm);
    a->Visit("exact", &exact);
    a->Visit("significant", &significant);
  }
};

// data/paper_results.csv: a value the paper publishes, and where.
struct PaperValue {
  std::string metric;  // a ReportMetrics() name
  std::string scenario;
  std::string planner;
  double mean = 0.0;
  std::optional<double> se;
  std::string source;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("metric", &metric);
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("mean", &mean);
    a->Visit("se", &se);
    a->Visit("source", &source);
  }
};

// findings.csv: a claim of the paper checked against this experiment.
struct FindingRow {
  std::string claim;
  std::string test;      // how it is decided here
  std::string evidence;  // the numbers it was decided on
  std::string verdict;   // reproduced / not reproduced / not testable

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("claim", &claim);
    a->Visit("test", &test);
    a->Visit("evidence", &evidence);
    a->Visit("verdict", &verdict);
  }
};

// --- Sweeps: an experiment with a grid (docs/report.md, "Sweeps") ---

// One axis of the grid as the manifest gives it: the config key, its values in grid order, and
// the reference value, the default config's (the paper's setting); empty when the default is
// not one of the values (the axis then has no reference point).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  std::string reference;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("key", &key);
    a->Visit("values", &values);
    a->Visit("reference", &reference);
  }
};

// sweep.json: the axes, the reference grid point, the metrics the sweep section reports and the
// planners the grid applies to (for the heatmaps of scripts/report-figures.py).
struct SweepInfo {
  std::vector<SweepAxis> axes;
  std::string reference_grid;  // the cells.csv grid string of the reference point; "" if none
  std::vector<std::string> metrics;
  std::vector<std::string> metric_labels;   // each metric's MetricCaption, for the figures
  std::vector<std::string> grid_planners;   // planners with grid points
  std::vector<std::string> other_planners;  // planners run once per scenario and seed

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("axes", &axes);
    a->Visit("reference_grid", &reference_grid);
    a->Visit("metrics", &metrics);
    a->Visit("metric_labels", &metric_labels);
    a->Visit("grid_planners", &grid_planners);
    a->Visit("other_planners", &other_planners);
  }
};

// sweep_tests.csv: a grid point of a planner against the reference point of the same planner
// and scenario: one-sided Mann-Whitney U in the metric's better direction (H1: the grid point
// is better); p_holm over the planner's grid points for that scenario and metric. `best` marks
// the grid point with the best mean (the reference itself, with p = 1, when no other is better).
struct SweepTestRow {
  std::string metric;
  std::string scenario;
  std::string planner;
  std::string grid;
  std::string alternative;  // greater / less
  int n_x = 0;
  int n_y = 0;
  std::optional<double> mean;
  std::optional<double> reference_mean;
  double u = 0.0;
  double p = 1.0;
  double p_holm = 1.0;
  bool exact = false;
  bool significant = false;  // p < 0.05, unadjusted
  bool best = false;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("metric", &metric);
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("alternative", &alternative);
    a->Visit("n_x", &n_x);
    a->Visit("n_y", &n_y);
    a->Visit("mean", &mean);
    a->Visit("reference_mean", &reference_mean);
    a->Visit("u", &u);
    a->Visit("p", &p);
    a->Visit("p_holm", &p_holm);
    a->Visit("exact", &exact);
    a->Visit("significant", &significant);
    a->Visit("best", &best);
  }
};

// The level below which the report marks a p-value significant (unadjusted, as the paper does).
inline constexpr double kSignificanceLevel = 0.05;

// Copies a one-sided Mann-Whitney result into a test row (TestRow, SweepTestRow); significant is
// p < kSignificanceLevel.
template <typename Row>
void SetTestResult(const metrics::MannWhitneyResult& mw, Row* row) {
  row->n_x = mw.n_x;
  row->n_y = mw.n_y;
  row->u = mw.u;
  row->p = mw.p_value;
  row->exact = mw.exact;
  row->significant = mw.p_value < kSignificanceLevel;
}

// The metrics a sweep's section reports, in order.
const std::vector<std::string>& SweepMetrics();

// The grid's axes from the manifest (nullopt without a grid), each with its reference value.
std::optional<SweepInfo> SweepOf(const Manifest& manifest);

struct SweepReport {
  SweepInfo info;
  std::vector<SweepTestRow> tests;
  std::string markdown;  // the "Sweep" section of report.md
};

// The sweep section: every grid point's cells (from `cells`, the report's), the tests against the
// reference point, and the best setting per planner, scenario and metric.
SweepReport MakeSweepReport(const ExperimentResults& results, const SweepInfo& info,
                            const std::vector<CellRow>& cells);

struct Report {
  std::optional<SweepReport> sweep;  // an experiment with a grid
  std::vector<CellRow> cells;
  std::vector<FruitCellRow> fruit_cells;
  std::vector<CurveRow> curves;
  std::vector<FruitAccuracyRow> fruit_accuracy;
  std::vector<IterationRow> iterations;
  std::vector<TestRow> tests;
  std::vector<PaperValue> paper;
  std::vector<FindingRow> findings;
  std::vector<std::string> warnings;  // e.g. a partial experiment
  std::string markdown;               // report.md
  std::string latex;                  // tables.tex
  std::string readme_snippet;         // the README's results table
  std::string meta_json;              // meta.json: provenance for the figures' footers
};

// Aggregates, tests and formats. `paper` may be empty (no side-by-side columns, no findings).
Report MakeReport(const ExperimentResults& results, const std::vector<PaperValue>& paper);

// One cell and metric of a regression comparison (`nbvsc report --compare`).
struct GateRow {
  std::string scenario;
  std::string planner;
  std::string grid;
  std::string metric;
  std::optional<double> reference;  // the reference's cell mean
  std::optional<double> value;      // the new run's
  double band = 0.0;                // max(abs, rel * |reference|)
  std::string verdict;              // pass / FAIL (outside the band, or a cell or value missing)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("grid", &grid);
    a->Visit("metric", &metric);
    a->Visit("reference", &reference);
    a->Visit("value", &value);
    a->Visit("band", &band);
    a->Visit("verdict", &verdict);
  }
};

// Every reference cell of every banded metric against the new run's: a cell passes when both
// have a mean and they differ by at most the band, or when neither has one (no fruit detected
// in either). A band naming an unknown metric is an InputError.
std::vector<GateRow> CompareCells(const std::vector<CellRow>& reference,
                                  const std::vector<CellRow>& current,
                                  const std::vector<GateBand>& bands);

// The cells of a reference for CompareCells: DIR/cells.csv of a report folder, else
// DIR/report/cells.csv, else the aggregate of DIR as a runner output folder.
std::vector<CellRow> LoadReferenceCells(const std::string& dir);

// Writes the report's files into out_dir (created): report.md, tables.tex, cells.csv,
// fruit_cells.csv, curves.csv, fruit_accuracy.csv, iterations.csv, tests.csv, paper.csv,
// findings.csv, meta.json, readme_snippet.md. Each file is written whole or not at all.
void WriteReport(const Report& report, const std::string& out_dir);

}  // namespace nbv::harness
