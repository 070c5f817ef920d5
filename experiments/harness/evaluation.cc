#include "experiments/harness/evaluation.h"

#include "core/metrics/chamfer.h"
#include "core/metrics/matching.h"
#include "experiments/harness/records.h"

namespace nbv::harness {

const std::vector<double>& FScoreThresholdsMm() {
  static const std::vector<double> thresholds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  return thresholds;
}

std::vector<FruitTruth> MakeFruitTruth(const sim::World& world,
                                       const completion::FitConfig& fit_config) {
  std::vector<FruitTruth> truth;
  for (const sim::Fruit* fruit : world.fruits()) {
    FruitTruth t;
    t.id = fruit->id;
    t.center_W = fruit->center_W;
    t.mesh_volume_m3 = fruit->volume_m3;
    t.surface_samples_W = &fruit->surface_samples_W;
    const completion::FitResult fit =
        completion::FitSuperellipsoid(fruit->surface_samples_W, fruit->center_W, fit_config);
    t.fitted = fit.shape;
    t.fit_outcome = fit.outcome;
    t.fitted_volume_m3 = fit.shape.Volume();
    truth.push_back(std::move(t));
  }
  return truth;
}

Evaluation Evaluate(const std::vector<FruitTruth>& truth, const std::vector<Detection>& detections,
                    double max_match_distance_m, SurfaceScoreCache* cache) {
  if (cache != nullptr) {
    cache->points.resize(truth.size());
    cache->scores.resize(truth.size());
  }
  Evaluation evaluation;
  std::vector<Eigen::Vector3d> detected_centers, truth_centers;
  for (const auto& d : detections) detected_centers.push_back(d.shape.T_W_S.translation());
  for (const auto& t : truth) truth_centers.push_back(t.center_W);
  evaluation.fruits.resize(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) evaluation.fruits[i].fruit_id = truth[i].id;

  EvaluationMetrics& s = evaluation.summary;
  s.fruits = static_cast<int>(truth.size());
  int chamfers = 0;
  double sum_fitted = 0.0, sum_mesh = 0.0, sum_center = 0.0;
  double sum_r2t = 0.0, sum_t2r = 0.0, sum_mean = 0.0;
  for (const metrics::Match& match :
       metrics::GreedyMatch(detected_centers, truth_centers, max_match_distance_m)) {
    const FruitTruth& t = truth[match.truth];
    const Detection& d = detections[match.detected];
    FruitEvaluation& e = evaluation.fruits[match.truth];
    e.matched = true;
    e.detection = match.detected;
    e.center_error_m = match.distance_m;
    e.detected_volume_m3 = d.shape.Volume();
    e.accuracy_fitted = metrics::VolumeAccuracy(e.detected_volume_m3, t.fitted_volume_m3);
    e.accuracy_mesh = metrics::VolumeAccuracy(e.detected_volume_m3, t.mesh_volume_m3);
    metrics::ChamferResult chamfer;
    if (cache != nullptr && !d.points_W.empty() && cache->points[match.truth] == d.points_W) {
      chamfer = cache->scores[match.truth];
      ++cache->reused;
    } else {
      chamfer = metrics::Chamfer(d.points_W, *t.surface_samples_W, FScoreThresholdsMm());
      if (cache != nullptr) {
        cache->points[match.truth] = d.points_W;
        cache->scores[match.truth] = chamfer;
        ++cache->computed;
      }
    }
    e.precision_pct = chamfer.precision_pct;
    e.recall_pct = chamfer.recall_pct;
    e.f_score_pct = chamfer.f_score_pct;
    e.chamfer_valid = chamfer.valid;
    e.chamfer_reconstruction_to_truth_mm = chamfer.reconstruction_to_truth_mm;
    e.chamfer_truth_to_reconstruction_mm = chamfer.truth_to_reconstruction_mm;
    e.chamfer_mean_mm = chamfer.mean_mm;
    ++s.detected;
    sum_fitted += e.accuracy_fitted;
    sum_mesh += e.accuracy_mesh;
    sum_center += e.center_error_m;
    if (chamfer.valid) {
      ++chamfers;
      sum_r2t += e.chamfer_reconstruction_to_truth_mm;
      sum_t2r += e.chamfer_truth_to_reconstruction_mm;
      sum_mean += e.chamfer_mean_mm;
    }
  }
  if (s.detected > 0) {
    s.mean_accuracy_fitted = sum_fitted / s.detected;
    s.mean_accuracy_mesh = sum_mesh / s.detected;
    s.mean_center_error_mm = sum_center / s.detected * 1e3;
  }
  if (chamfers > 0) {
    s.chamfer_reconstruction_to_truth_mm = sum_r2t / chamfers;
    s.chamfer_truth_to_reconstruction_mm = sum_t2r / chamfers;
    s.chamfer_mean_mm = sum_mean / chamfers;
  }
  return evaluation;
}

std::vector<FruitRecord> FruitRecords(const Evaluation& evaluation,
                                      const std::vector<FruitTruth>& truth, const sim::World& world,
                                      const std::vector<int>& shape_ids) {
  std::vector<std::string> plant_of_fruit;
  for (const sim::Plant& plant : world.plants()) {
    for (size_t k = 0; k < plant.fruits.size(); ++k) plant_of_fruit.push_back(plant.name);
  }
  std::vector<FruitRecord> rows;
  for (size_t i = 0; i < evaluation.fruits.size(); ++i) {
    const FruitEvaluation& e = evaluation.fruits[i];
    FruitRecord r;
    r.fruit_id = e.fruit_id;
    r.plant = plant_of_fruit[i];
    r.matched = e.matched;
    r.v_gt_fitted_ml = truth[i].fitted_volume_m3 * 1e6;
    r.v_gt_mesh_ml = truth[i].mesh_volume_m3 * 1e6;
    if (e.matched) {
      if (e.detection >= 0 && e.detection < static_cast<int>(shape_ids.size())) {
        r.shape_id = shape_ids[e.detection];
      }
      r.center_error_mm = e.center_error_m * 1e3;
      r.v_detected_ml = e.detected_volume_m3 * 1e6;
      r.accuracy_fitted = e.accuracy_fitted;
      r.accuracy_mesh = e.accuracy_mesh;
      if (e.chamfer_valid) {
        r.chamfer_reconstruction_to_truth_mm = e.chamfer_reconstruction_to_truth_mm;
        r.chamfer_truth_to_reconstruction_mm = e.chamfer_truth_to_reconstruction_mm;
        r.chamfer_mean_mm = e.chamfer_mean_mm;
        for (size_t k = 0; k < e.f_score_pct.size() && k < r.f_score_pct.size(); ++k) {
          r.f_score_pct[k] = e.f_score_pct[k];
          r.precision_pct[k] = e.precision_pct[k];
          r.recall_pct[k] = e.recall_pct[k];
        }
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace nbv::harness
