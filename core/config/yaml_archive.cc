#include "core/config/yaml_archive.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/check.h"
#include "core/common/error.h"

namespace nbv::config {
namespace {

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string FormatDouble(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.15g", x);
  if (std::strtod(buffer, nullptr) != x) std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// YamlReader

struct YamlReader::Impl {
  struct Frame {
    YAML::Node node;
    std::string path;  // key path of this node, "" for the root
    std::set<std::string> known;
  };

  std::string file;
  YAML::Node root;
  std::vector<Frame> stack;
  std::vector<std::string> override_paths;  // values set by --set have no place in the file

  std::string ChildPath(std::string_view key) const {
    const std::string& base = stack.back().path;
    return base.empty() ? std::string(key) : base + "." + std::string(key);
  }

  // `message` starts with the key path of the offending value.
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& message) const {
    const YAML::Mark mark = at.Mark();
    for (const auto& path : override_paths) {
      // The override's own key or a key below it ("a.b" covers "a.b: ..." and "a.b.c ..."), not
      // a sibling that merely shares the prefix ("a.bc").
      const bool covers = message.compare(0, path.size(), path) == 0 &&
                          (message.size() == path.size() ||
                           std::string(":. [").find(message[path.size()]) != std::string::npos);
      if (covers) {
        throw InputError(Where(file + " (--set)") + message);
      }
    }
    if (mark.line < 0) throw InputError(Where(file) + message);
    throw InputError(Where(file, mark.line + 1, mark.column + 1) + message);
  }

  // The node of `key` in the current map, or an undefined node when absent. Records the key as
  // known for the unknown-key check.
  YAML::Node Child(std::string_view key) {
    Frame& frame = stack.back();
    frame.known.emplace(key);
    if (!frame.node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return frame.node[std::string(key)];
  }

  YAML::Node Scalar(std::string_view key) {
    YAML::Node n = Child(key);
    if (n.IsDefined() && !n.IsScalar()) {
      Fail(n, ChildPath(key) + ": expected a single value, got a " +
                  (n.IsMap()        ? "map"
                   : n.IsSequence() ? "list"
                                    : "null"));
    }
    return n;
  }

  double ReadDouble(const YAML::Node& n, const std::string& path, const Range& range) {
    double value = 0.0;
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, path + ": expected a number, got '" + n.Scalar() + "'");
    }
    if (!range.Contains(value)) {
      Fail(n, path + " = " + n.Scalar() + "; violated: " + range.Describe());
    }
    return value;
  }

