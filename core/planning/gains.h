#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/mapping/occupancy_map.h"
#include "core/planning/viewpoint.h"

namespace nbv::planning {

// The bundle of rays of the multi-ray exploration gain, inside the camera frustum.
struct RayBundleConfig {
  int rays_horizontal = 8;
  int rays_vertical = 6;
  double hfov_rad = 1.3962634015954636;  // 80 deg; the vertical FOV follows the camera's 4:3
  double vfov_rad = 1.1234063716403482;  // 2 atan(tan(40 deg) * 3/4)
  double max_range_m = 3.0;              // the sensor range

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("rays_horizontal", &rays_horizontal, config::Range::Closed(1, 1000));
    a->Visit("rays_vertical", &rays_vertical, config::Range::Closed(1, 1000));
    a->Visit("hfov_rad", &hfov_rad, config::Range::Closed(0.01, 3.1));
    a->Visit("vfov_rad", &vfov_rad, config::Range::Closed(0.01, 3.1));
    a->Visit("max_range_m", &max_range_m, config::Range::Positive());
  }
};

// The unit directions of the bundle's rays in the optical frame (z forward, x right, y down): the
// centres of a rays_horizontal x rays_vertical grid of equal cells on the image plane z = 1 that
// spans [-tan(hfov/2), tan(hfov/2)] x [-tan(vfov/2), tan(vfov/2)], normalised. Row by row from
// the top left (-x, -y), x fastest. With the defaults this is RVP's 8 x 6 pattern (spacing
// 2 tan(40 deg) / 8 on both axes); a 1 x 1 bundle is the optical axis.
std::vector<Eigen::Vector3d> RayBundleDirections_C(const RayBundleConfig& config);

// IG_exp: the mean over the bundle's rays of n_unknown / n_all. Ray r runs from
// viewpoint.origin_W to origin_W + max_range_m * R_W_C * d_r (d_r of RayBundleDirections_C, R_W_C
// the rotation of viewpoint.T_W_C; its translation is not used). Its cells are OccupancyMap::
// RayKeys(origin, end) (the origin's cell included, the end's cell excluded), walked in order
// up to and including the first blocking cell (OccupancyMap::IsBlocking); n_all counts the
// cells walked, n_unknown those of them in state kUnknown (the blocking cell never is). A ray
// of no cells (origin and end in one cell, or outside the map) contributes 0 to the mean.
// In [0, 1]. Cost ~ (48 rays x cells per ray) octree searches, none for cells outside the
// observed bounds of the map.
double MultiRayUnknownGain(const mapping::OccupancyMap& map, const Viewpoint& viewpoint,
                           const RayBundleConfig& config);

// RVP's ROI-vicinity gain: one ray, the cells of OccupancyMap::RayKeys(origin_W, target_W) (the
// target's cell excluded), walked as in MultiRayUnknownGain up to and including the first
// blocking cell. Each unknown cell walked weighs 0.5 + 0.5 v, v = map.InflatedRoi(cell); the sum
// is divided by the number of cells walked (the blocking one included, the cells beyond it not:
// RVP divides by the whole ray's length). In [0, 1]; 0 for a ray of no cells.
double RoiVicinityGain(const mapping::OccupancyMap& map, const Eigen::Vector3d& origin_W,
                       const Eigen::Vector3d& target_W);

// NBV-SC's IG_missing without the VpD factor: (n_missing / n_min) * (dir_vp . dir_optimal), with
// dir_optimal = (c_complete - c_missing) / |.| and direction_W = dir_vp (unit). May be negative
// (facing away) and exceeds 1 in magnitude when n_missing > n_min (a shape is planned for only
// when n_missing >= n_min). 0 when c_complete == c_missing. n_min > 0, n_missing >= 0 (NBV_CHECK).
double MissingSurfaceGain(int n_missing, int n_min, const Eigen::Vector3d& direction_W,
                          const Eigen::Vector3d& complete_center_W,
                          const Eigen::Vector3d& missing_centroid_W);

// U = IG - alpha * |p_vp - p_cam|.
double Utility(double gain, const Eigen::Vector3d& origin_W, const Eigen::Vector3d& camera_W,
               double alpha);

}  // namespace nbv::planning
