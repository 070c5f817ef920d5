#include "experiments/harness/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/commands.h"
#include "experiments/harness/runner.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

// A hand-made trial: its final metrics, its views (plan length, detected, accuracy) and its fruits'
// accuracies (all detected).
struct FakeTrial {
  std::string scenario;
  std::string planner;
  std::uint64_t seed = 0;
  double accuracy = 0.0;  // final mean accuracy, a fraction
  double chamfer_mm = 0.0;
  int detected = 0;
  double planning_ms = 0.0;
  std::vector<std::tuple<double, int, std::optional<double>>> views;  // t, detected, accuracy
  std::vector<double> fruit_accuracies;
  std::vector<std::string> grid;  // the grid point's "key=value" (a sweep)
  int vpd_checked = 0;            // per view after the home view (not written when 0)
  int vpd_dropped = 0;
};

TrialSpec SpecOf(const FakeTrial& f, int index) {
  TrialSpec spec;
  spec.index = index;
  spec.id = f.scenario + "_" + f.planner + "_s" + std::to_string(f.seed);
  spec.scenario = f.scenario;
  spec.scenario_path = "scenarios/" + f.scenario + ".yaml";
  spec.planner = f.planner;
  spec.seed = f.seed;
  spec.budget_s = 10.0;
  spec.config_hash = "hash" + std::to_string(index);
  spec.grid = f.grid;
  spec.overrides = f.grid;
  for (const std::string& g : f.grid) spec.id += "_" + g;
  return spec;
}

// Writes the trials into a runner layout; `written` of them get their files (the rest are "not
// run").
std::string WriteExperiment(const std::vector<FakeTrial>& trials, size_t written) {
  const std::string dir = testing::MakeTempDir("report");
  Manifest manifest;
  manifest.experiment = "synthetic";
  for (size_t i = 0; i < trials.size(); ++i) {
    manifest.trials.push_back(SpecOf(trials[i], static_cast<int>(i)));
  }
  WriteTextFile(dir + "/manifest.json", config::ToJson(manifest));
  for (size_t i = 0; i < written; ++i) {
    const FakeTrial& f = trials[i];
    const TrialSpec& spec = manifest.trials[i];
    const std::string trial_dir = TrialDir(dir, spec.id);
    fs::create_directories(trial_dir);
    std::vector<ViewRecord> views;
    for (const auto& [t, detected, accuracy] : f.views) {
      ViewRecord v;
      v.view = static_cast<int>(views.size());
      v.plan_length_s = t;
      v.branch = views.empty() ? "home" : "targeted";
      v.planning_ms = f.planning_ms;
      v.metrics.detected = detected;
      v.metrics.fruits = 10;
      v.metrics.mean_accuracy_fitted = accuracy;
      if (!views.empty() && f.vpd_checked > 0) {
        v.vpd_checked = f.vpd_checked;
        v.vpd_dropped = f.vpd_dropped;
      }
      views.push_back(v);
    }
    std::vector<FruitRecord> fruits;
    for (size_t k = 0; k < f.fruit_accuracies.size(); ++k) {
      FruitRecord r;
      r.fruit_id = static_cast<int>(k);
      r.matched = true;
      r.accuracy_fitted = f.fruit_accuracies[k];
      r.accuracy_mesh = f.fruit_accuracies[k];
      fruits.push_back(r);
    }
    TrialSummary s;
    s.trial_id = spec.id;
    s.config_hash = spec.config_hash;
    s.scenario = f.scenario;
    s.planner = f.planner;
    s.seed = f.seed;
    s.views = static_cast<int>(views.size());
    s.metrics.detected = f.detected;
    s.metrics.fruits = 10;
    s.metrics.mean_accuracy_fitted = f.accuracy;
    s.metrics.mean_accuracy_mesh = f.accuracy;
    s.metrics.chamfer_reconstruction_to_truth_mm = f.chamfer_mm;
    s.timing.planning_mean_ms = f.planning_ms;
    WriteTextFile(trial_dir + "/views.csv", config::ToCsv(views));
    WriteTextFile(trial_dir + "/fruits.csv", config::ToCsv(fruits));
    WriteTextFile(trial_dir + "/summary.json", config::ToJson(s));
  }
  return dir;
}

