#include "experiments/harness/commands.h"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/common/timer.h"
#include "core/config/yaml_archive.h"
#include "core/metrics/statistics.h"
#include "core/motion/ur_ik.h"
#include "core/perception/depth_to_cloud.h"
#include "core/perception/fruit_mask.h"
#include "experiments/harness/arm_motion.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/evaluation.h"
#include "experiments/harness/format.h"
#include "experiments/harness/image_io.h"
#include "experiments/harness/ply_io.h"
#include "experiments/harness/reconstruction.h"
#include "experiments/harness/trial.h"
#include "experiments/harness/views.h"
#include "sim/labels.h"
#include "sim/renderer.h"
#include "sim/rgbd_sensor.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace nbv::harness {
namespace {

namespace fs = std::filesystem;

// Bad command-line usage: reported like bad input.
struct UsageError : InputError {
  using InputError::InputError;
};

// Parsed "--key value" options, with repeated --set collected in order.
struct Options {
  std::map<std::string, std::string> values;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> positional;
  bool help = false;
};

Options ParseOptions(const std::vector<std::string>& args, size_t first,
                     const std::vector<std::string>& known) {
  Options options;
  for (size_t i = first; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      options.help = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      options.positional.push_back(a);
      continue;
    }
    const std::string key = a.substr(2);
    if (key != "set" && std::find(known.begin(), known.end(), key) == known.end()) {
      throw UsageError("unknown option --" + key + " (see --help)");
    }
    if (i + 1 >= args.size()) throw UsageError("option --" + key + " needs a value");
    const std::string value = args[++i];
    if (key == "set") {
      const size_t eq = value.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw UsageError("--set expects key.path=value, got '" + value + "'");
      }
      options.overrides.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    } else {
      options.values[key] = value;
    }
  }
  return options;
}

std::string Require(const Options& options, const std::string& key) {
  const auto it = options.values.find(key);
  if (it == options.values.end()) throw UsageError("missing required option --" + key);
  return it->second;
}

std::uint64_t ParseSeed(const std::string& text) {
  try {
    size_t used = 0;
    if (!text.empty() && text[0] == '-') throw std::invalid_argument("negative");
    const unsigned long long seed = std::stoull(text, &used);
    if (used != text.size()) throw std::invalid_argument("trailing characters");
    return seed;
  } catch (const std::exception&) {
    throw UsageError("--seed expects a non-negative integer, got '" + text + "'");
  }
}

// The comma-separated numbers of option `option` (e.g. "--joints").
std::vector<double> ParseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(option + ": '" + item + "' is not a number");
    }
  }
  return values;
}

