#include <functional>
#include <map>
#include <ostream>

#include "core/common/eigen_blocking.h"
#include "experiments/harness/commands.h"
#include "experiments/harness/commands/cli_options.h"

// nbvsc <command>: the dispatch, and how errors become exit codes.

namespace nbv::harness {
namespace {

const char* kHelp =
    "nbvsc - next-best-view planning benchmark for fruit mapping (NBV-SC reproduction)\n"
    "\n"
    "Usage: nbvsc <command> [options]\n"
    "\n"
    "Commands:\n"
    "  run          run an experiment (experiments/*.yaml): every trial in its own process,\n"
    "               in parallel, resumable\n"
    "  run-trial    run one trial of an experiment's manifest (for schedulers)\n"
    "  report       an experiment's tables, statistics and figures, beside the paper's\n"
    "  trial        one trial of a planner: sense, map, complete, plan, move until the budget\n"
    "  scenario     print the plants, fruits and ground-truth volumes of a scenario, or export\n"
    "               the ground truth\n"
    "  render       render one noisy RGB-D frame from the wrist camera and an overview picture\n"
    "  reconstruct  map a list of free-flying camera views and complete the fruit shapes\n"
    "  move         inverse kinematics, a planned path and its execution to one camera pose\n"
    "  help         this text; `nbvsc <command> --help` for a command's options\n";

}  // namespace

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  PinEigenBlocking();  // before any product: results must not depend on the machine's caches
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    out << kHelp;
    return args.empty() ? 2 : 0;
  }
  using Command = std::function<int(const std::vector<std::string>&, std::ostream&, std::ostream&)>;
  const std::map<std::string, Command> commands = {
      {"render", cli::RunRender},           {"scenario", cli::RunScenario},
      {"reconstruct", cli::RunReconstruct}, {"move", cli::RunMove},
      {"trial", cli::RunTrialCommand},      {"run-trial", cli::RunTrialOfManifest},
      {"run", cli::RunExperimentCommand},   {"report", cli::RunReport}};
  const auto command = commands.find(args[0]);
  if (command == commands.end()) {
    err << "nbvsc: unknown command '" << args[0] << "'\n\n" << kHelp;
    return 2;
  }
  try {
    return command->second(args, out, err);
  } catch (const InputError& e) {
    err << "nbvsc " << args[0] << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "nbvsc " << args[0] << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace nbv::harness
