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

// A trajectory as the server sent it, value for value.
inline check::Trajectory WireToCheckTrajectory(const v1::Trajectory& t) {
  check::Trajectory out;
  for (const v1::State& s : t.states())
    out.states.emplace_back(s.values().begin(), s.values().end());
  for (const v1::Control& u : t.controls()) {
    out.controls.emplace_back(u.values().begin(), u.values().end());
  }
  out.durations_s.assign(t.durations_s().begin(), t.durations_s().end());
  out.step_s = t.step_s() > 0 ? t.step_s() : 0.1;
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

// What is wrong with a served trajectory, checked independently: the checker's verdict on `grid`
// for `robot`, and whether its last state meets `goal` as requested (position strictly within
// tolerance_m, or 0.5 m when unset; the heading and the wheel speeds when the goal sets them).
// Empty when both hold.
inline std::string IndependentCheckFailure(const check::Grid& grid, const check::RobotModel& robot,
                                           const v1::Trajectory& t, const v1::Goal& goal) {
  const check::CheckResult c = check::CheckTrajectory(grid, robot, WireToCheckTrajectory(t));
  if (c.verdict != check::Verdict::kValid) {
    return std::string(check::VerdictName(c.verdict)) + ": " + c.detail;
  }
  if (t.states_size() == 0) return "no states";
  const v1::State& end = t.states(t.states_size() - 1);
  if (end.values_size() < 3) return "the last state has fewer than 3 values";
  const double tolerance = goal.tolerance_m() > 0 ? goal.tolerance_m() : 0.5;
  const double off = std::hypot(end.values(0) - goal.x_m(), end.values(1) - goal.y_m());
  if (!(off < tolerance)) {
    return "ends " + std::to_string(off) + " m from the goal (tolerance " +
           std::to_string(tolerance) + " m)";
  }
  if (goal.has_theta_rad()) {
    const double tol = goal.heading_tolerance_rad() > 0 ? goal.heading_tolerance_rad() : M_PI / 6;
    const double dtheta = std::abs(std::remainder(end.values(2) - goal.theta_rad(), 2 * M_PI));
    if (dtheta > tol + 1e-9) return "ends " + std::to_string(dtheta) + " rad off the goal heading";
  }
  if (goal.has_wheel_speed_tolerance_mps() && end.values_size() == 5) {
    for (int i : {3, 4}) {
      if (std::abs(end.values(i)) > goal.wheel_speed_tolerance_mps() + 1e-9) {
        return "ends with wheel speed " + std::to_string(end.values(i)) + " m/s";
      }
    }
  }
  return "";
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_CHECK_TRAJECTORY_H_
