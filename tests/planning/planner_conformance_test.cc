// The one conformance suite every planner of the registry passes (DESIGN section 7), on a small
// synthetic scene: two sphere fruits in front of a leaf wall, seen from two views, with their
// missing surfaces from the true shapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/completion/missing_surface.h"
#include "core/config/yaml_archive.h"
#include "core/planning/planners.h"

namespace nbv::planning {
namespace {

struct Sphere {
  Eigen::Vector3d center_W;
  double radius_m;
};

const std::vector<Sphere> kFruits = {{Eigen::Vector3d(0.60, 0.00, 0.50), 0.035},
                                     {Eigen::Vector3d(0.62, 0.13, 0.56), 0.03}};
constexpr double kWallX = 0.78;  // a leaf wall x = kWallX, |y| <= 0.4, z in [0.2, 0.9]

// The nearest hit of the ray o + t d (d unit) on the fruits or the wall within 1.5 m.
std::optional<std::pair<Eigen::Vector3d, bool>> CastRay(const Eigen::Vector3d& o,
                                                        const Eigen::Vector3d& d) {
  double best = 1.5;
  bool fruit = false;
  for (const Sphere& s : kFruits) {
    const Eigen::Vector3d oc = o - s.center_W;
    const double b = oc.dot(d);
    const double disc = b * b - (oc.squaredNorm() - s.radius_m * s.radius_m);
    if (disc < 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0 && t < best) {
      best = t;
      fruit = true;
    }
  }
  if (std::abs(d.x()) > 1e-9) {
    const double t = (kWallX - o.x()) / d.x();
    const Eigen::Vector3d p = o + t * d;
    if (t > 0 && t < best && std::abs(p.y()) <= 0.4 && p.z() >= 0.2 && p.z() <= 0.9) {
      best = t;
      fruit = false;
    }
  }
  if (best >= 1.5) return std::nullopt;
  return std::make_pair(o + best * d, fruit);
}

// A 64 x 48 ray depth view from `origin` towards `look_at` (80 x 60 deg), inserted in the map;
// each fruit hit is appended to seen[fruit index].
void InsertView(const Eigen::Vector3d& origin, const Eigen::Vector3d& look_at,
                mapping::OccupancyMap* map, std::vector<std::vector<Eigen::Vector3d>>* seen) {
  const Eigen::Vector3d forward = (look_at - origin).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint8_t> is_fruit;
  const double tan_h = std::tan(40.0 * M_PI / 180.0), tan_v = std::tan(30.0 * M_PI / 180.0);
  for (int u = 0; u < 64; ++u) {
    for (int v = 0; v < 48; ++v) {
      const double x = (2.0 * (u + 0.5) / 64 - 1.0) * tan_h;
      const double y = (2.0 * (v + 0.5) / 48 - 1.0) * tan_v;
      const auto hit = CastRay(origin, (forward + x * right + y * up).normalized());
      if (!hit) continue;
      points.push_back(hit->first);
      is_fruit.push_back(hit->second ? 1 : 0);
      if (hit->second) {
        for (size_t s = 0; s < kFruits.size(); ++s) {
          if (std::abs((hit->first - kFruits[s].center_W).norm() - kFruits[s].radius_m) < 1e-6) {
            (*seen)[s].push_back(hit->first);
          }
        }
      }
    }
  }
  map->Insert(points, is_fruit, origin);
}

struct Scene {
  mapping::OccupancyMap map;
  std::vector<completion::TrackedShape> shapes;
};

Scene BuildScene() {
  Scene scene;
  std::vector<std::vector<Eigen::Vector3d>> seen(kFruits.size());
  InsertView(Eigen::Vector3d(0.15, -0.05, 0.50), kFruits[0].center_W, &scene.map, &seen);
  InsertView(Eigen::Vector3d(0.20, 0.25, 0.60), kFruits[1].center_W, &scene.map, &seen);
  for (size_t i = 0; i < kFruits.size(); ++i) {
    completion::TrackedShape shape;
    shape.id = static_cast<int>(i);
    shape.points_W = seen[i];
    shape.active = true;
    shape.has_fit = true;
    shape.outcome = completion::FitOutcome::kConverged;
    shape.shape.semi_axes_m = Eigen::Vector3d::Constant(kFruits[i].radius_m);
    shape.shape.T_W_S = Pose::Identity();
    shape.shape.T_W_S.translation() = kFruits[i].center_W;
    shape.missing = completion::EstimateMissingSurface(shape.shape, seen[i], {});
    scene.shapes.push_back(shape);
  }
  return scene;
}

// Built once for the whole binary (two views: a few milliseconds).
const Scene& SyntheticScene() {
  static const Scene scene = BuildScene();
  return scene;
}

// A pose the "robot" reaches: origins with y < kReachY (the known half-space y >= kReachY is out).
constexpr double kReachY = 0.1;
bool ReachableHalfSpace(const Pose& T_W_C) { return T_W_C.translation().y() < kReachY; }

PlanningInput SceneInput(const Scene& scene) {
  PlanningInput input;
  input.map = &scene.map;
  input.shapes = &scene.shapes;
  input.T_W_camera = OrientedPose(Eigen::Vector3d(0.2, 0.0, 0.5), Eigen::Vector3d::UnitX(),
                                  Eigen::Matrix3d::Identity());
  input.workspace_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.6, 0.0), Eigen::Vector3d(0.75, 0.6, 1.2));
  input.sampling_box_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.3, -0.5, 0.1), Eigen::Vector3d(1.0, 0.5, 1.0));
  input.reachable = ReachableHalfSpace;
  return input;
}

