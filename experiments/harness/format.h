#pragma once

#include <iomanip>
#include <optional>
#include <sstream>
#include <string>

namespace nbv::harness {

// `value` with `digits` digits after the point (CSV cells, terminal lines).
inline std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// A fraction as a percentage with one decimal ("95.9 %"), or "n/a" when there is no value.
inline std::string Percent(const std::optional<double>& fraction) {
  return fraction ? Fixed(100.0 * *fraction, 1) + " %" : "n/a";
}

// Millimetres with two decimals ("1.74 mm"), or "n/a" when there is no value.
inline std::string Millimetres(const std::optional<double>& mm) {
  return mm ? Fixed(*mm, 2) + " mm" : "n/a";
}

}  // namespace nbv::harness
