// A trial's results are a function of the build, the config and the seed: not of the machine's
// load (docs/determinism.md).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/config/json_archive.h"
#include "experiments/harness/trial.h"
#include "sim/scenario.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

using testing::ReadText;

// GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address (the asan preset, NBV_SANITIZE).
#ifdef __SANITIZE_ADDRESS__
constexpr bool kSanitizerBuild = true;
#else
constexpr bool kSanitizerBuild = false;
#endif

// CPU-bound child processes competing with this one for the cores, from construction to
// destruction (which kills them, on every exit path of the test: a failed ASSERT returns, an
// exception unwinds). Should this process die without unwinding, the children get SIGKILL from
// the kernel (PR_SET_PDEATHSIG).
class BusyChildren {
 public:
  explicit BusyChildren(int count) {
    const pid_t parent = getpid();
    for (int i = 0; i < count; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(0);  // the parent died before prctl
        volatile std::uint64_t spin = 0;
        for (;;) spin = spin + 1;  // only async-signal-safe work after fork
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~BusyChildren() {
    for (const pid_t pid : pids_) kill(pid, SIGKILL);
    for (const pid_t pid : pids_) waitpid(pid, nullptr, 0);
  }
  BusyChildren(const BusyChildren&) = delete;
  BusyChildren& operator=(const BusyChildren&) = delete;

  int started() const { return static_cast<int>(pids_.size()); }

 private:
  std::vector<pid_t> pids_;
};

std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

bool IsWallTime(const std::string& column) {
  return column.size() >= 3 && column.compare(column.size() - 3, 3, "_ms") == 0;
}

// "" when the two views.csv files agree in every column that is not a wall time (*_ms);
// otherwise the first differing row and column with both values.
std::string FirstDifference(const std::string& plain_csv, const std::string& loaded_csv) {
  const auto plain = ParseCsv(plain_csv);
  const auto loaded = ParseCsv(loaded_csv);
  if (plain.empty() || loaded.empty()) return "a views.csv is empty";
  if (plain[0] != loaded[0]) return "the headers differ";
  const std::vector<std::string>& header = plain[0];
  for (size_t r = 1; r < std::min(plain.size(), loaded.size()); ++r) {
    for (size_t c = 0; c < header.size(); ++c) {
      if (IsWallTime(header[c])) continue;
      const std::string a = c < plain[r].size() ? plain[r][c] : "<missing>";
      const std::string b = c < loaded[r].size() ? loaded[r][c] : "<missing>";
      if (a != b) {
        return "row " + std::to_string(r) + " (view " + plain[r][0] + "), column " + header[c] +
               ": " + a + " unloaded, " + b + " under load";
      }
    }
  }
  if (plain.size() != loaded.size()) {
    return std::to_string(plain.size() - 1) + " views unloaded, " +
           std::to_string(loaded.size() - 1) + " under load (the rows they share agree)";
  }
  return "";
}

// Scenario 3 (the gantry), NBV-SC, seed 3, 15 s of plan length. The map is built from the noisy
// frame, every occupied cell counts as an obstacle (min_occupied_neighbors 0: the floating noise
// cells too) and the arm's shapes grow by 6 cm, so that the trial makes RRTConnect searches and
// one that finds nothing and spends its whole check budget: some 0.5 s of checks unloaded, the
// kind of search a clock limit of a second cut short on a busy machine. The planner's limits are
// the defaults: the clock's safety net is the one under test.
TrialConfig GantryTrial() {
  TrialConfig config;
  config.planner.type = planning::PlannerType::kNbvsc;
  config.budget_s = 15.0;
  config.write_ply = false;
  config.motion.map_collision.min_occupied_neighbors = 0;
  config.motion.map_collision.padding_m = 0.06;
  config.reconstruction.occupancy_from_ideal_depth = false;
  return config;
}

// `progress` is called after every view (TrialOptions::progress).
TrialResult RunGantryTrial(const std::string& dir,
                           std::function<void(const ViewRecord&, const TrialConfig&)> progress) {
  const sim::Scenario scenario =
      sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario3.yaml");
  TrialOptions options;
  options.seed = 3;
  options.out_dir = dir;
  options.scenario_path = "scenarios/scenario3.yaml";
  options.progress = std::move(progress);
  return RunTrial(scenario, GantryTrial(), options);
}

// The same trial on an idle machine and on one whose cores are shared with twice as many
// CPU-bound processes from the home view on (the setup before it has no search): path searches
// run some two and a half times slower, and the views, their motion statistics and metrics must not
// change. With the wall clock deciding a search (as a 1 s limit did), the fruitless search ends
// after fewer checks under load (failed_checks differs) and the trials may part.
TEST(DeterminismTest, TrialUnderCpuLoadGivesTheSameViewsAsUnloaded) {
  if (kSanitizerBuild) {
    GTEST_SKIP() << "the safety net's margin is a claim about an optimised build: under the "
                    "sanitizers a check takes about 1 ms, so a fruitless search of the default "
                    "60 000 checks outlasts the 60 s net even unloaded";
  }
  const std::string plain_dir = testing::MakeTempDir("determinism_plain");
  const std::string loaded_dir = testing::MakeTempDir("determinism_loaded");
  const TrialResult plain = RunGantryTrial(plain_dir, nullptr);
  ASSERT_TRUE(plain.ok) << plain.failure;
  ASSERT_GT(plain.path_searches, 0)
      << "the trial must make RRTConnect searches, or the clock could not matter: "
      << plain.views.size() << " views, " << plain.end_reason;
  ASSERT_GT(plain.motion_failures.no_path, 0)
      << "the trial must make a search that spends its whole check budget, the kind a clock "
         "limit cuts short under load";
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int children = std::clamp(2 * cores, 3, 64);
  std::unique_ptr<BusyChildren> load;
  const TrialResult loaded = RunGantryTrial(loaded_dir, [&](const ViewRecord&, const TrialConfig&) {
    if (!load) load = std::make_unique<BusyChildren>(children);
  });
  ASSERT_TRUE(load != nullptr && load->started() > 0)
      << "no load: the trial made no view or fork failed";
  load.reset();
  ASSERT_TRUE(loaded.ok) << loaded.failure;
  EXPECT_EQ(plain.clock_limited_searches, 0) << "the safety net ended a search unloaded";
  EXPECT_EQ(loaded.clock_limited_searches, 0)
      << "the wall-clock safety net ended a search under load: it is too tight";
  EXPECT_EQ(plain.path_searches, loaded.path_searches);
  EXPECT_EQ(
      FirstDifference(ReadText(plain_dir + "/views.csv"), ReadText(loaded_dir + "/views.csv")), "")
      << "views.csv differs between the unloaded and the loaded run";
  const auto summary = config::LoadJsonFile<TrialSummary>(loaded_dir + "/summary.json");
  EXPECT_EQ(summary.clock_limited_searches, 0) << "summary.json reports the count";
}

}  // namespace
}  // namespace nbv::harness
