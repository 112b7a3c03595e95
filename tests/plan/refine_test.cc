// The refinement attempts (core/plan/refine.h), both robots, on hand-made slow zig-zags in an open
// rectangle: every accepted attempt is strictly shorter, re-propagates into the goal and passes
// the edge validator at its own times; first order reaches the straight line's time; the same
// seed gives the same path; a barrier that opens late holds every refined path back until then.
#include "core/plan/refine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {
namespace {

using dynamics::State;

dynamics::Robot RobotOf(bool second_order) {
  return second_order ? dynamics::Robot(dynamics::SecondOrderParams{})
                      : dynamics::Robot(dynamics::FirstOrderParams{});
}

// A slow weave: first order, wheel speeds alternating 0.45/0.25 and 0.25/0.45 m/s; second order,
// speeding up, weaving by wheel accelerations, then slowing down.
std::vector<Edge> Weave(bool second_order) {
  std::vector<Edge> edges;
  for (int k = 0; k < 14; ++k) {
    const bool left = k % 2 == 0;
    if (!second_order) {
      edges.push_back({{left ? 0.25 : 0.45, left ? 0.45 : 0.25}, 20 + (k % 3) * 5});
    } else if (k < 3) {
      edges.push_back({{0.05, 0.05}, 25});
    } else {
      edges.push_back({{left ? -0.03 : 0.03, left ? 0.03 : -0.03}, 20 + (k % 3) * 5});
    }
  }
  return edges;
}

long Steps(const std::vector<Edge>& edges) {
  long n = 0;
  for (const Edge& e : edges) n += e.steps;
  return n;
}

State EndOf(const dynamics::Robot& robot, const State& start, const std::vector<Edge>& edges) {
  State s = start;
  for (const Edge& e : edges) s = robot.Propagate(s, e.control, e.steps);
  return s;
}

// The open rectangle [0, 60] x [0, 30] for a disc of 0.3 m, states within the robot's bounds;
// with a gate, the half-plane x > gate.x_m is closed until step gate.open_step (a barrier that
// opens at a time: a faster path must still wait for it).
struct Gate {
  double x_m = 1e9;
  long open_step = 0;
};
Refiner::EdgeValidFn Validator(const dynamics::Robot& robot, Gate gate) {
  return [&robot, gate](const std::vector<State>& states, long start_steps) {
    for (std::size_t k = 0; k < states.size(); ++k) {
      const State& s = states[k];
      if (!robot.IsValidState(s) || s.x < 0.3 || s.x > 59.7 || s.y < 0.3 || s.y > 29.7) {
        return false;
      }
      if (s.x > gate.x_m && start_steps + static_cast<long>(k) < gate.open_step) return false;
    }
    return true;
  };
}

// Every edge of `edges` from `start` passes `valid` at its own time, and the path ends in `goal`.
void ExpectValidIntoGoal(const dynamics::Robot& robot, const State& start,
                         const std::vector<Edge>& edges, const Refiner::EdgeValidFn& valid,
                         const GoalSpec& goal) {
  State s = start;
  long steps = 0;
  std::vector<State> traj;
  for (const Edge& e : edges) {
    s = robot.Propagate(s, e.control, e.steps, &traj);
    EXPECT_TRUE(valid(traj, steps));
    steps += e.steps;
  }
  EXPECT_TRUE(GoalSatisfied(goal, s));
}

class RefineTest : public ::testing::TestWithParam<bool> {
 protected:
  dynamics::Robot robot_ = RobotOf(GetParam());
  State start_{2.0, 10.0, 0.0};
  std::vector<Edge> weave_ = Weave(GetParam());
  GoalSpec goal_ = [this] {
    const State end = EndOf(robot_, start_, weave_);
    GoalSpec g;
    g.x_m = end.x;
    g.y_m = end.y;
    g.tolerance_m = 0.5;
    return g;
  }();

