#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "sim/mujoco_internal.h"
#include "sim/world.h"
#include "test_world.h"

namespace nbv::sim {
namespace {

using testing::InlineScenario;
using testing::RepoPath;

struct ExpectedCounts {
  const char* file;
  size_t plants;
  size_t fruits;
  int dofs;
};

void PrintTo(const ExpectedCounts& c, std::ostream* os) { *os << c.file; }

class ScenarioCountTest : public ::testing::TestWithParam<ExpectedCounts> {};

TEST_P(ScenarioCountTest, HasThePapersPlantsAndRedFruits) {
  const ExpectedCounts expected = GetParam();
  const auto world = World::Create(LoadScenario(RepoPath(expected.file)));
  EXPECT_EQ(world->plants().size(), expected.plants);
  EXPECT_EQ(world->fruits().size(), expected.fruits);
  EXPECT_EQ(world->robot().num_dofs(), expected.dofs);
  for (size_t i = 0; i < world->fruits().size(); ++i) {
    EXPECT_EQ(world->fruits()[i]->id, static_cast<int>(i)) << "fruit ids are 0..n-1 in order";
  }
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, ScenarioCountTest,
                         ::testing::Values(ExpectedCounts{"scenarios/scenario1.yaml", 4, 14, 6},
                                           ExpectedCounts{"scenarios/scenario2.yaml", 4, 28, 9},
                                           ExpectedCounts{"scenarios/scenario3.yaml", 12, 54, 9}),
                         [](const ::testing::TestParamInfo<ExpectedCounts>& info) {
                           return "scenario" + std::to_string(info.index + 1);
                         });

TEST(ScenarioTest, FruitCentresReproduceTheReferenceLayout) {
  // Rows of the reference fruit layout (scenario 1, capsicum_plant_6): fruit centres
  // in the world. The reference rounds to millimetres per scenario and the templates average the
  // offsets over the scenarios, so they agree to about a millimetre.
  const auto world = World::Create(LoadScenario(RepoPath("scenarios/scenario1.yaml")));
  const Eigen::Vector3d expected[] = {
      {0.086, 0.641, 0.300}, {0.104, 0.550, 0.364}, {0.151, 0.432, 0.567}};
  const int index[] = {0, 1, 6};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((world->fruits()[index[i]]->center_W - expected[i]).norm(), 1.5e-3)
        << "fruit " << index[i];
  }
}

// Every red fruit of the reference layout (data/reference_fruit_layout.csv) of a scenario: its
// centre in the world.
std::vector<Eigen::Vector3d> LayoutCentres(int scenario) {
  std::ifstream in(RepoPath("data/reference_fruit_layout.csv"));
  std::string line;
  std::getline(in, line);  // header
  std::vector<Eigen::Vector3d> centres;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() != 13 || std::stoi(cells[0]) != scenario) continue;
    centres.emplace_back(std::stod(cells[7]), std::stod(cells[8]), std::stod(cells[9]));
  }
  return centres;
}

class ScenarioLayoutTest : public ::testing::TestWithParam<int> {};

TEST_P(ScenarioLayoutTest, EveryFruitOfTheReferenceLayoutIsThere) {
  // The layout rounds to millimetres per scenario and the templates average the offsets over
  // the scenarios that use them, so centres agree to about a millimetre.
  const int scenario = GetParam();
  const auto world = World::Create(
      LoadScenario(RepoPath("scenarios/scenario" + std::to_string(scenario) + ".yaml")));
  const std::vector<Eigen::Vector3d> layout = LayoutCentres(scenario);
  ASSERT_FALSE(layout.empty()) << "no rows of scenario " << scenario << " in the layout";
  ASSERT_EQ(world->fruits().size(), layout.size());
  for (size_t i = 0; i < layout.size(); ++i) {
    double nearest = 1e9;
    for (const auto* fruit : world->fruits()) {
      nearest = std::min(nearest, (fruit->center_W - layout[i]).norm());
    }
    EXPECT_LT(nearest, 1.5e-3) << "layout row " << i << " of scenario " << scenario << " at "
                               << layout[i].transpose();
  }
  // And the other way: no fruit of the world is missing from the layout (with the counts equal,
  // the matching is one to one).
  for (const auto* fruit : world->fruits()) {
    double nearest = 1e9;
    for (const Eigen::Vector3d& c : layout)
      nearest = std::min(nearest, (fruit->center_W - c).norm());
    EXPECT_LT(nearest, 1.5e-3) << "fruit " << fruit->id << " of scenario " << scenario;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, ScenarioLayoutTest, ::testing::Values(1, 2, 3),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "scenario" + std::to_string(info.param);
                         });

TEST(ScenarioTest, SamePlantSeedGivesIdenticalWorld) {
  const Scenario scenario = LoadScenario(RepoPath("scenarios/scenario1.yaml"));
  const auto a = World::Create(scenario);
  const auto b = World::Create(scenario);
  EXPECT_EQ(a->mjcf(), b->mjcf());
  Scenario other = scenario;
  other.config.plant_seed += 1;
  EXPECT_NE(World::Create(other)->mjcf(), a->mjcf()) << "another seed must give other plants";
}

// A CompiledModelStore in memory that counts what it is asked.
class MemoryStore : public CompiledModelStore {
 public:
  std::optional<std::string> Load(const std::string& key) override {
    ++loads;
    const auto it = bytes.find(key);
    if (it == bytes.end()) return std::nullopt;
    return it->second;
  }
  void Save(const std::string& key, const std::string& b) override {
    ++saves;
    bytes[key] = b;
  }
  std::map<std::string, std::string> bytes;
  int loads = 0, saves = 0;
};

