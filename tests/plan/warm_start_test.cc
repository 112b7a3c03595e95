// Replanning from a warm start (PlanQuery::warm_start), both robots: a valid warm start is the
// incumbent from iteration 0 and comes back unchanged under a large switch margin; without a
// margin the answer is never dearer; an obstacle that appears on it makes it replaced by a valid
// trajectory, with the reason; a measured start a little off the plan still works; the same query
// gives the same answer; bad warm starts are INVALID_ARGUMENT naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "lcplan/plan/plan.h"
#include "lcplan/scene/scene.h"
#include "tests/support/test_worlds.h"

namespace lcplan::plan {
namespace {

using testing::MapOf;
using testing::PlanOnce;
using testing::WorldFor;

PlanQuery Query(std::uint64_t seed, std::uint64_t iterations) {
  PlanQuery q;
  q.planner = "dirt_ma";
  q.start = {3.0, 12.0, 0.0};
  q.goal.x_m = 27.0;
  q.goal.y_m = 12.0;
  q.budget_ms = 120000;  // the iteration cap decides
  q.max_iterations = iterations;
  q.seed = seed;
  return q;
}

// The state of `t` after `steps` steps from its start.
dynamics::State StateAfter(const dynamics::Robot& robot, const Trajectory& t, long steps) {
  for (std::size_t i = 0; i < t.controls.size(); ++i) {
    if (steps <= t.steps[i])
      return robot.Propagate(t.states[i], t.controls[i], static_cast<int>(steps));
    steps -= t.steps[i];
  }
  return t.states.back();
}

class WarmStartTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(30, 16, {{8, 5, 22, 13}}), &world_));
    first_ = PlanOnce(world_, Query(1, 3000));
    ASSERT_EQ(first_.outcome, Outcome::kExactSolution);
  }
  // The replan 2 s along the first plan, from exactly where the plan says the robot is.
  PlanQuery Replan(double margin, std::uint64_t seed = 2, std::uint64_t iterations = 3000) {
    PlanQuery q = Query(seed, iterations);
    q.start = StateAfter(world_.robot, first_.trajectory, 20);
    absl::StatusOr<WarmStart> warm = WarmStartFrom(world_, first_.trajectory, 2.0, margin);
    EXPECT_TRUE(warm.ok()) << warm.status();
    q.warm_start = *warm;
    return q;
  }
  PlanWorld world_;
  PlanResult first_;
};

TEST_P(WarmStartTest, AValidWarmStartIsKeptUnderALargeMarginFromIterationZero) {
  const PlanResult r = PlanOnce(world_, Replan(0.9));
  ASSERT_EQ(r.outcome, Outcome::kExactSolution) << r.message;
  EXPECT_EQ(r.warm_start.outcome, WarmOutcome::kKept) << r.warm_start.reason;
  ASSERT_TRUE(r.stats.first_solution_iteration.has_value());
  EXPECT_EQ(*r.stats.first_solution_iteration, 0u);
  // The answer is the first plan's remainder, state for state.
  EXPECT_DOUBLE_EQ(r.stats.cost_s, first_.stats.cost_s - 2.0);
  long steps = 20;
  for (std::size_t i = 0; i < r.trajectory.states.size(); ++i) {
    const dynamics::State want = StateAfter(world_.robot, first_.trajectory, steps);
    EXPECT_EQ(r.trajectory.states[i].x, want.x) << i;
    EXPECT_EQ(r.trajectory.states[i].y, want.y) << i;
    if (i < r.trajectory.steps.size()) steps += r.trajectory.steps[i];
  }
  const GoalSpec goal = Query(1, 1).goal;
  EXPECT_TRUE(ValidateTrajectory(world_, r.trajectory, &goal).ok());
}

TEST_P(WarmStartTest, WithoutAMarginTheAnswerIsNeverDearerAndTheSameQueryGivesTheSame) {
  const PlanResult a = PlanOnce(world_, Replan(0.0, 3, 6000));
  const PlanResult b = PlanOnce(world_, Replan(0.0, 3, 6000));
  ASSERT_EQ(a.outcome, Outcome::kExactSolution);
  EXPECT_LE(a.stats.cost_s, first_.stats.cost_s - 2.0 + 1e-9);
  EXPECT_NE(a.warm_start.outcome, WarmOutcome::kReplacedInvalid);
  EXPECT_EQ(a.stats.cost_s, b.stats.cost_s);
  EXPECT_EQ(a.stats.tree_size, b.stats.tree_size);
  EXPECT_EQ(a.warm_start.outcome, b.warm_start.outcome);
}

