#include "experiments/harness/ply_io.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/common/check.h"
#include "experiments/harness/atomic_file.h"

namespace nbv::harness {

void WritePly(const std::string& path, const PointCloud& cloud, const std::vector<int>* cluster) {
  const bool has_color = !cloud.colors.empty();
  const bool has_fruit = !cloud.is_fruit.empty();
  const bool has_normals = !cloud.normals.empty();
  NBV_CHECK(!has_color || cloud.colors.size() == cloud.size());
  NBV_CHECK(!has_normals || cloud.normals.size() == cloud.size());
  NBV_CHECK(!has_fruit || cloud.is_fruit.size() == cloud.size());
  NBV_CHECK(cluster == nullptr || cluster->size() == cloud.size());
  const std::string temporary = TemporaryPathFor(path);
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << "ply\nformat binary_little_endian 1.0\ncomment nbvsc point cloud, world frame, metres\n"
        << "element vertex " << cloud.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n";
    if (has_normals) out << "property float nx\nproperty float ny\nproperty float nz\n";
    if (has_color) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (has_fruit) out << "property uchar fruit\n";
    if (cluster) out << "property int cluster\n";
    out << "end_header\n";
    for (size_t i = 0; i < cloud.size(); ++i) {
      const float xyz[3] = {static_cast<float>(cloud.points[i].x()),
                            static_cast<float>(cloud.points[i].y()),
                            static_cast<float>(cloud.points[i].z())};
      out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
      if (has_normals) {
        const float n[3] = {static_cast<float>(cloud.normals[i].x()),
                            static_cast<float>(cloud.normals[i].y()),
                            static_cast<float>(cloud.normals[i].z())};
        out.write(reinterpret_cast<const char*>(n), sizeof(n));
      }
      if (has_color) out.write(reinterpret_cast<const char*>(cloud.colors[i].data()), 3);
      if (has_fruit) out.write(reinterpret_cast<const char*>(&cloud.is_fruit[i]), 1);
      if (cluster) {
        const std::int32_t id = (*cluster)[i];
        out.write(reinterpret_cast<const char*>(&id), sizeof(id));
      }
    }
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  CommitFile(temporary, path);
}

PointCloud ReadPly(const std::string& path, std::vector<int>* cluster) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  size_t count = 0;
  bool has_color = false, has_fruit = false, has_normals = false, has_cluster = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string a, b, c;
    words >> a >> b >> c;
    if (a == "element" && b == "vertex") count = std::stoul(c);
    if (a == "property" && c == "red") has_color = true;
    if (a == "property" && c == "nx") has_normals = true;
    if (a == "property" && c == "fruit") has_fruit = true;
    if (a == "property" && c == "cluster") has_cluster = true;
  }
  PointCloud cloud;
  for (size_t i = 0; i < count; ++i) {
    float xyz[3];
    in.read(reinterpret_cast<char*>(xyz), sizeof(xyz));
    cloud.points.emplace_back(xyz[0], xyz[1], xyz[2]);
    if (has_normals) {
      float n[3];
      in.read(reinterpret_cast<char*>(n), sizeof(n));
      cloud.normals.emplace_back(n[0], n[1], n[2]);
    }
    if (has_color) {
      Eigen::Matrix<std::uint8_t, 3, 1> rgb;
      in.read(reinterpret_cast<char*>(rgb.data()), 3);
      cloud.colors.push_back(rgb);
    }
    if (has_fruit) {
      std::uint8_t f = 0;
      in.read(reinterpret_cast<char*>(&f), 1);
      cloud.is_fruit.push_back(f);
    }
    if (has_cluster) {
      std::int32_t id = 0;
      in.read(reinterpret_cast<char*>(&id), sizeof(id));
      if (cluster) cluster->push_back(id);
    }
  }
  if (!in) throw std::runtime_error(path + ": truncated PLY");
  return cloud;
}

void WritePlyMesh(const std::string& path, const TriangleMesh& mesh) {
  const std::string temporary = TemporaryPathFor(path);
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << "ply\nformat binary_little_endian 1.0\ncomment nbvsc mesh, world frame, metres\n"
        << "element vertex " << mesh.vertices.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "element face " << mesh.faces.size() << "\n"
        << "property list uchar int vertex_indices\nend_header\n";
    for (const Eigen::Vector3d& v : mesh.vertices) {
      const float xyz[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()),
                            static_cast<float>(v.z())};
      out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    }
    for (const auto& f : mesh.faces) {
      const std::uint8_t n = 3;
      const std::int32_t idx[3] = {f[0], f[1], f[2]};
      out.write(reinterpret_cast<const char*>(&n), 1);
      out.write(reinterpret_cast<const char*>(idx), sizeof(idx));
    }
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  CommitFile(temporary, path);
}

}  // namespace nbv::harness
