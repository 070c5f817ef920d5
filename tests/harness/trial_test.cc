// The trial loop end to end on scenario 1 with short budgets (SPEC section 7).
#include "experiments/harness/trial.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scenario.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

// views.csv without its wall-time columns (every column whose name ends in _ms).
std::string WithoutWallTimes(const std::string& csv) {
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = Split(line);
  std::vector<bool> keep;
  for (const std::string& name : header) {
    keep.push_back(name.size() < 3 || name.substr(name.size() - 3) != "_ms");
  }
  std::string out;
  in.clear();
  in.seekg(0);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = Split(line);
    for (size_t i = 0; i < cells.size(); ++i) {
      if (keep[i]) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

sim::Scenario Scenario1() {
  return sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario1.yaml");
}

TrialConfig ShortTrial(planning::PlannerType type, double budget_s) {
  TrialConfig config;
  config.planner.type = type;
  config.budget_s = budget_s;
  config.write_ply = false;
  return config;
}

TrialResult RunShortTrial(const sim::Scenario& scenario, const TrialConfig& config,
                          const std::string& dir, std::uint64_t seed = 1) {
  fs::remove_all(dir);
  TrialOptions options;
  options.seed = seed;
  options.out_dir = dir;
  options.scenario_path = "scenarios/scenario1.yaml";
  return RunTrial(scenario, config, options);
}

TEST(TrialTest, SameTrialTwiceGivesIdenticalViewsApartFromWallTimes) {
  const sim::Scenario scenario = Scenario1();
  const TrialConfig config = ShortTrial(planning::PlannerType::kNbvsc, 8.0);
  const TrialResult first = RunShortTrial(scenario, config, "/tmp/nbvsc_trial_a");
  const TrialResult second = RunShortTrial(scenario, config, "/tmp/nbvsc_trial_b");
  ASSERT_GE(first.views.size(), 2u) << "the trial should move at least once: " << first.end_reason;
  const std::string a = Read("/tmp/nbvsc_trial_a/views.csv");
  const std::string b = Read("/tmp/nbvsc_trial_b/views.csv");
  EXPECT_EQ(WithoutWallTimes(a), WithoutWallTimes(b));
  EXPECT_EQ(Read("/tmp/nbvsc_trial_a/fruits.csv"), Read("/tmp/nbvsc_trial_b/fruits.csv"));
}

TEST(TrialTest, PlanLengthStaysWithinTheBudgetAndTheFirstViewIsHome) {
  const TrialResult result = RunShortTrial(
      Scenario1(), ShortTrial(planning::PlannerType::kRvp, 6.0), "/tmp/nbvsc_trial_budget");
  ASSERT_FALSE(result.views.empty());
  EXPECT_EQ(result.views.front().branch, "home");
  EXPECT_EQ(result.views.front().plan_length_s, 0.0);
  EXPECT_LE(result.plan_length_s, 6.0);
  double sum = 0.0;
  for (const ViewRecord& v : result.views) sum += v.trajectory_s;
  EXPECT_NEAR(sum, result.plan_length_s, 1e-9) << "plan length = sum of executed durations";
  for (const char* name : {"views.csv", "fruits.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(fs::path("/tmp/nbvsc_trial_budget") / name)) << name;
    EXPECT_FALSE(fs::exists(fs::path("/tmp/nbvsc_trial_budget") / (std::string(name) + ".tmp")))
        << name;
  }
  const std::string summary = Read("/tmp/nbvsc_trial_budget/summary.json");
  for (const char* key : {"\"end_reason\"", "\"metrics\"", "\"provenance\"", "\"config\"",
                          "\"peak_rss_mb\"", "\"renderer\"", "\"seed\""}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << " missing in " << summary;
  }
}

// A workspace no camera of the arm can reach: every candidate fails the workspace or IK filter,
// the trial ends after max_consecutive_failures iterations, with the reason in summary.json.
TEST(TrialTest, UnreachableWorkspaceEndsCleanlyWithTheReason) {
  const sim::Scenario scenario = sim::LoadScenario(
      std::string(NBV_SOURCE_DIR) + "/scenarios/scenario1.yaml",
      {{"workspace.min_m", "[5.0, 5.0, 5.0]"}, {"workspace.max_m", "[6.0, 6.0, 6.0]"}});
  TrialConfig config = ShortTrial(planning::PlannerType::kNbvsc, 120.0);
  config.max_consecutive_failures = 2;
  const TrialResult result = RunShortTrial(scenario, config, "/tmp/nbvsc_trial_unreachable");
  EXPECT_EQ(result.views.size(), 1u) << "only the home view";
  EXPECT_EQ(result.failed_iterations, 2);
  EXPECT_NE(result.end_reason.find("no executable viewpoint"), std::string::npos)
      << result.end_reason;
  const std::string summary = Read("/tmp/nbvsc_trial_unreachable/summary.json");
  EXPECT_NE(summary.find("no executable viewpoint"), std::string::npos) << summary;
}

}  // namespace
}  // namespace nbv::harness
