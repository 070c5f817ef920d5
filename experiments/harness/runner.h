#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/config/archive.h"
#include "experiments/harness/experiment.h"

// The experiment runner (`nbvsc run`): expands an experiment into a manifest, runs each trial in
// its own child process (`nbvsc run-trial`), at most `jobs` at once, and resumes where it stopped.
//
// Output folder layout (docs/runner.md):
//   DIR/manifest.json        the expanded experiment, written first
//   DIR/experiment.yaml      a copy of the experiment file
//   DIR/status.csv           one row per trial: complete / failed / pending, wall time, memory
//   DIR/trials/<id>/         the trial's outputs (views.csv, fruits.csv, shapes.csv, PLYs,
//                            summary.json last), its stdout.log and stderr.log, and run.json,
//                            what the runner saw of the child process
//   DIR/cache/               the trials' shared derived data (the ground truth's fits)

namespace nbv::harness {

// DIR/trials/<id>.
std::string TrialDir(const std::string& out_dir, const std::string& id);

// True when the trial folder holds a complete result of the trial with this config hash: a
// summary.json that reads back, with status "ok" and the same hash.
bool IsComplete(const std::string& trial_dir, const std::string& config_hash);

// What the runner saw of one child process: run.json in the trial's folder.
struct RunRecord {
  std::string id;
  std::string status;  // ok / failed
  int exit_code = 0;   // the child's exit status; -1 when a signal ended it
  int signal = 0;      // the signal that ended the child, 0 for none
  std::string signal_name;
  std::string failure;      // why it failed: summary.json's reason, or the exit status / signal
  std::string stderr_tail;  // the last lines of its stderr.log
  double wall_time_s = 0.0;
  double max_rss_mb = 0.0;  // the child's peak resident memory (wait4's ru_maxrss)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("id", &id);
    a->VisitChoice("status", &status, {"ok", "failed"});
    a->Visit("exit_code", &exit_code);
    a->Visit("signal", &signal);
    a->Visit("signal_name", &signal_name);
    a->Visit("failure", &failure);
    a->Visit("stderr_tail", &stderr_tail);
    a->Visit("wall_time_s", &wall_time_s);
    a->Visit("max_rss_mb", &max_rss_mb);
  }
};

// A row of status.csv.
struct StatusRecord {
  int index = 0;
  std::string id;
  std::string scenario;
  std::string planner;
  std::uint64_t seed = 0;
  std::string status;  // complete / failed / pending
  std::optional<double> wall_time_s;
  std::optional<double> max_rss_mb;
  std::string failure;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("index", &index);
    a->Visit("id", &id);
    a->Visit("scenario", &scenario);
    a->Visit("planner", &planner);
    a->Visit("seed", &seed);
    a->VisitChoice("status", &status, {"complete", "failed", "pending"});
    a->Visit("wall_time_s", &wall_time_s);
    a->Visit("max_rss_mb", &max_rss_mb);
    a->Visit("failure", &failure);
  }
};

// A row of invocations.csv: one per `nbvsc run` that ran trials (a resumed experiment has
// several), so that the wall time of the whole experiment stays on record.
struct InvocationRecord {
  std::string started_utc;  // ISO 8601, e.g. 2026-12-17T19:40:00Z
  int jobs = 0;
  int cores = 0;         // in the runner's affinity mask
  int already_done = 0;  // trials complete before it started, skipped
  int ran = 0;           // trials it ran to the end (ok or failed)
  int ok = 0;
  int failed = 0;
  std::string stopped_by;  // the signal that stopped it, empty when it ran to the end
  double wall_time_s = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("started_utc", &started_utc);
    a->Visit("jobs", &jobs);
    a->Visit("cores", &cores);
    a->Visit("already_done", &already_done);
    a->Visit("ran", &ran);
    a->Visit("ok", &ok);
    a->Visit("failed", &failed);
    a->Visit("stopped_by", &stopped_by);
    a->Visit("wall_time_s", &wall_time_s);
  }
};

struct RunnerOptions {
  std::string experiment_path;
  std::string out_dir;
  int jobs = 1;  // child processes at once (>= 1)
  // Replace the results of a different experiment in out_dir (and use a non-empty folder that
  // holds none).
  bool force = false;
  // Write the manifest (and status.csv) and stop, for external schedulers.
  bool manifest_only = false;
  std::string executable = "/proc/self/exe";  // the nbvsc binary the children run
  // A redrawn status line (true) or a plain line per finished trial (false).
  bool terminal = false;
};

// Runs the experiment. Returns the exit code: 0 when every trial is complete, 1 when some trial
// failed, 130 / 143 when SIGINT / SIGTERM stopped it (children are stopped; nothing incomplete is
// taken as complete, and the same command resumes). Bad input (experiment file, a folder holding
// a different experiment) throws nbv::InputError before any trial starts.
int RunExperiment(const RunnerOptions& options, std::ostream& out, std::ostream& err);

// The number of cores this process may run on (sched_getaffinity), at least 1: the default -j.
// Parallelism never changes a result: every trial is its own single-threaded process.
int AvailableCores();

}  // namespace nbv::harness
