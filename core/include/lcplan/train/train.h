// Training the learned controller on a dataset from GenerateDataset (the paper's "Model training
// setup"), and the model's normalisation / validation metrics.
//
// Network: inputs (delta_r, delta_phi, delta_theta[, v_goal_l, v_goal_r, v_init_l, v_init_r]) and
// outputs (control_l, control_r, duration_s), every one scaled to [-1, 1] by its range; hidden
// layers Dense + BatchNorm1d + tanh; first order 3->64->16->3, second order 7->64->32->3 by
// default. Loss per minibatch (normalised units):
//   L = sum_k w_k mean_b (o_k - t_k)^2 / sum_k w_k                  (control-duration MSE)
//     + state_loss_weight * mean_b mean_j (s_j(o) - s*_j)^2          (state MSE)
// where s(o) is the state the (clamped) predicted control reaches in the predicted duration under
// the EXACT dynamics (diff_dynamics.h, differentiated by forward-mode autodiff) and s* the
// example's end state, both scaled: position by 2 / r_max, heading difference (wrapped) by 1 / pi,
// wheel speeds by 1 / v_max. Adam, shuffled minibatches, a seeded train/validation split, early
// stopping on the validation loss (the best epoch's weights are kept), learning rate halved on
// plateaus.
//
// Determinism: the same dataset, options and seed give bit-identical weights (single-threaded
// Eigen, seeded initialisation and shuffling). Thread-safety: no shared state.
#ifndef LCPLAN_TRAIN_TRAIN_H_
#define LCPLAN_TRAIN_TRAIN_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::train {

struct TrainOptions {
  // Hidden layer sizes; empty = the paper's ({64, 16} first order, {64, 32} second order).
  std::vector<int> hidden;
  int max_epochs = 300;
  int batch_size = 128;
  double learning_rate = 3e-3;
  // Learning rate is halved after this many epochs without a validation improvement...
  int plateau_epochs = 12;
  // ...and training stops after this many (early stopping).
  int patience_epochs = 40;
  double min_learning_rate = 1e-5;
  // Share of the examples held out for validation (seeded split).
  double validation_share = 0.1;
  // Weights of (control left, control right, duration) in the control-duration MSE.
  std::array<double, 3> output_weights = {1.0, 1.0, 1.0};
  // Weight of the state MSE (the loss through the dynamics); 0 disables it.
  double state_loss_weight = 1.0;
  uint64_t seed = 1;
  // Recorded in TrainingInfo.command.
  std::string command;
  // Called after every epoch with its statistics. May be empty.
  std::function<void(const struct EpochStats&)> on_epoch;
};

struct EpochStats {
  int epoch = 0;  // 1-based
  double train_loss = 0.0;
  double validation_loss = 0.0;
  double validation_control_duration_mse = 0.0;
  double validation_state_mse = 0.0;
  double learning_rate = 0.0;
  double elapsed_s = 0.0;
};

struct TrainResult {
  v1::ControllerModel model;
  std::vector<EpochStats> curve;
};

// Trains a controller on `data`. Errors: kInvalidArgument (bad options, fewer than 16 examples,
// unknown robot), naming the problem.
absl::StatusOr<TrainResult> TrainController(const v1::ControlDataset& data,
                                            const TrainOptions& options);

// The indices of the validation examples of a dataset of `n` examples under (seed, share): the
// split TrainController uses, for evaluation.
std::vector<int> ValidationIndices(int n, uint64_t seed, double share);

// The training loss (control-duration MSE + state_loss_weight * state MSE, see the file comment)
// of normalised network outputs `outputs` (3 x indices.size()) for examples `indices` of `data`;
// if d_outputs is non-null it receives dL/d(outputs). Parts are returned through the pointers
// when non-null. For gradient checks and evaluation. REQUIRES: a valid dataset.
double TrainingLoss(const v1::ControlDataset& data, const TrainOptions& options,
                    const Eigen::MatrixXd& outputs, const std::vector<int>& indices,
                    Eigen::MatrixXd* d_outputs, double* control_duration_mse = nullptr,
                    double* state_mse = nullptr);

// Physical network inputs of example i of `data` (input_dim entries): learn::MoveFeatures of the
// example's move (the dataset's moves start at the origin, heading 0), the layout inference uses.
void ExampleFeatures(const v1::ControlDataset& data, int i, double* features);

}  // namespace lcplan::train

#endif  // LCPLAN_TRAIN_TRAIN_H_
