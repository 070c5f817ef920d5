#pragma once

#include "core/config/archive.h"
#include "core/motion/self_filter.h"
#include "core/planning/planner_config.h"
#include "experiments/harness/arm_motion.h"
#include "experiments/harness/reconstruction.h"

namespace nbv::harness {

// Everything one trial runs with, one field list: what summary.json records as the resolved config
// besides the scenario.
struct TrialConfig {
  double budget_s = 120.0;            // plan length: the sum of executed trajectory durations
  int max_consecutive_failures = 10;  // iterations in a row in which no viewpoint executes
  // Candidates tried best-first with the motion planner per iteration; 0 = all, i.e. until one
  // executes (the default).
  int max_motion_attempts = 0;
  bool write_ply = true;  // tsdf_surface.ply and superellipsoids.ply at the end
  planning::PlannerConfig planner;
  ReconstructionConfig reconstruction;
  MotionConfig motion;
  motion::SelfFilterConfig self_filter;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("budget_s", &budget_s, config::Range::Positive());
    a->Visit("max_consecutive_failures", &max_consecutive_failures,
             config::Range::Closed(1, 100000));
    a->Visit("max_motion_attempts", &max_motion_attempts, config::Range::Closed(0, 100000));
    a->Visit("write_ply", &write_ply);
    a->Visit("planner", &planner);
    a->Visit("reconstruction", &reconstruction);
    a->Visit("motion", &motion);
    a->Visit("self_filter", &self_filter);
  }
};

}  // namespace nbv::harness
