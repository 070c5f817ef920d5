#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/config/archive.h"

namespace nbv::config {

// Reads a config struct from YAML, strictly: an unknown key (with a close-match hint), a wrong
// type, a value out of range or a failed Require throws nbv::InputError naming file:line:column and
// the key path, e.g. "scenarios/s2.yaml:14:7: sensor.noise.gaussian.relative_sigma = -1; violated:
// >= 0". Absent keys keep their defaults.
class YamlReader final : public Archive {
 public:
  // Parses `text`; `file` is the name used in messages.
  static std::unique_ptr<YamlReader> FromString(const std::string& text, const std::string& file);
  // Reads the file; a missing or unreadable file is an InputError naming it.
  static std::unique_ptr<YamlReader> FromFile(const std::string& path);
  ~YamlReader() override;

  // Replaces (or adds) the value at "a.b.c" before reading, as `--set a.b.c=value` does. The
  // value is parsed as YAML, so "0.1", "true", "[1, 2, 3]" work.
  void Override(const std::string& key_path, const std::string& value_text);

  // Throws if a key of the document was never visited. Call after Serialize.
  void Finish();

  // "file:line:column: " of a key path such as "plants[2].template" (of the deepest part of the
  // path that exists), for errors found after loading, e.g. a referenced file that is missing.
  std::string Locate(const std::string& key_path) const;

  void Visit(std::string_view key, double* value, const Range& range = {}) override;
  void Visit(std::string_view key, int* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::uint64_t* value) override;
  void Visit(std::string_view key, bool* value) override;
  void Visit(std::string_view key, std::string* value) override;
  void Visit(std::string_view key, Eigen::Vector3d* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::vector<double>* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::optional<double>* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::vector<std::string>* value) override;
  void VisitChoice(std::string_view key, std::string* value,
                   const std::vector<std::string>& choices) override;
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
  struct Impl;
  explicit YamlReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Writes a config struct as YAML (the resolved config stored next to results, and `print`).
class YamlWriter final : public Archive {
 public:
  YamlWriter();
  ~YamlWriter() override;
  // The document; call once, after Serialize.
  std::string Text();

  void Visit(std::string_view key, double* value, const Range& range = {}) override;
  void Visit(std::string_view key, int* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::uint64_t* value) override;
  void Visit(std::string_view key, bool* value) override;
  void Visit(std::string_view key, std::string* value) override;
  void Visit(std::string_view key, Eigen::Vector3d* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::vector<double>* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::optional<double>* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::vector<std::string>* value) override;
  void VisitChoice(std::string_view key, std::string* value,
                   const std::vector<std::string>& choices) override;
  using Archive::Visit;
  void Require(bool, std::string_view, const std::string&) override {}

 protected:
  bool BeginMap(std::string_view key) override;
  void EndMap() override;
  bool BeginList(std::string_view key, size_t* size) override;
  void BeginItem(size_t index) override;
  void EndItem() override;
  void EndList() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Loads a config struct from a file, applying `overrides` ("key.path=value") first.
template <typename T>
T LoadYamlFile(const std::string& path,
               const std::vector<std::pair<std::string, std::string>>& overrides = {}) {
  auto reader = YamlReader::FromFile(path);
  for (const auto& [key, value] : overrides) reader->Override(key, value);
  T result;
  result.Serialize(reader.get());
  reader->Finish();
  return result;
}

template <typename T>
T LoadYamlString(const std::string& text, const std::string& name = "<string>") {
  auto reader = YamlReader::FromString(text, name);
  T result;
  result.Serialize(reader.get());
  reader->Finish();
  return result;
}

template <typename T>
std::string ToYaml(const T& value) {
  T copy = value;
  YamlWriter writer;
  copy.Serialize(&writer);
  return writer.Text();
}

}  // namespace nbv::config
