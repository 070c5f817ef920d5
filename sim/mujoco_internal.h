#pragma once

// Access to the MuJoCo side of a World, for the sim/ .cc files only. MuJoCo's own headers stay in
// the .cc files; its types are only named here.

#include <vector>

#include "sim/world.h"

struct mjModel_;

namespace nbv::sim::internal {

const mjModel_* Model(const World& world);
// Ground-truth label (sim/labels.h) of every MuJoCo geom, indexed by geom id.
const std::vector<int>& GeomLabels(const World& world);

}  // namespace nbv::sim::internal
