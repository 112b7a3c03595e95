#include "lcplan/map/free_space.h"

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "tests/support/connected_at.h"

namespace lcplan::map {
namespace {

TEST(FreeSpaceTest, ComponentsOfTwoRooms) {
  // Two 8x8 rooms split by a wall with a 1-cell door: too narrow for radius 0.2 m.
  std::vector<uint8_t> cells(17 * 8, 0);
  for (int r = 0; r < 8; ++r) cells[r * 17 + 8] = r == 4 ? 0 : 1;
  const GridMap m = *GridMap::Create("rooms", 17, 8, 0.1, cells);
  const DistanceField f = DistanceField::Compute(m);
  const FreeSpace narrow = FreeSpace::Compute(f, 0.2);
  EXPECT_EQ(narrow.component_count(), 2);
  EXPECT_FALSE(narrow.SameComponent(0.35, 0.35, 1.35, 0.35));
  EXPECT_EQ(narrow.ShortestPathLengthM(0.35, 0.35, 1.35, 0.35).status().code(),
            absl::StatusCode::kNotFound);
  const FreeSpace point = FreeSpace::Compute(f, 0.05);
  EXPECT_EQ(point.component_count(), 1);
  EXPECT_TRUE(point.SameComponent(0.35, 0.35, 1.35, 0.35));
  EXPECT_EQ(point.LabelAt(0.85, 0.15), FreeSpace::kNotFree);  // the wall
  EXPECT_EQ(point.ShortestPathLengthM(0.85, 0.15, 0.35, 0.35).status().code(),
            absl::StatusCode::kInvalidArgument);
}

using lcplan::testing::ConnectedAt;

TEST(FreeSpaceTest, BottleneckOfACorridor) {
  // Two 20x20 rooms joined by a 5-cell wide, 10-cell long corridor: its centre cells have
  // clearance 2.5 cells to the corridor walls.
  const int w = 50, h = 20;
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h, 0);
  for (int r = 0; r < h; ++r) {
    for (int c = 20; c < 30; ++c) cells[static_cast<size_t>(r) * w + c] = (r < 8 || r > 12);
  }
  const GridMap m = *GridMap::Create("corridor", w, h, 0.1, cells);
  const DistanceField f = DistanceField::Compute(m);
  auto b = BottleneckClearanceM(f, 1.0, 1.0, 4.0, 1.0);
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_NEAR(*b, 0.25, 1e-6);
  EXPECT_EQ(BottleneckClearanceM(f, 2.05, 0.15, 4.0, 1.0).status().code(),
            absl::StatusCode::kInvalidArgument);  // a in the wall
  EXPECT_EQ(BottleneckClearanceM(f, 1.0, 1.0, 9.0, 1.0).status().code(),
            absl::StatusCode::kInvalidArgument);  // b outside the map
}

TEST(FreeSpaceTest, BottleneckIsTheWidestPathsNarrowestPoint) {
  std::mt19937 rng(13);
  std::bernoulli_distribution blocked(0.3);
  for (int trial = 0; trial < 30; ++trial) {
    const int w = 24, h = 18;
    std::vector<uint8_t> cells(static_cast<size_t>(w) * h);
    for (auto& c : cells) c = blocked(rng);
    cells[0] = cells[cells.size() - 1] = 0;
    const GridMap m = *GridMap::Create("random", w, h, 0.1, cells);
    const DistanceField f = DistanceField::Compute(m);
    auto b = BottleneckClearanceM(f, 0.05, 0.05, (w - 0.5) * 0.1, (h - 0.5) * 0.1);
    ASSERT_TRUE(b.ok()) << b.status();
    if (*b == 0.0) {
      EXPECT_FALSE(ConnectedAt(f, 0, 0, w - 1, h - 1, 1e-9f)) << "trial " << trial;
      continue;
    }
    EXPECT_TRUE(ConnectedAt(f, 0, 0, w - 1, h - 1, static_cast<float>(*b))) << "trial " << trial;
    EXPECT_FALSE(ConnectedAt(f, 0, 0, w - 1, h - 1, std::nextafter(static_cast<float>(*b), 1.f)))
        << "trial " << trial;
  }
}

TEST(FreeSpaceTest, StraightPathLengthIsExact) {
  const GridMap m = *GridMap::Create("open", 40, 20, 0.1, std::vector<uint8_t>(800, 0));
  const FreeSpace fs = FreeSpace::Compute(DistanceField::Compute(m), 0.3);
  absl::StatusOr<double> d = fs.ShortestPathLengthM(0.55, 1.05, 3.55, 1.05);
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_NEAR(*d, 3.0, 1e-9);
  // A knight-move direction is exact on a 16-connected grid.
  d = fs.ShortestPathLengthM(0.55, 0.55, 2.55, 1.55);
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(*d, std::hypot(2.0, 1.0), 1e-9);
}

// For a point-sized robot the 16-connected length is at most MovingAI's octile optimum (which
// cannot cut corners either) and at least 92 % of it (octile overestimates by <= 8.3 %).
TEST(FreeSpaceTest, AgreesWithMovingAiOptimalLengths) {
  const std::string dir = std::string(LCPLAN_SOURCE_DIR) + "/data/maps/";
  absl::StatusOr<GridMap> m = LoadMovingAiMap(dir + "Berlin_0_256.map");
  absl::StatusOr<std::vector<ScenarioEntry>> scen = LoadScenarios(dir + "Berlin_0_256.map.scen");
  ASSERT_TRUE(m.ok() && scen.ok());
  const FreeSpace fs = FreeSpace::Compute(DistanceField::Compute(*m), 0.05);
  int checked = 0;
  for (size_t i = 0; i < scen->size(); i += 97) {
    const ScenarioEntry& e = (*scen)[i];
    absl::StatusOr<double> d =
        fs.ShortestPathLengthM(e.start_x_m, e.start_y_m, e.goal_x_m, e.goal_y_m);
    ASSERT_TRUE(d.ok()) << d.status();
    EXPECT_LE(*d, e.optimal_length_m + 1e-6) << i;
    EXPECT_GE(*d, 0.92 * e.optimal_length_m) << i;
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

}  // namespace
}  // namespace lcplan::map
