#include "sim/execution.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <Eigen/Geometry>

#include "core/common/check.h"
#include "core/geometry/box_set.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"

namespace nbv::sim {
namespace {

bool IsPlantLabel(int label) {
  return label == labels::kStem || label == labels::kLeaf || labels::IsFruit(label);
}

}  // namespace

struct TrajectoryExecutor::Impl {
  // A few plant geoms near each other, and a box around their bounding spheres.
  struct Chunk {
    Eigen::AlignedBox3d box;
    std::vector<int> geoms;
    // Bounding sphere of each geom (centre, radius): plants do not move.
    std::vector<Eigen::Vector4d> spheres;
  };
  struct PlantGroup {
    // The geoms in runs of kChunkSize along the longest axis of the box around their spheres
    // (that box is plant_boxes' entry for the plant).
    std::vector<Chunk> chunks;
  };
  static constexpr size_t kChunkSize = 8;

  mutable internal::CollisionScene scene;
  ExecutionConfig config;
  // Moving robot collision geoms, those of distal links first (they come nearest the plants).
  std::vector<int> robot_geoms;
  Eigen::AlignedBox3d all_plants;  // around every plant's box
  std::vector<PlantGroup> plants;
  BoxSet plant_boxes;  // around each plant's collision geoms' spheres, in plants' order
  mutable Eigen::ArrayXd plant_squared;  // squared distances to them, one per plant
  Eigen::VectorXd lever_arms;
  double max_speed_mps = 0.0;

  Impl(const World& world, const ExecutionConfig& c) : scene(world), config(c) {}

  bool Collidable(int a, int b) const {
    const mjModel* m = scene.model();
    return (m->geom_contype[a] & m->geom_conaffinity[b]) ||
           (m->geom_contype[b] & m->geom_conaffinity[a]);
  }

  // At the current poses: a lower bound on the distance from the robot's geometry to every plant
  // (<= 0 when some bounding sphere reaches into a plant's box), and the touched plant geoms.
  double Evaluate(std::vector<int>* touched) const {
    touched->clear();
    double gap = std::numeric_limits<double>::infinity();
    for (int r : robot_geoms) {
      const Eigen::Vector3d center = scene.GeomCenter(r);
      const double radius = scene.GeomRadius(r);
      // Every sphere of a plant or chunk lies in its box, so one the robot geom's sphere does not
      // reach fails Touching's own bounding-sphere test: skipping it changes nothing. The test is
      // on squared distances with the scene's sphere-test slack.
      constexpr double kSlack = internal::CollisionScene::kSphereTestSlackM;
      const double reach_squared = (radius + kSlack) * (radius + kSlack);
      // The box around all plants is no farther than any plant's box (per axis, lo - x and
      // x - hi only grow from it to a plant's box, in floating point as well): a geom whose
      // distance to it is out of reach and no less than the gap so far touches nothing and
      // leaves the gap as it is.
      const double all_squared = all_plants.squaredExteriorDistance(center);
      if (all_squared > reach_squared && std::sqrt(all_squared) - radius >= gap) continue;
      const double nearest_squared = plant_boxes.SquaredDistances(center, &plant_squared);
      // The plants' boxes first, all at once; their chunks only for a box within reach.
      if (nearest_squared <= reach_squared) {
        for (size_t i = 0; i < plants.size(); ++i) {
          if (plant_squared[static_cast<Eigen::Index>(i)] > reach_squared) continue;
          for (const Chunk& chunk : plants[i].chunks) {
            if (chunk.box.squaredExteriorDistance(center) > reach_squared) continue;
            for (size_t j = 0; j < chunk.geoms.size(); ++j) {
              // Touching's own first test, the bounding spheres, on squared distances with the
              // same slack: a pair skipped here is one it rejects.
              const Eigen::Vector4d& sphere = chunk.spheres[j];
              const double both = radius + sphere[3] + kSlack;
              if ((sphere.head<3>() - center).squaredNorm() > both * both) continue;
              // A geom that another robot geom touches at this state is in the set already.
              const int p = chunk.geoms[j];
              if (std::find(touched->begin(), touched->end(), p) != touched->end()) continue;
              if (Collidable(r, p) && scene.Touching(r, p, 0.0)) touched->push_back(p);
            }
          }
        }
      }
      // The nearest plant box's distance minus the radius: the square root is monotone, so this
      // is the least of the plants' sqrt(d^2) - radius, bit for bit.
      gap = std::min(gap, std::sqrt(nearest_squared) - radius);
    }
    std::sort(touched->begin(), touched->end());
    touched->erase(std::unique(touched->begin(), touched->end()), touched->end());
    return gap;
  }

