#include "lcplan/map/cost_to_go.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace lcplan::map {
namespace {

constexpr double kRes = 0.1;
constexpr double kRadius = 0.3;
constexpr double kTol = 0.5;

GridMap Open(int w, int h) {
  return *GridMap::Create("open", w, h, kRes, std::vector<uint8_t>(static_cast<size_t>(w) * h, 0));
}

// 30 m x 10 m with a wall at x in [15, 15.4) m from y = 0 up to y = 8 m: the way from the left half
// to the right half goes over the wall's top end.
GridMap Wall() {
  const int w = 300, h = 100;
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h, 0);
  for (int r = 0; r < 80; ++r) {
    for (int c = 150; c < 154; ++c) cells[static_cast<size_t>(r) * w + c] = 1;
  }
  return *GridMap::Create("wall", w, h, kRes, std::move(cells));
}

// Dense clearance samples of the segment a-b (exact distance to the blocked squares is at least the
// field's bilinear lower bound; here the field at the nearest cell centre less half a diagonal).
bool SegmentClear(const DistanceField& f, double ax, double ay, double bx, double by) {
  const double len = std::hypot(bx - ax, by - ay);
  const int n = 1 + static_cast<int>(len / 0.01);
  for (int i = 0; i <= n; ++i) {
    const double x = ax + (bx - ax) * i / n, y = ay + (by - ay) * i / n;
    int c = 0, r = 0;
    if (!f.frame().WorldToCell(x, y, &c, &r)) return false;
    if (f.clearance_m(c, r) - 0.5 * std::sqrt(2.0) * kRes < kRadius) return false;
  }
  return true;
}

TEST(CostToGoTest, OpenSpaceIsNearlyTheStraightLineAndNeverAbove) {
  const DistanceField f = DistanceField::Compute(Open(200, 200));
  const double gx = 10.05, gy = 10.05;
  const CostToGo c = CostToGo::Compute(f, gx, gy, kTol, kRadius, 1.0, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(1.0, 19.0);
  for (int i = 0; i < 2000; ++i) {
    const double x = u(rng), y = u(rng);
    const double straight = std::max(0.0, std::hypot(x - gx, y - gy) - kTol);
    const double lb = c.LowerBoundM(x, y);
    ASSERT_LE(lb, straight + 1e-9) << "at (" << x << ", " << y << ")";
    // Within the octile stretch, the slack and the seeds' half diagonal of the straight line.
    ASSERT_GE(lb, straight / CostToGo::kOctileStretch - 4 * kRes)
        << "at (" << x << ", " << y << ")";
  }
}

TEST(CostToGoTest, CountsTheWayAroundAWallAndStaysBelowIt) {
  const DistanceField f = DistanceField::Compute(Wall());
  // Start left of the wall, goal right of it, both 2 m up: the straight line crosses the wall.
  const double sx = 10.0, sy = 2.0, gx = 20.0, gy = 2.0;
  const CostToGo c = CostToGo::Compute(f, gx, gy, kTol, kRadius, sx, sy);
  // A real way around: up to (15.2, 9.3), clear of the wall's top end, then down to the goal.
  const double cx = 15.2, cy = 9.3;
  ASSERT_TRUE(SegmentClear(f, sx, sy, cx, cy));
  ASSERT_TRUE(SegmentClear(f, cx, cy, gx, gy));
  const double around = std::hypot(cx - sx, cy - sy) + std::hypot(gx - cx, gy - cy) - kTol;
  const double lb = c.LowerBoundM(sx, sy);
  EXPECT_LE(lb, around);
  EXPECT_GT(lb, 1.15 * (std::hypot(gx - sx, gy - sy) - kTol)) << "the wall is not seen";
  // The wall itself and anything closed off have no finite bound.
  EXPECT_EQ(c.LowerBoundM(15.2, 2.0), std::numeric_limits<double>::infinity());
  // Outside the map: no claim.
  EXPECT_EQ(c.LowerBoundM(-1.0, 2.0), 0.0);
}

// `closed` (a request's static obstacle) closes the gap over the wall's top end: the goal side
// is then out of reach; a closed disc beside the way changes nothing; a predicate that closes
// only cells no valid centre can touch leaves the bound a bound.
TEST(CostToGoTest, ClosedPointsCountLikeTheMap) {
  const DistanceField f = DistanceField::Compute(Wall());
  const double sx = 10.0, sy = 2.0, gx = 20.0, gy = 2.0;
  const double slack_m = CostToGo::ClosedSlackM(f);
  // A disc of radius 1 m at (15.2, 9.0) closes the 2 m gap between the wall's top and the border.
  const auto gap = [&](double x, double y) {
    return std::hypot(x - 15.2, y - 9.0) - 1.0 < kRadius - slack_m;
  };
  const CostToGo closed = CostToGo::Compute(f, gx, gy, kTol, kRadius, sx, sy, gap);
  EXPECT_EQ(closed.LowerBoundM(sx, sy), std::numeric_limits<double>::infinity());
  EXPECT_LT(closed.LowerBoundM(gx - 1.0, gy), 1.0);
  const CostToGo open = CostToGo::Compute(f, gx, gy, kTol, kRadius, sx, sy);
  const auto aside = [&](double x, double y) {
    return std::hypot(x - 5.0, y - 8.0) - 0.5 < kRadius - slack_m;
  };
  const CostToGo beside = CostToGo::Compute(f, gx, gy, kTol, kRadius, sx, sy, aside);
  EXPECT_EQ(beside.LowerBoundM(sx, sy), open.LowerBoundM(sx, sy));
  EXPECT_EQ(beside.LowerBoundM(5.0, 8.0), std::numeric_limits<double>::infinity());
}

TEST(CostToGoTest, StraightClearSegmentsIntoTheGoalAreNeverShorterThanTheBound) {
  // Every direction (the octile stretch is largest at 22.5 degrees) and every sub-cell offset.
  const DistanceField f = DistanceField::Compute(Wall());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(1.0, 29.0), uy(1.0, 9.0);
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 150; ++trial) {
    const double gx = ux(rng), gy = uy(rng);
    if (!SegmentClear(f, gx, gy, gx, gy)) continue;
    const CostToGo c = CostToGo::Compute(f, gx, gy, kTol, kRadius, gx, gy);
    for (int k = 0; k < 20; ++k) {
      const double x = ux(rng), y = uy(rng);
      if (!SegmentClear(f, x, y, gx, gy)) continue;
      ASSERT_LE(c.LowerBoundM(x, y), std::max(0.0, std::hypot(x - gx, y - gy) - kTol) + 1e-9)
          << "from (" << x << ", " << y << ") to (" << gx << ", " << gy << ")";
      ++checked;
    }
  }
  EXPECT_GE(checked, 150);
}

