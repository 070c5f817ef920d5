#include "core/mapping/tsdf_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/common/rng.h"
#include "core/config/yaml_archive.h"

namespace nbv::mapping {
namespace {

constexpr double kVoxelM = 0.004;        // TsdfConfig's default voxel
constexpr double kRadiusM = 0.04;        // a pepper-sized sphere
constexpr double kViewDistanceM = 0.45;  // camera centre to sphere centre
const Eigen::Vector3d kCenter_W(0.5, 0.2, 0.4);
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The visible surface of a sphere seen from origin_W, noise-free: rays on a square grid of
// directions around the line of sight (spacing_m apart at the distance of the centre, ~1 mm like
// a 640 px camera at 0.45 m), each intersected with the sphere analytically; rays that miss give
// no point. Grazing rays near the silhouette are kept, as a depth camera would see them.
std::vector<Eigen::Vector3d> SphereView(const Eigen::Vector3d& center_W, double radius_m,
                                        const Eigen::Vector3d& origin_W, double spacing_m = 0.001) {
  const Eigen::Vector3d oc = origin_W - center_W;
  const double distance = oc.norm();
  const Eigen::Vector3d axis = -oc / distance;
  const Eigen::Vector3d helper =
      std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  const Eigen::Vector3d w = axis.cross(u);
  const double step = spacing_m / distance;
  const double half_extent = radius_m / std::sqrt(distance * distance - radius_m * radius_m);
  const int n = static_cast<int>(std::ceil(half_extent / step));
  std::vector<Eigen::Vector3d> points_W;
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector3d dir = (axis + i * step * u + j * step * w).normalized();
      // |o + s dir - c|^2 = r^2, nearer root.
      const double b = dir.dot(oc);
      const double disc = b * b - (oc.squaredNorm() - radius_m * radius_m);
      if (disc < 0.0) continue;
      points_W.push_back(origin_W + (-b - std::sqrt(disc)) * dir);
    }
  }
  return points_W;
}

// 14 camera centres around center_W: the 6 axis directions and the 8 cube diagonals.
std::vector<Eigen::Vector3d> OriginsAround(const Eigen::Vector3d& center_W) {
  std::vector<Eigen::Vector3d> origins_W;
  for (int k = 0; k < 3; ++k) {
    for (int s : {-1, 1}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = s;
      origins_W.push_back(center_W + kViewDistanceM * d);
    }
  }
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      for (int sz : {-1, 1}) {
        origins_W.push_back(center_W + kViewDistanceM * Eigen::Vector3d(sx, sy, sz).normalized());
      }
    }
  }
  return origins_W;
}

// Only the camera centre matters to the TSDF; the orientation is arbitrary.
Pose CameraAt(const Eigen::Vector3d& origin_W) {
  return MakePose(origin_W, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())));
}

TsdfMap SphereMap(const Eigen::Vector3d& center_W, const std::vector<Eigen::Vector3d>& origins_W,
                  const TsdfConfig& config = {}) {
  TsdfMap map(config);
  for (const Eigen::Vector3d& o_W : origins_W) {
    map.Integrate(SphereView(center_W, kRadiusM, o_W), CameraAt(o_W));
  }
  return map;
}

double SignedDistance(const Eigen::Vector3d& p_W, const Eigen::Vector3d& center_W) {
  return (p_W - center_W).norm() - kRadiusM;
}

// Every observed voxel is finite, within the truncation band and has weight in (0, max].
void ExpectMapFinite(const TsdfMap& map) {
  const double truncation = map.config().truncation_m();
  for (const ObservedTsdfVoxel& v : map.ObservedVoxels()) {
    ASSERT_TRUE(std::isfinite(v.voxel.distance_m) && std::isfinite(v.voxel.weight))
        << "voxel at " << v.center_W.transpose() << " holds " << v.voxel.distance_m << " / "
        << v.voxel.weight;
    EXPECT_LE(std::abs(v.voxel.distance_m), truncation + 1e-7) << "at " << v.center_W.transpose();
    EXPECT_GT(v.voxel.weight, 0.0f);
    EXPECT_LE(v.voxel.weight, map.config().max_weight);
  }
  for (const Eigen::Vector3d& p_W : map.ExtractSurface().points) {
    ASSERT_TRUE(p_W.allFinite()) << "surface point " << p_W.transpose();
  }
}

