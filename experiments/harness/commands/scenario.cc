#include "experiments/harness/commands/cli_options.h"

#include <filesystem>
#include <iomanip>
#include <ostream>

#include "core/config/csv_archive.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/evaluation.h"
#include "experiments/harness/ply_io.h"
#include "experiments/harness/records.h"
#include "experiments/harness/trial_config.h"
#include "sim/scenario.h"

// nbvsc scenario: the plants, fruits and ground-truth volumes of a scenario; --export writes the
// ground truth for other tools.

namespace nbv::harness::cli {
namespace {

namespace fs = std::filesystem;

const char* kScenarioHelp =
    "Usage: nbvsc scenario FILE [--set key=value]... [--export DIR]\n"
    "\n"
    "Loads the scenario, generates its plants and prints every plant and red fruit with its\n"
    "centre, bounding-box size and exact mesh volume.\n"
    "With --export DIR, also writes the ground truth the evaluator uses, in the world frame, for\n"
    "re-evaluation with other tools:\n"
    "  truth.csv                one row per fruit: centre, size, mesh volume, and the\n"
    "                           superellipsoid fitted to its true surface (the paper's V_gt)\n"
    "  fruit_<id>_mesh.ply      the fruit's closed mesh\n"
    "  fruit_<id>_surface.ply   the uniform surface sample Chamfer distances are measured to\n";

// The ground truth of every fruit, as the evaluator of a trial with the default config uses it.
void ExportTruth(const sim::World& world, const std::string& dir) {
  CreateOutputDir(dir);
  const TrialConfig defaults;
  const std::vector<FruitTruth> truth =
      MakeFruitTruth(world, defaults.reconstruction.completion.fit);
  std::vector<TruthRecord> rows;
  size_t i = 0;
  for (const sim::Plant& plant : world.plants()) {
    for (const sim::Fruit& f : plant.fruits) {
      const FruitTruth& t = truth[i++];
      TruthRecord r;
      r.fruit_id = f.id;
      r.plant = plant.name;
      r.center_x_m = f.center_W.x();
      r.center_y_m = f.center_W.y();
      r.center_z_m = f.center_W.z();
      r.size_x_m = f.size_m.x();
      r.size_y_m = f.size_m.y();
      r.size_z_m = f.size_m.z();
      r.mesh_volume_ml = f.volume_m3 * 1e6;
      r.surface_samples = static_cast<int>(f.surface_samples_W.size());
      r.fit_outcome = completion::FitOutcomeName(t.fit_outcome);
      const Eigen::Vector3d c = t.fitted.T_W_S.translation();
      r.fit_center_x_m = c.x();
      r.fit_center_y_m = c.y();
      r.fit_center_z_m = c.z();
      r.fit_a_m = t.fitted.semi_axes_m.x();
      r.fit_b_m = t.fitted.semi_axes_m.y();
      r.fit_c_m = t.fitted.semi_axes_m.z();
      r.fit_e1 = t.fitted.e1;
      r.fit_e2 = t.fitted.e2;
      const Eigen::Quaterniond q(t.fitted.T_W_S.linear());
      r.fit_qw = q.w();
      r.fit_qx = q.x();
      r.fit_qy = q.y();
      r.fit_qz = q.z();
      r.fit_volume_ml = t.fitted_volume_m3 * 1e6;
      rows.push_back(r);
      const std::string stem = (fs::path(dir) / ("fruit_" + std::to_string(f.id))).string();
      WritePlyMesh(stem + "_mesh.ply", f.mesh_W);
      PointCloud samples;
      samples.points = f.surface_samples_W;
      WritePly(stem + "_surface.ply", samples);
    }
  }
  WriteTextFile((fs::path(dir) / "truth.csv").string(), config::ToCsv(rows));
}

}  // namespace

int RunScenario(const std::vector<std::string>& args, std::ostream& out, std::ostream&) {
  const Options options = ParseOptions(args, 1, {"export"});
  if (options.help) {
    out << kScenarioHelp;
    return 0;
  }
  if (options.positional.size() != 1) throw UsageError("expected one scenario file (see --help)");
  const sim::Scenario scenario = sim::LoadScenario(options.positional[0], options.overrides);
  const auto world = sim::World::Create(scenario);
  const sim::ScenarioConfig& c = scenario.config;
  out << "scenario " << c.name << " (" << scenario.path << ")\n"
      << "mount: " << (c.arm.mount == sim::MountType::kStatic ? "static" : "retractable") << ", "
      << world->robot().num_dofs() << " joints\n"
      << world->plants().size() << " plants, " << world->fruits().size() << " red fruits\n\n";
  out << std::fixed;
  for (size_t p = 0; p < world->plants().size(); ++p) {
    const sim::Plant& plant = world->plants()[p];
    const auto& place = c.plants[p];
    out << "plant " << plant.name << " (template " << place.template_name << ") at "
        << std::setprecision(3) << place.position_m.x() << ", " << place.position_m.y() << ", "
        << place.position_m.z() << ": " << plant.leaves.size() << " leaves, " << plant.stems.size()
        << " stem segments, " << plant.fruits.size() << " fruits\n";
  }
  out << "\n  id  plant                              centre_x  centre_y  centre_z   size_x  "
         "size_y  size_z  volume_ml  samples\n";
  double total_ml = 0.0;
  for (const sim::Plant& plant : world->plants()) {
    for (const sim::Fruit& f : plant.fruits) {
      out << std::setw(4) << f.id << "  " << std::left << std::setw(32) << plant.name << std::right
          << std::setprecision(3) << std::setw(10) << f.center_W.x() << std::setw(10)
          << f.center_W.y() << std::setw(10) << f.center_W.z() << std::setw(9) << f.size_m.x()
          << std::setw(8) << f.size_m.y() << std::setw(8) << f.size_m.z() << std::setprecision(1)
          << std::setw(11) << f.volume_m3 * 1e6 << std::setw(9) << f.surface_samples_W.size()
          << "\n";
      total_ml += f.volume_m3 * 1e6;
    }
  }
  out << "total fruit volume " << std::setprecision(1) << total_ml << " ml\n";
  if (options.Has("export")) {
    const std::string dir = options.values.at("export");
    ExportTruth(*world, dir);
    out << "wrote " << dir << "/truth.csv and " << world->fruits().size()
        << " fruit_<id>_{mesh,surface}.ply pairs\n";
  }
  return 0;
}

}  // namespace nbv::harness::cli
