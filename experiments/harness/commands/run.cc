#include "experiments/harness/commands/cli_options.h"

#include <unistd.h>

#include <iostream>
#include <ostream>

#include "experiments/harness/runner.h"

// nbvsc run: an experiment, every trial in its own process.

namespace nbv::harness::cli {
namespace {

const char* kRunHelp =
    "Usage: nbvsc run EXPERIMENT --out DIR [-j N] [--force] [--manifest-only]\n"
    "\n"
    "Runs every trial of an experiment file (experiments/*.yaml: scenarios x planners x seeds x\n"
    "budget, optional overrides and a grid of override values), each in its own child process\n"
    "(`nbvsc run-trial`), at most N at once. Writes DIR/manifest.json first (one row per trial:\n"
    "its id and config hash), then DIR/trials/<id>/ per trial and DIR/status.csv.\n"
    "A trial that crashes, is killed or fails is recorded as failed (DIR/trials/<id>/run.json:\n"
    "exit status or signal, the tail of its stderr) and the others go on. Running the same\n"
    "command again skips every complete trial and reruns the rest; SIGINT / SIGTERM stop the\n"
    "children, and the next run resumes. Exit code 0 when every trial is complete, 1 when some\n"
    "failed, 2 for bad input, 130 / 143 when interrupted.\n"
    "Options:\n"
    "  --out DIR         output folder (created); one experiment per folder\n"
    "  -j, --jobs N      trials at once (default: the cores this process may use); each trial\n"
    "                    is single-threaded, and N never changes a result\n"
    "  --force           replace the results of a different experiment in DIR (its trial\n"
    "                    folders that this experiment does not have are deleted)\n"
    "  --manifest-only   write the manifest and stop (for external schedulers: run-trial)\n";

}  // namespace

int RunExperimentCommand(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err) {
  std::vector<std::string> normalized;
  for (size_t i = 0; i < args.size(); ++i) {
    normalized.push_back(args[i] == "-j" ? "--jobs" : args[i]);
  }
  const Options options = ParseOptions(normalized, 1, {"out", "jobs"}, {"force", "manifest-only"});
  if (options.help) {
    out << kRunHelp;
    return 0;
  }
  if (options.positional.size() != 1) throw UsageError("expected one experiment file (see --help)");
  RunnerOptions runner;
  runner.experiment_path = options.positional[0];
  runner.out_dir = Require(options, "out");
  runner.jobs = AvailableCores();
  if (options.Has("jobs")) {
    const std::uint64_t jobs = ParseSeed(options.values.at("jobs"));
    if (jobs < 1 || jobs > 1024) {
      throw UsageError("--jobs expects a number from 1 to 1024, got " + options.values.at("jobs"));
    }
    runner.jobs = static_cast<int>(jobs);
  }
  runner.force = options.Has("force");
  runner.manifest_only = options.Has("manifest-only");
  // The children run this very binary, even if the file is rebuilt meanwhile: /proc/self/exe
  // of the forked child is the runner's own image.
  runner.executable = "/proc/self/exe";
  runner.terminal = &err == &std::cerr && isatty(STDERR_FILENO);
  return RunExperiment(runner, out, err);
}

}  // namespace nbv::harness::cli
