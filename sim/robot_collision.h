#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/motion/validity.h"
#include "sim/world.h"

namespace nbv::sim {

struct RobotCollisionConfig {
  // Configurations whose arm comes closer than this to the room or the mount count as colliding;
  // 0 = only penetration counts. The arm's links among themselves collide only on penetration:
  // they sit closer than any useful margin by design (the wrist housings, the base and the upper
  // arm are a few cm apart).
  double margin_m = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("margin_m", &margin_m, config::Range::Closed(0.0, 0.1));
  }
};

// The "static world" checker (core/motion/validity.h): true when the robot's collision geometry at
// q touches the floor, the walls, the fixed or mechanically guided parts of the mount (pole, gantry
// frame, carriage, trolley, extension), or itself. Plants are never considered: the robot does not
// know them.
//
// Pairs checked (fixed at construction), each with at least one geom on a moving arm link:
//  - moving arm geoms x room geoms (floor, walls);
//  - moving arm geoms x every other robot geom (arm or mount) on another rigid body that is not
//    its kinematic parent or child. A rigid body is a link with a moving joint together with the
//    links fixed to it (the world, pole and a pole-mounted arm base form one). Parent and child
//    touch at their joint by construction (coaxial joint housings), so they are excluded.
// The mount's own parts are not checked against each other or the room: the gantry's carriage,
// trolley and extension slide on guides by design (the extension passes through the carriage and
// the trolley), and the mount cannot reach the room.
//
// Uses MuJoCo's narrowphase on the World's own model (the same geometry the renderer and the
// execution see), with robot geom poses from the robot model's kinematics; see CollisionScene in
// sim/mujoco_internal.h. Owns one MuJoCo state: not thread-safe, use one checker per thread. The
// world must outlive it.
class RobotCollisionChecker final : public motion::CollisionChecker {
 public:
  explicit RobotCollisionChecker(const World& world, const RobotCollisionConfig& config = {});
  ~RobotCollisionChecker() override;
  RobotCollisionChecker(const RobotCollisionChecker&) = delete;
  RobotCollisionChecker& operator=(const RobotCollisionChecker&) = delete;

  // q in RobotModel dof order. Stops at the first colliding pair.
  bool InCollision(const Eigen::VectorXd& q) const override;
  bool InCollisionAt(const Eigen::VectorXd& q, const std::vector<Pose>& link_poses) const override;
  bool UsesLinkPoses() const override { return true; }
  std::string name() const override { return "static world"; }

  // Every checked pair in collision at q, as "upper_arm_link / pole" (link names; "floor" and
  // "wall" for the room), for diagnostics.
  std::vector<std::string> CollidingPairs(const Eigen::VectorXd& q) const;
  // Number of geom pairs checked per query.
  int num_pairs() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::sim
