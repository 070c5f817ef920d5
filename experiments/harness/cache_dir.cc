#include "experiments/harness/cache_dir.h"

#include <exception>
#include <filesystem>
#include <system_error>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/json_archive.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/provenance.h"

namespace nbv::harness {

namespace fs = std::filesystem;

std::string WriteCacheFile(const std::string& cache_dir, const std::string& path,
                           const std::string& bytes) {
  try {
    std::error_code error;
    fs::create_directories(cache_dir, error);
    if (error) return cache_dir + ": cannot create the folder: " + error.message();
    const fs::path ignore = fs::path(cache_dir) / ".gitignore";
    if (!fs::exists(ignore)) WriteTextFile(ignore.string(), "# nbvsc's cache of derived data\n*\n");
    WriteTextFile(path, bytes);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::string CompiledModelCache::PathOf(const std::string& key) {
  path_.clear();
  if (cache_dir_.empty() || BuildFingerprint().empty()) return path_;
  const std::string name =
      "model-" + HashHex(StableHashAppend(StableHash(BuildFingerprint()), key));
  path_ = (fs::path(cache_dir_) / (name + ".mjb")).string();
  return path_;
}

std::optional<std::string> CompiledModelCache::Load(const std::string& key) {
  const std::string path = PathOf(key);
  if (path.empty()) return std::nullopt;
  try {
    return config::ReadTextFile(path);
  } catch (const InputError&) {
    return std::nullopt;  // no such file yet
  }
}

void CompiledModelCache::Save(const std::string& key, const std::string& bytes) {
  const std::string path = PathOf(key);
  warning_ = path.empty() ? std::string() : WriteCacheFile(cache_dir_, path, bytes);
}

}  // namespace nbv::harness
