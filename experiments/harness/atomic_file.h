#pragma once

#include <string>

namespace nbv::harness {

// Every output is written to a temporary file beside its path and renamed into place, so a reader
// (or a crash) never leaves half a file.
std::string TemporaryPathFor(const std::string& path);
// Renames `temporary` onto `path`; throws std::runtime_error naming the path on failure.
void CommitFile(const std::string& temporary, const std::string& path);
// Writes `text` atomically.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace nbv::harness
