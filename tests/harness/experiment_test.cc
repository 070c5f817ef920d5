// Expanding experiment files into manifests: ids, order, hashes and bad input.
#include "experiments/harness/experiment.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

std::string Repo(const std::string& relative) {
  return std::string(NBV_SOURCE_DIR) + "/" + relative;
}

// Writes an experiment file whose scenario list is scenario 1 and `extra` YAML lines.
std::string WriteExperiment(const std::string& name, const std::string& body) {
  const std::string path = testing::MakeTempDir("experiment") + "/" + name + ".yaml";
  std::ofstream(path) << body;
  return path;
}

std::string Scenario1() { return Repo("scenarios/scenario1.yaml"); }

TEST(ExperimentTest, SmokeExpandsToNineTrialsWithStableIds) {
  const Manifest m = ExpandExperiment(Repo("experiments/smoke.yaml"));
  EXPECT_EQ(m.experiment, "smoke");
  ASSERT_EQ(m.trials.size(), 9u);
  // The ids are a function of the experiment file only (same on every machine).
  const std::vector<std::string> expected = {
      "scenario1_nbvsc_s0", "scenario1_rvp_s0", "scenario1_rvp_vpd_s0",
      "scenario2_nbvsc_s0", "scenario2_rvp_s0", "scenario2_rvp_vpd_s0",
      "scenario3_nbvsc_s0", "scenario3_rvp_s0", "scenario3_rvp_vpd_s0"};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(m.trials[i].id, expected[i]);
    EXPECT_EQ(m.trials[i].index, static_cast<int>(i));
    EXPECT_EQ(m.trials[i].budget_s, 20.0);
    EXPECT_TRUE(std::regex_match(m.trials[i].config_hash, std::regex("[0-9a-f]{16}")))
        << m.trials[i].config_hash;
    EXPECT_EQ(m.trials[i].scenario_path.rfind(NBV_SOURCE_DIR, 0), 0u)
        << "scenario paths are resolved against the experiment file's folder: "
        << m.trials[i].scenario_path;
  }
}

TEST(ExperimentTest, ExpansionIsRepeatable) {
  const Manifest a = ExpandExperiment(Repo("experiments/paper.yaml"));
  const Manifest b = ExpandExperiment(Repo("experiments/paper.yaml"));
  ASSERT_EQ(a.trials.size(), 90u) << "3 scenarios x 3 planners x 10 seeds";
  for (size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].id, b.trials[i].id);
    EXPECT_EQ(a.trials[i].config_hash, b.trials[i].config_hash);
  }
  EXPECT_EQ(a.trials[0].id, "scenario1_nbvsc_s0");
  EXPECT_EQ(a.trials[9].id, "scenario1_nbvsc_s1") << "seeds vary slowest";
}

TEST(ExperimentTest, ImprovementsIsThePaperProtocolWithOnlyTheSwitchesChanged) {
  const Manifest paper = ExpandExperiment(Repo("experiments/paper.yaml"));
  const Manifest improved = ExpandExperiment(Repo("experiments/improvements.yaml"));
  ASSERT_EQ(improved.trials.size(), paper.trials.size());
  for (size_t i = 0; i < paper.trials.size(); ++i) {
    EXPECT_EQ(improved.trials[i].id, paper.trials[i].id) << "the same trials, side by side";
    EXPECT_EQ(improved.trials[i].budget_s, paper.trials[i].budget_s);
    EXPECT_NE(improved.trials[i].config_hash, paper.trials[i].config_hash)
        << improved.trials[i].id << ": the switches must change the resolved config";
    EXPECT_TRUE(paper.trials[i].overrides.empty()) << "the paper protocol runs the defaults";
  }
  const std::vector<std::string> expected = {
      "reconstruction.completion.clustering.max_normal_angle_rad=0.7853981633974483",
      "reconstruction.completion.fit.priors_per_point=false"};
  EXPECT_EQ(improved.trials[0].overrides, expected)
      << "docs/defaults.md lists these as the improvements";
}

