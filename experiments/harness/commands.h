#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace nbv::harness {

// The nbvsc command line: `nbvsc <command> [options]`. Returns the process exit code: 0 on
// success, 2 on bad input (a message naming file, line and key goes to `err`), 1 on other failures.
int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace nbv::harness
