#include "experiments/harness/view_pipeline.h"

#include "core/common/timer.h"
#include "core/perception/depth_to_cloud.h"
#include "core/perception/fruit_mask.h"

namespace nbv::harness {

ViewPipeline::ViewPipeline(const sim::World& world, const ReconstructionConfig& reconstruction,
                           const motion::SelfFilterConfig& self_filter,
                           const std::string& truth_cache_dir)
    : world_(world),
      renderer_(sim::Renderer::Create(world)),
      sensor_(world, *renderer_),
      self_filter_(world.robot(), self_filter),
      truth_(MakeFruitTruth(world, reconstruction.completion.fit, truth_cache_dir, &truth_cache_)),
      reconstruction_(reconstruction),
      occupancy_from_ideal_depth_(reconstruction.occupancy_from_ideal_depth) {}

SensedView ViewPipeline::Sense(const Eigen::VectorXd& q, const Pose& T_W_C, double plan_length_s,
                               Rng& rng) {
  const sim::ScenarioConfig& sc = world_.scenario().config;
  SensedView view;
  Stopwatch stopwatch;
  renderer_->SetJoints(q);
  const sim::RgbdFrame frame = sensor_.Capture(T_W_C, rng);
  view.render_ms = stopwatch.ElapsedMs();
  stopwatch.Restart();
  const MaskImage mask = perception::FruitMask(frame.rgb, sc.fruit_mask);
  PointCloud cloud =
      perception::DepthToCloud(frame.depth, frame.intrinsics, T_W_C, sc.camera.min_range_m,
                               sc.camera.max_range_m, nullptr, &mask);
  const size_t before = cloud.size();
  cloud = self_filter_.Apply(q, std::move(cloud)).cloud_W;
  view.robot_points = static_cast<int>(before - cloud.size());
  for (const auto f : cloud.is_fruit) view.fruit_points += f;
  if (occupancy_from_ideal_depth_) {
    PointCloud ideal =
        perception::DepthToCloud(frame.ideal_depth, frame.intrinsics, T_W_C, sc.camera.min_range_m,
                                 sc.camera.max_range_m, nullptr, &mask);
    ideal = self_filter_.Apply(q, std::move(ideal)).cloud_W;
    view.stages = reconstruction_.AddView(cloud, ideal, T_W_C, plan_length_s);
  } else {
    view.stages = reconstruction_.AddView(cloud, T_W_C, plan_length_s);
  }
  view.mapping_ms = stopwatch.ElapsedMs();
  stopwatch.Restart();
  evaluation_ =
      Evaluate(truth_, reconstruction_.Detections(), kMaxMatchDistanceM, &surface_scores_);
  view.evaluation_ms = stopwatch.ElapsedMs();
  return view;
}

}  // namespace nbv::harness
