// The shipped models (models/*.lcm, produced by `make models`) load, match core/dynamics' robots
// and pass the eval targets.
#include <gtest/gtest.h>

#include "lcplan/learn/controller.h"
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

INSTANTIATE_TEST_SUITE_P(Systems, LearnShippedModelTest, ::testing::Bool());

}  // namespace
}  // namespace lcplan::train
