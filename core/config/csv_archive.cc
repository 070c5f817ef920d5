#include "core/config/csv_archive.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/common/check.h"
#include "core/common/error.h"

namespace nbv::config {
namespace {

// The shortest of %.15g, %.16g, %.17g that reads back to the same double.
std::string ShortestDouble(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[40];
  for (const int digits : {15, 16, 17}) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

std::string Quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

[[noreturn]] void NotFlat(std::string_view key) {
  const std::string message =
      "CSV records hold scalar fields only; '" + std::string(key) + "' is not";
  NBV_CHECK_MSG(false, message.c_str());
  std::abort();
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// CsvWriter

struct CsvWriter::Impl {
  std::vector<std::string> keys;
  std::vector<std::string> cells;
  void Add(std::string_view key, std::string cell) {
    keys.emplace_back(key);
    cells.push_back(std::move(cell));
  }
};

CsvWriter::CsvWriter() : impl_(std::make_unique<Impl>()) {}
CsvWriter::~CsvWriter() = default;
const std::vector<std::string>& CsvWriter::keys() const { return impl_->keys; }
const std::vector<std::string>& CsvWriter::cells() const { return impl_->cells; }

void CsvWriter::Visit(std::string_view key, double* value, const Range&) {
  impl_->Add(key, ShortestDouble(*value));
}
void CsvWriter::Visit(std::string_view key, int* value, const Range&) {
  impl_->Add(key, std::to_string(*value));
}
void CsvWriter::Visit(std::string_view key, std::uint64_t* value) {
  impl_->Add(key, std::to_string(*value));
}
void CsvWriter::Visit(std::string_view key, bool* value) { impl_->Add(key, *value ? "1" : "0"); }
void CsvWriter::Visit(std::string_view key, std::string* value) { impl_->Add(key, Quote(*value)); }
void CsvWriter::Visit(std::string_view key, Eigen::Vector3d*, const Range&) { NotFlat(key); }
void CsvWriter::Visit(std::string_view key, std::vector<double>*, const Range&) { NotFlat(key); }
void CsvWriter::Visit(std::string_view key, std::optional<double>* value, const Range&) {
  impl_->Add(key, value->has_value() ? ShortestDouble(**value) : "");
}
void CsvWriter::Visit(std::string_view key, std::vector<std::string>*) { NotFlat(key); }
void CsvWriter::VisitChoice(std::string_view key, std::string* value,
                            const std::vector<std::string>&) {
  impl_->Add(key, Quote(*value));
}
bool CsvWriter::BeginMap(std::string_view key) { NotFlat(key); }
void CsvWriter::EndMap() {}
bool CsvWriter::BeginList(std::string_view key, size_t*) { NotFlat(key); }
void CsvWriter::BeginItem(size_t) {}
void CsvWriter::EndItem() {}
void CsvWriter::EndList() {}

// ------------------------------------------------------------------------------------------------
// CsvRowReader

struct CsvRowReader::Impl {
  std::vector<std::string> keys;
  std::vector<std::string> cells;
  std::string file;
  int line = 0;
  bool absent_keep_defaults = false;

  // Whether the row has the key; false only for a key absent from a header that may lack it.
  bool Has(std::string_view key) const {
    if (!absent_keep_defaults) return true;
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  }

  size_t Index(std::string_view key) const {
    for (size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == key) return i;
    }
    const std::string message = "CSV key '" + std::string(key) + "' is not in the header";
    NBV_CHECK_MSG(false, message.c_str());
    return 0;
  }
  [[noreturn]] void Fail(size_t column, const std::string& message) const {
    throw InputError(Where(file, line, static_cast<int>(column) + 1) + keys[column] + ": " +
                     message);
  }
  // The cell of `key`; a row with too few cells is an error at its end.
  const std::string& Cell(std::string_view key) const {
    const size_t i = Index(key);
    if (i >= cells.size()) {
      Fail(i, "missing cell (the row has " + std::to_string(cells.size()) + " of " +
                  std::to_string(keys.size()) + ")");
    }
    return cells[i];
  }
  double Double(std::string_view key, const Range& range) const {
    const std::string& text = Cell(key);
    const size_t column = Index(key);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      Fail(column, "expected a number, got '" + text + "'");
    }
    if (std::isfinite(value) && !range.Contains(value)) {
      Fail(column, text + "; violated: " + range.Describe());
    }
    return value;
  }
  long long Integer(std::string_view key) const {
    const std::string& text = Cell(key);
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
      Fail(Index(key), "expected an integer, got '" + text + "'");
    }
    return value;
  }
};

CsvRowReader::CsvRowReader(std::vector<std::string> keys, std::vector<std::string> cells,
                           std::string file, int line, bool absent_keep_defaults)
    : impl_(std::make_unique<Impl>()) {
  impl_->absent_keep_defaults = absent_keep_defaults;
  impl_->keys = std::move(keys);
  impl_->cells = std::move(cells);
  impl_->file = std::move(file);
  impl_->line = line;
  if (impl_->cells.size() > impl_->keys.size()) {
    throw InputError(Where(impl_->file, impl_->line) + "row has " +
                     std::to_string(impl_->cells.size()) + " cells, the header " +
                     std::to_string(impl_->keys.size()));
  }
}
CsvRowReader::~CsvRowReader() = default;

void CsvRowReader::Visit(std::string_view key, double* value, const Range& range) {
  if (!impl_->Has(key)) return;
  *value = impl_->Double(key, range);
}
void CsvRowReader::Visit(std::string_view key, int* value, const Range& range) {
  if (!impl_->Has(key)) return;
  const long long v = impl_->Integer(key);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max() ||
      !range.Contains(static_cast<double>(v))) {
    impl_->Fail(impl_->Index(key), std::to_string(v) + "; violated: " + range.Describe());
  }
  *value = static_cast<int>(v);
}
void CsvRowReader::Visit(std::string_view key, std::uint64_t* value) {
  if (!impl_->Has(key)) return;
  const std::string& text = impl_->Cell(key);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || errno == ERANGE) {
    impl_->Fail(impl_->Index(key), "expected a non-negative integer, got '" + text + "'");
  }
  *value = v;
}
void CsvRowReader::Visit(std::string_view key, bool* value) {
  if (!impl_->Has(key)) return;
  const std::string& text = impl_->Cell(key);
  if (text != "0" && text != "1")
    impl_->Fail(impl_->Index(key), "expected 0 or 1, got '" + text + "'");
  *value = text == "1";
}
void CsvRowReader::Visit(std::string_view key, std::string* value) {
  if (impl_->Has(key)) *value = impl_->Cell(key);
}
void CsvRowReader::Visit(std::string_view key, Eigen::Vector3d*, const Range&) { NotFlat(key); }
void CsvRowReader::Visit(std::string_view key, std::vector<double>*, const Range&) { NotFlat(key); }
void CsvRowReader::Visit(std::string_view key, std::optional<double>* value, const Range& range) {
  if (!impl_->Has(key)) return;
  if (impl_->Cell(key).empty()) {
    value->reset();
  } else {
    *value = impl_->Double(key, range);
  }
}
void CsvRowReader::Visit(std::string_view key, std::vector<std::string>*) { NotFlat(key); }
void CsvRowReader::VisitChoice(std::string_view key, std::string* value,
                               const std::vector<std::string>& choices) {
  if (!impl_->Has(key)) return;
  const std::string& text = impl_->Cell(key);
  for (const std::string& c : choices) {
    if (c == text) {
      *value = text;
      return;
    }
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  impl_->Fail(impl_->Index(key), "'" + text + "'; expected one of: " + list);
}
void CsvRowReader::Require(bool ok, std::string_view key, const std::string& what) {
  if (!ok) impl_->Fail(impl_->Index(key), what);
}
bool CsvRowReader::BeginMap(std::string_view key) { NotFlat(key); }
void CsvRowReader::EndMap() {}
bool CsvRowReader::BeginList(std::string_view key, size_t*) { NotFlat(key); }
void CsvRowReader::BeginItem(size_t) {}
void CsvRowReader::EndItem() {}
void CsvRowReader::EndList() {}

// ------------------------------------------------------------------------------------------------

namespace csv_internal {

std::string JoinRow(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) line += ',';
    line += cells[i];
  }
  return line + "\n";
}

