#include "experiments/harness/commands/cli_options.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <ostream>

#include "core/common/rng.h"
#include "core/config/csv_archive.h"
#include "core/config/yaml_archive.h"
#include "core/metrics/statistics.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/format.h"
#include "experiments/harness/ply_io.h"
#include "experiments/harness/records.h"
#include "experiments/harness/view_pipeline.h"
#include "experiments/harness/views.h"
#include "sim/scenario.h"

// nbvsc reconstruct: map a list of free-flying camera views and complete the fruit shapes.

namespace nbv::harness::cli {
namespace {

namespace fs = std::filesystem;

const char* kReconstructHelp =
    "Usage: nbvsc reconstruct --scenario FILE --views FILE [--config FILE] [--seed N]\n"
    "                         [--set key=value]... --out DIR\n"
    "\n"
    "Renders each view of the views file from a free-flying camera (the arm stays at home), runs\n"
    "the trial's pipeline after each one (fruit mask, cloud, self-filter at the home joints, "
    "fruit\n"
    "TSDF, occupancy map, superellipsoid shape completion) and evaluates it against the ground\n"
    "truth. Simulated plan length advances 1 s per view. Prints a\n"
    "line per view, then the median and maximum time of each stage (shape completion of the\n"
    "active set apart from the inactive set's refits, which are due every 4 s), and writes into\n"
    "DIR:\n"
    "  views.csv            one row per view: detected fruits, volume accuracy, Chamfer, timings\n"
    "  fruits.csv           the final state per ground-truth fruit\n"
    "  tsdf_surface.ply     the TSDF fruit surface cloud, with outward normals and cluster ids\n"
    "  superellipsoids.ply  the fitted superellipsoids, sampled\n"
    "Options:\n"
    "  --scenario FILE   scenario YAML\n"
    "  --views FILE      views YAML (scenarios/views/scenario1_ring.yaml)\n"
    "  --config FILE     mapping and shape-completion settings (keys tsdf, occupancy,\n"
    "                    completion; absent keys keep the defaults, which are the\n"
    "                    paper's but for clustering.max_normal_angle_rad: 0 is\n"
    "                    the paper's plain Euclidean clustering)\n"
    "  --seed N          seed of the sensor noise (default 0)\n"
    "  --set key=value   override a scenario key\n"
    "  --out DIR         output directory (created)\n";

// Median and maximum of one stage over the views, against the per-view targets.
std::string TimingReport(const std::vector<ViewTiming>& timings) {
  if (timings.empty()) return "";
  // target_ms <= 0: no target to print.
  const auto stage = [&](const char* name, double ViewTiming::*field, double target_ms) {
    std::vector<double> ms;
    for (const ViewTiming& t : timings) ms.push_back(t.*field);
    return std::string(name) + " " + Fixed(metrics::Median(ms), 1) + " / " +
           Fixed(*std::max_element(ms.begin(), ms.end()), 1) + " ms" +
           (target_ms > 0 ? " (target <= " + Fixed(target_ms, 0) + ")" : "");
  };
  return "timing per view, single-threaded, median / max: " +
         stage("outlier filter", &ViewTiming::outlier_filter_ms, 0) + ", " +
         stage("tsdf", &ViewTiming::tsdf_ms, 10) + ", " +
         stage("occupancy", &ViewTiming::occupancy_ms, 80) + ", " +
         stage("completion of the active set", &ViewTiming::completion_ms, 40) + "; " +
         stage("inactive-set refits", &ViewTiming::inactive_refit_ms, 0) + "\n";
}

}  // namespace

int RunReconstruct(const std::vector<std::string>& args, std::ostream& out, std::ostream&) {
  const Options options = ParseOptions(args, 1, {"scenario", "views", "config", "seed", "out"});
  if (options.help) {
    out << kReconstructHelp;
    return 0;
  }
  NoPositional(options);
  const std::string scenario_path = Require(options, "scenario");
  const std::string views_path = Require(options, "views");
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed = options.Has("seed") ? ParseSeed(options.values.at("seed")) : 0;
  const sim::Scenario scenario = sim::LoadScenario(scenario_path, options.overrides);
  const ViewList views = config::LoadYamlFile<ViewList>(views_path);
  const ReconstructionConfig config =
      options.Has("config")
          ? config::LoadYamlFile<ReconstructionConfig>(options.values.at("config"))
          : ReconstructionConfig{};
  CreateOutputDir(out_dir);

  const auto world = sim::World::Create(scenario);
  ViewPipeline pipeline(*world, config, motion::SelfFilterConfig{});
  Rng rng(DeriveSeed(seed, "sensor"));
  const Eigen::VectorXd home = world->HomeJoints();

  out << "view  detected  accuracy(fitted / mesh)  Chamfer r->t / t->r mm  shapes\n";
  std::vector<ReconstructViewRecord> rows;
  std::vector<ViewTiming> timings;
  for (size_t i = 0; i < views.views.size(); ++i) {
    const Pose T_W_C = views.views[i].CameraPose();
    const SensedView sensed = pipeline.Sense(home, T_W_C, static_cast<double>(i + 1), rng);
    const ViewTiming& timing = sensed.stages;
    timings.push_back(timing);
    const EvaluationMetrics& s = pipeline.evaluation().summary;
    const Reconstruction& reconstruction = pipeline.reconstruction();
    ReconstructViewRecord r;
    r.view = static_cast<int>(i);
    r.x_m = views.views[i].position_m.x();
    r.y_m = views.views[i].position_m.y();
    r.z_m = views.views[i].position_m.z();
    r.fruit_points = sensed.fruit_points;
    r.surface_points = static_cast<int>(reconstruction.surface().size());
    r.shapes = static_cast<int>(reconstruction.tracker().shapes().size());
    r.metrics = s;
    r.render_ms = sensed.render_ms;
    r.outlier_filter_ms = timing.outlier_filter_ms;
    r.tsdf_ms = timing.tsdf_ms;
    r.surface_ms = timing.surface_ms;
    r.occupancy_ms = timing.occupancy_ms;
    r.completion_ms = timing.completion_ms;
    r.inactive_refit_ms = timing.inactive_refit_ms;
    rows.push_back(r);
    out << std::setw(4) << i << std::setw(7) << s.detected << "/" << s.fruits << "   "
        << Percent(s.mean_accuracy_fitted) << " / " << Percent(s.mean_accuracy_mesh) << "          "
        << Millimetres(s.chamfer_reconstruction_to_truth_mm) << " / "
        << Millimetres(s.chamfer_truth_to_reconstruction_mm) << "          " << r.shapes
        << "   (outlier filter " << Fixed(timing.outlier_filter_ms, 1) << " ms, tsdf "
        << Fixed(timing.tsdf_ms, 1) << " ms, occupancy " << Fixed(timing.occupancy_ms, 1)
        << " ms, completion " << Fixed(timing.completion_ms, 1) << " ms, inactive refits "
        << Fixed(timing.inactive_refit_ms, 1) << " ms)\n";
  }

  const Reconstruction& reconstruction = pipeline.reconstruction();
  const std::vector<Detection> detections = reconstruction.Detections();
  std::vector<int> shape_ids;
  PointCloud shapes;
  for (const Detection& d : detections) {
    shape_ids.push_back(d.shape_id);
    for (const auto& p : d.shape.SampleSurface(500)) {
      shapes.points.push_back(p);
      shapes.colors.push_back({230, 120, 30});
    }
  }
  const fs::path dir(out_dir);
  WriteTextFile((dir / "views.csv").string(), config::ToCsv(rows));
  WriteTextFile(
      (dir / "fruits.csv").string(),
      config::ToCsv(FruitRecords(pipeline.evaluation(), pipeline.truth(), *world, shape_ids)));
  const std::vector<int> clusters = reconstruction.SurfaceClusterIds();
  WritePly((dir / "tsdf_surface.ply").string(), reconstruction.surface(), &clusters);
  WritePly((dir / "superellipsoids.ply").string(), shapes);
  const EvaluationMetrics& s = pipeline.evaluation().summary;
  out << "final: " << s.detected << " of " << s.fruits << " fruits detected, mean volume accuracy "
      << Percent(s.mean_accuracy_fitted) << " (fitted ground truth), "
      << Percent(s.mean_accuracy_mesh) << " (mesh), Chamfer reconstruction->truth "
      << Millimetres(s.chamfer_reconstruction_to_truth_mm) << ", truth->reconstruction "
      << Millimetres(s.chamfer_truth_to_reconstruction_mm) << "\n"
      << TimingReport(timings) << "wrote " << out_dir
      << "/{views.csv,fruits.csv,tsdf_surface.ply,superellipsoids.ply}\n";
  return 0;
}

}  // namespace nbv::harness::cli
