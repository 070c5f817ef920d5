#include "sim/world.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>

#include <Eigen/Eigenvalues>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/rng.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"

namespace nbv::sim {
namespace {

constexpr int kOverviewWidth = 1024;
constexpr int kOverviewHeight = 768;

// MuJoCo's default error handler calls exit(); a MuJoCo error at run time is a bug here, so it
// aborts with the message instead.
[[noreturn]] void MujocoError(const char* message) {
  std::fprintf(stderr, "MuJoCo error: %s\n", message);
  std::fflush(stderr);
  std::abort();
}
void MujocoWarning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

// MuJoCo's virtual file system (megabytes of name slots: on the heap), deleted with its files.
class VirtualFiles {
 public:
  VirtualFiles() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  ~VirtualFiles() { mj_deleteVFS(vfs_.get()); }
  VirtualFiles(const VirtualFiles&) = delete;
  VirtualFiles& operator=(const VirtualFiles&) = delete;
  // false when the file system is full.
  bool Add(const std::string& name, const char* bytes, size_t size) {
    if (mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(size)) != 0) return false;
    std::memcpy(vfs_->filedata[mj_findFileVFS(vfs_.get(), name.c_str())], bytes, size);
    return true;
  }
  const mjVFS* get() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

// A stored model: this header, the length of the MJB bytes and their hash, then the bytes.
constexpr char kStoredModelMagic[] = "nbvsc compiled model 1\n";
constexpr size_t kStoredModelHeader = sizeof(kStoredModelMagic) - 1 + 2 * sizeof(std::uint64_t);

std::string_view BytesOf(const std::uint64_t& word) {
  return {reinterpret_cast<const char*>(&word), sizeof(word)};
}

// What decides the compiled model: MuJoCo's version and each file's name and bytes, in order.
std::string CompiledModelKey(const std::vector<std::pair<std::string, std::vector<char>>>& files) {
  std::uint64_t h = StableHash(std::string("mujoco ") + mj_versionString());
  for (const auto& [name, bytes] : files) {
    const std::uint64_t name_size = name.size(), size = bytes.size();
    h = StableHashAppend(h, BytesOf(name_size));
    h = StableHashAppend(h, name);
    h = StableHashAppend(h, BytesOf(size));
    h = StableHashAppend(h, std::string_view(bytes.data(), bytes.size()));
  }
  return HashHex(h);
}

std::string StoredModel(const mjModel& model) {
  const std::uint64_t size = static_cast<std::uint64_t>(mj_sizeModel(&model));
  std::string mjb(size, '\0');
  mj_saveModel(&model, nullptr, mjb.data(), static_cast<int>(size));
  const std::uint64_t hash = StableHash(mjb);
  std::string stored(kStoredModelMagic, sizeof(kStoredModelMagic) - 1);
  stored.append(BytesOf(size));
  stored.append(BytesOf(hash));
  stored.append(mjb);
  return stored;
}

// The model of a StoredModel's bytes; nullptr when they are not one whole (MuJoCo's loader is
// only handed bytes that StoredModel wrote).
mjModel* LoadStoredModel(const std::string& stored) {
  const size_t magic = sizeof(kStoredModelMagic) - 1;
  if (stored.size() < kStoredModelHeader || stored.compare(0, magic, kStoredModelMagic) != 0) {
    return nullptr;
  }
  std::uint64_t size = 0, hash = 0;
  std::memcpy(&size, stored.data() + magic, sizeof(size));
  std::memcpy(&hash, stored.data() + magic + sizeof(size), sizeof(hash));
  const std::string_view mjb = std::string_view(stored).substr(kStoredModelHeader);
  if (mjb.size() != size || StableHash(mjb) != hash) return nullptr;
  VirtualFiles vfs;
  if (!vfs.Add("model.mjb", mjb.data(), mjb.size())) return nullptr;
  return mj_loadModel("model.mjb", vfs.get());
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << std::setprecision(9) << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream out;
  out << std::setprecision(12) << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  return out.str();
}

std::string Rgba(const Eigen::Vector4d& c) {
  std::ostringstream out;
  out << std::setprecision(4) << c[0] << " " << c[1] << " " << c[2] << " " << c[3];
  return out.str();
}

// MuJoCo's binary mesh format (.msh): counts, float vertices, int faces.
std::vector<char> EncodeMsh(const TriangleMesh& mesh) {
  const int header[4] = {static_cast<int>(mesh.vertices.size()), 0, 0,
                         static_cast<int>(mesh.faces.size())};
  std::vector<char> bytes(sizeof(header) + mesh.vertices.size() * 3 * sizeof(float) +
                          mesh.faces.size() * 3 * sizeof(int));
  char* out = bytes.data();
  std::memcpy(out, header, sizeof(header));
  out += sizeof(header);
  for (const auto& v : mesh.vertices) {
    const float xyz[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()),
                          static_cast<float>(v.z())};
    std::memcpy(out, xyz, sizeof(xyz));
    out += sizeof(xyz);
  }
  for (const auto& f : mesh.faces) {
    std::memcpy(out, f.data(), 3 * sizeof(int));
    out += 3 * sizeof(int);
  }
  return bytes;
}

TriangleMesh MergeMeshes(const std::vector<TriangleMesh>& meshes) {
  TriangleMesh merged;
  for (const auto& m : meshes) {
    const int offset = static_cast<int>(merged.vertices.size());
    merged.vertices.insert(merged.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& f : m.faces)
      merged.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  }
  return merged;
}

// Oriented bounding box of a thin leaf blade (principal axes of its vertices), used as its
// collision primitive.
void LeafBox(const TriangleMesh& leaf, Eigen::Vector3d* center, Eigen::Matrix3d* axes,
             Eigen::Vector3d* half_size) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : leaf.vertices) mean += v;
  mean /= static_cast<double>(leaf.vertices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& v : leaf.vertices) covariance += (v - mean) * (v - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Matrix3d R = eigen.eigenvectors();
  if (R.determinant() < 0) R.col(0) = -R.col(0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : leaf.vertices) {
    const Eigen::Vector3d local = R.transpose() * (v - mean);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  *axes = R;
  *center = mean + R * (0.5 * (lo + hi));
  *half_size = (0.5 * (hi - lo)).cwiseMax(Eigen::Vector3d::Constant(0.0005));
}

}  // namespace