PlannerConfig ConfigOf(PlannerType type) {
  PlannerConfig config;
  config.type = type;
  return config;
}

bool UsesVpd(PlannerType type) { return type != PlannerType::kRvp; }

class PlannerConformanceTest : public ::testing::TestWithParam<PlannerType> {
 protected:
  PlanningOutput Plan(const PlanningInput& input, std::uint64_t seed = 1) const {
    const std::unique_ptr<ViewpointPlanner> planner = MakePlanner(ConfigOf(GetParam()));
    Rng rng(seed);
    return planner->Plan(input, rng);
  }
};

TEST_P(PlannerConformanceTest, NameIsTheConfigType) {
  EXPECT_EQ(MakePlanner(ConfigOf(GetParam()))->name(), PlannerTypeName(GetParam()));
}

TEST_P(PlannerConformanceTest, FindsCandidatesOnTheSyntheticScene) {
  const PlanningOutput out = Plan(SceneInput(SyntheticScene()));
  ASSERT_FALSE(out.ranked.empty()) << out.note;
  EXPECT_NE(out.branch, Branch::kNone);
  EXPECT_GE(out.kept, static_cast<int>(out.ranked.size())) << out.note;
  EXPECT_GE(out.sampled, out.kept) << out.note;
  EXPECT_FALSE(out.note.empty());
}

TEST_P(PlannerConformanceTest, CandidatesAreInTheWorkspaceAndReachable) {
  PlanningInput input = SceneInput(SyntheticScene());
  // Precondition: without the reachability check, some candidates lie in the excluded half-space.
  input.reachable = [](const Pose&) { return true; };
  const PlanningOutput unfiltered = Plan(input);
  ASSERT_TRUE(std::any_of(unfiltered.ranked.begin(), unfiltered.ranked.end(),
                          [](const Viewpoint& vp) { return vp.origin_W.y() >= kReachY; }))
      << "the test half-space excludes nothing: " << unfiltered.note;

  input.reachable = ReachableHalfSpace;
  const PlanningOutput out = Plan(input);
  ASSERT_FALSE(out.ranked.empty()) << out.note;
  for (const Viewpoint& vp : out.ranked) {
    EXPECT_TRUE(input.workspace_W.contains(vp.origin_W)) << vp.origin_W.transpose();
    EXPECT_TRUE(ReachableHalfSpace(vp.T_W_C))
        << "unreachable candidate " << vp.origin_W.transpose();
  }
}

