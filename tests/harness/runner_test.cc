// The experiment runner as a user runs it: the nbvsc binary in a child process, killed, crashed
// and resumed.
#include "experiments/harness/runner.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/config/csv_archive.h"
#include "core/config/json_archive.h"
#include "experiments/harness/records.h"
#include "tests/harness/test_files.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::WithoutWallTimes;

// Three short trials of scenario 1, one per planner, without PLYs. The path searches' wall-clock
// safety net is an hour: the tests compare two runs of the experiment, and a search that fails
// spends its whole check budget, which in a sanitizer build (about 1 ms a check) came to more than
// the default 60 s, so that the net ended it after fewer checks in one run than in the other.
std::string WriteTinyExperiment(const std::string& dir) {
  const std::string path = dir + "/tiny.yaml";
  std::ofstream(path) << "name: tiny\nscenarios: [" << NBV_SOURCE_DIR
                      << "/scenarios/scenario1.yaml]\nplanners: [nbvsc, rvp, rvp_vpd]\n"
                         "seeds: [0]\nbudget_s: 6\n"
                         "overrides: [write_ply=false, motion.planner.time_limit_s=3600]\n";
  return path;
}

// Starts `nbvsc run EXPERIMENT --out OUT -j JOBS` with stdout and stderr into LOG, with the
// environment variable `env` ("NAME=value") added when given.
pid_t StartRunner(const std::string& experiment, const std::string& out, int jobs,
                  const std::string& log, const std::string& env = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!env.empty()) putenv(const_cast<char*>(env.c_str()));
    const std::string j = std::to_string(jobs);
    freopen(log.c_str(), "w", stdout);
    dup2(fileno(stdout), STDERR_FILENO);
    execl(NBVSC_BINARY, NBVSC_BINARY, "run", experiment.c_str(), "--out", out.c_str(), "-j",
          j.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// The runner's exit code (-signal when a signal ended it).
int Finish(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int RunToEnd(const std::string& experiment, const std::string& out, int jobs,
             const std::string& log, const std::string& env = "") {
  return Finish(StartRunner(experiment, out, jobs, log, env));
}

// The per-trial results that must be identical between two runs of the same experiment.
void ExpectSameResults(const std::string& a, const std::string& b) {
  const Manifest m = config::LoadJsonFile<Manifest>(a + "/manifest.json");
  for (const TrialSpec& t : m.trials) {
    for (const char* file : {"views.csv", "fruits.csv", "shapes.csv"}) {
      EXPECT_EQ(WithoutWallTimes(ReadText(TrialDir(a, t.id) + "/" + file)),
                WithoutWallTimes(ReadText(TrialDir(b, t.id) + "/" + file)))
          << t.id << "/" << file;
    }
    const auto sa = config::LoadJsonFile<TrialSummary>(TrialDir(a, t.id) + "/summary.json");
    const auto sb = config::LoadJsonFile<TrialSummary>(TrialDir(b, t.id) + "/summary.json");
    EXPECT_EQ(config::ToJson(sa.metrics), config::ToJson(sb.metrics)) << t.id;
    EXPECT_EQ(sa.views, sb.views) << t.id;
    EXPECT_EQ(sa.plan_length_s, sb.plan_length_s) << t.id;
    EXPECT_EQ(sa.config_hash, sb.config_hash) << t.id;
  }
}

std::vector<StatusRecord> Status(const std::string& out) {
  return config::FromCsv<StatusRecord>(ReadText(out + "/status.csv"), out + "/status.csv");
}

TEST(RunnerTest, SigkillMidExperimentThenRerunGivesTheUninterruptedResults) {
  const std::string dir = testing::MakeTempDir("runner_kill");
  const std::string experiment = WriteTinyExperiment(dir);
  const std::string reference = dir + "/reference", resumed = dir + "/resumed";
  ASSERT_EQ(RunToEnd(experiment, reference, 2, dir + "/reference.log"), 0)
      << ReadText(dir + "/reference.log");

  // One trial at a time; kill the runner once the first trial is complete and the second is
  // running.
  const pid_t runner = StartRunner(experiment, resumed, 1, dir + "/killed.log");
  // Whatever the test's outcome, no runner outlives it.
  struct KillAtExit {
    pid_t pid;
    bool reaped = false;
    ~KillAtExit() {
      if (!reaped) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  } guard{runner};
  const Manifest m = config::LoadJsonFile<Manifest>(reference + "/manifest.json");
  const std::string first = TrialDir(resumed, m.trials[0].id);
  const std::string second = TrialDir(resumed, m.trials[1].id);
  // A guard against a hang, not a timing check: generous enough for sanitizer builds.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(20);
  while (!(fs::exists(first + "/summary.json") && fs::exists(second + "/stderr.log")) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(fs::exists(first + "/summary.json")) << "the first trial never finished";
  kill(runner, SIGKILL);
  EXPECT_EQ(Finish(runner), -SIGKILL);
  guard.reaped = true;
  // The trial that was running dies with the runner (it must not write on into the folder).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(fs::exists(second + "/summary.json"))
      << "the second trial went on after its runner was killed";

  ASSERT_EQ(RunToEnd(experiment, resumed, 1, dir + "/resumed.log"), 0)
      << ReadText(dir + "/resumed.log");
  const std::string log = ReadText(dir + "/resumed.log");
  EXPECT_NE(log.find("1 complete, 2 to run"), std::string::npos)
      << "the complete trial is kept, the partial one rerun:\n"
      << log;
  ExpectSameResults(reference, resumed);
  // The killed runner left no row; the resumed one records what it did.
  const auto invocations = config::FromCsv<InvocationRecord>(ReadText(resumed + "/invocations.csv"),
                                                             resumed + "/invocations.csv");
  ASSERT_EQ(invocations.size(), 1u);
  EXPECT_EQ(invocations[0].already_done, 1);
  EXPECT_EQ(invocations[0].ran, 2);
  EXPECT_EQ(invocations[0].ok, 2);
  EXPECT_EQ(invocations[0].jobs, 1);
  EXPECT_EQ(invocations[0].stopped_by, "");
  EXPECT_GT(invocations[0].wall_time_s, 0.0);
  EXPECT_EQ(invocations[0].started_utc.size(), 20u) << invocations[0].started_utc;

  // A third run has nothing to do, and says so.
  ASSERT_EQ(RunToEnd(experiment, resumed, 2, dir + "/again.log"), 0);
  EXPECT_NE(ReadText(dir + "/again.log").find("nothing to do"), std::string::npos)
      << ReadText(dir + "/again.log");
}

TEST(RunnerTest, CrashedTrialIsRecordedWithItsSignalAndARerunCompletesIt) {
  const std::string dir = testing::MakeTempDir("runner_crash");
  const std::string experiment = WriteTinyExperiment(dir);
  const std::string out = dir + "/out";
  const std::string crashing = "scenario1_rvp_s0";
  EXPECT_EQ(
      RunToEnd(experiment, out, 2, dir + "/crash.log", "NBVSC_FAULT=abort:" + crashing + ":1"), 1)
      << "the runner's exit code says that a trial failed:\n"
      << ReadText(dir + "/crash.log");
  for (const StatusRecord& s : Status(out)) {
    EXPECT_EQ(s.status, s.id == crashing ? "failed" : "complete") << s.id << ": " << s.failure;
  }
  const RunRecord run = config::LoadJsonFile<RunRecord>(TrialDir(out, crashing) + "/run.json");
  EXPECT_EQ(run.status, "failed");
  EXPECT_EQ(run.signal, SIGABRT);
  EXPECT_EQ(run.signal_name, "SIGABRT");
  EXPECT_EQ(run.failure, "killed by SIGABRT");
  EXPECT_FALSE(fs::exists(TrialDir(out, crashing) + "/summary.json"));
  EXPECT_NE(ReadText(dir + "/crash.log").find(crashing + " FAILED: killed by SIGABRT"),
            std::string::npos)
      << ReadText(dir + "/crash.log");

  // Without the fault, a rerun runs only the crashed trial and completes it.
  ASSERT_EQ(RunToEnd(experiment, out, 2, dir + "/rerun.log"), 0) << ReadText(dir + "/rerun.log");
  EXPECT_NE(ReadText(dir + "/rerun.log").find("2 complete, 1 to run"), std::string::npos)
      << ReadText(dir + "/rerun.log");
  for (const StatusRecord& s : Status(out)) EXPECT_EQ(s.status, "complete") << s.id;
  EXPECT_TRUE(
      IsComplete(TrialDir(out, crashing),
                 config::LoadJsonFile<Manifest>(out + "/manifest.json").trials[1].config_hash));
}

TEST(RunnerTest, TrialThatThrowsWritesAFailedSummaryWithTheReason) {
  const std::string dir = testing::MakeTempDir("runner_throw");
  const std::string experiment = WriteTinyExperiment(dir);
  const std::string out = dir + "/out";
  EXPECT_EQ(RunToEnd(experiment, out, 2, dir + "/log", "NBVSC_FAULT=throw:scenario1_nbvsc_s0:0"),
            1);
  const std::string trial = TrialDir(out, "scenario1_nbvsc_s0");
  const TrialSummary summary = config::LoadJsonFile<TrialSummary>(trial + "/summary.json");
  EXPECT_EQ(summary.status, "failed");
  EXPECT_EQ(summary.failure, "injected fault (NBVSC_FAULT) at view 0");
  EXPECT_EQ(summary.views, 1) << "the views before the failure are kept";
  const RunRecord run = config::LoadJsonFile<RunRecord>(trial + "/run.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.failure, "exit code 1: injected fault (NBVSC_FAULT) at view 0");
  EXPECT_NE(run.stderr_tail.find("trial failed after 1 views"), std::string::npos)
      << run.stderr_tail;
}

TEST(RunnerTest, FolderOfADifferentExperimentIsRefusedUnlessForced) {
  const std::string dir = testing::MakeTempDir("runner_other");
  const std::string out = dir + "/out";
  const std::string a = dir + "/a.yaml", b = dir + "/b.yaml";
  const std::string common = std::string("scenarios: [") + NBV_SOURCE_DIR +
                             "/scenarios/scenario1.yaml]\nplanners: [rvp]\nseeds: [0]\n";
  std::ofstream(a) << "name: a\n" << common << "budget_s: 6\n";
  std::ofstream(b) << "name: b\n" << common << "budget_s: 7\n";
  RunnerOptions options;
  options.experiment_path = a;
  options.out_dir = out;
  options.manifest_only = true;
  std::ostringstream sink;
  ASSERT_EQ(RunExperiment(options, sink, sink), 0);
  options.experiment_path = b;
  try {
    RunExperiment(options, sink, sink);
    FAIL() << "a folder of another experiment must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds the results of a different experiment ('a'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  options.force = true;
  EXPECT_EQ(RunExperiment(options, sink, sink), 0);
  EXPECT_EQ(config::LoadJsonFile<Manifest>(out + "/manifest.json").experiment, "b");
}

// `nbvsc run EXPERIMENT --emit parallel --out OUT` (the manifest and OUT/jobs.txt), then GNU
// parallel over the job list with a joblog; `env` ("NAME=value") is set for the jobs. Returns
// parallel's exit code (the number of failed jobs, up to 100).
int RunThroughGnuParallel(const std::string& experiment, const std::string& out,
                          const std::string& log, const std::string& env = "", bool emit = true) {
  if (emit) {
    const std::string command = std::string(NBVSC_BINARY) + " run " + experiment +
                                " --emit parallel --out " + out + " > " + log + " 2>&1";
    if (std::system(command.c_str()) != 0) return -1;
  }
  const std::string command = env + (env.empty() ? "" : " ") + "parallel --joblog " + out +
                              "/joblog.txt --resume-failed -j 2 < " + out + "/jobs.txt >> " + log +
                              " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Lines of GNU parallel's joblog after its header.
int JoblogEntries(const std::string& out) {
  std::istringstream in(ReadText(out + "/joblog.txt"));
  int lines = 0;
  for (std::string line; std::getline(in, line);) lines += !line.empty();
  return lines - 1;
}

TEST(RunnerTest, TrialsRunThroughGnuParallelGiveTheRunnersResults) {
  const std::string dir = testing::MakeTempDir("runner_parallel");
  const std::string experiment = WriteTinyExperiment(dir);
  ASSERT_EQ(RunToEnd(experiment, dir + "/builtin", 2, dir + "/builtin.log"), 0)
      << ReadText(dir + "/builtin.log");
  ASSERT_EQ(RunThroughGnuParallel(experiment, dir + "/parallel", dir + "/parallel.log"), 0)
      << ReadText(dir + "/parallel.log");
  EXPECT_EQ(JoblogEntries(dir + "/parallel"), 3) << "one job per trial";
  ExpectSameResults(dir + "/builtin", dir + "/parallel");
}

TEST(RunnerTest, GnuParallelResumesOnlyTheFailedTrial) {
  // The rvp trial fails at its first view; parallel --resume-failed then reruns that job alone
  // (jobs.txt keeps the manifest's order, which is how parallel matches jobs).
  const std::string dir = testing::MakeTempDir("runner_parallel_resume");
  const std::string experiment = WriteTinyExperiment(dir);
  const std::string out = dir + "/parallel";
  EXPECT_EQ(RunThroughGnuParallel(experiment, out, dir + "/first.log",
                                  "NBVSC_FAULT=throw:scenario1_rvp_s0:0"),
            1)
      << "one job failed: " << ReadText(dir + "/first.log");
  EXPECT_EQ(JoblogEntries(out), 3);
  EXPECT_EQ(RunThroughGnuParallel(experiment, out, dir + "/second.log", "", /*emit=*/false), 0)
      << ReadText(dir + "/second.log");
  EXPECT_EQ(JoblogEntries(out), 4) << "only the failed job ran again";
  ASSERT_EQ(RunToEnd(experiment, dir + "/builtin", 2, dir + "/builtin.log"), 0);
  ExpectSameResults(dir + "/builtin", out);
}

}  // namespace
}  // namespace nbv::harness