struct World::Impl {
  Scenario scenario;
  motion::RobotModel robot;
  std::vector<Plant> plants;
  std::vector<const Fruit*> fruits;
  std::string mjcf;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::vector<int> geom_labels;
  int camera_link = -1;
  bool model_from_store = false;
};

namespace {

class MjcfBuilder {
 public:
  MjcfBuilder(const World::Impl& world) : w_(world) {}

  std::string Build(std::vector<std::pair<std::string, std::vector<char>>>* files,
                    std::vector<int>* labels_by_geom_order) {
    files_ = files;
    labels_ = labels_by_geom_order;
    const ScenarioConfig& c = w_.scenario.config;
    const int offwidth = std::max(c.camera.width, kOverviewWidth);
    const int offheight = std::max(c.camera.height, kOverviewHeight);
    out_ << std::setprecision(9);
    out_ << "<mujoco model=\"" << c.name << "\">\n"
         << "  <compiler angle=\"radian\" autolimits=\"true\" inertiafromgeom=\"true\" "
            "boundmass=\"0.001\" boundinertia=\"1e-6\"/>\n"
         << "  <option gravity=\"0 0 0\"/>\n"
         << "  <statistic extent=\"4\" center=\"0 0 1\"/>\n"
         << "  <visual>\n"
         << "    <global offwidth=\"" << offwidth << "\" offheight=\"" << offheight << "\"/>\n"
         << "    <quality shadowsize=\"0\" offsamples=\"0\" numslices=\""
         << c.render.primitive_slices << "\" numstacks=\"" << c.render.primitive_stacks
         << "\" numquads=\"1\"/>\n"
         << "    <headlight ambient=\"0.3 0.3 0.3\" diffuse=\"0.45 0.45 0.45\" "
            "specular=\"0.05 0.05 0.05\"/>\n"
         << "    <map znear=\"0.01\" zfar=\"20\"/>\n"
         << "  </visual>\n"
         << "  <asset>\n"
         << "    <material name=\"floor\" rgba=\"0.40 0.42 0.46 1\" specular=\"0\"/>\n"
         << "    <material name=\"wall\" rgba=\"0.62 0.64 0.68 1\" specular=\"0\"/>\n"
         << "    <material name=\"fruit_red\" rgba=\"0.80 0.16 0.035 1\" specular=\"0.25\" "
            "shininess=\"0.4\"/>\n"
         << "    <material name=\"leaf_green\" rgba=\"0.235 0.325 0.086 1\" specular=\"0.05\"/>\n"
         << "    <material name=\"stem_green\" rgba=\"0.396 0.463 0.157 1\" specular=\"0.05\"/>\n";
    BodyMeshes();
    out_ << "  </asset>\n  <worldbody>\n"
         << "    <light directional=\"true\" castshadow=\"false\" pos=\"0 0 6\" "
            "dir=\"0.3 0.2 -1\" diffuse=\"0.55 0.55 0.55\" specular=\"0.1 0.1 0.1\"/>\n";
    Geom("    ",
         "type=\"plane\" size=\"6 6 0.1\" material=\"floor\" contype=\"0\" conaffinity=\"0\"",
         labels::kRoom);
    if (c.room.walls) Walls();
    RobotBodies();
    PlantBodies();
    out_ << "  </worldbody>\n</mujoco>\n";
    return out_.str();
  }