  void CheckUnknownKeys(const Frame& frame) const {
    if (!frame.node.IsMap()) return;
    for (const auto& entry : frame.node) {
      const std::string key = entry.first.as<std::string>();
      if (frame.known.count(key) != 0) continue;
      // Hint: the known key with the fewest edits (at most 3), or one that extends the typed key.
      std::string hint;
      size_t best = 4;
      for (const auto& k : frame.known) {
        const size_t d = EditDistance(key, k);
        if (d < best) {
          best = d;
          hint = k;
        }
      }
      for (const auto& k : frame.known) {
        if (hint.empty() && key.size() >= 3 && k.compare(0, key.size(), key) == 0) hint = k;
      }
      const std::string path = frame.path.empty() ? key : frame.path + "." + key;
      Fail(entry.first,
           path + ": unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
};

YamlReader::YamlReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlReader::~YamlReader() = default;

std::unique_ptr<YamlReader> YamlReader::FromString(const std::string& text,
                                                   const std::string& file) {
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  try {
    impl->root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(Where(file, e.mark.line + 1, e.mark.column + 1) +
                     "YAML syntax error: " + e.msg);
  }
  if (impl->root.IsNull()) impl->root = YAML::Node(YAML::NodeType::Map);
  if (!impl->root.IsMap()) {
    throw InputError(Where(file, impl->root.Mark().line + 1, impl->root.Mark().column + 1) +
                     "expected a map of keys at the top level");
  }
  impl->stack.push_back({impl->root, "", {}});
  return std::unique_ptr<YamlReader>(new YamlReader(std::move(impl)));
}

std::unique_ptr<YamlReader> YamlReader::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(Where(path) + "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return FromString(buffer.str(), path);
}

void YamlReader::Override(const std::string& key_path, const std::string& value_text) {
  if (key_path.empty()) throw InputError("--set: empty key path");
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& e) {
    throw InputError("--set " + key_path + "=" + value_text + ": not a YAML value: " + e.msg);
  }
  YAML::Node current = impl_->root;
  std::stringstream parts(key_path);
  std::string part;
  std::vector<std::string> keys;
  while (std::getline(parts, part, '.')) {
    if (part.empty()) throw InputError("--set " + key_path + ": empty key in path");
    keys.push_back(part);
  }
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = current[keys[i]];
    if (!next.IsDefined() || next.IsNull()) {
      current[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = current[keys[i]];
    }
    if (!next.IsMap()) throw InputError("--set " + key_path + ": '" + keys[i] + "' is not a map");
    current.reset(next);
  }
  current[keys.back()] = value;
  impl_->override_paths.push_back(key_path);
}

void YamlReader::Finish() {
  NBV_CHECK_MSG(impl_->stack.size() == 1, "unbalanced BeginMap/EndMap");
  impl_->CheckUnknownKeys(impl_->stack.front());
}

std::string YamlReader::Locate(const std::string& key_path) const {
  YAML::Node current = impl_->root;
  YAML::Mark mark = current.Mark();
  std::stringstream parts(key_path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    std::string key = part;
    int index = -1;
    const size_t bracket = part.find('[');
    if (bracket != std::string::npos) {
      key = part.substr(0, bracket);
      index = std::atoi(part.c_str() + bracket + 1);
    }
    if (!current.IsMap() || !current[key].IsDefined()) break;
    YAML::Node next = current[key];
    mark = next.Mark();
    current.reset(next);
    if (index >= 0) {
      if (!current.IsSequence() || index >= static_cast<int>(current.size())) break;
      YAML::Node item = current[index];
      mark = item.Mark();
      current.reset(item);
    }
  }
  return Where(impl_->file, mark.line + 1, mark.column + 1);
}

void YamlReader::Visit(std::string_view key, double* value, const Range& range) {
  const YAML::Node n = impl_->Scalar(key);
  if (n.IsDefined()) *value = impl_->ReadDouble(n, impl_->ChildPath(key), range);
}

void YamlReader::Visit(std::string_view key, int* value, const Range& range) {
  const YAML::Node n = impl_->Scalar(key);
  if (!n.IsDefined()) return;
  long long parsed = 0;
  try {
    parsed = n.as<long long>();
  } catch (const YAML::Exception&) {
    impl_->Fail(n, impl_->ChildPath(key) + ": expected an integer, got '" + n.Scalar() + "'");
  }
  if (parsed < std::numeric_limits<int>::min() || parsed > std::numeric_limits<int>::max() ||
      !range.Contains(static_cast<double>(parsed))) {
    impl_->Fail(n, impl_->ChildPath(key) + " = " + n.Scalar() + "; violated: " +
                       (range.Contains(static_cast<double>(parsed)) ? "fits in 32 bits"
                                                                    : range.Describe()));
  }
  *value = static_cast<int>(parsed);
}

void YamlReader::Visit(std::string_view key, std::uint64_t* value) {
  const YAML::Node n = impl_->Scalar(key);
  if (!n.IsDefined()) return;
  if (!n.Scalar().empty() && n.Scalar()[0] == '-') {
    impl_->Fail(n, impl_->ChildPath(key) + " = " + n.Scalar() + "; violated: >= 0");
  }
  try {
    *value = n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    impl_->Fail(
        n, impl_->ChildPath(key) + ": expected a non-negative integer, got '" + n.Scalar() + "'");
  }
}

void YamlReader::Visit(std::string_view key, bool* value) {
  const YAML::Node n = impl_->Scalar(key);
  if (!n.IsDefined()) return;
  try {
    *value = n.as<bool>();
  } catch (const YAML::Exception&) {
    impl_->Fail(n, impl_->ChildPath(key) + ": expected true or false, got '" + n.Scalar() + "'");
  }
}

void YamlReader::Visit(std::string_view key, std::string* value) {
  const YAML::Node n = impl_->Scalar(key);
  if (n.IsDefined()) *value = n.Scalar();
}

void YamlReader::Visit(std::string_view key, Eigen::Vector3d* value, const Range& range) {
  std::vector<double> v(value->data(), value->data() + 3);
  const YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence() || n.size() != 3) {
    impl_->Fail(n, impl_->ChildPath(key) + ": expected a list of 3 numbers [x, y, z]");
  }
  Visit(key, &v, range);
  *value = Eigen::Vector3d(v[0], v[1], v[2]);
}

void YamlReader::Visit(std::string_view key, std::vector<double>* value, const Range& range) {
  const YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) return;
  const std::string path = impl_->ChildPath(key);
  if (!n.IsSequence()) impl_->Fail(n, path + ": expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar())
      impl_->Fail(n[i], path + "[" + std::to_string(i) + "]: expected a number");
    out.push_back(impl_->ReadDouble(n[i], path + "[" + std::to_string(i) + "]", range));
  }
  *value = std::move(out);
}

void YamlReader::Visit(std::string_view key, std::optional<double>* value, const Range& range) {
  const YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) return;
  if (n.IsNull()) {
    value->reset();
    return;
  }
  if (!n.IsScalar()) impl_->Fail(n, impl_->ChildPath(key) + ": expected a number or null");
  *value = impl_->ReadDouble(n, impl_->ChildPath(key), range);
}

