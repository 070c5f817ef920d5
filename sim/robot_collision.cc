#include "sim/robot_collision.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

#include "core/common/check.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"

namespace nbv::sim {

namespace internal {

namespace {

// The rigid body a link belongs to: the nearest link at or above it with a moving joint, or the
// root (the world and everything fixed to it).
std::vector<int> RigidBodies(const motion::RobotModel& robot) {
  const auto& links = robot.links();
  std::vector<int> body(links.size());
  for (size_t i = 0; i < links.size(); ++i) {
    const auto& link = links[i];
    const bool own = link.parent < 0 || link.joint_type != motion::JointType::kFixed;
    body[i] = own ? static_cast<int>(i) : body[link.parent];
  }
  return body;
}

}  // namespace

CollisionScene::CollisionScene(const World& world)
    : world_(&world), model_(Model(world)), data_(mj_makeData(Model(world))) {
  NBV_CHECK(data_ != nullptr);
  // Static geoms (room, fixed mount, plants) are posed here once; qpos is irrelevant to them.
  mj_kinematics(model_, data_);

  const motion::RobotModel& robot = world.robot();
  const std::vector<int> rigid = RigidBodies(robot);
  const int arm_mount = robot.LinkIndex("arm_mount");
  NBV_CHECK(arm_mount >= 0);
  const auto& labels = GeomLabels(world);
  for (int g = 0; g < model_->ngeom; ++g) {
    const bool robot_label = labels[g] == labels::kRobot || labels[g] == labels::kMount;
    if (!robot_label || model_->geom_contype[g] == 0) continue;  // visual only
    RobotGeom rg;
    rg.geom = g;
    const int body = model_->geom_bodyid[g];
    rg.link = body == 0 ? 0 : robot.LinkIndex(mj_id2name(model_, mjOBJ_BODY, body));
    NBV_CHECK_MSG(rg.link >= 0, "a robot geom on a body that is not a robot link");
    rg.moving = rigid[rg.link] != rigid[0];
    rg.arm = rg.link > arm_mount;
    const mjtNum* p = model_->geom_pos + 3 * g;
    const mjtNum* w = model_->geom_quat + 4 * g;
    rg.T_L_G =
        MakePose(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Quaterniond(w[0], w[1], w[2], w[3]));
    robot_geoms_.push_back(rg);
  }
  moving_index_.assign(static_cast<size_t>(model_->ngeom), -1);
  std::vector<bool> posed(robot.links().size(), false);
  for (const RobotGeom& rg : robot_geoms_) {
    if (!rg.moving) continue;
    moving_index_[static_cast<size_t>(rg.geom)] = static_cast<int>(moving_.size());
    moving_.push_back(&rg);
    posed[static_cast<size_t>(rg.link)] = true;
  }
  for (size_t link = 0; link < posed.size(); ++link) {
    if (posed[link]) posed_links_.push_back(static_cast<int>(link));
  }
  link_poses_.assign(robot.links().size(), Pose::Identity());
  // Until the first SetLinkPoses, every geom is where mj_kinematics put it, rotation included.
  rotation_posed_.assign(moving_.size(), pose_count_);
}

CollisionScene::~CollisionScene() { mj_deleteData(data_); }

void CollisionScene::SetJoints(const Eigen::VectorXd& q) {
  world_->robot().LinkPoses(q, &link_poses_);
  SetLinkPoses(q, link_poses_);
}

void CollisionScene::SetLinkPoses(const Eigen::VectorXd& q, const std::vector<Pose>& T_W_L) {
  const motion::RobotModel& robot = world_->robot();
  NBV_CHECK(q.size() == robot.num_dofs());
  NBV_CHECK(T_W_L.size() == robot.links().size());
  if (&T_W_L != &link_poses_) {
    for (int link : posed_links_) link_poses_[link] = T_W_L[link];
  }
  // The translation of T_W_L[link] * T_L_G as Eigen's product of two isometries computes it;
  // the rotation, its linear part, waits for PoseRotation.
  for (const RobotGeom* rg : moving_) {
    const Pose& T_W_Lk = link_poses_[rg->link];
    const Eigen::Vector3d p = T_W_Lk.linear() * rg->T_L_G.translation() + T_W_Lk.translation();
    mjtNum* xpos = data_->geom_xpos + 3 * rg->geom;
    for (int r = 0; r < 3; ++r) xpos[r] = p[r];
  }
  ++pose_count_;
}

void CollisionScene::PoseRotation(int geom) const {
  const int index = moving_index_[static_cast<size_t>(geom)];
  if (index < 0 || rotation_posed_[index] == pose_count_) return;
  const RobotGeom& rg = *moving_[index];
  const Eigen::Matrix3d R = link_poses_[rg.link].linear() * rg.T_L_G.linear();
  mjtNum* xmat = data_->geom_xmat + 9 * geom;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) xmat[3 * r + c] = R(r, c);  // row-major
  }
  rotation_posed_[index] = pose_count_;
}

