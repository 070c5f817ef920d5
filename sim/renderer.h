#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/geometry/image.h"
#include "core/geometry/intrinsics.h"
#include "core/geometry/pose.h"
#include "sim/world.h"

namespace nbv::sim {

// What one render pass produced. Depth is metric along the optical axis, 0 where nothing was hit
// (no range limits or noise applied: that is the sensor's job).
struct RenderResult {
  RgbImage rgb;
  DepthImage depth;
  LabelImage labels;  // only when asked for: ground truth per pixel (sim/labels.h)
};

// MuJoCo offscreen rendering through an OSMesa context. Creating one costs about half a second
// (context and first-frame JIT): make one per process and reuse it. Not thread-safe.
class Renderer {
 public:
  // `world` must outlive the renderer.
  static std::unique_ptr<Renderer> Create(const World& world);
  ~Renderer();

  // Poses the robot at joints q (dof order of world.robot()) for the following renders.
  void SetJoints(const Eigen::VectorXd& q);

  // Renders from the optical frame T_W_C with intrinsics k: colour and depth in one pass.
  RenderResult Render(const Pose& T_W_C, const Intrinsics& k);
  // Depth only (skips the colour read-back), e.g. for the projector of the shadow model.
  DepthImage RenderDepth(const Pose& T_W_C, const Intrinsics& k);
  // Ground-truth labels only.
  LabelImage RenderLabels(const Pose& T_W_C, const Intrinsics& k);

  // The GL renderer and version, for provenance.
  std::string Description() const;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::sim
