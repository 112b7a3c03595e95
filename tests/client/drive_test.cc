// `lcplan drive`'s pieces without a server: scenario files (errors name the file and the key),
// what the robot sees (perfect and constant-velocity prediction, appearing obstacles), the
// simulated robot against the independent checker, and the contact monitor.
#include <cmath>
#include <string>

#include "client/check/trajectory_check.h"
#include "client/drive/drive.h"
#include "client/drive/robot.h"
#include "client/drive/scenario.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace lcplan::client::drive {
namespace {

using ::testing::HasSubstr;

constexpr const char* kScenario = R"(
map: Berlin_1_512
model: second_order
start: [29, 44.5, 0, 0, 0]
goal: {x_m: 36, y_m: 44.5}
obstacles:
  - id: walker
    disc: {x_m: 33, y_m: 47, radius_m: 0.3}
    path: {points: [{t_s: 2, x_m: 33, y_m: 47}, {t_s: 6, x_m: 33, y_m: 43}]}
  - id: barrier
    polygon: {vertices: [{x_m: 40, y_m: 44}, {x_m: 41, y_m: 44}, {x_m: 41, y_m: 45}]}
    appears_at_s: 3
)";

Scenario Parsed() {
  Scenario s;
  std::string error;
  EXPECT_TRUE(ParseScenario(kScenario, "s.yaml", &s, &error)) << error;
  return s;
}

TEST(DriveScenario, ParsesEveryPartWithDefaults) {
  const Scenario s = Parsed();
  EXPECT_EQ(s.map, "Berlin_1_512");
  EXPECT_EQ(s.start.size(), 5u);
  EXPECT_DOUBLE_EQ(s.goal_tolerance_m, 0.5);
  EXPECT_DOUBLE_EQ(s.replan_period_s, 0.5);
  EXPECT_DOUBLE_EQ(s.budget_ms, 200.0);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].appears_at_s, 0.0);
  EXPECT_DOUBLE_EQ(s.obstacles[1].appears_at_s, 3.0);
  EXPECT_TRUE(s.obstacles[1].obstacle.has_polygon());
}

TEST(DriveScenario, ErrorsNameTheFileAndTheKey) {
  Scenario s;
  std::string error;
  EXPECT_FALSE(ParseScenario(std::string(kScenario) + "replan_periods: 1\n", "s.yaml", &s, &error));
  EXPECT_THAT(error, HasSubstr("s.yaml: replan_periods: unknown key"));
  EXPECT_FALSE(ParseScenario("map: m\nmodel: x\nstart: [1, 2]\ngoal: {x_m: 1, y_m: 2}\n", "t.yaml",
                             &s, &error));
  EXPECT_THAT(error, HasSubstr("t.yaml: start"));
  std::string bad_obstacle = kScenario;
  bad_obstacle.replace(bad_obstacle.find("radius_m: 0.3"), 13, "radius_m: -1");
  EXPECT_FALSE(ParseScenario(bad_obstacle, "u.yaml", &s, &error));
  EXPECT_THAT(error, HasSubstr("u.yaml"));
  EXPECT_THAT(error, HasSubstr("obstacles[0].disc.radius_m"));
}

TEST(DriveScenario, YamlRoundTrips) {
  const Scenario s = Parsed();
  Scenario back;
  std::string error;
  ASSERT_TRUE(ParseScenario(ScenarioYaml(s), "rt.yaml", &back, &error)) << error;
  EXPECT_EQ(back.start, s.start);
  ASSERT_EQ(back.obstacles.size(), 2u);
  EXPECT_EQ(back.obstacles[0].obstacle.SerializeAsString(),
            s.obstacles[0].obstacle.SerializeAsString());
  EXPECT_DOUBLE_EQ(back.obstacles[1].appears_at_s, 3.0);
}

TEST(DriveSeen, PerfectShiftsTheClockAndAppearingObstaclesWait) {
  const Scenario s = Parsed();
  const auto early = SeenObstacles(s, 2.5, 0.5, Prediction::kPerfect);
  ASSERT_EQ(early.size(), 1u);  // the barrier appears at 3 s
  EXPECT_DOUBLE_EQ(early[0].path().points(0).t_s(), -0.5);
  EXPECT_EQ(SeenObstacles(s, 3.0, 0.5, Prediction::kPerfect).size(), 2u);
}

TEST(DriveSeen, ConstantVelocityEstimatesFromTheLastPeriod) {
  const Scenario s = Parsed();
  // At 4 s the walker is at (33, 45), moving at -1 m/s in y.
  const auto seen = SeenObstacles(s, 4.0, 0.5, Prediction::kConstantVelocity);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_NEAR(seen[0].disc().y_m(), 45.0, 1e-9);
  EXPECT_NEAR(seen[0].velocity().vy_mps(), -1.0, 1e-9);
  EXPECT_FALSE(seen[1].has_velocity());  // static barrier stays static
  // Before it starts walking it looks static.
  EXPECT_FALSE(SeenObstacles(s, 1.0, 0.5, Prediction::kConstantVelocity)[0].has_velocity());
}

TEST(DriveRobot, AgreesWithTheIndependentChecker) {
  v1::ModelInfo model;
  model.set_system("second_order");
  model.set_track_width_m(0.6);
  model.set_wheel_speed_max_mps(0.7);
  model.set_step_s(0.1);
  model.add_control_max(0.2);
  model.add_control_max(0.2);
  const Robot robot = RobotOf(model, 0.3);
  check::Trajectory t;
  RobotState s{10, 10, 0.3, 0.1, 0.2};
  t.states.push_back(ValuesOf(robot, s));
  const double controls[3][2] = {{0.2, 0.1}, {-0.2, 0.2}, {0.05, -0.1}};
  for (const auto& u : controls) {
    s = Advance(robot, s, u, 1.5, {});
    t.controls.push_back({u[0], u[1]});
    t.durations_s.push_back(1.5);
    t.states.push_back(ValuesOf(robot, s));
  }
  check::Grid open{100, 100, 1.0, -30.0, -30.0, std::vector<std::uint8_t>(10000, 0)};
  const check::CheckResult r = check::CheckTrajectory(open, robot.model, t);
  EXPECT_EQ(r.verdict, check::Verdict::kValid) << r.detail;
  EXPECT_LT(r.max_state_error, 1e-9);
}

TEST(DriveMonitor, CountsContactEpisodesOnlyWhileTheObstacleExists) {
  Scenario s;
  WorldObstacle w;
  w.obstacle.mutable_disc()->set_x_m(0.0);
  w.obstacle.mutable_disc()->set_y_m(0.0);
  w.obstacle.mutable_disc()->set_radius_m(0.5);
  w.appears_at_s = 1.0;
  s.obstacles.push_back(w);
  check::Grid open{100, 100, 1.0, -50.0, -50.0, std::vector<std::uint8_t>(10000, 0)};
  ContactMonitor m(open, s, 0.3);
  m.Sample(0.5, {0.2, 0, 0, 0, 0});  // not there yet
  EXPECT_EQ(m.obstacle_collisions(), 0);
  m.Sample(1.0, {0.7, 0, 0, 0, 0});   // touching: 0.7 < 0.5 + 0.3
  m.Sample(1.1, {0.75, 0, 0, 0, 0});  // the same episode
  m.Sample(1.2, {2.0, 0, 0, 0, 0});
  m.Sample(1.3, {0.6, 0, 0, 0, 0});  // a second one
  EXPECT_EQ(m.obstacle_collisions(), 2);
  EXPECT_NEAR(m.smallest_separation_m(), -0.2, 1e-9);
}

}  // namespace
}  // namespace lcplan::client::drive
