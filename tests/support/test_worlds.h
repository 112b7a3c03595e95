// Small worlds for planner tests: a map of blocked rectangles bundled in memory, and the shipped
// model (models/<name>.lcm) with its robot. Requires LCPLAN_SOURCE_DIR (every lcplan_test target)
// and links to lcplan_bundle and lcplan_learn. Failures are test failures (gtest).
#ifndef LCPLAN_TESTS_SUPPORT_TEST_WORLDS_H_
#define LCPLAN_TESTS_SUPPORT_TEST_WORLDS_H_

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/plan/plan.h"

namespace lcplan::testing {

// A map of w x h metres at 0.1 m whose blocked rectangles are `blocks` ({x0, y0, x1, y1}, m).
inline std::shared_ptr<const bundle::Bundle> MapOf(double w_m, double h_m,
                                                   const std::vector<std::vector<double>>& blocks) {
  const int w = static_cast<int>(w_m * 10), h = static_cast<int>(h_m * 10);
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h, 0);
  for (const std::vector<double>& b : blocks) {
    for (int r = static_cast<int>(b[1] * 10); r < static_cast<int>(b[3] * 10); ++r) {
      for (int c = static_cast<int>(b[0] * 10); c < static_cast<int>(b[2] * 10); ++c) {
        cells[static_cast<size_t>(r) * w + c] = 1;
      }
    }
  }
  auto grid = map::GridMap::Create("test", w, h, 0.1, std::move(cells));
  EXPECT_TRUE(grid.ok()) << grid.status();
  auto bundle = bundle::Bundle::Build(*std::move(grid), bundle::BundleOptions{});
  EXPECT_TRUE(bundle.ok()) << bundle.status();
  return *bundle;
}

// `map` with the shipped model `model` ("first_order", "second_order") and its robot.
inline void WorldFor(const std::string& model, std::shared_ptr<const bundle::Bundle> map,
                     plan::PlanWorld* world) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto controller =
      learn::Controller::Load(std::string(LCPLAN_SOURCE_DIR) + "/models/" + model + ".lcm");
  ASSERT_TRUE(controller.ok()) << controller.status();
  world->bundle = std::move(map);
  world->controller = *controller;
  world->robot = (*controller)->robot();
}

// Plan(world, q) once, expecting q to be valid for world (a failure and an empty result if not).
inline plan::PlanResult PlanOnce(const plan::PlanWorld& world, const plan::PlanQuery& q) {
  absl::StatusOr<plan::ValidQuery> valid = plan::ValidQuery::Create(world, q);
  EXPECT_TRUE(valid.ok()) << valid.status();
  if (!valid.ok()) return {};
  return plan::Plan(world, *valid, nullptr, nullptr);
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_TEST_WORLDS_H_
