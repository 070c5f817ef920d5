#include "core/motion/path_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/motion/robot_model.h"
#include "core/motion/validity.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";

Eigen::VectorXd Q(double q0, double q1, double q2, double q3, double q4, double q5) {
  Eigen::VectorXd q(6);
  q << q0, q1, q2, q3, q4, q5;
  return q;
}

// A forbidden axis-aligned box in joint space (only the dofs with finite bounds count).
class JointBox final : public CollisionChecker {
 public:
  JointBox(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) : lo_(lo), hi_(hi) {}
  bool InCollision(const Eigen::VectorXd& q) const override {
    return (q.array() > lo_.array()).all() && (q.array() < hi_.array()).all();
  }
  std::string name() const override { return "joint box"; }

 private:
  Eigen::VectorXd lo_, hi_;
};

// A hollow joint-space shell around a centre: free within `inner` (max-norm), blocked between
// `inner` and `outer`. Whatever is inside cannot be reached from outside.
class JointShell final : public CollisionChecker {
 public:
  JointShell(const Eigen::VectorXd& centre, double inner, double outer)
      : centre_(centre), inner_(inner), outer_(outer) {}
  bool InCollision(const Eigen::VectorXd& q) const override {
    const double d = (q - centre_).lpNorm<Eigen::Infinity>();
    return d > inner_ && d < outer_;
  }
  std::string name() const override { return "joint shell"; }

 private:
  Eigen::VectorXd centre_;
  double inner_, outer_;
};

// A box in the world that no link origin (shoulder ... wrist_3, tool0) may enter.
class CartesianBox final : public CollisionChecker {
 public:
  CartesianBox(const RobotModel& robot, const Eigen::Vector3d& centre_W, double half_size_m)
      : robot_(robot), centre_W_(centre_W), half_size_m_(half_size_m) {}
  bool InCollision(const Eigen::VectorXd& q) const override {
    for (const Pose& T_W_L : robot_.LinkPoses(q)) {
      if ((T_W_L.translation() - centre_W_).lpNorm<Eigen::Infinity>() < half_size_m_) return true;
    }
    return false;
  }
  std::string name() const override { return "cartesian box"; }

 private:
  const RobotModel& robot_;
  Eigen::Vector3d centre_W_;
  double half_size_m_;
};

// Independent of SegmentValid: states along each segment, from its first to its second end, no
// more than `resolution` apart; returns the first invalid one's description, empty if none.
std::string FirstInvalid(const StateValidity& validity, const std::vector<Eigen::VectorXd>& path,
                         double resolution) {
  for (size_t i = 0; i < path.size(); ++i) {
    if (!validity.IsValid(path[i])) return "waypoint " + std::to_string(i);
  }
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::VectorXd delta = path[i] - path[i - 1];
    const int steps = static_cast<int>(std::ceil(delta.norm() / resolution));
    for (int k = 1; k < steps; ++k) {
      if (!validity.IsValid(path[i - 1] + delta * (double(k) / steps))) {
        return "segment " + std::to_string(i - 1) + " at " + std::to_string(k) + "/" +
               std::to_string(steps);
      }
    }
  }
  return "";
}

// Free everywhere; records every state it is asked about.
class RecordingChecker final : public CollisionChecker {
 public:
  bool InCollision(const Eigen::VectorXd& q) const override {
    asked.push_back(q);
    return false;
  }
  std::string name() const override { return "recording"; }
  mutable std::vector<Eigen::VectorXd> asked;
};

// The index i of each recorded state from + (to - from) * i / steps, read from dof 0.
std::vector<int> StepIndices(const std::vector<Eigen::VectorXd>& asked, const Eigen::VectorXd& from,
                             const Eigen::VectorXd& to, int steps) {
  std::vector<int> indices;
  for (const Eigen::VectorXd& q : asked) {
    indices.push_back(static_cast<int>(std::lround((q[0] - from[0]) / (to[0] - from[0]) * steps)));
  }
  return indices;
}