Eigen::VectorXd ParseJoints(const std::string& text, const sim::World& world,
                            const std::string& option = "--joints") {
  std::vector<double> values = ParseNumberList(text, option);
  const motion::RobotModel& robot = world.robot();
  if (static_cast<int>(values.size()) != robot.num_dofs()) {
    std::string names;
    for (int i = 0; i < robot.num_dofs(); ++i) names += (i ? ", " : "") + robot.dof_name(i);
    throw UsageError(option + ": expected " + std::to_string(robot.num_dofs()) + " values (" +
                     names + "), got " + std::to_string(values.size()));
  }
  for (int i = 0; i < robot.num_dofs(); ++i) {
    if (values[i] < robot.lower_limit(i) || values[i] > robot.upper_limit(i)) {
      std::ostringstream message;
      message << option << ": " << robot.dof_name(i) << " = " << values[i] << " is outside ["
              << robot.lower_limit(i) << ", " << robot.upper_limit(i) << "]";
      throw UsageError(message.str());
    }
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// A colour per label for segmentation.png: background black, room grey, robot blue, mount dark
// grey, stems brown, leaves green, each fruit its own warm colour.
RgbImage ColorizeLabels(const LabelImage& labels) {
  RgbImage out(labels.width(), labels.height(), 3);
  for (int v = 0; v < labels.height(); ++v) {
    for (int u = 0; u < labels.width(); ++u) {
      const int label = labels.at(u, v);
      std::uint8_t c[3] = {0, 0, 0};
      if (sim::labels::IsFruit(label)) {
        const int id = sim::labels::FruitId(label);
        c[0] = 255;
        c[1] = static_cast<std::uint8_t>(40 + (id * 53) % 180);
        c[2] = static_cast<std::uint8_t>((id * 97) % 120);
      } else if (label == sim::labels::kRoom) {
        c[0] = c[1] = c[2] = 90;
      } else if (label == sim::labels::kRobot) {
        c[0] = 40, c[1] = 90, c[2] = 200;
      } else if (label == sim::labels::kMount) {
        c[0] = c[1] = c[2] = 150;
      } else if (label == sim::labels::kStem) {
        c[0] = 140, c[1] = 100, c[2] = 40;
      } else if (label == sim::labels::kLeaf) {
        c[0] = 30, c[1] = 170, c[2] = 50;
      }
      for (int k = 0; k < 3; ++k) out.at(u, v, k) = c[k];
    }
  }
  return out;
}

const char* kHelp =
    "nbvsc - next-best-view planning benchmark for fruit mapping (NBV-SC reproduction)\n"
    "\n"
    "Usage: nbvsc <command> [options]\n"
    "\n"
    "Commands:\n"
    "  render     render one noisy RGB-D frame from the wrist camera and an overview picture\n"
    "  scenario   print the plants, fruits and ground-truth volumes of a scenario\n"
    "  reconstruct  map a list of free-flying camera views and complete the fruit shapes\n"
    "  move       inverse kinematics, a planned path and its execution to one camera pose\n"
    "  trial      one trial of a planner: sense, map, complete, plan, move until the budget\n"
    "  help       this text; `nbvsc <command> --help` for a command's options\n";

const char* kRenderHelp =
    "Usage: nbvsc render --scenario FILE [--joints q1,q2,...] [--seed N] [--set key=value]...\n"
    "                    --out DIR\n"
    "\n"
    "Renders the scenario's wrist camera at the given joints (default: the scenario's home) with\n"
    "the scenario's noise models, and writes into DIR:\n"
    "  rgb.png           colour image\n"
    "  depth.png         noisy depth, 16-bit millimetres (0 = invalid)\n"
    "  fruit_mask.png    HSV fruit mask (255 = fruit)\n"
    "  segmentation.png  ground-truth segmentation, coloured (fruits warm, leaves green)\n"
    "  labels.png        ground-truth labels, 16 bit (0 background, 1 room, 2 robot, 3 mount,\n"
    "                    4 stem, 5 leaf, 1000 + id for fruit id)\n"
    "  cloud.ply         world-frame point cloud, fruit points coloured red, with a fruit flag\n"
    "  overview.png      the whole scene from a fixed outside camera\n"
    "Options:\n"
    "  --scenario FILE   scenario YAML (scenarios/scenario1.yaml ...)\n"
    "  --joints LIST     comma-separated joint values in the robot's order (mount joints first)\n"
    "  --seed N          seed of the sensor noise (default 0)\n"
    "  --set key=value   override a scenario key, e.g. --set noise.shadowing.enabled=false\n"
    "  --out DIR         output directory (created)\n";

const char* kScenarioHelp =
    "Usage: nbvsc scenario FILE [--set key=value]...\n"
    "\n"
    "Loads the scenario, generates its plants and prints every plant and red fruit with its\n"
    "centre, bounding-box size and exact mesh volume.\n";

int RunRender(const std::vector<std::string>& args, std::ostream& out) {
  const Options options = ParseOptions(args, 1, {"scenario", "joints", "seed", "out"});
  if (options.help) {
    out << kRenderHelp;
    return 0;
  }
  if (!options.positional.empty())
    throw UsageError("unexpected argument '" + options.positional[0] + "'");
  const std::string scenario_path = Require(options, "scenario");
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed =
      options.values.count("seed") ? ParseSeed(options.values.at("seed")) : 0;

  const sim::Scenario scenario = sim::LoadScenario(scenario_path, options.overrides);
  Stopwatch stopwatch;
  const auto world = sim::World::Create(scenario);
  const double world_ms = stopwatch.ElapsedMs();
  const Eigen::VectorXd q = options.values.count("joints")
                                ? ParseJoints(options.values.at("joints"), *world)
                                : world->HomeJoints();

  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw std::runtime_error(out_dir + ": cannot create directory: " + error.message());

  stopwatch.Restart();
  auto renderer = sim::Renderer::Create(*world);
  const double renderer_ms = stopwatch.ElapsedMs();
  renderer->SetJoints(q);
  sim::RgbdSensor sensor(*world, *renderer);
  Rng rng(DeriveSeed(seed, "sensor"));
  const Pose T_W_C = world->CameraPose(q);
  stopwatch.Restart();
  const sim::RgbdFrame frame = sensor.Capture(T_W_C, rng, /*with_labels=*/true);
  const double frame_ms = stopwatch.ElapsedMs();

  const MaskImage mask = perception::FruitMask(frame.rgb, scenario.config.fruit_mask);
  const sim::CameraConfig& camera = scenario.config.camera;
  PointCloud cloud =
      perception::DepthToCloud(frame.depth, frame.intrinsics, T_W_C, camera.min_range_m,
                               camera.max_range_m, &frame.rgb, &mask);
  // Fruit points red, the rest as seen.
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.is_fruit[i]) cloud.colors[i] = {255, 0, 0};
  }
  MaskImage mask_png = mask;
  for (auto& m : mask_png.values()) m = m ? 255 : 0;
  Image<std::uint16_t> labels16(frame.labels.width(), frame.labels.height());
  for (size_t i = 0; i < frame.labels.size(); ++i) {
    labels16.values()[i] = static_cast<std::uint16_t>(frame.labels.values()[i]);
  }

  const fs::path dir(out_dir);
  WritePngRgb((dir / "rgb.png").string(), frame.rgb);
  WritePngGray16((dir / "depth.png").string(), DepthToMillimetres(frame.depth));
  WritePngGray8((dir / "fruit_mask.png").string(), mask_png);
  WritePngRgb((dir / "segmentation.png").string(), ColorizeLabels(frame.labels));
  WritePngGray16((dir / "labels.png").string(), labels16);
  WritePly((dir / "cloud.ply").string(), cloud);

  const Intrinsics overview_k = Intrinsics::FromHorizontalFov(1024, 768, 60.0 * M_PI / 180.0);
  WritePngRgb((dir / "overview.png").string(),
              renderer->Render(world->OverviewCameraPose(), overview_k).rgb);

  size_t valid = 0, fruit_pixels = 0, fruit_points = 0;
  for (const float z : frame.depth.values()) valid += z > 0.0f;
  for (const auto m : mask.values()) fruit_pixels += m;
  for (const auto f : cloud.is_fruit) fruit_points += f;
  out << std::fixed << std::setprecision(1) << "scenario " << scenario.config.name << ": "
      << world->plants().size() << " plants, " << world->fruits().size() << " red fruits\n"
      << "camera at (" << std::setprecision(3) << T_W_C.translation().x() << ", "
      << T_W_C.translation().y() << ", " << T_W_C.translation().z() << ")\n"
      << "valid depth pixels " << valid << " of " << frame.depth.size() << ", fruit pixels "
      << fruit_pixels << ", cloud " << cloud.size() << " points (" << fruit_points << " fruit)\n"
      << std::setprecision(1) << "timing: world " << world_ms << " ms, renderer " << renderer_ms
      << " ms, frame (rgb+depth+projector+labels) " << frame_ms << " ms\n"
      << "renderer: " << renderer->Description() << "\n"
      << "wrote " << out_dir
      << "/{rgb,depth,fruit_mask,segmentation,labels,overview}.png, cloud.ply\n";
  return 0;
}

