#pragma once

#include <string>

#include "core/config/archive.h"

namespace nbv::harness {

// Where a result came from (summary.json, docs/outputs.md): the source revision, the build, the
// libraries linked in and the machine that ran it.
struct Provenance {
  std::string git_revision;  // 40 hex digits of HEAD at configure time, or "unknown"
  // Uncommitted changes (tracked or untracked, not ignored) at configure time; false when the
  // revision is unknown.
  bool git_dirty = false;
  std::string build_type;  // CMAKE_BUILD_TYPE, e.g. "Release"; "unknown" when empty
  std::string compiler;    // e.g. "GCC 12.2.0"
  // Library versions: MuJoCo from the library at run time (mj_versionString), the others as
  // compiled against (headers, or the package's CMake config where no header gives one).
  std::string mujoco_version;
  std::string ceres_version;
  std::string ompl_version;
  std::string octomap_version;
  std::string eigen_version;
  std::string yaml_cpp_version;
  std::string cpu_model;  // "model name" of /proc/cpuinfo, "unknown" where it has none
  // Of the CPU features the C library picks its log, exp, pow, sin, ... code by, those the CPU has
  // ("avx2 fma" on most x86-64 machines; "none"): machines that differ here may give different
  // numbers (docs/determinism.md).
  std::string cpu_math_features;
  std::string hostname;
  std::string os;  // uname: system, release and machine, e.g. "Linux 6.1.0-18-amd64 x86_64"

  // {"git_revision", "git_dirty", "build_type", "compiler", "libraries": {"mujoco", "ceres",
  // "ompl", "octomap", "eigen", "yaml_cpp"}, "cpu_model", "cpu_math_features", "hostname", "os"},
  // in that order.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("git_revision", &git_revision);
    a->Visit("git_dirty", &git_dirty);
    a->Visit("build_type", &build_type);
    a->Visit("compiler", &compiler);
    Libraries libraries{this};
    a->Visit("libraries", &libraries);
    a->Visit("cpu_model", &cpu_model);
    a->Visit("cpu_math_features", &cpu_math_features);
    a->Visit("hostname", &hostname);
    a->Visit("os", &os);
  }

 private:
  // The library versions as one nested object.
  struct Libraries {
    Provenance* p;
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit("mujoco", &p->mujoco_version);
      a->Visit("ceres", &p->ceres_version);
      a->Visit("ompl", &p->ompl_version);
      a->Visit("octomap", &p->octomap_version);
      a->Visit("eigen", &p->eigen_version);
      a->Visit("yaml_cpp", &p->yaml_cpp_version);
    }
  };
};

// Reads the compile-time facts and asks the system for the rest. Never fails: a fact that cannot
// be found is "unknown".
Provenance GatherProvenance();

// What this process computes with, as 16 hex digits: a hash of the GNU build ID (the linker's
// hash of the file's contents) of the executable and of every shared object it has loaded;
// without one, of the executable's bytes, or of a library's size and modification time.
// Processes with the same fingerprint compute the same results from the same inputs; a rebuild
// or a library upgrade changes it. Empty when nothing identifies the executable. Computed once
// per process.
const std::string& BuildFingerprint();

// The peak resident set size of this process so far (getrusage ru_maxrss), in MiB.
double PeakRssMb();

}  // namespace nbv::harness
