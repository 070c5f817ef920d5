#include "core/motion/path_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "core/common/check.h"
#include "core/common/rng.h"
#include "core/common/timer.h"
#include "core/config/config_check.h"

namespace nbv::motion {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Path = std::vector<Eigen::VectorXd>;

// ---- OMPL's console ------------------------------------------------------------------------

// Where OMPL warnings and errors of the current thread's query go (null: to stderr).
thread_local std::string* t_ompl_messages = nullptr;

// OMPL's console is process-global: one handler, installed once, drops debug and info output and
// hands warnings and errors to the query that raised them (PlanResult::message).
class OmplOutput final : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < ompl::msg::LOG_WARN) return;
    const char* kind = level == ompl::msg::LOG_WARN ? "warning" : "error";
    if (t_ompl_messages != nullptr) {
      *t_ompl_messages += std::string("; OMPL ") + kind + ": " + text;
    } else {
      std::fprintf(stderr, "OMPL %s: %s\n", kind, text.c_str());
    }
  }
};

void RouteOmplOutput() {
  static OmplOutput* const handler = [] {
    auto* h = new OmplOutput;  // lives as long as the process: OMPL keeps the pointer
    ompl::msg::useOutputHandler(h);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // OMPL's global seed is drawn from the clock unless set before the first RNG exists. Every
    // draw that reaches a path comes from the query's own seed (SeededSampler, SeededRrtConnect,
    // linear nearest neighbours, our shortcutting); this fixed seed is the backstop for any
    // OMPL draw we do not know of, so that even one would repeat from process to process.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(StableHash("ompl") & 0xffffffffu));
    return h;
  }();
  (void)handler;
}

// Captures OMPL messages into *messages for the lifetime of the object.
class CaptureOmplMessages {
 public:
  explicit CaptureOmplMessages(std::string* messages) : previous_(t_ompl_messages) {
    t_ompl_messages = messages;
  }
  ~CaptureOmplMessages() { t_ompl_messages = previous_; }
  CaptureOmplMessages(const CaptureOmplMessages&) = delete;
  CaptureOmplMessages& operator=(const CaptureOmplMessages&) = delete;

 private:
  std::string* previous_;
};

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", s);
  return text;
}

// ---- Validity ------------------------------------------------------------------------------

// IsValid with a count.
class CountingValidity {
 public:
  explicit CountingValidity(const StateValidity& validity) : validity_(validity) {}
  bool IsValid(const Eigen::VectorXd& q) {
    ++checks_;
    return validity_.IsValid(q);
  }
  const StateValidity& validity() const { return validity_; }
  std::int64_t* checks() { return &checks_; }

 private:
  const StateValidity& validity_;
  std::int64_t checks_ = 0;
};

bool LexicographicLess(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return a[i] < b[i];
  }
  return false;
}

Eigen::VectorXd ToVector(const ob::State* state, int n) {
  const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Eigen::VectorXd>(values, n);
}

void FromVector(const Eigen::VectorXd& q, ob::State* state) {
  double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (Eigen::Index i = 0; i < q.size(); ++i) values[i] = q[i];
}

// ---- OMPL adapters -------------------------------------------------------------------------

// Uniform samples from nbv::Rng, so that each query is deterministic from its own seed whatever
// OMPL's global RNG seed is.
class SeededSampler final : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, const ob::RealVectorBounds& bounds, std::uint64_t seed)
      : ob::StateSampler(space), bounds_(bounds), rng_(seed) {}

  void sampleUniform(ob::State* state) override {
    double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < bounds_.low.size(); ++i) {
      values[i] = Draw(bounds_.low[i], bounds_.high[i]);
    }
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* center = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < bounds_.low.size(); ++i) {
      values[i] = Draw(std::max(bounds_.low[i], center[i] - distance),
                       std::min(bounds_.high[i], center[i] + distance));
    }
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* center = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < bounds_.low.size(); ++i) {
      values[i] = std::clamp(rng_.Normal(center[i], stddev), bounds_.low[i], bounds_.high[i]);
    }
  }

 private:
  double Draw(double lo, double hi) { return lo < hi ? rng_.Uniform(lo, hi) : lo; }

  ob::RealVectorBounds bounds_;
  Rng rng_;
};

