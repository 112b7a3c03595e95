// DIRT's heuristic and its edge mixture, checked against the real dynamics:
// - SpeedAwareBoundS never exceeds the time a real second-order trajectory takes to reach a goal
//   (admissible), is nearly met by driving straight at full acceleration (tight), and equals the
//   straight-line bound for the first-order robot and at top speed;
// - random_fraction hands the expander the share of each batch it promises.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include "core/plan/dirt.h"
#include "core/plan/expanders/expander.h"
#include "core/plan/goal.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/dynamics/ompl_space.h"

namespace lcplan::plan {
namespace {

using dynamics::Control;
using dynamics::Robot;
using dynamics::State;

GoalSpec GoalAt(const State& s, double tolerance_m) {
  GoalSpec g;
  g.x_m = s.x;
  g.y_m = s.y;
  g.tolerance_m = tolerance_m;
  return g;
}

TEST(SpeedAwareBound, NeverExceedsTheTimeARealTrajectoryTakes) {
  const Robot robot{dynamics::SecondOrderParams{}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-0.7, 0.7), accel(-0.2, 0.2);
  std::uniform_int_distribution<int> steps(1, 50);
  int checked = 0, tighter = 0;
  for (int trial = 0; trial < 300; ++trial) {
    State start;
    start.theta = speed(rng);
    start.v_left = speed(rng);
    start.v_right = speed(rng);
    State x = start;
    int elapsed_steps = 0;
    std::vector<State> states;
    for (int segment = 0; segment < 6; ++segment) {
      robot.Propagate(x, Control{accel(rng), accel(rng)}, steps(rng), &states);
      for (std::size_t k = 1; k < states.size(); ++k) {
        const double t_s = (elapsed_steps + static_cast<double>(k)) * robot.step_s();
        const GoalSpec goal = GoalAt(states[k], 0.05);
        const double bound = SpeedAwareBoundS(robot, goal, start);
        ASSERT_LE(bound, t_s + 1e-9)
            << "trial " << trial << " segment " << segment << " step " << k;
        EXPECT_GE(bound, StraightLineBoundS(robot, goal, start) - 1e-12);
        tighter += bound > StraightLineBoundS(robot, goal, start) + 1e-3 ? 1 : 0;
        ++checked;
        // A goal that also asks for slow wheels, met by this state: still never above t.
        GoalSpec slow = goal;
        slow.wheel_speed_tolerance_mps =
            std::max(std::abs(states[k].v_left), std::abs(states[k].v_right));
        ASSERT_LE(SpeedAwareBoundS(robot, slow, start), t_s + 1e-9)
            << "trial " << trial << " segment " << segment << " step " << k << " (slow goal)";
        EXPECT_GE(SpeedAwareBoundS(robot, slow, start), bound - 1e-12);
      }
      elapsed_steps += static_cast<int>(states.size()) - 1;
      x = states.back();
    }
  }
  EXPECT_GT(checked, 10000);
  // Most random states are below top speed, where the bound is the tighter one.
  EXPECT_GT(tighter, checked / 2);
}

TEST(SpeedAwareBound, IsNearlyMetByFullAccelerationStraightAhead) {
  const Robot robot{dynamics::SecondOrderParams{}};
  const State start;  // at rest, heading +x
  for (int n : {5, 20, 35, 60, 120}) {
    const State end = robot.Propagate(start, Control{0.2, 0.2}, n);
    const double t_s = n * robot.step_s();
    const double bound = SpeedAwareBoundS(robot, GoalAt(end, 1e-6), start);
    EXPECT_LE(bound, t_s + 1e-9) << n;
    EXPECT_GE(bound, t_s - 0.06) << n;  // only the integrator's discretisation apart
  }
  // From rest, 10 m: 3.5 s to reach 0.7 m/s over 1.225 m, then 8.775 m at 0.7 m/s.
  State far;
  far.x = 10.0;
  EXPECT_NEAR(SpeedAwareBoundS(robot, GoalAt(far, 1e-9), start), 3.5 + 8.775 / 0.7, 1e-6);
  // The same 10 m ending at rest: 3.5 s up and 3.5 s down over 2.45 m, 7.55 m at 0.7 m/s.
  GoalSpec stop = GoalAt(far, 1e-9);
  stop.wheel_speed_tolerance_mps = 0.0;
  EXPECT_NEAR(SpeedAwareBoundS(robot, stop, start), 7.0 + 7.55 / 0.7, 1e-6);
  // At top speed 0.5 m before a goal that must be reached at rest: slowing down takes 3.5 s.
  State fast;
  fast.v_left = fast.v_right = 0.7;
  State near;
  near.x = 0.5;
  GoalSpec stop_near = GoalAt(near, 1e-9);
  stop_near.wheel_speed_tolerance_mps = 0.0;
  EXPECT_NEAR(SpeedAwareBoundS(robot, stop_near, fast), 3.5, 1e-6);
  // Braking straight ahead from top speed to rest nearly meets it.
  const State braked = robot.Propagate(fast, Control{-0.2, -0.2}, 35);
  GoalSpec at_braked = GoalAt(braked, 1e-6);
  at_braked.wheel_speed_tolerance_mps = 1e-6;
  EXPECT_LE(SpeedAwareBoundS(robot, at_braked, fast), 3.5 + 1e-9);
  EXPECT_GE(SpeedAwareBoundS(robot, at_braked, fast), 3.5 - 0.06);
}

TEST(SpeedAwareBound, EqualsTheStraightLineBoundAtTopSpeedAndForFirstOrder) {
  const Robot second{dynamics::SecondOrderParams{}};
  const Robot first{dynamics::FirstOrderParams{}};
  State fast;
  fast.v_left = fast.v_right = -0.7;  // top speed backwards counts too
  State goal_state;
  goal_state.x = 7.0;
  goal_state.y = -3.0;
  const GoalSpec goal = GoalAt(goal_state, 0.5);
  EXPECT_DOUBLE_EQ(SpeedAwareBoundS(second, goal, fast), StraightLineBoundS(second, goal, fast));
  const State rest;
  EXPECT_DOUBLE_EQ(SpeedAwareBoundS(first, goal, rest), StraightLineBoundS(first, goal, rest));
  EXPECT_EQ(SpeedAwareBoundS(second, GoalAt(rest, 0.5), rest), 0.0);  // inside the goal
}

// Real random edges, recording how many edges DIRT asked for at each call.
class RecordingExpander : public Expander {
 public:
  RecordingExpander(const Robot& robot, std::vector<std::pair<int, bool>>* calls)
      : random_(robot), calls_(calls) {}
  void Expand(const State& from, int count, bool first, Rng& rng, std::vector<Edge>* out) override {
    calls_->push_back({count, first});
    random_.Expand(from, count, first, rng, out);
  }

