#include "lcplan/dynamics/ompl_space.h"

#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace lcplan::dynamics {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

class OmplSpaceTest : public ::testing::TestWithParam<System> {
 protected:
  Robot MakeRobot() const {
    return GetParam() == System::kFirstOrder ? Robot{FirstOrderParams{}}
                                             : Robot{SecondOrderParams{}};
  }
};

TEST_P(OmplSpaceTest, StateConversionRoundTrips) {
  const Robot robot = MakeRobot();
  auto si = MakeSpaceInformation(robot, {0, 10, 0, 10});
  ob::ScopedState<> state(si->getStateSpace());
  const State s{1.5, 2.5, -0.75, 0.3, -0.2};
  ToOmpl(robot, s, state.get());
  const State back = FromOmpl(robot, state.get());
  EXPECT_EQ(back.x, s.x);
  EXPECT_EQ(back.y, s.y);
  EXPECT_EQ(back.theta, s.theta);
  if (robot.system() == System::kSecondOrder) {
    EXPECT_EQ(back.v_left, s.v_left);
    EXPECT_EQ(back.v_right, s.v_right);
  }
  EXPECT_EQ(si->getStateSpace()->getDimension(), static_cast<unsigned>(robot.state_dim()));
}

TEST_P(OmplSpaceTest, PropagatorMatchesRobotPropagate) {
  const Robot robot = MakeRobot();
  auto si = MakeSpaceInformation(robot, {-10, 10, -10, 10});
  si->setup();
  ob::ScopedState<> start(si->getStateSpace()), end(si->getStateSpace());
  ToOmpl(robot, State{1, 1, 0.2, 0.1, 0.1}, start.get());
  oc::Control* c = si->allocControl();
  ToOmpl(Control{0.15, -0.1}, c);
  si->propagate(start.get(), c, 17, end.get());
  const State expect = robot.Propagate(State{1, 1, 0.2, 0.1, 0.1}, {0.15, -0.1}, 17);
  const State got = FromOmpl(robot, end.get());
  EXPECT_EQ(got.x, expect.x);
  EXPECT_EQ(got.y, expect.y);
  EXPECT_EQ(got.theta, expect.theta);
  si->freeControl(c);
  EXPECT_DOUBLE_EQ(si->getPropagationStepSize(), 0.1);
  EXPECT_EQ(si->getMinControlDuration(), 5u);
  EXPECT_EQ(si->getMaxControlDuration(), 50u);
}

// OMPL's own control RRT solves an obstacle-free problem with our adapters, and the solution
// re-propagates exactly (PathControl::check).
TEST_P(OmplSpaceTest, OmplRrtSolvesObstacleFreeProblem) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(42);
  const Robot robot = MakeRobot();
  auto si = MakeSpaceInformation(robot, {0, 10, 0, 10});
  oc::SimpleSetup setup(si);
  // The checker is stored in `si`: it borrows the space information (a captured shared_ptr would
  // be a reference cycle that never frees either).
  const oc::SpaceInformation* space = si.get();
  setup.setStateValidityChecker([space](const ob::State* s) { return space->satisfiesBounds(s); });
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  ToOmpl(robot, State{1, 1, 0, 0, 0}, start.get());
  ToOmpl(robot, State{7, 6, 0, 0, 0}, goal.get());
  // Goal region: OMPL distance (position + heading [+ 0.5 x wheel speeds]) below 1.
  setup.setStartAndGoalStates(start, goal, 1.0);
  setup.setPlanner(std::make_shared<oc::RRT>(si));
  const ob::PlannerStatus status = setup.solve(20.0);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
  oc::PathControl& path = setup.getSolutionPath();
  EXPECT_TRUE(path.check());
  const State end = FromOmpl(robot, path.getStates().back());
  EXPECT_LT(DistanceE(end, State{7, 6, 0, 0, 0}), 1.0);
  for (double d : path.getControlDurations()) {
    const double steps = d / robot.step_s();
    EXPECT_NEAR(steps, std::round(steps), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(BothRobots, OmplSpaceTest,
                         ::testing::Values(System::kFirstOrder, System::kSecondOrder),
                         [](const auto& info) { return std::string(SystemName(info.param)); });

}  // namespace
}  // namespace lcplan::dynamics