Eigen::Matrix3d CollisionScene::GeomRotation(int geom) const {
  PoseRotation(geom);
  const mjtNum* m = data_->geom_xmat + 9 * geom;
  Eigen::Matrix3d R;
  R << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return R;
}

Eigen::Vector3d CollisionScene::GeomCenter(int geom) const {
  const mjtNum* p = data_->geom_xpos + 3 * geom;
  return {p[0], p[1], p[2]};
}

double CollisionScene::GeomRadius(int geom) const { return model_->geom_rbound[geom]; }

namespace {

// Half extents of the box around a primitive geom, in the geom's frame; false for geoms without
// one here (planes, height fields, meshes).
bool BoxHalfExtents(const mjModel* m, int g, Eigen::Vector3d* h) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      *h = Eigen::Vector3d(s[0], s[0], s[0]);
      return true;
    case mjGEOM_CAPSULE:  // radius, half length of the axis (z) without the caps
      *h = Eigen::Vector3d(s[0], s[0], s[1] + s[0]);
      return true;
    case mjGEOM_CYLINDER:  // radius, half height
      *h = Eigen::Vector3d(s[0], s[0], s[1]);
      return true;
    case mjGEOM_ELLIPSOID:
    case mjGEOM_BOX:
      *h = Eigen::Vector3d(s[0], s[1], s[2]);
      return true;
    default:
      return false;
  }
}

using XmatRotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

}  // namespace

// The boxes of the two geoms projected onto each of their six face axes: when they lie more than
// `gap` apart along one, so do the geoms (the distance between two convex sets is at least their
// separation along any unit axis). Only face axes: a separation along an edge-edge axis is
// left to the narrowphase.
bool CollisionScene::BoxesApartBy(int g1, int g2, double gap) const {
  Eigen::Vector3d h1, h2;
  if (!BoxHalfExtents(model_, g1, &h1) || !BoxHalfExtents(model_, g2, &h2)) return false;
  PoseRotation(g1);
  PoseRotation(g2);
  const XmatRotation R1(data_->geom_xmat + 9 * g1);  // columns: the geom's axes in the world
  const XmatRotation R2(data_->geom_xmat + 9 * g2);
  const Eigen::Vector3d t = GeomCenter(g2) - GeomCenter(g1);
  const Eigen::Matrix3d abs_R = (R1.transpose() * R2).cwiseAbs();  // |axis i of 1 . axis j of 2|
  const Eigen::Vector3d t1 = R1.transpose() * t;
  const Eigen::Vector3d t2 = R2.transpose() * t;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t1[i]) - h1[i] - abs_R.row(i).dot(h2) > gap) return true;
    if (std::abs(t2[i]) - h2[i] - abs_R.col(i).dot(h1) > gap) return true;
  }
  return false;
}

bool CollisionScene::Touching(int geom_a, int geom_b, double margin_m) const {
  int g1 = geom_a, g2 = geom_b;
  if (model_->geom_type[g1] > model_->geom_type[g2]) std::swap(g1, g2);
  const int t1 = model_->geom_type[g1];
  const Eigen::Vector3d c2 = GeomCenter(g2);
  const double r2 = model_->geom_rbound[g2];
  if (t1 == mjGEOM_PLANE) {
    // Planes collide as infinite half-spaces; the normal is the plane's local z.
    PoseRotation(g1);
    const mjtNum* R = data_->geom_xmat + 9 * g1;
    const Eigen::Vector3d normal(R[2], R[5], R[8]);
    if (normal.dot(c2 - GeomCenter(g1)) > r2 + margin_m) return false;
  } else if ((GeomCenter(g1) - c2).norm() > model_->geom_rbound[g1] + r2 + margin_m) {
    return false;
  }
  // Elongated geoms (the arm's cylinders, the walls) pass the sphere test at most poses; their
  // boxes rule most such pairs out before the narrowphase (libccd for cylinders and boxes). The
  // extra millimetre keeps every pair the narrowphase could call touching.
  if (BoxesApartBy(g1, g2, margin_m + kBoxTestSlackM)) return false;
  return NarrowphaseTouching(g1, g2, margin_m);
}

bool CollisionScene::NarrowphaseTouching(int geom_a, int geom_b, double margin_m) const {
  int g1 = geom_a, g2 = geom_b;
  if (model_->geom_type[g1] > model_->geom_type[g2]) std::swap(g1, g2);
  const int t1 = model_->geom_type[g1], t2 = model_->geom_type[g2];
  mjfCollision collide = mjCOLLISIONFUNC[t1][t2];
  NBV_CHECK_MSG(collide != nullptr, "MuJoCo has no collision function for this geom pair");
  PoseRotation(g1);
  PoseRotation(g2);
  mjContact contacts[mjMAXCONPAIR];
  const int n = collide(model_, data_, contacts, g1, g2, margin_m);
  for (int i = 0; i < n; ++i) {
    if (contacts[i].dist < margin_m) return true;
  }
  return false;
}

}  // namespace internal