// Scenario s1 with four trials of each of nbvsc and rvp: accuracies 80, 85, 90, 70 % against 60,
// 65, 72, 75 %; Chamfer 5, 6, 7, 5.5 mm against 6.5, 8, 9, 7.5 mm.
std::vector<FakeTrial> TwoCells() {
  const std::vector<double> acc_x = {0.80, 0.85, 0.90, 0.70}, acc_y = {0.60, 0.65, 0.72, 0.75};
  const std::vector<double> ch_x = {5.0, 6.0, 7.0, 5.5}, ch_y = {6.5, 8.0, 9.0, 7.5};
  std::vector<FakeTrial> trials;
  for (int seed = 0; seed < 4; ++seed) {
    for (const std::string planner : {"nbvsc", "rvp"}) {
      FakeTrial f;
      f.scenario = "scenario1";
      f.planner = planner;
      f.seed = static_cast<std::uint64_t>(seed);
      const bool x = planner == "nbvsc";
      f.accuracy = (x ? acc_x : acc_y)[seed];
      f.chamfer_mm = (x ? ch_x : ch_y)[seed];
      f.detected = x ? 5 + seed : 4;
      f.planning_ms = x ? 100.0 : 1000.0;
      // Home at 0 s with nothing detected, a detection at 2.5 s, another at 6 s.
      f.views = {{0.0, 0, std::nullopt},
                 {2.5, 1, x ? 0.5 : 0.4},
                 {6.0, 2 + seed, (x ? acc_x : acc_y)[seed]}};
      f.fruit_accuracies = {(x ? acc_x : acc_y)[seed], x ? 0.9 : -3.0};
      trials.push_back(f);
    }
  }
  return trials;
}

const CellRow& FindCell(const Report& r, const std::string& planner, const std::string& metric) {
  for (const CellRow& c : r.cells) {
    if (c.planner == planner && c.metric == metric) return c;
  }
  throw std::runtime_error("no cell " + planner + " " + metric);
}

const TestRow& FindTest(const Report& r, const std::string& metric) {
  for (const TestRow& t : r.tests) {
    if (t.metric == metric && t.baseline == "rvp") return t;
  }
  throw std::runtime_error("no test " + metric);
}

std::optional<double> CurveAt(const Report& r, const std::string& planner,
                              const std::string& metric, double t, int* n = nullptr) {
  for (const CurveRow& c : r.curves) {
    if (c.planner == planner && c.metric == metric && c.t_s == t) {
      if (n != nullptr) *n = c.n;
      return c.mean;
    }
  }
  throw std::runtime_error("no curve point");
}

TEST(ReportTest, CellMeanStandardErrorAndMedian) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  const CellRow& c = FindCell(r, "nbvsc", "volume_accuracy_fitted");
  EXPECT_EQ(c.n, 4);
  // numpy: mean([80, 85, 90, 70]) = 81.25, std(ddof=1) / sqrt(4) = 4.2695628191498, median 82.5.
  EXPECT_NEAR(*c.mean, 81.25, 1e-9);
  EXPECT_NEAR(*c.se, 4.269562819149833, 1e-9);
  EXPECT_NEAR(*c.median, 82.5, 1e-9);
  EXPECT_NEAR(*c.min, 70.0, 1e-9);
  EXPECT_NEAR(*c.max, 90.0, 1e-9);
  EXPECT_NEAR(*FindCell(r, "rvp", "planning_time").mean, 1.0, 1e-12) << "1000 ms per iteration";
  EXPECT_NEAR(*FindCell(r, "nbvsc", "detected").mean, 6.5, 1e-12) << "5, 6, 7, 8";
}

TEST(ReportTest, OneSidedMannWhitneyMatchesScipy) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  // scipy 1.10.1: mannwhitneyu([80, 85, 90, 70], [60, 65, 72, 75], alternative='greater',
  // method='exact') -> statistic 14.0, pvalue 0.05714285714285714.
  const TestRow& acc = FindTest(r, "volume_accuracy_fitted");
  EXPECT_EQ(acc.alternative, "greater");
  EXPECT_DOUBLE_EQ(acc.u, 14.0);
  EXPECT_NEAR(acc.p, 0.05714285714285714, 1e-12);
  EXPECT_TRUE(acc.exact);
  EXPECT_FALSE(acc.significant);
  // scipy 1.10.1: mannwhitneyu([5, 6, 7, 5.5], [6.5, 8, 9, 7.5], alternative='less',
  // method='exact') -> statistic 1.0, pvalue 0.02857142857142857.
  const TestRow& chamfer = FindTest(r, "chamfer_r2t");
  EXPECT_EQ(chamfer.alternative, "less") << "a lower Chamfer distance is better";
  EXPECT_DOUBLE_EQ(chamfer.u, 1.0);
  EXPECT_NEAR(chamfer.p, 0.02857142857142857, 1e-12);
  EXPECT_TRUE(chamfer.significant);
  EXPECT_DOUBLE_EQ(chamfer.p_holm, chamfer.p) << "a family of one comparison";
}

