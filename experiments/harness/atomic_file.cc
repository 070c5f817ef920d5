#include "experiments/harness/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace nbv::harness {

std::string TemporaryPathFor(const std::string& path) { return path + ".tmp"; }

void CommitFile(const std::string& temporary, const std::string& path) {
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) throw std::runtime_error(path + ": cannot rename into place: " + error.message());
}

void WriteTextFile(const std::string& path, const std::string& text) {
  const std::string temporary = TemporaryPathFor(path);
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << text;
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  CommitFile(temporary, path);
}

}  // namespace nbv::harness
