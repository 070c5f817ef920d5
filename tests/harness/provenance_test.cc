#include "experiments/harness/provenance.h"

#include "core/config/json_archive.h"

#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <vector>

namespace nbv::harness {
namespace {

bool IsRevision(const std::string& s) {
  if (s == "unknown") return true;
  if (s.size() != 40) return false;
  for (const char c : s) {
    if (!std::isxdigit(static_cast<unsigned char>(c)) ||
        std::isupper(static_cast<unsigned char>(c)))
      return false;
  }
  return true;
}

// A minimal JSON well-formedness check: brackets balance outside strings, strings close, and no
// raw control character appears inside a string.
bool BalancedJson(const std::string& text, std::string* why) {
  std::vector<char> open;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        *why = "raw control character in a string at " + std::to_string(i);
        return false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      open.push_back(c == '{' ? '}' : ']');
    } else if (c == '}' || c == ']') {
      if (open.empty() || open.back() != c) {
        *why = std::string("unexpected '") + c + "' at " + std::to_string(i);
        return false;
      }
      open.pop_back();
    }
  }
  if (in_string) *why = "unterminated string";
  if (!open.empty()) *why = std::to_string(open.size()) + " unclosed brackets";
  return !in_string && open.empty();
}

TEST(ProvenanceTest, EveryFieldIsFilled) {
  const Provenance p = GatherProvenance();
  const std::pair<const char*, const std::string*> fields[] = {
      {"git_revision", &p.git_revision},
      {"build_type", &p.build_type},
      {"compiler", &p.compiler},
      {"mujoco_version", &p.mujoco_version},
      {"ceres_version", &p.ceres_version},
      {"ompl_version", &p.ompl_version},
      {"octomap_version", &p.octomap_version},
      {"eigen_version", &p.eigen_version},
      {"yaml_cpp_version", &p.yaml_cpp_version},
      {"cpu_model", &p.cpu_model},
      {"cpu_math_features", &p.cpu_math_features},
      {"hostname", &p.hostname},
      {"os", &p.os}};
  for (const auto& [name, value] : fields) EXPECT_FALSE(value->empty()) << name << " is empty";
}

TEST(ProvenanceTest, RevisionIsFortyLowercaseHexDigitsOrUnknown) {
  const Provenance p = GatherProvenance();
  EXPECT_TRUE(IsRevision(p.git_revision)) << "'" << p.git_revision << "'";
  if (p.git_revision == "unknown") {
    EXPECT_FALSE(p.git_dirty) << "dirty without a revision";
  }
}

// The versions the build was made with (Debian 12 packages, see cmake/NbvDependencies.cmake) have
// the form major.minor.patch; a macro that expands to "" (Debian's OMPL_VERSION) would not.
TEST(ProvenanceTest, LibraryVersionsAreDottedNumbers) {
  const Provenance p = GatherProvenance();
  const std::pair<const char*, const std::string*> versions[] = {
      {"mujoco", &p.mujoco_version}, {"ceres", &p.ceres_version},
      {"ompl", &p.ompl_version},     {"octomap", &p.octomap_version},
      {"eigen", &p.eigen_version},   {"yaml_cpp", &p.yaml_cpp_version}};
  for (const auto& [name, version] : versions) {
    int dots = 0;
    bool digits_only = true;
    for (const char c : *version) {
      if (c == '.') {
        ++dots;
      } else if (!std::isdigit(static_cast<unsigned char>(c))) {
        digits_only = false;
      }
    }
    EXPECT_TRUE(digits_only && dots == 2) << name << " version '" << *version << "'";
  }
}

TEST(ProvenanceTest, PeakRssIsPositive) {
  // This process holds at least its code and the gtest runtime.
  const double mb = PeakRssMb();
  EXPECT_GT(mb, 0.5) << mb << " MiB";
  EXPECT_LT(mb, 1e6) << mb << " MiB: ru_maxrss is KiB on Linux, not bytes";
}

TEST(ProvenanceTest, JsonIsWellFormedAndHasTheKeys) {
  const Provenance p = GatherProvenance();
  for (const int indent : {0, 2}) {
    const std::string json = config::ToJson(p, indent);
    std::string why;
    EXPECT_TRUE(BalancedJson(json, &why)) << why << "\n" << json;
    for (const char* key :
         {"\"git_revision\"", "\"git_dirty\"", "\"build_type\"", "\"compiler\"", "\"libraries\"",
          "\"mujoco\"", "\"ceres\"", "\"ompl\"", "\"octomap\"", "\"eigen\"", "\"yaml_cpp\"",
          "\"cpu_model\"", "\"cpu_math_features\"", "\"hostname\"", "\"os\""}) {
      EXPECT_NE(json.find(key), std::string::npos) << key << " missing in\n" << json;
    }
    EXPECT_NE(json.find("\"" + p.git_revision + "\""), std::string::npos) << json;
  }
}

TEST(ProvenanceTest, BuildFingerprintIsSixteenHexDigits) {
  const std::string fingerprint = BuildFingerprint();
  EXPECT_EQ(fingerprint.size(), 16u) << fingerprint;
  EXPECT_EQ(fingerprint.find_first_not_of("0123456789abcdef"), std::string::npos) << fingerprint;
}

}  // namespace
}  // namespace nbv::harness
