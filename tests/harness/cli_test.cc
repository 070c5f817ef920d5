#include "experiments/harness/commands.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/harness/image_io.h"
#include "experiments/harness/ply_io.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code;
  std::string out;
  std::string err;
};

CliRun Cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = RunCli(args, out, err);
  return {code, out.str(), err.str()};
}

std::string Repo(const std::string& relative) {
  return std::string(NBV_SOURCE_DIR) + "/" + relative;
}

TEST(CliTest, HelpListsCommands) {
  const CliRun run = Cli({"--help"});
  EXPECT_EQ(run.code, 0);
  EXPECT_NE(run.out.find("render"), std::string::npos);
  EXPECT_NE(run.out.find("scenario"), std::string::npos);
  EXPECT_EQ(Cli({"render", "--help"}).code, 0);
}

TEST(CliTest, NoCommandOrUnknownCommandIsUsageError) {
  EXPECT_EQ(Cli({}).code, 2);
  const CliRun run = Cli({"fly"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("unknown command 'fly'"), std::string::npos) << run.err;
}

TEST(CliTest, MissingRequiredOptionIsNamed) {
  const CliRun run = Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml")});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "nbvsc render: missing required option --out\n");
}

TEST(CliTest, BadScenarioFailsWithFileLineAndKey) {
  const std::string path = "/tmp/nbvsc_cli_bad.yaml";
  std::ofstream(path) << "name: bad\ncamera:\n  width: wide\n";
  const CliRun run = Cli({"render", "--scenario", path, "--out", "/tmp/nbvsc_cli_unused"});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err,
            "nbvsc render: /tmp/nbvsc_cli_bad.yaml:3:10: camera.width: expected an "
            "integer, got 'wide'\n");
  EXPECT_FALSE(fs::exists("/tmp/nbvsc_cli_unused")) << "nothing is written for bad input";
}

TEST(CliTest, BadOverrideFailsBeforeAnyWork) {
  const CliRun run = Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--set",
                          "noise.gaussian.relative_sigma=-1", "--out", "/tmp/nbvsc_cli_unused2"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("(--set): noise.gaussian.relative_sigma = -1; violated: in [0, 0.1]"),
            std::string::npos)
      << run.err;
}

TEST(CliTest, WrongJointCountIsUsageError) {
  const CliRun run = Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--joints",
                          "0,0,0", "--out", "/tmp/nbvsc_cli_joints"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--joints: expected 6 values"), std::string::npos) << run.err;
}

TEST(CliTest, RenderWritesEveryOutput) {
  const std::string dir = "/tmp/nbvsc_cli_render";
  fs::remove_all(dir);
  const CliRun run =
      Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--seed", "3", "--out", dir});
  ASSERT_EQ(run.code, 0) << run.err;
  for (const char* name : {"rgb.png", "depth.png", "fruit_mask.png", "segmentation.png",
                           "labels.png", "overview.png", "cloud.ply"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / name)) << name;
    EXPECT_FALSE(fs::exists(fs::path(dir) / (std::string(name) + ".tmp"))) << name;
  }
  const RgbImage rgb = ReadPngRgb(dir + "/rgb.png");
  EXPECT_EQ(rgb.width(), 640);
  EXPECT_EQ(rgb.height(), 480);
  const PointCloud cloud = ReadPly(dir + "/cloud.ply");
  ASSERT_GT(cloud.size(), 10000u);
  ASSERT_EQ(cloud.is_fruit.size(), cloud.size());
  size_t fruit = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.is_fruit[i]) continue;
    ++fruit;
    EXPECT_EQ(cloud.colors[i], (Eigen::Matrix<std::uint8_t, 3, 1>(255, 0, 0)))
        << "fruit points are red";
  }
  EXPECT_GT(fruit, 500u) << "the home view of scenario 1 shows fruit";
}

TEST(CliTest, ScenarioCommandPrintsFruitsAndVolumes) {
  const CliRun run = Cli({"scenario", Repo("scenarios/scenario1.yaml")});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("4 plants, 14 red fruits"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("volume_ml"), std::string::npos);
}

}  // namespace
}  // namespace nbv::harness
