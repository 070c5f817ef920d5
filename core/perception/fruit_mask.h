#pragma once

#include "core/config/archive.h"
#include "core/geometry/image.h"

namespace nbv::perception {

// HSV thresholds for red sweet peppers. Hue in degrees, wrapping at 0: a pixel is fruit when hue is
// in [hue_min_deg, hue_max_deg] (hue_min_deg may be negative, i.e. magenta-red), saturation >=
// saturation_min and value >= value_min (both in [0, 1]).
struct FruitMaskConfig {
  double hue_min_deg = -20.0;
  double hue_max_deg = 35.0;
  double saturation_min = 0.45;
  double value_min = 0.12;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("hue_min_deg", &hue_min_deg, config::Range::Closed(-180.0, 180.0));
    a->Visit("hue_max_deg", &hue_max_deg, config::Range::Closed(-180.0, 360.0));
    a->Require(hue_min_deg < hue_max_deg, "hue_max_deg", "must be > hue_min_deg");
    a->Visit("saturation_min", &saturation_min, config::Range::Closed(0.0, 1.0));
    a->Visit("value_min", &value_min, config::Range::Closed(0.0, 1.0));
  }
};

// Hue (degrees, [0, 360)), saturation and value ([0, 1]) of an 8-bit RGB colour.
void RgbToHsv(std::uint8_t r, std::uint8_t g, std::uint8_t b, double* hue_deg, double* saturation,
              double* value);

// 1 where the colour image shows a red fruit, 0 elsewhere.
MaskImage FruitMask(const RgbImage& rgb, const FruitMaskConfig& config);

}  // namespace nbv::perception
