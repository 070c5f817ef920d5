#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace nbv::completion {

// Surface normals of one cluster by local PCA (as in the baseline: PCL's NormalEstimation with
// radius 0.015 m): for each point, the eigenvector of the smallest eigenvalue of the covariance of
// all points within radius_m of it (the point itself included, distance < radius_m strictly).
// Returns one unit normal per point, or the zero vector where the normal is undefined: a non-finite
// point, fewer than 3 points in the ball, or a ball whose points are (nearly) collinear or
// coincident. EstimateCenter ignores zero normals.
//
// Orientation (a sign only; EstimateCenter does not care, but consumers may):
// - without a viewpoint, away from the centroid of all finite points. The TSDF surface cloud
//   carries no viewpoint, and for a convex body every surface subset's centroid lies inside the
//   body, so "away from the centroid" is the outward normal wherever the fruit is convex.
// - with viewpoint_W, toward that point (PCL's convention for a single scan).
// Requires radius_m > 0 and finite.
std::vector<Eigen::Vector3d> EstimateNormals(
    const std::vector<Eigen::Vector3d>& points, double radius_m = 0.015,
    const std::optional<Eigen::Vector3d>& viewpoint_W = std::nullopt);

}  // namespace nbv::completion