  // `attempts` attempts from `seed`; checks each accepted one. Returns the final path.
  std::vector<Edge> Refine(std::uint64_t seed, int attempts, Gate gate, int* accepted) {
    const Refiner::EdgeValidFn valid = Validator(robot_, gate);
    Refiner refiner(robot_);
    Rng rng(seed);
    std::vector<Edge> edges = weave_;
    *accepted = 0;
    for (int a = 0; a < attempts; ++a) {
      const long before = Steps(edges);
      std::vector<Edge> tried = edges;
      if (!refiner.Attempt(start_, goal_, valid, rng, &tried)) {
        EXPECT_EQ(Steps(tried), before) << "a refused attempt leaves the path alone";
        continue;
      }
      ++*accepted;
      EXPECT_LT(Steps(tried), before) << "attempt " << a;
      ExpectValidIntoGoal(robot_, start_, tried, valid, goal_);
      edges = std::move(tried);
    }
    return edges;
  }
};

TEST_P(RefineTest, AcceptedAttemptsAreShorterValidAndEndInTheGoal) {
  int accepted = 0;
  const std::vector<Edge> refined = Refine(1, 600, Gate{}, &accepted);
  const double before_s = Steps(weave_) * robot_.step_s();
  const double after_s = Steps(refined) * robot_.step_s();
  RecordProperty("before_s", std::to_string(before_s));
  RecordProperty("after_s", std::to_string(after_s));
  const State end = EndOf(robot_, start_, weave_);
  const double straight_s = std::hypot(end.x - start_.x, end.y - start_.y) / robot_.max_speed_mps();
  RecordProperty("straight_s", std::to_string(straight_s));
  EXPECT_GT(accepted, 20);
  // A slow weave has a lot to take off: first order down to the straight line's time at top
  // speed (34.5 s -> 16.6 s, the line 16.6 s), second order (which must speed up from rest and
  // steer by accelerations) at least a sixth (34.5 s -> 19.8 s).
  if (robot_.system() == dynamics::System::kFirstOrder) {
    EXPECT_LT(after_s, 1.05 * straight_s) << before_s << " s -> " << after_s << " s";
  } else {
    EXPECT_LT(after_s, 0.85 * before_s) << before_s << " s -> " << after_s << " s";
  }
}

TEST_P(RefineTest, TheSameSeedGivesTheSamePath) {
  int a = 0, b = 0;
  const std::vector<Edge> one = Refine(7, 150, Gate{}, &a);
  const std::vector<Edge> two = Refine(7, 150, Gate{}, &b);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(a, b);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].steps, two[i].steps);
    EXPECT_EQ(one[i].control.left, two[i].control.left);
    EXPECT_EQ(one[i].control.right, two[i].control.right);
  }
}

// Times are checked where the edges now are: a gate half way that opens only 2 s before the weave
// gets there keeps every refined path behind it until then (checked inside Refine by the same
// validator at the steps it counts itself), and the rest is still shortened.
TEST_P(RefineTest, EdgesAreCheckedAtTheirNewTimes) {
  std::vector<State> traj;
  State s = start_;
  long steps = 0;
  Gate gate;
  gate.x_m = 0.5 * (start_.x + EndOf(robot_, start_, weave_).x);
  for (const Edge& e : weave_) {
    s = robot_.Propagate(s, e.control, e.steps, &traj);
    for (std::size_t k = 0; k < traj.size() && gate.open_step == 0; ++k) {
      if (traj[k].x > gate.x_m) gate.open_step = steps + static_cast<long>(k) - 20;
    }
    steps += e.steps;
  }
  ASSERT_GT(gate.open_step, 0);
  int accepted = 0;
  const std::vector<Edge> refined = Refine(3, 600, gate, &accepted);
  const std::vector<Edge> free = Refine(3, 600, Gate{}, &accepted);
  EXPECT_LT(Steps(refined), Steps(weave_));
  // Behind the gate until it opens: the gated path cannot be as short as the free one.
  EXPECT_GT(Steps(refined), Steps(free));
  EXPECT_GE(Steps(refined), gate.open_step);
}

INSTANTIATE_TEST_SUITE_P(BothRobots, RefineTest, ::testing::Values(false, true),
                         [](const auto& info) {
                           return info.param ? "SecondOrder" : "FirstOrder";
                         });

}  // namespace
}  // namespace lcplan::plan
