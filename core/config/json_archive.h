#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config/archive.h"

namespace nbv::config {

// Writes a struct through its Serialize field list as a JSON object (nlohmann-json inside): keys
// in field order, nested structs as objects, lists of structs as arrays of objects,
// Eigen::Vector3d and lists as arrays, enums and choices as their names, integers exactly, doubles
// as the shortest text that reads back to the same value ("2.0" for an integral double), an
// absent optional number and a non-finite double as null. The same struct gives the same text.
class JsonWriter final : public Archive {
 public:
  JsonWriter();
  ~JsonWriter() override;
  // The document, indented by `indent` spaces per level (0: compact, one line); call once, after
  // Serialize.
  std::string Text(int indent = 2);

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

// Reads a struct from JSON text through its Serialize field list, strictly: a syntax error, an
// unknown key, a wrong type, a value out of range or a failed Require throws nbv::InputError
// naming the file and the key path ("out/t/summary.json: metrics.detected: expected an integer").
// Absent keys keep their defaults; null reads as an absent optional number and, for a double, as
// NaN (what JsonWriter writes for a non-finite value).
class JsonReader final : public Archive {
 public:
  // `file` names the text in messages.
  JsonReader(const std::string& text, const std::string& file);
  ~JsonReader() override;
  // Throws if a key of the document was never visited. Call after Serialize.
  void Finish();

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
  std::unique_ptr<Impl> impl_;
};

// The struct as JSON text (JsonWriter), without a trailing newline.
template <typename T>
std::string ToJson(const T& value, int indent = 2) {
  T copy = value;  // Serialize takes a mutable object; writing changes nothing
  JsonWriter writer;
  copy.Serialize(&writer);
  return writer.Text(indent);
}

// The struct read from JSON text (JsonReader); `file` names it in messages.
template <typename T>
T FromJson(const std::string& text, const std::string& file) {
  JsonReader reader(text, file);
  T value;
  value.Serialize(&reader);
  reader.Finish();
  return value;
}

// Reads the file and parses it as FromJson does; a missing file is an InputError naming it.
std::string ReadTextFile(const std::string& path);
template <typename T>
T LoadJsonFile(const std::string& path) {
  return FromJson<T>(ReadTextFile(path), path);
}

}  // namespace nbv::config
