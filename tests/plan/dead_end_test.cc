// dirt_ma in front of a dead end: the straight line from start to goal runs into a cup whose
// bottom hides the goal, so DIRT's Euclidean heuristic pulls every planner into the cup. The
// medial-axis edge follows the graph's cost-to-go around it; dirt_ma must get out within a bounded
// number of iterations for (almost) every seed, for both robots.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/map/cost_to_go.h"
#include "lcplan/plan/plan.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {
namespace {

// 30 m x 16 m, 0.1 m cells. A cup of 0.4 m thick walls opening towards the start (left): inner
// box x in [12, 20] m, y in [3, 13] m; the goal lies just right of the cup's bottom wall.
std::shared_ptr<const bundle::Bundle> CupBundle(bool with_bottom = true) {
  const int w = 300, h = 160;
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h, 0);
  const auto block = [&](double x0, double y0, double x1, double y1) {
    for (int r = static_cast<int>(y0 * 10); r < static_cast<int>(y1 * 10); ++r) {
      for (int c = static_cast<int>(x0 * 10); c < static_cast<int>(x1 * 10); ++c) {
        cells[static_cast<size_t>(r) * w + c] = 1;
      }
    }
  };
  block(12.0, 2.6, 20.4, 3.0);                    // bottom arm
  block(12.0, 13.0, 20.4, 13.4);                  // top arm
  if (with_bottom) block(20.0, 2.6, 20.4, 13.4);  // the cup's bottom, between the arms
  auto grid = map::GridMap::Create("cup", w, h, 0.1, std::move(cells));
  EXPECT_TRUE(grid.ok()) << grid.status();
  auto bundle = bundle::Bundle::Build(*std::move(grid), bundle::BundleOptions{});
  EXPECT_TRUE(bundle.ok()) << bundle.status();
  return *bundle;
}

// The cup with the shipped model `model` (first_order, second_order) and its robot.
void CupWorld(const char* model, PlanWorld* world, bool with_bottom = true) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto controller =
      learn::Controller::Load(std::string(LCPLAN_SOURCE_DIR) + "/models/" + model + ".lcm");
  ASSERT_TRUE(controller.ok()) << controller.status();
  world->bundle = CupBundle(with_bottom);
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

// Iterations to the first solution of `planner` in the cup for seeds 1..kSeeds, capped at
// `iterations` (the cap where none was found); the count solved into *solved.
std::vector<std::uint64_t> FirstSolutionIterations(const PlanWorld& world, const char* planner,
                                                   int seeds, std::uint64_t iterations,
                                                   int* solved) {
  std::vector<std::uint64_t> first;
  *solved = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const PlanQuery q = CupQuery(planner, seed, iterations);
    absl::StatusOr<ValidQuery> valid = ValidQuery::Create(world, q);
    EXPECT_TRUE(valid.ok()) << valid.status();
    if (!valid.ok()) return first;
    const PlanResult r = Plan(world, *valid, nullptr, nullptr);
    const bool exact = r.outcome == Outcome::kExactSolution;
    *solved += exact ? 1 : 0;
    first.push_back(exact ? r.stats.first_solution_iteration.value_or(0) : iterations);
  }
  return first;
}

// The medial-axis edge is what gets dirt_ma out: at a cap where dirt_ma solves (almost) every
// seed, the same seeds with the same cap leave random-control DIRT in the cup for most of them, by
// a margin of 5 seeds; for first order, dirt_lc too (the same learned controls without the
// medial-axis edge). Measured (first-solution iterations, seeds 1..10): first order dirt_ma
// 47..185, dirt_lc 196..2755, dirt_rand 1998..6708; second order dirt_ma 30..620 and 1093,
// dirt_lc 67..1050 (second-order learned controls leave the cup nearly as well without the medial
// axis), dirt_rand 450..3391.
TEST_P(DeadEnd, DirtMaGetsAroundTheCup) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(CupWorld(GetParam(), &world));
  constexpr int kSeeds = 10;
  constexpr int kMargin = 5;
  const bool second = std::string(GetParam()) == "second_order";
  const std::uint64_t cap = second ? 700 : 250;
  std::vector<const char*> planners = {"dirt_ma", "dirt_rand"};
  if (!second) planners.push_back("dirt_lc");
  std::vector<int> solved(planners.size(), 0);
  for (std::size_t k = 0; k < planners.size(); ++k) {
    const std::vector<std::uint64_t> first =
        FirstSolutionIterations(world, planners[k], kSeeds, cap, &solved[k]);
    std::string line;
    for (std::uint64_t f : first) absl::StrAppend(&line, " ", f);
    std::printf("%s %s: %d of %d seeds solved within %llu iterations; first solutions at%s\n",
                GetParam(), planners[k], solved[k], kSeeds, static_cast<unsigned long long>(cap),
                line.c_str());
  }
  EXPECT_GE(solved[0], kSeeds - 1) << "dirt_ma";
  for (std::size_t k = 1; k < planners.size(); ++k) {
    EXPECT_LE(solved[k], solved[0] - kMargin) << planners[k] << ", the control, vs dirt_ma";
  }
}

