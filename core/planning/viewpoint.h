#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/pose.h"

namespace nbv::planning {

// A candidate camera view: origin p_vp and unit view direction dir_vp; T_W_C is the optical frame
// (z = direction) with the roll kept close to the current camera's.
struct Viewpoint {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();      // the cell or point it was aimed at
  Pose T_W_C = Pose::Identity();
  double gain = 0.0;     // information gain, after the VpD weighting where that applies
  double vpd = 1.0;      // viewpoint dissimilarity against the past views (1 when unused)
  double utility = 0.0;  // gain - alpha * motion distance
  // NBV-SC's targeted candidates: the index into PlanningInput::shapes of the shape whose
  // missing surface it aims at; -1 for every other candidate.
  int shape_index = -1;
};

// The optical-frame pose at origin_W looking along direction_W (normalised here): the current
// camera orientation R_W_current rotated by the smallest rotation that takes its optical z onto
// the direction, so the roll changes as little as possible (the baseline's dirVecToQuat, for
// our optical z). For an opposite direction (1 + cos(angle) < 1e-9), the rotation is by pi about
// the current optical x. The result's z is the normalised direction to rounding and its
// rotation is proper (orthonormal, det +1). direction_W must be finite and non-zero, origin_W
// and R_W_current finite (NBV_CHECK).
Pose OrientedPose(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                  const Eigen::Matrix3d& R_W_current);

// A view the camera took at T_W_C, as the planners' past views: origin and direction (optical z)
// from the pose, target one metre ahead.
Viewpoint ExecutedView(const Pose& T_W_C);

}  // namespace nbv::planning
