#pragma once

// Access to the MuJoCo side of a World, for the sim/ .cc files only. MuJoCo's own headers stay in
// the .cc files; its types are only named here.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "sim/world.h"

struct mjModel_;
struct mjData_;

namespace nbv::sim::internal {

const mjModel_* Model(const World& world);
// Ground-truth label (sim/labels.h) of every MuJoCo geom, indexed by geom id.
const std::vector<int>& GeomLabels(const World& world);

// A collision geom of the robot (arm or mount) in the World's model.
struct RobotGeom {
  int geom = -1;        // MuJoCo geom id
  int link = -1;        // index into RobotModel::links()
  bool moving = false;  // false when welded to the world (pole, gantry frame, a pole-mounted base)
  bool arm = false;     // on an arm link (below arm_mount) rather than the mount
  Pose T_L_G = Pose::Identity();  // geom frame in the link frame
};

// A private MuJoCo state (mjData) on the World's own model for collision queries, implemented in
// robot_collision.cc. The static geoms (room, fixed mount parts, plants) are posed once by
// mj_kinematics; SetJoints poses the robot's moving collision geoms at q from the robot model's
// kinematics (the same bodies the MJCF was generated from), so a query costs the robot's forward
// kinematics, not a pass over every plant geom. A moving geom's centre is posed at once, its
// rotation only when a test first needs it (most pairs end at the bounding-sphere test, which
// needs the centres alone); both are the link pose times the geom's pose in the link, bit for
// bit. Not thread-safe.
class CollisionScene {
 public:
  explicit CollisionScene(const World& world);
  ~CollisionScene();
  CollisionScene(const CollisionScene&) = delete;
  CollisionScene& operator=(const CollisionScene&) = delete;

  const World& world() const { return *world_; }
  const mjModel_* model() const { return model_; }
  // Every collision geom of the robot, in geom id order.
  const std::vector<RobotGeom>& robot_geoms() const { return robot_geoms_; }

  void SetJoints(const Eigen::VectorXd& q);
  // The same with the link poses given (robot.LinkPoses(q), computed once by the caller).
  void SetLinkPoses(const Eigen::VectorXd& q, const std::vector<Pose>& T_W_L);
  // MuJoCo's narrowphase for one geom pair at the current poses, after a bounding-sphere test and
  // a test of their boxes (BoxesApartBy): true when their distance is below margin_m
  // (penetration when margin_m = 0).
  bool Touching(int geom_a, int geom_b, double margin_m) const;
  // The narrowphase alone: the same answer as Touching, without the tests before it.
  bool NarrowphaseTouching(int geom_a, int geom_b, double margin_m) const;
  // Whether the boxes around two primitive geoms (spheres, capsules, cylinders, ellipsoids,
  // boxes) lie more than gap apart along one of their six face axes; false for other geoms.
  bool BoxesApartBy(int geom_a, int geom_b, double gap) const;
  // The box test's margin beyond the pair's own: far above the narrowphase's tolerance, so that
  // the test never rules out a pair the narrowphase would call touching.
  static constexpr double kBoxTestSlackM = 1e-3;
  // Callers that skip a pair before Touching when their bounding spheres (grown by the margin)
  // lie apart compare squared centre distances with (radii + margin + this)^2: far above the
  // rounding of either form, so a skipped pair is one Touching's own sphere test rejects.
  static constexpr double kSphereTestSlackM = 1e-6;
  // Bounding-sphere centre of a geom at the current poses.
  Eigen::Vector3d GeomCenter(int geom) const;
  double GeomRadius(int geom) const;
  // A geom's rotation (its axes as columns, in the world) at the current poses.
  Eigen::Matrix3d GeomRotation(int geom) const;

 private:
  // Writes the rotation of geom into MuJoCo's geom_xmat if it is a moving robot geom whose
  // rotation at the current poses is not there yet.
  void PoseRotation(int geom) const;

  const World* world_;
  const mjModel_* model_;
  mjData_* data_ = nullptr;
  std::vector<RobotGeom> robot_geoms_;
  std::vector<const RobotGeom*> moving_;
  std::vector<int> moving_index_;  // by geom id: the index into moving_, -1 for other geoms
  std::vector<int> posed_links_;   // the links that carry a moving geom
  // The latest link poses (SetJoints computes them here; SetLinkPoses copies posed_links_).
  std::vector<Pose> link_poses_;
  // SetLinkPoses counts up; a moving geom's rotation in geom_xmat is current when its entry of
  // rotation_posed_ equals it.
  uint64_t pose_count_ = 0;
  mutable std::vector<uint64_t> rotation_posed_;
};

}  // namespace nbv::sim::internal
