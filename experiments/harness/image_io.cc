#include "experiments/harness/image_io.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "core/common/check.h"
#include "experiments/harness/atomic_file.h"

namespace nbv::harness {
namespace {

void WritePng(const std::string& path, int width, int height, int bit_depth, int color_type,
              const std::vector<png_bytep>& rows) {
  const std::string temporary = TemporaryPathFor(path);
  FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": PNG encoding failed");
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // our samples are little-endian in memory
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(file) != 0) throw std::runtime_error(path + ": write failed");
  CommitFile(temporary, path);
}

template <typename T>
std::vector<png_bytep> Rows(const Image<T>& image) {
  std::vector<png_bytep> rows(image.height());
  for (int v = 0; v < image.height(); ++v) {
    rows[v] = reinterpret_cast<png_bytep>(const_cast<T*>(&image.at(0, v, 0)));
  }
  return rows;
}

}  // namespace

void WritePngRgb(const std::string& path, const RgbImage& rgb) {
  NBV_CHECK(rgb.channels() == 3);
  WritePng(path, rgb.width(), rgb.height(), 8, PNG_COLOR_TYPE_RGB, Rows(rgb));
}

void WritePngGray8(const std::string& path, const Image<std::uint8_t>& gray) {
  NBV_CHECK(gray.channels() == 1);
  WritePng(path, gray.width(), gray.height(), 8, PNG_COLOR_TYPE_GRAY, Rows(gray));
}

void WritePngGray16(const std::string& path, const Image<std::uint16_t>& gray) {
  NBV_CHECK(gray.channels() == 1);
  WritePng(path, gray.width(), gray.height(), 16, PNG_COLOR_TYPE_GRAY, Rows(gray));
}

RgbImage ReadPngRgb(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    throw std::runtime_error(path + ": cannot read PNG");
  }
  image.format = PNG_FORMAT_RGB;
  RgbImage rgb(static_cast<int>(image.width), static_cast<int>(image.height), 3);
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) {
    png_image_free(&image);
    throw std::runtime_error(path + ": cannot decode PNG");
  }
  return rgb;
}

Image<std::uint16_t> DepthToMillimetres(const DepthImage& depth) {
  Image<std::uint16_t> mm(depth.width(), depth.height());
  for (int v = 0; v < depth.height(); ++v) {
    for (int u = 0; u < depth.width(); ++u) {
      const double z = depth.at(u, v);
      mm.at(u, v) = (std::isfinite(z) && z > 0.0)
                        ? static_cast<std::uint16_t>(std::min(65535.0, std::round(z * 1000.0)))
                        : 0;
    }
  }
  return mm;
}

}  // namespace nbv::harness
