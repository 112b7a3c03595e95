// Planning among the request's obstacles (PlanWorld::scene), both robots: a group of people
// walking down a corridor towards the robot, and a street that a request obstacle closes. Every
// returned trajectory is checked by Plan() (ValidateTrajectory sees the scene) and again here by
// brute force: the robot's centre, interpolated between the step states at 1/50 of a step, against
// every obstacle at that instant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/plan/world_checker.h"
#include "lcplan/plan/plan.h"
#include "lcplan/scene/scene.h"
#include "tests/support/scene_clearance.h"
#include "tests/support/test_worlds.h"

namespace lcplan::plan {
namespace {

using testing::MapOf;
using testing::PlanOnce;
using testing::SmallestSceneClearanceM;
using testing::WorldFor;

scene::ObstacleSpec Disc(double x, double y, double r) {
  scene::ObstacleSpec o;
  o.centre = {x, y};
  o.radius_m = r;
  return o;
}

scene::ObstacleSpec Box(double x0, double y0, double x1, double y1) {
  scene::ObstacleSpec o;
  o.shape = scene::ShapeKind::kPolygon;
  o.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return o;
}

PlanQuery Query(const char* planner, double sx, double sy, double gx, double gy, int seed,
                std::uint64_t iterations) {
  PlanQuery q;
  q.planner = planner;
  q.start = {sx, sy, 0.0};
  q.goal.x_m = gx;
  q.goal.y_m = gy;
  q.budget_ms = 120000;  // the iteration cap decides, not the clock
  q.max_iterations = iterations;
  q.seed = static_cast<std::uint64_t>(seed);
  return q;
}

class Obstacles : public ::testing::TestWithParam<const char*> {};

// A corridor 40 m long and 3 m wide (free y in [1, 4]); a group of people (a 0.6 m disc) walks
// down its middle towards the robot at 1 m/s. The robot must get past them: every returned plan is
// clear of them at every instant, reaches the goal, and is slower than the plan of the same seed
// without them.
TEST_P(Obstacles, PassesPeopleWalkingTowardsItInACorridor) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(
      WorldFor(GetParam(), MapOf(40, 5, {{0, 0, 40, 1}, {0, 4, 40, 5}}), &world));
  const PlanWorld empty = world;
  scene::SceneSpec spec;
  scene::ObstacleSpec people = Disc(30, 2.5, 0.6);
  people.id = "group";
  people.motion = scene::MotionKind::kVelocity;
  people.vx_mps = -1.0;
  spec.obstacles = {people};
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  int solved = 0, slower = 0;
  std::vector<std::string> notes;
  for (int seed = 1; seed <= 4; ++seed) {
    const PlanQuery q = Query("dirt_ma", 3, 2.5, 37, 2.5, seed, 30000);
    const PlanResult with = PlanOnce(world, q);
    const PlanResult without = PlanOnce(empty, q);
    notes.push_back(absl::StrCat("seed ", seed, ": ", OutcomeName(with.outcome), " ",
                                 with.stats.cost_s, " s vs ", without.stats.cost_s, " s"));
    if (with.outcome != Outcome::kExactSolution) continue;
    ++solved;
    EXPECT_GE(SmallestSceneClearanceM(world, with.trajectory), world.scene->robot().radius_m - 2e-3)
        << notes.back();
    if (without.outcome == Outcome::kExactSolution && with.stats.cost_s > without.stats.cost_s) {
      ++slower;
    }
  }
  EXPECT_GE(solved, 3) << absl::StrJoin(notes, "\n");
  EXPECT_GE(slower, solved - 1) << absl::StrJoin(notes, "\n");
}

// Refinement among moving people: its attempts shift the rest of a path earlier, so every step is
// checked again at its new time. In an open 40 x 12 m street crossed by six people, every
// improvement the plan streams (refined ones among them) validates and keeps clear of them at
// every instant, some attempts are accepted, and with refine_every=0 none are made.
TEST_P(Obstacles, RefinedAnswersStayClearOfMovingPeople) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(40, 12, {}), &world));
  scene::SceneSpec spec;
  for (int k = 0; k < 6; ++k) {
    scene::ObstacleSpec p = Disc(8.0 + 4.5 * k, k % 2 ? 11.0 : 1.0, 0.3);
    p.motion = scene::MotionKind::kVelocity;
    p.vy_mps = k % 2 ? -1.2 : 1.2;
    spec.obstacles.push_back(p);
  }
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  std::uint64_t accepted = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    PlanQuery q = Query("dirt_ma", 3, 6, 37, 6, seed, 20000);
    int improvements = 0, bad = 0;
    absl::StatusOr<ValidQuery> valid = ValidQuery::Create(world, q);
    ASSERT_TRUE(valid.ok()) << valid.status();
    const PlanResult r = Plan(world, *valid, nullptr, [&](const CostSample&, const Trajectory& t) {
      ++improvements;
      if (!ValidateTrajectory(world, t, &q.goal).ok() ||
          SmallestSceneClearanceM(world, t) < world.scene->robot().radius_m - 2e-3) {
        ++bad;
      }
    });
    ASSERT_EQ(r.outcome, Outcome::kExactSolution) << "seed " << seed;
    EXPECT_EQ(bad, 0) << "seed " << seed << ": " << improvements << " improvements";
    EXPECT_GT(r.stats.refine_attempts, 0u);
    EXPECT_LE(r.stats.refine_accepted, r.stats.refine_attempts);
    EXPECT_GE(r.stats.refine_saved_s, 0.0);
    accepted += r.stats.refine_accepted;
    q.params["refine_every"] = "0";
    EXPECT_EQ(PlanOnce(world, q).stats.refine_attempts, 0u);
  }
  EXPECT_GT(accepted, 0u);
}