// OMPL's motion checks through SegmentValid, so the edges RRTConnect accepts are exactly the
// segments the final pass re-checks.
class SegmentMotionValidator final : public ob::MotionValidator {
 public:
  SegmentMotionValidator(const ob::SpaceInformationPtr& si, CountingValidity* validity,
                         double resolution)
      : ob::MotionValidator(si), validity_(validity), resolution_(resolution) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const int n = static_cast<int>(si_->getStateDimension());
    const bool ok = SegmentValid(validity_->validity(), ToVector(s1, n), ToVector(s2, n),
                                 resolution_, validity_->checks());
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  // The last valid state along s1-s2 at the resolution (RRTConnect does not use this form).
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const int n = static_cast<int>(si_->getStateDimension());
    const Eigen::VectorXd a = ToVector(s1, n);
    const Eigen::VectorXd b = ToVector(s2, n);
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / resolution_)));
    for (int i = 1; i <= steps; ++i) {
      const Eigen::VectorXd q = i == steps ? b : Eigen::VectorXd(a + (b - a) * (double(i) / steps));
      if (!validity_->IsValid(q)) {
        last_valid.second = double(i - 1) / steps;
        if (last_valid.first != nullptr) {
          FromVector(a + (b - a) * last_valid.second, last_valid.first);
        }
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  CountingValidity* validity_;
  double resolution_;
};

// RRTConnect with its own RNG seeded per query (it draws from it in no path of 1.5.2 we know of,
// but a later version might).
class SeededRrtConnect final : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

// ---- Shortcutting --------------------------------------------------------------------------

// Simplifying a found path tries segments of which many fail, and no budget counts its checks:
// coarse to fine finds a failing segment's obstacle in fewer checks, with the same answers.
constexpr SegmentOrder kSimplifyOrder = SegmentOrder::kCoarseToFine;

// Drops vertex i + 1 wherever vertex i connects to i + 2 (one pass, greedy from the start).
void DropVertices(CountingValidity* validity, double resolution, Path* path) {
  size_t i = 0;
  while (i + 2 < path->size()) {
    if (SegmentValid(validity->validity(), (*path)[i], (*path)[i + 2], resolution,
                     validity->checks(), kSimplifyOrder)) {
      path->erase(path->begin() + static_cast<std::ptrdiff_t>(i) + 1);
    } else {
      ++i;
    }
  }
}

// Random shortcuts between points anywhere on the path (OMPL's shortcutPath idea, drawn from
// nbv::Rng and bounded by attempts, not time). A shortcut replaces the stretch between two
// points on different segments when the straight connection and the two partial segments it
// leaves are valid.
void Shortcut(CountingValidity* validity, const PathPlannerConfig& config, Rng& rng, Path* path) {
  int failed = 0;
  for (int attempt = 0; attempt < config.shortcut_attempts && failed < config.max_failed_shortcuts;
       ++attempt) {
    if (path->size() < 3) return;
    std::vector<double> along(path->size(), 0.0);  // arc length at each vertex
    for (size_t i = 1; i < path->size(); ++i) {
      along[i] = along[i - 1] + ((*path)[i] - (*path)[i - 1]).norm();
    }
    double t1 = rng.Uniform(0.0, along.back());
    double t2 = rng.Uniform(0.0, along.back());
    if (t1 > t2) std::swap(t1, t2);
    // Segment k spans [along[k], along[k + 1]).
    const auto segment_of = [&](double t) {
      const size_t k =
          static_cast<size_t>(std::upper_bound(along.begin(), along.end(), t) - along.begin()) - 1;
      return std::min(k, path->size() - 2);
    };
    const size_t k1 = segment_of(t1);
    const size_t k2 = segment_of(t2);
    if (k1 == k2) {
      ++failed;
      continue;
    }
    // Points within one resolution step of a vertex snap to it.
    const auto point_on = [&](size_t k, double t) {
      const double length = along[k + 1] - along[k];
      const double u = length > 0.0 ? (t - along[k]) / length : 0.0;
      if ((t - along[k]) <= config.validity_resolution) return (*path)[k];
      if ((along[k + 1] - t) <= config.validity_resolution) return (*path)[k + 1];
      return Eigen::VectorXd((*path)[k] + ((*path)[k + 1] - (*path)[k]) * u);
    };
    const Eigen::VectorXd p1 = point_on(k1, t1);
    const Eigen::VectorXd p2 = point_on(k2, t2);
    const double r = config.validity_resolution;
    const StateValidity& v = validity->validity();
    // The new stretch must be shorter than the old one (p1 -> vertex k1 + 1 ... vertex k2 -> p2).
    double old_length = ((*path)[k1 + 1] - p1).norm() + (p2 - (*path)[k2]).norm();
    old_length += along[k2] - along[k1 + 1];
    if ((p2 - p1).norm() >= old_length) {
      ++failed;
      continue;
    }
    // A partial segment that is a whole one (or none) is valid already.
    const auto part_valid = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, size_t k) {
      if (a == b || (a == (*path)[k] && b == (*path)[k + 1])) return true;
      return SegmentValid(v, a, b, r, validity->checks(), kSimplifyOrder);
    };
    const bool ok = SegmentValid(v, p1, p2, r, validity->checks(), kSimplifyOrder) &&
                    part_valid((*path)[k1], p1, k1) && part_valid(p2, (*path)[k2 + 1], k2);
    if (!ok) {
      ++failed;
      continue;
    }
    Path shorter(path->begin(), path->begin() + static_cast<std::ptrdiff_t>(k1) + 1);
    if (p1 != shorter.back()) shorter.push_back(p1);
    if (p2 != (*path)[k2 + 1]) shorter.push_back(p2);
    shorter.insert(shorter.end(), path->begin() + static_cast<std::ptrdiff_t>(k2) + 1, path->end());
    *path = std::move(shorter);
    failed = 0;
  }
}

