#pragma once

#include <iomanip>
#include <sstream>
#include <string>

namespace nbv::harness {

// `value` with `digits` digits after the point (CSV cells, terminal lines).
inline std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace nbv::harness
