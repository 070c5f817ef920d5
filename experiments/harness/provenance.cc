#include "experiments/harness/provenance.h"

#include <ceres/version.h>
#include <link.h>
#include <mujoco/mujoco.h>
#include <ompl/config.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <Eigen/Core>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/json_archive.h"

// Set for this file by experiments/harness/CMakeLists.txt.
#if !defined(NBV_GIT_REVISION) || !defined(NBV_GIT_DIRTY) || !defined(NBV_BUILD_TYPE) || \
    !defined(NBV_OCTOMAP_VERSION) || !defined(NBV_YAML_CPP_VERSION)
#error "provenance.cc needs the definitions of experiments/harness/CMakeLists.txt"
#endif

namespace nbv::harness {
namespace {

#define NBV_STRINGIFY_INNER(x) #x
#define NBV_STRINGIFY(x) NBV_STRINGIFY_INNER(x)

std::string OrUnknown(std::string s) { return s.empty() ? "unknown" : s; }

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::string Compiler() {
#if defined(__clang__)
  return "Clang " __clang_version__;
#elif defined(__GNUC__)
  return "GCC " NBV_STRINGIFY(__GNUC__) "." NBV_STRINGIFY(__GNUC_MINOR__) "." NBV_STRINGIFY(
      __GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}

// The value of the first /proc/cpuinfo line whose key is `key`, "" when none.
std::string CpuInfoField(const std::string& key) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    if (Trim(line.substr(0, colon)) == key) return Trim(line.substr(colon + 1));
  }
  return "";
}

// Of the CPU's flags, those glibc's x86-64 libm dispatches on ("none" without them; "" when
// /proc/cpuinfo lists no flags).
std::string CpuMathFeatures() {
  const std::string line = CpuInfoField("flags");
  if (line.empty()) return "";
  std::istringstream flags(line);
  std::set<std::string> present;
  for (std::string flag; flags >> flag;) present.insert(flag);
  std::string out;
  for (const char* feature : {"avx2", "fma", "fma4"}) {
    if (present.count(feature) != 0) out += (out.empty() ? "" : " ") + std::string(feature);
  }
  return out.empty() ? "none" : out;
}

std::string Hostname() {
  char buffer[HOST_NAME_MAX + 1] = {};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "";
  return buffer;
}

std::string Os() {
  utsname u{};
  if (uname(&u) != 0) return "";
  return std::string(u.sysname) + " " + u.release + " " + u.machine;
}

// The GNU build ID of a loaded object (the linker's hash of its contents) in hex, or "".
std::string BuildId(const dl_phdr_info& info) {
  for (int i = 0; i < info.dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info.dlpi_phdr[i];
    if (segment.p_type != PT_NOTE) continue;
    const char* p = reinterpret_cast<const char*>(info.dlpi_addr + segment.p_vaddr);
    const char* end = p + segment.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      const auto* note = reinterpret_cast<const ElfW(Nhdr)*>(p);
      const char* name = p + sizeof(ElfW(Nhdr));
      const char* desc = name + ((note->n_namesz + 3) & ~3u);
      if (desc + note->n_descsz > end) break;
      if (note->n_type == NT_GNU_BUILD_ID && note->n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0) {
        std::string hex;
        char byte[3];
        for (unsigned j = 0; j < note->n_descsz; ++j) {
          std::snprintf(byte, sizeof(byte), "%02x", static_cast<unsigned char>(desc[j]));
          hex += byte;
        }
        return hex;
      }
      p = desc + ((note->n_descsz + 3) & ~3u);
    }
  }
  return "";
}

// Appends a line per loaded object, in load order: its path and build ID; without a build ID,
// the executable's bytes, or a library's size and modification time.
int AppendLoadedObject(dl_phdr_info* info, size_t, void* data) {
  auto* out = static_cast<std::string*>(data);
  const std::string name = info->dlpi_name == nullptr ? "" : info->dlpi_name;
  const std::string id = BuildId(*info);
  *out += (name.empty() ? "executable" : name) + " ";
  if (!id.empty()) {
    *out += id;
  } else if (name.empty()) {
    std::string bytes;
    try {
      bytes = config::ReadTextFile("/proc/self/exe");
    } catch (const InputError&) {
    }
    if (bytes.empty()) return 1;  // nothing identifies the executable: no fingerprint
    *out += HashHex(StableHash(bytes));
  } else if (struct stat st{}; stat(name.c_str(), &st) == 0) {
    *out += std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
            std::to_string(st.st_mtim.tv_nsec);
  }
  *out += "\n";
  return 0;
}

std::string ComputeBuildFingerprint() {
  std::string material;
  if (dl_iterate_phdr(AppendLoadedObject, &material) != 0) return "";
  return HashHex(StableHash(material));
}

}  // namespace

const std::string& BuildFingerprint() {
  static const std::string fingerprint = ComputeBuildFingerprint();
  return fingerprint;
}

Provenance GatherProvenance() {
  Provenance p;
  const std::string revision = NBV_GIT_REVISION;
  p.git_revision = OrUnknown(revision);
  p.git_dirty = p.git_revision != "unknown" && NBV_GIT_DIRTY != 0;
  p.build_type = OrUnknown(NBV_BUILD_TYPE);
  p.compiler = Compiler();
  p.mujoco_version = OrUnknown(mj_versionString());
  p.ceres_version = OrUnknown(CERES_VERSION_STRING);
  // OMPL_VERSION is "" in Debian's build; the numeric macros are set.
  p.ompl_version = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) +
                   "." + std::to_string(OMPL_PATCH_VERSION);
  p.octomap_version = OrUnknown(NBV_OCTOMAP_VERSION);
  p.eigen_version = std::to_string(EIGEN_WORLD_VERSION) + "." +
                    std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION);
  p.yaml_cpp_version = OrUnknown(NBV_YAML_CPP_VERSION);
  p.cpu_model = OrUnknown(CpuInfoField("model name"));
  p.cpu_math_features = OrUnknown(CpuMathFeatures());
  p.hostname = OrUnknown(Hostname());
  p.os = OrUnknown(Os());
  return p;
}

double PeakRssMb() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

}  // namespace nbv::harness