// Consecutive duplicate vertices removed (the ends stay).
void DropDuplicates(Path* path) {
  Path unique;
  for (const Eigen::VectorXd& q : *path) {
    if (unique.empty() || q != unique.back()) unique.push_back(q);
  }
  if (unique.size() == 1 && path->size() > 1) unique.push_back(path->back());
  *path = std::move(unique);
}

// ---- The OMPL search -----------------------------------------------------------------------

// RRTConnect from start to goal (both valid). Returns the raw path, or an empty one with a
// message and whether the wall-clock safety net, not the check budget, ended the search.
Path SearchRrtConnect(CountingValidity* validity, const Eigen::VectorXd& start,
                      const Eigen::VectorXd& goal, const PathPlannerConfig& config,
                      std::uint64_t seed, std::string* message, bool* clock_limited) {
  const RobotModel& robot = validity->validity().robot();
  const int n = robot.num_dofs();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), robot.lower_limit(i));
    bounds.setHigh(static_cast<unsigned>(i), robot.upper_limit(i));
  }
  space->setBounds(bounds);
  std::uint64_t sampler_count = 0;
  const std::uint64_t sampler_seed = DeriveSeed(seed, "path_planner.sampler");
  space->setStateSamplerAllocator([bounds, sampler_seed, &sampler_count](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(
        s, bounds, DeriveSeed(sampler_seed + sampler_count++, "path_planner.sampler"));
  });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [validity, n](const ob::State* state) { return validity->IsValid(ToVector(state, n)); });
  si->setMotionValidator(
      std::make_shared<SegmentMotionValidator>(si, validity, config.validity_resolution));
  si->setup();

  ob::ScopedState<> start_state(space);
  ob::ScopedState<> goal_state(space);
  FromVector(start, start_state.get());
  FromVector(goal, goal_state.get());
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->setStartAndGoalStates(start_state, goal_state);

  auto planner = std::make_shared<SeededRrtConnect>(
      si, static_cast<std::uint32_t>(DeriveSeed(seed, "path_planner.rrt_connect")));
  if (config.range > 0.0) planner->setRange(config.range);
  planner->setProblemDefinition(problem);
  // Linear search: exact, and ties go to the older motion, so the trees do not depend on OMPL's
  // global RNG (GNAT picks its pivots from it).
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setup();

  // The search ends at the first of: a path, max_search_checks validity checks (deterministic),
  // time_limit_s of wall time (a safety net that should never bind; *clock_limited when it did).
  // Both conditions are evaluated in this thread between iterations (no timer thread).
  const std::int64_t checks_at_start = *validity->checks();
  const std::int64_t max_checks = config.max_search_checks;
  const auto budget_spent = [validity, checks_at_start, max_checks] {
    return max_checks > 0 && *validity->checks() - checks_at_start >= max_checks;
  };
  const ob::PlannerTerminationCondition check_budget(budget_spent);
  const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
      check_budget, ob::timedPlannerTerminationCondition(config.time_limit_s)));
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !problem->hasExactSolution()) {
    const bool ended_by_search =
        status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
    // A search that spent its budget ended on the count even when the clock ran out too.
    *clock_limited = ended_by_search && !budget_spent();
    *message = !ended_by_search ? std::string("RRTConnect: ") + status.asString()
               : *clock_limited
                   ? "no path found within the " + Seconds(config.time_limit_s) +
                         " s wall-clock safety net (before " + std::to_string(max_checks) +
                         " validity checks)"
                   : "no path found within " + std::to_string(max_checks) + " validity checks";
    return {};
  }
  auto* solution = problem->getSolutionPath()->as<og::PathGeometric>();
  Path path;
  for (const ob::State* state : solution->getStates()) path.push_back(ToVector(state, n));
  NBV_CHECK(path.size() >= 2);
  // Exactly the requested ends (OMPL copies them, but make it a guarantee).
  path.front() = start;
  path.back() = goal;
  return path;
}

