#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/intrinsics.h"
#include "core/geometry/pose.h"
#include "core/motion/robot_model.h"
#include "sim/plant.h"
#include "sim/scenario.h"

namespace nbv::sim {

// Where World::Create keeps MuJoCo's compiled world model between processes. Compiling the
// generated MJCF (mj_loadXML: the meshes' normals, inertias and convex hulls) is most of a
// world's creation time, and the same for every trial of a scenario; the model in MuJoCo's binary
// format (mj_saveModel) loads back as the same model, field for field.
class CompiledModelStore {
 public:
  virtual ~CompiledModelStore() = default;
  // The bytes last saved under `key`, or nullopt.
  virtual std::optional<std::string> Load(const std::string& key) = 0;
  // Keeps `bytes` under `key`. A store that cannot keep them must not throw: the world is
  // complete without it.
  virtual void Save(const std::string& key, const std::string& bytes) = 0;
};

// The simulated world of a scenario: the robot, the generated plants with their ground truth, and
// the MuJoCo model assembled from both. Immutable after Create (MuJoCo's mjModel); whatever
// changes during a trial (joints, rendering buffers) lives outside it.
class World {
 public:
  // Builds the plants (deterministic from the scenario's plant_seed), the MJCF and the MuJoCo
  // model. Throws nbv::InputError on a bad scenario or model. With a store, the compiled model is
  // looked up there under a key that hashes MuJoCo's version and every byte the compiler reads
  // (the MJCF and its mesh files); a model found there that does not read back whole (its length
  // and checksum, recorded with it) is compiled again, and a compiled model is saved there.
  static std::unique_ptr<World> Create(const Scenario& scenario,
                                       CompiledModelStore* store = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const Scenario& scenario() const;
  const motion::RobotModel& robot() const;
  const std::vector<Plant>& plants() const;
  // Every red fruit, ordered by id (0..n-1).
  const std::vector<const Fruit*>& fruits() const;

  Eigen::VectorXd HomeJoints() const;
  // The optical frame of the wrist camera (z forward, x right, y down) at joints q.
  Pose CameraPose(const Eigen::VectorXd& q) const;
  Intrinsics CameraIntrinsics() const;
  // A fixed camera outside the scene looking at all plants (for overview pictures).
  Pose OverviewCameraPose() const;

  // The generated MuJoCo model text (MJCF), for inspection.
  const std::string& mjcf() const;
  // The MuJoCo model came from Create's store, not from compiling the MJCF.
  bool model_from_store() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit World(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Optical-frame pose looking from `eye_W` at `target_W` with image "up" as close to world +z as
// possible.
Pose LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W);

}  // namespace nbv::sim
