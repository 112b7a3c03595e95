// Data generation: brute-force checks of the pruning rule and of coverage, determinism across
// thread counts, Alg. 1.
#include "lcplan/train/datagen.h"

#include <gtest/gtest.h>

#include <random>

namespace lcplan::train {
namespace {

dynamics::Robot ShortRobot(bool second) {
  dynamics::TimingParams timing{0.1, 5, 15};
  if (second) return dynamics::Robot(dynamics::SecondOrderParams{0.6, 0.7, 0.2, timing});
  return dynamics::Robot(dynamics::FirstOrderParams{0.6, 0.7, timing});
}

DatagenOptions SmallOptions(bool second) {
  DatagenOptions o;
  o.epsilon = second ? dynamics::Epsilon{0.05, 0.2, 0.1} : dynamics::Epsilon{0.04, 0.15, 0.0};
  o.controls = second ? 300000 : 200000;
  o.origins = second ? 4 : 1;
  o.probes = 2000;
  o.seed = 3;
  return o;
}

dynamics::State End(const v1::ControlDataset& d, int i) {
  return {d.end_x_m(i), d.end_y_m(i), d.end_theta_rad(i), d.end_v_left_mps(i),
          d.end_v_right_mps(i)};
}

class LearnDatagenBruteForceTest : public ::testing::TestWithParam<bool> {};

TEST_P(LearnDatagenBruteForceTest, KeptPointsAreShortestInTheirBallAndCoverProbes) {
  const bool second = GetParam();
  const dynamics::Robot robot = ShortRobot(second);
  const DatagenOptions o = SmallOptions(second);
  DatagenStats stats;
  absl::StatusOr<v1::ControlDataset> d = GenerateDataset(robot, o, &stats);
  ASSERT_TRUE(d.ok()) << d.status();
  const int n = d->steps_size();
  ASSERT_GT(n, 50);
  EXPECT_EQ(stats.kept, static_cast<uint64_t>(n));
  EXPECT_GE(stats.controls_compared, o.controls * 9 / 10);
  const dynamics::Epsilon eps = EffectiveEpsilon(robot, o);
  // The kept set of each origin is epsilon-separated (brute force over all pairs), so no kept
  // point has another kept point in its epsilon-ball.
  int close_pairs = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (d->init_v_left_mps(i) != d->init_v_left_mps(j) ||
          d->init_v_right_mps(i) != d->init_v_right_mps(j)) {
        continue;
      }
      if (dynamics::WithinEpsilon(End(*d, i), End(*d, j), eps)) {
        ++close_pairs;
        ADD_FAILURE() << "kept points " << i << " and " << j << " are within epsilon";
      }
    }
  }
  EXPECT_EQ(close_pairs, 0);
  // Every kept control really reaches its end state.
  for (int i = 0; i < n; i += 7) {
    dynamics::State start;
    start.v_left = d->init_v_left_mps(i);
    start.v_right = d->init_v_right_mps(i);
    const dynamics::State e = robot.Propagate(start, {d->control_left(i), d->control_right(i)},
                                              static_cast<int>(d->steps(i)));
    EXPECT_NEAR(dynamics::DistanceE(e, End(*d, i)), 0.0, 1e-12);
  }
  // Probe reachable states (random controls and durations from the origins): covered within
  // epsilon (brute-force scan), all of them within 2 epsilon.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-robot.control_max(), robot.control_max());
  std::uniform_int_distribution<int> steps(robot.timing().min_steps, robot.timing().max_steps);
  std::uniform_int_distribution<int> pick(0, n - 1);
  const dynamics::Epsilon eps2{2 * eps.e_m, 2 * eps.r_rad, 2 * eps.v_mps};
  int covered = 0, covered2 = 0, fastest = 0;
  const int probes = 1000;
  for (int p = 0; p < probes; ++p) {
    dynamics::State start;
    const int from = pick(rng);  // an origin of the dataset
    start.v_left = d->init_v_left_mps(from);
    start.v_right = d->init_v_right_mps(from);
    const int probe_steps = steps(rng);
    const dynamics::State s = robot.Propagate(start, {u(rng), u(rng)}, probe_steps);
    bool in1 = false, in2 = false, no_slower = false;
    for (int i = 0; i < n; ++i) {
      if (d->init_v_left_mps(i) != start.v_left || d->init_v_right_mps(i) != start.v_right)
        continue;
      const bool within = dynamics::WithinEpsilon(s, End(*d, i), eps);
      in1 = in1 || within;
      in2 = in2 || dynamics::WithinEpsilon(s, End(*d, i), eps2);
      no_slower = no_slower || (within && static_cast<int>(d->steps(i)) <= probe_steps);
    }
    covered += in1;
    covered2 += in1 || in2;
    fastest += no_slower;
  }
  EXPECT_GE(covered, probes * 99 / 100);
  EXPECT_EQ(covered2, probes);
  // Shortest duration, by brute force: a probe's end state reached in k steps has a kept point
  // within epsilon that takes no more than k steps (the kept point is the fastest way into that
  // ball), for all but a few probes (the candidates are a finite sample of the controls).
  RecordProperty("probes_with_a_no_slower_kept_point", fastest);
  EXPECT_GE(fastest, probes * 97 / 100) << "of " << probes << " probes";
  EXPECT_GE(stats.probe_coverage, 0.99);
}

