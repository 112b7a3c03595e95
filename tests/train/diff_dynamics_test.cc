// The differentiable dynamics equal core/dynamics, their derivatives match finite differences,
// and so does the gradient of the training loss through them.
#include "lcplan/train/diff_dynamics.h"

#include <gtest/gtest.h>

#include <random>

#include "lcplan/learn/controller.h"
#include "lcplan/train/datagen.h"
#include "lcplan/train/train.h"

namespace lcplan::train {
namespace {

dynamics::Robot MakeRobot(bool second) {
  return second ? dynamics::Robot(dynamics::SecondOrderParams{})
                : dynamics::Robot(dynamics::FirstOrderParams{});
}

TEST(LearnDiffDynamicsTest, WholeStepsEqualRobotPropagate) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (bool second : {false, true}) {
    const dynamics::Robot robot = MakeRobot(second);
    const double m = robot.control_max(), v = robot.wheel_speed_max_mps();
    for (int k = 0; k < 200; ++k) {
      dynamics::State start;
      if (second) {
        start.v_left = v * u(rng);
        start.v_right = v * u(rng);
      }
      const dynamics::Control c{m * u(rng), m * u(rng)};
      const int steps = 5 + static_cast<int>(45 * (0.5 + 0.5 * u(rng)));
      const dynamics::State want = robot.Propagate(start, c, steps);
      const StateT<double> got = Reach<double>(robot, c.left, c.right, steps * robot.step_s(),
                                               start.v_left, start.v_right);
      EXPECT_NEAR(got.x, want.x, 1e-9);
      EXPECT_NEAR(got.y, want.y, 1e-9);
      EXPECT_NEAR(dynamics::WrapAngle(got.theta - want.theta), 0.0, 1e-9);
      EXPECT_NEAR(got.v_left, want.v_left, 1e-12);
      EXPECT_NEAR(got.v_right, want.v_right, 1e-12);
    }
  }
}

TEST(LearnDiffDynamicsTest, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.95, 0.95);
  for (bool second : {false, true}) {
    const dynamics::Robot robot = MakeRobot(second);
    const double m = robot.control_max(), v = robot.wheel_speed_max_mps();
    int checked = 0, mismatches = 0;
    for (int k = 0; k < 50; ++k) {
      const double x[3] = {m * u(rng), m * u(rng), 2.75 + 2.0 * u(rng) + 0.013};
      const double vl = second ? v * u(rng) : 0.0, vr = second ? v * u(rng) : 0.0;
      const StateT<Dual3> s =
          Reach<Dual3>(robot, Dual3(x[0], 3, 0), Dual3(x[1], 3, 1), Dual3(x[2], 3, 2), vl, vr);
      const Dual3* parts[5] = {&s.x, &s.y, &s.theta, &s.v_left, &s.v_right};
      const double h = 1e-7;
      for (int a = 0; a < 3; ++a) {
        double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
        xp[a] += h;
        xm[a] -= h;
        const StateT<double> sp = Reach<double>(robot, xp[0], xp[1], xp[2], vl, vr);
        const StateT<double> sm = Reach<double>(robot, xm[0], xm[1], xm[2], vl, vr);
        const double fd[5] = {(sp.x - sm.x) / (2 * h), (sp.y - sm.y) / (2 * h),
                              (sp.theta - sm.theta) / (2 * h), (sp.v_left - sm.v_left) / (2 * h),
                              (sp.v_right - sm.v_right) / (2 * h)};
        for (int p = 0; p < (second ? 5 : 3); ++p) {
          ++checked;
          if (std::abs(parts[p]->derivatives()(a) - fd[p]) > 1e-5) ++mismatches;
        }
      }
    }
    // Wheel-speed saturation kinks make a few derivatives one-sided; nothing else may differ.
    EXPECT_LE(mismatches, checked / 50) << "system " << second;
  }
}

// A tiny dataset straight from the dynamics.
v1::ControlDataset SmallDataset(bool second, int n) {
  const dynamics::Robot robot = MakeRobot(second);
  v1::ControlDataset d;
  *d.mutable_robot() = learn::RobotToProto(robot);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    dynamics::State start;
    if (second) {
      start.v_left = 0.6 * u(rng);
      start.v_right = 0.6 * u(rng);
    }
    const dynamics::Control c{robot.control_max() * u(rng), robot.control_max() * u(rng)};
    const int steps = 5 + (i * 7) % 46;
    const dynamics::State e = robot.Propagate(start, c, steps);
    d.add_init_v_left_mps(start.v_left);
    d.add_init_v_right_mps(start.v_right);
    d.add_control_left(c.left);
    d.add_control_right(c.right);
    d.add_steps(steps);
    d.add_end_x_m(e.x);
    d.add_end_y_m(e.y);
    d.add_end_theta_rad(e.theta);
    d.add_end_v_left_mps(e.v_left);
    d.add_end_v_right_mps(e.v_right);
  }
  return d;
}

TEST(LearnDiffDynamicsTest, LossGradientThroughDynamicsMatchesFiniteDifferences) {
  for (bool second : {false, true}) {
    const v1::ControlDataset d = SmallDataset(second, 24);
    TrainOptions o;
    o.state_loss_weight = 2.0;
    o.output_weights = {1.0, 0.5, 2.0};
    std::vector<int> idx;
    for (int i = 0; i < 24; ++i) idx.push_back(i);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-0.9, 0.9);
    Eigen::MatrixXd out(3, 24);
    for (int j = 0; j < 24; ++j) {
      for (int k = 0; k < 3; ++k) out(k, j) = u(rng);
    }
    Eigen::MatrixXd grad;
    double cd = 0, st = 0;
    TrainingLoss(d, o, out, idx, &grad, &cd, &st);
    EXPECT_GT(st, 0.0);
    const double h = 1e-6;
    int mismatches = 0;
    for (int j = 0; j < 24; ++j) {
      for (int k = 0; k < 3; ++k) {
        Eigen::MatrixXd p = out, m = out;
        p(k, j) += h;
        m(k, j) -= h;
        const double fd =
            (TrainingLoss(d, o, p, idx, nullptr) - TrainingLoss(d, o, m, idx, nullptr)) / (2 * h);
        if (std::abs(grad(k, j) - fd) > 1e-5 * std::max(1.0, std::abs(fd))) ++mismatches;
      }
    }
    // Only saturation kinks may disagree.
    EXPECT_LE(mismatches, 1) << "system " << second;
  }
}

}  // namespace
}  // namespace lcplan::train