// Bit-level equality of two maps' observed voxels.
bool SameVoxels(const TsdfMap& a, const TsdfMap& b) {
  const std::vector<ObservedTsdfVoxel> va = a.ObservedVoxels();
  const std::vector<ObservedTsdfVoxel> vb = b.ObservedVoxels();
  if (va.size() != vb.size()) return false;
  for (size_t i = 0; i < va.size(); ++i) {
    if (va[i].center_W != vb[i].center_W ||
        std::memcmp(&va[i].voxel, &vb[i].voxel, sizeof(TsdfVoxel)) != 0) {
      return false;
    }
  }
  return true;
}

// --- Accuracy against the analytic sphere -------------------------------------------------------

TEST(TsdfMapSphereTest, MultiViewDistancesWithinOneVoxelOfTrueSignedDistance) {
  const TsdfMap map = SphereMap(kCenter_W, OriginsAround(kCenter_W));
  const double truncation = map.config().truncation_m();
  size_t num_in_band = 0;
  double max_error = 0.0;
  for (const ObservedTsdfVoxel& v : map.ObservedVoxels()) {
    const double truth = SignedDistance(v.center_W, kCenter_W);
    if (std::abs(truth) > truncation) continue;
    ++num_in_band;
    const double error = std::abs(v.voxel.distance_m - truth);
    max_error = std::max(max_error, error);
    EXPECT_LE(error, kVoxelM) << "voxel at " << v.center_W.transpose() << ": tsdf "
                              << v.voxel.distance_m << ", true signed distance " << truth;
  }
  // The band of a sphere of 4 cm at 4 mm voxels, +-3.5 voxels, holds ~9000 voxels.
  EXPECT_GT(num_in_band, 7000u) << "the views should observe the whole band";
  RecordProperty("max_error_mm", std::to_string(max_error * 1e3));  // 3.6 mm when written
}

TEST(TsdfMapSphereTest, SurfacePointsLieOnTheSphere) {
  const PointCloud surface_W = SphereMap(kCenter_W, OriginsAround(kCenter_W)).ExtractSurface();
  ASSERT_GT(surface_W.size(), 1000u) << "a 4 cm sphere crosses ~1900 voxel edges";
  double sum_error = 0.0;
  for (const Eigen::Vector3d& p_W : surface_W.points) {
    const double error = std::abs(SignedDistance(p_W, kCenter_W));
    sum_error += error;
    EXPECT_LE(error, kVoxelM) << "surface point " << p_W.transpose() << " is " << error * 1e3
                              << " mm off the sphere";
  }
  const double mean_error = sum_error / static_cast<double>(surface_W.size());
  RecordProperty("mean_error_mm", std::to_string(mean_error * 1e3));  // 0.25 mm when written
  EXPECT_LT(mean_error, 0.5e-3) << "interpolated zero crossings should be sub-voxel accurate";
}