PlanResult Finish(PlanResult result, const Stopwatch& watch, std::int64_t checks) {
  result.planning_time_s = watch.ElapsedMs() / 1000.0;
  result.validity_checks = checks;
  return result;
}

}  // namespace

const char* PlanOutcomeName(PlanOutcome outcome) {
  switch (outcome) {
    case PlanOutcome::kSolved:
      return "solved";
    case PlanOutcome::kInvalidInput:
      return "invalid input";
    case PlanOutcome::kStartInvalid:
      return "start invalid";
    case PlanOutcome::kGoalInvalid:
      return "goal invalid";
    case PlanOutcome::kNoPath:
      return "no path";
  }
  return "?";
}

bool SegmentValid(const StateValidity& validity, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                  double resolution, std::int64_t* checks, SegmentOrder order) {
  NBV_CHECK(resolution > 0.0);
  NBV_CHECK(a.size() == b.size());
  // Canonical direction: b-a checks the same states as a-b.
  const bool swap = LexicographicLess(b, a);
  const Eigen::VectorXd& from = swap ? b : a;
  const Eigen::VectorXd& to = swap ? a : b;
  const double length = (to - from).norm();
  const int steps = length > 0.0 ? static_cast<int>(std::ceil(length / resolution)) : 0;
  // Ends first (a bad end fails fast), then the states in between.
  std::int64_t made = 0;
  bool ok = true;
  for (int i : {0, steps}) {
    ++made;
    if (!validity.IsValid(i == 0 ? from : to)) {
      ok = false;
      break;
    }
    if (steps == 0) break;
  }
  const Eigen::VectorXd delta = to - from;
  const auto valid_at = [&](int i) {
    ++made;
    return validity.IsValid(from + delta * (static_cast<double>(i) / steps));
  };
  if (order == SegmentOrder::kSequential) {
    for (int i = 1; ok && i < steps; ++i) ok = valid_at(i);
  } else {
    // Strides halving from the smallest power of two with 2 stride >= steps: each pass checks the
    // odd multiples of its stride, so every 0 < i < steps comes once.
    int stride = 1;
    while (2 * stride < steps) stride *= 2;
    for (; ok && stride >= 1; stride /= 2) {
      for (int i = stride; ok && i < steps; i += 2 * stride) ok = valid_at(i);
    }
  }
  if (checks != nullptr) *checks += made;
  return ok;
}

