#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/common/error.h"
#include "sim/world.h"

// What every command of the nbvsc command line shares: option parsing and the checks of
// command-line values. Bad usage is a UsageError, reported like bad input (exit code 2).

namespace nbv::harness::cli {

// Bad command-line usage: reported like bad input.
struct UsageError : InputError {
  using InputError::InputError;
};

// Parsed "--key value" options, with repeated --set collected in order; flags (options without a
// value) listed in `flags` are stored with the value "1".
struct Options {
  std::map<std::string, std::string> values;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> positional;
  bool help = false;
  bool Has(const std::string& key) const { return values.count(key) != 0; }
};

// Parses args[first..]; an option not in `known` (or `flags`) is a UsageError.
Options ParseOptions(const std::vector<std::string>& args, size_t first,
                     const std::vector<std::string>& known,
                     const std::vector<std::string>& flags = {});

// The value of a required option.
std::string Require(const Options& options, const std::string& key);
// Throws a UsageError if there are positional arguments.
void NoPositional(const Options& options);

// --seed: a non-negative integer.
std::uint64_t ParseSeed(const std::string& text);
// The comma-separated numbers of option `option` (e.g. "--joints").
std::vector<double> ParseNumberList(const std::string& text, const std::string& option);
// Joint values in the robot's order, within its limits.
Eigen::VectorXd ParseJoints(const std::string& text, const sim::World& world,
                            const std::string& option = "--joints");
// Creates the output folder (and its parents); a failure names it.
void CreateOutputDir(const std::string& dir);
// `text` as one single-quoted shell word (for the commands and scripts the CLI writes or runs).
std::string ShellQuote(const std::string& text);

// The commands; each returns the process exit code (see RunCli).
int RunRender(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunScenario(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunReconstruct(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunMove(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunTrialCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunTrialOfManifest(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunExperimentCommand(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err);
int RunReport(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace nbv::harness::cli
