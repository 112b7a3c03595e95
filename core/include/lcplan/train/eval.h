// Evaluation of a trained controller (what `lcplan-train eval` reports).
//
// Validation metrics (normalised units, on the validation split the model was trained with, so
// they need the source dataset): control_duration_mse = mean over examples and the 3 outputs of
// (clamp(network output, -1, 1) - target)^2; state_mse = mean over examples and state parts of
// the squared scaled difference between the state the PREDICTED control reaches (inference path:
// whole steps, clamped, exact dynamics) and the example's end state (scales as in train.h);
// combined_mse = control_duration_mse + state_mse.
// Reach metrics (no dataset needed): from random start states (pose uniform in a 20 m square,
// heading uniform; second order: wheel speeds uniform within the bounds), a random constant
// control for a random whole number of steps gives a reachable target (its wheel speeds are the
// goal speeds); the predicted control is propagated from the start and compared with the target.
//
// Thread-safety: pure function of its inputs.
#ifndef LCPLAN_TRAIN_EVAL_H_
#define LCPLAN_TRAIN_EVAL_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/learn/controller.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::train {

struct EvalOptions {
  // Random reachable targets for the reach metrics.
  int targets = 4000;
  uint64_t seed = 7;
  // Pairs kept for pictures (the first ones).
  int keep_pairs = 500;
};

struct EvalPair {
  dynamics::State start, target, reached;
  learn::Prediction prediction;
};

struct EvalResult {
  int parameters = 0;
  // Validation metrics; has_validation is false without a dataset.
  bool has_validation = false;
  int validation_examples = 0;
  double control_duration_mse = 0.0;
  double state_mse = 0.0;
  double combined_mse = 0.0;
  // Reach metrics over EvalOptions::targets random reachable targets.
  double median_position_error_m = 0.0;
  double p90_position_error_m = 0.0;
  double median_heading_error_rad = 0.0;
  double p90_heading_error_rad = 0.0;
  double median_velocity_error_mps = 0.0;  // second order (d_V), else 0
  // Share of targets reached within the datagen epsilon (every part).
  double within_epsilon_share = 0.0;
  std::vector<EvalPair> pairs;
};

// `data` may be null (no validation metrics). Errors: kInvalidArgument if `data` is for another
// robot than the controller or has a different size than the model was trained on.
absl::StatusOr<EvalResult> EvaluateController(const learn::Controller& controller,
                                              const v1::ControlDataset* data,
                                              const EvalOptions& options);

}  // namespace lcplan::train

#endif  // LCPLAN_TRAIN_EVAL_H_
