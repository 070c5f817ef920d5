#include "core/motion/ur_kinematics.h"

#include <cmath>

namespace nbv::motion {

DhParameters DhParameters::Ur5e() {
  return {{0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996},
          {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0},
          {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0}};
}

Pose UrForwardKinematics(const DhParameters& dh, const std::array<double, 6>& q) {
  Pose T = Pose::Identity();
  for (int i = 0; i < 6; ++i) {
    Pose link = Pose::Identity();
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(dh.alpha[i]), sa = std::sin(dh.alpha[i]);
    link.matrix() << ct, -st * ca, st * sa, dh.a[i] * ct,  //
        st, ct * ca, -ct * sa, dh.a[i] * st,               //
        0, sa, ca, dh.d[i],                                //
        0, 0, 0, 1;
    T = T * link;
  }
  return T;
}

}  // namespace nbv::motion
