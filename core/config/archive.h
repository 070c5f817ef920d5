#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace nbv::config {

// The allowed interval of a number; Describe() is what an error message shows.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }

  // False for NaN and infinities, whatever the bounds.
  bool Contains(double x) const;
  std::string Describe() const;  // e.g. "> 0" or "in [0.02, 0.15]"
};

// One field list drives loading, saving and printing (Drake's Serialize(Archive*) pattern). Each
// config struct has
//   template <typename Archive> void Serialize(Archive* a) { a->Visit("voxel_size_m",
//   &voxel_size_m, Range::Positive()); ... }
// and an archive reads the fields from YAML, writes them, or checks them.
class Archive {
 public:
  virtual ~Archive() = default;

  virtual void Visit(std::string_view key, double* value, const Range& range = {}) = 0;
  virtual void Visit(std::string_view key, int* value, const Range& range = {}) = 0;
  virtual void Visit(std::string_view key, std::uint64_t* value) = 0;
  virtual void Visit(std::string_view key, bool* value) = 0;
  virtual void Visit(std::string_view key, std::string* value) = 0;
  // A 3-vector written as [x, y, z]; the range applies to each component.
  virtual void Visit(std::string_view key, Eigen::Vector3d* value, const Range& range = {}) = 0;
  virtual void Visit(std::string_view key, std::vector<double>* value, const Range& range = {}) = 0;
  // A number that may be absent: a metric with no data (nothing detected) is no value, never 0.
  // Written as null (JSON, YAML) or an empty cell (CSV); the range applies to a present value.
  virtual void Visit(std::string_view key, std::optional<double>* value,
                     const Range& range = {}) = 0;
  virtual void Visit(std::string_view key, std::vector<std::string>* value) = 0;
  // A string that must be one of `choices`.
  virtual void VisitChoice(std::string_view key, std::string* value,
                           const std::vector<std::string>& choices) = 0;

  // A nested struct with its own Serialize.
  template <typename T>
  void Visit(std::string_view key, T* nested) {
    if (!BeginMap(key)) return;
    nested->Serialize(this);
    EndMap();
  }

  // A list of nested structs.
  template <typename T>
  void Visit(std::string_view key, std::vector<T>* list) {
    size_t n = list->size();
    if (!BeginList(key, &n)) return;
    list->resize(n);
    for (size_t i = 0; i < n; ++i) {
      BeginItem(i);
      (*list)[i].Serialize(this);
      EndItem();
    }
    EndList();
  }

  // An enum stored by name.
  template <typename E>
  void VisitEnum(std::string_view key, E* value,
                 std::initializer_list<std::pair<const char*, E>> names) {
    std::string text;
    std::vector<std::string> choices;
    for (const auto& [name, e] : names) {
      choices.emplace_back(name);
      if (e == *value) text = name;
    }
    VisitChoice(key, &text, choices);
    for (const auto& [name, e] : names) {
      if (text == name) *value = e;
    }
  }

  // A check across fields, made after they were visited: a reader throws an InputError at the
  // location of `key` when `ok` is false; other archives ignore it.
  virtual void Require(bool ok, std::string_view key, const std::string& what) = 0;

 protected:
  // Reader: false when the key is absent (the defaults stay).
  virtual bool BeginMap(std::string_view key) = 0;
  virtual void EndMap() = 0;
  // On entry *size is the current length; a reader sets it to the length in the file.
  virtual bool BeginList(std::string_view key, size_t* size) = 0;
  virtual void BeginItem(size_t index) = 0;
  virtual void EndItem() = 0;
  virtual void EndList() = 0;
};

}  // namespace nbv::config