TEST(ReportTest, HolmAdjustment) {
  // By hand: sorted 0.01, 0.03, 0.04 -> 3 * 0.01 = 0.03, max(0.03, 2 * 0.03) = 0.06,
  // max(0.06, 1 * 0.04) = 0.06; then back in the given order.
  const std::vector<double> adjusted = HolmAdjust({0.01, 0.04, 0.03});
  ASSERT_EQ(adjusted.size(), 3u);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-12);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-12);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-12);
  EXPECT_DOUBLE_EQ(HolmAdjust({0.6, 0.7})[1], 1.0) << "capped at 1";
}

TEST(ReportTest, CurvesHoldTheLastViewOnTheGrid) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  int n = -1;
  // 0 s: the home view, nothing detected, no accuracy in any trial.
  EXPECT_NEAR(*CurveAt(r, "nbvsc", "detected", 0.0), 0.0, 1e-12);
  EXPECT_FALSE(CurveAt(r, "nbvsc", "mean_accuracy_fitted", 2.0, &n).has_value());
  EXPECT_EQ(n, 0) << "before the first detection no trial has an accuracy";
  // 3 s: the 2.5 s view is held: one fruit at 50 % in every trial.
  EXPECT_NEAR(*CurveAt(r, "nbvsc", "detected", 3.0), 1.0, 1e-12);
  EXPECT_NEAR(*CurveAt(r, "nbvsc", "mean_accuracy_fitted", 3.0, &n), 0.5, 1e-12);
  EXPECT_EQ(n, 4);
  // 6 s and 10 s: the last view: detected 2 + seed (mean 3.5), accuracy as at the end.
  EXPECT_NEAR(*CurveAt(r, "nbvsc", "detected", 6.0), 3.5, 1e-12);
  EXPECT_NEAR(*CurveAt(r, "nbvsc", "mean_accuracy_fitted", 10.0), 0.8125, 1e-12);
}

TEST(ReportTest, CurveAreasIntegrateTheSteps) {
  const std::vector<FakeTrial> trials = TwoCells();
  const ExperimentResults results = LoadExperimentResults(WriteExperiment(trials, 1));
  ASSERT_EQ(results.complete.size(), 1u);
  const CompletedTrial& t = results.complete[0];  // nbvsc, seed 0
  // Detected: 0 on [0, 2.5), 1 on [2.5, 6), 2 on [6, 10]: (0 + 3.5 + 8) / 10.
  EXPECT_NEAR(TrialValue(t, "detected_area"), 1.15, 1e-12);
  // Accuracy (undefined = 0): 0.5 on [2.5, 6), 0.8 on [6, 10]: (1.75 + 3.2) / 10, in percent.
  EXPECT_NEAR(TrialValue(t, "accuracy_area"), 49.5, 1e-9);
}

TEST(ReportTest, RobustAccuracyPoolsTheDetectedFruits) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  for (const FruitCellRow& c : r.fruit_cells) {
    if (c.planner != "rvp") continue;
    // RVP's fruits: 60, 65, 72, 75 % and four runaway fits at -300 %.
    EXPECT_EQ(c.fruits, 8);
    EXPECT_NEAR(*c.median_accuracy_fitted_pct, 0.5 * (-300.0 + 60.0), 1e-9);
    EXPECT_NEAR(*c.share_at_80_fitted_pct, 0.0, 1e-12);
    return;
  }
  FAIL() << "no RVP fruit cell";
}

TEST(ReportTest, APartialExperimentStatesItsN) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, 5)), {});
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("5 of 8 trials complete"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(FindCell(r, "nbvsc", "volume_accuracy_fitted").n, 3) << "seeds 0, 1, 2";
  EXPECT_EQ(FindCell(r, "rvp", "volume_accuracy_fitted").n, 2) << "seeds 0, 1";
  EXPECT_NE(r.markdown.find("(3)"), std::string::npos) << "the tables give each cell's n";
  EXPECT_NE(r.markdown.find("Warning"), std::string::npos);
}

