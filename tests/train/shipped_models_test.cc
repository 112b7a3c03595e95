// The shipped models (models/*.lcm, produced by `make models`) load, match core/dynamics' robots
// and pass the eval targets.
#include <gtest/gtest.h>

#include <random>

#include "lcplan/learn/controller.h"
#include "lcplan/learn/random.h"
#include "lcplan/train/eval.h"
#include "tests/train/test_models.h"

namespace lcplan::train {
namespace {

class LearnShippedModelTest : public ::testing::TestWithParam<bool> {};

TEST_P(LearnShippedModelTest, LoadsMatchesTheRobotAndPassesTheTargets) {
  const bool second = GetParam();
  const std::string path = std::string(LCPLAN_SOURCE_DIR) +
                           (second ? "/models/second_order.lcm" : "/models/first_order.lcm");
  auto c = learn::Controller::Load(path);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_TRUE((*c)->CheckRobot(TestRobot(second)).ok()) << (*c)->CheckRobot(TestRobot(second));
  EXPECT_EQ((*c)->system(),
            second ? dynamics::System::kSecondOrder : dynamics::System::kFirstOrder);
  const v1::TrainingInfo& t = (*c)->training();
  // The paper's targets, on the validation split (recorded at training time by `make models`).
  if (second) {
    EXPECT_LT(t.control_duration_mse(), 0.05);
  } else {
    EXPECT_LT(t.combined_mse(), 0.01);
  }
  // Live reach check: predicted controls land near random reachable targets.
  EvalOptions o;
  o.targets = 2000;
  auto r = EvaluateController(**c, nullptr, o);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r->median_position_error_m, 0.15);
  EXPECT_LT(r->p90_position_error_m, 0.5);
  EXPECT_LT(r->median_heading_error_rad, 0.3);
}

// The sample-based expansion asks the network for waypoints it can reach: from random states
// (second order: wheel speeds uniform in the bounds), the predicted control ends within the
// paper's epsilon of the sampled waypoint most of the time. Second order used to draw the
// body-frame offset and the goal speeds independently of the current speeds (still what a model
// without waypoint groups does): then almost no waypoint was reachable.
double ReachedShare(const learn::Controller& c, uint64_t seed) {
  const dynamics::Robot& robot = c.robot();
  const dynamics::Epsilon eps = dynamics::PaperEpsilon(robot);
  std::mt19937_64 rng(seed);
  const int n = 2000;
  int reached = 0;
  for (int i = 0; i < n; ++i) {
    dynamics::State from{learn::UniformIn(rng, -10, 10), learn::UniformIn(rng, -10, 10),
                         learn::UniformIn(rng, -3.14, 3.14)};
    if (robot.system() == dynamics::System::kSecondOrder) {
      from.v_left = learn::UniformIn(rng, -0.7, 0.7);
      from.v_right = learn::UniformIn(rng, -0.7, 0.7);
    }
    const dynamics::State w = c.SampleWaypoint(from, rng);
    const learn::Prediction p = c.Predict(from, w);
    reached += dynamics::WithinEpsilon(robot.Propagate(from, p.control, p.steps), w, eps);
  }
  return static_cast<double>(reached) / n;
}

TEST_P(LearnShippedModelTest, SampledWaypointsAreReachable) {
  const bool second = GetParam();
  const std::string path = std::string(LCPLAN_SOURCE_DIR) +
                           (second ? "/models/second_order.lcm" : "/models/first_order.lcm");
  auto c = learn::Controller::Load(path);
  ASSERT_TRUE(c.ok()) << c.status();
  const double share = ReachedShare(**c, 17);
  EXPECT_GT(share, second ? 0.7 : 0.6) << share;
  if (second) {
    ASSERT_GT((*c)->model().waypoint_groups_size(), 0);
    v1::ControllerModel without = (*c)->model();
    without.clear_waypoint_groups();
    auto old_sampler = learn::Controller::FromProto(without, "without groups");
    ASSERT_TRUE(old_sampler.ok()) << old_sampler.status();
    const double old_share = ReachedShare(**old_sampler, 17);
    EXPECT_LT(old_share, 0.05) << old_share;
    EXPECT_GT(share, 10 * old_share);
  }
}

INSTANTIATE_TEST_SUITE_P(Systems, LearnShippedModelTest, ::testing::Bool());

}  // namespace
}  // namespace lcplan::train
