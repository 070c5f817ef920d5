#include <iostream>
#include <string>
#include <vector>

#include "experiments/harness/commands.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return nbv::harness::RunCli(args, std::cout, std::cerr);
}
