// Small real models for the tests: a short datagen run plus a few training epochs.
#ifndef LCPLAN_TESTS_TRAIN_TEST_MODELS_H_
#define LCPLAN_TESTS_TRAIN_TEST_MODELS_H_

#include "lcplan/train/datagen.h"
#include "lcplan/train/train.h"

namespace lcplan::train {

inline dynamics::Robot TestRobot(bool second) {
  return second ? dynamics::Robot(dynamics::SecondOrderParams{})
                : dynamics::Robot(dynamics::FirstOrderParams{});
}

inline v1::ControlDataset TestDataset(bool second, uint64_t controls = 150000) {
  DatagenOptions o;
  o.controls = controls;
  o.origins = 16;
  o.probes = 500;
  return *GenerateDataset(TestRobot(second), o);
}

inline v1::ControllerModel TestModel(bool second, int epochs = 8) {
  TrainOptions t;
  t.max_epochs = epochs;
  return TrainController(TestDataset(second), t)->model;
}

}  // namespace lcplan::train

#endif  // LCPLAN_TESTS_TRAIN_TEST_MODELS_H_