TEST_P(PlannerConformanceTest, ViewpointsAreConsistentPoses) {
  const PlanningOutput out = Plan(SceneInput(SyntheticScene()));
  for (const Viewpoint& vp : out.ranked) {
    ASSERT_TRUE(vp.origin_W.allFinite() && vp.target_W.allFinite());
    EXPECT_NEAR(vp.direction_W.norm(), 1.0, 1e-9);
    EXPECT_NEAR((vp.T_W_C.translation() - vp.origin_W).norm(), 0.0, 1e-12);
    EXPECT_NEAR((vp.T_W_C.linear().col(2) - vp.direction_W).norm(), 0.0, 1e-9);
    EXPECT_TRUE(vp.T_W_C.linear().isUnitary(1e-9));
    EXPECT_NEAR(vp.T_W_C.linear().determinant(), 1.0, 1e-9);
  }
}

TEST_P(PlannerConformanceTest, GainsAreFiniteAndUtilitiesFollowFromThem) {
  const PlanningInput input = SceneInput(SyntheticScene());
  const PlannerConfig config = ConfigOf(GetParam());
  const PlanningOutput out = Plan(input);
  ASSERT_FALSE(out.ranked.empty()) << out.note;
  const Eigen::Vector3d camera_W = input.T_W_camera.translation();
  for (const Viewpoint& vp : out.ranked) {
    ASSERT_TRUE(std::isfinite(vp.gain) && std::isfinite(vp.utility) && std::isfinite(vp.vpd));
    if (out.branch != Branch::kTargeted) {
      EXPECT_GE(vp.gain, 0.0) << "ray gains are fractions of cells";
      EXPECT_LE(vp.gain, 1.0);
    }
    if (UsesVpd(GetParam())) {
      EXPECT_GE(vp.vpd, config.vpd.min_vpd);
      EXPECT_LE(vp.vpd, 1.0);
    } else {
      EXPECT_EQ(vp.vpd, 1.0) << "no VpD in plain RVP";
    }
    EXPECT_DOUBLE_EQ(vp.utility, Utility(vp.gain, vp.origin_W, camera_W, config.alpha));
  }
}

TEST_P(PlannerConformanceTest, RankedByUtilityDescending) {
  const PlanningOutput out = Plan(SceneInput(SyntheticScene()));
  ASSERT_GT(out.ranked.size(), 1u) << out.note;
  for (size_t i = 1; i < out.ranked.size(); ++i) {
    EXPECT_GE(out.ranked[i - 1].utility, out.ranked[i].utility) << "at rank " << i;
  }
}

TEST_P(PlannerConformanceTest, SameSeedGivesTheSameRankedList) {
  const PlanningInput input = SceneInput(SyntheticScene());
  const PlanningOutput a = Plan(input, 42);
  const PlanningOutput b = Plan(input, 42);
  EXPECT_EQ(a.branch, b.branch);
  EXPECT_EQ(a.sampled, b.sampled);
  EXPECT_EQ(a.kept, b.kept);
  EXPECT_EQ(a.note, b.note);
  ASSERT_EQ(a.ranked.size(), b.ranked.size());
  for (size_t i = 0; i < a.ranked.size(); ++i) {
    EXPECT_EQ(a.ranked[i].origin_W, b.ranked[i].origin_W) << "rank " << i;
    EXPECT_EQ(a.ranked[i].direction_W, b.ranked[i].direction_W) << "rank " << i;
    EXPECT_EQ(a.ranked[i].utility, b.ranked[i].utility) << "rank " << i;
  }
  const PlanningOutput other = Plan(input, 43);
  EXPECT_FALSE(!other.ranked.empty() && !a.ranked.empty() &&
               other.ranked[0].origin_W == a.ranked[0].origin_W)
      << "another seed should draw other candidates";
}

TEST_P(PlannerConformanceTest, VpdDropsACandidateIdenticalToAPastView) {
  PlanningInput input = SceneInput(SyntheticScene());
  const PlanningOutput first = Plan(input, 5);
  ASSERT_FALSE(first.ranked.empty()) << first.note;
  const Viewpoint best = first.ranked.front();
  input.past = {best};
  // The same seed draws the same samples again, the best one included.
  const PlanningOutput again = Plan(input, 5);
  const bool returned_again =
      std::any_of(again.ranked.begin(), again.ranked.end(), [&](const Viewpoint& vp) {
        return vp.origin_W == best.origin_W && vp.direction_W == best.direction_W;
      });
  if (UsesVpd(GetParam())) {
    EXPECT_FALSE(returned_again) << "VpD 0 against the past view is below min_vpd";
    const PlannerConfig config = ConfigOf(GetParam());
    for (const Viewpoint& vp : again.ranked) {
      EXPECT_DOUBLE_EQ(vp.vpd, MinDissimilarity(vp, input.past, config.vpd));
    }
  } else {
    EXPECT_TRUE(returned_again) << "plain RVP ignores the past views";
  }
}

