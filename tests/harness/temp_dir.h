#pragma once

#include <stdlib.h>

#include <filesystem>
#include <string>

namespace nbv::harness::testing {

// A new, empty folder of its own under the system's temporary directory (mkdtemp), so that tests
// running in parallel never share files.
inline std::string MakeTempDir(const std::string& name) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("nbvsc_" + name + "_XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) return "";
  return pattern;
}

}  // namespace nbv::harness::testing