TEST(ReportTest, AFolderWithoutAManifestIsAClearError) {
  const std::string dir = testing::MakeTempDir("report_foreign");
  std::ofstream(dir + "/notes.txt") << "not an experiment";
  try {
    LoadExperimentResults(dir);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no manifest.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadExperimentResults(dir + "/missing"), InputError);
}

TEST(ReportTest, TheTablesMarkTheBestMeanAndTheSignificantTest) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  EXPECT_NE(r.markdown.find("**81.2** ± 4.3 (4)"), std::string::npos)
      << "NBV-SC's accuracy is the best, in bold, with its SE and n";
  EXPECT_NE(r.markdown.find("0.029*"), std::string::npos) << "the Chamfer test, p < 0.05";
  EXPECT_NE(r.latex.find("$\\mathbf{81.2} \\pm 4.3$"), std::string::npos);
  EXPECT_NE(r.latex.find("\\toprule"), std::string::npos) << "booktabs";
}

TEST(ReportTest, TheLatexHasNoUnescapedSpecialCharacters) {
  // A bare % would comment out the rest of a caption line, a bare & or _ break the table.
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  std::istringstream in(r.latex);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.rfind("%", 0) == 0) continue;  // a comment line of ours
    for (size_t i = 0; i < line.size(); ++i) {
      if (line[i] != '%' && line[i] != '_' && line[i] != '#') continue;
      EXPECT_TRUE(i > 0 && line[i - 1] == '\\') << "line " << line_number << ": " << line;
    }
  }
  EXPECT_NE(r.latex.find("$\\geq$ 80 \\%"), std::string::npos) << "'>= 80 %' as math";
}

TEST(ReportTest, WritesEveryFile) {
  const std::vector<FakeTrial> trials = TwoCells();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  const std::string out = testing::MakeTempDir("report_out") + "/report";
  WriteReport(r, out);
  for (const char* name : {"report.md", "tables.tex", "cells.csv", "fruit_cells.csv", "curves.csv",
                           "fruit_accuracy.csv", "iterations.csv", "tests.csv", "paper.csv",
                           "findings.csv", "meta.json", "readme_snippet.md"}) {
    EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
  }
  // The curves read back as written.
  const std::string curves = out + "/curves.csv";
  const std::vector<CurveRow> rows = config::FromCsv<CurveRow>(testing::ReadText(curves), curves);
  EXPECT_EQ(rows.size(), r.curves.size());
}

TEST(ReportTest, TheCommandWritesTheReportAndTheFigures) {
  const std::vector<FakeTrial> trials = TwoCells();
  const std::string dir = WriteExperiment(trials, trials.size());
  std::ostringstream out, err;
  const int code = RunCli({"report", dir, "--paper", "data/paper_results.csv"}, out, err);
  ASSERT_EQ(code, 0) << err.str();
  for (const char* name : {"report.md", "cells.csv", "figures/curves.png", "figures/curves.pdf",
                           "figures/planning_time.png", "figures/fruit_accuracy.png"}) {
    EXPECT_TRUE(fs::exists(dir + "/report/" + name)) << name << "\n" << err.str();
  }
  const std::string md = testing::ReadText(dir + "/report/report.md");
  EXPECT_NE(md.find("not testable"), std::string::npos)
      << "without RVP+VPD the paper's claims cannot be decided";
}

TEST(ReportTest, TheCommandRejectsAFolderThatIsNoExperiment) {
  const std::string dir = testing::MakeTempDir("report_cli_foreign");
  std::ostringstream out, err;
  EXPECT_EQ(RunCli({"report", dir, "--no-figures"}, out, err), 2);
  EXPECT_NE(err.str().find("no manifest.json"), std::string::npos) << err.str();
}