// The model in MuJoCo's binary format: equal bytes, equal models.
std::string MjbOf(const World& world) {
  const mjModel* model = internal::Model(world);
  std::string mjb(static_cast<size_t>(mj_sizeModel(model)), '\0');
  mj_saveModel(model, nullptr, mjb.data(), static_cast<int>(mjb.size()));
  return mjb;
}

TEST(CompiledModelStoreTest, AStoredModelIsTheCompiledModelFieldForField) {
  const Scenario scenario = LoadScenario(RepoPath("scenarios/scenario1.yaml"));
  MemoryStore store;
  const auto compiled = World::Create(scenario, &store);
  EXPECT_FALSE(compiled->model_from_store()) << "an empty store cannot hold the model";
  ASSERT_EQ(store.saves, 1) << "the compiled model was not saved";
  const auto stored = World::Create(scenario, &store);
  EXPECT_TRUE(stored->model_from_store()) << "the second world compiled its model again";
  EXPECT_EQ(store.saves, 1) << "a model read from the store was saved again";
  EXPECT_TRUE(MjbOf(*stored) == MjbOf(*compiled)) << "the stored model differs from the compiled";
  EXPECT_TRUE(MjbOf(*World::Create(scenario)) == MjbOf(*compiled));
}

TEST(CompiledModelStoreTest, AnotherWorldHasAKeyOfItsOwn) {
  Scenario scenario = LoadScenario(RepoPath("scenarios/scenario1.yaml"));
  MemoryStore store;
  World::Create(scenario, &store);
  scenario.config.plant_seed += 1;
  const auto other = World::Create(scenario, &store);
  EXPECT_FALSE(other->model_from_store()) << "other plants were given the first world's model";
  EXPECT_EQ(store.bytes.size(), 2u);
}

TEST(CompiledModelStoreTest, StoredBytesThatDoNotReadBackWholeAreCompiledAgain) {
  const Scenario scenario = LoadScenario(RepoPath("scenarios/scenario1.yaml"));
  MemoryStore store;
  const std::string expected = MjbOf(*World::Create(scenario, &store));
  ASSERT_EQ(store.bytes.size(), 1u);
  const std::string key = store.bytes.begin()->first;
  const std::string good = store.bytes.begin()->second;
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 1;
  for (const std::string& bad :
       {std::string("not a model"), good.substr(0, good.size() - 1), good + "x", flipped}) {
    store.bytes[key] = bad;
    const int saves = store.saves;
    const auto world = World::Create(scenario, &store);
    EXPECT_FALSE(world->model_from_store()) << "a damaged " << bad.size() << "-byte model was used";
    EXPECT_TRUE(MjbOf(*world) == expected);
    EXPECT_EQ(store.saves, saves + 1) << "the damaged model was not replaced";
    EXPECT_EQ(store.bytes[key], good);
  }
}

// The message of the InputError that loading `yaml` throws, with the scenario folder as "TMP".
std::string LoadError(const std::string& name, const std::string& yaml) {
  try {
    InlineScenario(name, yaml);
  } catch (const InputError& e) {
    std::string message = e.what();
    const std::string& dir = testing::ScenarioTempDir();
    if (message.rfind(dir, 0) == 0) message = "TMP" + message.substr(dir.size());
    return message;
  }
  return "no error";
}

TEST(ScenarioErrorTest, UnknownKeyNamesFileLineAndPath) {
  const std::string error = LoadError("unknown_key", "camera:\n  hfov: 80\n");
  EXPECT_EQ(error,
            "TMP/unknown_key.yaml:4:3: camera.hfov: unknown key (did you mean "
            "'hfov_deg'?)");
}

TEST(ScenarioErrorTest, WrongTypeNamesFileLineAndPath) {
  const std::string error =
      LoadError("wrong_type", "noise:\n  paper:\n    blur:\n      enabled: sometimes\n");
  EXPECT_EQ(error,
            "TMP/wrong_type.yaml:6:16: noise.paper.blur.enabled: expected true or "
            "false, got 'sometimes'");
}

TEST(ScenarioErrorTest, NegativeSizeNamesFileLineAndPath) {
  const std::string error = LoadError("negative", "camera: {min_range_m: -0.1}\n");
  EXPECT_EQ(error, "TMP/negative.yaml:3:23: camera.min_range_m = -0.1; violated: > 0");
}

TEST(ScenarioErrorTest, MissingTemplateFileNamesTheKey) {
  const std::string error =
      LoadError("missing_template", "plants:\n  - {name: p, template: no_such_plant}\n");
  const std::string prefix = "TMP/missing_template.yaml:4:25: plants[0].template: file not found: ";
  const std::string suffix = "/models/plants/no_such_plant.yaml";
  EXPECT_EQ(error.substr(0, prefix.size()), prefix) << error;
  ASSERT_GE(error.size(), suffix.size()) << error;
  EXPECT_EQ(error.substr(error.size() - suffix.size()), suffix) << error;
}

TEST(ScenarioErrorTest, MissingScenarioFileIsNamed) {
  try {
    LoadScenario("/nonexistent/nbvsc_no_such_scenario.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/nbvsc_no_such_scenario.yaml: cannot open file");
  }
}

TEST(ScenarioErrorTest, HomeJointCountMustMatchTheRobot) {
  const Scenario scenario = InlineScenario("home_count", "arm: {home_joints: [0, 0, 0]}\n");
  try {
    World::Create(scenario);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              testing::ScenarioTempDir() +
                  "/home_count.yaml: arm.home_joints has 3 values; the robot has 6 joints");
  }
}

}  // namespace
}  // namespace nbv::sim