void YamlReader::Visit(std::string_view key, std::vector<std::string>* value) {
  const YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) return;
  const std::string path = impl_->ChildPath(key);
  if (!n.IsSequence()) impl_->Fail(n, path + ": expected a list of values");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      impl_->Fail(n[i], path + "[" + std::to_string(i) + "]: expected a single value");
    }
    out.push_back(n[i].Scalar());
  }
  *value = std::move(out);
}

void YamlReader::VisitChoice(std::string_view key, std::string* value,
                             const std::vector<std::string>& choices) {
  const YAML::Node n = impl_->Scalar(key);
  if (!n.IsDefined()) return;
  if (std::find(choices.begin(), choices.end(), n.Scalar()) == choices.end()) {
    impl_->Fail(
        n, impl_->ChildPath(key) + " = '" + n.Scalar() + "'; expected one of: " + Join(choices));
  }
  *value = n.Scalar();
}

void YamlReader::Require(bool ok, std::string_view key, const std::string& what) {
  if (ok) return;
  YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) n = impl_->stack.back().node;
  impl_->Fail(n, impl_->ChildPath(key) + ": " + what);
}

bool YamlReader::BeginMap(std::string_view key) {
  const YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) return false;
  const std::string path = impl_->ChildPath(key);
  if (!n.IsMap()) impl_->Fail(n, path + ": expected a map of keys");
  impl_->stack.push_back({n, path, {}});
  return true;
}

void YamlReader::EndMap() {
  impl_->CheckUnknownKeys(impl_->stack.back());
  impl_->stack.pop_back();
}

bool YamlReader::BeginList(std::string_view key, size_t* size) {
  const YAML::Node n = impl_->Child(key);
  if (!n.IsDefined()) return false;
  const std::string path = impl_->ChildPath(key);
  if (!n.IsSequence()) impl_->Fail(n, path + ": expected a list");
  impl_->stack.push_back({n, path, {}});
  *size = n.size();
  return true;
}

void YamlReader::BeginItem(size_t index) {
  const Impl::Frame& list = impl_->stack.back();
  const YAML::Node item = list.node[index];
  const std::string path = list.path + "[" + std::to_string(index) + "]";
  if (!item.IsMap()) impl_->Fail(item, path + ": expected a map of keys");
  impl_->stack.push_back({item, path, {}});
}

void YamlReader::EndItem() { EndMap(); }

void YamlReader::EndList() { impl_->stack.pop_back(); }

// ------------------------------------------------------------------------------------------------
// YamlWriter

struct YamlWriter::Impl {
  YAML::Emitter out;
  bool closed = false;
};

YamlWriter::YamlWriter() : impl_(std::make_unique<Impl>()) { impl_->out << YAML::BeginMap; }
YamlWriter::~YamlWriter() = default;

std::string YamlWriter::Text() {
  if (!impl_->closed) {
    impl_->out << YAML::EndMap;
    impl_->closed = true;
  }
  return std::string(impl_->out.c_str()) + "\n";
}

void YamlWriter::Visit(std::string_view key, double* value, const Range&) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << FormatDouble(*value);
}
void YamlWriter::Visit(std::string_view key, int* value, const Range&) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << *value;
}
void YamlWriter::Visit(std::string_view key, std::uint64_t* value) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << *value;
}
void YamlWriter::Visit(std::string_view key, bool* value) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << *value;
}
void YamlWriter::Visit(std::string_view key, std::string* value) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << YAML::DoubleQuoted << *value;
}
void YamlWriter::Visit(std::string_view key, Eigen::Vector3d* value, const Range& range) {
  std::vector<double> v(value->data(), value->data() + 3);
  Visit(key, &v, range);
}
void YamlWriter::Visit(std::string_view key, std::vector<double>* value, const Range&) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const double x : *value) impl_->out << FormatDouble(x);
  impl_->out << YAML::EndSeq;
}
void YamlWriter::Visit(std::string_view key, std::optional<double>* value, const Range&) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value;
  if (value->has_value()) {
    impl_->out << FormatDouble(**value);
  } else {
    impl_->out << YAML::Null;
  }
}
void YamlWriter::Visit(std::string_view key, std::vector<std::string>* value) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& x : *value) impl_->out << YAML::DoubleQuoted << x;
  impl_->out << YAML::EndSeq;
}
void YamlWriter::VisitChoice(std::string_view key, std::string* value,
                             const std::vector<std::string>&) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << *value;
}
bool YamlWriter::BeginMap(std::string_view key) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
  return true;
}
void YamlWriter::EndMap() { impl_->out << YAML::EndMap; }
bool YamlWriter::BeginList(std::string_view key, size_t*) {
  impl_->out << YAML::Key << std::string(key) << YAML::Value << YAML::BeginSeq;
  return true;
}
void YamlWriter::BeginItem(size_t) { impl_->out << YAML::BeginMap; }
void YamlWriter::EndItem() { impl_->out << YAML::EndMap; }
void YamlWriter::EndList() { impl_->out << YAML::EndSeq; }

}  // namespace nbv::config