// A one-trial experiment of scenario 1 with a gate; `extra` adds experiment keys.
std::string WriteGateExperiment(const std::string& dir, const std::string& name,
                                const std::string& extra) {
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\nscenarios: [" << NBV_SOURCE_DIR
                      << "/scenarios/scenario1.yaml]\nplanners: [nbvsc]\nseeds: [0]\n"
                      << "gate:\n  - {metric: detected, abs: 0.5}\n"
                      << "  - {metric: views, rel: 0.1}\n"
                      << extra;
  return path;
}

std::string RunGateExperiment(const std::string& experiment, const std::string& out) {
  RunnerOptions options;
  options.experiment_path = experiment;
  options.out_dir = out;
  options.jobs = 2;
  options.executable = NBVSC_BINARY;
  std::ostringstream sink;
  EXPECT_EQ(RunExperiment(options, sink, sink), 0) << sink.str();
  return out;
}

TEST(ReportTest, TheGateFailsADegradedRunAndPassesAnUnchangedOne) {
  // The reference: 8 s of plan length. The degraded run: the same trial cut to 3 s, which
  // executes fewer views and detects fewer fruits than the bands allow.
  const std::string dir = testing::MakeTempDir("report_gate");
  const std::string reference = RunGateExperiment(
      WriteGateExperiment(dir, "gate", "budget_s: 8\noverrides: [write_ply=false]\n"),
      dir + "/reference");
  const std::string degraded = RunGateExperiment(
      WriteGateExperiment(dir, "gate", "budget_s: 3\noverrides: [write_ply=false]\n"),
      dir + "/degraded");
  std::ostringstream out, err;
  EXPECT_EQ(RunCli({"report", "--compare", reference, degraded}, out, err), 1)
      << out.str() << err.str();
  EXPECT_NE(out.str().find("FAIL"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("gate FAILED"), std::string::npos) << out.str();

  std::ostringstream out2, err2;
  EXPECT_EQ(RunCli({"report", "--compare", reference, reference}, out2, err2), 0)
      << out2.str() << err2.str();
  EXPECT_NE(out2.str().find("2 of 2 within their bands; gate passed"), std::string::npos)
      << out2.str();
}

TEST(ReportTest, TheGateNeedsBandsInTheExperimentFile) {
  const std::vector<FakeTrial> trials = TwoCells();
  const std::string dir = WriteExperiment(trials, trials.size());
  std::ostringstream out, err;
  EXPECT_EQ(RunCli({"report", "--compare", dir, dir}, out, err), 2);
  EXPECT_NE(err.str().find("experiment.yaml"), std::string::npos) << err.str();
}

TEST(ReportTest, CompareCellsAppliesTheLargerOfTheTwoBands) {
  CellRow ref;
  ref.scenario = "s";
  ref.planner = "p";
  ref.metric = "views";
  ref.mean = 100.0;
  CellRow now = ref;
  now.mean = 108.0;
  // max(abs 5, rel 0.1 * 100 = 10) = 10: 8 is within.
  std::vector<GateRow> rows = CompareCells({ref}, {now}, {{"views", 5.0, 0.1}});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].band, 10.0);
  EXPECT_EQ(rows[0].verdict, "pass");
  now.mean = 111.0;
  EXPECT_EQ(CompareCells({ref}, {now}, {{"views", 5.0, 0.1}})[0].verdict, "FAIL");
  EXPECT_EQ(CompareCells({ref}, {}, {{"views", 5.0, 0.1}})[0].verdict, "FAIL")
      << "a reference cell the new run lacks fails";
  EXPECT_THROW(CompareCells({ref}, {now}, {{"no_such_metric", 1.0, 0.0}}), InputError);
}

// --- Sweeps ---

// Scenario 1, one axis planner.vpd.min_vpd over 0, 0.1 (the default) and 0.3 for nbvsc and
// rvp_vpd, and rvp once; four seeds. NBV-SC's accuracy is TwoCells' 80, 85, 90, 70 % at min_vpd
// 0, 60, 65, 72, 75 % at 0.1 and 50 % at 0.3; RVP+VPD's is 70 % everywhere.
std::vector<FakeTrial> SweepTrials() {
  const std::vector<double> at_0 = {0.80, 0.85, 0.90, 0.70}, at_01 = {0.60, 0.65, 0.72, 0.75};
  std::vector<FakeTrial> trials;
  for (int seed = 0; seed < 4; ++seed) {
    for (const std::string planner : {"nbvsc", "rvp", "rvp_vpd"}) {
      for (const std::string value : {"0", "0.1", "0.3"}) {
        if (planner == "rvp" && value != "0") continue;
        FakeTrial f;
        f.scenario = "scenario1";
        f.planner = planner;
        f.seed = static_cast<std::uint64_t>(seed);
        if (planner != "rvp") f.grid = {"planner.vpd.min_vpd=" + value};
        const double accuracy = planner != "nbvsc" ? 0.70
                                : value == "0"     ? at_0[seed]
                                : value == "0.1"   ? at_01[seed]
                                                   : 0.50;
        f.accuracy = accuracy;
        f.chamfer_mm = 5.0;
        f.detected = 4;
        f.planning_ms = 100.0;
        f.views = {{0.0, 0, std::nullopt}, {5.0, 4, accuracy}};
        f.fruit_accuracies = {accuracy};
        if (planner != "rvp") {
          f.vpd_checked = 100;
          f.vpd_dropped = value == "0" ? 0 : value == "0.1" ? 25 : 80;
        }
        trials.push_back(f);
      }
    }
  }
  return trials;
}