const char* kReconstructHelp =
    "Usage: nbvsc reconstruct --scenario FILE --views FILE [--config FILE] [--seed N]\n"
    "                         [--set key=value]... --out DIR\n"
    "\n"
    "Renders each view of the views file from a free-flying camera (the arm stays at home), runs\n"
    "the pipeline after each one (fruit TSDF, occupancy map, superellipsoid shape completion) and\n"
    "evaluates it against the ground truth. Simulated plan length advances 1 s per view. Prints a\n"
    "line per view, then the median and maximum time of each stage (shape completion of the\n"
    "active set apart from the inactive set's refits, which are due every 4 s), and writes into\n"
    "DIR:\n"
    "  views.csv            one row per view: detected fruits, volume accuracy, Chamfer, timings\n"
    "  fruits.csv           the final state per ground-truth fruit\n"
    "  tsdf_surface.ply     the TSDF fruit surface cloud, with outward normals\n"
    "  superellipsoids.ply  the fitted superellipsoids, sampled\n"
    "Options:\n"
    "  --scenario FILE   scenario YAML\n"
    "  --views FILE      views YAML (scenarios/views/scenario1_ring.yaml)\n"
    "  --config FILE     mapping and shape-completion settings (keys tsdf, occupancy,\n"
    "                    completion; absent keys keep the defaults, which are the\n"
    "                    SPEC's but for clustering.max_normal_angle_rad: 0 is\n"
    "                    the SPEC's plain rule)\n"
    "  --seed N          seed of the sensor noise (default 0)\n"
    "  --set key=value   override a scenario key\n"
    "  --out DIR         output directory (created)\n";

