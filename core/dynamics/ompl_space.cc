#include "lcplan/dynamics/ompl_space.h"

#include <cmath>
#include <memory>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

namespace lcplan::dynamics {
namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

// Weight of the wheel-speed component in the second-order distance.
constexpr double kWheelSpeedDistanceWeight = 0.5;

const ob::SE2StateSpace::StateType* Se2Of(const Robot& robot, const ob::State* state) {
  if (robot.system() == System::kFirstOrder) return state->as<ob::SE2StateSpace::StateType>();
  return state->as<ob::CompoundStateSpace::StateType>()->as<ob::SE2StateSpace::StateType>(0);
}

ob::SE2StateSpace::StateType* Se2Of(const Robot& robot, ob::State* state) {
  if (robot.system() == System::kFirstOrder) return state->as<ob::SE2StateSpace::StateType>();
  return state->as<ob::CompoundStateSpace::StateType>()->as<ob::SE2StateSpace::StateType>(0);
}

}  // namespace

ob::StateSpacePtr MakeStateSpace(const Robot& robot, const Extent& extent) {
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, extent.x_min_m);
  bounds.setHigh(0, extent.x_max_m);
  bounds.setLow(1, extent.y_min_m);
  bounds.setHigh(1, extent.y_max_m);
  se2->setBounds(bounds);
  if (robot.system() == System::kFirstOrder) return se2;

  auto wheels = std::make_shared<ob::RealVectorStateSpace>(2);
  wheels->setBounds(-robot.wheel_speed_max_mps(), robot.wheel_speed_max_mps());
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  compound->addSubspace(se2, 1.0);
  compound->addSubspace(wheels, kWheelSpeedDistanceWeight);
  compound->lock();
  return compound;
}

oc::ControlSpacePtr MakeControlSpace(const Robot& robot, const ob::StateSpacePtr& space) {
  auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(-robot.control_max());
  bounds.setHigh(robot.control_max());
  controls->setBounds(bounds);
  return controls;
}

RobotPropagator::RobotPropagator(const oc::SpaceInformationPtr& si, const Robot& robot)
    : oc::StatePropagator(si), robot_(robot) {}

void RobotPropagator::propagate(const ob::State* state, const oc::Control* control, double duration,
                                ob::State* result) const {
  const int steps = static_cast<int>(std::lround(duration / robot_.step_s()));
  const State end = robot_.Propagate(FromOmpl(robot_, state), FromOmpl(control), steps);
  ToOmpl(robot_, end, result);
}

oc::SpaceInformationPtr MakeSpaceInformation(const Robot& robot, const Extent& extent) {
  auto space = MakeStateSpace(robot, extent);
  auto si = std::make_shared<oc::SpaceInformation>(space, MakeControlSpace(robot, space));
  si->setStatePropagator(std::make_shared<RobotPropagator>(si, robot));
  si->setPropagationStepSize(robot.step_s());
  si->setMinMaxControlDuration(static_cast<unsigned>(robot.timing().min_steps),
                               static_cast<unsigned>(robot.timing().max_steps));
  return si;
}

State FromOmpl(const Robot& robot, const ob::State* state) {
  const auto* se2 = Se2Of(robot, state);
  State s;
  s.x = se2->getX();
  s.y = se2->getY();
  s.theta = se2->getYaw();
  if (robot.system() == System::kSecondOrder) {
    const auto* v =
        state->as<ob::CompoundStateSpace::StateType>()->as<ob::RealVectorStateSpace::StateType>(1);
    s.v_left = v->values[0];
    s.v_right = v->values[1];
  }
  return s;
}

void ToOmpl(const Robot& robot, const State& s, ob::State* state) {
  auto* se2 = Se2Of(robot, state);
  se2->setXY(s.x, s.y);
  se2->setYaw(s.theta);
  if (robot.system() == System::kSecondOrder) {
    auto* v =
        state->as<ob::CompoundStateSpace::StateType>()->as<ob::RealVectorStateSpace::StateType>(1);
    v->values[0] = s.v_left;
    v->values[1] = s.v_right;
  }
}

Control FromOmpl(const oc::Control* control) {
  const auto* c = control->as<oc::RealVectorControlSpace::ControlType>();
  return {c->values[0], c->values[1]};
}

void ToOmpl(const Control& u, oc::Control* control) {
  auto* c = control->as<oc::RealVectorControlSpace::ControlType>();
  c->values[0] = u.left;
  c->values[1] = u.right;
}

}  // namespace lcplan::dynamics
