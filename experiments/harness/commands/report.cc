#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "core/config/yaml_archive.h"
#include "experiments/harness/commands/cli_options.h"
#include "experiments/harness/format.h"
#include "experiments/harness/report.h"

// nbvsc report: an experiment's tables, statistics and figures.

namespace nbv::harness::cli {
namespace {

const char* kReportHelp =
    "Usage: nbvsc report DIR [--out REPORT_DIR] [--paper FILE] [--no-figures]\n"
    "                    [--python EXE] [--readme-snippet]\n"
    "       nbvsc report --compare REFERENCE DIR\n"
    "\n"
    "Reads a runner output folder (`nbvsc run`, complete or partial) and writes its report into\n"
    "REPORT_DIR (default DIR/report): report.md (the paper's claims checked, every table with\n"
    "its one-sided Mann-Whitney tests, the paper's values beside ours), tables.tex (booktabs),\n"
    "the CSV files every number comes from (cells, fruit_cells, curves, fruit_accuracy,\n"
    "iterations, tests, paper, findings), meta.json, readme_snippet.md, and figures/ (PNG and\n"
    "PDF, drawn by scripts/report-figures.py from those CSV files). A partial experiment is\n"
    "reported with each cell's n and a warning. An experiment with a grid (a sweep) also gets\n"
    "a section \"Sweep\" (every grid point, each tested against the paper's setting, the best\n"
    "setting per planner), sweep.json, sweep_tests.csv and heatmaps over each pair of axes.\n"
    "Definitions: docs/report.md.\n"
    "Options:\n"
    "  --out DIR          the report's folder (created)\n"
    "  --paper FILE       the paper's published values (default data/paper_results.csv;\n"
    "                     `none` leaves out the comparison and the findings)\n"
    "  --no-figures       tables and CSV files only\n"
    "  --python EXE       the Python that draws the figures (default /usr/bin/python3, the\n"
    "                     Debian one with python3-matplotlib)\n"
    "  --figures-script F the drawing script (default scripts/report-figures.py)\n"
    "  --readme-snippet   also print the README's results table\n"
    "  --compare REF      the regression gate: compare DIR (a runner output folder) with REF\n"
    "                     (a report folder, or a runner output folder) cell by cell for every\n"
    "                     metric that DIR's experiment file bands (its `gate:` list); prints\n"
    "                     each reference, new value, band and verdict, writes nothing, and\n"
    "                     exits 1 when one leaves its band (docs/report.md)\n";

}  // namespace

namespace {

// The regression gate: DIR against REFERENCE, with DIR's experiment file's bands.
int Compare(const std::string& reference, const std::string& dir, std::ostream& out) {
  const std::string experiment = (std::filesystem::path(dir) / "experiment.yaml").string();
  if (!std::filesystem::exists(experiment)) {
    throw UsageError(dir + ": no experiment.yaml (--compare needs a runner output folder)");
  }
  const std::vector<GateBand> bands = config::LoadYamlFile<ExperimentConfig>(experiment).gate;
  if (bands.empty()) throw UsageError(experiment + ": declares no gate bands (gate:)");
  const std::vector<CellRow> current = MakeReport(LoadExperimentResults(dir), {}).cells;
  const std::vector<GateRow> rows = CompareCells(LoadReferenceCells(reference), current, bands);
  auto text = [](const std::optional<double>& v) { return v ? Fixed(*v, 3) : std::string("n/a"); };
  int failed = 0;
  out << "| metric | scenario | planner | reference | new | band | verdict |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const GateRow& r : rows) {
    failed += r.verdict != "pass";
    out << "| " << r.metric << " | " << r.scenario << " | " << r.planner
        << (r.grid.empty() ? "" : " [" + r.grid + "]") << " | " << text(r.reference) << " | "
        << text(r.value) << " | ±" << Fixed(r.band, 3) << " | " << r.verdict << " |\n";
  }
  out << rows.size() - failed << " of " << rows.size() << " within their bands; gate "
      << (failed == 0 ? "passed" : "FAILED") << " (" << dir << " against " << reference << ")\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace

int RunReport(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options options =
      ParseOptions(args, 1, {"out", "paper", "python", "figures-script", "compare"},
                   {"no-figures", "readme-snippet"});
  if (options.help) {
    out << kReportHelp;
    return 0;
  }
  if (options.positional.size() != 1) throw UsageError("expected one runner output folder");
  const std::string dir = options.positional[0];
  if (options.Has("compare")) return Compare(options.values.at("compare"), dir, out);
  const std::string out_dir = options.Has("out") ? options.values.at("out")
                                                 : (std::filesystem::path(dir) / "report").string();
  const std::string paper_path =
      options.Has("paper") ? options.values.at("paper") : "data/paper_results.csv";
  std::vector<PaperValue> paper;
  if (paper_path != "none") {
    paper = config::FromCsv<PaperValue>(config::ReadTextFile(paper_path), paper_path);
    for (const PaperValue& v : paper) ReportMetric(v.metric);  // an unknown metric is an error
  }
  const ExperimentResults results = LoadExperimentResults(dir);
  const Report report = MakeReport(results, paper);
  for (const std::string& w : report.warnings) err << "nbvsc report: warning: " << w << "\n";
  CreateOutputDir(out_dir);
  WriteReport(report, out_dir);
  out << "wrote " << out_dir << "/{report.md,tables.tex,cells.csv,curves.csv,...}\n";
  if (options.Has("readme-snippet")) out << report.readme_snippet;
  out.flush();
  if (options.Has("no-figures")) return 0;
  const std::string python =
      options.Has("python") ? options.values.at("python") : "/usr/bin/python3";
  const std::string script = options.Has("figures-script") ? options.values.at("figures-script")
                                                           : "scripts/report-figures.py";
  if (!std::filesystem::exists(script)) {
    throw UsageError(script +
                     ": the figure script is not there (run from the repository root, "
                     "or pass --figures-script or --no-figures)");
  }
  // The paths are the user's own arguments: one shell word each.
  const int status = std::system(
      (ShellQuote(python) + " " + ShellQuote(script) + " " + ShellQuote(out_dir)).c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    err << "nbvsc report: the figures failed (" << python << " " << script
        << "); the tables and CSV files are written\n";
    return 1;
  }
  return 0;
}

}  // namespace nbv::harness::cli
