#include "experiments/harness/evaluation.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

// Scenario 1's world (its fruits and their surface samples), built once for these tests.
const sim::World& Scenario1World() {
  static const std::unique_ptr<sim::World> world = sim::World::Create(
      sim::LoadScenario(std::string(NBV_SOURCE_DIR) + "/scenarios/scenario1.yaml"));
  return *world;
}

// True when the two truths hold the same fits, bit for bit.
::testing::AssertionResult SameFits(const std::vector<FruitTruth>& a,
                                    const std::vector<FruitTruth>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << a.size() << " fruits against " << b.size();
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const Superellipsoid& s = a[i].fitted;
    const Superellipsoid& t = b[i].fitted;
    const bool same =
        a[i].id == b[i].id && a[i].fit_outcome == b[i].fit_outcome &&
        std::memcmp(s.semi_axes_m.data(), t.semi_axes_m.data(), 3 * sizeof(double)) == 0 &&
        std::memcmp(&s.e1, &t.e1, sizeof(double)) == 0 &&
        std::memcmp(&s.e2, &t.e2, sizeof(double)) == 0 &&
        std::memcmp(s.T_W_S.matrix().data(), t.T_W_S.matrix().data(), 16 * sizeof(double)) == 0 &&
        std::memcmp(&a[i].fitted_volume_m3, &b[i].fitted_volume_m3, sizeof(double)) == 0;
    if (!same) {
      return ::testing::AssertionFailure()
             << "fruit " << a[i].id << ": fit " << s.semi_axes_m.transpose() << " e " << s.e1 << " "
             << s.e2 << " against " << t.semi_axes_m.transpose() << " e " << t.e1 << " " << t.e2;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(TruthCacheTest, FitsReadFromTheCacheAreBitForBitTheFitsComputedAgain) {
  const sim::World& world = Scenario1World();
  const completion::FitConfig config;
  const std::vector<FruitTruth> fitted = MakeFruitTruth(world, config);
  ASSERT_FALSE(fitted.empty());
  const std::string dir = testing::MakeTempDir("truth_cache") + "/cache";
  TruthCacheUse first, second;
  const std::vector<FruitTruth> written = MakeFruitTruth(world, config, dir, &first);
  const std::vector<FruitTruth> read = MakeFruitTruth(world, config, dir, &second);
  EXPECT_FALSE(first.hit) << "an empty cache cannot hold the fits";
  EXPECT_TRUE(fs::exists(first.path)) << "the fits were not written to " << first.path;
  EXPECT_TRUE(first.warning.empty()) << first.warning;
  EXPECT_TRUE(second.hit) << "the second call fitted again instead of reading " << second.path;
  EXPECT_EQ(first.path, second.path);
  EXPECT_TRUE(SameFits(fitted, written));
  EXPECT_TRUE(SameFits(fitted, read));
}

TEST(TruthCacheTest, AFileThatDoesNotReadBackIsFittedAgainAndRewritten) {
  const sim::World& world = Scenario1World();
  const completion::FitConfig config;
  const std::string dir = testing::MakeTempDir("truth_cache_bad");
  TruthCacheUse use;
  const std::vector<FruitTruth> fitted = MakeFruitTruth(world, config, dir, &use);
  const std::string path = use.path;
  for (const std::string& bad : {std::string("not a cache"), testing::ReadText(path) + "x",
                                 testing::ReadText(path).substr(0, 100)}) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
    EXPECT_TRUE(SameFits(fitted, MakeFruitTruth(world, config, dir, &use)));
    EXPECT_FALSE(use.hit) << "a " << bad.size() << "-byte file was taken for the fits";
    MakeFruitTruth(world, config, dir, &use);
    EXPECT_TRUE(use.hit) << "the file was not rewritten";
  }
}

TEST(TruthCacheTest, AnotherFitConfigHasAFileOfItsOwn) {
  const sim::World& world = Scenario1World();
  const std::string dir = testing::MakeTempDir("truth_cache_config");
  completion::FitConfig config;
  TruthCacheUse a, b;
  MakeFruitTruth(world, config, dir, &a);
  config.max_iterations = 7;
  const std::vector<FruitTruth> fewer = MakeFruitTruth(world, config, dir, &b);
  EXPECT_NE(a.path, b.path);
  EXPECT_FALSE(b.hit) << "fits of another config were read from " << b.path;
  EXPECT_TRUE(SameFits(MakeFruitTruth(world, config), fewer));
}

TEST(TruthCacheTest, TheCacheFolderIgnoresItselfInGit) {
  const std::string dir = testing::MakeTempDir("truth_cache_git") + "/cache";
  MakeFruitTruth(Scenario1World(), completion::FitConfig{}, dir);
  EXPECT_EQ(testing::ReadText(dir + "/.gitignore"), "# nbvsc's cache of derived data\n*\n");
}

TEST(TruthCacheTest, ACacheThatCannotBeWrittenIsAWarningOnly) {
  const sim::World& world = Scenario1World();
  const std::string file = testing::MakeTempDir("truth_cache_unwritable") + "/file";
  std::ofstream(file) << "a file, not a folder";
  TruthCacheUse use;
  const std::vector<FruitTruth> truth =
      MakeFruitTruth(world, completion::FitConfig{}, file + "/cache", &use);
  EXPECT_FALSE(use.warning.empty()) << "no warning for a cache under a file";
  EXPECT_TRUE(SameFits(MakeFruitTruth(world, completion::FitConfig{}), truth));
}

}  // namespace
}  // namespace nbv::harness