// Median and maximum of one stage over the views, against the per-view targets of SPEC section 3.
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
         stage("tsdf", &ViewTiming::tsdf_ms, 10) + ", " +
         stage("occupancy", &ViewTiming::occupancy_ms, 80) + ", " +
         stage("completion of the active set", &ViewTiming::completion_ms, 40) + "; " +
         stage("inactive-set refits", &ViewTiming::inactive_refit_ms, 0) + "\n";
}

int RunReconstruct(const std::vector<std::string>& args, std::ostream& out) {
  const Options options = ParseOptions(args, 1, {"scenario", "views", "config", "seed", "out"});
  if (options.help) {
    out << kReconstructHelp;
    return 0;
  }
  if (!options.positional.empty())
    throw UsageError("unexpected argument '" + options.positional[0] + "'");
  const std::string scenario_path = Require(options, "scenario");
  const std::string views_path = Require(options, "views");
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed =
      options.values.count("seed") ? ParseSeed(options.values.at("seed")) : 0;
  const sim::Scenario scenario = sim::LoadScenario(scenario_path, options.overrides);
  const ViewList views = config::LoadYamlFile<ViewList>(views_path);
  const ReconstructionConfig config =
      options.values.count("config")
          ? config::LoadYamlFile<ReconstructionConfig>(options.values.at("config"))
          : ReconstructionConfig{};

  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw std::runtime_error(out_dir + ": cannot create directory: " + error.message());

  const auto world = sim::World::Create(scenario);
  auto renderer = sim::Renderer::Create(*world);
  sim::RgbdSensor sensor(*world, *renderer);
  Rng rng(DeriveSeed(seed, "sensor"));
  const std::vector<FruitTruth> truth = MakeFruitTruth(*world, config.completion.fit);
  Reconstruction reconstruction(config);
  const sim::CameraConfig& camera = scenario.config.camera;

  std::string views_csv =
      "view,x_m,y_m,z_m,fruit_points,surface_points,shapes,detected,fruits,mean_accuracy_fitted,"
      "mean_accuracy_mesh,mean_center_error_mm,chamfer_reconstruction_to_truth_mm,"
      "chamfer_truth_to_reconstruction_mm,chamfer_mean_mm,render_ms,tsdf_ms,surface_ms,"
      "occupancy_ms,completion_ms,inactive_refit_ms\n";
  out << "view  detected  accuracy(fitted / mesh)  Chamfer r->t / t->r mm  shapes\n";
  Evaluation evaluation;
  std::vector<ViewTiming> timings;
  for (size_t i = 0; i < views.views.size(); ++i) {
    const Pose T_W_C = views.views[i].CameraPose();
    Stopwatch stopwatch;
    const sim::RgbdFrame frame = sensor.Capture(T_W_C, rng);
    const double render_ms = stopwatch.ElapsedMs();
    const MaskImage mask = perception::FruitMask(frame.rgb, scenario.config.fruit_mask);
    const PointCloud cloud =
        perception::DepthToCloud(frame.depth, frame.intrinsics, T_W_C, camera.min_range_m,
                                 camera.max_range_m, nullptr, &mask);
    size_t fruit_points = 0;
    for (const auto f : cloud.is_fruit) fruit_points += f;
    const ViewTiming timing = reconstruction.AddView(cloud, T_W_C, static_cast<double>(i + 1));
    timings.push_back(timing);
    evaluation = Evaluate(truth, reconstruction.Detections());
    const EvaluationSummary& s = evaluation.summary;
    const Eigen::Vector3d& p = views.views[i].position_m;
    views_csv +=
        std::to_string(i) + "," + Fixed(p.x(), 4) + "," + Fixed(p.y(), 4) + "," + Fixed(p.z(), 4) +
        "," + std::to_string(fruit_points) + "," + std::to_string(reconstruction.surface().size()) +
        "," + std::to_string(reconstruction.tracker().shapes().size()) + "," +
        std::to_string(s.detected) + "," + std::to_string(s.fruits) + "," +
        Fixed(s.mean_accuracy_fitted, 4) + "," + Fixed(s.mean_accuracy_mesh, 4) + "," +
        Fixed(s.mean_center_error_m * 1e3, 2) + "," +
        Fixed(s.mean_chamfer_reconstruction_to_truth_mm, 3) + "," +
        Fixed(s.mean_chamfer_truth_to_reconstruction_mm, 3) + "," + Fixed(s.mean_chamfer_mm, 3) +
        "," + Fixed(render_ms, 1) + "," + Fixed(timing.tsdf_ms, 2) + "," +
        Fixed(timing.surface_ms, 2) + "," + Fixed(timing.occupancy_ms, 2) + "," +
        Fixed(timing.completion_ms, 2) + "," + Fixed(timing.inactive_refit_ms, 2) + "\n";
    out << std::setw(4) << i << std::setw(7) << s.detected << "/" << s.fruits << "   "
        << Fixed(100 * s.mean_accuracy_fitted, 1) << " % / " << Fixed(100 * s.mean_accuracy_mesh, 1)
        << " %          " << Fixed(s.mean_chamfer_reconstruction_to_truth_mm, 2) << " / "
        << Fixed(s.mean_chamfer_truth_to_reconstruction_mm, 2) << "          "
        << reconstruction.tracker().shapes().size() << "   (tsdf " << Fixed(timing.tsdf_ms, 1)
        << " ms, occupancy " << Fixed(timing.occupancy_ms, 1) << " ms, completion "
        << Fixed(timing.completion_ms, 1) << " ms, inactive refits "
        << Fixed(timing.inactive_refit_ms, 1) << " ms)\n";
  }

  const std::string fruits_csv = FruitsCsv(evaluation, truth, *world);
  PointCloud shapes;
  for (const Detection& d : reconstruction.Detections()) {
    for (const auto& p : d.shape.SampleSurface(500)) {
      shapes.points.push_back(p);
      shapes.colors.push_back({230, 120, 30});
    }
  }
  const fs::path dir(out_dir);
  WriteTextFile((dir / "views.csv").string(), views_csv);
  WriteTextFile((dir / "fruits.csv").string(), fruits_csv);
  WritePly((dir / "tsdf_surface.ply").string(), reconstruction.surface());
  WritePly((dir / "superellipsoids.ply").string(), shapes);
  const EvaluationSummary& s = evaluation.summary;
  out << "final: " << s.detected << " of " << s.fruits << " fruits detected, mean volume accuracy "
      << Fixed(100 * s.mean_accuracy_fitted, 1) << " % (fitted ground truth), "
      << Fixed(100 * s.mean_accuracy_mesh, 1) << " % (mesh), Chamfer reconstruction->truth "
      << Fixed(s.mean_chamfer_reconstruction_to_truth_mm, 2) << " mm, truth->reconstruction "
      << Fixed(s.mean_chamfer_truth_to_reconstruction_mm, 2) << " mm\n"
      << TimingReport(timings) << "wrote " << out_dir
      << "/{views.csv,fruits.csv,tsdf_surface.ply,superellipsoids.ply}\n";
  return 0;
}

