// Replanning from a warm start (plan.h: WarmStart): the remainder re-propagated from the query's
// start and cut to its longest valid prefix, and the choice between it and the planner's answer
// under the switch margin. Pure functions; thread-safe.
#ifndef LCPLAN_CORE_PLAN_WARM_START_H_
#define LCPLAN_CORE_PLAN_WARM_START_H_

#include <string>

#include "core/plan/world_checker.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

// The warm start's controls applied from `start`, whole step by whole step, up to the first step
// the planners' edge rule (WorldChecker::EdgeFree, the trajectory starting at t = 0) rejects.
struct WarmPrefix {
  Trajectory trajectory;      // states[0] = start; controls may be cut short (steps >= 1)
  long steps = 0;             // whole steps kept
  bool reaches_goal = false;  // its last state satisfies the goal
  std::string why_not;        // when !reaches_goal: where it stopped, in words
};
WarmPrefix ValidWarmPrefix(const PlanWorld& world, const WorldChecker& checker,
                           const dynamics::State& start, const GoalSpec& goal,
                           const WarmStart& warm);

// Decides the answer of a plan with a warm start: `result` holds the planner's answer (its
// trajectory, outcome and statistics). When the prefix reaches the goal and the planner's exact
// cost is not below (1 - margin) * the prefix's cost, the answer becomes the prefix (kKept, also
// when they are the same trajectory); a cheaper one wins (kReplacedCheaper); a prefix short of the
// goal leaves the planner's answer (kReplacedInvalid). Fills result->warm_start.
void ChooseAnswer(const WarmPrefix& prefix, const GoalSpec& goal, double switch_margin,
                  PlanResult* result);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_WARM_START_H_