// dirt_rand from CupQuery for seeds 1..seeds, capped at `iterations`, without (index 0) and with
// (index 1) the map heuristic: the exact solutions each way, each first shown to `check`.
std::array<int, 2> SolvedWithoutAndWithMapHeuristic(
    const PlanWorld& world, int seeds, std::uint64_t iterations,
    const std::function<void(const PlanQuery&, const PlanResult&)>& check) {
  std::array<int, 2> solved = {0, 0};
  for (int with_map = 0; with_map <= 1; ++with_map) {
    for (int seed = 1; seed <= seeds; ++seed) {
      PlanQuery q = CupQuery("dirt_rand", seed, iterations);
      q.params["map_heuristic"] = with_map ? "1" : "0";
      absl::StatusOr<ValidQuery> valid = ValidQuery::Create(world, q);
      EXPECT_TRUE(valid.ok()) << valid.status();
      if (!valid.ok()) return solved;
      const PlanResult r = Plan(world, *valid, nullptr, nullptr);
      if (r.outcome != Outcome::kExactSolution) continue;
      ++solved[with_map];
      if (check) check(q, r);
    }
  }
  return solved;
}

// Random-control DIRT pulled into the cup by the straight-line heuristic: with the map's cost-to-go
// bound (map_heuristic=1) the heuristic itself leads around the cup, so at a cap where few seeds
// get out without it, the same seeds get out with it by a margin of 4 of 40 (measured, seeds
// 1..40: first order at 1000 iterations 1 without, 8 with; second order at 300 iterations 4
// without, 10 with; at 6000 iterations both solve 36 (first order) or 40 (second order), where the
// comparison says nothing). Every returned trajectory also checks the bound's contract: from each
// state, the rest of the trajectory is at least LowerBoundM long.
TEST_P(DeadEnd, TheMapHeuristicLeadsRandomControlsAroundTheCup) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(CupWorld(GetParam(), &world));
  constexpr int kSeeds = 40;
  constexpr int kMargin = 4;
  const std::uint64_t kIterations = std::string(GetParam()) == "second_order" ? 300 : 1000;
  const std::array<int, 2> solved = SolvedWithoutAndWithMapHeuristic(
      world, kSeeds, kIterations, [&world](const PlanQuery& q, const PlanResult& r) {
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
              << "seed " << q.seed << ", step " << k;
        }
      });
  std::printf(
      "dirt_rand in the cup within %llu iterations, straight line / map heuristic: solved %d / %d "
      "of %d\n",
      static_cast<unsigned long long>(kIterations), solved[0], solved[1], kSeeds);
  EXPECT_GE(solved[1], solved[0] + kMargin)
      << "of " << kSeeds << " seeds, with the map heuristic vs without";
}

// The same cup with its bottom a request obstacle instead of the map's: the map heuristic sees
// the request's static obstacles (CostToGo's closed cells), so it leads random controls around
// the cup as it does when the map has the bottom; without that it would lead straight in.
TEST_P(DeadEnd, TheMapHeuristicSeesACupBottomThatTheRequestAdds) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(CupWorld(GetParam(), &world, /*with_bottom=*/false));
  scene::SceneSpec spec;
  scene::ObstacleSpec bottom;
  bottom.shape = scene::ShapeKind::kPolygon;
  bottom.vertices = {{20.0, 2.6}, {20.4, 2.6}, {20.4, 13.4}, {20.0, 13.4}};
  spec.obstacles = {bottom};
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  constexpr int kSeeds = 40;
  constexpr int kMargin = 4;
  const std::uint64_t kIterations = std::string(GetParam()) == "second_order" ? 300 : 1000;
  const std::array<int, 2> solved =
      SolvedWithoutAndWithMapHeuristic(world, kSeeds, kIterations, nullptr);
  std::printf(
      "dirt_rand in the request's cup within %llu iterations, straight line / map heuristic: "
      "solved %d / %d of %d\n",
      static_cast<unsigned long long>(kIterations), solved[0], solved[1], kSeeds);
  EXPECT_GE(solved[1], solved[0] + kMargin)
      << "of " << kSeeds << " seeds, with the map heuristic vs without";
}

INSTANTIATE_TEST_SUITE_P(Robots, DeadEnd, ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::plan