const char* kMoveHelp =
    "Usage: nbvsc move --scenario FILE --camera-pose x,y,z,qw,qx,qy,qz [--from q1,q2,...]\n"
    "                  [--config FILE] [--seed N] [--set key=value]... --out DIR\n"
    "\n"
    "Moves the arm from --from (default: the scenario's home) to the camera (optical frame) pose:\n"
    "prints the IK solutions at the chosen mount position with their validity, plans a path in\n"
    "joint space against the known static world (no perceived map: the plants are unknown),\n"
    "time-parameterises it, plays it against the true plants and prints its duration, joint-space\n"
    "length and contacts. Writes DIR/overview.png: the scene at the start (left) and the goal\n"
    "(right). Exit code 3 when the pose is unreachable or no path is found.\n"
    "Options:\n"
    "  --scenario FILE     scenario YAML\n"
    "  --camera-pose LIST  position (m) and unit quaternion (w, x, y, z) of the camera in the "
    "world\n"
    "  --from LIST         start joints in the robot's order (mount joints first)\n"
    "  --config FILE       motion settings (keys reachability, planner, timing, map_collision,\n"
    "                      static_collision, execution; absent keys keep the defaults)\n"
    "  --seed N            seed of the mount candidates and the planner (default 0)\n"
    "  --set key=value     override a scenario key\n"
    "  --out DIR           output directory (created)\n";

