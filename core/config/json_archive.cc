#include "core/config/json_archive.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/common/check.h"
#include "core/common/error.h"

namespace nbv::config {
namespace {

using Json = nlohmann::ordered_json;

Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

// ------------------------------------------------------------------------------------------------
// JsonWriter

struct JsonWriter::Impl {
  // Open containers, the root first; keys[i] is the key under which stack[i] goes into its parent
  // (empty for the root and for list items).
  std::vector<Json> stack;
  std::vector<std::string> keys;

  void Set(std::string_view key, Json value) { stack.back()[std::string(key)] = std::move(value); }
};

JsonWriter::JsonWriter() : impl_(std::make_unique<Impl>()) {
  impl_->stack.emplace_back(Json::object());
  impl_->keys.emplace_back();
}
JsonWriter::~JsonWriter() = default;

std::string JsonWriter::Text(int indent) {
  NBV_CHECK_MSG(impl_->stack.size() == 1, "unbalanced BeginMap/EndMap");
  return impl_->stack.front().dump(indent > 0 ? indent : -1, ' ', false,
                                   Json::error_handler_t::replace);
}

void JsonWriter::Visit(std::string_view key, double* value, const Range&) {
  impl_->Set(key, Number(*value));
}
void JsonWriter::Visit(std::string_view key, int* value, const Range&) { impl_->Set(key, *value); }
void JsonWriter::Visit(std::string_view key, std::uint64_t* value) { impl_->Set(key, *value); }
void JsonWriter::Visit(std::string_view key, bool* value) { impl_->Set(key, *value); }
void JsonWriter::Visit(std::string_view key, std::string* value) { impl_->Set(key, *value); }
void JsonWriter::Visit(std::string_view key, Eigen::Vector3d* value, const Range&) {
  impl_->Set(key, Json::array({Number(value->x()), Number(value->y()), Number(value->z())}));
}
void JsonWriter::Visit(std::string_view key, std::vector<double>* value, const Range&) {
  Json array = Json::array();
  for (const double x : *value) array.push_back(Number(x));
  impl_->Set(key, std::move(array));
}
void JsonWriter::Visit(std::string_view key, std::optional<double>* value, const Range&) {
  impl_->Set(key, value->has_value() ? Number(**value) : Json(nullptr));
}
void JsonWriter::Visit(std::string_view key, std::vector<std::string>* value) {
  impl_->Set(key, Json(*value));
}
void JsonWriter::VisitChoice(std::string_view key, std::string* value,
                             const std::vector<std::string>&) {
  impl_->Set(key, *value);
}

bool JsonWriter::BeginMap(std::string_view key) {
  impl_->stack.emplace_back(Json::object());
  impl_->keys.emplace_back(key);
  return true;
}
void JsonWriter::EndMap() {
  Json done = std::move(impl_->stack.back());
  const std::string key = impl_->keys.back();
  impl_->stack.pop_back();
  impl_->keys.pop_back();
  impl_->Set(key, std::move(done));
}
bool JsonWriter::BeginList(std::string_view key, size_t*) {
  impl_->stack.emplace_back(Json::array());
  impl_->keys.emplace_back(key);
  return true;
}
void JsonWriter::BeginItem(size_t) {
  impl_->stack.emplace_back(Json::object());
  impl_->keys.emplace_back();
}
void JsonWriter::EndItem() {
  Json done = std::move(impl_->stack.back());
  impl_->stack.pop_back();
  impl_->keys.pop_back();
  impl_->stack.back().push_back(std::move(done));
}
void JsonWriter::EndList() { EndMap(); }

// ------------------------------------------------------------------------------------------------
// JsonReader

struct JsonReader::Impl {
  struct Frame {
    const Json* node;
    std::string path;
    std::set<std::string> known;
  };
  std::string file;
  Json root;
  std::vector<Frame> stack;

  std::string ChildPath(std::string_view key) const {
    const std::string& base = stack.back().path;
    return base.empty() ? std::string(key) : base + "." + std::string(key);
  }
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(Where(file) + message);
  }
  // The value of `key` in the current object, nullptr when absent; records the key as known.
  const Json* Child(std::string_view key) {
    Frame& frame = stack.back();
    frame.known.emplace(key);
    if (!frame.node->is_object()) return nullptr;
    const auto it = frame.node->find(std::string(key));
    return it == frame.node->end() ? nullptr : &*it;
  }
  double ReadDouble(const Json& n, const std::string& path, const Range& range) const {
    if (n.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!n.is_number()) Fail(path + ": expected a number, got " + n.dump());
    const double value = n.get<double>();
    if (!range.Contains(value)) Fail(path + " = " + n.dump() + "; violated: " + range.Describe());
    return value;
  }
  void CheckUnknownKeys(const Frame& frame) const {
    if (!frame.node->is_object()) return;
    for (auto it = frame.node->begin(); it != frame.node->end(); ++it) {
      if (frame.known.count(it.key()) != 0) continue;
      Fail((frame.path.empty() ? it.key() : frame.path + "." + it.key()) + ": unknown key");
    }
  }
};

JsonReader::JsonReader(const std::string& text, const std::string& file)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  try {
    impl_->root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(Where(file) + "JSON syntax error: " + e.what());
  }
  if (!impl_->root.is_object()) impl_->Fail("expected an object at the top level");
  impl_->stack.push_back({&impl_->root, "", {}});
}
JsonReader::~JsonReader() = default;

void JsonReader::Finish() {
  NBV_CHECK_MSG(impl_->stack.size() == 1, "unbalanced BeginMap/EndMap");
  impl_->CheckUnknownKeys(impl_->stack.front());
}