struct RobotCollisionChecker::Impl {
  mutable internal::CollisionScene scene;
  struct Pair {
    int a, b;  // geom ids
    double margin_m;
    // Beyond this squared distance of their centres, Touching's bounding-sphere test rejects the
    // pair: (both radii + margin + CollisionScene::kSphereTestSlackM)^2. Infinite for pairs with
    // a plane, which Touching tests otherwise.
    double reach_squared;
  };
  std::vector<Pair> pairs;
  std::vector<std::string> geom_names;  // by geom id, for diagnostics

  explicit Impl(const World& world) : scene(world) {}

  // Whether some checked pair touches at the scene's current poses (the first one ends it).
  bool AnyPairTouching() const {
    for (const Pair& pair : pairs) {
      if ((scene.GeomCenter(pair.a) - scene.GeomCenter(pair.b)).squaredNorm() >
          pair.reach_squared) {
        continue;
      }
      if (scene.Touching(pair.a, pair.b, pair.margin_m)) return true;
    }
    return false;
  }

  void AddPair(int a, int b, double margin_m) {
    const mjModel* m = scene.model();
    const bool plane = m->geom_type[a] == mjGEOM_PLANE || m->geom_type[b] == mjGEOM_PLANE;
    const double reach = m->geom_rbound[a] + m->geom_rbound[b] + margin_m +
                         internal::CollisionScene::kSphereTestSlackM;
    pairs.push_back(
        {a, b, margin_m, plane ? std::numeric_limits<double>::infinity() : reach * reach});
  }
};

RobotCollisionChecker::RobotCollisionChecker(const World& world, const RobotCollisionConfig& config)
    : impl_(std::make_unique<Impl>(world)) {
  NBV_CHECK(config.margin_m >= 0.0);
  const mjModel* m = impl_->scene.model();
  const auto& labels = internal::GeomLabels(world);
  const motion::RobotModel& robot = world.robot();
  const std::vector<int> rigid = internal::RigidBodies(robot);
  auto rigid_parent = [&](int body) {
    const int parent = robot.links()[body].parent;
    return parent < 0 ? -1 : rigid[parent];
  };

  impl_->geom_names.assign(m->ngeom, "");
  std::vector<int> room;
  for (int g = 0; g < m->ngeom; ++g) {
    if (labels[g] != labels::kRoom) continue;
    room.push_back(g);
    impl_->geom_names[g] = m->geom_type[g] == mjGEOM_PLANE ? "floor" : "wall";
  }
  const auto& geoms = impl_->scene.robot_geoms();
  for (const auto& rg : geoms) impl_->geom_names[rg.geom] = robot.links()[rg.link].name;

  for (size_t i = 0; i < geoms.size(); ++i) {
    const internal::RobotGeom& a = geoms[i];
    const bool a_active = a.arm && a.moving;
    if (a_active) {
      for (int g : room) impl_->AddPair(a.geom, g, config.margin_m);
    }
    for (size_t j = i + 1; j < geoms.size(); ++j) {
      const internal::RobotGeom& b = geoms[j];
      if (!a_active && !(b.arm && b.moving)) continue;
      const int body_a = rigid[a.link], body_b = rigid[b.link];
      if (body_a == body_b) continue;
      if (rigid_parent(body_a) == body_b || rigid_parent(body_b) == body_a) continue;
      // The arm's own links sit closer than any useful margin by design (the wrist housings).
      const bool self = a.arm && b.arm;
      impl_->AddPair(a.geom, b.geom, self ? 0.0 : config.margin_m);
    }
  }
}

RobotCollisionChecker::~RobotCollisionChecker() = default;

bool RobotCollisionChecker::InCollision(const Eigen::VectorXd& q) const {
  impl_->scene.SetJoints(q);
  return impl_->AnyPairTouching();
}

bool RobotCollisionChecker::InCollisionAt(const Eigen::VectorXd& q,
                                          const std::vector<Pose>& link_poses) const {
  impl_->scene.SetLinkPoses(q, link_poses);
  return impl_->AnyPairTouching();
}

std::vector<std::string> RobotCollisionChecker::CollidingPairs(const Eigen::VectorXd& q) const {
  impl_->scene.SetJoints(q);
  std::vector<std::string> out;
  for (const auto& pair : impl_->pairs) {
    if (impl_->scene.Touching(pair.a, pair.b, pair.margin_m)) {
      out.push_back(impl_->geom_names[pair.a] + " / " + impl_->geom_names[pair.b]);
    }
  }
  return out;
}

int RobotCollisionChecker::num_pairs() const { return static_cast<int>(impl_->pairs.size()); }

}  // namespace nbv::sim
