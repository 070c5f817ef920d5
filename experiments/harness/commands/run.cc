#include "experiments/harness/commands/cli_options.h"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <ostream>

#include "core/config/json_archive.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/runner.h"

// nbvsc run: an experiment, every trial in its own process.

namespace nbv::harness::cli {
namespace {

const char* kRunHelp =
    "Usage: nbvsc run EXPERIMENT --out DIR [-j N] [--force] [--manifest-only]\n"
    "                 [--emit parallel|slurm [--partition P] [--time T] [--mem M]\n"
    "                  [--max-parallel N]]\n"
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
    "  --manifest-only   write the manifest and stop (for external schedulers: run-trial)\n"
    "  --emit parallel   with the manifest, write DIR/jobs.txt: one `nbvsc run-trial` command\n"
    "                    per trial, in manifest order, for GNU parallel (docs/runner.md)\n"
    "  --emit slurm      with the manifest, write DIR/slurm/: a job-array script (one task per\n"
    "                    trial), a report job chained with --dependency=afterok, and submit.sh\n"
    "  --partition P, --time HH:MM:SS, --mem M, --max-parallel N\n"
    "                    Slurm limits of each trial task (defaults: the cluster's partition,\n"
    "                    00:30:00, 2G, 16 tasks at once)\n";

void WriteExecutable(const std::filesystem::path& path, const std::string& text) {
  WriteTextFile(path.string(), text);
  std::filesystem::permissions(path,
                               std::filesystem::perms::owner_exec |
                                   std::filesystem::perms::group_exec |
                                   std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
}

// The commands that run the manifest's trials one by one, for external schedulers. Paths are
// absolute; each command runs from the directory the manifest's scenario paths are relative to.
void EmitJobs(const std::string& how, const std::string& out_dir, const Options& options,
              std::ostream& out) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(out_dir);
  const std::string manifest_path = (dir / "manifest.json").string();
  const Manifest manifest = config::LoadJsonFile<Manifest>(manifest_path);
  const std::string cwd = fs::current_path().string();
  const std::string nbvsc = fs::read_symlink("/proc/self/exe").string();
  const size_t n = manifest.trials.size();
  const std::string run_trial =
      ShellQuote(nbvsc) + " run-trial --manifest " + ShellQuote(manifest_path);
  if (how == "parallel") {
    std::string jobs;
    for (size_t i = 0; i < n; ++i) {
      jobs += "cd " + ShellQuote(cwd) + " && " + run_trial + " --index " + std::to_string(i) +
              " --out " + ShellQuote(dir.string()) + "\n";
    }
    WriteTextFile((dir / "jobs.txt").string(), jobs);
    out << "wrote " << (dir / "jobs.txt").string() << ": " << n
        << " trials; run them with\n  parallel --joblog " << (dir / "joblog.txt").string()
        << " --resume-failed -j 2 < " << (dir / "jobs.txt").string() << "\n";
    return;
  }
  const auto option = [&](const std::string& key, const std::string& fallback) {
    return options.Has(key) ? options.values.at(key) : fallback;
  };
  const fs::path slurm = dir / "slurm";
  fs::create_directories(slurm / "logs");
  const std::string partition = options.Has("partition")
                                    ? "#SBATCH --partition=" + options.values.at("partition") + "\n"
                                    : "";
  const std::string header = "#!/bin/bash\n" + partition;
  WriteExecutable(
      slurm / "trials.sh",
      header + "#SBATCH --job-name=nbvsc-" + manifest.experiment + "\n#SBATCH --array=0-" +
          std::to_string(n - 1) + "%" + option("max-parallel", "16") +
          "\n#SBATCH --cpus-per-task=1\n#SBATCH --ntasks=1\n#SBATCH --mem=" + option("mem", "2G") +
          "\n#SBATCH --time=" + option("time", "00:30:00") +
          "\n#SBATCH --output=" + (slurm / "logs" / "trial_%a.out").string() +
          "\n#SBATCH --error=" + (slurm / "logs" / "trial_%a.err").string() +
          "\n# One trial of the manifest per array task (docs/runner.md).\ncd " + ShellQuote(cwd) +
          "\nexec " + run_trial + " --index \"$SLURM_ARRAY_TASK_ID\" --out " +
          ShellQuote(dir.string()) + "\n");
  WriteExecutable(slurm / "report.sh",
                  header + "#SBATCH --job-name=nbvsc-" + manifest.experiment +
                      "-report\n#SBATCH --cpus-per-task=1\n#SBATCH --ntasks=1\n#SBATCH --mem=" +
                      option("mem", "2G") + "\n#SBATCH --time=00:10:00\n#SBATCH --output=" +
                      (slurm / "logs" / "report.out").string() +
                      "\n#SBATCH --error=" + (slurm / "logs" / "report.err").string() +
                      "\n# Runs after every trial task succeeded (afterok).\ncd " +
                      ShellQuote(cwd) + "\nexec " + ShellQuote(nbvsc) + " report " +
                      ShellQuote(dir.string()) + "\n");
  WriteExecutable(slurm / "submit.sh",
                  "#!/bin/bash\n# Submits the trials' job array and the report job after it; "
                  "prints both job ids.\nset -euo pipefail\narray=$(sbatch --parsable " +
                      ShellQuote((slurm / "trials.sh").string()) +
                      ")\nreport=$(sbatch --parsable --dependency=afterok:\"${array%%;*}\" " +
                      ShellQuote((slurm / "report.sh").string()) +
                      ")\necho \"trials: job ${array%%;*}, report: job ${report%%;*}\"\n");
  out << "wrote " << slurm.string() << "/{trials.sh,report.sh,submit.sh}: " << n
      << " trials; submit with\n  bash " << (slurm / "submit.sh").string() << "\n";
}

}  // namespace

int RunExperimentCommand(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err) {
  std::vector<std::string> normalized;
  for (size_t i = 0; i < args.size(); ++i) {
    normalized.push_back(args[i] == "-j" ? "--jobs" : args[i]);
  }
  const Options options = ParseOptions(
      normalized, 1, {"out", "jobs", "emit", "partition", "time", "mem", "max-parallel"},
      {"force", "manifest-only"});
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
  const std::string emit = options.Has("emit") ? options.values.at("emit") : "";
  if (!emit.empty() && emit != "parallel" && emit != "slurm") {
    throw UsageError("--emit expects parallel or slurm, got " + emit);
  }
  runner.manifest_only = options.Has("manifest-only") || !emit.empty();
  // The children run this very binary, even if the file is rebuilt meanwhile: /proc/self/exe
  // of the forked child is the runner's own image.
  runner.executable = "/proc/self/exe";
  runner.terminal = &err == &std::cerr && isatty(STDERR_FILENO);
  const int code = RunExperiment(runner, out, err);
  if (code == 0 && !emit.empty()) EmitJobs(emit, runner.out_dir, options, out);
  return code;
}

}  // namespace nbv::harness::cli