void JsonReader::Visit(std::string_view key, double* value, const Range& range) {
  const Json* n = impl_->Child(key);
  if (n) *value = impl_->ReadDouble(*n, impl_->ChildPath(key), range);
}

void JsonReader::Visit(std::string_view key, int* value, const Range& range) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  const std::string path = impl_->ChildPath(key);
  if (!n->is_number_integer()) impl_->Fail(path + ": expected an integer, got " + n->dump());
  const long long parsed = n->get<long long>();
  if (parsed < std::numeric_limits<int>::min() || parsed > std::numeric_limits<int>::max() ||
      !range.Contains(static_cast<double>(parsed))) {
    impl_->Fail(path + " = " + n->dump() + "; violated: " + range.Describe());
  }
  *value = static_cast<int>(parsed);
}

void JsonReader::Visit(std::string_view key, std::uint64_t* value) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  if (!n->is_number_unsigned()) {
    impl_->Fail(impl_->ChildPath(key) + ": expected a non-negative integer, got " + n->dump());
  }
  *value = n->get<std::uint64_t>();
}

void JsonReader::Visit(std::string_view key, bool* value) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  if (!n->is_boolean()) {
    impl_->Fail(impl_->ChildPath(key) + ": expected true or false, got " + n->dump());
  }
  *value = n->get<bool>();
}

void JsonReader::Visit(std::string_view key, std::string* value) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  if (!n->is_string()) impl_->Fail(impl_->ChildPath(key) + ": expected a string, got " + n->dump());
  *value = n->get<std::string>();
}

void JsonReader::Visit(std::string_view key, Eigen::Vector3d* value, const Range& range) {
  std::vector<double> v;
  const Json* n = impl_->Child(key);
  if (!n) return;
  if (!n->is_array() || n->size() != 3) {
    impl_->Fail(impl_->ChildPath(key) + ": expected a list of 3 numbers [x, y, z]");
  }
  Visit(key, &v, range);
  *value = Eigen::Vector3d(v[0], v[1], v[2]);
}

void JsonReader::Visit(std::string_view key, std::vector<double>* value, const Range& range) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  const std::string path = impl_->ChildPath(key);
  if (!n->is_array()) impl_->Fail(path + ": expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n->size(); ++i) {
    out.push_back(impl_->ReadDouble((*n)[i], path + "[" + std::to_string(i) + "]", range));
  }
  *value = std::move(out);
}

void JsonReader::Visit(std::string_view key, std::optional<double>* value, const Range& range) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  if (n->is_null()) {
    value->reset();
    return;
  }
  *value = impl_->ReadDouble(*n, impl_->ChildPath(key), range);
}

void JsonReader::Visit(std::string_view key, std::vector<std::string>* value) {
  const Json* n = impl_->Child(key);
  if (!n) return;
  const std::string path = impl_->ChildPath(key);
  if (!n->is_array()) impl_->Fail(path + ": expected a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < n->size(); ++i) {
    if (!(*n)[i].is_string()) impl_->Fail(path + "[" + std::to_string(i) + "]: expected a string");
    out.push_back((*n)[i].get<std::string>());
  }
  *value = std::move(out);
}

void JsonReader::VisitChoice(std::string_view key, std::string* value,
                             const std::vector<std::string>& choices) {
  std::string text = *value;
  Visit(key, &text);
  if (std::find(choices.begin(), choices.end(), text) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    impl_->Fail(impl_->ChildPath(key) + " = '" + text + "'; expected one of: " + list);
  }
  *value = text;
}

void JsonReader::Require(bool ok, std::string_view key, const std::string& what) {
  if (!ok) impl_->Fail(impl_->ChildPath(key) + ": " + what);
}

bool JsonReader::BeginMap(std::string_view key) {
  const Json* n = impl_->Child(key);
  if (!n) return false;
  const std::string path = impl_->ChildPath(key);
  if (!n->is_object()) impl_->Fail(path + ": expected an object");
  impl_->stack.push_back({n, path, {}});
  return true;
}
void JsonReader::EndMap() {
  impl_->CheckUnknownKeys(impl_->stack.back());
  impl_->stack.pop_back();
}
bool JsonReader::BeginList(std::string_view key, size_t* size) {
  const Json* n = impl_->Child(key);
  if (!n) return false;
  const std::string path = impl_->ChildPath(key);
  if (!n->is_array()) impl_->Fail(path + ": expected a list");
  impl_->stack.push_back({n, path, {}});
  *size = n->size();
  return true;
}
void JsonReader::BeginItem(size_t index) {
  const Impl::Frame& list = impl_->stack.back();
  const Json* item = &(*list.node)[index];
  const std::string path = list.path + "[" + std::to_string(index) + "]";
  if (!item->is_object()) impl_->Fail(path + ": expected an object");
  impl_->stack.push_back({item, path, {}});
}
void JsonReader::EndItem() { EndMap(); }
void JsonReader::EndList() { impl_->stack.pop_back(); }

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Where(path) + "cannot open file");
  // One read into a string of the file's size (a cache file can be megabytes). A stream that
  // cannot seek (a pipe), or a file that changed size meanwhile, is read through from its start.
  if (in.seekg(0, std::ios::end)) {
    const std::streamoff size = in.tellg();
    if (size >= 0 && in.seekg(0, std::ios::beg)) {
      std::string text(static_cast<size_t>(size), '\0');
      if (in.read(text.data(), size) && in.peek() == std::char_traits<char>::eof()) return text;
    }
  }
  in.clear();
  in.seekg(0, std::ios::beg);
  in.clear();
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace nbv::config
