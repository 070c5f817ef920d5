#include "experiments/harness/cache_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "experiments/harness/provenance.h"
#include "sim/scenario.h"
#include "sim/world.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

sim::Scenario Scenario1() {
  return sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario1.yaml");
}

TEST(CompiledModelCacheTest, TheSecondWorldReadsTheModelTheFirstWrote) {
  ASSERT_FALSE(BuildFingerprint().empty()) << "test premise: this build has a fingerprint";
  const std::string dir = testing::MakeTempDir("model_cache") + "/cache";
  CompiledModelCache first(dir), second(dir);
  EXPECT_FALSE(sim::World::Create(Scenario1(), &first)->model_from_store());
  EXPECT_TRUE(first.warning().empty()) << first.warning();
  EXPECT_TRUE(fs::exists(first.path())) << "the model was not written to " << first.path();
  EXPECT_EQ(fs::path(first.path()).parent_path(), fs::path(dir));
  EXPECT_EQ(fs::path(first.path()).extension(), ".mjb");
  EXPECT_TRUE(sim::World::Create(Scenario1(), &second)->model_from_store())
      << "the second world compiled again instead of reading " << second.path();
  EXPECT_EQ(first.path(), second.path());
  EXPECT_EQ(testing::ReadText(dir + "/.gitignore"), "# nbvsc's cache of derived data\n*\n");
}

TEST(CompiledModelCacheTest, ACacheThatCannotBeWrittenIsAWarningOnly) {
  const std::string file = testing::MakeTempDir("model_cache_unwritable") + "/file";
  std::ofstream(file) << "a file, not a folder";
  CompiledModelCache cache(file + "/cache");
  const auto world = sim::World::Create(Scenario1(), &cache);
  EXPECT_FALSE(cache.warning().empty()) << "no warning for a cache under a file";
  EXPECT_FALSE(world->model_from_store());
}

}  // namespace
}  // namespace nbv::harness