TEST_P(PlannerConformanceTest, VpdCountsWhatItCheckedAndDropped) {
  PlanningInput input = SceneInput(SyntheticScene());
  const PlanningOutput first = Plan(input, 5);
  ASSERT_FALSE(first.ranked.empty()) << first.note;
  EXPECT_EQ(first.vpd_dropped, 0) << "without past views VpD is 1 for every candidate";
  input.past = {first.ranked.front()};
  const PlanningOutput again = Plan(input, 5);
  if (!UsesVpd(GetParam())) {
    EXPECT_EQ(again.vpd_checked, 0) << "plain RVP applies no VpD";
    EXPECT_EQ(again.vpd_dropped, 0);
    return;
  }
  // The same draws reach the filter (NBV-SC may evaluate its exploration list on top).
  EXPECT_GE(again.vpd_checked, first.vpd_checked) << again.note;
  EXPECT_LE(again.vpd_checked, again.sampled) << again.note;
  EXPECT_GE(again.vpd_dropped, 1) << "the repeated best view is dropped: " << again.note;
  // Every candidate either was dropped by VpD or went on to reachability and the gain.
  EXPECT_GE(again.vpd_checked - again.vpd_dropped, again.kept) << again.note;
}

TEST_P(PlannerConformanceTest, EmptyMapWithoutShapesGivesAnEmptyList) {
  const mapping::OccupancyMap empty_map;
  PlanningInput input = SceneInput(SyntheticScene());
  input.map = &empty_map;
  input.shapes = nullptr;
  const PlanningOutput out = Plan(input);
  EXPECT_TRUE(out.ranked.empty());
  EXPECT_EQ(out.branch, Branch::kNone);
  EXPECT_EQ(out.kept, 0);
  EXPECT_FALSE(out.note.empty());
  const std::vector<completion::TrackedShape> no_shapes;
  input.shapes = &no_shapes;
  EXPECT_TRUE(Plan(input).ranked.empty());
}

TEST_P(PlannerConformanceTest, ShapesOnAnEmptyMapGiveAnEmptyList) {
  // Every missing point is unknown, but no cell is free: no target of any kind.
  const mapping::OccupancyMap empty_map;
  PlanningInput input = SceneInput(SyntheticScene());
  input.map = &empty_map;
  const PlanningOutput out = Plan(input);
  EXPECT_TRUE(out.ranked.empty());
  EXPECT_EQ(out.branch, Branch::kNone);
}

TEST_P(PlannerConformanceTest, NothingReachableGivesAnEmptyList) {
  PlanningInput input = SceneInput(SyntheticScene());
  int calls = 0;
  input.reachable = [&calls](const Pose&) {
    ++calls;
    return false;
  };
  const PlanningOutput out = Plan(input);
  EXPECT_TRUE(out.ranked.empty());
  EXPECT_EQ(out.branch, Branch::kNone);
  EXPECT_EQ(out.kept, 0);
  EXPECT_GT(calls, 0);
  EXPECT_LE(calls, out.sampled) << "at most one reachability check per sampled candidate";
}

TEST_P(PlannerConformanceTest, MapWithoutShapesStillExplores) {
  PlanningInput input = SceneInput(SyntheticScene());
  input.shapes = nullptr;
  const PlanningOutput out = Plan(input);
  ASSERT_FALSE(out.ranked.empty()) << out.note;
  EXPECT_NE(out.branch, Branch::kTargeted);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerConformanceTest,
                         ::testing::Values(PlannerType::kNbvsc, PlannerType::kRvp,
                                           PlannerType::kRvpVpd),
                         [](const ::testing::TestParamInfo<PlannerType>& info) {
                           return std::string(PlannerTypeName(info.param));
                         });

