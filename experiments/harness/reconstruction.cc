#include "experiments/harness/reconstruction.h"

#include <chrono>

namespace nbv::harness {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

Reconstruction::Reconstruction(const ReconstructionConfig& config)
    : tsdf_(config.tsdf), occupancy_(config.occupancy), tracker_(config.completion) {}

ViewTiming Reconstruction::AddView(const PointCloud& cloud_W, const Pose& T_W_C,
                                   double plan_length_s) {
  ViewTiming timing;
  std::vector<Eigen::Vector3d> fruit_W;
  for (size_t i = 0; i < cloud_W.size(); ++i) {
    if (!cloud_W.is_fruit.empty() && cloud_W.is_fruit[i]) fruit_W.push_back(cloud_W.points[i]);
  }
  auto start = Clock::now();
  tsdf_.Integrate(fruit_W, T_W_C);
  timing.tsdf_ms = MillisecondsSince(start);

  start = Clock::now();
  std::vector<std::uint8_t> flags = cloud_W.is_fruit;
  flags.resize(cloud_W.size(), 0);
  occupancy_.Insert(cloud_W.points, flags, T_W_C.translation());
  timing.occupancy_ms = MillisecondsSince(start);

  start = Clock::now();
  surface_ = tsdf_.ExtractSurface();
  timing.surface_ms = MillisecondsSince(start);

  start = Clock::now();
  tracker_.Update(surface_, plan_length_s);
  timing.completion_ms = MillisecondsSince(start);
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