TEST(TsdfMapSphereTest, SurfaceNormalsPointOutwardAlongTheRadius) {
  const PointCloud surface_W = SphereMap(kCenter_W, OriginsAround(kCenter_W)).ExtractSurface();
  ASSERT_EQ(surface_W.normals.size(), surface_W.size()) << "one normal per surface point";
  double max_angle = 0.0;
  double sum_angle = 0.0;
  for (size_t i = 0; i < surface_W.size(); ++i) {
    const Eigen::Vector3d& n = surface_W.normals[i];
    ASSERT_NEAR(n.norm(), 1.0, 1e-9)
        << "normal " << i << " is not a unit vector: " << n.transpose();
    const Eigen::Vector3d radial = (surface_W.points[i] - kCenter_W).normalized();
    const double angle = std::acos(std::clamp(n.dot(radial), -1.0, 1.0));
    max_angle = std::max(max_angle, angle);
    sum_angle += angle;
    EXPECT_LT(angle, 12.0 * kPi / 180.0)
        << "normal at " << surface_W.points[i].transpose() << " is " << angle * 180.0 / kPi
        << " degrees off the outward radius";
  }
  const double mean_angle = sum_angle / static_cast<double>(surface_W.size());
  RecordProperty("max_angle_deg", std::to_string(max_angle * 180.0 / kPi));  // 7.6 when written
  EXPECT_LT(mean_angle, 5.0 * kPi / 180.0)
      << "the distance-field gradient should follow the radius";
}

TEST(TsdfMapSphereTest, MultiViewSurfaceCoversEveryDirection) {
  const PointCloud surface_W = SphereMap(kCenter_W, OriginsAround(kCenter_W)).ExtractSurface();
  // Points within 30 degrees of each of the 14 view directions.
  for (const Eigen::Vector3d& o_W : OriginsAround(kCenter_W)) {
    const Eigen::Vector3d towards = (o_W - kCenter_W).normalized();
    const auto count =
        std::count_if(surface_W.points.begin(), surface_W.points.end(), [&](const auto& p_W) {
          return (p_W - kCenter_W).normalized().dot(towards) > std::cos(30.0 * kPi / 180.0);
        });
    // A 30-degree cap is 6.7% of the sphere: ~125 of ~1900 points.
    EXPECT_GT(count, 60) << "too few surface points facing " << towards.transpose();
  }
}

TEST(TsdfMapSphereTest, SingleViewGivesOnlyTheFrontHalf) {
  const Eigen::Vector3d o_W = kCenter_W + kViewDistanceM * Eigen::Vector3d::UnitX();
  const TsdfMap map = SphereMap(kCenter_W, {o_W});
  const PointCloud surface_W = map.ExtractSurface();
  ASSERT_GT(surface_W.size(), 300u);
  for (const Eigen::Vector3d& p_W : surface_W.points) {
    EXPECT_GT(p_W.x() - kCenter_W.x(), -kVoxelM)
        << "surface point " << p_W.transpose() << " is on the side the camera cannot see";
    EXPECT_LE(std::abs(SignedDistance(p_W, kCenter_W)), kVoxelM) << p_W.transpose();
  }
  EXPECT_TRUE(map.Voxel(kCenter_W + kRadiusM * Eigen::Vector3d::UnitX()).has_value())
      << "the near pole was seen";
  EXPECT_FALSE(map.Voxel(kCenter_W - kRadiusM * Eigen::Vector3d::UnitX()).has_value())
      << "the far pole cannot have been seen";
}

TEST(TsdfMapSphereTest, NoisyViewsStayFiniteAndAccurate) {
  Rng rng(7);
  TsdfMap map;
  for (const Eigen::Vector3d& o_W : OriginsAround(kCenter_W)) {
    std::vector<Eigen::Vector3d> points_W = SphereView(kCenter_W, kRadiusM, o_W);
    // The sensor model's Gaussian depth noise (0.3% relative + 1 mm) along each ray.
    for (Eigen::Vector3d& p_W : points_W) {
      const Eigen::Vector3d ray = p_W - o_W;
      const double range = ray.norm();
      p_W = o_W + ray * (1.0 + rng.Normal(0.0, 0.003) + rng.Normal(0.0, 0.001) / range);
    }
    map.Integrate(points_W, CameraAt(o_W));
  }
  ExpectMapFinite(map);
  const PointCloud surface_W = map.ExtractSurface();
  ASSERT_GT(surface_W.size(), 1000u);
  double sum_error = 0.0;
  for (const Eigen::Vector3d& p_W : surface_W.points) {
    sum_error += std::abs(SignedDistance(p_W, kCenter_W));
  }
  const double mean_error = sum_error / static_cast<double>(surface_W.size());
  RecordProperty("noisy_mean_error_mm", std::to_string(mean_error * 1e3));
  EXPECT_LT(mean_error, 1e-3) << "averaging ~20 points per voxel should beat the 1.7 mm noise";
}