double Length(const std::vector<Eigen::VectorXd>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

class PathPlannerTest : public ::testing::Test {
 protected:
  PathPlannerTest()
      : robot_(RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf")),
        // Blocks pan in (-0.5, 0.5) while the shoulder lift is in (-2.1, -1.0).
        box_(Q(-0.5, -2.1, -10, -10, -10, -10), Q(0.5, -1.0, 10, 10, 10, 10)),
        validity_(robot_),
        blocked_(robot_) {
    blocked_.Add(&box_);
  }

  const Eigen::VectorXd start_ = Q(-1.2, -1.57, 1.2, -1.2, -1.57, 0.0);
  const Eigen::VectorXd goal_ = Q(1.2, -1.57, 1.0, -1.0, -1.57, 0.3);
  RobotModel robot_;
  JointBox box_;
  StateValidity validity_;  // joint limits only
  StateValidity blocked_;   // joint limits and box_
  PathPlannerConfig config_;
};

TEST_F(PathPlannerTest, FreeSpaceQueryIsTheStraightSegment) {
  const PlanResult result = PlanPath(validity_, start_, goal_, config_, 1);
  ASSERT_EQ(result.outcome, PlanOutcome::kSolved) << result.message;
  ASSERT_EQ(result.path.size(), 2u);
  EXPECT_EQ(result.path.front(), start_);
  EXPECT_EQ(result.path.back(), goal_);
  EXPECT_TRUE(result.message.empty()) << result.message;
  // Both ends and ceil(|goal - start| / 0.01) - 1 states in between.
  const int steps = static_cast<int>(std::ceil((goal_ - start_).norm() / 0.01));
  EXPECT_EQ(result.validity_checks, 2 + (steps + 1)) << "start, goal, then the segment";
  EXPECT_GE(result.planning_time_s, 0.0);
}

TEST_F(PathPlannerTest, GoesAroundAJointSpaceBoxBlockingTheStraightLine) {
  ASSERT_FALSE(SegmentValid(blocked_, start_, goal_, 0.01)) << "the box must block the line";
  const PlanResult result = PlanPath(blocked_, start_, goal_, config_, 7);
  ASSERT_EQ(result.outcome, PlanOutcome::kSolved) << result.message;
  ASSERT_GE(result.path.size(), 3u);
  EXPECT_EQ(result.path.front(), start_) << "exactly the start";
  EXPECT_EQ(result.path.back(), goal_) << "exactly the goal";
  EXPECT_EQ(FirstInvalid(blocked_, result.path, 0.01), "");
  EXPECT_GT(result.validity_checks, 0);
}

TEST_F(PathPlannerTest, GoesAroundACartesianBoxWithAllLinks) {
  // A 0.3 m box where the straight joint-space line puts the wrist halfway.
  const Eigen::VectorXd middle = 0.5 * (start_ + goal_);
  const Eigen::Vector3d centre_W =
      robot_.LinkPose(middle, robot_.LinkIndex("wrist_2_link")).translation();
  const CartesianBox wall(robot_, centre_W, 0.15);
  StateValidity validity(robot_);
  validity.Add(&wall);
  ASSERT_TRUE(validity.IsValid(start_));
  ASSERT_TRUE(validity.IsValid(goal_));
  ASSERT_FALSE(SegmentValid(validity, start_, goal_, 0.01)) << "the box must block the line";
  const PlanResult result = PlanPath(validity, start_, goal_, config_, 3);
  ASSERT_EQ(result.outcome, PlanOutcome::kSolved) << result.message;
  EXPECT_EQ(result.path.front(), start_);
  EXPECT_EQ(result.path.back(), goal_);
  EXPECT_EQ(FirstInvalid(validity, result.path, 0.01), "");
}

TEST_F(PathPlannerTest, SameSeedGivesTheSamePathAlsoAfterOtherQueries) {
  const PlanResult first = PlanPath(blocked_, start_, goal_, config_, 42);
  const PlanResult other = PlanPath(blocked_, goal_, start_, config_, 43);
  const PlanResult second = PlanPath(blocked_, start_, goal_, config_, 42);
  ASSERT_EQ(first.outcome, PlanOutcome::kSolved) << first.message;
  ASSERT_EQ(other.outcome, PlanOutcome::kSolved) << other.message;
  ASSERT_EQ(second.outcome, PlanOutcome::kSolved) << second.message;
  ASSERT_EQ(first.path.size(), second.path.size());
  for (size_t i = 0; i < first.path.size(); ++i) {
    EXPECT_EQ(first.path[i], second.path[i]) << "waypoint " << i << " differs bitwise";
  }
  EXPECT_EQ(first.validity_checks, second.validity_checks);
}

// The search draws from the seed (not from OMPL's global RNG or a fixed sequence).
TEST_F(PathPlannerTest, OtherSeedGivesAnotherSearch) {
  PathPlannerConfig raw = config_;
  raw.simplify = false;
  const PlanResult a = PlanPath(blocked_, start_, goal_, raw, 5);
  const PlanResult b = PlanPath(blocked_, start_, goal_, raw, 6);
  ASSERT_EQ(a.outcome, PlanOutcome::kSolved) << a.message;
  ASSERT_EQ(b.outcome, PlanOutcome::kSolved) << b.message;
  ASSERT_GE(a.path.size(), 3u);
  EXPECT_NE(a.path[1], b.path[1]) << "the first RRT vertex after the start is a random draw";
}

TEST_F(PathPlannerTest, SimplificationNeverLengthensThePath) {
  PathPlannerConfig raw = config_;
  raw.simplify = false;
  for (std::uint64_t seed : {1, 2, 3}) {
    const PlanResult unsimplified = PlanPath(blocked_, start_, goal_, raw, seed);
    const PlanResult simplified = PlanPath(blocked_, start_, goal_, config_, seed);
    ASSERT_EQ(unsimplified.outcome, PlanOutcome::kSolved) << unsimplified.message;
    ASSERT_EQ(simplified.outcome, PlanOutcome::kSolved) << simplified.message;
    EXPECT_LE(Length(simplified.path), Length(unsimplified.path) + 1e-12) << "seed " << seed;
    EXPECT_EQ(FirstInvalid(blocked_, unsimplified.path, 0.01), "") << "seed " << seed;
  }
}

TEST_F(PathPlannerTest, StartInCollisionIsStartInvalidWithTheReason) {
  const Eigen::VectorXd inside = Q(0.0, -1.57, 1.2, -1.2, -1.57, 0.0);
  const PlanResult result = PlanPath(blocked_, inside, goal_, config_, 1);
  EXPECT_EQ(result.outcome, PlanOutcome::kStartInvalid);
  EXPECT_EQ(result.message, "start invalid: in collision with joint box");
  EXPECT_TRUE(result.path.empty());
}

TEST_F(PathPlannerTest, StartOutsideJointLimitsIsStartInvalid) {
  const Eigen::VectorXd outside = Q(-1.2, -1.57, 3.5, -1.2, -1.57, 0.0);
  const PlanResult result = PlanPath(validity_, outside, goal_, config_, 1);
  EXPECT_EQ(result.outcome, PlanOutcome::kStartInvalid);
  EXPECT_NE(result.message.find("elbow_joint"), std::string::npos) << result.message;
}

TEST_F(PathPlannerTest, GoalInCollisionIsGoalInvalidWithTheReason) {
  const Eigen::VectorXd inside = Q(0.1, -1.3, 1.0, -1.0, -1.57, 0.3);
  const PlanResult result = PlanPath(blocked_, start_, inside, config_, 1);
  EXPECT_EQ(result.outcome, PlanOutcome::kGoalInvalid);
  EXPECT_EQ(result.message, "goal invalid: in collision with joint box");
  EXPECT_TRUE(result.path.empty());
}

// The wall-clock safety net still ends a search that has no check budget, and says so.
TEST_F(PathPlannerTest, EnclosedGoalWithoutCheckBudgetIsNoPathClockLimited) {
  const JointShell shell(goal_, 0.05, 0.3);
  StateValidity validity(robot_);
  validity.Add(&shell);
  ASSERT_TRUE(validity.IsValid(goal_));
  PathPlannerConfig config = config_;
  config.time_limit_s = 0.2;
  config.max_search_checks = 0;  // only the clock ends the search
  const PlanResult result = PlanPath(validity, start_, goal_, config, 1);
  EXPECT_EQ(result.outcome, PlanOutcome::kNoPath);
  EXPECT_NE(result.message.find("0.2 s wall-clock safety net"), std::string::npos)
      << result.message;
  EXPECT_TRUE(result.clock_limited) << "the clock ended the search, PlanResult must say so";
  EXPECT_TRUE(result.path.empty());
  EXPECT_GE(result.planning_time_s, 0.2);
}

// The check budget, not the clock, ends a fruitless search: the same number of checks and the
// same message on every run.
TEST_F(PathPlannerTest, EnclosedGoalIsNoPathAfterTheCheckBudgetDeterministically) {
  const JointShell shell(goal_, 0.05, 0.3);
  StateValidity validity(robot_);
  validity.Add(&shell);
  PathPlannerConfig config = config_;
  config.time_limit_s = 60.0;
  config.max_search_checks = 5000;
  const PlanResult first = PlanPath(validity, start_, goal_, config, 1);
  const PlanResult second = PlanPath(validity, start_, goal_, config, 1);
  EXPECT_EQ(first.outcome, PlanOutcome::kNoPath);
  EXPECT_NE(first.message.find("within 5000 validity checks"), std::string::npos) << first.message;
  EXPECT_GE(first.validity_checks, 5000);
  EXPECT_FALSE(first.clock_limited) << "the check budget ended it: " << first.message;
  EXPECT_EQ(first.validity_checks, second.validity_checks);
  EXPECT_LT(first.planning_time_s, 30.0) << "the budget, not the 60 s clock, ended it";
}

TEST_F(PathPlannerTest, WrongSizeOrNonFiniteInputIsInvalidInput) {
  const PlanResult short_start = PlanPath(validity_, Eigen::VectorXd::Zero(5), goal_, config_, 1);
  EXPECT_EQ(short_start.outcome, PlanOutcome::kInvalidInput);
  Eigen::VectorXd nan_goal = goal_;
  nan_goal[3] = std::nan("");
  const PlanResult nan = PlanPath(validity_, start_, nan_goal, config_, 1);
  EXPECT_EQ(nan.outcome, PlanOutcome::kInvalidInput);
  EXPECT_EQ(nan.validity_checks, 0);
}

TEST_F(PathPlannerTest, SegmentValidChecksTheSameStatesInBothDirections) {
  std::int64_t forward = 0;
  std::int64_t backward = 0;
  const bool ab = SegmentValid(blocked_, start_, goal_, 0.01, &forward);
  const bool ba = SegmentValid(blocked_, goal_, start_, 0.01, &backward);
  EXPECT_EQ(ab, ba);
  EXPECT_EQ(forward, backward);
  // Free: both ends and every state in between are checked.
  std::int64_t free_checks = 0;
  EXPECT_TRUE(SegmentValid(validity_, start_, goal_, 0.5, &free_checks));
  EXPECT_EQ(free_checks, static_cast<int>(std::ceil((goal_ - start_).norm() / 0.5)) + 1);
}

TEST_F(PathPlannerTest, CoarseToFineChecksTheEndsThenHalvesTheStride) {
  // start_ < goal_ lexicographically, so start_ is the canonical first end. Its length over 8
  // steps: ends 0 and 8, then 4, then 2 and 6, then the odd ones.
  RecordingChecker recorder;
  StateValidity validity(robot_);
  validity.Add(&recorder);
  const double length = (goal_ - start_).norm();
  ASSERT_TRUE(
      SegmentValid(validity, start_, goal_, length / 7.5, nullptr, SegmentOrder::kCoarseToFine));
  EXPECT_EQ(StepIndices(recorder.asked, start_, goal_, 8),
            (std::vector<int>{0, 8, 4, 2, 6, 1, 3, 5, 7}));
  // 6 steps: the stride starts at 4, the smallest power of two with 2 stride >= 6.
  recorder.asked.clear();
  ASSERT_TRUE(
      SegmentValid(validity, start_, goal_, length / 5.5, nullptr, SegmentOrder::kCoarseToFine));
  EXPECT_EQ(StepIndices(recorder.asked, start_, goal_, 6), (std::vector<int>{0, 6, 4, 2, 1, 3, 5}));
}

TEST_F(PathPlannerTest, CoarseToFineChecksTheSequentialStatesEachOnce) {
  RecordingChecker recorder;
  StateValidity validity(robot_);
  validity.Add(&recorder);
  const double length = (goal_ - start_).norm();
  for (int steps = 1; steps <= 70; ++steps) {
    const double resolution = length / (steps - 0.5);
    recorder.asked.clear();
    std::int64_t sequential_checks = 0;
    ASSERT_TRUE(SegmentValid(validity, goal_, start_, resolution, &sequential_checks));
    std::vector<Eigen::VectorXd> sequential = recorder.asked;
    recorder.asked.clear();
    std::int64_t coarse_checks = 0;
    ASSERT_TRUE(SegmentValid(validity, goal_, start_, resolution, &coarse_checks,
                             SegmentOrder::kCoarseToFine));
    ASSERT_EQ(coarse_checks, sequential_checks) << steps << " steps";
    ASSERT_EQ(recorder.asked.size(), sequential.size()) << steps << " steps";
    // The same states, bit for bit, each once.
    const auto less = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(),
                                          b.data() + b.size());
    };
    std::sort(sequential.begin(), sequential.end(), less);
    std::sort(recorder.asked.begin(), recorder.asked.end(), less);
    EXPECT_EQ(recorder.asked, sequential) << steps << " steps";
    EXPECT_EQ(std::adjacent_find(recorder.asked.begin(), recorder.asked.end()),
              recorder.asked.end())
        << "a state checked twice at " << steps << " steps";
  }
}

