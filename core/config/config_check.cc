#include "core/config/config_check.h"

#include "core/common/check.h"

namespace nbv::config {

void ConfigChecker::Visit(std::string_view key, double* value, const Range& range) {
  Check(range.Contains(*value), key, "must be " + range.Describe());
}

void ConfigChecker::Visit(std::string_view key, int* value, const Range& range) {
  Check(range.Contains(*value), key, "must be " + range.Describe());
}

void ConfigChecker::Visit(std::string_view key, Eigen::Vector3d* value, const Range& range) {
  for (int i = 0; i < 3; ++i)
    Check(range.Contains((*value)[i]), key, "must be " + range.Describe());
}

void ConfigChecker::Visit(std::string_view key, std::vector<double>* value, const Range& range) {
  for (const double v : *value) Check(range.Contains(v), key, "must be " + range.Describe());
}

void ConfigChecker::Visit(std::string_view key, std::optional<double>* value, const Range& range) {
  if (value->has_value()) Check(range.Contains(**value), key, "must be " + range.Describe());
}

void ConfigChecker::Require(bool ok, std::string_view key, const std::string& what) {
  Check(ok, key, what);
}

bool ConfigChecker::BeginMap(std::string_view key) {
  path_.emplace_back(key);
  return true;
}
void ConfigChecker::EndMap() { path_.pop_back(); }
bool ConfigChecker::BeginList(std::string_view key, size_t*) {
  path_.emplace_back(key);
  return true;
}
void ConfigChecker::BeginItem(size_t index) { path_.back() += "[" + std::to_string(index) + "]"; }
void ConfigChecker::EndItem() { path_.back().erase(path_.back().rfind('[')); }
void ConfigChecker::EndList() { path_.pop_back(); }

void ConfigChecker::Check(bool ok, std::string_view key, const std::string& what) const {
  if (ok) return;
  std::string message = name_;
  for (const auto& part : path_) message += "." + part;
  message += "." + std::string(key) + " " + what;
  NBV_CHECK_MSG(ok, message.c_str());
}

}  // namespace nbv::config