// --- Blocks and indexing ------------------------------------------------------------------------

TEST(TsdfMapBlockTest, SphereAcrossTheOriginUsesNegativeBlocks) {
  const Eigen::Vector3d center_W(0.001, -0.002, 0.003);
  const TsdfMap map = SphereMap(center_W, OriginsAround(center_W));
  using Index = Eigen::Matrix<std::int64_t, 3, 1>;
  const std::vector<Index> blocks = map.BlockIndices();
  ASSERT_EQ(blocks.size(), 8u) << "the sphere straddles all three coordinate planes";
  EXPECT_EQ(blocks.front(), Index(-1, -1, -1));
  EXPECT_EQ(blocks.back(), Index(0, 0, 0));
  for (const ObservedTsdfVoxel& v : map.ObservedVoxels()) {
    const double truth = SignedDistance(v.center_W, center_W);
    if (std::abs(truth) > map.config().truncation_m()) continue;
    EXPECT_LE(std::abs(v.voxel.distance_m - truth), kVoxelM) << "at " << v.center_W.transpose();
  }
  const PointCloud surface_W = map.ExtractSurface();
  ASSERT_GT(surface_W.size(), 1000u);
  for (const Eigen::Vector3d& p_W : surface_W.points) {
    EXPECT_LE(std::abs(SignedDistance(p_W, center_W)), kVoxelM) << p_W.transpose();
  }
  // Points just inside and outside the surface on the negative side read back with their sign.
  const Eigen::Vector3d down(-1.0, -1.0, -1.0);
  const auto inside = map.Voxel(center_W + (kRadiusM - 2 * kVoxelM) * down.normalized());
  const auto outside = map.Voxel(center_W + (kRadiusM + 2 * kVoxelM) * down.normalized());
  ASSERT_TRUE(inside.has_value() && outside.has_value());
  EXPECT_LT(inside->distance_m, 0.0f);
  EXPECT_GT(outside->distance_m, 0.0f);
}

// Small blocks put many block faces through the band (5); blocks wider than 64 voxels (66, 128)
// put the sphere across a block face at other places than the default's.
TEST(TsdfMapBlockTest, BlockSizeDoesNotChangeTheMap) {
  const std::vector<Eigen::Vector3d> origins_W = OriginsAround(kCenter_W);
  const TsdfMap reference = SphereMap(kCenter_W, origins_W);
  const auto sorted = [](std::vector<Eigen::Vector3d> points) {
    std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
      return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
    });
    return points;
  };
  const std::vector<Eigen::Vector3d> a = sorted(reference.ExtractSurface().points);
  for (const int size : {5, 66, 128}) {
    SCOPED_TRACE("block_size_voxels " + std::to_string(size));
    TsdfConfig config;
    config.block_size_voxels = size;
    const TsdfMap map = SphereMap(kCenter_W, origins_W, config);
    if (size == 5) {
      EXPECT_GT(map.NumBlocks(), 50u);
    }
    EXPECT_EQ(map.NumObservedVoxels(), reference.NumObservedVoxels());
    const std::vector<Eigen::Vector3d> b = sorted(map.ExtractSurface().points);
    ASSERT_EQ(a.size(), b.size()) << "zero crossings across block faces were lost or doubled";
    EXPECT_TRUE(a == b) << "the same voxels must give the same surface whatever the block size";
  }
}

