#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/geometry/triangle_mesh.h"

namespace nbv::sim {

// One fruit of a plant template: where it hangs relative to the plant origin and the size of its
// axis-aligned bounding box (from the reference fruit layouts, models/plants/README.md).
struct FruitTemplate {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // fruit centre - plant origin
  Eigen::Vector3d size_m = Eigen::Vector3d(0.07, 0.07, 0.08);

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("offset_m", &offset_m);
    a->Visit("size_m", &size_m, config::Range::Closed(0.02, 0.2));
  }
};

// A plant template (models/plants/<name>.yaml): the fruit layout and the foliage statistics from
// which a plant is generated deterministically by seed.
struct PlantTemplate {
  std::string name;
  double height_m = 0.8;  // top of the main stem above the plant origin
  int leaf_count = 40;    // 20..75
  double leaf_length_min_m = 0.06;
  double leaf_length_max_m = 0.18;
  double canopy_radius_m = 0.22;  // how far leaves reach from the stem
  std::vector<FruitTemplate> fruits;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("height_m", &height_m, config::Range::Closed(0.3, 1.2));
    a->Visit("leaf_count", &leaf_count, config::Range::Closed(20, 75));
    a->Visit("leaf_length_min_m", &leaf_length_min_m, config::Range::Closed(0.03, 0.25));
    a->Visit("leaf_length_max_m", &leaf_length_max_m, config::Range::Closed(0.03, 0.25));
    a->Require(leaf_length_min_m <= leaf_length_max_m, "leaf_length_max_m",
               "must be >= leaf_length_min_m");
    a->Visit("canopy_radius_m", &canopy_radius_m, config::Range::Closed(0.05, 0.6));
    a->Visit("fruits", &fruits);
  }
};

// A straight capsule segment (stems, branches, petioles, peduncles), in the world frame.
struct Capsule {
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_W = Eigen::Vector3d::Zero();
  double radius_m = 0.005;
};

// Ground truth of one red fruit.
struct Fruit {
  int id = 0;  // index over the whole scenario, in plant order
  int index_in_plant = 0;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  // centre of the bounding box
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();    // bounding-box size of the mesh
  TriangleMesh mesh_W;                                 // closed, outward faces
  double volume_m3 = 0.0;                              // exact volume of mesh_W
  std::vector<Eigen::Vector3d> surface_samples_W;      // uniform over the area
};

// One generated plant: everything in the world frame.
struct Plant {
  std::string name;
  std::vector<Capsule> stems;        // stem, branches, petioles, peduncles (green-brown)
  std::vector<TriangleMesh> leaves;  // thin closed blades (green)
  std::vector<Fruit> fruits;         // red sweet peppers
};

// A pepper-shaped closed mesh centred at the origin with its bounding box exactly `size_m`
// (x, y, z; z is the long, hanging axis, the stem end at +z): 3 or 4 lobes, dimples at the stem
// and blossom ends, so that it is not an exact superellipsoid. Deterministic in `rng`.
TriangleMesh MakePepperMesh(const Eigen::Vector3d& size_m, Rng& rng);

// Generates a plant from its template at `origin_W` (the pot origin) rotated by `yaw_rad` about
// world z. Fruits are numbered from `first_fruit_id`; each gets `surface_samples` ground-truth
// points. Same arguments, same plant, bit for bit.
Plant GeneratePlant(const PlantTemplate& plant_template, const std::string& name,
                    const Eigen::Vector3d& origin_W, double yaw_rad, std::uint64_t seed,
                    int first_fruit_id, int surface_samples);

// Reads models/plants/<name>.yaml strictly (nbv::InputError on a bad file).
PlantTemplate LoadPlantTemplate(const std::string& path);

}  // namespace nbv::sim