TEST(CostToGoTest, AHorizonKeepsTheFieldALowerBound) {
  // The search stops at 2 x the start's distance + 10 m; far cells then get the frontier's value,
  // which must not exceed their true distance and must not be 0 either. The true distance is
  // independent of the field: in open space the straight line into the goal disc (every test point
  // is at least 0.5 m from the map's edge, so the disc fits along it), in every direction up to the
  // octile stretch's worst (22.5 degrees) and beyond.
  const DistanceField f = DistanceField::Compute(Open(1000, 100));
  const double gx = 2.0, gy = 5.0;
  const CostToGo near = CostToGo::Compute(f, gx, gy, kTol, kRadius, 4.0, 5.0);
  const auto straight = [&](double x, double y) {
    return std::max(0.0, std::hypot(x - gx, y - gy) - kTol);
  };
  int beyond_the_horizon = 0;
  for (double x : {3.0, 4.5, 6.0, 8.0, 10.0, 12.0, 14.0, 20.0, 40.0, 60.0, 90.0}) {
    for (double y : {0.5, 2.0, 5.0, 8.0, 9.5}) {
      const double lb = near.LowerBoundM(x, y);
      EXPECT_LE(lb, straight(x, y) + 1e-9) << "at (" << x << ", " << y << ")";
      if (x >= 20.0) {
        EXPECT_GT(lb, 5.0) << "at (" << x << ", " << y << ")";
        ++beyond_the_horizon;
      }
    }
  }
  EXPECT_EQ(beyond_the_horizon, 20);
  EXPECT_LT(near.LowerBoundM(90.0, 5.0), 0.5 * straight(90.0, 5.0)) << "no horizon";
}

// The bound at the start alone (a search that ends at the start's cell) is the full field's value
// there: around the wall, through open space, with a closed gap (none) and outside the map (0).
TEST(CostToGoTest, TheStartBoundAloneIsTheFieldsValueAtTheStart) {
  const DistanceField f = DistanceField::Compute(Wall());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0.5, 29.5), uy(0.5, 9.5);
  int finite = 0;
  for (int i = 0; i < 60; ++i) {
    const double sx = ux(rng), sy = uy(rng), gx = ux(rng), gy = uy(rng);
    const double full = CostToGo::Compute(f, gx, gy, kTol, kRadius, sx, sy).LowerBoundM(sx, sy);
    ASSERT_EQ(CostToGo::StartLowerBoundM(f, gx, gy, kTol, kRadius, sx, sy), full)
        << "from (" << sx << ", " << sy << ") to (" << gx << ", " << gy << ")";
    if (std::isfinite(full) && full > 1.0) ++finite;
  }
  EXPECT_GE(finite, 20);
  const auto gap = [&](double x, double y) {
    return std::hypot(x - 15.2, y - 9.0) - 1.0 < kRadius - CostToGo::ClosedSlackM(f);
  };
  EXPECT_EQ(CostToGo::StartLowerBoundM(f, 20.0, 2.0, kTol, kRadius, 10.0, 2.0, gap),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(CostToGo::StartLowerBoundM(f, 20.0, 2.0, kTol, kRadius, -1.0, 2.0), 0.0);
}

}  // namespace
}  // namespace lcplan::map
