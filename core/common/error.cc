#include "core/common/error.h"

namespace nbv {

std::string Where(const std::string& file, int line, int column) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  if (line > 0 && column > 0) out += ":" + std::to_string(column);
  return out + ": ";
}

}  // namespace nbv
