#include "experiments/harness/reconstruction.h"

#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "core/common/timer.h"

namespace nbv::harness {

Reconstruction::Reconstruction(const ReconstructionConfig& config)
    : tsdf_(config.tsdf),
      occupancy_(config.occupancy),
      tracker_(config.completion),
      fruit_filter_(config.fruit_outlier_filter) {}

ViewTiming Reconstruction::AddView(const PointCloud& cloud_W, const Pose& T_W_C,
                                   double plan_length_s) {
  return AddView(cloud_W, cloud_W, T_W_C, plan_length_s);
}

ViewTiming Reconstruction::AddView(const PointCloud& cloud_W, const PointCloud& occupancy_cloud_W,
                                   const Pose& T_W_C, double plan_length_s) {
  ViewTiming timing;
  std::vector<Eigen::Vector3d> fruit_W;
  for (size_t i = 0; i < cloud_W.size(); ++i) {
    if (!cloud_W.is_fruit.empty() && cloud_W.is_fruit[i]) fruit_W.push_back(cloud_W.points[i]);
  }
  Stopwatch stopwatch;
  fruit_W = perception::StatisticalOutlierFilter(fruit_W, fruit_filter_);
  timing.outlier_filter_ms = stopwatch.ElapsedMs();

  stopwatch.Restart();
  tsdf_.Integrate(fruit_W, T_W_C);
  timing.tsdf_ms = stopwatch.ElapsedMs();

  stopwatch.Restart();
  occupancy_.Insert(occupancy_cloud_W, T_W_C.translation());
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
  fit_counts_.Add(summary);
  return timing;
}

std::vector<Detection> Reconstruction::Detections() const {
  std::vector<Detection> detections;
  for (const auto& shape : tracker_.shapes()) {
    if (!shape.has_fit) continue;
    detections.push_back({shape.id, shape.shape, shape.points_W});
  }
  return detections;
}

std::vector<int> Reconstruction::SurfaceClusterIds() const {
  // The tracker's cluster points are copies of surface points, so an exact match finds them.
  struct Hash {
    size_t operator()(const Eigen::Vector3d& p) const {
      size_t h = 0;
      for (int k = 0; k < 3; ++k) {
        std::uint64_t bits = 0;
        const double v = p[k];
        std::memcpy(&bits, &v, sizeof(bits));
        h = h * 1000003u ^ std::hash<std::uint64_t>()(bits);
      }
      return h;
    }
  };
  // Lookup only, never iterated, so its order cannot reach the ids; emplace keeps the first shape
  // (in the tracker's id order) of a point that two shapes share.
  std::unordered_map<Eigen::Vector3d, int, Hash> id_of_point;
  for (const completion::TrackedShape& shape : tracker_.shapes()) {
    for (const Eigen::Vector3d& p : shape.points_W) id_of_point.emplace(p, shape.id);
  }
  std::vector<int> ids(surface_.size(), -1);
  for (size_t i = 0; i < surface_.size(); ++i) {
    const auto it = id_of_point.find(surface_.points[i]);
    if (it != id_of_point.end()) ids[i] = it->second;
  }
  return ids;
}

}  // namespace nbv::harness
