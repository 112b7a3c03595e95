// Finite-difference gradient checks of every layer, and batch-norm folding.
#include "lcplan/train/network.h"

#include <gtest/gtest.h>

#include <random>

#include "lcplan/learn/controller.h"
#include "lcplan/learn/features.h"
#include "lcplan/train/datagen.h"

namespace lcplan::train {
namespace {

Eigen::MatrixXd RandomMatrix(int rows, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
  }
  return m;
}

// Scalar test loss: sum of w .* f(x).
template <typename F>
double ScalarLoss(F&& f, const Eigen::MatrixXd& x, const Eigen::MatrixXd& w) {
  return (f(x).array() * w.array()).sum();
}

TEST(LearnNetworkTest, DenseGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(3);
  DenseLayer d(4, 5, rng);
  const Eigen::MatrixXd x = RandomMatrix(4, 7, 1), w = RandomMatrix(5, 7, 2);
  d.Forward(x, true);
  const Eigen::MatrixXd dx = d.Backward(w);
  const double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 7; ++j) {
      Eigen::MatrixXd xp = x, xm = x;
      xp(i, j) += h;
      xm(i, j) -= h;
      const double fd =
          ((d.Forward(xp, false) - d.Forward(xm, false)).array() * w.array()).sum() / (2 * h);
      EXPECT_NEAR(dx(i, j), fd, 1e-6);
    }
  }
  for (int o = 0; o < 5; ++o) {
    for (int i = 0; i < 4; ++i) {
      const double keep = d.w(o, i);
      d.w(o, i) = keep + h;
      const double lp = (d.Forward(x, false).array() * w.array()).sum();
      d.w(o, i) = keep - h;
      const double lm = (d.Forward(x, false).array() * w.array()).sum();
      d.w(o, i) = keep;
      EXPECT_NEAR(d.dw(o, i), (lp - lm) / (2 * h), 1e-6);
    }
    const double keep = d.b(o);
    d.b(o) = keep + h;
    const double lp = (d.Forward(x, false).array() * w.array()).sum();
    d.b(o) = keep - h;
    const double lm = (d.Forward(x, false).array() * w.array()).sum();
    d.b(o) = keep;
    EXPECT_NEAR(d.db(o), (lp - lm) / (2 * h), 1e-6);
  }
}

TEST(LearnNetworkTest, BatchNormGradientsMatchFiniteDifferences) {
  BatchNormLayer bn(3);
  bn.gamma << 1.5, 0.7, -0.4;
  bn.beta << 0.1, -0.2, 0.3;
  const Eigen::MatrixXd x = RandomMatrix(3, 9, 4) * 2.0, w = RandomMatrix(3, 9, 5);
  bn.Forward(x, true, false);
  const Eigen::MatrixXd dx = bn.Backward(w);
  const auto f = [&](const Eigen::MatrixXd& in) { return bn.Forward(in, true, false); };
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 9; ++j) {
      Eigen::MatrixXd xp = x, xm = x;
      xp(i, j) += h;
      xm(i, j) -= h;
      EXPECT_NEAR(dx(i, j), (ScalarLoss(f, xp, w) - ScalarLoss(f, xm, w)) / (2 * h), 1e-6);
    }
    const double g = bn.gamma(i);
    bn.gamma(i) = g + h;
    const double lp = ScalarLoss(f, x, w);
    bn.gamma(i) = g - h;
    const double lm = ScalarLoss(f, x, w);
    bn.gamma(i) = g;
    EXPECT_NEAR(bn.dgamma(i), (lp - lm) / (2 * h), 1e-6);
    const double b = bn.beta(i);
    bn.beta(i) = b + h;
    const double bp = ScalarLoss(f, x, w);
    bn.beta(i) = b - h;
    const double bm = ScalarLoss(f, x, w);
    bn.beta(i) = b;
    EXPECT_NEAR(bn.dbeta(i), (bp - bm) / (2 * h), 1e-6);
  }
}

