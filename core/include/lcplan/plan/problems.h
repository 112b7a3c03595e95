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
};

struct ProblemOptions {
  // Straight-line start-goal distance at least this, metres (20 m suits the 51.2 m maps).
  double min_separation_m = 20.0;
  double goal_tolerance_m = 0.5;
  // Candidate pairs drawn before giving up.
  int max_tries = 200000;
};

// `count` problems: start and goal uniform in the map with clearance >= radius (the start also
// clear by the planners' step margin, so that it can move), in the same free-space component,
// at least min_separation_m apart. Deterministic in `seed`. Errors: kNotFound when max_tries
// draws do not give `count` problems (message says how many were found).
absl::StatusOr<std::vector<Problem>> GenerateProblems(const PlanWorld& world, int count,
                                                      std::uint64_t seed,
                                                      const ProblemOptions& options = {});

// Up to `count` problems from .scen entries, in file order, keeping entries whose start and goal
// are valid for the disc, connected, and >= min_separation_m apart; start heading points at the
// goal. Errors: kNotFound when none qualifies.
absl::StatusOr<std::vector<Problem>> ProblemsFromScenarios(
    const PlanWorld& world, const std::vector<map::ScenarioEntry>& entries, int count,
    const ProblemOptions& options = {});

}  // namespace lcplan::plan

#endif  // LCPLAN_PLAN_PROBLEMS_H_
