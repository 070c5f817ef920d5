#include "core/motion/ur_ik.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nbv::motion {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// T_(i-1)_i = Rz(q) Tz(d) Tx(a) Rx(alpha).
Pose DhLink(double q, double d, double a, double alpha) {
  const double ct = std::cos(q), st = std::sin(q);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Pose T;
  T.matrix() << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,            //
      0, sa, ca, d,                             //
      0, 0, 0, 1;
  return T;
}

[[maybe_unused]] bool HasUrStructure(const DhParameters& dh) {
  return dh.a[0] == 0 && dh.a[3] == 0 && dh.a[4] == 0 && dh.a[5] == 0 && dh.d[1] == 0 &&
         dh.d[2] == 0 && std::abs(dh.alpha[0] - M_PI / 2) < 1e-12 && dh.alpha[1] == 0 &&
         dh.alpha[2] == 0 && std::abs(dh.alpha[3] - M_PI / 2) < 1e-12 &&
         std::abs(dh.alpha[4] + M_PI / 2) < 1e-12 && dh.alpha[5] == 0;
}

}  // namespace

void UrIkSolutions::Add(const UrJoints& q) {
  NBV_CHECK(count_ < kMaxSolutions);
  q_[static_cast<size_t>(count_++)] = q;
}

double WrapToPi(double angle_rad) {
  double a = std::fmod(angle_rad + M_PI, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - M_PI;
}

UrJointLimits UrJointLimits::Ur5e() {
  UrJointLimits limits;
  for (size_t i = 0; i < 6; ++i) {
    const double limit = i == 2 ? M_PI : kTwoPi;
    limits.lower[i] = -limit;
    limits.upper[i] = limit;
  }
  return limits;
}

UrIkSolutions SolveUrIk(const DhParameters& dh, const Pose& T06, double q6_hint,
                        const UrIkTolerances& tolerances) {
  NBV_DCHECK(HasUrStructure(dh));
  UrIkSolutions solutions;
  if (!T06.matrix().allFinite()) return solutions;
  const double d1 = dh.d[0], a2 = dh.a[1], a3 = dh.a[2], d4 = dh.d[3], d5 = dh.d[4], d6 = dh.d[5];
  const Eigen::Matrix3d& R = T06.linear();
  const Eigen::Vector3d p = T06.translation();

  // q1: the wrist centre p05 lies at distance d4 from the shoulder axis along z1.
  const Eigen::Vector3d p05 = p - d6 * R.col(2);
  const double r = std::hypot(p05.x(), p05.y());
  if (r * (1.0 + tolerances.clamp) < d4) return solutions;  // shoulder singularity
  const double psi = std::atan2(p05.y(), p05.x());
  const double phi = std::acos(std::min(1.0, d4 / r));
  const double q1_branches[2] = {psi + phi + M_PI / 2, psi - phi + M_PI / 2};
  const int num_q1 = phi > 0.0 ? 2 : 1;

  for (int i1 = 0; i1 < num_q1; ++i1) {
    const double q1 = q1_branches[i1];
    const double s1 = std::sin(q1), c1 = std::cos(q1);
    // Components of the tool axes along z1 = (s1, -c1, 0), the common direction of joints 2-4:
    // x6.z1 = sin q5 cos q6, y6.z1 = -sin q5 sin q6, z6.z1 = cos q5. All from the orientation,
    // so q5 keeps full precision near 0 and pi (acos of the position would lose half).
    const double x6_z1 = R(0, 0) * s1 - R(1, 0) * c1;
    const double y6_z1 = R(0, 1) * s1 - R(1, 1) * c1;
    const double c5 = R(0, 2) * s1 - R(1, 2) * c1;
    const double sin5_abs = std::hypot(x6_z1, y6_z1);

    double q5_branches[2], q6_branches[2];
    int num_q5 = 2;
    if (sin5_abs < tolerances.wrist_singular_sin) {
      q5_branches[0] = c5 >= 0.0 ? 0.0 : M_PI;
      q6_branches[0] = q6_hint;
      num_q5 = 1;
    } else {
      for (int i5 = 0; i5 < 2; ++i5) {
        const double sign = i5 == 0 ? 1.0 : -1.0;
        q5_branches[i5] = std::atan2(sign * sin5_abs, c5);
        q6_branches[i5] = std::atan2(-sign * y6_z1, sign * x6_z1);
      }
    }

    const Pose T01_inv = DhLink(q1, d1, 0.0, dh.alpha[0]).inverse(Eigen::Isometry);
    for (int i5 = 0; i5 < num_q5; ++i5) {
      const double q5 = q5_branches[i5], q6 = q6_branches[i5];
      const Pose T46 = DhLink(q5, d5, 0.0, dh.alpha[4]) * DhLink(q6, d6, 0.0, dh.alpha[5]);
      const Pose T14 = T01_inv * T06 * T46.inverse(Eigen::Isometry);
      // Planar 3R in the x1-y1 plane: P is the frame-4 origin.
      const double px = T14(0, 3), py = T14(1, 3);
      const double c3 = (px * px + py * py - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
      if (std::abs(c3) > 1.0 + tolerances.clamp) continue;
      double q3_branches[2];
      int num_q3 = 2;
      if (std::abs(c3) >= 1.0 - tolerances.elbow_singular_cos) {
        q3_branches[0] = c3 > 0.0 ? 0.0 : M_PI;
        num_q3 = 1;
      } else {
        q3_branches[0] = std::acos(c3);
        q3_branches[1] = -q3_branches[0];
      }
      const double q234 = std::atan2(T14(1, 0), T14(0, 0));
      const double p_angle = std::atan2(py, px);
      for (int i3 = 0; i3 < num_q3; ++i3) {
        const double q3 = q3_branches[i3];
        const double q2 = p_angle - std::atan2(a3 * std::sin(q3), a2 + a3 * std::cos(q3));
        const double q4 = q234 - q2 - q3;
        solutions.Add(
            {WrapToPi(q1), WrapToPi(q2), WrapToPi(q3), WrapToPi(q4), WrapToPi(q5), WrapToPi(q6)});
      }
    }
  }
  return solutions;
}

int RankUrSolutions(const UrIkSolutions& solutions, const UrJointLimits& limits,
                    const UrJoints& current,
                    std::array<UrRankedSolution, UrIkSolutions::kMaxSolutions>* out) {
  NBV_CHECK(out != nullptr);
  int count = 0;
  for (const UrJoints& q : solutions) {
    UrRankedSolution ranked;
    double distance_sq = 0.0;
    bool inside = true;
    for (size_t j = 0; j < 6 && inside; ++j) {
      // Aliases q + 2 pi k inside the limits: k in [k_min, k_max]; the distance to current is
      // convex in k, so the nearest one is the unconstrained nearest clamped to that range.
      const double k_min = std::ceil((limits.lower[j] - q[j]) / kTwoPi);
      const double k_max = std::floor((limits.upper[j] - q[j]) / kTwoPi);
      if (k_min > k_max) {
        inside = false;
        break;
      }
      const double k_nearest = std::ceil((current[j] - q[j]) / kTwoPi - 0.5);
      const double k = std::clamp(k_nearest, k_min, k_max);
      ranked.q[j] = q[j] + kTwoPi * k;
      // Rounding of the k range must not put the alias a hair outside the limits.
      if (ranked.q[j] > limits.upper[j] || ranked.q[j] < limits.lower[j]) ranked.q[j] = q[j];
      if (ranked.q[j] > limits.upper[j] || ranked.q[j] < limits.lower[j]) {
        inside = false;
        break;
      }
      const double delta = ranked.q[j] - current[j];
      distance_sq += delta * delta;
    }
    if (!inside) continue;
    ranked.distance_rad = std::sqrt(distance_sq);
    // Insertion keeping the order stable for equal distances.
    int pos = count;
    while (pos > 0 && (*out)[static_cast<size_t>(pos - 1)].distance_rad > ranked.distance_rad) {
      (*out)[static_cast<size_t>(pos)] = (*out)[static_cast<size_t>(pos - 1)];
      --pos;
    }
    (*out)[static_cast<size_t>(pos)] = ranked;
    ++count;
  }
  return count;
}

std::optional<UrJoints> SelectNearestUrSolution(const UrIkSolutions& solutions,
                                                const UrJointLimits& limits,
                                                const UrJoints& current) {
  std::array<UrRankedSolution, UrIkSolutions::kMaxSolutions> ranked;
  if (RankUrSolutions(solutions, limits, current, &ranked) == 0) return std::nullopt;
  return ranked[0].q;
}

}  // namespace nbv::motion