TEST_P(WarmStartTest, AnObstacleOnTheWarmStartGetsItReplacedByAValidTrajectory) {
  // Road works 3 s further along the remainder.
  const dynamics::State at = StateAfter(world_.robot, first_.trajectory, 20 + 60);
  scene::SceneSpec spec;
  scene::ObstacleSpec box;
  box.id = "road_works";
  box.shape = scene::ShapeKind::kPolygon;
  box.vertices = {{at.x - 0.4, at.y - 0.4},
                  {at.x + 0.4, at.y - 0.4},
                  {at.x + 0.4, at.y + 0.4},
                  {at.x - 0.4, at.y + 0.4}};
  spec.obstacles = {box};
  PlanWorld world = world_;
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  PlanQuery q = Replan(0.9, 2, 8000);
  const PlanResult r = PlanOnce(world, q);
  EXPECT_EQ(r.warm_start.outcome, WarmOutcome::kReplacedInvalid);
  EXPECT_NE(r.warm_start.reason.find("road_works"), std::string::npos) << r.warm_start.reason;
  EXPECT_GT(r.warm_start.valid_steps, 0);
  EXPECT_LT(r.warm_start.valid_steps, 60);
  ASSERT_EQ(r.outcome, Outcome::kExactSolution) << r.message;
  EXPECT_TRUE(ValidateTrajectory(world, r.trajectory, &q.goal).ok());
}

TEST_P(WarmStartTest, AMeasuredStateAFewCentimetresOffStillReplans) {
  PlanQuery q = Replan(0.05);
  q.start.x += 0.02;
  q.start.y -= 0.01;
  const PlanResult r = PlanOnce(world_, q);
  ASSERT_EQ(r.outcome, Outcome::kExactSolution) << r.message;
  EXPECT_NE(r.warm_start.outcome, WarmOutcome::kNone);
  EXPECT_EQ(r.trajectory.states.front().x, q.start.x);
  EXPECT_TRUE(ValidateTrajectory(world_, r.trajectory, &q.goal).ok());
}

TEST_P(WarmStartTest, BadWarmStartsAreInvalidArgumentNamingTheField) {
  auto error = [this](Trajectory t, double offset_s, double margin) {
    absl::StatusOr<WarmStart> w = WarmStartFrom(world_, t, offset_s, margin);
    EXPECT_FALSE(w.ok());
    return w.ok() ? std::string() : std::string(w.status().message());
  };
  const Trajectory& t = first_.trajectory;
  EXPECT_NE(error(t, -1.0, 0.0).find("warm_start_offset_s"), std::string::npos);
  EXPECT_NE(error(t, t.cost_s() + 1.0, 0.0).find("warm_start_offset_s"), std::string::npos);
  EXPECT_NE(error(t, NAN, 0.0).find("warm_start_offset_s"), std::string::npos);
  EXPECT_NE(error(t, 0.0, 1.0).find("switch_margin"), std::string::npos);
  Trajectory bad = t;
  bad.controls[1].left = 10.0;
  EXPECT_NE(error(bad, 0.0, 0.0).find("warm_start.controls[1]"), std::string::npos);
  bad = t;
  bad.steps[0] = 0;
  EXPECT_NE(error(bad, 0.0, 0.0).find("warm_start.durations_s[0]"), std::string::npos);
  bad = t;
  bad.states[2].x += 1e-9;  // not this model's propagation
  EXPECT_NE(error(bad, 0.0, 0.0).find("warm_start.states[2]"), std::string::npos);
  bad = t;
  bad.step_s = 0.05;
  EXPECT_NE(error(bad, 0.0, 0.0).find("warm_start.step_s"), std::string::npos);
  // OMPL's planners cannot be seeded.
  PlanQuery q = Replan(0.0);
  q.planner = "rrt";
  absl::StatusOr<ValidQuery> v = ValidQuery::Create(world_, q);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.status().message().find("warm_start: needs a DIRT planner"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Robots, WarmStartTest, ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::plan
