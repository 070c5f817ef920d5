#include "core/perception/fruit_mask.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nbv::perception {
namespace {

// True when `hue_deg` (in [0, 360)) lies on the arc from hue_min_deg to hue_max_deg, going up,
// with both ends included and angles taken modulo 360.
bool HueInRange(double hue_deg, double hue_min_deg, double hue_max_deg) {
  const double span = hue_max_deg - hue_min_deg;
  if (span >= 360.0) return true;
  double offset = std::fmod(hue_deg - hue_min_deg, 360.0);
  if (offset < 0.0) offset += 360.0;
  return offset <= span;
}

}  // namespace

void RgbToHsv(std::uint8_t r, std::uint8_t g, std::uint8_t b, double* hue_deg, double* saturation,
              double* value) {
  NBV_CHECK(hue_deg != nullptr && saturation != nullptr && value != nullptr);
  const int max = std::max({r, g, b});
  const int min = std::min({r, g, b});
  const double delta = max - min;
  *value = max / 255.0;
  *saturation = max == 0 ? 0.0 : delta / max;
  double h = 0.0;  // grey has no hue; call it 0
  if (delta > 0.0) {
    if (max == r) {
      h = 60.0 * ((g - b) / delta);
    } else if (max == g) {
      h = 60.0 * ((b - r) / delta + 2.0);
    } else {
      h = 60.0 * ((r - g) / delta + 4.0);
    }
    if (h < 0.0) h += 360.0;
    if (h >= 360.0) h -= 360.0;
  }
  *hue_deg = h;
}

MaskImage FruitMask(const RgbImage& rgb, const FruitMaskConfig& config) {
  NBV_CHECK_MSG(rgb.channels() == 3, "FruitMask needs a three-channel RGB image");
  MaskImage mask(rgb.width(), rgb.height(), 1, 0);
  for (int v = 0; v < rgb.height(); ++v) {
    for (int u = 0; u < rgb.width(); ++u) {
      double hue_deg, saturation, value;
      RgbToHsv(rgb.at(u, v, 0), rgb.at(u, v, 1), rgb.at(u, v, 2), &hue_deg, &saturation, &value);
      const bool fruit = saturation >= config.saturation_min && value >= config.value_min &&
                         HueInRange(hue_deg, config.hue_min_deg, config.hue_max_deg);
      mask.at(u, v) = fruit ? 1 : 0;
    }
  }
  return mask;
}

}  // namespace nbv::perception
