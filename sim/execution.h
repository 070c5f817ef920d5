#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/motion/trajectory.h"
#include "sim/world.h"

namespace nbv::sim {

struct ExecutionConfig {
  // No point of the robot's collision geometry moves more than this between two evaluated samples
  // while it is near a plant: a plant part thinner than this plus the robot part's own extent
  // along the motion may be crossed unseen, anything thicker is caught.
  double max_step_m = 0.005;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("max_step_m", &max_step_m, config::Range::Closed(1e-4, 0.1));
  }
};

// What moving the robot along a trajectory did to the plants (a safety metric; the trial continues
// whatever it says).
struct ExecutionResult {
  // Contact events: a plant part (one stem capsule, leaf, or fruit) that the robot touches at a
  // sample and did not touch at the previous one. A contact that persists over consecutive
  // samples counts once; touching the same part again after letting go counts again.
  int contact_events = 0;
  int leaf_events = 0;
  int stem_events = 0;  // stems, branches, petioles, peduncles
  int fruit_events = 0;
  std::vector<int> touched_fruit_ids;  // sorted, unique
  int samples = 0;                     // configurations evaluated
  Eigen::VectorXd final_joints;        // the trajectory's end (empty for an empty trajectory)
  double duration_s = 0.0;
};

// Plays trajectories kinematically (no dynamics) in a world and counts the robot's contacts with
// the true plant geometry: stem capsules, fruit meshes (as MuJoCo collides them: their convex
// hulls) and one thin oriented box per leaf blade (the box of its principal axes, from
// sim/world.cc; the rendered leaf mesh is visual only). Every moving collision geom of the robot
// counts (arm, camera, and the gantry's moving parts); the fixed mount does not.
//
// Sampling. For dof j, w_j bounds how far any point of the moving collision geometry moves per
// unit of q_j: 1 for a prismatic joint; for a revolute joint the largest distance from its axis
// to any point of the geometry it carries, bounded by the chain of link offsets below it (with
// the travel of any prismatic joint on the way) plus each geom's bounding radius. Between two
// times no point moves more than sum_j w_j * (travel of q_j) <= (sum_j w_j * vmax_j) * dt, with
// vmax_j the robot's velocity limits, which every Trajectory respects; a step whose joint-space
// chord alone would exceed the allowed distance (a trajectory faster than those limits) is
// halved until it does not. The allowed distance is max_step_m near plants and, where the
// bounding spheres of the robot's geoms are a distance d > max_step_m from the bounding box of
// every plant, d itself: no contact can begin before the robot has moved that far (conservative
// advancement), so far-away motion costs a few samples, not thousands.
//
// Owns one MuJoCo state: not thread-safe. The world must outlive it.
class TrajectoryExecutor {
 public:
  explicit TrajectoryExecutor(const World& world, const ExecutionConfig& config = {});
  ~TrajectoryExecutor();
  TrajectoryExecutor(const TrajectoryExecutor&) = delete;
  TrajectoryExecutor& operator=(const TrajectoryExecutor&) = delete;

  ExecutionResult Execute(const motion::Trajectory& trajectory) const;

  // MuJoCo geom ids of the plant parts the robot touches at q, ascending (labels via
  // sim/labels.h and internal::GeomLabels).
  std::vector<int> TouchedPlantGeoms(const Eigen::VectorXd& q) const;
  // Labels (sim/labels.h) of those parts, one per touched part, in the same order.
  std::vector<int> TouchedLabels(const Eigen::VectorXd& q) const;
  // The distance d of the class comment at q: over the moving collision geoms, the least distance
  // from a geom's bounding sphere to a plant's box (the box around the bounding spheres of the
  // plant's collision geoms), <= 0 where a sphere reaches into a box; infinite without plants.
  double PlantClearance(const Eigen::VectorXd& q) const;

  // w_j of the class comment, per dof: metres of motion per radian (revolute) or metre
  // (prismatic) of q_j.
  const Eigen::VectorXd& lever_arms() const;
  // sum_j w_j * vmax_j: the fastest any point of the robot's geometry can move, m/s.
  double max_point_speed_mps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot form of TrajectoryExecutor::Execute.
ExecutionResult ExecuteTrajectory(const World& world, const motion::Trajectory& trajectory,
                                  const ExecutionConfig& config = {});

}  // namespace nbv::sim
