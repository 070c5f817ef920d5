// The trial loop end to end on scenario 1 with short budgets.
#include "experiments/harness/trial.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "experiments/harness/ply_io.h"
#include "sim/scenario.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::WithoutWallTimes;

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
  TrialOptions options;
  options.seed = seed;
  options.out_dir = dir;
  options.scenario_path = "scenarios/scenario1.yaml";
  return RunTrial(scenario, config, options);
}

TEST(TrialTest, SameTrialTwiceGivesIdenticalViewsApartFromWallTimes) {
  const sim::Scenario scenario = Scenario1();
  const TrialConfig config = ShortTrial(planning::PlannerType::kNbvsc, 8.0);
  const std::string a = testing::MakeTempDir("trial_a"), b = testing::MakeTempDir("trial_b");
  const TrialResult first = RunShortTrial(scenario, config, a);
  const TrialResult second = RunShortTrial(scenario, config, b);
  ASSERT_GE(first.views.size(), 2u) << "the trial should move at least once: " << first.end_reason;
  EXPECT_EQ(WithoutWallTimes(ReadText(a + "/views.csv")),
            WithoutWallTimes(ReadText(b + "/views.csv")));
  EXPECT_EQ(ReadText(a + "/fruits.csv"), ReadText(b + "/fruits.csv"));
  EXPECT_EQ(ReadText(a + "/shapes.csv"), ReadText(b + "/shapes.csv"));
}

