#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/geometry/pose.h"

namespace nbv::harness {

// A free-flying camera view: where the camera is and the point it looks at (image "up" as close
// to world +z as possible).
struct ViewPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d look_at_m = Eigen::Vector3d::UnitX();

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("position_m", &position_m, config::Range::Closed(-20.0, 20.0));
    a->Visit("look_at_m", &look_at_m, config::Range::Closed(-20.0, 20.0));
    a->Require((look_at_m - position_m).norm() > 1e-6, "look_at_m", "must differ from position_m");
  }

  Pose CameraPose() const;
};

// A views file (scenarios/views/*.yaml).
struct ViewList {
  std::vector<ViewPose> views;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("views", &views);
    a->Require(!views.empty(), "views", "must list at least one view");
  }
};

}  // namespace nbv::harness