// Two streets around a block (x 8..22, y 5..13): the upper one (y 13..16) is the short way from
// (3, 12) to (27, 12), and the medial axis prefers it. Road works close it; dirt_ma must take the
// lower street within a bounded number of iterations for almost every seed, and cutting the
// medial axis at the road works (medial_avoid_obstacles, the default) gets there in fewer
// iterations than following the map's medial axis into the closed street.
TEST_P(Obstacles, GoesAroundAStreetThatARequestObstacleCloses) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(30, 16, {{8, 5, 22, 13}}), &world));
  const PlanWorld open = world;
  scene::SceneSpec spec;
  spec.obstacles = {Box(14, 12.5, 15, 16.5)};
  spec.obstacles[0].id = "road_works";
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  constexpr int kSeeds = 10;
  constexpr std::uint64_t kCap = 6000;
  int solved = 0, open_upper = 0;
  std::vector<double> first[2];  // iterations to the first solution: cut, not cut
  std::vector<std::string> failures;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanQuery q = Query("dirt_ma", 3, 12, 27, 12, seed, kCap);
    q.stop_at_first_solution = true;
    for (int cut = 1; cut >= 0; --cut) {
      q.params["medial_avoid_obstacles"] = cut ? "1" : "0";
      const PlanResult r = PlanOnce(world, q);
      first[1 - cut].push_back(r.outcome == Outcome::kExactSolution
                                   ? static_cast<double>(*r.stats.first_solution_iteration)
                                   : static_cast<double>(kCap));
      if (!cut) continue;
      if (r.outcome != Outcome::kExactSolution) {
        failures.push_back(absl::StrCat("seed ", seed, ": ", OutcomeName(r.outcome)));
        continue;
      }
      ++solved;
      EXPECT_GE(SmallestSceneClearanceM(world, r.trajectory), world.scene->robot().radius_m - 2e-3);
      const auto lowest = std::min_element(
          r.trajectory.states.begin(), r.trajectory.states.end(),
          [](const dynamics::State& a, const dynamics::State& b) { return a.y < b.y; });
      EXPECT_LT(lowest->y, 5.0) << "seed " << seed << " did not take the lower street";
    }
    // Without the road works the first solution takes the upper street (the medial axis's way).
    q.params.clear();
    const PlanResult o = PlanOnce(open, q);
    if (o.outcome == Outcome::kExactSolution) {
      const auto highest = std::max_element(
          o.trajectory.states.begin(), o.trajectory.states.end(),
          [](const dynamics::State& a, const dynamics::State& b) { return a.y < b.y; });
      open_upper += highest->y > 13.0 ? 1 : 0;
    }
  }
  std::sort(first[0].begin(), first[0].end());
  std::sort(first[1].begin(), first[1].end());
  std::printf("%s: median iterations to the first solution, medial axis cut / not cut: %g / %g\n",
              GetParam(), first[0][kSeeds / 2], first[1][kSeeds / 2]);
  EXPECT_GE(solved, kSeeds - 1) << absl::StrJoin(failures, "\n");
  EXPECT_GE(open_upper, kSeeds / 2) << "the upper street is the way without road works";
  EXPECT_LT(first[0][kSeeds / 2], first[1][kSeeds / 2]);
}