// Each speed experiment is the paper protocol with exactly one speed switch changed, so that its
// effect can be read trial by trial beside results/paper.
TEST(ExperimentTest, EachSpeedExperimentIsThePaperProtocolWithOneSwitchChanged) {
  const Manifest paper = ExpandExperiment(Repo("experiments/paper.yaml"));
  const std::vector<std::pair<std::string, std::string>> speed = {
      {"speed_clamped_steps", "reconstruction.completion.fit.projected_line_search=false"},
      {"speed_fit_subset", "reconstruction.completion.max_fit_points=500"},
      {"speed_reuse_fits", "reconstruction.completion.reuse_unchanged_fits=true"}};
  for (const auto& [name, override_line] : speed) {
    const Manifest m = ExpandExperiment(Repo("experiments/" + name + ".yaml"));
    EXPECT_EQ(m.experiment, name);
    ASSERT_EQ(m.trials.size(), paper.trials.size()) << name;
    for (size_t i = 0; i < paper.trials.size(); ++i) {
      EXPECT_EQ(m.trials[i].id, paper.trials[i].id) << name << ": the same trials, side by side";
      EXPECT_EQ(m.trials[i].budget_s, paper.trials[i].budget_s) << name;
      EXPECT_NE(m.trials[i].config_hash, paper.trials[i].config_hash)
          << name << ", " << m.trials[i].id << ": the switch must change the resolved config";
      EXPECT_EQ(m.trials[i].overrides, std::vector<std::string>{override_line})
          << name << ": one switch, named in docs/defaults.md";
    }
  }
}

TEST(ExperimentTest, HashChangesWithAConfigValueAndTheSeedButNotWithADefaultSpelledOut) {
  const auto hash = [](const Overrides& o, std::uint64_t seed = 0) {
    return ResolveTrial(Scenario1(), "nbvsc", seed, "20", o).hash;
  };
  const std::string base = hash({});
  EXPECT_EQ(hash({}), base);
  EXPECT_NE(hash({{"planner.vpd.min_vpd", "0.2"}}), base) << "a changed trial value";
  EXPECT_NE(hash({{"scenario.noise.profile", "stereo"}}), base) << "a changed scenario value";
  EXPECT_NE(hash({}, 1), base) << "another seed";
  EXPECT_NE(ResolveTrial(Scenario1(), "rvp", 0, "20", {}).hash, base) << "another planner";
  const double default_min_vpd = TrialConfig().planner.vpd.min_vpd;
  EXPECT_EQ(hash({{"planner.vpd.min_vpd", std::to_string(default_min_vpd)}}), base)
      << "the hash is of the resolved config, not of the text that set it";
}

TEST(ExperimentTest, GridIsTheProductOfItsAxesWithTheFirstAxisSlowest) {
  const std::string path = WriteExperiment(
      "grid", "name: g\nscenarios: [" + Scenario1() +
                  "]\nplanners: [rvp_vpd]\nseeds: [3]\nbudget_s: 5\n"
                  "overrides: [write_ply=false]\n"
                  "grid:\n  - {key: planner.vpd.min_vpd, values: [0.05, 0.2]}\n"
                  "  - {key: planner.vpd.dist_thresh_m, values: [0.1, 0.3, 0.5]}\n");
  const Manifest m = ExpandExperiment(path);
  ASSERT_EQ(m.trials.size(), 6u);
  EXPECT_EQ(m.trials[0].id,
            "scenario1_rvp_vpd_s3_planner.vpd.min_vpd=0.05_planner.vpd.dist_thresh_m=0.1");
  EXPECT_EQ(m.trials[1].id,
            "scenario1_rvp_vpd_s3_planner.vpd.min_vpd=0.05_planner.vpd.dist_thresh_m=0.3");
  EXPECT_EQ(m.trials[3].id,
            "scenario1_rvp_vpd_s3_planner.vpd.min_vpd=0.2_planner.vpd.dist_thresh_m=0.1");
  const std::vector<std::string> overrides = {"write_ply=false", "planner.vpd.min_vpd=0.2",
                                              "planner.vpd.dist_thresh_m=0.1"};
  EXPECT_EQ(m.trials[3].overrides, overrides) << "the fixed overrides first, then the grid's";
  std::set<std::string> hashes;
  for (const TrialSpec& t : m.trials) hashes.insert(t.config_hash);
  EXPECT_EQ(hashes.size(), 6u) << "every grid point is a different config";
}

TEST(ExperimentTest, AGridCanApplyToSomePlannersOnly) {
  // RVP has no VpD: in a sweep of the VpD thresholds it runs once per seed, not per grid point.
  const std::string path = WriteExperiment(
      "grid_planners", "name: g\nscenarios: [" + Scenario1() +
                           "]\nplanners: [rvp, rvp_vpd]\nseeds: [0, 1]\nbudget_s: 5\n"
                           "grid:\n  - {key: planner.vpd.min_vpd, values: [0.05, 0.1, 0.2]}\n"
                           "grid_planners: [rvp_vpd]\n");
  const Manifest m = ExpandExperiment(path);
  ASSERT_EQ(m.trials.size(), 8u) << "per seed: rvp once, rvp_vpd at 3 grid points";
  EXPECT_EQ(m.trials[0].id, "scenario1_rvp_s0");
  EXPECT_TRUE(m.trials[0].grid.empty());
  EXPECT_TRUE(m.trials[0].overrides.empty()) << "no grid override for rvp";
  EXPECT_EQ(m.trials[1].id, "scenario1_rvp_vpd_s0_planner.vpd.min_vpd=0.05");
  EXPECT_EQ(m.trials[3].id, "scenario1_rvp_vpd_s0_planner.vpd.min_vpd=0.2");
  EXPECT_EQ(m.trials[4].id, "scenario1_rvp_s1");
}

