#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/config/archive.h"

namespace nbv::config {

// JSON text of one value, per RFC 8259.
//
// Numbers: the shortest of %.15g, %.16g, %.17g that reads back to the same double, with ".0"
// appended when that text looks like an integer ("2.0", "-0.0"; "1e+20" stays), so a reader can
// tell a double from an integer. NaN and infinities have no JSON form: they are written as null
// (a reader that needs them must treat null as "not a number").
std::string JsonNumber(double x);
// A quoted string: '"' and '\' are escaped, control characters below U+0020 become \b \f \n \r
// \t or \u00XX; bytes that are not valid UTF-8 become \ufffd (JSON text must be UTF-8), valid
// multi-byte sequences pass through.
std::string JsonString(std::string_view s);

namespace json_internal {
// One node of a document: rendered scalar text, an object (keys[i] names children[i]) or an
// array (children).
struct Node {
  enum class Kind { kText, kObject, kArray };
  Kind kind = Kind::kText;
  std::string text;
  std::vector<std::string> keys;
  std::vector<Node> children;
};
std::string Render(const Node& node, int indent);
}  // namespace json_internal

class JsonArray;

// A JSON object built in code, members in insertion order, so that no caller concatenates JSON by
// hand. Adding a key twice is a programmer error (NBV_CHECK).
//
//   JsonObject summary;
//   summary.Add("seed", seed).Add("wall_time_s", 12.5).Add("renderer", renderer_string);
//   summary.Add("config", ToJsonObject(trial_config));
//   WriteFileAtomically(path, summary.Text() + "\n");
class JsonObject {
 public:
  JsonObject() { node_.kind = json_internal::Node::Kind::kObject; }

  // bool as true/false, integers exactly, floating point as JsonNumber.
  template <typename T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  JsonObject& Add(std::string_view key, T value) {
    if constexpr (std::is_same_v<T, bool>) {
      return AddRaw(key, value ? "true" : "false");
    } else if constexpr (std::is_integral_v<T>) {
      return AddRaw(key, std::to_string(value));
    } else {
      return AddRaw(key, JsonNumber(static_cast<double>(value)));
    }
  }
  JsonObject& Add(std::string_view key, std::string_view value);
  JsonObject& Add(std::string_view key, const char* value) {
    return Add(key, std::string_view(value));
  }
  JsonObject& Add(std::string_view key, const std::string& value) {
    return Add(key, std::string_view(value));
  }
  JsonObject& Add(std::string_view key, const std::vector<double>& values);
  JsonObject& Add(std::string_view key, const std::vector<std::string>& values);
  JsonObject& Add(std::string_view key, const JsonObject& object);
  JsonObject& Add(std::string_view key, const JsonArray& array);
  JsonObject& AddNull(std::string_view key);
  // `json` is inserted verbatim and must be one valid JSON value (not checked; it is printed as
  // it is, without re-indentation).
  JsonObject& AddRaw(std::string_view key, std::string json);

  bool Contains(std::string_view key) const;
  size_t size() const { return node_.keys.size(); }
  bool empty() const { return node_.keys.empty(); }

  // indent > 0: one member per line, nested containers indented by `indent` spaces, arrays of
  // scalars on one line ("[1.0, 2.0]"); indent 0: compact, no whitespace. No trailing newline.
  std::string Text(int indent = 2) const { return json_internal::Render(node_, indent); }

 private:
  friend class JsonArray;
  friend class JsonWriter;
  JsonObject& AddNode(std::string_view key, json_internal::Node node);
  json_internal::Node node_;
};

// A JSON array built in code; items in insertion order.
class JsonArray {
 public:
  JsonArray() { node_.kind = json_internal::Node::Kind::kArray; }

  template <typename T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  JsonArray& Add(T value) {
    if constexpr (std::is_same_v<T, bool>) {
      return AddRaw(value ? "true" : "false");
    } else if constexpr (std::is_integral_v<T>) {
      return AddRaw(std::to_string(value));
    } else {
      return AddRaw(JsonNumber(static_cast<double>(value)));
    }
  }
  JsonArray& Add(std::string_view value);
  JsonArray& Add(const char* value) { return Add(std::string_view(value)); }
  JsonArray& Add(const std::string& value) { return Add(std::string_view(value)); }
  JsonArray& Add(const JsonObject& object);
  JsonArray& Add(const JsonArray& array);
  JsonArray& AddNull();
  // As JsonObject::AddRaw.
  JsonArray& AddRaw(std::string json);

  size_t size() const { return node_.children.size(); }
  bool empty() const { return node_.children.empty(); }
  std::string Text(int indent = 2) const { return json_internal::Render(node_, indent); }

 private:
  friend class JsonObject;
  friend class JsonWriter;
  json_internal::Node node_;
};

// Writes a config struct through its Serialize field list as a JSON object: keys in field order,
// nested structs as objects, lists of structs as arrays of objects, Eigen::Vector3d and
// std::vector<double> as arrays of numbers, enums and choices as their names, strings escaped
// (JsonString), doubles as JsonNumber (non-finite -> null), integers exactly.
class JsonWriter final : public Archive {
 public:
  JsonWriter();
  ~JsonWriter() override;
  // The document; call once, after Serialize.
  JsonObject Result();

  void Visit(std::string_view key, double* value, const Range& range = {}) override;
  void Visit(std::string_view key, int* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::uint64_t* value) override;
  void Visit(std::string_view key, bool* value) override;
  void Visit(std::string_view key, std::string* value) override;
  void Visit(std::string_view key, Eigen::Vector3d* value, const Range& range = {}) override;
  void Visit(std::string_view key, std::vector<double>* value, const Range& range = {}) override;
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
  // Open containers, the root first; keys_[i] is the key under which stack_[i] goes into its
  // parent (unused for the root and for list items).
  std::vector<json_internal::Node> stack_;
  std::vector<std::string> keys_;
  void AddToTop(std::string_view key, json_internal::Node node);
};

template <typename T>
JsonObject ToJsonObject(const T& config) {
  T copy = config;  // Serialize takes a mutable object; writing changes nothing
  JsonWriter writer;
  copy.Serialize(&writer);
  return writer.Result();
}

// The config as JSON text (JsonObject::Text(indent)).
template <typename T>
std::string ToJson(const T& config, int indent = 2) {
  return ToJsonObject(config).Text(indent);
}

}  // namespace nbv::config