  double ChordBound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return lever_arms.dot((b - a).cwiseAbs());
  }
};

TrajectoryExecutor::TrajectoryExecutor(const World& world, const ExecutionConfig& config)
    : impl_(std::make_unique<Impl>(world, config)) {
  NBV_CHECK(config.max_step_m > 0.0);
  const mjModel* m = impl_->scene.model();
  const auto& labels = internal::GeomLabels(world);
  const motion::RobotModel& robot = world.robot();
  const auto& links = robot.links();

  // The geometry each link carries, then the reach of each link's subtree from its origin.
  std::vector<double> reach(links.size(), 0.0);
  std::vector<const internal::RobotGeom*> moving;
  for (const auto& rg : impl_->scene.robot_geoms()) {
    if (!rg.moving) continue;
    moving.push_back(&rg);
    reach[rg.link] =
        std::max(reach[rg.link], rg.T_L_G.translation().norm() + m->geom_rbound[rg.geom]);
  }
  // Evaluate's result does not depend on the order (a set and a minimum); distal first makes
  // the gap small early, so that the geoms far from all plants are skipped.
  std::stable_sort(moving.begin(), moving.end(),
                   [](const auto* a, const auto* b) { return a->link > b->link; });
  for (const auto* rg : moving) impl_->robot_geoms.push_back(rg->geom);
  auto travel = [&](const motion::RobotLink& link) {
    if (link.joint_type != motion::JointType::kPrismatic) return 0.0;
    return std::max(std::abs(robot.lower_limit(link.dof)), std::abs(robot.upper_limit(link.dof)));
  };
  for (size_t i = links.size(); i-- > 1;) {
    const auto& link = links[i];
    if (link.parent < 0) continue;
    reach[link.parent] =
        std::max(reach[link.parent], link.T_P_J.translation().norm() + travel(link) + reach[i]);
  }
  impl_->lever_arms = Eigen::VectorXd::Zero(robot.num_dofs());
  for (size_t i = 0; i < links.size(); ++i) {
    const auto& link = links[i];
    if (link.dof < 0) continue;
    // A revolute joint turns its child link about an axis through the child's origin.
    impl_->lever_arms[link.dof] = link.joint_type == motion::JointType::kPrismatic ? 1.0 : reach[i];
    NBV_CHECK_MSG(robot.velocity_limit(link.dof) > 0.0, "every joint needs a velocity limit");
    impl_->max_speed_mps += impl_->lever_arms[link.dof] * robot.velocity_limit(link.dof);
  }

  // The geoms and the box around their bounding spheres.
  const auto bound = [&](std::vector<int> geoms) {
    Impl::Chunk chunk;
    for (int g : geoms) {
      const Eigen::Vector3d c = impl_->scene.GeomCenter(g);
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(m->geom_rbound[g]);
      chunk.box.extend(c - r);
      chunk.box.extend(c + r);
      chunk.spheres.emplace_back(c.x(), c.y(), c.z(), m->geom_rbound[g]);
    }
    chunk.geoms = std::move(geoms);
    return chunk;
  };
  std::map<int, std::vector<int>> geoms_of_body;
  for (int g = 0; g < m->ngeom; ++g) {
    if (!IsPlantLabel(labels[g])) continue;
    bool collidable = false;
    for (int r : impl_->robot_geoms) collidable = collidable || impl_->Collidable(r, g);
    if (!collidable) continue;  // the rendered leaf meshes
    geoms_of_body[m->geom_bodyid[g]].push_back(g);
  }
  for (auto& [body, geoms] : geoms_of_body) {
    const Eigen::AlignedBox3d box = bound(geoms).box;
    impl_->plant_boxes.Add(box);
    impl_->all_plants.extend(box);
    Impl::PlantGroup plant;
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    std::stable_sort(geoms.begin(), geoms.end(), [&](int a, int b) {
      return impl_->scene.GeomCenter(a)[axis] < impl_->scene.GeomCenter(b)[axis];
    });
    for (size_t i = 0; i < geoms.size(); i += Impl::kChunkSize) {
      const size_t end = std::min(geoms.size(), i + Impl::kChunkSize);
      plant.chunks.push_back(bound(std::vector<int>(geoms.begin() + i, geoms.begin() + end)));
    }
    impl_->plants.push_back(std::move(plant));
  }
}

