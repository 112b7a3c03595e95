// Planning problems for experiments and tests: a seeded generator of start/goal pairs and
// start/goal pairs read from MovingAI .scen entries, each with its geometric lower bound.
//
// Thread-safety: pure functions of their arguments (the world is only read).
#ifndef LCPLAN_PLAN_PROBLEMS_H_
#define LCPLAN_PLAN_PROBLEMS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

struct Problem {
  int index = 0;
  dynamics::State start;  // heading uniform, wheel speeds zero
  GoalSpec goal;
  // Shortest collision-free path of the disc centre start -> goal position, metres
  // (map::FreeSpace grid path; Euclidean in an obstacle-free world).
  double shortest_path_m = 0.0;
  // Geometric lower bound on any trajectory's duration, seconds:
  // max(0, kGridPathLowerBoundFactor * shortest_path_m - goal.tolerance_m) / max speed.
  double lower_bound_s = 0.0;
  // Narrowest point of the widest start-goal path (map::BottleneckClearanceM), metres; +infinity
  // in an obstacle-free world. Splits results into narrow and open problems.
  double bottleneck_clearance_m = 0.0;
};

// Problems whose bottleneck clearance is below this are "narrow" in reports, metres.
inline constexpr double kNarrowBottleneckM = 0.4;

struct ProblemOptions {
  // Straight-line start-goal distance at least this, metres (20 m suits the 51.2 m maps).
  double min_separation_m = 20.0;
  double goal_tolerance_m = 0.5;
  // Candidate pairs drawn before giving up.
  int max_tries = 200000;
  // A problem is kept only when its bottleneck clearance is at least the robot's radius plus this
  // many cells. The default, half a cell diagonal, is the checker's position margin: then a
  // 4-connected chain of whole cells joins start and goal, every point of which the disc checker
  // accepts (a corridor at least one cell wide), so no problem is closed by the checker's margins
  // (narrower ones, e.g. between two building corners, no planner solved in 15 s).
  double clearance_margin_cells = 0.70710678118654752;
};

// `count` problems: start and goal uniform in the map with clearance >= radius (the start also
// clear by the planners' step margin, so that it can move), connected at the effective clearance
// (radius_m + clearance_margin_cells cells), at least min_separation_m apart. Deterministic in
// `seed`. Errors: kNotFound when max_tries draws do not give `count` problems (message says how
// many were found).
absl::StatusOr<std::vector<Problem>> GenerateProblems(const PlanWorld& world, int count,
                                                      std::uint64_t seed,
                                                      const ProblemOptions& options = {});

// Up to `count` problems from .scen entries, in file order, keeping entries whose start and goal
// are valid for the disc, connected at the effective clearance, and >= min_separation_m apart;
// start heading points at the goal. Errors: kNotFound when none qualifies.
absl::StatusOr<std::vector<Problem>> ProblemsFromScenarios(
    const PlanWorld& world, const std::vector<map::ScenarioEntry>& entries, int count,
    const ProblemOptions& options = {});

}  // namespace lcplan::plan

#endif  // LCPLAN_PLAN_PROBLEMS_H_
