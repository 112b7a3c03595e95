#include "lcplan/dynamics/dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

namespace lcplan::dynamics {
namespace {

constexpr double kPi = std::numbers::pi;

// Fine fixed-step RK4 of the first-order ODE x' = v cos th, y' = v sin th, th' = w.
State Rk4FirstOrder(const State& s0, const Control& u, double duration_s, double track_m) {
  const int n = 100000;
  const double h = duration_s / n;
  const double v = 0.5 * (u.left + u.right), w = (u.right - u.left) / track_m;
  double x = s0.x, y = s0.y, th = s0.theta;
  for (int i = 0; i < n; ++i) {
    auto f = [&](double t) { return std::array<double, 3>{v * std::cos(t), v * std::sin(t), w}; };
    auto k1 = f(th);
    auto k2 = f(th + 0.5 * h * k1[2]);
    auto k3 = f(th + 0.5 * h * k2[2]);
    auto k4 = f(th + h * k3[2]);
    x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    th += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
  }
  return {x, y, WrapAngle(th), 0, 0};
}

bool BitIdentical(const State& a, const State& b) {
  return a.x == b.x && a.y == b.y && a.theta == b.theta && a.v_left == b.v_left &&
         a.v_right == b.v_right;
}

TEST(WrapAngleTest, WrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.5), 0.5);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-2 * kPi - 0.25), -0.25, 1e-12);
  for (double a = -20; a < 20; a += 0.37) {
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-9);
  }
}

TEST(FirstOrderTest, ClosedFormMatchesFineRk4OverFiveSeconds) {
  const Robot robot{FirstOrderParams{}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-0.7, 0.7), angle(-kPi, kPi);
  const Control cases[] = {{0.7, 0.7}, {-0.7, 0.7}, {0.3, -0.2}, {0.5, 0.5 + 1e-12}, {0, 0}};
  std::vector<Control> controls(std::begin(cases), std::end(cases));
  for (int i = 0; i < 20; ++i) controls.push_back({speed(rng), speed(rng)});
  for (const Control& u : controls) {
    const State s0{1.0, -2.0, angle(rng), 0, 0};
    const State end = robot.Propagate(s0, u, 50);
    const State ref = Rk4FirstOrder(s0, u, 5.0, robot.track_width_m());
    EXPECT_NEAR(end.x, ref.x, 1e-6) << u.left << "," << u.right;
    EXPECT_NEAR(end.y, ref.y, 1e-6);
    EXPECT_NEAR(DistanceR(end, ref), 0.0, 1e-6);
  }
}

TEST(FirstOrderTest, StraightAndPureRotation) {
  const Robot robot{FirstOrderParams{}};
  const State end = robot.Propagate({0, 0, 0, 0, 0}, {0.7, 0.7}, 10);
  EXPECT_NEAR(end.x, 0.7, 1e-12);
  EXPECT_NEAR(end.y, 0.0, 1e-12);
  const State spin = robot.Propagate({0, 0, 0, 0, 0}, {-0.3, 0.3}, 10);
  EXPECT_NEAR(spin.x, 0.0, 1e-12);
  EXPECT_NEAR(spin.theta, 1.0, 1e-12);  // w = 0.6 / 0.6 = 1 rad/s for 1 s
}

TEST(FirstOrderTest, ControlsAreClampedToBounds) {
  const Robot robot{FirstOrderParams{}};
  const State a = robot.Propagate({}, {5.0, 5.0}, 10);
  const State b = robot.Propagate({}, {0.7, 0.7}, 10);
  EXPECT_TRUE(BitIdentical(a, b));
}

TEST(SecondOrderTest, RepeatRunsAreBitIdenticalAcrossThreads) {
  const Robot robot{SecondOrderParams{}};
  const State s0{3, 4, 0.3, 0.2, -0.1};
  const Control u{0.15, -0.2};
  std::vector<State> ref_traj;
  const State ref = robot.Propagate(s0, u, 50, &ref_traj);
  std::vector<State> results(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 200; ++i) results[t] = robot.Propagate(s0, u, 50);
    });
  }
  for (auto& th : threads) th.join();
  for (const State& r : results) EXPECT_TRUE(BitIdentical(r, ref));
  EXPECT_TRUE(BitIdentical(ref_traj.back(), ref));
  ASSERT_EQ(ref_traj.size(), 51u);
  EXPECT_TRUE(BitIdentical(ref_traj.front(), s0));
}

