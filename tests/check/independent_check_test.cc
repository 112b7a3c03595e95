// Every planner, both robots: each returned trajectory is re-checked by the independent checker
// (client/check/trajectory_check.h: its own map reader, its own RK4 integrator at 1 ms, exact
// point-to-square distances), not by the planning core's own validator.
//
// Tolerances: the core propagates first order in closed form and second order with exact wheel
// speeds and RK4 at 0.1 s between saturation kinks; RK4's error at 0.1 s with |omega| <= 2.33
// rad/s is below 1e-7 m per step, so over a trajectory of a few hundred steps the two agree to
// well under kStateTolerance = 1e-5 (m, rad, m/s). The core's checker is conservative (it accepts
// a point only when a lower bound of its clearance is >= radius), so the true clearance is
// >= radius; the checker samples every 1 ms (<= 0.7 mm apart, so it can miss at most 0.35 mm of a
// dip between samples, which only makes the sampled minimum larger) and the state tolerance moves
// the disc by at most 1e-5 m: kClearanceEps = 1e-4 m is that plus headroom.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "client/check/trajectory_check.h"
#include "gtest/gtest.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/plan/plan.h"
#include "lcplan/plan/problems.h"
#include "ompl/util/Console.h"
#include "tests/support/check_trajectory.h"

namespace lcplan {
namespace {

constexpr double kStateTolerance = 1e-5;  // the checker's default
constexpr double kClearanceEps = 1e-4;
constexpr int kProblems = 3;
constexpr std::uint64_t kMaxIterations = 4000;
const char* const kPlanners[] = {"dirt_rand", "dirt_lc", "dirt_ma", "rrt_lc", "sst", "rrt"};
const char* const kMap = "/data/maps/Berlin_0_256.map";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class IndependentCheck : public ::testing::TestWithParam<const char*> {};

TEST_P(IndependentCheck, EveryPlannersTrajectoriesPassForBothRobots) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string root = LCPLAN_SOURCE_DIR;
  check::Grid grid;
  std::string error;
  ASSERT_TRUE(check::ParseMovingAiGrid(ReadFile(root + kMap), 0.1, &grid, &error)) << error;
  auto map = map::LoadMovingAiMap(root + kMap);
  ASSERT_TRUE(map.ok()) << map.status();
  auto bundle = bundle::Bundle::Build(*std::move(map), bundle::BundleOptions{});
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  const std::string robot_name = GetParam();
  const bool second = robot_name == std::string("second_order");
  auto controller = learn::Controller::Load(root + "/models/" + robot_name + ".lcm");
  ASSERT_TRUE(controller.ok()) << controller.status();
  plan::PlanWorld world;
  world.bundle = *bundle;
  world.controller = *controller;
  world.robot = (*controller)->robot();
  plan::ProblemOptions po;
  po.min_separation_m = 10.0;
  auto problems = plan::GenerateProblems(world, kProblems, /*seed=*/7, po);
  ASSERT_TRUE(problems.ok()) << problems.status();

  // The robots as README.md specifies them, written down independently of core/dynamics.
  check::RobotModel robot;
  robot.system = second ? check::System::kSecondOrder : check::System::kFirstOrder;
  check::CheckOptions options;
  options.state_tolerance = kStateTolerance;
  options.clearance_eps_m = kClearanceEps;
  int checked = 0, exact = 0;
  double worst_error = 0.0, least_clearance = 1e9;
  for (const char* planner : kPlanners) {
    for (int i = 0; i < kProblems; ++i) {
      plan::PlanQuery q;
      q.planner = planner;
      q.start = (*problems)[i].start;
      q.goal = (*problems)[i].goal;
      q.budget_ms = 120000.0;  // the iteration cap ends the run, not the clock
      q.max_iterations = kMaxIterations;
      q.seed = 11 + i;
      auto valid = plan::ValidQuery::Create(world, q);
      ASSERT_TRUE(valid.ok()) << valid.status();
      const plan::PlanResult r = plan::Plan(world, *valid, nullptr, nullptr);
      if (r.trajectory.empty()) continue;
      ++checked;
      exact += r.outcome == plan::Outcome::kExactSolution;
      const check::CheckResult c = check::CheckTrajectory(
          grid, robot, testing::ToCheckTrajectory(r.trajectory, second), options);
      EXPECT_EQ(c.verdict, check::Verdict::kValid)
          << robot_name << " " << planner << " problem " << i << ": " << c.detail;
      EXPECT_GE(c.min_clearance_m, robot.radius_m - kClearanceEps);
      EXPECT_NEAR(c.duration_s, r.trajectory.cost_s(), 1e-9);
      worst_error = std::max(worst_error, c.max_state_error);
      least_clearance = std::min(least_clearance, c.min_clearance_m);
    }
  }
  // Not vacuous: most runs return a trajectory, and some reach the goal.
  EXPECT_GE(checked, 12) << "too few trajectories to check";
  EXPECT_GE(exact, 6);
  std::printf(
      "%s: %d trajectories checked (%d exact), worst state error %.3g, least clearance %.4f m\n",
      robot_name.c_str(), checked, exact, worst_error, least_clearance);
}

INSTANTIATE_TEST_SUITE_P(Robots, IndependentCheck,
                         ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan
