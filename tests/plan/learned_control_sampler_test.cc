// The OMPL DirectedControlSampler on the learned controller.
#include "core/plan/expanders/learned_control_sampler.h"

#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>

#include "lcplan/dynamics/ompl_space.h"
#include "lcplan/learn/random.h"
#include "tests/train/test_models.h"

namespace lcplan::plan {
namespace {

class LearnedControlSamplerTest : public ::testing::TestWithParam<bool> {};

TEST_P(LearnedControlSamplerTest, SampleToPropagatesThePredictionWhileValid) {
  const dynamics::Robot robot = train::TestRobot(GetParam());
  auto c = learn::Controller::FromProto(train::TestModel(GetParam(), 3), "test");
  ASSERT_TRUE(c.ok()) << c.status();
  auto si = dynamics::MakeSpaceInformation(robot, {-20, 20, -20, 20});
  // Valid left of x = -2 m (1 m right of the start).
  si->setStateValidityChecker(
      [&](const ompl::base::State* s) { return dynamics::FromOmpl(robot, s).x < -2.0; });
  si->setDirectedControlSamplerAllocator(MakeLearnedSamplerAllocator(*c, {}));
  si->setup();
  auto sampler = si->allocDirectedControlSampler();
  ompl::control::Control* control = si->allocControl();
  ompl::base::State* source = si->allocState();
  ompl::base::State* dest = si->allocState();
  std::mt19937_64 rng(4);
  int truncated = 0;
  for (int i = 0; i < 200; ++i) {
    dynamics::State from{-3.0, 0.5, learn::UniformIn(rng, -3, 3), 0.0, 0.0};
    const dynamics::State to = (*c)->SampleWaypoint(from, rng);
    dynamics::ToOmpl(robot, from, source);
    dynamics::ToOmpl(robot, to, dest);
    const unsigned steps = sampler->sampleTo(control, source, dest);
    const learn::Prediction p = (*c)->Predict(from, to);
    const dynamics::Control u = dynamics::FromOmpl(control);
    EXPECT_DOUBLE_EQ(u.left, p.control.left);
    EXPECT_DOUBLE_EQ(u.right, p.control.right);
    EXPECT_LE(steps, static_cast<unsigned>(p.steps));
    truncated += steps < static_cast<unsigned>(p.steps);
    const dynamics::State end = robot.Propagate(from, p.control, static_cast<int>(steps));
    const dynamics::State got = dynamics::FromOmpl(robot, dest);
    EXPECT_NEAR(got.x, end.x, 1e-9);
    EXPECT_NEAR(got.y, end.y, 1e-9);
    EXPECT_LT(got.x, -2.0);
  }
  EXPECT_GT(truncated, 0);  // some motions cross x = -2 and stop before it
  si->freeControl(control);
  si->freeState(source);
  si->freeState(dest);
}

TEST_P(LearnedControlSamplerTest, RandomFractionUsesSeededRandomControls) {
  const dynamics::Robot robot = train::TestRobot(GetParam());
  auto c = learn::Controller::FromProto(train::TestModel(GetParam(), 2), "test");
  ASSERT_TRUE(c.ok());
  auto si = dynamics::MakeSpaceInformation(robot, {-20, 20, -20, 20});
  si->setStateValidityChecker([](const ompl::base::State*) { return true; });
  si->setup();
  LearnedDirectedControlSampler::Options o;
  o.random_fraction = 0.5;
  o.seed = 9;
  LearnedDirectedControlSampler a(si.get(), *c, o), b(si.get(), *c, o);
  ompl::control::Control* ca = si->allocControl();
  ompl::control::Control* cb = si->allocControl();
  ompl::base::State* source = si->allocState();
  ompl::base::State* da = si->allocState();
  ompl::base::State* db = si->allocState();
  dynamics::ToOmpl(robot, dynamics::State{}, source);
  for (int i = 0; i < 100; ++i) {
    dynamics::ToOmpl(robot, dynamics::State{1.0, 1.0, 0.5, 0.1, 0.1}, da);
    dynamics::ToOmpl(robot, dynamics::State{1.0, 1.0, 0.5, 0.1, 0.1}, db);
    EXPECT_EQ(a.sampleTo(ca, source, da), b.sampleTo(cb, nullptr, source, db));
    EXPECT_EQ(dynamics::FromOmpl(ca).left, dynamics::FromOmpl(cb).left);
  }
  EXPECT_GT(a.random_calls(), 20u);
  EXPECT_GT(a.learned_calls(), 20u);
  si->freeControl(ca);
  si->freeControl(cb);
  si->freeState(source);
  si->freeState(da);
  si->freeState(db);
}

INSTANTIATE_TEST_SUITE_P(Systems, LearnedControlSamplerTest, ::testing::Bool());

}  // namespace
}  // namespace lcplan::plan
