#include "lcplan/map/collision.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "lcplan/dynamics/dynamics.h"

namespace lcplan::map {
namespace {

using dynamics::Control;
using dynamics::Robot;
using dynamics::State;

// Exact clearance(p): distance to the nearest blocked or outside-the-map square, by scanning a
// window that must contain it (the stored clearance is within sqrt(2) / 2 cells of the truth).
double ExactClearance(const GridMap& m, const DistanceField& f, double x, double y) {
  const double res = m.resolution_m();
  int col = 0, row = 0;
  if (!m.WorldToCell(x, y, &col, &row)) return -1.0;
  const int reach = static_cast<int>(std::ceil(f.clearance_m(col, row) / res + 3.0));
  double best = std::numeric_limits<double>::infinity();
  for (int r = row - reach; r <= row + reach; ++r) {
    for (int c = col - reach; c <= col + reach; ++c) {
      if (!m.IsBlocked(c, r)) continue;
      const double ex = std::max(std::abs(x - (c + 0.5) * res) - 0.5 * res, 0.0);
      const double ey = std::max(std::abs(y - (r + 0.5) * res) - 0.5 * res, 0.0);
      best = std::min(best, std::hypot(ex, ey));
    }
  }
  return best;
}

class CollisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<GridMap> m =
        LoadMovingAiMap(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/Berlin_0_256.map");
    ASSERT_TRUE(m.ok()) << m.status();
    map_ = *std::move(m);
    field_ = DistanceField::Compute(map_);
  }
  GridMap map_;
  DistanceField field_;
};

TEST_F(CollisionTest, PositionCheckIsSoundAndTight) {
  const CollisionChecker checker(field_, CollisionOptions{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, map_.width_m()), uy(0.0, map_.height_m());
  int valid = 0;
  double gap_sum = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double x = ux(rng), y = uy(rng);
    const double exact = ExactClearance(map_, field_, x, y);
    const double lb = checker.ClearanceLowerBound(x, y);
    // (Inside buildings the stored clearance is 0, not negative: only bounds >= 0 matter.)
    if (lb >= 0.0) {
      ASSERT_LE(lb, exact + 1e-6);
    }
    ASSERT_GE(lb, exact - std::sqrt(2.0) * 0.1 - 1e-6);
    if (exact > 0) gap_sum += exact - lb;
    if (checker.IsPositionValid(x, y)) {
      ++valid;
      EXPECT_GE(exact, 0.3 - 1e-9);
    }
  }
  EXPECT_GT(valid, 1000);
  EXPECT_LT(gap_sum / 4000, 0.02);  // mean conservatism, metres
  EXPECT_FALSE(checker.IsPositionValid(-0.1, 3.0));
  EXPECT_FALSE(checker.IsPositionValid(3.0, map_.height_m()));
  EXPECT_FALSE(checker.IsPositionValid(std::nan(""), 3.0));
}

// Random first-order trajectories: the checker must never accept a trajectory whose densely
// sampled path (1 mm) dips under the radius, and must accept those that keep a margin.
TEST_F(CollisionTest, TrajectoryCheckAgreesWithDenseSampling) {
  const CollisionChecker checker(field_, CollisionOptions{});
  const Robot robot{dynamics::FirstOrderParams{}};
  dynamics::FirstOrderParams fine_params;
  fine_params.timing.step_s = 0.001;
  fine_params.timing.max_steps = 100000;
  const Robot fine{fine_params};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, map_.width_m()), uy(0.0, map_.height_m());
  std::uniform_real_distribution<double> ut(-M_PI, M_PI), uv(-0.7, 0.7);
  std::uniform_int_distribution<int> usteps(5, 50);
  int accepted = 0, rejected = 0, conservative = 0;
  for (int trial = 0; trial < 400; ++trial) {
    State s{ux(rng), uy(rng), ut(rng)};
    if (!checker.IsStateValid(s)) {
      --trial;
      continue;
    }
    const Control u{uv(rng), uv(rng)};
    const int steps = usteps(rng);
    std::vector<State> states;
    robot.Propagate(s, u, steps, &states);
    std::vector<State> dense;
    fine.Propagate(s, u, steps * 100, &dense);
    double min_clearance = std::numeric_limits<double>::infinity();
    for (const State& d : dense) {
      min_clearance = std::min(min_clearance, ExactClearance(map_, field_, d.x, d.y));
    }
    const bool ok = checker.IsTrajectoryValid(states);
    if (ok) {
      ++accepted;
      ASSERT_GE(min_clearance, 0.3 - 1e-9) << "accepted a colliding trajectory, trial " << trial;
    } else {
      ++rejected;
      if (min_clearance >= 0.3) ++conservative;
      // Rejections of valid paths only happen within the documented margin.
      EXPECT_LT(min_clearance, 0.3 + std::sqrt(2.0) * 0.1) << "trial " << trial;
    }
    const size_t prefix = checker.ValidPrefix(states);
    EXPECT_EQ(prefix == states.size(), ok);
    EXPECT_TRUE(checker.IsTrajectoryValid(std::span<const State>(states.data(), prefix)));
  }
  EXPECT_GT(accepted, 80);
  EXPECT_GT(rejected, 60);
  EXPECT_LT(conservative, rejected / 4);
}

TEST_F(CollisionTest, SegmentCheck) {
  const CollisionChecker checker(field_, CollisionOptions{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.0, map_.width_m()), uy(0.0, map_.height_m());
  int ok_count = 0;
  for (int i = 0; i < 300; ++i) {
    const double ax = ux(rng), ay = uy(rng);
    const double bx = ax + std::uniform_real_distribution<double>(-3, 3)(rng);
    const double by = ay + std::uniform_real_distribution<double>(-3, 3)(rng);
    if (!checker.IsSegmentValid(ax, ay, bx, by)) continue;
    ++ok_count;
    for (int k = 0; k <= 1000; ++k) {
      const double t = k / 1000.0;
      ASSERT_GE(ExactClearance(map_, field_, ax + t * (bx - ax), ay + t * (by - ay)), 0.3 - 1e-9);
    }
  }
  EXPECT_GT(ok_count, 20);
}

TEST_F(CollisionTest, EmptyTrajectoryIsValid) {
  const CollisionChecker checker(field_, CollisionOptions{});
  EXPECT_TRUE(checker.IsTrajectoryValid({}));
  EXPECT_EQ(checker.ValidPrefix({}), 0u);
}

}  // namespace
}  // namespace lcplan::map
