// Training lowers the validation loss, and is deterministic for a seed.
#include "lcplan/train/train.h"

#include <gtest/gtest.h>

#include "tests/train/test_models.h"

namespace lcplan::train {
namespace {

class LearnTrainTest : public ::testing::TestWithParam<bool> {};

TEST_P(LearnTrainTest, LowersValidationLossAndIsDeterministic) {
  const v1::ControlDataset data = TestDataset(GetParam(), 100000);
  TrainOptions o;
  o.max_epochs = 12;
  o.seed = 21;
  auto a = TrainController(data, o);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_GE(a->curve.size(), 2u);
  double best = a->curve.front().validation_loss;
  for (const EpochStats& e : a->curve) best = std::min(best, e.validation_loss);
  EXPECT_LT(best, 0.5 * a->curve.front().validation_loss);
  EXPECT_DOUBLE_EQ(a->model.training().validation_loss(), best);
  auto b = TrainController(data, o);
  ASSERT_TRUE(b.ok());
  ASSERT_EQ(a->model.layers_size(), b->model.layers_size());
  for (int l = 0; l < a->model.layers_size(); ++l) {
    EXPECT_EQ(a->model.layers(l).SerializeAsString(), b->model.layers(l).SerializeAsString());
  }
  o.seed = 22;
  auto c = TrainController(data, o);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->model.layers(0).weights(0), c->model.layers(0).weights(0));
}

INSTANTIATE_TEST_SUITE_P(Systems, LearnTrainTest, ::testing::Bool());

TEST(LearnTrainOptionsTest, RejectsBadOptionsAndTinyData) {
  TrainOptions o;
  o.batch_size = 1;
  EXPECT_EQ(TrainController(TestDataset(false, 20000), o).status().code(),
            absl::StatusCode::kInvalidArgument);
  v1::ControlDataset tiny;
  tiny.mutable_robot()->set_system(v1::ROBOT_SYSTEM_FIRST_ORDER);
  EXPECT_FALSE(TrainController(tiny, TrainOptions{}).ok());
}

}  // namespace
}  // namespace lcplan::train
