#pragma once

#include <optional>
#include <string>

#include "sim/world.h"

namespace nbv::harness {

// An experiment folder's cache (DIR/cache): derived data that its trials share, in files whose
// names hash the build (BuildFingerprint) and every input, so that a trial computes the same with
// or without them (docs/runner.md).

// Writes `bytes` to `path` atomically, creating cache_dir first (with a .gitignore that ignores
// the folder). Returns why it could not, or "" on success; never throws.
std::string WriteCacheFile(const std::string& cache_dir, const std::string& path,
                           const std::string& bytes);

// World::Create's store of compiled MuJoCo models in a cache folder: model-<key>.mjb, the key
// hashing the build and the world's own key. Keeps nothing when the build has no fingerprint.
class CompiledModelCache : public sim::CompiledModelStore {
 public:
  explicit CompiledModelCache(std::string cache_dir) : cache_dir_(std::move(cache_dir)) {}
  std::optional<std::string> Load(const std::string& key) override;
  void Save(const std::string& key, const std::string& bytes) override;
  // The file of the latest key; empty before one or without a fingerprint.
  const std::string& path() const { return path_; }
  // Why the latest Save kept nothing; empty when it did.
  const std::string& warning() const { return warning_; }

 private:
  std::string PathOf(const std::string& key);
  std::string cache_dir_;
  std::string path_;
  std::string warning_;
};

}  // namespace nbv::harness
