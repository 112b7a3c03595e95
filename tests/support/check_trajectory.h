// Planned trajectories in the independent checker's own types (client/check), for the tests that
// hand planner or server output to it. Header only; the checker shares no code with what it
// checks, so the conversions live on the test side. The wire forms are read straight from the
// messages (no core conversion), and the shipped maps through the checker's own reader.
#ifndef LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_
#define LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "client/check/trajectory_check.h"
#include "client/plan_check.h"
#include "lcplan/plan/plan.h"
#include "lcplan/v1/planner.pb.h"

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

// data/maps/<name>.map of the source tree (a MovingAI map, 0.1 m cells, origin (0, 0): what
// `lcplan-prep bundle` bundles) read by the checker's own parser. False with *error.
inline bool ShippedCheckGrid(const std::string& name, check::Grid* grid, std::string* error) {
  const std::string path = std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + name + ".map";
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path;
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  return check::ParseMovingAiGrid(text.str(), 0.1, grid, error);
}

// The shipped robots as README.md specifies them (track 0.6 m, wheel speeds +-0.7 m/s,
// accelerations +-0.2 m/s^2, a 0.3 m disc), written down independently of core/dynamics.
inline check::RobotModel ShippedCheckRobot(bool second_order) {
  check::RobotModel robot;
  robot.system = second_order ? check::System::kSecondOrder : check::System::kFirstOrder;
  return robot;
}

// What the independent checker (client/check) finds wrong with wire trajectory `t` answering
// `request`, empty when nothing (check::CheckPlan, the request as `lcplan plan --check` converts
// it): the re-propagation and the map, the request's obstacles and patch in space and time, the
// first state against request.start and, when `exact`, the last against request.goal. Link
// lcplan_client and lcplan_trajectory_check.
inline std::string IndependentCheckFailure(const check::Grid& grid, const check::RobotModel& robot,
                                           const v1::Trajectory& t, const v1::PlanRequest& request,
                                           bool exact = true) {
  if (t.states_size() == 0) return "no states";
  const check::CheckResult c = check::CheckPlan(grid, robot, client::CheckRequestOf(request, exact),
                                                client::CheckTrajectoryOf(t));
  if (c.verdict != check::Verdict::kValid) {
    return std::string(check::VerdictName(c.verdict)) + ": " + c.detail;
  }
  return "";
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_
