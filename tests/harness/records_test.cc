// Every output record writes and reads back through its one field list.
#include "experiments/harness/records.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "sim/scenario.h"

namespace nbv::harness {
namespace {

template <typename T>
std::vector<T> CsvRoundTrip(const std::vector<T>& rows) {
  return config::FromCsv<T>(config::ToCsv(rows), "round_trip.csv");
}

TEST(RecordsTest, ViewRowsRoundTripThroughCsvWithAbsentMetrics) {
  ViewRecord home;  // no fruit detected yet: the means are absent
  ViewRecord targeted;
  targeted.view = 1;
  targeted.plan_length_s = 4.443230920774141;
  targeted.branch = "targeted";
  targeted.target_shape_id = 2;
  targeted.target_missing_points = 208;
  targeted.metrics.detected = 5;
  targeted.metrics.fruits = 14;
  targeted.metrics.mean_accuracy_fitted = -29.83;
  targeted.metrics.chamfer_reconstruction_to_truth_mm = 1.88;
  targeted.planning_ms = 2.2;
  const std::string text = config::ToCsv(std::vector<ViewRecord>{home, targeted});
  EXPECT_NE(text.find("\n0,0,0,home,"), std::string::npos) << text;
  const std::vector<ViewRecord> back = config::FromCsv<ViewRecord>(text, "views.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FALSE(back[0].metrics.mean_accuracy_fitted.has_value()) << "no data stays no data";
  EXPECT_FALSE(back[0].target_shape_id.has_value());
  EXPECT_EQ(back[1].plan_length_s, targeted.plan_length_s) << "doubles round-trip exactly";
  EXPECT_EQ(back[1].target_shape_id, 2.0);
  EXPECT_EQ(back[1].metrics.mean_accuracy_fitted, -29.83);
  EXPECT_EQ(back[1].branch, "targeted");
  EXPECT_EQ(config::ToCsv(back), text);
}

TEST(RecordsTest, FruitAndShapeRowsRoundTripThroughCsv) {
  FruitRecord missed;
  missed.fruit_id = 3;
  missed.plant = "capsicum_plant_6";
  missed.v_gt_fitted_ml = 84.0;
  FruitRecord found = missed;
  found.fruit_id = 4;
  found.matched = true;
  found.shape_id = 7;
  found.accuracy_fitted = 0.97;
  EXPECT_EQ(config::ToCsv(CsvRoundTrip(std::vector<FruitRecord>{missed, found})),
            config::ToCsv(std::vector<FruitRecord>{missed, found}));
  ShapeRecord shape;
  shape.shape_id = 7;
  shape.active = true;
  shape.fit_outcome = "converged";
  shape.qw = 0.9964953758542805;
  shape.qz = -0.07913037336948195;
  shape.matched_fruit_id = 4;
  const std::vector<ShapeRecord> shapes = CsvRoundTrip(std::vector<ShapeRecord>{shape});
  ASSERT_EQ(shapes.size(), 1u);
  EXPECT_EQ(shapes[0].qz, shape.qz);
  EXPECT_EQ(shapes[0].matched_fruit_id, 4.0);
  EXPECT_TRUE(shapes[0].active);
}

TEST(RecordsTest, SummaryRoundTripsThroughJsonWithItsConfigs) {
  TrialSummary s;
  s.status = "failed";
  s.failure = "injected";
  s.trial_id = "scenario1_rvp_s3";
  s.seed = 3;
  s.metrics.detected = 0;
  s.metrics.fruits = 14;  // nothing detected: the means stay absent
  s.timing.planning_median_ms = 12.5;
  s.config.budget_s = 33.0;
  s.config.planner.vpd.min_vpd = 0.25;
  s.scenario_config =
      sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario2.yaml").config;
  s.provenance.git_revision = "abc";
  s.provenance.ompl_version = "1.5.2";
  const std::string text = config::ToJson(s);
  EXPECT_NE(text.find("\"mean_accuracy_fitted\": null"), std::string::npos) << text;
  const TrialSummary back = config::FromJson<TrialSummary>(text, "summary.json");
  EXPECT_EQ(back.status, "failed");
  EXPECT_EQ(back.seed, 3u);
  EXPECT_FALSE(back.metrics.mean_accuracy_fitted.has_value());
  EXPECT_EQ(back.config.budget_s, 33.0);
  EXPECT_EQ(back.config.planner.vpd.min_vpd, 0.25);
  EXPECT_EQ(back.scenario_config.name, s.scenario_config.name);
  EXPECT_EQ(back.provenance.ompl_version, "1.5.2");
  EXPECT_EQ(config::ToJson(back), text) << "reading and writing again changes nothing";
}

}  // namespace
}  // namespace nbv::harness