 private:
  void Geom(const std::string& indent, const std::string& attributes, int label) {
    out_ << indent << "<geom " << attributes << "/>\n";
    labels_->push_back(label);
  }

  void AddMesh(const std::string& name, const TriangleMesh& mesh) {
    files_->emplace_back(name + ".msh", EncodeMsh(mesh));
    out_ << "    <mesh name=\"" << name << "\" file=\"" << name << ".msh\"/>\n";
  }

  void BodyMeshes() {
    for (size_t p = 0; p < w_.plants.size(); ++p) {
      const Plant& plant = w_.plants[p];
      if (!plant.leaves.empty()) AddMesh("leaves_" + std::to_string(p), MergeMeshes(plant.leaves));
      for (const Fruit& fruit : plant.fruits)
        AddMesh("fruit_" + std::to_string(fruit.id), fruit.mesh_W);
    }
  }

  void Walls() {
    const RoomConfig& room = w_.scenario.config.room;
    const double d = room.wall_distance_m, h = room.wall_height_m;
    for (int i = 0; i < 4; ++i) {
      const bool along_x = i < 2;
      const double s = (i % 2 == 0) ? 1.0 : -1.0;
      const Eigen::Vector3d pos =
          along_x ? Eigen::Vector3d(s * d, 0, h / 2) : Eigen::Vector3d(0, s * d, h / 2);
      const Eigen::Vector3d size =
          along_x ? Eigen::Vector3d(0.1, d, h / 2) : Eigen::Vector3d(d, 0.1, h / 2);
      Geom("    ",
           "type=\"box\" pos=\"" + Vec(pos) + "\" size=\"" + Vec(size) +
               "\" material=\"wall\" contype=\"0\" conaffinity=\"0\"",
           labels::kRoom);
    }
  }

  std::string ShapeAttributes(const motion::RobotShape& s) {
    std::ostringstream a;
    a << std::setprecision(9);
    switch (s.type) {
      case motion::RobotShape::Type::kBox:
        a << "type=\"box\" size=\"" << Vec(0.5 * s.size) << "\"";
        break;
      case motion::RobotShape::Type::kCylinder:
        a << "type=\"cylinder\" size=\"" << s.size.x() << " " << 0.5 * s.size.y() << "\"";
        break;
      case motion::RobotShape::Type::kSphere:
        a << "type=\"sphere\" size=\"" << s.size.x() << "\"";
        break;
    }
    a << " pos=\"" << Vec(s.T_L_S.translation()) << "\" quat=\"" << Quat(s.T_L_S.linear()) << "\"";
    return a.str();
  }

  void RobotBodies() {
    const auto& links = w_.robot.links();
    // The arm's links come after arm_mount in depth-first order; the mount's before.
    const int mount = w_.robot.LinkIndex("arm_mount");
    std::vector<int> depth(links.size(), 0);
    std::vector<int> open;  // stack of open body indices
    auto indent = [&](size_t n) { return std::string(4 + 2 * n, ' '); };
    for (size_t i = 0; i < links.size(); ++i) {
      const motion::RobotLink& link = links[i];
      while (!open.empty() && open.back() != link.parent) {
        open.pop_back();
        out_ << indent(open.size()) << "</body>\n";
      }
      if (link.parent < 0) {
        // The root ("world") is MuJoCo's worldbody; its shapes are static.
        EmitShapes(link, indent(0), static_cast<int>(i) > mount ? labels::kRobot : labels::kMount);
        open.push_back(static_cast<int>(i));
        continue;
      }
      const std::string in = indent(open.size() - 1);
      out_ << in << "<body name=\"" << link.name << "\" pos=\"" << Vec(link.T_P_J.translation())
           << "\" quat=\"" << Quat(link.T_P_J.linear()) << "\">\n";
      if (link.joint_type != motion::JointType::kFixed) {
        const int dof = link.dof;
        out_ << in << "  <joint name=\"" << link.joint_name << "\" type=\""
             << (link.joint_type == motion::JointType::kRevolute ? "hinge" : "slide")
             << "\" axis=\"" << Vec(link.axis) << "\" range=\"" << w_.robot.lower_limit(dof) << " "
             << w_.robot.upper_limit(dof) << "\"/>\n";
      }
      EmitShapes(link, in + "  ", static_cast<int>(i) > mount ? labels::kRobot : labels::kMount);
      open.push_back(static_cast<int>(i));
    }
    while (open.size() > 1) {
      open.pop_back();
      out_ << indent(open.size()) << "</body>\n";
    }
  }

