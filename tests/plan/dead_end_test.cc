// dirt_ma in front of a dead end: the straight line from start to goal runs into a cup whose
// bottom hides the goal, so DIRT's Euclidean heuristic pulls every planner into the cup. The
// medial-axis edge follows the graph's cost-to-go around it; dirt_ma must get out within a bounded
// number of iterations for (almost) every seed, for both robots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/map/cost_to_go.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {
namespace {

// 30 m x 16 m, 0.1 m cells. A cup of 0.4 m thick walls opening towards the start (left): inner
// box x in [12, 20] m, y in [3, 13] m; the goal lies just right of the cup's bottom wall.
std::shared_ptr<const bundle::Bundle> CupBundle() {
  const int w = 300, h = 160;
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h, 0);
  const auto block = [&](double x0, double y0, double x1, double y1) {
    for (int r = static_cast<int>(y0 * 10); r < static_cast<int>(y1 * 10); ++r) {
      for (int c = static_cast<int>(x0 * 10); c < static_cast<int>(x1 * 10); ++c) {
        cells[static_cast<size_t>(r) * w + c] = 1;
      }
    }
  };
  block(12.0, 2.6, 20.4, 3.0);    // bottom arm
  block(12.0, 13.0, 20.4, 13.4);  // top arm
  block(20.0, 2.6, 20.4, 13.4);   // the cup's bottom, between the arms
  auto grid = map::GridMap::Create("cup", w, h, 0.1, std::move(cells));
  EXPECT_TRUE(grid.ok()) << grid.status();
  auto bundle = bundle::Bundle::Build(*std::move(grid), bundle::BundleOptions{});
  EXPECT_TRUE(bundle.ok()) << bundle.status();
  return *bundle;
}

// The cup with the shipped model `model` (first_order, second_order) and its robot.
void CupWorld(const char* model, PlanWorld* world) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto controller =
      learn::Controller::Load(std::string(LCPLAN_SOURCE_DIR) + "/models/" + model + ".lcm");
  ASSERT_TRUE(controller.ok()) << controller.status();
  world->bundle = CupBundle();
  world->controller = *controller;
  world->robot = (*controller)->robot();
}

// From the open side, left of the cup, to just behind its bottom; ends at the first solution or
// after `iterations`.
PlanQuery CupQuery(const char* planner, int seed, std::uint64_t iterations) {
  PlanQuery q;
  q.planner = planner;
  q.start = {3.0, 8.0, 0.0};
  q.goal.x_m = 21.5;
  q.goal.y_m = 8.0;
  q.budget_ms = 60000;  // the iteration cap decides, not the clock
  q.max_iterations = iterations;
  q.stop_at_first_solution = true;
  q.seed = static_cast<std::uint64_t>(seed);
  return q;
}

class DeadEnd : public ::testing::TestWithParam<const char*> {};

TEST_P(DeadEnd, DirtMaGetsAroundTheCup) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(CupWorld(GetParam(), &world));
  constexpr int kSeeds = 10;
  constexpr std::uint64_t kIterations = 3000;
  int solved = 0;
  std::vector<std::string> failures;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const PlanQuery q = CupQuery("dirt_ma", seed, kIterations);
    absl::StatusOr<ValidQuery> valid = ValidQuery::Create(world, q);
    ASSERT_TRUE(valid.ok()) << valid.status();
    const PlanResult r = Plan(world, *valid, nullptr, nullptr);
    if (r.outcome == Outcome::kExactSolution) {
      ++solved;
    } else {
      failures.push_back(absl::StrCat("seed ", seed, ": ", OutcomeName(r.outcome), " after ",
                                      r.stats.iterations, " iterations"));
    }
  }
  EXPECT_GE(solved, kSeeds - 1) << absl::StrJoin(failures, "\n");
}

// Random-control DIRT pulled into the cup by the straight-line heuristic: with the map's cost-to-go
// bound (map_heuristic=1) the heuristic itself leads around the cup. Every returned
// trajectory also checks the bound's contract: from each state, the rest of the trajectory is at
// least LowerBoundM long.
TEST_P(DeadEnd, TheMapHeuristicLeadsRandomControlsAroundTheCup) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(CupWorld(GetParam(), &world));
  constexpr int kSeeds = 40;
  constexpr std::uint64_t kIterations = 6000;
  int solved[2] = {0, 0};
  std::vector<double> first_iterations[2];
  for (int with_map = 0; with_map <= 1; ++with_map) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      PlanQuery q = CupQuery("dirt_rand", seed, kIterations);
      q.params["map_heuristic"] = with_map ? "1" : "0";
      absl::StatusOr<ValidQuery> valid = ValidQuery::Create(world, q);
      ASSERT_TRUE(valid.ok()) << valid.status();
      const PlanResult r = Plan(world, *valid, nullptr, nullptr);
      first_iterations[with_map].push_back(r.outcome == Outcome::kExactSolution
                                               ? r.stats.first_solution_iteration.value_or(0)
                                               : kIterations);
      if (r.outcome != Outcome::kExactSolution) continue;
      ++solved[with_map];
      const map::CostToGo field = map::CostToGo::Compute(
          world.bundle->distance_field(), q.goal.x_m, q.goal.y_m, q.goal.tolerance_m,
          world.bundle->options().radius_m, q.start.x, q.start.y);
      std::vector<dynamics::State> states = {r.trajectory.states.front()};
      for (std::size_t i = 0; i + 1 < r.trajectory.states.size(); ++i) {
        std::vector<dynamics::State> edge;
        world.robot.Propagate(r.trajectory.states[i], r.trajectory.controls[i],
                              r.trajectory.steps[i], &edge);
        states.insert(states.end(), edge.begin() + 1, edge.end());
      }
      double rest_m = 0.0;
      for (std::size_t k = states.size() - 1; k-- > 0;) {
        rest_m += std::hypot(states[k + 1].x - states[k].x, states[k + 1].y - states[k].y);
        ASSERT_LE(field.LowerBoundM(states[k].x, states[k].y), rest_m + 1e-9)
            << "seed " << seed << ", step " << k;
      }
    }
  }
  std::sort(first_iterations[0].begin(), first_iterations[0].end());
  std::sort(first_iterations[1].begin(), first_iterations[1].end());
  // Medians of the iterations to the first solution (the cap where none was found).
  const double without = first_iterations[0][kSeeds / 2], with = first_iterations[1][kSeeds / 2];
  std::printf(
      "dirt_rand in the cup, straight line / map heuristic: solved %d / %d of %d, median "
      "first-solution iteration %g / %g\n",
      solved[0], solved[1], kSeeds, without, with);
  EXPECT_GE(solved[1], solved[0]) << "of " << kSeeds << " seeds, with the map heuristic vs without";
  EXPECT_LT(with, without) << "median iterations to the first solution";
}

INSTANTIATE_TEST_SUITE_P(Robots, DeadEnd, ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::plan
