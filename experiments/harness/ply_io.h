#pragma once

#include <string>
#include <vector>

#include "core/geometry/point_cloud.h"
#include "core/geometry/triangle_mesh.h"

namespace nbv::harness {

// Binary little-endian PLY: x y z (float), and nx ny nz (float), red green blue (uchar) and fruit
// (uchar) when the cloud has them, then `cluster` (int) when given (one per point: the id of the
// shape whose cluster holds the point, -1 for none), in that order. Written atomically.
void WritePly(const std::string& path, const PointCloud& cloud,
              const std::vector<int>* cluster = nullptr);

// Reads what WritePly writes (for tests and tools); the cluster ids into *cluster when given.
PointCloud ReadPly(const std::string& path, std::vector<int>* cluster = nullptr);

// A triangle mesh as binary little-endian PLY (float vertices, int vertex indices, faces wound
// counter-clockwise seen from outside). Written atomically.
void WritePlyMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace nbv::harness