const SweepTestRow& FindSweepTest(const Report& r, const std::string& metric,
                                  const std::string& planner, const std::string& grid) {
  for (const SweepTestRow& t : r.sweep->tests) {
    if (t.metric == metric && t.planner == planner && t.grid == grid) return t;
  }
  throw std::runtime_error("no sweep test " + metric + " " + planner + " " + grid);
}

TEST(SweepReportTest, TheAxesAndThePapersSettingComeFromTheManifestAndTheDefaults) {
  const std::vector<FakeTrial> trials = SweepTrials();
  const ExperimentResults results = LoadExperimentResults(WriteExperiment(trials, trials.size()));
  const std::optional<SweepInfo> info = SweepOf(results.manifest);
  ASSERT_TRUE(info.has_value());
  ASSERT_EQ(info->axes.size(), 1u);
  EXPECT_EQ(info->axes[0].key, "planner.vpd.min_vpd");
  EXPECT_EQ(info->axes[0].values, (std::vector<std::string>{"0", "0.1", "0.3"}));
  EXPECT_EQ(info->axes[0].reference, "0.1") << "the default min_vpd, written 0.1 on the grid";
  EXPECT_EQ(info->reference_grid, "planner.vpd.min_vpd=0.1");
  EXPECT_EQ(info->grid_planners, (std::vector<std::string>{"nbvsc", "rvp_vpd"}));
  EXPECT_EQ(info->other_planners, (std::vector<std::string>{"rvp"}));
  EXPECT_FALSE(SweepOf(LoadExperimentResults(WriteExperiment(TwoCells(), 8)).manifest))
      << "an experiment without a grid is no sweep";
}

TEST(SweepReportTest, EachGridPointIsTestedAgainstThePapersSetting) {
  const std::vector<FakeTrial> trials = SweepTrials();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  ASSERT_TRUE(r.sweep.has_value());
  // scipy 1.10.1: mannwhitneyu([80, 85, 90, 70], [60, 65, 72, 75], alternative='greater',
  // method='exact') -> statistic 14.0, pvalue 0.05714285714285714.
  const SweepTestRow& at_0 =
      FindSweepTest(r, "volume_accuracy_fitted", "nbvsc", "planner.vpd.min_vpd=0");
  EXPECT_EQ(at_0.alternative, "greater");
  EXPECT_DOUBLE_EQ(at_0.u, 14.0);
  EXPECT_NEAR(at_0.p, 0.05714285714285714, 1e-12);
  // Holm over the two other grid points: 2 * 0.0571 (the 0.3 point has p = 1).
  EXPECT_NEAR(at_0.p_holm, 2 * 0.05714285714285714, 1e-12);
  EXPECT_TRUE(at_0.best) << "the highest mean accuracy";
  EXPECT_NEAR(*at_0.mean, 81.25, 1e-9);
  EXPECT_NEAR(*at_0.reference_mean, 68.0, 1e-9);
  // scipy 1.10.1: mannwhitneyu([50] * 4, [60, 65, 72, 75], alternative='greater',
  // method='exact') -> statistic 0.0, pvalue 1.0.
  EXPECT_NEAR(FindSweepTest(r, "volume_accuracy_fitted", "nbvsc", "planner.vpd.min_vpd=0.3").p, 1.0,
              1e-12);
  // RVP+VPD is 70 % at every grid point: no point beats the paper's, which stays the best.
  EXPECT_TRUE(FindSweepTest(r, "volume_accuracy_fitted", "rvp_vpd", "planner.vpd.min_vpd=0.1").best)
      << "ties keep the paper's setting";
  EXPECT_NE(r.sweep->markdown.find("| Scenario 1 | NBV-SC | Volume accuracy (fitted ground truth) "
                                   "[%] | 68.0 ± 3.4 (4) | min_vpd 0 | 81.2 ± 4.3 (4) | 0.057 "
                                   "(0.114) |"),
            std::string::npos)
      << r.sweep->markdown;
  EXPECT_NE(r.sweep->markdown.find("| 0.1 *paper* |"), std::string::npos) << r.sweep->markdown;
  EXPECT_NE(r.sweep->markdown.find("RVP, without the grid: 70.0 ± 0.0 (4)."), std::string::npos)
      << r.sweep->markdown;
}

