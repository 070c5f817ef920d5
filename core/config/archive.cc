#include "core/config/archive.h"

#include <cmath>
#include <sstream>

namespace nbv::config {

bool Range::Contains(double x) const {
  if (!std::isfinite(x)) return false;  // no config value is infinite
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  std::ostringstream out;
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    out << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  } else if (has_lo) {
    out << (lo_open ? "> " : ">= ") << lo;
  } else if (has_hi) {
    out << (hi_open ? "< " : "<= ") << hi;
  } else {
    out << "finite";
  }
  return out.str();
}

}  // namespace nbv::config