// --- Planner-specific behaviour on the same scene ---

TEST(NbvscPlannerTest, TargetedCandidatesScoreTheMissingSurfaceOfAShapeAboveTheThreshold) {
  const Scene& scene = SyntheticScene();
  const PlannerConfig config = ConfigOf(PlannerType::kNbvsc);
  Rng rng(3);
  const PlanningOutput out = MakePlanner(config)->Plan(SceneInput(scene), rng);
  ASSERT_EQ(out.branch, Branch::kTargeted) << out.note;
  for (const Viewpoint& vp : out.ranked) {
    EXPECT_GT(vp.utility, config.nbvsc.min_utility);
    bool matches_a_shape = false;
    for (const completion::TrackedShape& shape : scene.shapes) {
      const double gain =
          MissingSurfaceGain(shape.missing.num_missing, config.nbvsc.n_min, vp.direction_W,
                             shape.missing.complete_center_W, shape.missing.missing_centroid_W);
      const Eigen::Vector3d to_center = shape.missing.complete_center_W - vp.target_W;
      matches_a_shape =
          matches_a_shape || (std::abs(gain * vp.vpd - vp.gain) < 1e-12 &&
                              (to_center.normalized() - vp.direction_W).norm() < 1e-9);
    }
    EXPECT_TRUE(matches_a_shape) << "IG_missing * VpD of the shape it looks at";
  }
}

TEST(NbvscPlannerTest, FallsBackToExplorationWhenNoTargetedCandidateQualifies) {
  PlannerConfig config = ConfigOf(PlannerType::kNbvsc);
  config.nbvsc.min_utility = 1e6;
  Rng rng(3);
  const PlanningOutput out = MakePlanner(config)->Plan(SceneInput(SyntheticScene()), rng);
  EXPECT_EQ(out.branch, Branch::kExploration) << out.note;
  EXPECT_FALSE(out.ranked.empty());
  EXPECT_GT(out.sampled, config.nbvsc.targeted.num_samples) << "both lists were drawn";
}

// Both RVP variants switch lists on the best ROI utility; each list scores with its own gain.
class RvpListTest : public ::testing::TestWithParam<PlannerType> {};

TEST_P(RvpListTest, UsesTheRoiListWhenItsBestUtilityIsAboveTheThreshold) {
  const Scene& scene = SyntheticScene();
  PlannerConfig config = ConfigOf(GetParam());
  config.rvp.roi_min_best_utility = -10.0;
  Rng rng(3);
  const PlanningInput input = SceneInput(scene);
  const PlanningOutput out = MakePlanner(config)->Plan(input, rng);
  ASSERT_EQ(out.branch, Branch::kRoi) << out.note;
  ASSERT_FALSE(out.ranked.empty());
  const std::vector<mapping::CellKey> targets = RoiContourTargets(scene.map, input.sampling_box_W);
  for (const Viewpoint& vp : out.ranked) {
    const std::optional<mapping::CellKey> key = scene.map.KeyOf(vp.target_W);
    ASSERT_TRUE(key.has_value());
    EXPECT_TRUE(std::binary_search(targets.begin(), targets.end(), *key))
        << "an ROI-contour target";
    EXPECT_NEAR(vp.gain, RoiVicinityGain(scene.map, vp.origin_W, vp.target_W) * vp.vpd, 1e-12);
  }
}

TEST_P(RvpListTest, UsesTheExplorationListWhenTheRoiListIsNotGoodEnough) {
  const Scene& scene = SyntheticScene();
  PlannerConfig config = ConfigOf(GetParam());
  config.rvp.roi_min_best_utility = 1e6;
  Rng rng(3);
  const PlanningInput input = SceneInput(scene);
  const PlanningOutput out = MakePlanner(config)->Plan(input, rng);
  ASSERT_EQ(out.branch, Branch::kExploration) << out.note;
  ASSERT_FALSE(out.ranked.empty());
  EXPECT_GT(out.sampled, config.rvp.roi.num_samples) << "both lists were drawn";
  const std::vector<mapping::CellKey> targets = ContourTargets(scene.map, input.sampling_box_W);
  for (const Viewpoint& vp : out.ranked) {
    const std::optional<mapping::CellKey> key = scene.map.KeyOf(vp.target_W);
    ASSERT_TRUE(key.has_value());
    EXPECT_TRUE(std::binary_search(targets.begin(), targets.end(), *key)) << "a contour target";
    EXPECT_NEAR(vp.gain, RoiVicinityGain(scene.map, vp.origin_W, vp.target_W) * vp.vpd, 1e-12)
        << "the baseline scores its exploration contours with the ROI-vicinity gain";
  }
}