TEST(TsdfMapBlockTest, BlocksAreAllocatedOnFirstTouchAndCounted) {
  TsdfMap map;
  EXPECT_EQ(map.NumBlocks(), 0u);
  EXPECT_EQ(map.MemoryBytes(), 0u);
  const Eigen::Vector3d o_W = kCenter_W + kViewDistanceM * Eigen::Vector3d::UnitX();
  const TsdfIntegrationSummary summary =
      map.Integrate(SphereView(kCenter_W, kRadiusM, o_W), CameraAt(o_W));
  // The front of the sphere spans x in [0.46, 0.54] (blocks 1, 2 at 25.6 cm), one block in y, z.
  EXPECT_EQ(map.NumBlocks(), 2u);
  EXPECT_EQ(summary.num_blocks_allocated, 2u);
  // Each block: a table of 64 x 64 row pointers, and its written rows (64 voxels of 8 bytes each)
  // in chunks of 32 rows; a written row holds at least one observed voxel.
  EXPECT_EQ(sizeof(TsdfVoxel), 8u);
  const size_t tables = 2 * 64 * 64 * sizeof(TsdfVoxel*);
  const size_t chunk = 32 * 64 * sizeof(TsdfVoxel);
  EXPECT_GE(map.MemoryBytes(), tables + 2 * chunk) << "each block holds at least one chunk";
  EXPECT_LE(map.MemoryBytes(), tables + (map.NumObservedVoxels() / 32 + 2) * chunk)
      << "more rows than observed voxels";
  EXPECT_LT(map.MemoryBytes(), 2u * 64 * 64 * 64 * sizeof(TsdfVoxel) / 4)
      << "a sphere's band should touch a small part of the rows of its two blocks";
}

TEST(TsdfMapBlockTest, VoxelQueryReportsUnobservedAsEmpty) {
  const TsdfMap map = SphereMap(kCenter_W, OriginsAround(kCenter_W));
  EXPECT_FALSE(map.Voxel(kCenter_W).has_value()) << "the centre is deeper than the truncation";
  EXPECT_FALSE(map.Voxel(Eigen::Vector3d(5.0, 5.0, 5.0)).has_value()) << "no block there";
  EXPECT_FALSE(map.Voxel(Eigen::Vector3d(kNaN, 0.0, 0.0)).has_value());
  EXPECT_TRUE(map.Voxel(kCenter_W + Eigen::Vector3d(0.0, 0.0, kRadiusM)).has_value());
}

// --- Integration rules on hand-built rays -------------------------------------------------------

// A ray along +x through voxel centres: camera at the centre of voxel (0, 0, 0), surface point at
// 0.4 m + offset, so the voxel whose centre is 0.4 m ahead has projective distance = offset.
const Eigen::Vector3d kAxisOrigin_W(0.002, 0.002, 0.002);
Eigen::Vector3d AxisPoint(double range_m) {
  return kAxisOrigin_W + range_m * Eigen::Vector3d::UnitX();
}

TEST(TsdfMapIntegrationTest, WeightedRunningAverageOfProjectiveDistances) {
  TsdfMap map;
  map.Integrate({AxisPoint(0.4015)}, CameraAt(kAxisOrigin_W));
  map.Integrate({AxisPoint(0.3995)}, CameraAt(kAxisOrigin_W));
  const auto at_surface = map.Voxel(AxisPoint(0.4));
  ASSERT_TRUE(at_surface.has_value());
  EXPECT_NEAR(at_surface->distance_m, 0.5e-3, 1e-6) << "mean of +1.5 mm and -0.5 mm";
  EXPECT_EQ(at_surface->weight, 2.0f);
  const auto in_front = map.Voxel(AxisPoint(0.396));
  ASSERT_TRUE(in_front.has_value());
  EXPECT_NEAR(in_front->distance_m, 4.5e-3, 1e-6) << "mean of +5.5 mm and +3.5 mm";
}

