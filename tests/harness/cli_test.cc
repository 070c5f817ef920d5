#include "experiments/harness/commands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Core>

#include "core/common/eigen_blocking.h"
#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "experiments/harness/commands/cli_options.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/image_io.h"
#include "experiments/harness/ply_io.h"
#include "experiments/harness/records.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;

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

TEST(CliTest, PinsEigensBlockingBeforeAnyCommand) {
  Eigen::setCpuCacheSizes(1024, 2048, 4096);  // as if the machine had tiny caches
  Cli({"help"});
  const EigenCacheSizes in_use = EigenCacheSizesInUse();
  EXPECT_EQ(in_use.l1, kPinnedEigenCaches.l1);
  EXPECT_EQ(in_use.l2, kPinnedEigenCaches.l2);
  EXPECT_EQ(in_use.l3, kPinnedEigenCaches.l3);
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
  const std::string tmp = testing::MakeTempDir("cli_bad");
  const std::string path = tmp + "/bad.yaml";
  std::ofstream(path) << "name: bad\ncamera:\n  width: wide\n";
  const CliRun run = Cli({"render", "--scenario", path, "--out", tmp + "/unused"});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "nbvsc render: " + path +
                         ":3:10: camera.width: expected an "
                         "integer, got 'wide'\n");
  EXPECT_FALSE(fs::exists(tmp + "/unused")) << "nothing is written for bad input";
}

TEST(CliTest, BadOverrideFailsBeforeAnyWork) {
  const CliRun run = Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--set",
                          "noise.paper.gaussian.relative_sigma=-1", "--out",
                          testing::MakeTempDir("cli_unused") + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(
      run.err.find("(--set): noise.paper.gaussian.relative_sigma = -1; violated: in [0, 0.1]"),
      std::string::npos)
      << run.err;
}

TEST(CliTest, WrongJointCountIsUsageError) {
  const CliRun run = Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--joints",
                          "0,0,0", "--out", testing::MakeTempDir("cli_joints") + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--joints: expected 6 values"), std::string::npos) << run.err;
}

TEST(CliTest, RenderLookFromNeedsLookAt) {
  const CliRun run = Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--look-from",
                          "0,0,1", "--out", testing::MakeTempDir("cli_look") + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--look-from and --look-at go together"), std::string::npos) << run.err;
}