PlanResult PlanPath(const StateValidity& validity, const Eigen::VectorXd& start,
                    const Eigen::VectorXd& goal, const PathPlannerConfig& config,
                    std::uint64_t seed) {
  config::CheckConfig(config, "PathPlannerConfig");
  const Stopwatch watch;
  RouteOmplOutput();
  CountingValidity counting(validity);
  PlanResult result;
  const int n = validity.robot().num_dofs();

  if (start.size() != n || goal.size() != n || !start.allFinite() || !goal.allFinite()) {
    result.outcome = PlanOutcome::kInvalidInput;
    result.message = "start and goal need " + std::to_string(n) + " finite joint values (got " +
                     std::to_string(start.size()) + " and " + std::to_string(goal.size()) + ")";
    return Finish(std::move(result), watch, *counting.checks());
  }
  if (!counting.IsValid(start)) {
    result.outcome = PlanOutcome::kStartInvalid;
    result.message = "start invalid: " + validity.Reason(start);
    return Finish(std::move(result), watch, *counting.checks());
  }
  if (!counting.IsValid(goal)) {
    result.outcome = PlanOutcome::kGoalInvalid;
    result.message = "goal invalid: " + validity.Reason(goal);
    return Finish(std::move(result), watch, *counting.checks());
  }

  const double r = config.validity_resolution;
  if (SegmentValid(validity, start, goal, r, counting.checks())) {
    result.outcome = PlanOutcome::kSolved;
    result.path = {start, goal};
    return Finish(std::move(result), watch, *counting.checks());
  }
  Path path;
  {
    std::string message;
    result.searched = true;
    try {
      CaptureOmplMessages capture(&message);
      path =
          SearchRrtConnect(&counting, start, goal, config, seed, &message, &result.clock_limited);
    } catch (const std::exception& e) {  // OMPL reports its own errors by throwing
      path.clear();
      message = std::string("OMPL: ") + e.what() + message;
    }
    if (path.empty()) {
      result.outcome = PlanOutcome::kNoPath;
      result.message = message;
      return Finish(std::move(result), watch, *counting.checks());
    }
    if (config.simplify) {
      Rng rng(DeriveSeed(seed, "path_planner.shortcut"));
      DropVertices(&counting, r, &path);
      Shortcut(&counting, config, rng, &path);
      DropVertices(&counting, r, &path);
    }
    DropDuplicates(&path);
  }

  // The final pass: every segment re-checked as the caller will see it.
  for (size_t i = 1; i < path.size(); ++i) {
    if (!SegmentValid(validity, path[i - 1], path[i], r, counting.checks())) {
      result.outcome = PlanOutcome::kNoPath;
      result.message = "segment " + std::to_string(i - 1) +
                       " of the path failed the final validity re-check (a non-deterministic "
                       "collision checker?)";
      return Finish(std::move(result), watch, *counting.checks());
    }
  }
  result.outcome = PlanOutcome::kSolved;
  result.path = std::move(path);
  return Finish(std::move(result), watch, *counting.checks());
}

}  // namespace nbv::motion
