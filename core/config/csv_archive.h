#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config/archive.h"

namespace nbv::config {

// CSV tables of flat records through their Serialize field list (the same declaration that writes
// and reads their JSON): one column per field, named by its key, in field order. A record for CSV
// has scalar fields only (numbers, optional numbers, bools, strings, choices); a nested struct, a
// list or a vector is a programmer error (NBV_CHECK).
//
// Cells: integers exactly; doubles as the shortest text that reads back to the same value
// ("0.1", "2", "1e-07"; "nan", "inf" for non-finite values); an absent optional number is an
// empty cell; bools as 1 / 0; strings quoted (RFC 4180) when they hold a comma, quote or line
// break. Lines end with "\n".
class CsvWriter final : public Archive {
 public:
  CsvWriter();
  ~CsvWriter() override;
  // The keys visited so far, and the cells.
  const std::vector<std::string>& keys() const;
  const std::vector<std::string>& cells() const;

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

// Reads one row of a table whose header was checked against the record's keys. Errors are
// nbv::InputError naming file:line:column and the column ("out/t/views.csv:5:14: detected:
// expected an integer, got 'x'").
class CsvRowReader final : public Archive {
 public:
  // `cells` in the header's order; `line` is the 1-based line of the row in `file`. With
  // `absent_keep_defaults`, a key the header lacks leaves its field as it is (a table written
  // before the field existed); otherwise visiting it is a programmer error.
  CsvRowReader(std::vector<std::string> keys, std::vector<std::string> cells, std::string file,
               int line, bool absent_keep_defaults = false);
  ~CsvRowReader() override;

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

namespace csv_internal {
std::string JoinRow(const std::vector<std::string>& cells);
// Splits CSV text into rows of cells (RFC 4180 quoting); `lines[i]` is the 1-based line on which
// row i starts. A malformed quote is an InputError naming file:line.
std::vector<std::vector<std::string>> SplitRows(const std::string& text, const std::string& file,
                                                std::vector<int>* lines);
// Throws unless `header` is exactly `keys` (naming the first difference).
void CheckHeader(const std::vector<std::string>& header, const std::vector<std::string>& keys,
                 const std::string& file);
// Throws unless `header` is `keys` with some left out, in the same order (naming the first
// column that is not one of them, or out of order).
void CheckHeaderSubset(const std::vector<std::string>& header, const std::vector<std::string>& keys,
                       const std::string& file);
}  // namespace csv_internal

template <typename T>
std::vector<std::string> CsvKeys() {
  T record;
  CsvWriter writer;
  record.Serialize(&writer);
  return writer.keys();
}

// The header line and one line per row.
template <typename T>
std::string ToCsv(const std::vector<T>& rows) {
  std::string text = csv_internal::JoinRow(CsvKeys<T>());
  for (const T& row : rows) {
    T copy = row;
    CsvWriter writer;
    copy.Serialize(&writer);
    text += csv_internal::JoinRow(writer.cells());
  }
  return text;
}

// Reads what ToCsv writes; the header must be exactly the record's keys.
template <typename T>
std::vector<T> FromCsv(const std::string& text, const std::string& file) {
  std::vector<int> lines;
  const std::vector<std::vector<std::string>> rows = csv_internal::SplitRows(text, file, &lines);
  const std::vector<std::string> keys = CsvKeys<T>();
  csv_internal::CheckHeader(rows.empty() ? std::vector<std::string>{} : rows[0], keys, file);
  std::vector<T> out;
  for (size_t i = 1; i < rows.size(); ++i) {
    CsvRowReader reader(keys, rows[i], file, lines[i]);
    T record;
    record.Serialize(&reader);
    out.push_back(std::move(record));
  }
  return out;
}

// Reads a table written by an older version of the record: the header may lack some of the
// record's columns (those keep their defaults), but every column it has must be one of the
// record's, in the record's order.
template <typename T>
std::vector<T> FromCsvAllowingAbsentColumns(const std::string& text, const std::string& file) {
  std::vector<int> lines;
  const std::vector<std::vector<std::string>> rows = csv_internal::SplitRows(text, file, &lines);
  const std::vector<std::string> header = rows.empty() ? std::vector<std::string>{} : rows[0];
  csv_internal::CheckHeaderSubset(header, CsvKeys<T>(), file);
  std::vector<T> out;
  for (size_t i = 1; i < rows.size(); ++i) {
    CsvRowReader reader(header, rows[i], file, lines[i], /*absent_keep_defaults=*/true);
    T record;
    record.Serialize(&reader);
    out.push_back(std::move(record));
  }
  return out;
}

}  // namespace nbv::config