  void EmitShapes(const motion::RobotLink& link, const std::string& in, int label) {
    for (const auto& s : link.visuals) {
      Geom(in,
           ShapeAttributes(s) + " rgba=\"" + Rgba(s.rgba) +
               "\" contype=\"0\" conaffinity=\"0\" group=\"0\"",
           label);
    }
    for (const auto& s : link.collisions) {
      Geom(in, ShapeAttributes(s) + " contype=\"1\" conaffinity=\"2\" group=\"3\"", label);
    }
  }

  void PlantBodies() {
    for (size_t p = 0; p < w_.plants.size(); ++p) {
      const Plant& plant = w_.plants[p];
      out_ << "    <body name=\"plant_" << plant.name << "\">\n";
      for (const Capsule& c : plant.stems) {
        if ((c.to_W - c.from_W).norm() < 1e-6) continue;
        Geom("      ",
             "type=\"capsule\" fromto=\"" + Vec(c.from_W) + " " + Vec(c.to_W) + "\" size=\"" +
                 std::to_string(c.radius_m) +
                 "\" material=\"stem_green\" contype=\"2\" conaffinity=\"1\" group=\"1\"",
             labels::kStem);
      }
      if (!plant.leaves.empty()) {
        Geom("      ",
             "type=\"mesh\" mesh=\"leaves_" + std::to_string(p) +
                 "\" material=\"leaf_green\" contype=\"0\" conaffinity=\"0\" group=\"0\"",
             labels::kLeaf);
      }
      for (const TriangleMesh& leaf : plant.leaves) {
        Eigen::Vector3d center, half;
        Eigen::Matrix3d axes;
        LeafBox(leaf, &center, &axes, &half);
        Geom("      ",
             "type=\"box\" pos=\"" + Vec(center) + "\" quat=\"" + Quat(axes) + "\" size=\"" +
                 Vec(half) + "\" contype=\"2\" conaffinity=\"1\" group=\"3\"",
             labels::kLeaf);
      }
      for (const Fruit& fruit : plant.fruits) {
        Geom("      ",
             "type=\"mesh\" mesh=\"fruit_" + std::to_string(fruit.id) +
                 "\" material=\"fruit_red\" contype=\"2\" conaffinity=\"1\" group=\"0\"",
             labels::kFruitBase + fruit.id);
      }
      out_ << "    </body>\n";
    }
  }

  const World::Impl& w_;
  std::ostringstream out_;
  std::vector<std::pair<std::string, std::vector<char>>>* files_ = nullptr;
  std::vector<int>* labels_ = nullptr;
};

}  // namespace

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::~World() = default;

