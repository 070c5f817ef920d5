#include "experiments/harness/reconstruction.h"

#include "core/common/timer.h"

namespace nbv::harness {

Reconstruction::Reconstruction(const ReconstructionConfig& config)
    : tsdf_(config.tsdf), occupancy_(config.occupancy), tracker_(config.completion) {}

ViewTiming Reconstruction::AddView(const PointCloud& cloud_W, const Pose& T_W_C,
                                   double plan_length_s) {
  ViewTiming timing;
  std::vector<Eigen::Vector3d> fruit_W;
  for (size_t i = 0; i < cloud_W.size(); ++i) {
    if (!cloud_W.is_fruit.empty() && cloud_W.is_fruit[i]) fruit_W.push_back(cloud_W.points[i]);
  }
  Stopwatch stopwatch;
  tsdf_.Integrate(fruit_W, T_W_C);
  timing.tsdf_ms = stopwatch.ElapsedMs();

  stopwatch.Restart();
  occupancy_.Insert(cloud_W, T_W_C.translation());
  timing.occupancy_ms = stopwatch.ElapsedMs();

  stopwatch.Restart();
  surface_ = tsdf_.ExtractSurface();
  timing.surface_ms = stopwatch.ElapsedMs();

  stopwatch.Restart();
  completion::ShapeTracker::UpdateSummary summary = tracker_.UpdateActive(surface_, plan_length_s);
  timing.completion_ms = stopwatch.ElapsedMs();

  stopwatch.Restart();
  tracker_.RefitInactive(&summary);
  timing.inactive_refit_ms = stopwatch.ElapsedMs();
  return timing;
}

std::vector<Detection> Reconstruction::Detections() const {
  std::vector<Detection> detections;
  for (const auto& shape : tracker_.shapes()) {
    if (!shape.has_fit) continue;
    detections.push_back({shape.shape, shape.points_W});
  }
  return detections;
}

}  // namespace nbv::harness
