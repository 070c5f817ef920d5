#include "experiments/harness/views.h"

#include "sim/world.h"

namespace nbv::harness {

Pose ViewPose::CameraPose() const { return sim::LookAt(position_m, look_at_m); }

}  // namespace nbv::harness