Pose ParseCameraPose(const std::string& text) {
  const std::vector<double> values = ParseNumberList(text, "--camera-pose");
  if (values.size() != 7) {
    throw UsageError("--camera-pose: expected 7 values x,y,z,qw,qx,qy,qz, got " +
                     std::to_string(values.size()));
  }
  for (const double v : values) {
    if (!std::isfinite(v)) throw UsageError("--camera-pose: values must be finite");
  }
  const Eigen::Quaterniond q(values[3], values[4], values[5], values[6]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    throw UsageError("--camera-pose: the quaternion must have unit length (got " +
                     Fixed(q.norm(), 6) + ")");
  }
  return MakePose(Eigen::Vector3d(values[0], values[1], values[2]), q.normalized());
}

std::string JointsText(const Eigen::VectorXd& q) {
  std::string text;
  for (int i = 0; i < q.size(); ++i) text += (i ? "," : "") + Fixed(q[i], 4);
  return text;
}

// Two pictures side by side.
RgbImage SideBySide(const RgbImage& left, const RgbImage& right) {
  RgbImage out(left.width() + right.width(), std::max(left.height(), right.height()), 3);
  for (int v = 0; v < left.height(); ++v)
    for (int u = 0; u < left.width(); ++u)
      for (int k = 0; k < 3; ++k) out.at(u, v, k) = left.at(u, v, k);
  for (int v = 0; v < right.height(); ++v)
    for (int u = 0; u < right.width(); ++u)
      for (int k = 0; k < 3; ++k) out.at(left.width() + u, v, k) = right.at(u, v, k);
  return out;
}

