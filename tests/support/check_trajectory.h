// A planned trajectory in the independent checker's own types (client/check), for the tests that
// hand planner output to it. Header only; the checker shares no code with what it checks, so the
// conversion lives on the test side.
#ifndef LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_
#define LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_

#include "client/check/trajectory_check.h"
#include "lcplan/plan/plan.h"

namespace lcplan::testing {

// States (3 values, or 5 when `second_order`), controls and durations of `t`, unchanged.
inline check::Trajectory ToCheckTrajectory(const plan::Trajectory& t, bool second_order) {
  check::Trajectory out;
  for (const dynamics::State& s : t.states) {
    if (second_order) {
      out.states.push_back({s.x, s.y, s.theta, s.v_left, s.v_right});
    } else {
      out.states.push_back({s.x, s.y, s.theta});
    }
  }
  for (const dynamics::Control& u : t.controls) out.controls.push_back({u.left, u.right});
  for (int steps : t.steps) out.durations_s.push_back(steps * t.step_s);
  out.step_s = t.step_s;
  return out;
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_