TEST(SecondOrderTest, PropagationComposesBitForBit) {
  for (const Robot& robot : {Robot{FirstOrderParams{}}, Robot{SecondOrderParams{}}}) {
    const State s0{1, 2, -2.5, 0.6, 0.1};
    const Control u{0.2, 0.05};
    const State whole = robot.Propagate(s0, u, 37);
    const State split = robot.Propagate(robot.Propagate(s0, u, 12), u, 25);
    EXPECT_TRUE(BitIdentical(whole, split));
  }
}

// Propagate carries a step's end sin/cos into the next step; where theta wraps at +-pi it must
// start the next step from the wrapped angle's, exactly as a fresh Step from the stored state does.
TEST(SecondOrderTest, StepByStepEqualsPropagateThroughHeadingWraps) {
  const Robot robot{SecondOrderParams{}};
  // Turning on the spot at up to 2.3 rad/s, then with saturating and reversing wheels: the
  // heading crosses +-pi several times within 50 steps.
  for (const auto& [s0, u] : {std::pair{State{1, 2, 3.0, -0.5, 0.5}, Control{-0.2, 0.2}},
                              std::pair{State{-4, 1, -3.1, 0.7, -0.6}, Control{0.2, -0.2}},
                              std::pair{State{0, 0, 2.9, 0.1, 0.7}, Control{-0.2, -0.05}}}) {
    std::vector<State> traj;
    robot.Propagate(s0, u, 50, &traj);
    int wraps = 0;
    State s = s0;
    for (int i = 1; i <= 50; ++i) {
      s = robot.Step(s, u);
      EXPECT_TRUE(BitIdentical(s, traj[i])) << "step " << i;
      if (std::abs(traj[i].theta - traj[i - 1].theta) > kPi) ++wraps;
    }
    EXPECT_GE(wraps, 1);
  }
}

TEST(SecondOrderTest, WheelSpeedsClampAtBounds) {
  const Robot robot{SecondOrderParams{}};
  std::vector<State> traj;
  const State end = robot.Propagate({0, 0, 0, 0.5, -0.5}, {0.2, -0.2}, 50, &traj);
  EXPECT_DOUBLE_EQ(end.v_left, 0.7);
  EXPECT_DOUBLE_EQ(end.v_right, -0.7);
  for (const State& s : traj) {
    EXPECT_LE(std::abs(s.v_left), 0.7);
    EXPECT_LE(std::abs(s.v_right), 0.7);
  }
  // Reaches the bound after exactly 1 s (0.2 m/s at 0.2 m/s^2).
  EXPECT_DOUBLE_EQ(traj[10].v_left, 0.7);
  EXPECT_NEAR(traj[5].v_left, 0.6, 1e-12);
}

TEST(SecondOrderTest, ZeroControlKeepsWheelSpeeds) {
  const Robot robot{SecondOrderParams{}};
  const State s0{0, 0, 0.4, 0.35, 0.35};
  const State end = robot.Propagate(s0, {0, 0}, 20);
  EXPECT_DOUBLE_EQ(end.v_left, 0.35);
  EXPECT_DOUBLE_EQ(end.v_right, 0.35);
  EXPECT_NEAR(end.x, 0.35 * 2.0 * std::cos(0.4), 1e-12);
  EXPECT_NEAR(end.y, 0.35 * 2.0 * std::sin(0.4), 1e-12);
}

TEST(SecondOrderTest, MatchesFineIntegrationOfTheOde) {
  const Robot robot{SecondOrderParams{}};
  const State s0{0, 0, 0.1, 0.6, -0.3};
  const Control u{0.2, 0.17};
  // Euler at 1e-5 s with exact clamping, as a slow reference.
  double x = 0, y = 0, th = 0.1, vl = 0.6, vr = -0.3;
  const double h = 1e-5;
  for (int i = 0; i < 500000; ++i) {
    const double v = 0.5 * (vl + vr), w = (vr - vl) / 0.6;
    x += h * v * std::cos(th);
    y += h * v * std::sin(th);
    th += h * w;
    vl = std::clamp(vl + h * u.left, -0.7, 0.7);
    vr = std::clamp(vr + h * u.right, -0.7, 0.7);
  }
  const State end = robot.Propagate(s0, u, 50);
  EXPECT_NEAR(end.x, x, 1e-4);
  EXPECT_NEAR(end.y, y, 1e-4);
  EXPECT_NEAR(DistanceR(end, State{0, 0, th, 0, 0}), 0.0, 1e-4);
  EXPECT_NEAR(end.v_left, 0.7, 1e-12);
}

