#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/completion/superellipsoid_fit.h"
#include "core/geometry/superellipsoid.h"
#include "core/metrics/chamfer.h"
#include "experiments/harness/evaluation_metrics.h"
#include "sim/world.h"

namespace nbv::harness {

struct FruitRecord;  // records.h

// Ground truth of one fruit as the evaluator uses it.
struct FruitTruth {
  int id = 0;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double mesh_volume_m3 = 0.0;
  // The paper's protocol: a superellipsoid fitted to the fruit's ground-truth surface.
  Superellipsoid fitted;
  double fitted_volume_m3 = 0.0;
  completion::FitOutcome fit_outcome = completion::FitOutcome::kConverged;
  const std::vector<Eigen::Vector3d>* surface_samples_W = nullptr;  // owned by the world
};

// How MakeFruitTruth used its cache.
struct TruthCacheUse {
  std::string path;     // the cache file of these fits; empty without a cache
  bool hit = false;     // the fits were read from it
  std::string warning;  // why the cache could not be read or written (the fits are unaffected)
};

// Fits the ground-truth superellipsoids of every fruit of `world` (once per world).
//
// With a cache_dir, the fits are first looked for in cache_dir/truth-<key>.bin and written there
// after fitting (atomically; the folder is created, with a .gitignore that ignores it). The key
// hashes the build (BuildFingerprint) and every input of the fits: the fit config and each
// fruit's id, centre and surface samples. So the trials of an experiment fit their scenario's
// fruits once per build instead of once per trial, with bit-identical results (Ceres is
// deterministic; the file holds the doubles' bytes). A file that does not read back as the fits
// of these fruits is ignored and rewritten; a cache that cannot be written only sets
// use->warning. No cache when cache_dir is empty or the build has no fingerprint.
std::vector<FruitTruth> MakeFruitTruth(const sim::World& world,
                                       const completion::FitConfig& fit_config,
                                       const std::string& cache_dir = "",
                                       TruthCacheUse* use = nullptr);

// One detected fruit: a fitted shape and the reconstructed surface points it was fitted to.
struct Detection {
  int shape_id = -1;  // the tracker's id
  Superellipsoid shape;
  std::vector<Eigen::Vector3d> points_W;
};

// The evaluation of one ground-truth fruit.
// The thresholds of the surface precision, recall and F-score: 1, 2, ..., 10 mm.
const std::vector<double>& FScoreThresholdsMm();

struct FruitEvaluation {
  int fruit_id = 0;
  bool matched = false;
  int detection = -1;
  double center_error_m = 0.0;
  double detected_volume_m3 = 0.0;
  double accuracy_fitted = 0.0;  // against the superellipsoid fitted to the truth (default)
  double accuracy_mesh = 0.0;    // against the exact mesh volume
  bool chamfer_valid = false;
  double chamfer_reconstruction_to_truth_mm = 0.0;  // accuracy (the tables' default)
  double chamfer_truth_to_reconstruction_mm = 0.0;  // completeness
  double chamfer_mean_mm = 0.0;
  // At kFScoreThresholdsMm, when chamfer_valid (metrics::ChamferResult): percentages.
  std::vector<double> precision_pct, recall_pct, f_score_pct;
};

struct Evaluation {
  std::vector<FruitEvaluation> fruits;  // one per ground-truth fruit, by id
  EvaluationMetrics summary;
};

// A fitted centre within this distance of a fruit's centre can detect it (the paper's 10 cm).
inline constexpr double kMaxMatchDistanceM = 0.10;

// The surface scores (metrics::Chamfer) of each fruit's last evaluation and the detection points
// they were computed from: a fruit matched again to exactly those points (the same points in the
// same order, as a view that did not touch the fruit's cluster leaves them) has the same scores,
// so they are not computed again. Kept by the caller across a trial's views.
struct SurfaceScoreCache {
  std::vector<std::vector<Eigen::Vector3d>> points;  // by truth index
  std::vector<metrics::ChamferResult> scores;
  int computed = 0;  // scores computed, for tests
  int reused = 0;
};

// Greedy one-to-one matching of detection centres to fruit centres (a fruit is detected if its
// match lies within max_match_distance_m), then volume accuracy and Chamfer per detected fruit.
// With a cache, unchanged detection points reuse their surface scores (the same values).
Evaluation Evaluate(const std::vector<FruitTruth>& truth, const std::vector<Detection>& detections,
                    double max_match_distance_m = kMaxMatchDistanceM,
                    SurfaceScoreCache* cache = nullptr);

// The rows of fruits.csv (docs/outputs.md): one per ground-truth fruit, final state.
// `shape_ids[i]` is the tracker id of detection i.
std::vector<FruitRecord> FruitRecords(const Evaluation& evaluation,
                                      const std::vector<FruitTruth>& truth, const sim::World& world,
                                      const std::vector<int>& shape_ids);

}  // namespace nbv::harness