TEST(ExperimentTest, GridPlannersMustBePlannersOfTheExperiment) {
  const std::string path = WriteExperiment(
      "grid_planners_bad", "name: g\nscenarios: [" + Scenario1() +
                               "]\nplanners: [rvp]\nseeds: [0]\n"
                               "grid:\n  - {key: planner.vpd.min_vpd, values: [0.05]}\n"
                               "grid_planners: [nbvsc]\n");
  try {
    ExpandExperiment(path);
    FAIL() << "nbvsc is not among the planners";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "grid_planners[0]: 'nbvsc' is not one of the experiment's planners"),
              std::string::npos)
        << e.what();
  }
}

// The message of the InputError that expanding `body` throws.
std::string ExpansionError(const std::string& body) {
  const std::string path = WriteExperiment("bad", body);
  try {
    ExpandExperiment(path);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ":", 0), 0u) << "the message starts with the file: " << message;
    return message.substr(path.size());
  }
  ADD_FAILURE() << "expected an InputError for\n" << body;
  return "";
}

std::string Valid(const std::string& replace_line, const std::string& with) {
  std::string body =
      "name: bad\nscenarios: [" + Scenario1() + "]\nplanners: [nbvsc]\nseeds: [0]\nbudget_s: 5\n";
  const size_t at = body.find(replace_line);
  if (at != std::string::npos) body.replace(at, replace_line.size(), with);
  return body;
}

TEST(ExperimentTest, UnknownPlannerNamesItsLine) {
  const std::string m = ExpansionError(Valid("planners: [nbvsc]", "planners: [nbvsc, nbv_sc]"));
  EXPECT_EQ(m.rfind(":3:19: planners[1]: 'nbv_sc' is not a planner", 0), 0u) << m;
}

TEST(ExperimentTest, EmptySeedListIsRefused) {
  const std::string m = ExpansionError(Valid("seeds: [0]", "seeds: []"));
  EXPECT_EQ(m, ":4:8: seeds: must list at least one seed") << m;
}

TEST(ExperimentTest, MissingScenarioNamesItsLine) {
  const std::string m = ExpansionError(
      "name: bad\nscenarios: [nowhere/scenario9.yaml]\nplanners: [rvp]\nseeds: "
      "[0]\n");
  EXPECT_NE(m.find(":2:13: scenarios[0]: no such scenario file: "), std::string::npos) << m;
}

TEST(ExperimentTest, OverrideOfAKeyTheTrialConfigLacksNamesItsLineAndKey) {
  const std::string m =
      ExpansionError(Valid("budget_s: 5", "budget_s: 5\noverrides: [planner.vpd.min_vdp=0.2]"));
  EXPECT_EQ(m.rfind(":6:13: overrides[0]: ", 0), 0u) << m;
  EXPECT_EQ(m, ":6:13: overrides[0]: planner.vpd.min_vdp: unknown key (did you mean 'min_vpd'?)");
}

TEST(ExperimentTest, GridAxisOfAnUnknownKeyNamesItsLine) {
  const std::string m = ExpansionError(
      Valid("budget_s: 5", "budget_s: 5\ngrid:\n  - {key: planner.nope, values: [1]}"));
  EXPECT_EQ(m.rfind(":7:5: grid[0]: ", 0), 0u) << m;
  EXPECT_NE(m.find("planner.nope: unknown key"), std::string::npos) << m;
}

TEST(ExperimentTest, UnknownExperimentKeyIsRefused) {
  const std::string m = ExpansionError(Valid("budget_s: 5", "budget: 5"));
  EXPECT_NE(m.find(":5:1: budget: unknown key (did you mean 'budget_s'?)"), std::string::npos) << m;
}

TEST(ExperimentTest, ValueOutOfRangeForTheTrialNamesTheOverride) {
  const std::string m =
      ExpansionError(Valid("budget_s: 5", "budget_s: 5\noverrides: [max_consecutive_failures=0]"));
  EXPECT_EQ(m.rfind(":6:13: overrides[0]: ", 0), 0u) << m;
  EXPECT_NE(m.find("violated"), std::string::npos) << m;
}

}  // namespace
}  // namespace nbv::harness
