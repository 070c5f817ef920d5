#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/config/archive.h"

namespace nbv::config {

// Checks a config built in code (not loaded from a file) against the ranges and Require rules of
// its own Serialize, so the rules are written once. A violation is a programmer error: it aborts
// with "<name>.<key> must be <rule>" (NBV_CHECK).
class ConfigChecker final : public Archive {
 public:
  explicit ConfigChecker(std::string name) : name_(std::move(name)) {}

  void Visit(std::string_view key, double* value, const Range& range = {}) override;
  void Visit(std::string_view key, int* value, const Range& range = {}) override;
  void Visit(std::string_view, std::uint64_t*) override {}
  void Visit(std::string_view, bool*) override {}
  void Visit(std::string_view, std::string*) override {}
  void Visit(std::string_view key, Eigen::Vector3d* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::vector<double>* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::optional<double>* value, const Range& range = {}) override;
  void Visit(std::string_view, std::vector<std::string>*) override {}
  void VisitChoice(std::string_view, std::string*, const std::vector<std::string>&) override {}
  using Archive::Visit;
  void Require(bool ok, std::string_view key, const std::string& what) override;

 protected:
  bool BeginMap(std::string_view key) override;
  void EndMap() override;
  bool BeginList(std::string_view key, size_t* size) override;
  void BeginItem(size_t index) override;
  void EndItem() override;
  void EndList() override;

 private:
  void Check(bool ok, std::string_view key, const std::string& what) const;
  std::string name_;
  std::vector<std::string> path_;
};

template <typename T>
void CheckConfig(const T& config, const std::string& name) {
  T copy = config;  // Serialize takes a mutable object; checking changes nothing
  ConfigChecker checker(name);
  copy.Serialize(&checker);
}

}  // namespace nbv::config