TEST(TsdfMapIntegrationTest, DistancesAreTruncated) {
  TsdfMap map;
  map.Integrate({AxisPoint(0.4)}, CameraAt(kAxisOrigin_W));
  // Truncation 14 mm: voxels 12 mm in front and behind are in the band, 16 mm ones are not.
  ASSERT_TRUE(map.Voxel(AxisPoint(0.388)).has_value());
  EXPECT_NEAR(map.Voxel(AxisPoint(0.388))->distance_m, 0.012, 1e-6);
  ASSERT_TRUE(map.Voxel(AxisPoint(0.412)).has_value());
  EXPECT_NEAR(map.Voxel(AxisPoint(0.412))->distance_m, -0.012, 1e-6);
  EXPECT_FALSE(map.Voxel(AxisPoint(0.384)).has_value()) << "in front of the band";
  EXPECT_FALSE(map.Voxel(AxisPoint(0.416)).has_value()) << "behind the band";
  EXPECT_FALSE(map.Voxel(AxisPoint(0.2)).has_value()) << "free space is not carved";
  EXPECT_EQ(map.NumObservedVoxels(), 7u) << "the band is 7 voxels along an axis-aligned ray";
}

// A ray whose band ends inside a voxel that is still in it: range 402.5 mm, so the band ends at
// 416.5 mm, in the voxel centred 416 mm ahead (distance -13.5 mm, drop-off weight
// (14 - 13.5) / (14 - 4) = 0.05), and the voxel centred 388 mm ahead (+14.5 mm) is outside it.
TEST(TsdfMapIntegrationTest, TheVoxelHoldingTheBandsFarEndIsUpdated) {
  TsdfMap map;
  const TsdfIntegrationSummary summary =
      map.Integrate({AxisPoint(0.4025)}, CameraAt(kAxisOrigin_W));
  EXPECT_EQ(summary.num_voxel_updates, 7u) << "the voxels centred 392 to 416 mm ahead";
  EXPECT_EQ(map.NumObservedVoxels(), 7u);
  const auto last = map.Voxel(AxisPoint(0.416));
  ASSERT_TRUE(last.has_value()) << "the band's last voxel was not updated";
  EXPECT_NEAR(last->distance_m, -0.0135, 1e-6);
  EXPECT_NEAR(last->weight, 0.05f, 1e-6);
  const auto first = map.Voxel(AxisPoint(0.392));
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->distance_m, 0.0105, 1e-6);
  EXPECT_FALSE(map.Voxel(AxisPoint(0.388)).has_value()) << "14.5 mm in front: outside the band";
}

TEST(TsdfMapIntegrationTest, WeightDropsOffBehindTheSurface) {
  TsdfMap map;
  map.Integrate({AxisPoint(0.4)}, CameraAt(kAxisOrigin_W));
  // Up to one voxel behind: full weight; 8 mm behind: (14 - 8) / (14 - 4) = 0.6.
  EXPECT_EQ(map.Voxel(AxisPoint(0.404))->weight, 1.0f);
  EXPECT_NEAR(map.Voxel(AxisPoint(0.408))->weight, 0.6f, 1e-6);
  EXPECT_EQ(map.Voxel(AxisPoint(0.392))->weight, 1.0f) << "no drop-off in front";

  TsdfConfig no_dropoff;
  no_dropoff.weight_dropoff = false;
  TsdfMap flat(no_dropoff);
  flat.Integrate({AxisPoint(0.4)}, CameraAt(kAxisOrigin_W));
  EXPECT_EQ(flat.Voxel(AxisPoint(0.408))->weight, 1.0f);
}

TEST(TsdfMapIntegrationTest, WeightSaturatesAtMaxWeight) {
  TsdfConfig config;
  config.max_weight = 5.0;
  TsdfMap map(config);
  for (int i = 0; i < 20; ++i) {
    map.Integrate({AxisPoint(0.4 + (i % 2 == 0 ? 1e-3 : -1e-3))}, CameraAt(kAxisOrigin_W));
  }
  const auto voxel = map.Voxel(AxisPoint(0.4));
  ASSERT_TRUE(voxel.has_value());
  EXPECT_EQ(voxel->weight, 5.0f);
  EXPECT_LE(std::abs(voxel->distance_m), 1e-3f) << "still an average of +-1 mm";
  ExpectMapFinite(map);
}