// The whole network (dense + batch norm + tanh chain): every parameter and input.
TEST(LearnNetworkTest, MlpGradientsMatchFiniteDifferences) {
  Mlp mlp(3, {6, 4}, 3, 11);
  const Eigen::MatrixXd x = RandomMatrix(3, 8, 6), w = RandomMatrix(3, 8, 7);
  mlp.ZeroGrad();
  mlp.Forward(x, true);
  const Eigen::MatrixXd dx = mlp.Backward(w);
  const std::vector<double> grads = mlp.Gradients();
  std::vector<double> params = mlp.Parameters();
  const auto loss = [&] { return (mlp.ForwardNoUpdate(x).array() * w.array()).sum(); };
  const double h = 1e-6;
  for (size_t k = 0; k < params.size(); ++k) {
    const double keep = params[k];
    params[k] = keep + h;
    mlp.SetParameters(params);
    const double lp = loss();
    params[k] = keep - h;
    mlp.SetParameters(params);
    const double lm = loss();
    params[k] = keep;
    mlp.SetParameters(params);
    EXPECT_NEAR(grads[k], (lp - lm) / (2 * h), 1e-5) << "parameter " << k;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 8; ++j) {
      Eigen::MatrixXd xp = x, xm = x;
      xp(i, j) += h;
      xm(i, j) -= h;
      const double fd =
          ((mlp.ForwardNoUpdate(xp) - mlp.ForwardNoUpdate(xm)).array() * w.array()).sum() / (2 * h);
      EXPECT_NEAR(dx(i, j), fd, 1e-5);
    }
  }
}

// A model proto around a trained-looking Mlp (non-trivial running statistics).
v1::ControllerModel ModelFor(Mlp& mlp, const dynamics::Robot& robot) {
  // Give the batch norms non-trivial running statistics.
  for (int k = 0; k < 20; ++k) mlp.Forward(RandomMatrix(mlp.inputs(), 32, 100 + k) * 0.8, true);
  v1::ControllerModel m;
  *m.mutable_robot() = learn::RobotToProto(robot);
  // The loader checks the feature layout's names (lcplan/learn/features.h).
  for (std::string_view name : learn::FeatureNames(robot.system())) {
    m.add_input_names(std::string(name));
  }
  const int in = mlp.inputs();
  for (int k = 0; k < in; ++k) {
    m.add_input_min(-1.0);
    m.add_input_max(1.0);
  }
  for (int k = 0; k < 3; ++k) {
    m.add_output_min(-1.0);
    m.add_output_max(1.0);
  }
  for (v1::DenseLayer& l : mlp.Fold()) *m.add_layers() = l;
  m.set_t_min_s(robot.timing().min_steps * robot.step_s());
  m.set_t_max_s(robot.timing().max_steps * robot.step_s());
  v1::VelocityHistogram* h = m.mutable_velocity_histogram();
  h->set_bins(2);
  h->set_v_min_mps(-0.7);
  h->set_v_max_mps(0.7);
  for (int k = 0; k < 4; ++k) h->add_counts(k + 1);
  v1::ReachableRegion* r = m.mutable_reachable();
  r->set_bins_r(2);
  r->set_bins_phi(2);
  r->set_bins_theta(2);
  r->set_r_max_m(1.0);
  r->add_occupied(1);
  r->add_occupied(6);
  return m;
}

TEST(LearnNetworkTest, FoldedInferenceEqualsEvalModeForward) {
  for (bool second : {false, true}) {
    const dynamics::Robot robot = second ? dynamics::Robot(dynamics::SecondOrderParams{})
                                         : dynamics::Robot(dynamics::FirstOrderParams{});
    Mlp mlp(second ? 7 : 3, second ? std::vector<int>{64, 32} : std::vector<int>{64, 16}, 3, 5);
    auto c = learn::Controller::FromProto(ModelFor(mlp, robot), "test");
    ASSERT_TRUE(c.ok()) << c.status();
    const Eigen::MatrixXd x = RandomMatrix(mlp.inputs(), 50, 9);
    const Eigen::MatrixXd eval = mlp.Forward(x, false);
    for (int j = 0; j < 50; ++j) {
      float in[7], out[3];
      for (int k = 0; k < mlp.inputs(); ++k) in[k] = static_cast<float>(x(k, j));
      (*c)->ForwardNormalized({in, static_cast<size_t>(mlp.inputs())}, out);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[k], eval(k, j), 1e-5);
    }
    EXPECT_EQ((*c)->parameter_count(), mlp.FoldedParameterCount());
  }
}

}  // namespace
}  // namespace lcplan::train