TrajectoryExecutor::~TrajectoryExecutor() = default;

const Eigen::VectorXd& TrajectoryExecutor::lever_arms() const { return impl_->lever_arms; }
double TrajectoryExecutor::max_point_speed_mps() const { return impl_->max_speed_mps; }

std::vector<int> TrajectoryExecutor::TouchedPlantGeoms(const Eigen::VectorXd& q) const {
  impl_->scene.SetJoints(q);
  std::vector<int> touched;
  impl_->Evaluate(&touched);
  return touched;
}

double TrajectoryExecutor::PlantClearance(const Eigen::VectorXd& q) const {
  impl_->scene.SetJoints(q);
  std::vector<int> touched;
  return impl_->Evaluate(&touched);
}

std::vector<int> TrajectoryExecutor::TouchedLabels(const Eigen::VectorXd& q) const {
  const auto& labels = internal::GeomLabels(impl_->scene.world());
  std::vector<int> out;
  for (int g : TouchedPlantGeoms(q)) out.push_back(labels[g]);
  return out;
}

ExecutionResult TrajectoryExecutor::Execute(const motion::Trajectory& trajectory) const {
  ExecutionResult result;
  if (trajectory.empty()) return result;
  const auto& labels = internal::GeomLabels(impl_->scene.world());
  const double end_s = trajectory.duration_s();
  const double step_m = impl_->config.max_step_m;
  std::vector<int> previous, touched, fresh;
  double t = 0.0;
  Eigen::VectorXd q = trajectory.Position(t);
  while (true) {
    impl_->scene.SetJoints(q);
    const double gap_m = impl_->Evaluate(&touched);
    ++result.samples;
    fresh.clear();
    std::set_difference(touched.begin(), touched.end(), previous.begin(), previous.end(),
                        std::back_inserter(fresh));
    for (int g : fresh) {
      ++result.contact_events;
      const int label = labels[g];
      if (label == labels::kLeaf) ++result.leaf_events;
      if (label == labels::kStem) ++result.stem_events;
      if (labels::IsFruit(label)) {
        ++result.fruit_events;
        result.touched_fruit_ids.push_back(labels::FruitId(label));
      }
    }
    std::swap(previous, touched);
    if (t >= end_s) break;

    // Near a plant no point may move more than step_m; far from all, up to the gap.
    const double allowed_m = std::max(step_m, gap_m);
    double h = allowed_m / impl_->max_speed_mps;
    Eigen::VectorXd next;
    double t_next;
    while (true) {
      t_next = std::min(t + h, end_s);
      next = trajectory.Position(t_next);
      if (impl_->ChordBound(q, next) <= allowed_m || h < 1e-9) break;
      h *= 0.5;  // faster than the velocity limits
    }
    t = t_next;
    q = std::move(next);
  }
  std::sort(result.touched_fruit_ids.begin(), result.touched_fruit_ids.end());
  result.touched_fruit_ids.erase(
      std::unique(result.touched_fruit_ids.begin(), result.touched_fruit_ids.end()),
      result.touched_fruit_ids.end());
  result.final_joints = q;
  result.duration_s = end_s;
  return result;
}

ExecutionResult ExecuteTrajectory(const World& world, const motion::Trajectory& trajectory,
                                  const ExecutionConfig& config) {
  return TrajectoryExecutor(world, config).Execute(trajectory);
}

}  // namespace nbv::sim
