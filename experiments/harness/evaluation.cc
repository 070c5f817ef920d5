#include "experiments/harness/evaluation.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/json_archive.h"
#include "core/metrics/chamfer.h"
#include "core/metrics/matching.h"
#include "experiments/harness/cache_dir.h"
#include "experiments/harness/provenance.h"
#include "experiments/harness/records.h"

namespace nbv::harness {

const std::vector<double>& FScoreThresholdsMm() {
  static const std::vector<double> thresholds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  return thresholds;
}

namespace {

namespace fs = std::filesystem;

// What one fruit's cache record holds: the fit's outcome and shape, as the doubles' bytes.
struct CachedFit {
  std::int32_t id = 0;
  std::int32_t outcome = 0;
  double values[21] = {};  // a, b, c, e1, e2, then T_W_S's 4x4 matrix, column-major
};
constexpr char kTruthCacheMagic[] = "nbvsc truth cache 1\n";

template <typename T>
std::string_view BytesOf(const T* data, size_t count) {
  return {reinterpret_cast<const char*>(data), count * sizeof(T)};
}

// The cache key of the fits of `world`'s fruits with `fit_config`, as 16 hex digits.
std::string TruthCacheKey(const sim::World& world, const completion::FitConfig& fit_config) {
  std::uint64_t h = StableHash(BuildFingerprint());
  h = StableHashAppend(h, config::ToJson(fit_config, 0));
  for (const sim::Fruit* fruit : world.fruits()) {
    const std::vector<Eigen::Vector3d>& samples = fruit->surface_samples_W;
    const std::uint64_t n = samples.size();
    h = StableHashAppend(h, BytesOf(&fruit->id, 1));
    h = StableHashAppend(h, BytesOf(fruit->center_W.data(), 3));
    h = StableHashAppend(h, BytesOf(&n, 1));
    h = StableHashAppend(h, BytesOf(samples.data(), samples.size()));  // contiguous doubles
  }
  return HashHex(h);
}

CachedFit ToRecord(const FruitTruth& t) {
  CachedFit r;
  r.id = t.id;
  r.outcome = static_cast<std::int32_t>(t.fit_outcome);
  const Superellipsoid& s = t.fitted;
  double* v = r.values;
  for (int i = 0; i < 3; ++i) *v++ = s.semi_axes_m[i];
  *v++ = s.e1;
  *v++ = s.e2;
  for (int i = 0; i < 16; ++i) *v++ = s.T_W_S.matrix().data()[i];
  return r;
}

// The fits in `path` when it holds exactly the records of these fruits, in order.
std::optional<std::vector<CachedFit>> ReadTruthCache(const std::string& path,
                                                     const sim::World& world) {
  std::string text;
  try {
    text = config::ReadTextFile(path);
  } catch (const InputError&) {
    return std::nullopt;  // no such file yet
  }
  const size_t header = sizeof(kTruthCacheMagic) - 1;
  const size_t n = world.fruits().size();
  if (text.size() != header + n * sizeof(CachedFit) ||
      text.compare(0, header, kTruthCacheMagic) != 0) {
    return std::nullopt;
  }
  std::vector<CachedFit> records(n);
  std::memcpy(records.data(), text.data() + header, n * sizeof(CachedFit));
  for (size_t i = 0; i < n; ++i) {
    const CachedFit& r = records[i];
    if (r.id != world.fruits()[i]->id || r.outcome < 0 ||
        r.outcome > static_cast<std::int32_t>(completion::FitOutcome::kInvalidInput)) {
      return std::nullopt;
    }
  }
  return records;
}

// Writes the records atomically; an error message, or "" on success.
std::string WriteTruthCache(const std::string& cache_dir, const std::string& path,
                            const std::vector<CachedFit>& records) {
  std::string bytes(kTruthCacheMagic, sizeof(kTruthCacheMagic) - 1);
  bytes.append(BytesOf(records.data(), records.size()));
  return WriteCacheFile(cache_dir, path, bytes);
}

FruitTruth TruthOf(const sim::Fruit& fruit) {
  FruitTruth t;
  t.id = fruit.id;
  t.center_W = fruit.center_W;
  t.mesh_volume_m3 = fruit.volume_m3;
  t.surface_samples_W = &fruit.surface_samples_W;
  return t;
}

}  // namespace

std::vector<FruitTruth> MakeFruitTruth(const sim::World& world,
                                       const completion::FitConfig& fit_config,
                                       const std::string& cache_dir, TruthCacheUse* use) {
  TruthCacheUse local;
  TruthCacheUse& u = use != nullptr ? *use : local;
  u = TruthCacheUse{};
  if (!cache_dir.empty() && !BuildFingerprint().empty()) {
    u.path =
        (fs::path(cache_dir) / ("truth-" + TruthCacheKey(world, fit_config) + ".bin")).string();
  }
  if (!u.path.empty()) {
    if (const auto records = ReadTruthCache(u.path, world)) {
      std::vector<FruitTruth> truth;
      for (size_t i = 0; i < records->size(); ++i) {
        FruitTruth t = TruthOf(*world.fruits()[i]);
        const double* v = (*records)[i].values;
        for (int k = 0; k < 3; ++k) t.fitted.semi_axes_m[k] = *v++;
        t.fitted.e1 = *v++;
        t.fitted.e2 = *v++;
        for (int k = 0; k < 16; ++k) t.fitted.T_W_S.matrix().data()[k] = *v++;
        t.fit_outcome = static_cast<completion::FitOutcome>((*records)[i].outcome);
        t.fitted_volume_m3 = t.fitted.Volume();
        truth.push_back(std::move(t));
      }
      u.hit = true;
      return truth;
    }
  }
  std::vector<FruitTruth> truth;
  for (const sim::Fruit* fruit : world.fruits()) {
    FruitTruth t = TruthOf(*fruit);
    const completion::FitResult fit =
        completion::FitSuperellipsoid(fruit->surface_samples_W, fruit->center_W, fit_config);
    t.fitted = fit.shape;
    t.fit_outcome = fit.outcome;
    t.fitted_volume_m3 = fit.shape.Volume();
    truth.push_back(std::move(t));
  }
  if (!u.path.empty()) {
    std::vector<CachedFit> records;
    for (const FruitTruth& t : truth) records.push_back(ToRecord(t));
    u.warning = WriteTruthCache(cache_dir, u.path, records);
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
