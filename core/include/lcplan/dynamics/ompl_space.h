// OMPL adapters for core/dynamics: the state space, control space and state propagator of a Robot,
// so that OMPL's control planners (and ours) can plan for it.
//
// State space: first order SE2 (x, y bounded by the map's extent, theta wrapped); second order a
// compound of SE2 and R^2 (wheel speeds within +-wheel_speed_max_mps), weights 1 and 0.5. The
// distance is OMPL's (weighted sum of the components' distances).
// Control space: RealVectorControlSpace(2) with the robot's control bounds.
// Propagation: durations are whole steps of robot.step_s(), set as the SpaceInformation's
// propagation step with [min_steps, max_steps] durations; the propagator calls Robot::Propagate.
//
// Ownership: MakeSpaceInformation returns a shared SpaceInformation that owns its spaces and
// propagator; the Robot is copied in. Thread-safety as OMPL's: the returned objects are safe to
// read from several threads once set up, and propagation keeps no state.
#ifndef LCPLAN_DYNAMICS_OMPL_SPACE_H_
#define LCPLAN_DYNAMICS_OMPL_SPACE_H_

#include <ompl/base/StateSpace.h>
#include <ompl/control/Control.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>

#include "lcplan/dynamics/dynamics.h"

namespace lcplan::dynamics {

// The planar extent states may occupy, metres.
struct Extent {
  double x_min_m = 0.0;
  double x_max_m = 1.0;
  double y_min_m = 0.0;
  double y_max_m = 1.0;
};

// The state space of `robot` over `extent`.
ompl::base::StateSpacePtr MakeStateSpace(const Robot& robot, const Extent& extent);

// The control space of `robot` over `space`.
ompl::control::ControlSpacePtr MakeControlSpace(const Robot& robot,
                                                const ompl::base::StateSpacePtr& space);

// A StatePropagator that applies Robot::Propagate for round(duration / step_s) steps.
class RobotPropagator : public ompl::control::StatePropagator {
 public:
  RobotPropagator(const ompl::control::SpaceInformationPtr& si, const Robot& robot);
  void propagate(const ompl::base::State* state, const ompl::control::Control* control,
                 double duration, ompl::base::State* result) const override;
  bool canPropagateBackward() const override { return false; }

 private:
  Robot robot_;
};

// SpaceInformation with the state space, control space, propagator, step size and duration range
// of `robot`. No validity checker is set (all states valid); callers add one before setup().
ompl::control::SpaceInformationPtr MakeSpaceInformation(const Robot& robot, const Extent& extent);

// Conversions between our State / Control and OMPL's, for spaces made by MakeStateSpace /
// MakeControlSpace of a robot of the same system.
State FromOmpl(const Robot& robot, const ompl::base::State* state);
void ToOmpl(const Robot& robot, const State& s, ompl::base::State* state);
Control FromOmpl(const ompl::control::Control* control);
void ToOmpl(const Control& u, ompl::control::Control* control);

}  // namespace lcplan::dynamics

#endif  // LCPLAN_DYNAMICS_OMPL_SPACE_H_
