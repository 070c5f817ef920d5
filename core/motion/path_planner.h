#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config/archive.h"
#include "core/motion/validity.h"

namespace nbv::motion {

// Joint-space path planning: OMPL RRTConnect, then shortcutting.
struct PathPlannerConfig {
  // The search ends on max_search_checks validity checks, a count, so that a trial gives the same
  // paths on every run and machine whatever the load (with a wall-clock limit, a query that
  // succeeded just before the limit in one run failed just after it in another, and two runs of
  // the same trial parted). 60 000 checks take about 0.4-0.8 s on an unloaded core (6-13 us per
  // check against the static world and the map).
  int max_search_checks = 60000;
  // A safety net only: the wall-clock limit of the RRTConnect search, so that a checker that is
  // far slower than expected (or a budget of 0, no count bound) cannot hang a trial. 60 s is
  // 75 times what the whole check budget takes unloaded, so it binds only on a machine slowed
  // that much (a core shared by dozens of processes), not on an ordinary busy one;
  // PlanResult::clock_limited says when it did (the result of that query then depends on the
  // machine), and the trial counts such searches (summary.json "clock_limited_searches").
  // Shortcutting is bounded by attempts, IK by its candidates: neither reads the clock.
  double time_limit_s = 60.0;
  // A straight segment counts as valid when states along it no farther apart than this
  // (joint-space Euclidean distance, rad and m mixed as in the baseline) and both ends are valid.
  double validity_resolution = 0.01;
  // RRTConnect's extension step; 0 = OMPL's default (0.2 of the joint space's diagonal).
  double range = 0.0;
  // Shortcut the found path (deterministic from the seed).
  bool simplify = true;
  // Random shortcuts tried at most, and the run of consecutive failed ones that ends trying.
  int shortcut_attempts = 100;
  int max_failed_shortcuts = 30;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("time_limit_s", &time_limit_s, config::Range{0.0, 3600.0, true, false});
    a->Visit("max_search_checks", &max_search_checks, config::Range::Closed(0, 1000000000));
    a->Visit("validity_resolution", &validity_resolution, config::Range{0.0, 1.0, true, false});
    a->Visit("range", &range, config::Range::Closed(0.0, 100.0));
    a->Visit("simplify", &simplify);
    a->Visit("shortcut_attempts", &shortcut_attempts, config::Range::Closed(0, 100000));
    a->Visit("max_failed_shortcuts", &max_failed_shortcuts, config::Range::Closed(1, 100000));
  }
};

enum class PlanOutcome {
  kSolved,
  kInvalidInput,  // wrong size or non-finite start or goal
  kStartInvalid,  // outside the joint limits or in collision; message = StateValidity::Reason
  kGoalInvalid,   // likewise
  kNoPath,        // none found within max_search_checks (or time_limit_s, clock_limited), or, never
                  // seen, none passed the final check
};

const char* PlanOutcomeName(PlanOutcome outcome);  // "solved", "start invalid", ...

struct PlanResult {
  PlanOutcome outcome = PlanOutcome::kInvalidInput;
  // Why it failed ("start invalid: in collision with static world"); empty when solved, unless
  // OMPL raised warnings or errors during the query, which are appended ("; OMPL warning: ...").
  std::string message;
  // When solved: from exactly `start` to exactly `goal`, every waypoint valid and every segment
  // valid at config.validity_resolution. Empty otherwise.
  std::vector<Eigen::VectorXd> path;
  double planning_time_s = 0.0;      // the whole query, wall clock
  std::int64_t validity_checks = 0;  // StateValidity::IsValid calls
  // The wall-clock safety net (time_limit_s), not the check budget, ended the RRTConnect search:
  // this outcome depends on the machine and its load, not only on the inputs and seed.
  bool clock_limited = false;
  // The straight start-goal segment was blocked and RRTConnect searched (solved or not).
  bool searched = false;

  bool solved() const { return outcome == PlanOutcome::kSolved; }
};

// A collision-free joint-space path from start to goal, or why there is none. The joint space is
// bounded by validity.robot()'s joint limits; states are checked with validity.IsValid. A
// straight start-goal segment that is valid is returned as is; otherwise RRTConnect searches
// until it connects or max_search_checks validity checks are spent (or, a safety net, time_limit_s
// passes: clock_limited), and the path is shortcut. Deterministic: the same inputs and seed give
// the same result, independent of timing and load, unless clock_limited.
// Requires a valid config (NBV_CHECK). Not thread-safe with respect to `validity`'s checkers;
// concurrent queries with separate checkers are fine.
PlanResult PlanPath(const StateValidity& validity, const Eigen::VectorXd& start,
                    const Eigen::VectorXd& goal, const PathPlannerConfig& config,
                    std::uint64_t seed);

// The order in which SegmentValid checks the states between a segment's ends. Both orders check
// the same states and give the same answer; they differ in how many checks a segment that fails
// takes before its first invalid state.
enum class SegmentOrder {
  kSequential,  // from one end to the other (the path search's edges: its check budget counts them)
  kCoarseToFine  // the midpoint, then the quarter points, then the eighths, ...
};

// Whether the straight segment a-b is valid at `resolution`: both ends and states at most
// `resolution` apart between them, from a canonical end so that a-b and b-a check the same
// states, the ends first. Adds the IsValid calls made to *checks when not null.
bool SegmentValid(const StateValidity& validity, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                  double resolution, std::int64_t* checks = nullptr,
                  SegmentOrder order = SegmentOrder::kSequential);

}  // namespace nbv::motion
