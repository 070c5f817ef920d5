#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace nbv::harness::testing {

// A new, empty folder of its own under the system's temporary directory (mkdtemp), so that tests
// running in parallel never share files.
inline std::string MakeTempDir(const std::string& name) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("nbvsc_" + name + "_XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) return "";
  return pattern;
}

// The whole file as text ("" when it cannot be read).
inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A CSV without its wall-time columns (names ending in _ms): what must match between two runs of
// the same trial.
inline std::string WithoutWallTimes(const std::string& csv) {
  std::stringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (keep.empty()) {
      for (const std::string& name : cells)
        keep.push_back(name.size() < 3 || name.substr(name.size() - 3) != "_ms");
    }
    for (size_t i = 0; i < cells.size() && i < keep.size(); ++i) {
      if (keep[i]) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace nbv::harness::testing
