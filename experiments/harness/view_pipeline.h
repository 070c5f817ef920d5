#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/rng.h"
#include "core/geometry/pose.h"
#include "core/motion/self_filter.h"
#include "experiments/harness/evaluation.h"
#include "experiments/harness/reconstruction.h"
#include "sim/renderer.h"
#include "sim/rgbd_sensor.h"
#include "sim/world.h"

namespace nbv::harness {

// What one sensed view did.
struct SensedView {
  double render_ms = 0.0;      // wall: colour, depth (and projector) frames with noise
  double mapping_ms = 0.0;     // wall: mask, cloud, self-filter, maps, shape completion
  double evaluation_ms = 0.0;  // wall: matching the fits to the ground truth
  ViewTiming stages;           // the mapping stages apart
  int fruit_points = 0;        // fruit points of the view's cloud after the self-filter
  int robot_points = 0;        // points the self-filter removed
};

// The one path from a camera pose to an evaluated reconstruction, shared by `nbvsc trial` and
// `nbvsc reconstruct`: render the wrist camera with the robot where the arm is, segment the
// fruit (HSV), back-project the valid depth, remove the robot's own points (self-filter at the
// same joints), integrate the view (TSDF, occupancy, shape completion), evaluate against the
// ground truth.
class ViewPipeline {
 public:
  // The world must outlive the pipeline; creates the renderer (one per process). The ground
  // truth's fits go through truth_cache_dir when it is not empty (MakeFruitTruth).
  ViewPipeline(const sim::World& world, const ReconstructionConfig& reconstruction,
               const motion::SelfFilterConfig& self_filter,
               const std::string& truth_cache_dir = "");

  // The robot stands at joints q (rendered there and filtered there); the camera at T_W_C, which
  // is the wrist camera's pose at q in a trial and a free-flying pose in `reconstruct`.
  // plan_length_s is the simulated time (drives the inactive-set refits).
  SensedView Sense(const Eigen::VectorXd& q, const Pose& T_W_C, double plan_length_s, Rng& rng);

  const Reconstruction& reconstruction() const { return reconstruction_; }
  const std::vector<FruitTruth>& truth() const { return truth_; }
  const TruthCacheUse& truth_cache() const { return truth_cache_; }
  // The evaluation after the latest view (empty before the first).
  const Evaluation& evaluation() const { return evaluation_; }
  sim::Renderer& renderer() { return *renderer_; }

 private:
  const sim::World& world_;
  std::unique_ptr<sim::Renderer> renderer_;
  sim::RgbdSensor sensor_;
  motion::SelfFilter self_filter_;
  TruthCacheUse truth_cache_;  // before truth_: truth_'s initialiser fills it
  std::vector<FruitTruth> truth_;
  Reconstruction reconstruction_;
  bool occupancy_from_ideal_depth_;
  Evaluation evaluation_;
  SurfaceScoreCache surface_scores_;
};

}  // namespace nbv::harness