TEST(TsdfMapIntegrationTest, SameInputGivesBitIdenticalMap) {
  const std::vector<Eigen::Vector3d> origins_W = OriginsAround(kCenter_W);
  const TsdfMap a = SphereMap(kCenter_W, origins_W);
  const TsdfMap b = SphereMap(kCenter_W, origins_W);
  EXPECT_TRUE(SameVoxels(a, b));
  EXPECT_TRUE(a.ExtractSurface().points == b.ExtractSurface().points)
      << "same points in the same order";
}

TEST(TsdfMapIntegrationTest, CopiesAreDeepAndMovesKeepTheContents) {
  const std::vector<Eigen::Vector3d> origins_W = OriginsAround(kCenter_W);
  const TsdfMap original = SphereMap(kCenter_W, origins_W);
  TsdfMap copy = original;
  EXPECT_TRUE(SameVoxels(original, copy));
  copy.Integrate({kCenter_W}, CameraAt(origins_W[0]));
  EXPECT_FALSE(SameVoxels(original, copy))
      << "integrating into the copy changed the original too: the copy shares storage";
  TsdfMap assigned;
  assigned = original;
  EXPECT_TRUE(SameVoxels(original, assigned)) << "copy assignment";

  TsdfMap moved = std::move(assigned);
  EXPECT_TRUE(SameVoxels(original, moved));
  EXPECT_EQ(moved.NumObservedVoxels(), original.NumObservedVoxels());
  EXPECT_TRUE(moved.ExtractSurface().points == original.ExtractSurface().points);
}

// --- Degenerate input ---------------------------------------------------------------------------

TEST(TsdfMapDegenerateTest, EmptyCloudIsANoOp) {
  TsdfMap map;
  const TsdfIntegrationSummary summary = map.Integrate({}, CameraAt(kAxisOrigin_W));
  EXPECT_EQ(summary.num_points_integrated, 0u);
  EXPECT_EQ(map.NumBlocks(), 0u);
  EXPECT_EQ(map.NumObservedVoxels(), 0u);
  EXPECT_TRUE(map.ExtractSurface().empty());
  EXPECT_TRUE(map.ObservedVoxels().empty());
}

TEST(TsdfMapDegenerateTest, SinglePointGivesAFiniteBandAndAFiniteSurface) {
  TsdfMap map;
  const Eigen::Vector3d o_W(0.1, -0.3, 1.2);
  const Eigen::Vector3d p_W(0.53, 0.21, 0.37);
  const TsdfIntegrationSummary summary = map.Integrate({p_W}, CameraAt(o_W));
  EXPECT_EQ(summary.num_points_integrated, 1u);
  EXPECT_GE(map.NumBlocks(), 1u);
  // An oblique ray crosses at most 3 voxels per voxel of length: 2 * 14 mm / 4 mm * 3 + 1.
  EXPECT_GT(map.NumObservedVoxels(), 0u);
  EXPECT_LE(map.NumObservedVoxels(), 22u);
  ExpectMapFinite(map);
  for (const Eigen::Vector3d& s_W : map.ExtractSurface().points) {
    EXPECT_LT((s_W - p_W).norm(), 2 * kVoxelM) << "a crossing far from the only point";
  }
}