 private:
  RandomExpander random_;
  std::vector<std::pair<int, bool>>* calls_;
};

// Runs DIRT for `iterations` in an obstacle-free 40 m square with the recording expander. With
// `calls_at_solution`, stores the number of calls made when the first exact solution came (-1:
// none).
std::vector<std::pair<int, bool>> Calls(double random_fraction, int iterations,
                                        double refine_random_fraction = -1.0,
                                        int* calls_at_solution = nullptr) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Robot robot{dynamics::SecondOrderParams{}};
  auto si = dynamics::MakeSpaceInformation(robot, {0.0, 40.0, 0.0, 40.0});
  si->setStateValidityChecker([](const ompl::base::State*) { return true; });
  si->setup();
  std::vector<std::pair<int, bool>> calls;
  DirtParams params;
  params.blossom = 8;
  params.random_fraction = random_fraction;
  params.refine_random_fraction = refine_random_fraction;
  auto dirt = std::make_shared<Dirt>(si, robot, std::make_unique<RecordingExpander>(robot, &calls),
                                     /*seed=*/3, params);
  if (calls_at_solution != nullptr) {
    *calls_at_solution = -1;
    dirt->SetImprovementCallback([&](const ompl::control::PathControl&, double, std::uint64_t) {
      if (*calls_at_solution < 0) *calls_at_solution = static_cast<int>(calls.size());
    });
  }
  auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
  ompl::base::ScopedState<> start(si);
  State s;
  s.x = s.y = 2.0;
  dynamics::ToOmpl(robot, s, start.get());
  pdef->addStartState(start);
  GoalSpec goal;
  goal.x_m = goal.y_m = 38.0;
  pdef->setGoal(std::make_shared<SpecGoal>(si, robot, goal));
  dirt->setProblemDefinition(pdef);
  dirt->setup();
  int n = 0;
  dirt->solve(ompl::base::PlannerTerminationCondition([&] { return ++n > iterations; }));
  return calls;
}

TEST(DirtRandomFraction, GivesTheExpanderItsShareOfEveryBatch) {
  const auto all_learned = Calls(0.0, 3000);
  ASSERT_GT(all_learned.size(), 100u);
  for (const auto& [count, first] : all_learned) EXPECT_EQ(count, first ? 8 : 1);

  EXPECT_TRUE(Calls(1.0, 3000).empty());  // every edge random: the expander is never asked

  const auto half = Calls(0.5, 3000);
  int first_calls = 0, first_edges = 0, single_calls = 0;
  for (const auto& [count, first] : half) {
    EXPECT_GE(count, 1);
    if (first) {
      ++first_calls;
      first_edges += count;
    } else {
      ++single_calls;
    }
  }
  ASSERT_GT(first_calls, 50);
  // A blossom of 8 with each edge random at 1/2: 4 learned on average (slightly more given >= 1).
  const double mean = static_cast<double>(first_edges) / first_calls;
  EXPECT_GT(mean, 3.5);
  EXPECT_LT(mean, 4.6);
  EXPECT_GT(single_calls, 0);
}

TEST(DirtRandomFraction, TheRefineShareTakesOverAtTheFirstSolution) {
  // Learned-only until the first exact solution, random-only after it: the expander makes every
  // call before the solution and none after.
  int at_solution = -1;
  const auto calls = Calls(0.0, 6000, 1.0, &at_solution);
  ASSERT_GT(at_solution, 10) << "no solution within 6000 iterations";
  EXPECT_EQ(static_cast<int>(calls.size()), at_solution);
  // The other way round: random until the solution, the expander's edges only after it.
  const auto after = Calls(1.0, 6000, 0.0, &at_solution);
  ASSERT_GE(at_solution, 0) << "no solution within 6000 iterations";
  EXPECT_EQ(at_solution, 0);
  EXPECT_GT(after.size(), 10u);
}

}  // namespace
}  // namespace lcplan::plan
