#pragma once

#include <cstdint>
#include <string>

#include "core/geometry/image.h"

namespace nbv::harness {

// PNG writers. Each writes to a temporary file beside `path` and renames it, so a reader never sees
// half a picture. Throw std::runtime_error naming the path when it cannot be written.
void WritePngRgb(const std::string& path, const RgbImage& rgb);
void WritePngGray8(const std::string& path, const Image<std::uint8_t>& gray);
void WritePngGray16(const std::string& path, const Image<std::uint16_t>& gray);

// Reads an 8-bit RGB PNG (for tests and tools).
RgbImage ReadPngRgb(const std::string& path);

// Depth in millimetres, 16 bit (0 = invalid; values beyond 65.535 m are clamped).
Image<std::uint16_t> DepthToMillimetres(const DepthImage& depth);

// Renames `temporary` onto `path` (same directory), the last step of every atomic write.
void CommitFile(const std::string& temporary, const std::string& path);
std::string TemporaryPathFor(const std::string& path);

}  // namespace nbv::harness