TEST(CliTest, RenderWritesEveryOutput) {
  const std::string dir = testing::MakeTempDir("cli_render");
  const CliRun run =
      Cli({"render", "--scenario", Repo("scenarios/scenario1.yaml"), "--seed", "3", "--out", dir});
  ASSERT_EQ(run.code, 0) << run.err;
  for (const char* name : {"rgb.png", "depth.png", "depth_ideal.png", "fruit_mask.png",
                           "segmentation.png", "labels.png", "overview.png", "cloud.ply"}) {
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

namespace nbv::harness {
namespace {

std::vector<std::string> CsvLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(CliTest, ReconstructWritesAViewRowPerViewAndAFruitRowPerFruit) {
  const std::string dir = testing::MakeTempDir("cli_reconstruct");
  const CliRun run = Cli({"reconstruct", "--scenario", Repo("scenarios/scenario1.yaml"), "--views",
                          Repo("tests/data/two_views.yaml"), "--out", dir});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto views = CsvLines(dir + "/views.csv");
  ASSERT_EQ(views.size(), 3u) << "header + one row per view";
  const auto fruits = CsvLines(dir + "/fruits.csv");
  ASSERT_EQ(fruits.size(), 15u) << "header + the 14 fruits of scenario 1";
  for (const auto& line : views) EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  for (const auto& line : fruits) EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  const PointCloud surface = ReadPly(dir + "/tsdf_surface.ply");
  EXPECT_GT(surface.size(), 100u) << "the views see fruit";
  ASSERT_EQ(surface.normals.size(), surface.size()) << "the surface PLY carries nx ny nz";
  size_t unit = 0;
  for (const Eigen::Vector3d& n : surface.normals) {
    EXPECT_TRUE(n.isZero(0.0) || std::abs(n.norm() - 1.0) < 1e-6) << "normal " << n.transpose();
    unit += n.isZero(0.0) ? 0 : 1;
  }
  EXPECT_GT(unit, surface.size() * 99 / 100) << "almost every surface point has a normal";
  EXPECT_NE(run.out.find("final: "), std::string::npos) << run.out;
}

TEST(CliTest, ReconstructRejectsABadViewsFile) {
  const std::string tmp = testing::MakeTempDir("cli_bad_views");
  const std::string path = tmp + "/views.yaml";
  std::ofstream(path) << "views:\n  - {position_m: [0, 0, 1], look_at: [0, 1, 1]}\n";
  const CliRun run = Cli({"reconstruct", "--scenario", Repo("scenarios/scenario1.yaml"), "--views",
                          path, "--out", tmp + "/unused"});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "nbvsc reconstruct: " + path +
                         ":2:29: views[0].look_at: "
                         "unknown key (did you mean 'look_at_m'?)\n");
}

}  // namespace
}  // namespace nbv::harness

namespace nbv::harness {
namespace {

TEST(CliTest, ReconstructRejectsABadConfigFile) {
  const std::string tmp = testing::MakeTempDir("cli_bad_config");
  const std::string path = tmp + "/reconstruction.yaml";
  std::ofstream(path) << "completion:\n  max_fit_points: 5\n";
  const CliRun run =
      Cli({"reconstruct", "--scenario", Repo("scenarios/scenario1.yaml"), "--views",
           Repo("tests/data/two_views.yaml"), "--config", path, "--out", tmp + "/unused"});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "nbvsc reconstruct: " + path +
                         ":2:19: "
                         "completion.max_fit_points: must be 0 (all points) or at least 10\n");
}

// A side view of capsicum_plant_6 from 0.3 m in front of it: 8 IK solutions, a straight path.
const char* kReachablePose = "0.25,0.25,0.5,0.70710678,-0.70710678,0,0";

TEST(CliTest, MoveReportsIkPlanExecutionAndWritesTheOverview) {
  const std::string dir = testing::MakeTempDir("cli_move");
  const CliRun run = Cli({"move", "--scenario", Repo("scenarios/scenario1.yaml"), "--camera-pose",
                          kReachablePose, "--out", dir});
  ASSERT_EQ(run.code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("start joints"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("IK: 8 solutions"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("chosen goal joints"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("trajectory: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("plant contacts"), std::string::npos) << run.out;
  const RgbImage overview = ReadPngRgb(dir + "/overview.png");
  EXPECT_EQ(overview.width(), 1600) << "start and goal side by side";
  EXPECT_EQ(overview.height(), 600);
}

TEST(CliTest, MoveToAnUnreachablePoseIsExitCodeThreeWithTheReason) {
  const std::string dir = testing::MakeTempDir("cli_move_unreachable");
  const CliRun run = Cli({"move", "--scenario", Repo("scenarios/scenario1.yaml"), "--camera-pose",
                          "3,0.5,1,1,0,0,0", "--out", dir});
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("no motion: unreachable: no IK solution"), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(dir + "/overview.png")) << "the overview shows the start anyway";
}

TEST(CliTest, MoveRejectsMalformedCameraPoses) {
  const std::string scenario = Repo("scenarios/scenario1.yaml");
  CliRun run = Cli({"move", "--scenario", scenario, "--camera-pose", "1,2,3", "--out",
                    testing::MakeTempDir("cli_move_bad") + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("expected 7 values x,y,z,qw,qx,qy,qz, got 3"), std::string::npos)
      << run.err;
  run = Cli({"move", "--scenario", scenario, "--camera-pose", "0,0,1,2,0,0,0", "--out",
             testing::MakeTempDir("cli_move_bad") + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("unit length"), std::string::npos) << run.err;
  run = Cli({"move", "--scenario", scenario, "--camera-pose", kReachablePose, "--from", "0,0",
             "--out", testing::MakeTempDir("cli_move_bad") + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--from: expected 6 values"), std::string::npos) << run.err;
}

TEST(CliTest, ScenarioExportWritesTheGroundTruthOfEveryFruit) {
  const std::string dir = testing::MakeTempDir("cli_export");
  const CliRun run = Cli({"scenario", Repo("scenarios/scenario1.yaml"), "--export", dir});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto truth = config::FromCsv<TruthRecord>(ReadText(dir + "/truth.csv"), dir + "/truth.csv");
  ASSERT_EQ(truth.size(), 14u) << "the 14 fruits of scenario 1";
  for (const TruthRecord& t : truth) {
    const std::string stem = dir + "/fruit_" + std::to_string(t.fruit_id);
    EXPECT_EQ(ReadPly(stem + "_surface.ply").size(), static_cast<size_t>(t.surface_samples));
    EXPECT_GE(t.surface_samples, 2000) << "the Chamfer reference is dense";
    EXPECT_TRUE(fs::exists(stem + "_mesh.ply")) << stem;
    EXPECT_EQ(t.fit_outcome, "converged") << "fruit " << t.fruit_id;
    // The superellipsoid fitted to the true surface sits on the fruit and has about its volume.
    const Eigen::Vector3d c(t.center_x_m, t.center_y_m, t.center_z_m);
    const Eigen::Vector3d f(t.fit_center_x_m, t.fit_center_y_m, t.fit_center_z_m);
    EXPECT_LT((c - f).norm(), 0.01) << "fruit " << t.fruit_id;
    EXPECT_NEAR(t.fit_volume_ml / t.mesh_volume_ml, 1.0, 0.15) << "fruit " << t.fruit_id;
  }
}

TEST(CliTest, RunTrialRefusesAnIndexOutsideTheManifest) {
  const std::string dir = testing::MakeTempDir("cli_run_trial");
  ASSERT_EQ(Cli({"run", Repo("experiments/smoke.yaml"), "--out", dir, "--manifest-only"}).code, 0);
  const CliRun run =
      Cli({"run-trial", "--manifest", dir + "/manifest.json", "--index", "9", "--out", dir});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "nbvsc run-trial: --index 9: the manifest has 9 trials (0 to 8)\n");
}

TEST(CliTest, RunTrialRefusesATrialWhoseConfigNoLongerHasTheManifestsHash) {
  const std::string dir = testing::MakeTempDir("cli_run_trial_hash");
  ASSERT_EQ(Cli({"run", Repo("experiments/smoke.yaml"), "--out", dir, "--manifest-only"}).code, 0);
  Manifest manifest = config::LoadJsonFile<Manifest>(dir + "/manifest.json");
  manifest.trials[0].overrides.push_back("planner.alpha=0.3");  // as if a file had changed
  std::ofstream(dir + "/edited.json") << config::ToJson(manifest);
  const CliRun run =
      Cli({"run-trial", "--manifest", dir + "/edited.json", "--index", "0", "--out", dir});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("trial scenario1_nbvsc_s0 resolves to config hash"), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir + "/trials/scenario1_nbvsc_s0")) << "nothing ran";
}

TEST(CliTest, RunRejectsABadJobCount) {
  const CliRun run = Cli({"run", Repo("experiments/smoke.yaml"), "--out",
                          testing::MakeTempDir("cli_run_jobs") + "/out", "-j", "0"});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "nbvsc run: --jobs expects a number from 1 to 1024, got 0\n");
}

TEST(CliTest, ShellQuoteMakesOneWordOfAnyPath) {
  EXPECT_EQ(cli::ShellQuote("/a b/c"), "'/a b/c'");
  EXPECT_EQ(cli::ShellQuote("it's"), "'it'\\''s'") << "a quote closes, is escaped, reopens";
  EXPECT_EQ(cli::ShellQuote(""), "''");
}

TEST(CliTest, RunEmitsASlurmJobArrayAndAReportJobAfterIt) {
  // The smoke experiment: 9 trials, so the array runs tasks 0 to 8, at most 4 at once.
  const std::string out = testing::MakeTempDir("cli_run_slurm") + "/out";
  const CliRun run =
      Cli({"run", Repo("experiments/smoke.yaml"), "--emit", "slurm", "--out", out, "--partition",
           "short", "--time", "00:05:00", "--mem", "1500M", "--max-parallel", "4"});
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string trials = ReadText(out + "/slurm/trials.sh");
  for (const char* line : {"#SBATCH --array=0-8%4\n", "#SBATCH --partition=short\n",
                           "#SBATCH --time=00:05:00\n", "#SBATCH --mem=1500M\n",
                           "#SBATCH --cpus-per-task=1\n", "--index \"$SLURM_ARRAY_TASK_ID\""}) {
    EXPECT_NE(trials.find(line), std::string::npos) << line << " in\n" << trials;
  }
  EXPECT_NE(trials.find("/slurm/logs/trial_%a.out"), std::string::npos) << "per-task logs";
  EXPECT_NE(ReadText(out + "/slurm/report.sh").find(" report '"), std::string::npos);
  EXPECT_NE(ReadText(out + "/slurm/submit.sh").find("--dependency=afterok:"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out + "/trials/scenario1_nbvsc_s0/summary.json"))
      << "emitting runs no trial";
}

TEST(CliTest, RunEmitsOneGnuParallelJobPerTrialInManifestOrder) {
  const std::string out = testing::MakeTempDir("cli_run_parallel") + "/out";
  const CliRun run =
      Cli({"run", Repo("experiments/smoke.yaml"), "--emit", "parallel", "--out", out});
  ASSERT_EQ(run.code, 0) << run.err;
  std::istringstream jobs(ReadText(out + "/jobs.txt"));
  int index = 0;
  for (std::string line; std::getline(jobs, line); ++index) {
    EXPECT_NE(line.find(" run-trial --manifest '"), std::string::npos) << line;
    EXPECT_NE(line.find(" --index " + std::to_string(index) + " --out '"), std::string::npos)
        << line;
  }
  EXPECT_EQ(index, 9);
  EXPECT_EQ(Cli({"run", Repo("experiments/smoke.yaml"), "--emit", "pbs", "--out", out}).code, 2);
}

TEST(CliTest, RunWithABadExperimentFileFailsBeforeAnyTrialNamingLineAndKey) {
  const std::string dir = testing::MakeTempDir("cli_run_bad");
  const std::string path = dir + "/bad.yaml";
  std::ofstream(path) << "name: bad\nscenarios: [" << Repo("scenarios/scenario1.yaml")
                      << "]\nplanners: [nbvsc, rpv]\nseeds: [0]\n";
  const CliRun run = Cli({"run", path, "--out", dir + "/out"});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err.rfind("nbvsc run: " + path + ":3:19: planners[1]: 'rpv' is not a planner", 0),
            0u)
      << run.err;
  EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing is written for bad input";
}

}  // namespace
}  // namespace nbv::harness
