#pragma once

#include <cstdint>
#include <string>

#include "core/geometry/image.h"

namespace nbv::harness {

// PNG writers, atomic (see atomic_file.h). Throw std::runtime_error naming the path when it cannot
// be written.
void WritePngRgb(const std::string& path, const RgbImage& rgb);
void WritePngGray8(const std::string& path, const Image<std::uint8_t>& gray);
void WritePngGray16(const std::string& path, const Image<std::uint16_t>& gray);

// Reads an 8-bit RGB PNG (for tests and tools).
RgbImage ReadPngRgb(const std::string& path);

// Depth in millimetres, 16 bit (0 = invalid; values beyond 65.535 m are clamped).
Image<std::uint16_t> DepthToMillimetres(const DepthImage& depth);

}  // namespace nbv::harness