std::unique_ptr<World> World::Create(const Scenario& scenario, CompiledModelStore* store) {
  mju_user_error = MujocoError;
  mju_user_warning = MujocoWarning;

  auto impl = std::make_unique<Impl>();
  impl->scenario = scenario;
  impl->robot = motion::RobotModel::Load(scenario.mount_urdf_path, scenario.arm_urdf_path);
  impl->camera_link = impl->robot.LinkIndex("camera_optical");
  if (impl->camera_link < 0) {
    throw InputError(Where(scenario.arm_urdf_path) + "the arm has no link named 'camera_optical'");
  }
  const auto& home = scenario.config.arm.home_joints;
  if (!home.empty() && static_cast<int>(home.size()) != impl->robot.num_dofs()) {
    throw InputError(Where(scenario.path) + "arm.home_joints has " + std::to_string(home.size()) +
                     " values; the robot has " + std::to_string(impl->robot.num_dofs()) +
                     " joints");
  }

  const ScenarioConfig& c = scenario.config;
  int next_fruit = 0;
  for (size_t i = 0; i < c.plants.size(); ++i) {
    const PlantPlacement& place = c.plants[i];
    impl->plants.push_back(GeneratePlant(
        scenario.plant_templates[i], place.name, place.position_m, place.yaw_rad,
        DeriveSeed(c.plant_seed, "plant/" + place.name), next_fruit, c.fruit_surface_samples));
    next_fruit += static_cast<int>(impl->plants.back().fruits.size());
  }
  for (const Plant& plant : impl->plants) {
    for (const Fruit& fruit : plant.fruits) impl->fruits.push_back(&fruit);
  }

  std::vector<std::pair<std::string, std::vector<char>>> files;
  std::vector<int> labels_in_order;
  impl->mjcf = MjcfBuilder(*impl).Build(&files, &labels_in_order);

  files.emplace_back("scenario.xml", std::vector<char>(impl->mjcf.begin(), impl->mjcf.end()));
  const std::string key = store != nullptr ? CompiledModelKey(files) : std::string();
  if (store != nullptr) {
    if (const std::optional<std::string> stored = store->Load(key)) {
      impl->model.reset(LoadStoredModel(*stored));
      impl->model_from_store = impl->model != nullptr;
    }
  }
  if (!impl->model) {
    VirtualFiles vfs;
    for (const auto& [name, bytes] : files) {
      if (!vfs.Add(name, bytes.data(), bytes.size())) {
        throw InputError(Where(scenario.path) + "too many meshes for MuJoCo's file system");
      }
    }
    char error[1024] = "";
    mjModel* model = mj_loadXML("scenario.xml", vfs.get(), error, sizeof(error));
    if (!model) {
      throw InputError(Where(scenario.path) + "MuJoCo rejected the world model: " + error);
    }
    impl->model.reset(model);
    if (store != nullptr) store->Save(key, StoredModel(*model));
  }
  const mjModel* model = impl->model.get();
  if (static_cast<int>(labels_in_order.size()) != model->ngeom) {
    throw InputError(Where(scenario.path) + "internal: geom count mismatch in the MuJoCo model");
  }
  impl->geom_labels = labels_in_order;
  if (model->nq != impl->robot.num_dofs()) {
    throw InputError(Where(scenario.path) + "internal: MuJoCo has " + std::to_string(model->nq) +
                     " joints, the robot " + std::to_string(impl->robot.num_dofs()));
  }
  return std::unique_ptr<World>(new World(std::move(impl)));
}

const Scenario& World::scenario() const { return impl_->scenario; }
const motion::RobotModel& World::robot() const { return impl_->robot; }
const std::vector<Plant>& World::plants() const { return impl_->plants; }
const std::vector<const Fruit*>& World::fruits() const { return impl_->fruits; }
const std::string& World::mjcf() const { return impl_->mjcf; }
bool World::model_from_store() const { return impl_->model_from_store; }

Eigen::VectorXd World::HomeJoints() const {
  const auto& home = impl_->scenario.config.arm.home_joints;
  if (home.empty()) return Eigen::VectorXd::Zero(impl_->robot.num_dofs());
  return Eigen::Map<const Eigen::VectorXd>(home.data(), static_cast<Eigen::Index>(home.size()));
}

Pose World::CameraPose(const Eigen::VectorXd& q) const {
  return impl_->robot.LinkPose(q, impl_->camera_link);
}

Intrinsics World::CameraIntrinsics() const {
  const CameraConfig& c = impl_->scenario.config.camera;
  return Intrinsics::FromHorizontalFov(c.width, c.height, c.hfov_deg * M_PI / 180.0);
}

Pose World::OverviewCameraPose() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(-0.5), hi = Eigen::Vector3d::Constant(0.5);
  lo.z() = 0.0;
  hi.z() = 1.0;
  for (const auto& p : impl_->scenario.config.plants) {
    lo = lo.cwiseMin(p.position_m);
    hi = hi.cwiseMax(p.position_m + Eigen::Vector3d(0, 0, 1.0));
  }
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm();
  const Eigen::Vector3d direction = Eigen::Vector3d(-0.55, -0.75, 0.6).normalized();
  return LookAt(center + direction * (radius * 1.9 + 0.8), center);
}

Pose LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W) {
  const Eigen::Vector3d z = (target_W - eye_W).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye_W;
  return T;
}

namespace internal {
const mjModel_* Model(const World& world) { return world.impl().model.get(); }
const std::vector<int>& GeomLabels(const World& world) { return world.impl().geom_labels; }
}  // namespace internal

}  // namespace nbv::sim