TEST(SweepReportTest, TheShareVpdDroppedSumsTheViewsAndIsAbsentForRvp) {
  const std::vector<FakeTrial> trials = SweepTrials();
  const ExperimentResults results = LoadExperimentResults(WriteExperiment(trials, trials.size()));
  for (const CompletedTrial& t : results.complete) {
    const double share = TrialValue(t, "vpd_dropped_share");
    if (t.spec.planner == "rvp") {
      EXPECT_TRUE(std::isnan(share)) << "RVP has no VpD";
    } else if (t.spec.grid[0] == "planner.vpd.min_vpd=0.3") {
      EXPECT_NEAR(share, 80.0, 1e-12) << "80 of 100 checked";
    } else if (t.spec.grid[0] == "planner.vpd.min_vpd=0.1") {
      EXPECT_NEAR(share, 25.0, 1e-12) << "25 of 100 checked";
    } else {
      EXPECT_NEAR(share, 0.0, 1e-12) << "none of 100 checked";
    }
  }
}

TEST(SweepReportTest, TablesListOnlyThePlannerAndGridPairsOfTheManifest) {
  const std::vector<FakeTrial> trials = SweepTrials();
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  const size_t start = r.markdown.find("## Tables");
  ASSERT_NE(start, std::string::npos);
  const std::string tables = r.markdown.substr(start);
  EXPECT_EQ(tables.find("| RVP [planner.vpd"), std::string::npos)
      << "RVP ran without the grid: no row per grid point";
  EXPECT_EQ(tables.find("| NBV-SC |"), std::string::npos)
      << "NBV-SC ran only at grid points: no row without one";
  EXPECT_NE(tables.find("| RVP |"), std::string::npos);
  EXPECT_NE(tables.find("| NBV-SC [planner.vpd.min_vpd=0.3] |"), std::string::npos);
}

TEST(SweepReportTest, WithoutThePapersSettingOnTheGridNothingIsTested) {
  std::vector<FakeTrial> trials = SweepTrials();
  trials.erase(std::remove_if(trials.begin(), trials.end(),
                              [](const FakeTrial& f) {
                                return !f.grid.empty() && f.grid[0] == "planner.vpd.min_vpd=0.1";
                              }),
               trials.end());
  const Report r = MakeReport(LoadExperimentResults(WriteExperiment(trials, trials.size())), {});
  ASSERT_TRUE(r.sweep.has_value());
  EXPECT_EQ(r.sweep->info.reference_grid, "");
  EXPECT_TRUE(r.sweep->tests.empty());
  EXPECT_NE(r.sweep->markdown.find("not a grid point"), std::string::npos) << r.sweep->markdown;
}

TEST(SweepReportTest, TheCommandWritesTheSweepFilesAndHeatmaps) {
  const std::vector<FakeTrial> trials = SweepTrials();
  const std::string dir = WriteExperiment(trials, trials.size());
  std::ostringstream out, err;
  ASSERT_EQ(RunCli({"report", dir, "--paper", "none"}, out, err), 0) << err.str();
  for (const char* name :
       {"sweep.json", "sweep_tests.csv", "figures/sweep_volume_accuracy_fitted.png",
        "figures/sweep_vpd_dropped_share.png", "figures/curves.png"}) {
    EXPECT_TRUE(fs::exists(dir + "/report/" + name)) << name << "\n" << err.str();
  }
  const std::string tests = dir + "/report/sweep_tests.csv";
  EXPECT_FALSE(config::FromCsv<SweepTestRow>(testing::ReadText(tests), tests).empty());
}

}  // namespace
}  // namespace nbv::harness
