#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/check.h"

namespace nbv {

// A dense row-major image with `channels` values per pixel; row 0 is the top of the picture.
template <typename T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels = 1, T fill = T{})
      : width_(width),
        height_(height),
        channels_(channels),
        data_(static_cast<size_t>(width) * height * channels, fill) {
    NBV_CHECK(width >= 0 && height >= 0 && channels > 0);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }
  size_t size() const { return data_.size(); }

  T& at(int u, int v, int c = 0) { return data_[Index(u, v, c)]; }
  const T& at(int u, int v, int c = 0) const { return data_[Index(u, v, c)]; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

  bool operator!=(const Image& other) const { return !(*this == other); }
  bool operator==(const Image& other) const {
    return width_ == other.width_ && height_ == other.height_ && channels_ == other.channels_ &&
           data_ == other.data_;
  }

 private:
  size_t Index(int u, int v, int c) const {
    NBV_DCHECK(u >= 0 && u < width_ && v >= 0 && v < height_ && c >= 0 && c < channels_);
    return (static_cast<size_t>(v) * width_ + u) * channels_ + c;
  }

  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::vector<T> data_;
};

// Metric depth along the optical axis in metres; 0 marks an invalid pixel.
using DepthImage = Image<float>;
// 8-bit RGB, three channels.
using RgbImage = Image<std::uint8_t>;
// One byte per pixel: 0 or 1 (or 255 when written as a picture).
using MaskImage = Image<std::uint8_t>;
// Ground-truth label per pixel (see sim::Labels); 0 is background.
using LabelImage = Image<std::int32_t>;

}  // namespace nbv