TEST_P(RvpListTest, MultiRayExplorationGainIsASwitch) {
  const Scene& scene = SyntheticScene();
  PlannerConfig config = ConfigOf(GetParam());
  config.rvp.roi_min_best_utility = 1e6;
  config.rvp.exploration_gain = RvpExplorationGain::kMultiRay;
  Rng rng(3);
  const PlanningOutput out = MakePlanner(config)->Plan(SceneInput(scene), rng);
  ASSERT_EQ(out.branch, Branch::kExploration) << out.note;
  ASSERT_FALSE(out.ranked.empty());
  for (const Viewpoint& vp : out.ranked) {
    EXPECT_NEAR(vp.gain, MultiRayUnknownGain(scene.map, vp, config.ray_bundle) * vp.vpd, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(RvpVariants, RvpListTest,
                         ::testing::Values(PlannerType::kRvp, PlannerType::kRvpVpd),
                         [](const ::testing::TestParamInfo<PlannerType>& info) {
                           return std::string(PlannerTypeName(info.param));
                         });

// --- Config ---

TEST(PlannerConfigTest, DefaultsAreTheSpecValues) {
  const PlannerConfig config;
  EXPECT_EQ(config.type, PlannerType::kNbvsc);
  EXPECT_EQ(config.alpha, 0.2);
  EXPECT_EQ(config.exploration.num_samples, 100);
  EXPECT_EQ(config.rvp.roi.num_samples, 100);
  EXPECT_EQ(config.nbvsc.targeted.num_samples, 100);
  for (const SamplerConfig& s : {config.exploration, config.rvp.roi, config.nbvsc.targeted}) {
    EXPECT_EQ(s.min_distance_m, 0.3);
    EXPECT_EQ(s.max_distance_m, 0.5);
  }
  EXPECT_EQ(config.nbvsc.min_utility, 0.2);
  EXPECT_EQ(config.rvp.roi_min_best_utility, 0.2);
  EXPECT_EQ(config.nbvsc.n_min, 30);
  EXPECT_EQ(config.nbvsc.n_min, completion::MissingSurfaceConfig{}.min_missing);
}

TEST(PlannerConfigTest, TypeKeyAndNestedSettingsLoadFromYaml) {
  const auto config = config::LoadYamlString<PlannerConfig>(
      "type: rvp_vpd\nvpd: {min_vpd: 0.2}\nrvp: {roi: {num_samples: 50}}\n"
      "exploration: {max_distance_m: 0.6}\n");
  EXPECT_EQ(config.type, PlannerType::kRvpVpd);
  EXPECT_EQ(config.vpd.min_vpd, 0.2);
  EXPECT_EQ(config.rvp.roi.num_samples, 50);
  EXPECT_EQ(config.exploration.max_distance_m, 0.6);
  EXPECT_EQ(config.exploration.min_distance_m, 0.3) << "absent keys keep their defaults";
  EXPECT_EQ(MakePlanner(config)->name(), "rvp_vpd");
  const auto again = config::LoadYamlString<PlannerConfig>(config::ToYaml(config));
  EXPECT_EQ(config::ToYaml(again), config::ToYaml(config));
}

TEST(PlannerConfigTest, BadTypeAndInvertedDistancesAreRejected) {
  EXPECT_THROW(config::LoadYamlString<PlannerConfig>("type: nbv"), InputError);
  EXPECT_THROW(config::LoadYamlString<PlannerConfig>(
                   "exploration: {min_distance_m: 0.5, max_distance_m: 0.3}"),
               InputError);
}

}  // namespace
}  // namespace nbv::planning
