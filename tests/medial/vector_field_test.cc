#include "lcplan/medial/vector_field.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "lcplan/bundle/bundle.h"
#include "tests/support/shipped_maps.h"

namespace lcplan::medial {
namespace {

std::shared_ptr<const bundle::Bundle> Build(const std::string& name) {
  absl::StatusOr<std::shared_ptr<const bundle::Bundle>> b =
      lcplan::testing::BuildShippedBundle(name);
  EXPECT_TRUE(b.ok()) << b.status();
  return *b;
}

// A random point whose cell has clearance >= radius.
std::pair<double, double> RandomFree(const bundle::Bundle& b, std::mt19937* rng) {
  std::uniform_real_distribution<double> ux(0.0, b.map().width_m()), uy(0.0, b.map().height_m());
  for (;;) {
    const double x = ux(*rng), y = uy(*rng);
    if (b.free_space().LabelAt(x, y) != map::FreeSpace::kNotFree) return {x, y};
  }
}

// A random point of the largest component of the robot's free space.
std::pair<double, double> RandomFreeInLargest(const bundle::Bundle& b, std::mt19937* rng) {
  const auto& sizes = b.free_space().component_sizes();
  const int32_t largest =
      static_cast<int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  for (;;) {
    const auto p = RandomFree(b, rng);
    if (b.free_space().LabelAt(p.first, p.second) == largest) return p;
  }
}

// Every cell a segment passes (dense sampling) has clearance >= radius.
bool DenseSegmentClear(const bundle::Bundle& b, double ax, double ay, double bx, double by) {
  const double len = std::hypot(bx - ax, by - ay);
  const int n = static_cast<int>(len / 0.002) + 2;
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    int c = 0, r = 0;
    if (!b.map().WorldToCell(ax + t * (bx - ax), ay + t * (by - ay), &c, &r)) return false;
    if (b.distance_field().clearance_m(c, r) < b.radius_m()) return false;
  }
  return true;
}

// Following U_att (0.1 m steps) from random free points reaches the goal's neighbourhood
// whenever the point is in the goal's component (clearance >= radius), over maps and seeds.
TEST(VectorFieldTest, FollowingAttractiveFieldReachesTheGoal) {
  int followed = 0;
  for (const char* name : {"Berlin_0_256", "Boston_0_256", "London_0_256", "Berlin_1_512"}) {
    const std::shared_ptr<const bundle::Bundle> b = Build(name);
    for (uint32_t seed : {1u, 2u, 3u}) {
      std::mt19937 rng(seed);
      // One goal anywhere, one in the largest component (where most starts land).
      for (bool largest : {false, true}) {
        const auto [gx, gy] = largest ? RandomFreeInLargest(*b, &rng) : RandomFree(*b, &rng);
        absl::StatusOr<std::shared_ptr<const AttractiveField>> att = b->fields().ForGoal(gx, gy);
        ASSERT_TRUE(att.ok()) << att.status();
        for (int k = 0; k < 12; ++k) {
          auto [x, y] = RandomFree(*b, &rng);
          if (!b->free_space().SameComponent(x, y, gx, gy)) continue;
          const double path = *b->free_space().ShortestPathLengthM(x, y, gx, gy);
          const int max_steps = static_cast<int>(3.0 * path / 0.1) + 100;
          bool reached = false;
          double last_cost = std::numeric_limits<double>::infinity();
          int cost_increases = 0;
          std::string where;
          for (int s = 0; s < max_steps && !reached; ++s) {
            const AttractiveField::Target t = (*att)->FindTarget(x, y);
            ASSERT_TRUE(t.found) << name << " seed " << seed << " at " << x << "," << y;
            // cost-to-go + distance falls by the step length (float costs: small slack).
            cost_increases += t.cost_m > last_cost + 1e-3;
            last_cost = t.cost_m;
            where = absl::StrCat("at ", x, ",", y, " aiming at ", t.x_m, ",", t.y_m, " node ",
                                 t.node, " key ", t.cost_m);
            const double d = std::hypot(t.x_m - x, t.y_m - y);
            const double step = std::min(0.1, d);
            x += step * (t.x_m - x) / std::max(d, 1e-12);
            y += step * (t.y_m - y) / std::max(d, 1e-12);
            reached = std::hypot(x - gx, y - gy) < 0.3;
          }
          EXPECT_TRUE(reached) << name << " seed " << seed << " start " << k << " goal " << gx
                               << "," << gy << ", last " << where;
          EXPECT_EQ(cost_increases, 0) << name << " seed " << seed << " start " << k;
          ++followed;
        }
      }
    }
  }
  EXPECT_GT(followed, 150);
}

// The segments U_att aims along never pass a cell with clearance < radius.
TEST(VectorFieldTest, LineOfSightSegmentsKeepClearance) {
  const std::shared_ptr<const bundle::Bundle> b = Build("Berlin_1_512");
  std::mt19937 rng(9);
  const auto [gx, gy] = RandomFreeInLargest(*b, &rng);
  std::shared_ptr<const AttractiveField> att = *b->fields().ForGoal(gx, gy);
  int found = 0, los_true = 0;
  for (int k = 0; k < 400; ++k) {
    const auto [x, y] = RandomFree(*b, &rng);
    const AttractiveField::Target t = att->FindTarget(x, y);
    if (t.found) {
      ++found;
      ASSERT_TRUE(DenseSegmentClear(*b, x, y, t.x_m, t.y_m)) << x << "," << y;
    }
    // Random segments: LineOfSight true implies clear; and it agrees with dense sampling.
    const auto [x2, y2] = RandomFree(*b, &rng);
    const double bx = x + 0.2 * (x2 - x), by = y + 0.2 * (y2 - y);
    const bool los = b->fields().LineOfSight(x, y, bx, by);
    if (los) {
      ++los_true;
      ASSERT_TRUE(DenseSegmentClear(*b, x, y, bx, by));
    }
  }
  EXPECT_GT(found, 250);
  EXPECT_GT(los_true, 40);
}

TEST(VectorFieldTest, FieldsAreUnitVectorsAndWaypointsStayFree) {
  const std::shared_ptr<const bundle::Bundle> b = Build("Berlin_0_256");
  std::mt19937 rng(4);
  const auto [gx, gy] = RandomFree(*b, &rng);
  std::shared_ptr<const AttractiveField> att = *b->fields().ForGoal(gx, gy);
  EXPECT_GT(att->goal_links(), 0);
  int stops[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 300; ++k) {
    const auto [x, y] = RandomFree(*b, &rng);
    const Vec2 rep = b->fields().Repulsive(x, y);
    EXPECT_NEAR(std::hypot(rep.x, rep.y), 1.0, 1e-5);
    const Vec2 u = att->Integrated(x, y, 0.3);
    const double n = std::hypot(u.x, u.y);
    EXPECT_TRUE(n == 0.0 || std::abs(n - 1.0) < 1e-9);
    const dynamics::State s{x, y, 0.0};
    const MedialWaypoint wp = att->Waypoint(s, 3.5);
    ++stops[static_cast<int>(wp.stop)];
    EXPECT_LE(wp.distance_m, 3.5 + 1e-9);
    EXPECT_NEAR(wp.distance_m, std::hypot(wp.x_m - x, wp.y_m - y), 1e-9);
    int c = 0, r = 0;
    ASSERT_TRUE(b->map().WorldToCell(wp.x_m, wp.y_m, &c, &r));
    EXPECT_GE(b->distance_field().clearance_m(c, r), b->radius_m());
    EXPECT_TRUE(std::isfinite(wp.heading_rad));
  }
  EXPECT_GT(stops[static_cast<int>(WaypointStop::kMedialAxis)], 30);
  EXPECT_GT(stops[static_cast<int>(WaypointStop::kReach)], 10);
  // Non-finite input is handled, not undefined.
  EXPECT_FALSE(att->FindTarget(std::nan(""), 3.0).found);
  EXPECT_EQ(att->Waypoint(dynamics::State{std::nan(""), 1.0, 0.0}, 3.5).stop,
            WaypointStop::kNoDirection);
  // At the goal there is nothing to follow.
  const Vec2 at_goal = att->Attractive(gx, gy);
  EXPECT_EQ(at_goal.x, 0.0);
  EXPECT_EQ(at_goal.y, 0.0);
}

TEST(VectorFieldTest, GoalCacheIsSharedAndThreadSafe) {
  const std::shared_ptr<const bundle::Bundle> b = Build("Boston_0_256");
  std::mt19937 rng(2);
  std::vector<std::pair<double, double>> goals;
  for (int i = 0; i < 6; ++i) goals.push_back(RandomFree(*b, &rng));
  auto first = *b->fields().ForGoal(goals[0].first, goals[0].second);
  EXPECT_EQ(first.get(), b->fields().ForGoal(goals[0].first, goals[0].second)->get());
  // The queries of 4 threads, and their answers computed first on this thread alone from a
  // bundle of its own (the reference); then the same queries from the 4 threads at once, on `b`
  // (whose cache holds only the first goal), must give the same answers.
  const std::shared_ptr<const bundle::Bundle> alone = Build("Boston_0_256");
  constexpr int kThreads = 4, kQueries = 40;
  std::vector<std::vector<std::pair<double, double>>> points(kThreads);
  std::vector<std::vector<MedialWaypoint>> reference(kThreads), concurrent(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    std::mt19937 local(100 + t);
    for (int i = 0; i < kQueries; ++i) {
      const auto& g = goals[(t + i) % goals.size()];
      points[t].push_back(RandomFree(*b, &local));
      auto att = alone->fields().ForGoal(g.first, g.second);
      ASSERT_TRUE(att.ok()) << att.status();
      reference[t].push_back(
          (*att)->Waypoint(dynamics::State{points[t][i].first, points[t][i].second, 0.0}, 3.0));
    }
  }
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kQueries; ++i) {
        const auto& g = goals[(t + i) % goals.size()];
        auto att = b->fields().ForGoal(g.first, g.second);
        if (!att.ok()) {
          ++failures;
          concurrent[t].push_back({});
          continue;
        }
        const auto [x, y] = points[t][i];
        concurrent[t].push_back((*att)->Waypoint(dynamics::State{x, y, 0.0}, 3.0));
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  int differing = 0;
  for (int t = 0; t < kThreads; ++t) {
    for (int i = 0; i < kQueries; ++i) {
      const MedialWaypoint& a = reference[t][i];
      const MedialWaypoint& c = concurrent[t][i];
      differing += a.x_m != c.x_m || a.y_m != c.y_m || a.heading_rad != c.heading_rad ||
                   a.distance_m != c.distance_m || a.stop != c.stop;
    }
  }
  EXPECT_EQ(differing, 0) << "of " << kThreads * kQueries << " concurrent answers";
  // A goal in a building is rejected with a message naming the clearance.
  absl::StatusOr<std::shared_ptr<const AttractiveField>> bad = b->fields().ForGoal(-1.0, 2.0);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace lcplan::medial
