#include "experiments/harness/commands/cli_options.h"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace nbv::harness::cli {

Options ParseOptions(const std::vector<std::string>& args, size_t first,
                     const std::vector<std::string>& known, const std::vector<std::string>& flags) {
  Options options;
  for (size_t i = first; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      options.help = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      options.positional.push_back(a);
      continue;
    }
    const std::string key = a.substr(2);
    if (std::find(flags.begin(), flags.end(), key) != flags.end()) {
      options.values[key] = "1";
      continue;
    }
    if (key != "set" && std::find(known.begin(), known.end(), key) == known.end()) {
      throw UsageError("unknown option --" + key + " (see --help)");
    }
    if (i + 1 >= args.size()) throw UsageError("option --" + key + " needs a value");
    const std::string value = args[++i];
    if (key == "set") {
      const size_t eq = value.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw UsageError("--set expects key.path=value, got '" + value + "'");
      }
      options.overrides.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    } else {
      options.values[key] = value;
    }
  }
  return options;
}

std::string Require(const Options& options, const std::string& key) {
  const auto it = options.values.find(key);
  if (it == options.values.end()) throw UsageError("missing required option --" + key);
  return it->second;
}

std::uint64_t ParseSeed(const std::string& text) {
  try {
    size_t used = 0;
    if (!text.empty() && text[0] == '-') throw std::invalid_argument("negative");
    const unsigned long long seed = std::stoull(text, &used);
    if (used != text.size()) throw std::invalid_argument("trailing characters");
    return seed;
  } catch (const std::exception&) {
    throw UsageError("--seed expects a non-negative integer, got '" + text + "'");
  }
}

// The comma-separated numbers of option `option` (e.g. "--joints").
std::vector<double> ParseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(option + ": '" + item + "' is not a number");
    }
  }
  return values;
}

Eigen::VectorXd ParseJoints(const std::string& text, const sim::World& world,
                            const std::string& option) {
  std::vector<double> values = ParseNumberList(text, option);
  const motion::RobotModel& robot = world.robot();
  if (static_cast<int>(values.size()) != robot.num_dofs()) {
    std::string names;
    for (int i = 0; i < robot.num_dofs(); ++i) names += (i ? ", " : "") + robot.dof_name(i);
    throw UsageError(option + ": expected " + std::to_string(robot.num_dofs()) + " values (" +
                     names + "), got " + std::to_string(values.size()));
  }
  for (int i = 0; i < robot.num_dofs(); ++i) {
    if (values[i] < robot.lower_limit(i) || values[i] > robot.upper_limit(i)) {
      std::ostringstream message;
      message << option << ": " << robot.dof_name(i) << " = " << values[i] << " is outside ["
              << robot.lower_limit(i) << ", " << robot.upper_limit(i) << "]";
      throw UsageError(message.str());
    }
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

void NoPositional(const Options& options) {
  if (!options.positional.empty())
    throw UsageError("unexpected argument '" + options.positional[0] + "'");
}

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

void CreateOutputDir(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error(dir + ": cannot create directory: " + error.message());
}

}  // namespace nbv::harness::cli