// No obstacles, answers as before: an empty scene changes nothing, bit for bit.
TEST_P(Obstacles, AnEmptySceneLeavesAnswersUnchangedBitForBit) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(30, 16, {{8, 5, 22, 13}}), &world));
  PlanWorld with_empty = world;
  ASSERT_TRUE(SetScene(&with_empty, scene::SceneSpec{}, {}).ok());
  EXPECT_EQ(with_empty.scene, nullptr);
  const PlanQuery q = Query("dirt_ma", 3, 10, 27, 10, 3, 4000);
  const PlanResult a = PlanOnce(world, q), b = PlanOnce(with_empty, q);
  ASSERT_EQ(a.outcome, Outcome::kExactSolution);
  EXPECT_EQ(a.stats.cost_s, b.stats.cost_s);
  EXPECT_EQ(a.stats.tree_size, b.stats.tree_size);
  ASSERT_EQ(a.trajectory.states.size(), b.trajectory.states.size());
  for (std::size_t i = 0; i < a.trajectory.states.size(); ++i) {
    EXPECT_EQ(a.trajectory.states[i].x, b.trajectory.states[i].x);
    EXPECT_EQ(a.trajectory.states[i].y, b.trajectory.states[i].y);
  }
}

TEST_P(Obstacles, StartAndGoalInvalidAndPlannersWithoutTime) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(30, 16, {{8, 5, 22, 13}}), &world));
  scene::SceneSpec spec;
  spec.obstacles = {Disc(3.5, 10, 0.3), Box(26, 9, 28, 11)};
  spec.obstacles[1].id = "van";
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  PlanResult r = PlanOnce(world, Query("dirt_rand", 3, 10, 27, 2, 1, 100));
  EXPECT_EQ(r.outcome, Outcome::kStartInvalid) << r.message;
  EXPECT_NE(r.message.find("request obstacle 0"), std::string::npos) << r.message;
  r = PlanOnce(world, Query("dirt_rand", 3, 3, 27, 10, 1, 100));
  EXPECT_EQ(r.outcome, Outcome::kGoalInvalid) << r.message;
  EXPECT_NE(r.message.find("request obstacle 1 ('van')"), std::string::npos) << r.message;
  // A moving obstacle over the goal is no reason to refuse it: it moves on.
  spec.obstacles = {Disc(27, 10, 0.5)};
  spec.obstacles[0].motion = scene::MotionKind::kVelocity;
  spec.obstacles[0].vy_mps = 1.0;
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  r = PlanOnce(world, Query("dirt_rand", 3, 3, 27, 10, 1, 100));
  EXPECT_NE(r.outcome, Outcome::kGoalInvalid) << r.message;
  // OMPL's planners plan without time: moving obstacles are refused, naming the field.
  absl::StatusOr<ValidQuery> sst = ValidQuery::Create(world, Query("sst", 3, 3, 27, 10, 1, 100));
  ASSERT_FALSE(sst.ok());
  EXPECT_EQ(sst.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(sst.status().message().find("obstacles: moving obstacles need"), std::string::npos);
}

// OMPL's planners among static request obstacles: the validity checker sees them.
TEST_P(Obstacles, OmplPlannersSeeStaticObstacles) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(30, 16, {{8, 5, 22, 13}}), &world));
  scene::SceneSpec spec;
  spec.obstacles = {Box(14, 12.5, 15, 16.5)};
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  int solved = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    PlanQuery q = Query("rrt", 3, 10, 27, 10, seed, 20000);
    const PlanResult r = PlanOnce(world, q);
    if (r.outcome != Outcome::kExactSolution) continue;
    ++solved;
    EXPECT_GE(SmallestSceneClearanceM(world, r.trajectory), world.scene->robot().radius_m - 2e-3);
  }
  EXPECT_GE(solved, 1);
}

