// The network's feature layout is written once (lcplan/learn/features.h): training computes the
// features of the dataset's moves and inference those of (state, waypoint) pairs through it, a
// model records its names, and the loader refuses a model whose names differ.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "lcplan/learn/controller.h"
#include "lcplan/learn/features.h"
#include "tests/train/test_models.h"

namespace lcplan::train {
namespace {

class LearnFeatureLayoutTest : public ::testing::TestWithParam<bool> {
 protected:
  static v1::ControlDataset Dataset(bool second) { return TestDataset(second, 20000); }
  static v1::ControllerModel Model(const v1::ControlDataset& data) {
    TrainOptions o;
    o.max_epochs = 1;
    return TrainController(data, o)->model;
  }
};

// The dataset's moves start at the origin with heading 0 and the initial wheel speeds: the
// controller given that start and the move's end state computes the trainer's features exactly.
TEST_P(LearnFeatureLayoutTest, TrainingAndInferenceComputeTheSameFeatures) {
  const v1::ControlDataset data = Dataset(GetParam());
  auto c = learn::Controller::FromProto(Model(data), "model");
  ASSERT_TRUE(c.ok()) << c.status();
  const int n = (*c)->input_dim();
  ASSERT_EQ(n, learn::FeatureCount((*c)->system()));
  for (int i = 0; i < data.steps_size(); ++i) {
    double trained[learn::kMaxFeatures], inferred[learn::kMaxFeatures];
    ExampleFeatures(data, i, trained);
    const dynamics::State from{0.0, 0.0, 0.0, data.init_v_left_mps(i), data.init_v_right_mps(i)};
    const dynamics::State end{data.end_x_m(i), data.end_y_m(i), data.end_theta_rad(i),
                              data.end_v_left_mps(i), data.end_v_right_mps(i)};
    (*c)->Features(from, end, inferred);
    for (int k = 0; k < n; ++k) {
      ASSERT_EQ(trained[k], inferred[k]) << "example " << i << ", feature " << k;
    }
  }
}

// The training features, bit for bit, as the shipped models were trained on them (`make models`
// reproduces those files only while these stay the same).
TEST_P(LearnFeatureLayoutTest, TrainingFeaturesAreTheShippedModelsOnes) {
  const bool second = GetParam();
  const v1::ControlDataset data = Dataset(second);
  for (int i = 0; i < data.steps_size(); ++i) {
    double f[learn::kMaxFeatures];
    ExampleFeatures(data, i, f);
    ASSERT_EQ(f[0], std::hypot(data.end_x_m(i), data.end_y_m(i))) << i;
    ASSERT_EQ(f[1], std::atan2(data.end_y_m(i), data.end_x_m(i))) << i;
    ASSERT_EQ(f[2], dynamics::WrapAngle(data.end_theta_rad(i))) << i;
    if (!second) continue;
    ASSERT_EQ(f[3], data.end_v_left_mps(i)) << i;
    ASSERT_EQ(f[4], data.end_v_right_mps(i)) << i;
    ASSERT_EQ(f[5], data.init_v_left_mps(i)) << i;
    ASSERT_EQ(f[6], data.init_v_right_mps(i)) << i;
  }
}

TEST_P(LearnFeatureLayoutTest, TheModelRecordsTheLayoutAndTheLoaderRefusesAnother) {
  const bool second = GetParam();
  const v1::ControllerModel model = Model(Dataset(second));
  const dynamics::System system =
      second ? dynamics::System::kSecondOrder : dynamics::System::kFirstOrder;
  ASSERT_EQ(model.input_names_size(), learn::FeatureCount(system));
  for (int k = 0; k < model.input_names_size(); ++k) {
    EXPECT_EQ(model.input_names(k), learn::FeatureNames(system)[k]);
  }
  EXPECT_TRUE(learn::Controller::FromProto(model, "model").ok());

  v1::ControllerModel swapped = model;
  std::swap(*swapped.mutable_input_names(0), *swapped.mutable_input_names(1));
  auto c = learn::Controller::FromProto(swapped, "swapped.lcm");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), absl::StatusCode::kDataLoss);
  const std::string message(c.status().message());
  EXPECT_NE(message.find("swapped.lcm: invalid controller model: input_names [delta_phi_rad, "
                         "delta_r_m, delta_theta_rad"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("differ from the feature layout [delta_r_m, delta_phi_rad"),
            std::string::npos)
      << message;

  v1::ControllerModel unnamed = model;
  unnamed.clear_input_names();
  EXPECT_EQ(learn::Controller::FromProto(unnamed, "unnamed.lcm").status().code(),
            absl::StatusCode::kDataLoss);
}

INSTANTIATE_TEST_SUITE_P(Systems, LearnFeatureLayoutTest, ::testing::Bool(), [](const auto& info) {
  return info.param ? "SecondOrder" : "FirstOrder";
});

}  // namespace
}  // namespace lcplan::train
