#pragma once

#include <string>

#include "core/geometry/point_cloud.h"

namespace nbv::harness {

// Binary little-endian PLY: x y z (float), and nx ny nz (float), red green blue (uchar) and fruit
// (uchar) when the cloud has them, in that order. Written atomically.
void WritePly(const std::string& path, const PointCloud& cloud);

// Reads what WritePly writes (for tests and tools).
PointCloud ReadPly(const std::string& path);

}  // namespace nbv::harness