// A robot that braked inside an obstacle's safety margin, or closer to a wall than the step
// margin, is where it is: DIRT plans away from there (the margin the start keeps is the margin
// for this plan, and the first step is checked with the step rule instead of the margin), and
// the answer passes the same checks as every other. OMPL's planners, which ask every state for
// the step margin, say START_INVALID and why, not NO_SOLUTION.
TEST_P(Obstacles, AStartInsideAMarginCanStillLeave) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(GetParam(), MapOf(30, 16, {{8, 5, 22, 13}}), &world));
  const double r = world.bundle->radius_m();
  scene::SceneSpec spec;
  spec.safety_margin_m = 0.2;
  spec.obstacles = {Disc(3.0, 10.0, 0.3)};
  spec.start = scene::Point{3.0 + 0.3 + r + 0.1, 10.0};  // keeps 0.1 m of the 0.2 m margin
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  PlanResult res = PlanOnce(world, Query("dirt_rand", spec.start->x_m, 10.0, 6.0, 14.0, 1, 20000));
  EXPECT_EQ(res.outcome, Outcome::kExactSolution) << res.message;
  // What the start keeps less room for a first step (half a step at top speed).
  const std::string lowered = absl::StrFormat(
      "safety margin lowered to %.3f m for request obstacle 0", 0.1 - StepMarginM(world.robot));
  EXPECT_NE(res.message.find(lowered), std::string::npos) << res.message;
  EXPECT_GE(SmallestSceneClearanceM(world, res.trajectory), r - 1e-9);

  // A wall: the obstacle-free world's west border (its clearance is exact there), r + 5 mm from
  // it, less than r + the step margin; at rest, facing away from it.
  world.scene = nullptr;
  world.bundle = nullptr;
  world.radius_m = r;
  world.free_width_m = 30.0;
  world.free_height_m = 16.0;
  const WorldChecker checker(world);
  const double x = r + 0.005;
  ASSERT_LT(checker.ClearanceM(x, 9.0), r + StepMarginM(world.robot));
  PlanQuery q = Query("dirt_rand", x, 9.0, 6.0, 14.0, 1, 20000);
  res = PlanOnce(world, q);
  EXPECT_EQ(res.outcome, Outcome::kExactSolution) << res.message;
  EXPECT_TRUE(ValidateTrajectory(world, res.trajectory, nullptr).ok());
  q.planner = "sst";
  q.max_iterations = 2000;
  res = PlanOnce(world, q);
  EXPECT_EQ(res.outcome, Outcome::kStartInvalid) << res.message;
  EXPECT_NE(res.message.find("step margin"), std::string::npos) << res.message;
}

// A corridor 3 m wide (free y in [5, 8]) with one side street (x 10..13, up to the map's edge); a
// group (a 1.2 m disc, wider than the corridor leaves to pass) walks west down the corridor at
// 1 m/s towards the robot, at rest at (8, 6.5). Fleeing west ends at the map's edge: the robot must
// step into the side street before the group gets there, wait for it to pass, and come out east.
// Every node the group will run into is doomed, and DIRT keeps picking the nodes of the corridor
// it has; with moving obstacles it retires a node after retire_after_failures failed expansions
// in a row, which frees the tree to find the way out. Over seeds at an iteration cap, dirt_ma
// solves it at least as often as without retiring, and for almost every seed.
TEST_P(Obstacles, StepsAsideIntoASideStreetForAGroupWalkingAtIt) {
  PlanWorld world;
  ASSERT_NO_FATAL_FAILURE(WorldFor(
      GetParam(), MapOf(30, 14, {{0, 0, 30, 5}, {0, 8, 10, 14}, {13, 8, 30, 14}}), &world));
  scene::SceneSpec spec;
  scene::ObstacleSpec group = Disc(26.0, 6.5, 1.2);
  group.id = "group";
  group.motion = scene::MotionKind::kVelocity;
  group.vx_mps = -1.0;
  spec.obstacles = {group};
  ASSERT_TRUE(SetScene(&world, spec, {}).ok());
  int solved = 0, solved_never_retiring = 0;
  std::vector<std::string> notes;
  for (int seed = 1; seed <= 8; ++seed) {
    PlanQuery q = Query("dirt_ma", 8.0, 6.5, 28.5, 6.5, seed, 20000);
    const PlanResult retiring = PlanOnce(world, q);
    q.params["retire_after_failures"] = "0";
    const PlanResult never = PlanOnce(world, q);
    notes.push_back(absl::StrCat("seed ", seed, ": ", OutcomeName(retiring.outcome), " (",
                                 retiring.stats.iterations, " it), never retiring ",
                                 OutcomeName(never.outcome)));
    solved_never_retiring += never.outcome == Outcome::kExactSolution ? 1 : 0;
    if (retiring.outcome != Outcome::kExactSolution) continue;
    ++solved;
    EXPECT_GE(SmallestSceneClearanceM(world, retiring.trajectory),
              world.scene->robot().radius_m - 2e-3)
        << notes.back();
  }
  EXPECT_GE(solved, 7) << absl::StrJoin(notes, "\n");
  EXPECT_GE(solved, solved_never_retiring) << absl::StrJoin(notes, "\n");
}

INSTANTIATE_TEST_SUITE_P(Robots, Obstacles, ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::plan
