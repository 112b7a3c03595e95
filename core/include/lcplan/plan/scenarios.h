// Seeded request scenes for benchmarks and tests (issue "obstacles in the request"): obstacles
// placed against a problem's obstacle-free plan, so that they matter.
//   kBlocking  1-3 static boxes or discs on the obstacle-free path, half of them closing the street
//              there from wall to wall (the way the medial axis prefers), the others leaving a gap
//              on one side;
//   kCrossing  5-20 people (discs of 0.3 m at 1-1.5 m/s, constant velocity) crossing the path at
//              about the time the obstacle-free plan is there (within +-1 s);
//   kBoth      both.
// None covers the start at t = 0 or the goal for ever (such draws are redrawn), so START_INVALID
// and GOAL_INVALID never come from the scene; whether a problem stays solvable is for a planner to
// find out.
//
// Thread-safety: pure functions of their arguments.
#ifndef LCPLAN_PLAN_SCENARIOS_H_
#define LCPLAN_PLAN_SCENARIOS_H_

#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"
#include "lcplan/plan/plan.h"
#include "lcplan/plan/problems.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {

enum class SceneKind { kBlocking, kCrossing, kBoth };
// "blocking", "crossing", "both".
const char* SceneKindName(SceneKind kind);
// The kind named `name`; INVALID_ARGUMENT naming the known ones otherwise.
absl::StatusOr<SceneKind> SceneKindFromName(std::string_view name);

// The scene of `kind` for `problem` in `world` (its map, robot radius), given `free_plan`, an
// exact obstacle-free trajectory of the problem. Deterministic in `seed`. INVALID_ARGUMENT when
// free_plan is empty.
absl::StatusOr<scene::SceneSpec> MakeScene(const PlanWorld& world, const Problem& problem,
                                           const Trajectory& free_plan, SceneKind kind,
                                           std::uint64_t seed);

}  // namespace lcplan::plan

#endif  // LCPLAN_PLAN_SCENARIOS_H_