TEST(TrialTest, PlanLengthStaysWithinTheBudgetAndTheFirstViewIsHome) {
  const std::string dir = testing::MakeTempDir("trial_budget");
  const TrialResult result =
      RunShortTrial(Scenario1(), ShortTrial(planning::PlannerType::kRvp, 6.0), dir);
  ASSERT_FALSE(result.views.empty());
  EXPECT_EQ(result.views.front().branch, "home");
  EXPECT_EQ(result.views.front().plan_length_s, 0.0);
  EXPECT_LE(result.plan_length_s, 6.0);
  double sum = 0.0;
  for (const ViewRecord& v : result.views) sum += v.trajectory_s;
  EXPECT_NEAR(sum, result.plan_length_s, 1e-9) << "plan length = sum of executed durations";
  for (const char* name : {"views.csv", "fruits.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / name)) << name;
    EXPECT_FALSE(fs::exists(fs::path(dir) / (std::string(name) + ".tmp"))) << name;
  }
  const std::string summary = ReadText(dir + "/summary.json");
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
  const std::string dir = testing::MakeTempDir("trial_unreachable");
  const TrialResult result = RunShortTrial(scenario, config, dir);
  EXPECT_EQ(result.views.size(), 1u) << "only the home view";
  EXPECT_EQ(result.failed_iterations, 2);
  EXPECT_NE(result.end_reason.find("no executable viewpoint"), std::string::npos)
      << result.end_reason;
  const std::string summary = ReadText(dir + "/summary.json");
  EXPECT_NE(summary.find("no executable viewpoint"), std::string::npos) << summary;
}

// shapes.csv, fruits.csv and the cluster ids of tsdf_surface.ply tell the same story: every
// matched fruit names a shape of shapes.csv that names it back, and each shape's point count is
// the number of surface points carrying its id.
TEST(TrialTest, ShapesFruitsAndSurfaceClusterIdsAgree) {
  TrialConfig config = ShortTrial(planning::PlannerType::kNbvsc, 6.0);
  config.write_ply = true;
  const std::string dir = testing::MakeTempDir("trial_shapes");
  const TrialResult result = RunShortTrial(Scenario1(), config, dir, 0);
  ASSERT_TRUE(result.ok) << result.failure;
  const auto shapes = config::FromCsv<ShapeRecord>(ReadText(dir + "/shapes.csv"), "shapes.csv");
  const auto fruits = config::FromCsv<FruitRecord>(ReadText(dir + "/fruits.csv"), "fruits.csv");
  ASSERT_FALSE(shapes.empty()) << "the home view of scenario 1 sees fruit";
  std::map<int, const ShapeRecord*> by_id;
  for (const ShapeRecord& s : shapes) {
    by_id[s.shape_id] = &s;
    const double q = s.qw * s.qw + s.qx * s.qx + s.qy * s.qy + s.qz * s.qz;
    EXPECT_NEAR(q, 1.0, 1e-9) << "shape " << s.shape_id << ": a unit quaternion";
    EXPECT_GT(s.volume_ml, 0.0);
  }
  int matched = 0;
  for (const FruitRecord& f : fruits) {
    EXPECT_EQ(f.matched, f.shape_id.has_value()) << "fruit " << f.fruit_id;
    EXPECT_EQ(f.matched, f.accuracy_fitted.has_value()) << "fruit " << f.fruit_id;
    if (!f.matched) continue;
    ++matched;
    const int id = static_cast<int>(*f.shape_id);
    ASSERT_TRUE(by_id.count(id)) << "fruit " << f.fruit_id << " names shape " << id;
    EXPECT_EQ(by_id[id]->matched_fruit_id, f.fruit_id);
  }
  EXPECT_EQ(matched, result.views.back().metrics.detected);
  std::vector<int> cluster;
  const PointCloud surface = ReadPly(dir + "/tsdf_surface.ply", &cluster);
  ASSERT_EQ(cluster.size(), surface.size()) << "one cluster id per surface point";
  std::map<int, int> points_of;
  for (const int id : cluster) ++points_of[id];
  for (const ShapeRecord& s : shapes) {
    EXPECT_EQ(points_of[s.shape_id], s.points) << "shape " << s.shape_id;
  }
}

TEST(TrialTest, ViewRowsCountClustersAndNameTheTargetOfTargetedViews) {
  const std::string dir = testing::MakeTempDir("trial_targets");
  const TrialResult result =
      RunShortTrial(Scenario1(), ShortTrial(planning::PlannerType::kNbvsc, 10.0), dir, 0);
  ASSERT_GE(result.views.size(), 2u) << result.end_reason;
  const auto rows = config::FromCsv<ViewRecord>(ReadText(dir + "/views.csv"), "views.csv");
  ASSERT_EQ(rows.size(), result.views.size());
  int targeted = 0;
  for (const ViewRecord& r : rows) {
    EXPECT_GE(r.clusters, r.active_shapes) << "view " << r.view;
    EXPECT_EQ(r.branch == "targeted", r.target_shape_id.has_value()) << "view " << r.view;
    EXPECT_EQ(r.branch == "targeted", r.target_missing_points.has_value()) << "view " << r.view;
    if (r.branch != "targeted") continue;
    ++targeted;
    EXPECT_GE(*r.target_missing_points, 30.0) << "a shape enters planning with >= n_min missing";
  }
  EXPECT_GT(targeted, 0) << "NBV-SC's scenario 1 trial aims at a missing surface";
}

// The mapping_*_ms columns time stretches inside mapping_ms's stopwatch, one after another.
TEST(TrialTest, MappingPartsAreWithinMappingMs) {
  const std::string dir = testing::MakeTempDir("trial_mapping_parts");
  const TrialResult result =
      RunShortTrial(Scenario1(), ShortTrial(planning::PlannerType::kRvp, 4.0), dir, 0);
  const auto rows = config::FromCsv<ViewRecord>(ReadText(dir + "/views.csv"), "views.csv");
  ASSERT_FALSE(rows.empty()) << result.end_reason;
  for (const ViewRecord& r : rows) {
    const double parts[] = {r.mapping_outlier_filter_ms, r.mapping_tsdf_ms,
                            r.mapping_occupancy_ms,      r.mapping_surface_ms,
                            r.mapping_completion_ms,     r.mapping_refit_ms};
    double sum = 0.0;
    for (const double part : parts) {
      EXPECT_GE(part, 0.0) << "view " << r.view;
      sum += part;
    }
    EXPECT_GT(r.mapping_occupancy_ms, 0.0) << "view " << r.view << ": every view is inserted";
    EXPECT_LE(sum, r.mapping_ms) << "view " << r.view << ": the parts exceed the whole";
  }
}

// A fruit mask that accepts no pixel: nothing is ever detected, and no metric of the detected
// fruits has a value. No data must never read as a perfect score (0 mm of Chamfer).
TEST(TrialTest, TrialThatDetectsNothingWritesNoDataRatherThanZeros) {
  const sim::Scenario scenario =
      sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario1.yaml",
                        {{"fruit_mask.saturation_min", "1.0"}, {"fruit_mask.value_min", "1.0"}});
  const std::string dir = testing::MakeTempDir("trial_nothing");
  const TrialResult result =
      RunShortTrial(scenario, ShortTrial(planning::PlannerType::kRvp, 4.0), dir, 0);
  ASSERT_TRUE(result.ok) << result.failure;
  for (const ViewRecord& v : config::FromCsv<ViewRecord>(ReadText(dir + "/views.csv"), "v.csv")) {
    EXPECT_EQ(v.metrics.detected, 0);
    EXPECT_FALSE(v.metrics.mean_accuracy_fitted.has_value()) << "view " << v.view;
    EXPECT_FALSE(v.metrics.mean_center_error_mm.has_value()) << "view " << v.view;
    EXPECT_FALSE(v.metrics.chamfer_reconstruction_to_truth_mm.has_value()) << "view " << v.view;
  }
  const TrialSummary summary = config::LoadJsonFile<TrialSummary>(dir + "/summary.json");
  EXPECT_EQ(summary.metrics.detected, 0);
  EXPECT_FALSE(summary.metrics.chamfer_mean_mm.has_value());
  EXPECT_NE(ReadText(dir + "/summary.json").find("\"chamfer_mean_mm\": null"), std::string::npos);
  for (const FruitRecord& f :
       config::FromCsv<FruitRecord>(ReadText(dir + "/fruits.csv"), "f.csv")) {
    EXPECT_FALSE(f.matched);
    EXPECT_FALSE(f.center_error_mm.has_value()) << "fruit " << f.fruit_id;
    EXPECT_FALSE(f.chamfer_mean_mm.has_value()) << "fruit " << f.fruit_id;
  }
}

}  // namespace
}  // namespace nbv::harness
