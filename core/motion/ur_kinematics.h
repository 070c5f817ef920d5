#pragma once

#include <array>

#include "core/geometry/pose.h"

namespace nbv::motion {

// Standard Denavit-Hartenberg parameters of a UR arm: T_(i-1)_i = Rz(q_i) Tz(d_i) Tx(a_i)
// Rx(alpha_i).
struct DhParameters {
  std::array<double, 6> d;
  std::array<double, 6> a;
  std::array<double, 6> alpha;

  // The published UR5e values (Universal Robots' DH table).
  static DhParameters Ur5e();
};

// Forward kinematics T06: the tool flange (tool0) in DH frame 0 (the controller's base frame).
Pose UrForwardKinematics(const DhParameters& dh, const std::array<double, 6>& q);

}  // namespace nbv::motion