int RunMove(const std::vector<std::string>& args, std::ostream& out) {
  const Options options =
      ParseOptions(args, 1, {"scenario", "camera-pose", "from", "config", "seed", "out"});
  if (options.help) {
    out << kMoveHelp;
    return 0;
  }
  if (!options.positional.empty())
    throw UsageError("unexpected argument '" + options.positional[0] + "'");
  const std::string scenario_path = Require(options, "scenario");
  const Pose T_W_C = ParseCameraPose(Require(options, "camera-pose"));
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed =
      options.values.count("seed") ? ParseSeed(options.values.at("seed")) : 0;
  const sim::Scenario scenario = sim::LoadScenario(scenario_path, options.overrides);
  const MotionConfig config = options.values.count("config")
                                  ? config::LoadYamlFile<MotionConfig>(options.values.at("config"))
                                  : MotionConfig{};
  const auto world = sim::World::Create(scenario);
  const Eigen::VectorXd q_start = options.values.count("from")
                                      ? ParseJoints(options.values.at("from"), *world, "--from")
                                      : world->HomeJoints();
  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw std::runtime_error(out_dir + ": cannot create directory: " + error.message());

  const ArmMotion arm(*world, config);
  const motion::StateValidity& validity = arm.validity();
  const motion::RobotModel& robot = world->robot();
  const std::string start_reason = validity.Reason(q_start);
  out << "start joints " << JointsText(q_start) << ": "
      << (start_reason.empty() ? "valid" : start_reason) << "\n";
  const Eigen::Vector3d p = T_W_C.translation();
  out << "goal camera position " << Fixed(p.x(), 3) << ", " << Fixed(p.y(), 3) << ", "
      << Fixed(p.z(), 3) << " m\n";

  Rng rng(DeriveSeed(seed, "move"));
  Stopwatch stopwatch;
  const MovePlan plan = arm.PlanTo(T_W_C, q_start, rng);
  const double plan_ms = stopwatch.ElapsedMs();

  // The IK solutions at the chosen mount position (the static mount has only one).
  const motion::Reachability& reach = arm.reachability();
  const int mount_dofs = reach.num_mount_dofs();
  if (plan.reach.reachable() || mount_dofs == 0) {
    const Eigen::VectorXd mount_q =
        plan.reach.reachable() ? Eigen::VectorXd(plan.reach.q.head(mount_dofs)) : Eigen::VectorXd();
    const Pose T06 = reach.BasePose(mount_q).inverse() * T_W_C * reach.T_tool0_C().inverse();
    const motion::UrIkSolutions solutions =
        motion::SolveUrIk(motion::DhParameters::Ur5e(), T06, q_start[q_start.size() - 1]);
    out << "IK: " << solutions.size() << " solutions";
    if (mount_dofs > 0) out << " with the mount at " << JointsText(mount_q);
    out << "\n";
    for (const motion::UrJoints& arm_q : solutions) {
      Eigen::VectorXd q(robot.num_dofs());
      q.head(mount_dofs) = mount_q;
      for (int j = 0; j < 6; ++j) q[mount_dofs + j] = arm_q[j];
      const std::string reason = validity.Reason(q);
      out << "  " << JointsText(q.tail(6)) << "  " << (reason.empty() ? "valid" : reason) << "\n";
    }
  }
  if (plan.reach.reachable()) {
    out << "chosen goal joints " << JointsText(plan.reach.q) << " (" << plan.reach.candidates
        << " mount candidate(s), " << plan.reach.solutions << " solution(s) in limits)\n";
  }

  const ArmMotion* arm_ptr = &arm;
  Eigen::VectorXd q_goal = q_start;
  int code = 0;
  if (!plan.planned()) {
    out << "no motion: " << MoveOutcomeName(plan.outcome) << ": " << plan.reason << "\n";
    code = 3;
  } else {
    double length = 0.0;
    for (size_t i = 1; i < plan.plan.path.size(); ++i)
      length += (plan.plan.path[i] - plan.plan.path[i - 1]).norm();
    out << "plan: " << plan.plan.path.size() << " waypoints, joint-space length "
        << Fixed(length, 3) << ", " << plan.plan.validity_checks << " validity checks, planning "
        << Fixed(plan.plan.planning_time_s * 1e3, 1) << " ms (IK + planning " << Fixed(plan_ms, 1)
        << " ms)\n";
    out << "trajectory: " << Fixed(plan.trajectory.duration_s(), 3) << " s\n";
    const sim::ExecutionResult executed = arm_ptr->Execute(plan.trajectory);
    out << "execution: " << executed.contact_events << " plant contacts (" << executed.leaf_events
        << " leaf, " << executed.stem_events << " stem, " << executed.fruit_events << " fruit), "
        << executed.samples << " samples\n";
    q_goal = executed.final_joints;
  }

  auto renderer = sim::Renderer::Create(*world);
  const Intrinsics overview_k = Intrinsics::FromHorizontalFov(800, 600, 60.0 * M_PI / 180.0);
  renderer->SetJoints(q_start);
  const RgbImage start_image = renderer->Render(world->OverviewCameraPose(), overview_k).rgb;
  renderer->SetJoints(q_goal);
  const RgbImage goal_image = renderer->Render(world->OverviewCameraPose(), overview_k).rgb;
  WritePngRgb((fs::path(out_dir) / "overview.png").string(), SideBySide(start_image, goal_image));
  out << "wrote " << out_dir << "/overview.png (start left, goal right)\n";
  return code;
}

const char* kTrialHelp =
    "Usage: nbvsc trial --scenario FILE --planner nbvsc|rvp|rvp_vpd [--seed N] [--budget S]\n"
    "                   [--config FILE] [--set key=value]... --out DIR\n"
    "\n"
    "Runs one trial (SPEC section 7): the first view at home, then sense -> map -> shape\n"
    "completion -> evaluate -> plan -> move until the next trajectory would exceed the "
    "plan-length\n"
    "budget or no viewpoint executes max_consecutive_failures times in a row. Writes into DIR,\n"
    "each file atomically: views.csv (a row per executed view, rewritten after each),\n"
    "fruits.csv, summary.json (metrics, timings, provenance, the resolved config), and\n"
    "tsdf_surface.ply / superellipsoids.ply. Prints a progress line on a terminal and a summary.\n"
    "Options:\n"
    "  --scenario FILE   scenario YAML\n"
    "  --planner NAME    nbvsc, rvp or rvp_vpd (sets planner.type)\n"
    "  --seed N          trial seed: sensor noise, samplers, mount candidates, paths (default 0)\n"
    "  --budget S        plan-length budget in seconds (sets budget_s; default 120)\n"
    "  --config FILE     trial settings (keys budget_s, max_consecutive_failures,\n"
    "                    max_motion_attempts, write_ply, planner, reconstruction, motion,\n"
    "                    self_filter; absent keys keep the defaults)\n"
    "  --set key=value   override a trial key (e.g. planner.vpd.min_vpd=0.2), or a scenario key\n"
    "                    with the prefix scenario. (e.g. scenario.noise.blur.enabled=true)\n"
    "  --out DIR         output directory (created)\n";

int RunTrialCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options options =
      ParseOptions(args, 1, {"scenario", "planner", "seed", "budget", "config", "out"});
  if (options.help) {
    out << kTrialHelp;
    return 0;
  }
  if (!options.positional.empty())
    throw UsageError("unexpected argument '" + options.positional[0] + "'");
  const std::string scenario_path = Require(options, "scenario");
  const std::string planner = Require(options, "planner");
  const std::string out_dir = Require(options, "out");
  const std::uint64_t seed =
      options.values.count("seed") ? ParseSeed(options.values.at("seed")) : 0;
  std::vector<std::pair<std::string, std::string>> scenario_overrides, trial_overrides;
  for (const auto& [key, value] : options.overrides) {
    if (key.rfind("scenario.", 0) == 0) {
      scenario_overrides.emplace_back(key.substr(9), value);
    } else {
      trial_overrides.emplace_back(key, value);
    }
  }
  trial_overrides.emplace_back("planner.type", planner);
  if (options.values.count("budget"))
    trial_overrides.emplace_back("budget_s", options.values.at("budget"));
  const sim::Scenario scenario = sim::LoadScenario(scenario_path, scenario_overrides);
  std::unique_ptr<config::YamlReader> reader =
      options.values.count("config") ? config::YamlReader::FromFile(options.values.at("config"))
                                     : config::YamlReader::FromString("{}", "<defaults>");
  for (const auto& [key, value] : trial_overrides) reader->Override(key, value);
  TrialConfig config;
  config.Serialize(reader.get());
  reader->Finish();

  TrialOptions trial_options;
  trial_options.seed = seed;
  trial_options.out_dir = out_dir;
  trial_options.scenario_path = scenario_path;
  const bool terminal = &err == &std::cerr && isatty(STDERR_FILENO);
  if (terminal) {
    trial_options.progress = [&err](const ViewRecord& row, const TrialConfig& c) {
      err << "\rplan length " << Fixed(row.plan_length_s, 1) << " / " << Fixed(c.budget_s, 0)
          << " s, " << row.view + 1 << " views, " << row.detected << "/" << row.fruits
          << " fruits detected   " << std::flush;
    };
  }
  const TrialResult result = RunTrial(scenario, config, trial_options);
  if (terminal) err << "\n";
  const ViewRecord& last = result.views.back();
  out << scenario.config.name << ", " << planner << ", seed " << seed << ": " << result.views.size()
      << " views, plan length " << Fixed(result.plan_length_s, 1) << " s (" << result.end_reason
      << ")\n"
      << "detected " << last.detected << " of " << last.fruits << " fruits, volume accuracy "
      << Fixed(100 * last.mean_accuracy_fitted, 1) << " % (fitted GT), Chamfer r->t "
      << Fixed(last.chamfer_reconstruction_to_truth_mm, 2) << " mm, contacts " << result.contacts
      << "\n";
  out << "viewpoint planning median " << Fixed(metrics::Median(result.planning_ms), 1)
      << " ms over " << result.planning_ms.size() << " iterations; wall time "
      << Fixed(result.wall_time_s, 1) << " s\nwrote " << out_dir
      << "/{views.csv,fruits.csv,summary.json"
      << (config.write_ply ? ",tsdf_surface.ply,superellipsoids.ply" : "") << "}\n";
  return 0;
}

int RunScenario(const std::vector<std::string>& args, std::ostream& out) {
  const Options options = ParseOptions(args, 1, {});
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
  return 0;
}

}  // namespace

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    out << kHelp;
    return args.empty() ? 2 : 0;
  }
  const std::map<std::string, std::function<int(const std::vector<std::string>&, std::ostream&)>>
      commands = {{"render", RunRender},
                  {"scenario", RunScenario},
                  {"reconstruct", RunReconstruct},
                  {"move", RunMove},
                  {"trial", [&err](const std::vector<std::string>& a, std::ostream& o) {
                     return RunTrialCommand(a, o, err);
                   }}};
  const auto command = commands.find(args[0]);
  if (command == commands.end()) {
    err << "nbvsc: unknown command '" << args[0] << "'\n\n" << kHelp;
    return 2;
  }
  try {
    return command->second(args, out);
  } catch (const InputError& e) {
    err << "nbvsc " << args[0] << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "nbvsc " << args[0] << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace nbv::harness
