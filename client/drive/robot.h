// The simulated robot of `lcplan drive`: a differential drive integrated by the client itself
// (no core/dynamics), the same way client/check re-propagates (RK4 of the pose at a fine step,
// wheel speeds in closed form with saturation), so the independent checker and the simulation
// agree on where the robot went.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_CLIENT_DRIVE_ROBOT_H_
#define LCPLAN_CLIENT_DRIVE_ROBOT_H_

#include <functional>
#include <vector>

#include "client/check/trajectory_check.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::client::drive {

struct Robot {
  check::RobotModel model;  // system, track, bounds, footprint radius
  double step_s = 0.1;      // the model's propagation step (controls change only at steps)
  double fine_step_s = 0.001;
  double control_max = 0.7;  // |control| bound: wheel speed (first order) or acceleration
};

// The robot of a ListModels entry, footprint radius_m.
Robot RobotOf(const v1::ModelInfo& model, double radius_m);

struct RobotState {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  double v_left_mps = 0.0;  // first order: the last control's wheel speeds
  double v_right_mps = 0.0;
};

// From / to the model's state layout (3 values first order, 5 second order).
RobotState StateOf(const std::vector<double>& values);
std::vector<double> ValuesOf(const Robot& robot, const RobotState& s);

// Applies control u (the model's control layout) for duration_s (rounded to whole fine steps)
// from s, calling on_fine(time since the call, state) after every fine step (may be empty).
using FineCallback = std::function<void(double, const RobotState&)>;
RobotState Advance(const Robot& robot, const RobotState& s, const double u[2], double duration_s,
                   const FineCallback& on_fine);

// The control that stops the robot: first order 0; second order the accelerations (within the
// bound) that bring each wheel speed towards 0 within one step.
void BrakeControl(const Robot& robot, const RobotState& s, double u[2]);

// The control of `plan` at time offset_s along it (the segment containing it); false when
// offset_s is at or past its end.
bool ControlAt(const v1::Trajectory& plan, double offset_s, double u[2]);
double DurationS(const v1::Trajectory& plan);

// The plan's remainder from offset_s driven from `from` (every step, positions): what the
// animation draws as the current plan.
std::vector<RobotState> Rollout(const Robot& robot, const v1::Trajectory& plan, double offset_s,
                                const RobotState& from);

}  // namespace lcplan::client::drive

#endif  // LCPLAN_CLIENT_DRIVE_ROBOT_H_