// Rigid-motion symmetry the data generation relies on: transforming the start transforms the end.
TEST(SymmetryTest, TranslatedAndRotatedStartGivesTransformedEnd) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const Robot& robot : {Robot{FirstOrderParams{}}, Robot{SecondOrderParams{}}}) {
    for (int i = 0; i < 50; ++i) {
      const double m = robot.control_max();
      const Control u{m * unit(rng), m * unit(rng)};
      const State origin{0, 0, 0, 0.7 * unit(rng), 0.7 * unit(rng)};
      const State end0 = robot.Propagate(origin, u, 5 + i % 46);
      const double dx = 10 * unit(rng), dy = 10 * unit(rng), rot = kPi * unit(rng);
      const State start{dx, dy, rot, origin.v_left, origin.v_right};
      const State end = robot.Propagate(start, u, 5 + i % 46);
      const double ex = dx + std::cos(rot) * end0.x - std::sin(rot) * end0.y;
      const double ey = dy + std::sin(rot) * end0.x + std::cos(rot) * end0.y;
      EXPECT_NEAR(end.x, ex, 1e-9);
      EXPECT_NEAR(end.y, ey, 1e-9);
      EXPECT_NEAR(DistanceR(end, State{0, 0, end0.theta + rot, 0, 0}), 0.0, 1e-9);
      EXPECT_NEAR(end.v_left, end0.v_left, 1e-12);
      EXPECT_NEAR(end.v_right, end0.v_right, 1e-12);
    }
  }
}

TEST(DistanceTest, ComponentsAndAngleWrap) {
  const State a{0, 0, kPi - 0.1, 0.1, 0.2};
  const State b{3, 4, -kPi + 0.1, 0.4, -0.2};
  EXPECT_DOUBLE_EQ(DistanceE(a, b), 5.0);
  EXPECT_NEAR(DistanceR(a, b), 0.2, 1e-12);
  EXPECT_NEAR(DistanceV(a, b), 0.5, 1e-12);
  EXPECT_NEAR(DistanceR(State{0, 0, 0.1}, State{0, 0, -0.1}), 0.2, 1e-12);
}

TEST(DistanceTest, EpsilonTestIsStrictPerComponent) {
  const Robot second{SecondOrderParams{}};
  const Epsilon eps = PaperEpsilon(second);
  EXPECT_DOUBLE_EQ(eps.e_m, 0.2);
  EXPECT_DOUBLE_EQ(eps.r_rad, kPi / 6);
  EXPECT_DOUBLE_EQ(eps.v_mps, 0.35);
  const State a{0, 0, 0, 0, 0};
  EXPECT_TRUE(WithinEpsilon(a, State{0.1, 0.1, 0.5, 0.2, 0.2}, eps));
  EXPECT_FALSE(WithinEpsilon(a, State{0.2, 0, 0, 0, 0}, eps));  // strict: d = eps fails
  EXPECT_FALSE(WithinEpsilon(a, State{0, 0, kPi / 6 + 1e-9, 0, 0}, eps));
  EXPECT_FALSE(WithinEpsilon(a, State{0, 0, 0, 0.35, 0}, eps));
  const Epsilon first = PaperEpsilon(Robot{FirstOrderParams{}});
  EXPECT_DOUBLE_EQ(first.e_m, 0.1);
  EXPECT_TRUE(WithinEpsilon(a, State{0, 0, 0, 5, 5}, first));  // velocities not tested
}

TEST(DurationTest, DurationsAreWholeSteps) {
  const Robot robot{SecondOrderParams{}};
  EXPECT_DOUBLE_EQ(robot.step_s(), 0.1);
  EXPECT_EQ(robot.timing().min_steps, 5);
  EXPECT_EQ(robot.timing().max_steps, 50);
  std::vector<State> traj;
  robot.Propagate({}, {0.1, 0.1}, 23, &traj);
  EXPECT_EQ(traj.size(), 24u);
  EXPECT_TRUE(BitIdentical(robot.Propagate({}, {0.1, 0.1}, 0), State{}));
}

TEST(SystemNameTest, RoundTrips) {
  System s;
  ASSERT_TRUE(ParseSystem("second_order", &s));
  EXPECT_EQ(s, System::kSecondOrder);
  EXPECT_EQ(SystemName(System::kFirstOrder), "first_order");
  EXPECT_FALSE(ParseSystem("third_order", &s));
}

TEST(ValidityTest, RejectsNonFiniteAndOverspeed) {
  const Robot robot{SecondOrderParams{}};
  EXPECT_TRUE(robot.IsValidState({1, 2, 0.3, 0.7, -0.7}));
  EXPECT_FALSE(robot.IsValidState({NAN, 2, 0.3, 0, 0}));
  EXPECT_FALSE(robot.IsValidState({1, 2, 0.3, 0.71, 0}));
  EXPECT_TRUE(Robot{FirstOrderParams{}}.IsValidState({1, 2, 0.3, 9, 9}));
}

}  // namespace
}  // namespace lcplan::dynamics