INSTANTIATE_TEST_SUITE_P(Systems, LearnDatagenBruteForceTest, ::testing::Bool());

TEST(LearnDatagenTest, SameResultWhateverTheThreadCount) {
  for (bool second : {false, true}) {
    DatagenOptions o = SmallOptions(second);
    o.controls /= 4;
    o.threads = 1;
    absl::StatusOr<v1::ControlDataset> a = GenerateDataset(ShortRobot(second), o);
    o.threads = 2;
    absl::StatusOr<v1::ControlDataset> b = GenerateDataset(ShortRobot(second), o);
    o.threads = 3;
    absl::StatusOr<v1::ControlDataset> c = GenerateDataset(ShortRobot(second), o);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    for (v1::ControlDataset* d : {&*a, &*b, &*c}) {
      d->mutable_info()->clear_elapsed_s();
      d->mutable_info()->clear_threads();
    }
    EXPECT_EQ(a->SerializeAsString(), b->SerializeAsString());
    EXPECT_EQ(a->SerializeAsString(), c->SerializeAsString());
    o.seed = 4;
    absl::StatusOr<v1::ControlDataset> other = GenerateDataset(ShortRobot(second), o);
    ASSERT_TRUE(other.ok());
    EXPECT_NE(other->end_x_m(other->end_x_m_size() - 1), a->end_x_m(a->end_x_m_size() - 1));
  }
}

TEST(LearnDatagenTest, CtrlResolutionIsTheSmallestResolutionUnderEpsilon) {
  const dynamics::Robot robot(dynamics::FirstOrderParams{});
  for (int steps : {5, 20, 50}) {
    for (int axis : {0, 1}) {
      const int n = CtrlResolution(robot, {}, axis, steps, 0.1, 2, 1000);
      ASSERT_LT(n, 1000);
      const double lo = -robot.control_max(), range = 2 * robot.control_max();
      const auto moved = [&](int k) {
        dynamics::Control c{lo, lo};
        (axis == 0 ? c.left : c.right) = lo + range / k;
        return dynamics::DistanceE(robot.Propagate({}, {lo, lo}, steps),
                                   robot.Propagate({}, c, steps));
      };
      EXPECT_LT(moved(n), 0.1);
      if (n > 2) {
        EXPECT_GE(moved(n - 1), 0.1);
      }
    }
  }
  // Longer durations need a finer resolution.
  EXPECT_LT(CtrlResolution(robot, {}, 0, 5, 0.1, 2, 1000),
            CtrlResolution(robot, {}, 0, 50, 0.1, 2, 1000));
}

TEST(LearnDatagenTest, HistogramAndRegionDescribeTheData) {
  absl::StatusOr<v1::ControlDataset> d = GenerateDataset(ShortRobot(true), SmallOptions(true));
  ASSERT_TRUE(d.ok());
  uint64_t total = 0;
  for (uint64_t c : d->velocity_histogram().counts()) total += c;
  EXPECT_EQ(total, static_cast<uint64_t>(d->steps_size()));
  EXPECT_GT(d->reachable().occupied_size(), 10);
  EXPECT_GT(d->reachable().r_max_m(), 0.1);
}

TEST(LearnDatagenTest, RejectsBadOptions) {
  DatagenOptions o;
  o.origins = 0;
  EXPECT_EQ(GenerateDataset(ShortRobot(true), o).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace lcplan::train
