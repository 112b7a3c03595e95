// The trainable network of the learned controller (training side, double precision): fully
// connected layers, each hidden one followed by BatchNorm1d and tanh, the last one linear:
//   in -> [Dense -> BatchNorm -> tanh] x hidden.size() -> Dense -> out
// with hand-written back-propagation, Adam, and export to the inference format (batch norm folded
// into the dense weights, see Fold()).
//
// Batches are column-major matrices, one example per column (features x batch).
// Thread-safety: none; one Mlp per training run.
#ifndef LCPLAN_TRAIN_NETWORK_H_
#define LCPLAN_TRAIN_NETWORK_H_

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::train {

// y = W x + b.
struct DenseLayer {
  Eigen::MatrixXd w, dw;  // outputs x inputs
  Eigen::VectorXd b, db;
  Eigen::MatrixXd x;  // cached input (training)

  // He/Xavier-style uniform initialisation in +-sqrt(6 / (in + out)), from `rng`.
  DenseLayer(int inputs, int outputs, std::mt19937_64& rng);
  Eigen::MatrixXd Forward(const Eigen::MatrixXd& in, bool cache);
  // Accumulates dw, db (+=) and returns dL/dx.
  Eigen::MatrixXd Backward(const Eigen::MatrixXd& d_out);
};

// BatchNorm1d over the batch dimension: training uses batch mean and biased variance and updates
// the running statistics (momentum, unbiased variance, as PyTorch); eval uses the running ones.
struct BatchNormLayer {
  Eigen::VectorXd gamma, beta, dgamma, dbeta;
  Eigen::VectorXd running_mean, running_var;
  double momentum = 0.1;
  double eps = 1e-5;
  Eigen::MatrixXd x_hat;    // cached (training)
  Eigen::VectorXd inv_std;  // cached (training)

  explicit BatchNormLayer(int features);
  // training: batch statistics (REQUIRES batch >= 2) and running-stat update if update_running.
  Eigen::MatrixXd Forward(const Eigen::MatrixXd& in, bool training, bool update_running);
  Eigen::MatrixXd Backward(const Eigen::MatrixXd& d_out);
  // Per-feature scale s and shift t of the eval-mode transform y = s * x + t.
  void EvalAffine(Eigen::VectorXd* scale, Eigen::VectorXd* shift) const;
};

class Mlp {
 public:
  // REQUIRES: inputs, outputs >= 1, every hidden size >= 1.
  Mlp(int inputs, const std::vector<int>& hidden, int outputs, uint64_t seed);

  // Training mode: batch statistics, caches for Backward, running stats updated.
  // Eval mode (training = false): running statistics, no caches.
  Eigen::MatrixXd Forward(const Eigen::MatrixXd& x, bool training);
  // Training-mode forward that neither caches nor updates running statistics (for gradient checks).
  Eigen::MatrixXd ForwardNoUpdate(const Eigen::MatrixXd& x);
  // Back-propagates dL/d(output) of the last training-mode Forward; gradients accumulate (+=) into
  // the layers' d* members and dL/dx is returned.
  Eigen::MatrixXd Backward(const Eigen::MatrixXd& d_out);
  void ZeroGrad();

  // One Adam step on every parameter with the accumulated gradients.
  void AdamStep(double learning_rate, double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-8);

  // Inference layers: batch norm folded into each hidden dense layer (W' = diag(s) W,
  // b' = s * b + t), tanh activations, identity on the last.
  std::vector<v1::DenseLayer> Fold() const;
  // Parameters of the folded network (weights + biases).
  int FoldedParameterCount() const;

  // All parameters flattened (dense, then batch norm gamma/beta, layer by layer) and the matching
  // gradients; SetParameters writes them back (same layout). Running statistics are not included.
  std::vector<double> Parameters() const;
  std::vector<double> Gradients() const;
  void SetParameters(const std::vector<double>& values);
  // Running statistics flattened (mean, var per batch-norm layer).
  std::vector<double> RunningStats() const;
  void SetRunningStats(const std::vector<double>& values);

  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }
  const std::vector<int>& hidden() const { return hidden_; }
  std::vector<DenseLayer>& dense() { return dense_; }
  std::vector<BatchNormLayer>& norms() { return norms_; }

 private:
  Eigen::MatrixXd Run(const Eigen::MatrixXd& x, bool training, bool cache, bool update_running);
  // Calls fn(value, grad) for every parameter array.
  template <typename F>
  void ForEachArray(F&& fn);

  int inputs_, outputs_;
  std::vector<int> hidden_;
  std::vector<DenseLayer> dense_;
  std::vector<BatchNormLayer> norms_;
  std::vector<Eigen::MatrixXd> tanh_out_;  // cached activations (training)
  std::vector<std::vector<double>> adam_m_, adam_v_;
  int adam_t_ = 0;
};

}  // namespace lcplan::train

#endif  // LCPLAN_TRAIN_NETWORK_H_
