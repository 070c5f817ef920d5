#include "core/config/json_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "core/common/check.h"

namespace nbv::config {

std::string JsonNumber(double x) {
  if (!std::isfinite(x)) return "null";
  char buffer[40];
  for (const int digits : {15, 16, 17}) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  std::string text(buffer);
  // %g never writes a hexadecimal form, "inf" or "nan" for a finite value; what remains is
  // "-?digits[.digits][e[+-]digits]", valid JSON. Mark integral-looking values as doubles.
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

namespace {

// Length of the valid UTF-8 sequence starting at s[i] (RFC 3629: no overlong forms, no
// surrogates, at most U+10FFFF), 0 when it is not valid.
size_t Utf8SequenceLength(std::string_view s, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  size_t length = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    length = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    length = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    length = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

}  // namespace

std::string JsonString(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const size_t length = Utf8SequenceLength(s, i);
      if (length == 0) {
        out += "\\ufffd";
        ++i;
      } else {
        out.append(s.substr(i, length));
        i += length;
      }
      continue;
    }
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
    }
    ++i;
  }
  out += '"';
  return out;
}

// ------------------------------------------------------------------------------------------------
// Rendering

namespace json_internal {
namespace {

using Kind = Node::Kind;

void RenderTo(const Node& node, int indent, int depth, std::string* out) {
  if (node.kind == Kind::kText) {
    *out += node.text;
    return;
  }
  const bool object = node.kind == Kind::kObject;
  const char open = object ? '{' : '[';
  const char close = object ? '}' : ']';
  if (node.children.empty()) {
    *out += open;
    *out += close;
    return;
  }
  bool all_scalars = !object;
  for (const Node& child : node.children) all_scalars = all_scalars && child.kind == Kind::kText;
  // Compact, or a one-line array of scalars.
  if (indent <= 0 || all_scalars) {
    const char* separator = indent <= 0 ? "," : ", ";
    *out += open;
    for (size_t i = 0; i < node.children.size(); ++i) {
      if (i > 0) *out += separator;
      if (object) {
        *out += JsonString(node.keys[i]);
        *out += ':';
      }
      RenderTo(node.children[i], indent, depth + 1, out);
    }
    *out += close;
    return;
  }
  const std::string inner(static_cast<size_t>(indent * (depth + 1)), ' ');
  *out += open;
  for (size_t i = 0; i < node.children.size(); ++i) {
    *out += i > 0 ? ",\n" : "\n";
    *out += inner;
    if (object) {
      *out += JsonString(node.keys[i]);
      *out += ": ";
    }
    RenderTo(node.children[i], indent, depth + 1, out);
  }
  *out += '\n';
  out->append(static_cast<size_t>(indent * depth), ' ');
  *out += close;
}

Node Text(std::string text) {
  Node node;
  node.kind = Kind::kText;
  node.text = std::move(text);
  return node;
}

}  // namespace

std::string Render(const Node& node, int indent) {
  std::string out;
  RenderTo(node, indent, 0, &out);
  return out;
}

}  // namespace json_internal

// ------------------------------------------------------------------------------------------------
// JsonObject, JsonArray

JsonObject& JsonObject::AddNode(std::string_view key, json_internal::Node node) {
  NBV_CHECK_MSG(!Contains(key), ("JsonObject: key '" + std::string(key) + "' added twice").c_str());
  node_.keys.emplace_back(key);
  node_.children.push_back(std::move(node));
  return *this;
}

JsonObject& JsonObject::Add(std::string_view key, std::string_view value) {
  return AddRaw(key, JsonString(value));
}

JsonObject& JsonObject::Add(std::string_view key, const std::vector<double>& values) {
  JsonArray array;
  for (const double x : values) array.Add(x);
  return Add(key, array);
}

JsonObject& JsonObject::Add(std::string_view key, const std::vector<std::string>& values) {
  JsonArray array;
  for (const std::string& s : values) array.Add(s);
  return Add(key, array);
}

JsonObject& JsonObject::Add(std::string_view key, const JsonObject& object) {
  return AddNode(key, object.node_);
}

JsonObject& JsonObject::Add(std::string_view key, const JsonArray& array) {
  return AddNode(key, array.node_);
}

JsonObject& JsonObject::AddNull(std::string_view key) { return AddRaw(key, "null"); }