std::vector<std::vector<std::string>> SplitRows(const std::string& text, const std::string& file,
                                                std::vector<int>* lines) {
  std::vector<std::vector<std::string>> rows;
  lines->clear();
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    std::vector<std::string> row;
    lines->push_back(line);
    std::string cell;
    while (true) {
      if (i < text.size() && text[i] == '"') {
        const int quote_line = line;
        ++i;
        while (true) {
          if (i >= text.size()) throw InputError(Where(file, quote_line) + "unterminated quote");
          if (text[i] == '"') {
            if (i + 1 < text.size() && text[i + 1] == '"') {
              cell += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          cell += text[i++];
        }
      }
      while (i < text.size() && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
        cell += text[i++];
      }
      row.push_back(std::move(cell));
      cell.clear();
      if (i < text.size() && text[i] == ',') {
        ++i;
        continue;
      }
      if (i < text.size() && text[i] == '\r') ++i;
      if (i < text.size() && text[i] == '\n') {
        ++i;
        ++line;
      }
      break;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void CheckHeader(const std::vector<std::string>& header, const std::vector<std::string>& keys,
                 const std::string& file) {
  for (size_t i = 0; i < std::max(header.size(), keys.size()); ++i) {
    const std::string got = i < header.size() ? header[i] : "(nothing)";
    const std::string want = i < keys.size() ? keys[i] : "(nothing)";
    if (got != want) {
      throw InputError(Where(file, 1, static_cast<int>(i) + 1) + "header column " +
                       std::to_string(i + 1) + " is '" + got + "', expected '" + want + "'");
    }
  }
}

void CheckHeaderSubset(const std::vector<std::string>& header, const std::vector<std::string>& keys,
                       const std::string& file) {
  size_t next = 0;  // the first key a column may still be
  for (size_t i = 0; i < header.size(); ++i) {
    const auto it = std::find(keys.begin() + static_cast<long>(next), keys.end(), header[i]);
    if (it == keys.end()) {
      const bool known = std::find(keys.begin(), keys.end(), header[i]) != keys.end();
      throw InputError(Where(file, 1, static_cast<int>(i) + 1) + "header column " +
                       std::to_string(i + 1) + " '" + header[i] + "' " +
                       (known ? "is out of order" : "is not a known column"));
    }
    next = static_cast<size_t>(it - keys.begin()) + 1;
  }
}

}  // namespace csv_internal

}  // namespace nbv::config
