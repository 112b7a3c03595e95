// plan::SampleCount / plan::SampleTrajectory: times exact multiples of the period, states equal to
// a fresh re-propagation bit for bit, the last sample the trajectory's last state.
#include <cstdint>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {
namespace {

// A trajectory of `controls` random controls of 1..30 steps each, made with robot.Propagate.
Trajectory RandomTrajectory(const dynamics::Robot& robot, int controls, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-robot.control_max(), robot.control_max());
  std::uniform_int_distribution<int> steps(1, 30);
  Trajectory t;
  t.step_s = robot.step_s();
  t.states.push_back({10.0, 10.0, 0.3});
  for (int i = 0; i < controls; ++i) {
    t.controls.push_back({u(rng), u(rng)});
    t.steps.push_back(steps(rng));
    t.states.push_back(robot.Propagate(t.states.back(), t.controls.back(), t.steps.back()));
  }
  return t;
}

bool SameBits(const dynamics::State& a, const dynamics::State& b) {
  return a.x == b.x && a.y == b.y && a.theta == b.theta && a.v_left == b.v_left &&
         a.v_right == b.v_right;
}

// Checks every property of the samples of `t` at period_steps (period_s = period_steps * step).
void ExpectSamples(const Trajectory& t, const dynamics::Robot& robot, double period_s,
                   int period_steps) {
  const std::vector<TimedState> samples = SampleTrajectory(t, robot, period_s, period_steps);
  ASSERT_EQ(samples.size(), SampleCount(t, period_steps));
  std::int64_t total = 0;
  for (int s : t.steps) total += s;
  const bool ends_on_period = total % period_steps == 0;
  ASSERT_EQ(static_cast<std::int64_t>(samples.size()),
            total / period_steps + (ends_on_period ? 1 : 2));
  for (size_t k = 0; k + 1 < samples.size() || (ends_on_period && k < samples.size()); ++k) {
    EXPECT_EQ(samples[k].time_s, static_cast<double>(k) * period_s) << k;
    // Re-propagate from the segment's start state, independently of SampleTrajectory.
    std::int64_t step = static_cast<std::int64_t>(k) * period_steps, before = 0;
    size_t i = 0;
    while (i + 1 < t.controls.size() && before + t.steps[i] <= step) before += t.steps[i++];
    const dynamics::State expected =
        robot.Propagate(t.states[i], t.controls[i], static_cast<int>(step - before));
    EXPECT_TRUE(SameBits(samples[k].state, expected)) << "sample " << k;
  }
  EXPECT_TRUE(SameBits(samples.front().state, t.states.front()));
  EXPECT_TRUE(SameBits(samples.back().state, t.states.back()));
  if (!ends_on_period) {
    EXPECT_EQ(samples.back().time_s, t.cost_s());
  }
}

TEST(SampleTrajectoryTest, FirstOrderEveryPeriod) {
  const dynamics::Robot robot{dynamics::FirstOrderParams{}};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Trajectory t = RandomTrajectory(robot, 12, seed);
    for (int m : {1, 3, 5, 7, 10}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " period_steps " << m);
      ExpectSamples(t, robot, m * robot.step_s(), m);
    }
  }
}

TEST(SampleTrajectoryTest, SecondOrderAndAPeriodLongerThanTheTrajectory) {
  const dynamics::Robot robot{dynamics::SecondOrderParams{}};
  const Trajectory t = RandomTrajectory(robot, 8, 4);
  ExpectSamples(t, robot, 0.3, 3);  // 0.3 is not 3 * 0.1 in binary: times are k * 0.3
  ExpectSamples(t, robot, 1000.0, 10000);
  EXPECT_EQ(SampleCount(t, 10000), 2u);  // the start and the end
}

TEST(SampleTrajectoryTest, EmptyTrajectoryHasNoSamples) {
  const dynamics::Robot robot{dynamics::FirstOrderParams{}};
  Trajectory t;
  t.states.push_back({1, 1, 0});
  EXPECT_EQ(SampleCount(t, 5), 0u);
  EXPECT_TRUE(SampleTrajectory(t, robot, 0.5, 5).empty());
}

}  // namespace
}  // namespace lcplan::plan