TEST_F(PathPlannerTest, CoarseToFineGivesTheSequentialAnswerWithFewerChecksOnABlockedLine) {
  // Pan sweeps from -1.2 to 1.2 at lift -1.57; a box over pan (c - 0.05, c + 0.05) blocks a
  // stretch of it wherever c lies, or nothing when c is beyond the segment.
  std::int64_t sequential_total = 0;
  std::int64_t coarse_total = 0;
  for (double c = -1.3; c <= 1.3; c += 0.1) {
    const JointBox box(Q(c - 0.05, -2.1, -10, -10, -10, -10), Q(c + 0.05, -1.0, 10, 10, 10, 10));
    StateValidity validity(robot_);
    validity.Add(&box);
    std::int64_t sequential = 0;
    std::int64_t coarse = 0;
    const bool expected = SegmentValid(validity, start_, goal_, 0.01, &sequential);
    EXPECT_EQ(SegmentValid(validity, start_, goal_, 0.01, &coarse, SegmentOrder::kCoarseToFine),
              expected)
        << "box at pan " << c;
    sequential_total += sequential;
    coarse_total += coarse;
  }
  EXPECT_LT(coarse_total, sequential_total) << "coarse to fine should find the boxes sooner";
}

}  // namespace
}  // namespace nbv::motion
