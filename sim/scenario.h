#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/perception/fruit_mask.h"
#include "sim/plant.h"
#include "sim/sensor_noise.h"

namespace nbv::sim {

enum class MountType { kStatic, kRetractable };

struct ArmConfig {
  MountType mount = MountType::kStatic;
  std::string arm_urdf = "ur5e/ur5e.urdf";  // relative to models_dir
  std::string mount_urdf = "ur5e/static_mount.urdf";
  // Joint values in the robot's dof order (mount joints first); empty = all zeros.
  std::vector<double> home_joints;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->VisitEnum("mount", &mount,
                 {{"static", MountType::kStatic}, {"retractable", MountType::kRetractable}});
    a->Visit("arm_urdf", &arm_urdf);
    a->Visit("mount_urdf", &mount_urdf);
    a->Visit("home_joints", &home_joints, config::Range::Closed(-10.0, 10.0));
  }
};

// The wrist RGB-D camera.
struct CameraConfig {
  int width = 640;
  int height = 480;
  double hfov_deg = 80.0;
  double min_range_m = 0.15;
  double max_range_m = 3.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("width", &width, config::Range::Closed(16, 4096));
    a->Visit("height", &height, config::Range::Closed(16, 4096));
    a->Visit("hfov_deg", &hfov_deg, config::Range::Closed(10.0, 170.0));
    a->Visit("min_range_m", &min_range_m, config::Range::Positive());
    a->Visit("max_range_m", &max_range_m, config::Range::Positive());
    a->Require(min_range_m < max_range_m, "max_range_m", "must be > min_range_m");
  }
};

// Axis-aligned box of allowed camera positions.
struct WorkspaceConfig {
  Eigen::Vector3d min_m = Eigen::Vector3d(-1.0, -1.0, 0.0);
  Eigen::Vector3d max_m = Eigen::Vector3d(1.0, 1.0, 2.0);

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("min_m", &min_m);
    a->Visit("max_m", &max_m);
    a->Require((min_m.array() < max_m.array()).all(), "max_m", "must be > min_m in x, y and z");
  }
};

struct PlantPlacement {
  std::string name;
  std::string template_name;  // models_dir/plants/<template>.yaml
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("template", &template_name);
    a->Visit("position_m", &position_m, config::Range::Closed(-10.0, 10.0));
    a->Visit("yaw_rad", &yaw_rad, config::Range::Closed(-7.0, 7.0));
    a->Require(!name.empty(), "name", "must not be empty");
    a->Require(!template_name.empty(), "template", "must not be empty");
  }
};

struct RoomConfig {
  bool walls = false;
  double wall_distance_m = 3.85;
  double wall_height_m = 2.8;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("walls", &walls);
    a->Visit("wall_distance_m", &wall_distance_m, config::Range::Closed(1.0, 20.0));
    a->Visit("wall_height_m", &wall_height_m, config::Range::Closed(0.5, 10.0));
  }
};

// Offscreen rendering settings. Thread count is a config value, never the machine's core count.
struct RenderConfig {
  int llvmpipe_threads = 0;  // LP_NUM_THREADS: 0 renders on the calling thread
  int primitive_slices = 8;  // tessellation of capsules and cylinders
  int primitive_stacks = 4;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("llvmpipe_threads", &llvmpipe_threads, config::Range::Closed(0, 64));
    a->Visit("primitive_slices", &primitive_slices, config::Range::Closed(6, 64));
    a->Visit("primitive_stacks", &primitive_stacks, config::Range::Closed(4, 64));
  }
};

// A scenario file (scenarios/*.yaml). Immutable after load.
struct ScenarioConfig {
  std::string name;
  std::uint64_t plant_seed = 1;  // geometry of every plant derives from it
  int fruit_surface_samples = 2000;
  std::string models_dir = "../models";  // relative to the scenario file
  ArmConfig arm;
  CameraConfig camera;
  sim::NoiseConfig noise;
  perception::FruitMaskConfig fruit_mask;
  WorkspaceConfig workspace;
  RoomConfig room;
  RenderConfig render;
  std::vector<PlantPlacement> plants;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("plant_seed", &plant_seed);
    a->Visit("fruit_surface_samples", &fruit_surface_samples, config::Range::Closed(100, 1000000));
    a->Visit("models_dir", &models_dir);
    a->Visit("arm", &arm);
    a->Visit("camera", &camera);
    a->Visit("noise", &noise);
    a->Visit("fruit_mask", &fruit_mask);
    a->Visit("workspace", &workspace);
    a->Visit("room", &room);
    a->Visit("render", &render);
    a->Visit("plants", &plants);
  }
};

// A loaded scenario: its config, the file it came from, and everything it references, resolved.
struct Scenario {
  ScenarioConfig config;
  std::string path;
  std::string arm_urdf_path;
  std::string mount_urdf_path;
  std::vector<PlantTemplate> plant_templates;  // one per config.plants entry
};

// Loads a scenario strictly (nbv::InputError naming file:line:column and key path), applies
// "key.path=value" overrides first, and loads the plant templates it names.
Scenario LoadScenario(const std::string& path,
                      const std::vector<std::pair<std::string, std::string>>& overrides = {});

}  // namespace nbv::sim
