#pragma once

#include <stdexcept>
#include <string>

namespace nbv {

// Bad input: a config, model or data file that cannot be used. The message names the file and,
// where known, the line, column and key path, so a user can fix it without reading code.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "file:line:column: " prefix for an InputError; line and column are 1-based, 0 omits them.
std::string Where(const std::string& file, int line = 0, int column = 0);

}  // namespace nbv