TEST(TsdfMapDegenerateTest, NonFinitePointsAreSkipped) {
  const Eigen::Vector3d o_W = kCenter_W + kViewDistanceM * Eigen::Vector3d::UnitY();
  const std::vector<Eigen::Vector3d> clean_W = SphereView(kCenter_W, kRadiusM, o_W);
  std::vector<Eigen::Vector3d> dirty_W;
  for (size_t i = 0; i < clean_W.size(); ++i) {
    if (i % 100 == 0) {
      dirty_W.emplace_back(kNaN, 0.2, 0.4);
      dirty_W.emplace_back(0.5, kInf, 0.4);
      dirty_W.emplace_back(0.5, 0.2, -kInf);
      dirty_W.emplace_back(1e300, 1e300, 1e300);
    }
    dirty_W.push_back(clean_W[i]);
  }
  TsdfMap clean;
  TsdfMap dirty;
  clean.Integrate(clean_W, CameraAt(o_W));
  const TsdfIntegrationSummary summary = dirty.Integrate(dirty_W, CameraAt(o_W));
  EXPECT_EQ(summary.num_points_integrated, clean_W.size());
  EXPECT_EQ(summary.num_points_non_finite, dirty_W.size() - clean_W.size());
  EXPECT_TRUE(SameVoxels(clean, dirty)) << "skipped points must leave no trace";
  ExpectMapFinite(dirty);
}

TEST(TsdfMapDegenerateTest, PointsBeyondRangeOrAtTheCameraAreSkipped) {
  TsdfMap map;
  const TsdfIntegrationSummary summary =
      map.Integrate({AxisPoint(3.5), AxisPoint(100.0), kAxisOrigin_W}, CameraAt(kAxisOrigin_W));
  EXPECT_EQ(summary.num_points_out_of_range, 3u);
  EXPECT_EQ(summary.num_points_integrated, 0u);
  EXPECT_EQ(map.NumBlocks(), 0u) << "max_range_m = 3 m";
}

TEST(TsdfMapDegenerateTest, PointNearerThanTheTruncationStopsAtTheCamera) {
  TsdfMap map;
  const Eigen::Vector3d dir(0.6, -0.48, 0.64);  // unit
  map.Integrate({kAxisOrigin_W + 0.005 * dir}, CameraAt(kAxisOrigin_W));
  ExpectMapFinite(map);
  EXPECT_GT(map.NumObservedVoxels(), 0u);
  for (const ObservedTsdfVoxel& v : map.ObservedVoxels()) {
    EXPECT_GT((v.center_W - kAxisOrigin_W).dot(dir), -kVoxelM)
        << "voxel " << v.center_W.transpose() << " is behind the camera";
  }
}

TEST(TsdfMapDegenerateTest, NonFinitePoseIsANoOp) {
  TsdfMap map;
  Pose T_W_C = CameraAt(kAxisOrigin_W);
  T_W_C.translation().x() = kNaN;
  const TsdfIntegrationSummary summary = map.Integrate({AxisPoint(0.4)}, T_W_C);
  EXPECT_FALSE(summary.pose_valid);
  EXPECT_EQ(map.NumBlocks(), 0u);
}

// --- Config -------------------------------------------------------------------------------------

TEST(TsdfConfigTest, LoadsFromYamlAndRoundTrips) {
  const TsdfConfig config = config::LoadYamlString<TsdfConfig>(
      "voxel_size_m: 0.005\nblock_size_voxels: 32\ntruncation_voxels: 4\n");
  EXPECT_EQ(config.voxel_size_m, 0.005);
  EXPECT_EQ(config.block_size_voxels, 32);
  EXPECT_DOUBLE_EQ(config.truncation_m(), 0.02);
  EXPECT_EQ(config.max_range_m, 3.0) << "absent keys keep their defaults";
  const TsdfConfig again = config::LoadYamlString<TsdfConfig>(config::ToYaml(config));
  EXPECT_EQ(again.voxel_size_m, config.voxel_size_m);
  EXPECT_EQ(again.weight_dropoff, config.weight_dropoff);
  EXPECT_EQ(again.min_weight_for_surface, config.min_weight_for_surface);
}

TEST(TsdfConfigTest, RejectsZeroVoxelSize) {
  try {
    config::LoadYamlString<TsdfConfig>("voxel_size_m: 0\n", "tsdf.yaml");
    FAIL() << "voxel_size_m = 0 was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "tsdf.yaml:1:15: voxel_size_m = 0; violated: > 0");
  }
}

}  // namespace
}  // namespace nbv::mapping
