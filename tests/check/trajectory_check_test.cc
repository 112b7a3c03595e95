// The independent trajectory checker on hand-made grids and trajectories with known answers.
#include "client/check/trajectory_check.h"

#include <cmath>
#include <numbers>

#include "gtest/gtest.h"

namespace lcplan::check {
namespace {

// A 10 x 10 grid (1 m x 1 m at 0.1 m) with one blocked cell (col 5, row 5).
Grid OneBlock() {
  Grid g;
  g.width = g.height = 10;
  g.resolution_m = 0.1;
  g.blocked.assign(100, 0);
  g.blocked[5 * 10 + 5] = 1;
  return g;
}

TEST(ExactClearance, PointToSquareAndBorder) {
  const Grid g = OneBlock();
  // Straight left of the block [0.5, 0.6]^2: distance to its left side.
  EXPECT_NEAR(ExactClearanceM(g, 0.4, 0.55, 5.0), 0.1, 1e-12);
  // Diagonal from its corner (0.6, 0.6): to (0.63, 0.64) is 0.05.
  EXPECT_NEAR(ExactClearanceM(g, 0.63, 0.64, 5.0), 0.05, 1e-12);
  // Inside the block: 0.
  EXPECT_EQ(ExactClearanceM(g, 0.55, 0.55, 5.0), 0.0);
  // Near the border, the outside counts as blocked: 0.02 from the left edge.
  EXPECT_NEAR(ExactClearanceM(g, 0.02, 0.2, 5.0), 0.02, 1e-12);
  // Capped.
  EXPECT_NEAR(ExactClearanceM(g, 0.25, 0.25, 0.05), 0.05, 1e-12);
}

TEST(ParseMovingAiGrid, LastTextRowIsRowZero) {
  Grid g;
  std::string error;
  ASSERT_TRUE(ParseMovingAiGrid("type octile\nheight 2\nwidth 3\nmap\n@..\n..T\n", 0.1, &g, &error))
      << error;
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.blocked, (std::vector<uint8_t>{0, 0, 1, 1, 0, 0}));
  EXPECT_FALSE(ParseMovingAiGrid("type octile\nheight 2\nwidth 3\nmap\n@..\n", 0.1, &g, &error));
  EXPECT_NE(error.find("line 6"), std::string::npos) << error;
}

Grid Open(int cells) {
  Grid g;
  g.width = g.height = cells;
  g.blocked.assign(static_cast<size_t>(cells) * cells, 0);
  return g;
}

TEST(CheckTrajectory, FirstOrderArcMatchesClosedForm) {
  const Grid g = Open(100);  // 10 m square
  RobotModel robot;
  // v_l = 0.3, v_r = 0.5: v = 0.4 m/s, omega = 1/3 rad/s, radius v/omega = 1.2 m, for 3 s.
  const double v = 0.4, w = 0.2 / 0.6, t = 3.0;
  const double x0 = 3.0, y0 = 3.0, th0 = 0.2;
  const double x1 = x0 + v / w * (std::sin(th0 + w * t) - std::sin(th0));
  const double y1 = y0 - v / w * (std::cos(th0 + w * t) - std::cos(th0));
  Trajectory traj{{{x0, y0, th0}, {x1, y1, th0 + w * t}}, {{0.3, 0.5}}, {t}, 0.1};
  CheckResult r = CheckTrajectory(g, robot, traj);
  EXPECT_EQ(r.verdict, Verdict::kValid) << r.detail;
  EXPECT_LT(r.max_state_error, 1e-10);
  EXPECT_EQ(r.samples, 3001u);
  EXPECT_NEAR(r.duration_s, 3.0, 1e-12);
  // 1 mm off is a mismatch.
  traj.states[1][0] += 1e-3;
  r = CheckTrajectory(g, robot, traj);
  EXPECT_EQ(r.verdict, Verdict::kStateMismatch);
  EXPECT_NEAR(r.max_state_error, 1e-3, 1e-9);
}

TEST(CheckTrajectory, SecondOrderSaturatesWheelSpeeds) {
  const Grid g = Open(200);
  RobotModel robot;
  robot.system = System::kSecondOrder;
  // Both wheels from 0.6 m/s at +0.2 m/s^2 for 2 s: saturate at 0.7 after 0.5 s, straight line.
  // Distance = 0.6 * 0.5 + 0.5 * 0.2 * 0.25 + 0.7 * 1.5 = 1.375 m.
  Trajectory traj{{{2, 5, 0, 0.6, 0.6}, {2 + 1.375, 5, 0, 0.7, 0.7}}, {{0.2, 0.2}}, {2.0}, 0.1};
  CheckResult r = CheckTrajectory(g, robot, traj);
  EXPECT_EQ(r.verdict, Verdict::kValid) << r.detail;
  EXPECT_LT(r.max_state_error, 1e-9);
  // Without the clamp the end would be 0.6 * 2 + 0.4 = 1.6 m on and 1.0 m/s: a mismatch.
  traj.states[1] = {2 + 1.6, 5, 0, 1.0, 1.0};
  EXPECT_EQ(CheckTrajectory(g, robot, traj).verdict, Verdict::kStateMismatch);
}

TEST(CheckTrajectory, FindsACollisionBetweenReturnedStates) {
  Grid g = Open(100);
  // A wall of blocked cells at x in [5.0, 5.1), rows 0..99 except none: the segment crosses it.
  for (int row = 0; row < 100; ++row) g.blocked[row * 100 + 50] = 1;
  RobotModel robot;
  // Straight at 0.7 m/s for 5 s from x = 2.0: passes x = 5 at t ~ 4.3 s; both end states are
  // clear of the wall by more than the radius (2.0 and 5.5 are 3.0 and 0.4 away).
  Trajectory traj{{{2.0, 5.0, 0.0}, {5.5, 5.0, 0.0}}, {{0.7, 0.7}}, {5.0}, 0.1};
  const CheckResult r = CheckTrajectory(g, robot, traj);
  EXPECT_EQ(r.verdict, Verdict::kCollision);
  EXPECT_EQ(r.min_clearance_m, 0.0);
}

TEST(CheckTrajectory, RejectsMalformedAndOutOfRange) {
  const Grid g = Open(100);
  RobotModel robot;
  Trajectory bad{{{1, 1, 0}}, {{0.1, 0.1}}, {1.0}, 0.1};
  EXPECT_EQ(CheckTrajectory(g, robot, bad).verdict, Verdict::kMalformed);
  Trajectory fast{{{1, 1, 0}, {1.8, 1, 0}}, {{0.8, 0.8}}, {1.0}, 0.1};
  EXPECT_EQ(CheckTrajectory(g, robot, fast).verdict, Verdict::kControlOutOfRange);
  Trajectory partial_step{{{1, 1, 0}, {1.035, 1, 0}}, {{0.7, 0.7}}, {0.05}, 0.1};
  EXPECT_EQ(CheckTrajectory(g, robot, partial_step).verdict, Verdict::kControlOutOfRange);
  Trajectory nan{{{1, std::nan(""), 0}, {1.7, 1, 0}}, {{0.7, 0.7}}, {1.0}, 0.1};
  EXPECT_EQ(CheckTrajectory(g, robot, nan).verdict, Verdict::kMalformed);
}

}  // namespace
}  // namespace lcplan::check
