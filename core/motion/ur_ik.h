#pragma once

#include <array>
#include <cstddef>
#include <optional>

#include "core/geometry/pose.h"
#include "core/motion/ur_kinematics.h"

namespace nbv::motion {

// Joint values of a UR arm (shoulder pan, shoulder lift, elbow, wrist 1, 2, 3) in radians.
using UrJoints = std::array<double, 6>;

// Up to 8 arm configurations, stored inline (no allocation): the result of SolveUrIk and of
// RankUrSolutions. Iterable with range-for.
class UrIkSolutions {
 public:
  static constexpr int kMaxSolutions = 8;

  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const UrJoints& operator[](int i) const { return q_[static_cast<size_t>(i)]; }
  const UrJoints* begin() const { return q_.data(); }
  const UrJoints* end() const { return q_.data() + count_; }
  // Appends q; NBV_CHECKs the capacity.
  void Add(const UrJoints& q);

 private:
  std::array<UrJoints, kMaxSolutions> q_{};
  int count_ = 0;
};

// Thresholds of the closed-form solver. The defaults keep every returned solution within about
// 1e-11 m / 1e-11 rad of the target at and near the singularities.
struct UrIkTolerances {
  // |sin q5| below this is the wrist singularity: joints 2, 3, 4 and 6 are parallel, q6 is free
  // and set to the caller's hint, q4 absorbs the rest of the wrist rotation.
  double wrist_singular_sin = 1e-12;
  // d4/r and |cos q3| are clamped to 1 when they exceed it by at most this (rounding at the
  // shoulder and elbow singularities); beyond it the branch has no solution.
  double clamp = 1e-10;
  // |cos q3| at or above 1 - this is the stretched/folded elbow: the two elbow branches coincide
  // and one solution (q3 = 0 or pi) is returned.
  double elbow_singular_cos = 1e-12;
};

// Hawkins' closed-form inverse kinematics of a UR arm in standard DH frames (K. P. Hawkins,
// "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms", 2013): every joint
// solution q with UrForwardKinematics(dh, q) == T06, at most 8 (shoulder left/right x wrist
// up/down x elbow up/down), each angle wrapped to (-pi, pi]. T06 is tool0 in DH frame 0.
// Singularities: a wrist centre within d4 of the shoulder axis has no solution (r < d4); at the
// wrist singularity q6 = q6_hint (e.g. the current q6) and the two wrist branches merge; at the
// elbow singularity the two elbow branches merge. A non-finite T06 has no solution. `dh` must have
// the UR structure (a1 = a4 = a5 = a6 = 0, d2 = d3 = 0, alpha = (pi/2, 0, 0, pi/2, -pi/2, 0)).
// No allocation; about 1.5 us per call.
UrIkSolutions SolveUrIk(const DhParameters& dh, const Pose& T06, double q6_hint = 0.0,
                        const UrIkTolerances& tolerances = {});

// Per-joint position limits of the arm, in radians.
struct UrJointLimits {
  UrJoints lower;
  UrJoints upper;

  // The UR5e URDF's limits: +-2 pi for every joint except the elbow, +-pi.
  static UrJointLimits Ur5e();
};

// A solution moved to the alias nearest to the current joints, with its distance.
struct UrRankedSolution {
  UrJoints q;
  double distance_rad;  // Euclidean joint distance to `current`
};

// Every solution brought to its 2 pi alias (per joint: q_i + 2 pi k inside [lower_i, upper_i])
// nearest to `current`, solutions without an alias inside the limits dropped, sorted by
// Euclidean joint distance to `current`. Ties keep the solution order; between two equally
// near aliases of one joint the smaller k wins. Writes at most `out.size()` entries and returns
// how many.
int RankUrSolutions(const UrIkSolutions& solutions, const UrJointLimits& limits,
                    const UrJoints& current,
                    std::array<UrRankedSolution, UrIkSolutions::kMaxSolutions>* out);

// The first of RankUrSolutions: the solution alias inside the limits nearest to `current`, or
// nullopt when no solution has an alias inside the limits.
std::optional<UrJoints> SelectNearestUrSolution(const UrIkSolutions& solutions,
                                                const UrJointLimits& limits,
                                                const UrJoints& current);

// Wraps an angle to (-pi, pi].
double WrapToPi(double angle_rad);

}  // namespace nbv::motion