JsonObject& JsonObject::AddRaw(std::string_view key, std::string json) {
  NBV_CHECK_MSG(!json.empty(), "JsonObject::AddRaw: empty text is not a JSON value");
  return AddNode(key, json_internal::Text(std::move(json)));
}

bool JsonObject::Contains(std::string_view key) const {
  for (const std::string& k : node_.keys) {
    if (k == key) return true;
  }
  return false;
}

JsonArray& JsonArray::Add(std::string_view value) { return AddRaw(JsonString(value)); }

JsonArray& JsonArray::Add(const JsonObject& object) {
  node_.children.push_back(object.node_);
  return *this;
}

JsonArray& JsonArray::Add(const JsonArray& array) {
  node_.children.push_back(array.node_);
  return *this;
}

JsonArray& JsonArray::AddNull() { return AddRaw("null"); }

JsonArray& JsonArray::AddRaw(std::string json) {
  NBV_CHECK_MSG(!json.empty(), "JsonArray::AddRaw: empty text is not a JSON value");
  node_.children.push_back(json_internal::Text(std::move(json)));
  return *this;
}

// ------------------------------------------------------------------------------------------------
// JsonWriter

JsonWriter::JsonWriter() {
  stack_.emplace_back();
  stack_.back().kind = json_internal::Node::Kind::kObject;
  keys_.emplace_back();
}

JsonWriter::~JsonWriter() = default;

JsonObject JsonWriter::Result() {
  NBV_CHECK_MSG(stack_.size() == 1, "JsonWriter: unbalanced BeginMap/EndMap");
  JsonObject result;
  result.node_ = std::move(stack_.front());
  stack_.front() = JsonObject().node_;
  return result;
}

void JsonWriter::AddToTop(std::string_view key, json_internal::Node node) {
  json_internal::Node& top = stack_.back();
  if (top.kind == json_internal::Node::Kind::kObject) {
    for (const std::string& k : top.keys) {
      NBV_CHECK_MSG(k != key, ("JsonWriter: key '" + std::string(key) + "' visited twice").c_str());
    }
    top.keys.emplace_back(key);
  }
  top.children.push_back(std::move(node));
}

void JsonWriter::Visit(std::string_view key, double* value, const Range&) {
  AddToTop(key, json_internal::Text(JsonNumber(*value)));
}

void JsonWriter::Visit(std::string_view key, int* value, const Range&) {
  AddToTop(key, json_internal::Text(std::to_string(*value)));
}

void JsonWriter::Visit(std::string_view key, std::uint64_t* value) {
  AddToTop(key, json_internal::Text(std::to_string(*value)));
}

void JsonWriter::Visit(std::string_view key, bool* value) {
  AddToTop(key, json_internal::Text(*value ? "true" : "false"));
}

void JsonWriter::Visit(std::string_view key, std::string* value) {
  AddToTop(key, json_internal::Text(JsonString(*value)));
}

void JsonWriter::Visit(std::string_view key, Eigen::Vector3d* value, const Range& range) {
  std::vector<double> v(value->data(), value->data() + 3);
  Visit(key, &v, range);
}

void JsonWriter::Visit(std::string_view key, std::vector<double>* value, const Range&) {
  JsonArray array;
  for (const double x : *value) array.Add(x);
  AddToTop(key, array.node_);
}

void JsonWriter::VisitChoice(std::string_view key, std::string* value,
                             const std::vector<std::string>&) {
  AddToTop(key, json_internal::Text(JsonString(*value)));
}

bool JsonWriter::BeginMap(std::string_view key) {
  stack_.push_back(JsonObject().node_);
  keys_.emplace_back(key);
  return true;
}

void JsonWriter::EndMap() {
  NBV_CHECK_MSG(stack_.size() > 1, "JsonWriter: EndMap without BeginMap");
  json_internal::Node node = std::move(stack_.back());
  const std::string key = std::move(keys_.back());
  stack_.pop_back();
  keys_.pop_back();
  AddToTop(key, std::move(node));
}

bool JsonWriter::BeginList(std::string_view key, size_t*) {
  stack_.push_back(JsonArray().node_);
  keys_.emplace_back(key);
  return true;
}

void JsonWriter::BeginItem(size_t) {
  stack_.push_back(JsonObject().node_);
  keys_.emplace_back();
}

void JsonWriter::EndItem() { EndMap(); }

void JsonWriter::EndList() { EndMap(); }

}  // namespace nbv::config
