// dirt_ma in front of a dead end: the straight line from start to goal runs into a cup whose
// bottom hides the goal, so DIRT's Euclidean heuristic pulls every planner into the cup. The
// medial-axis edge follows the graph's cost-to-go around it; dirt_ma must get out within a bounded
// number of iterations for (almost) every seed, for both robots.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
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

class DeadEnd : public ::testing::TestWithParam<const char*> {};

TEST_P(DeadEnd, DirtMaGetsAroundTheCup) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto controller =
      learn::Controller::Load(std::string(LCPLAN_SOURCE_DIR) + "/models/" + GetParam() + ".lcm");
  ASSERT_TRUE(controller.ok()) << controller.status();
  PlanWorld world;
  world.bundle = CupBundle();
  world.controller = *controller;
  world.robot = (*controller)->robot();
  constexpr int kSeeds = 10;
  constexpr std::uint64_t kIterations = 3000;
  int solved = 0;
  std::vector<std::string> failures;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanQuery q;
    q.planner = "dirt_ma";
    q.start = {3.0, 8.0, 0.0};
    q.goal.x_m = 21.5;
    q.goal.y_m = 8.0;
    q.budget_ms = 60000;  // the iteration cap decides, not the clock
    q.max_iterations = kIterations;
    q.stop_at_first_solution = true;
    q.seed = static_cast<std::uint64_t>(seed);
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

INSTANTIATE_TEST_SUITE_P(Robots, DeadEnd, ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::plan
