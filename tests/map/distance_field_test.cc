#include "lcplan/map/distance_field.h"

#include <cmath>
#include <limits>
#include <random>

#include "gtest/gtest.h"

namespace lcplan::map {
namespace {

GridMap RandomMap(std::mt19937* rng, int w, int h, double density) {
  std::bernoulli_distribution blocked(density);
  std::vector<uint8_t> cells(static_cast<size_t>(w) * h);
  for (auto& c : cells) c = blocked(*rng);
  return *GridMap::Create("random", w, h, 0.1, std::move(cells));
}

// Squared centre distance to the nearest blocked cell or ring cell, by brute force.
int64_t BruteForce(const GridMap& m, int col, int row) {
  int64_t best = std::numeric_limits<int64_t>::max();
  for (int r = -1; r <= m.height(); ++r) {
    for (int c = -1; c <= m.width(); ++c) {
      if (!m.IsBlocked(c, r)) continue;
      const int64_t d = int64_t{c - col} * (c - col) + int64_t{r - row} * (r - row);
      best = std::min(best, d);
    }
  }
  return best;
}

// Distance, in cells, from the cell's centre to the nearest blocked or ring SQUARE, by brute
// force over every cell.
double BruteForceSquares(const GridMap& m, int col, int row) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = -1; r <= m.height(); ++r) {
    for (int c = -1; c <= m.width(); ++c) {
      if (!m.IsBlocked(c, r)) continue;
      const double ex = std::max(std::abs(c - col) - 0.5, 0.0);
      const double ey = std::max(std::abs(r - row) - 0.5, 0.0);
      best = std::min(best, std::hypot(ex, ey));
    }
  }
  return best;
}

TEST(DistanceFieldTest, EqualsBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    std::uniform_int_distribution<int> size(1, 24);
    const double density = std::uniform_real_distribution<double>(0.0, 0.4)(rng);
    const GridMap m = RandomMap(&rng, size(rng), size(rng), density);
    const DistanceField f = DistanceField::Compute(m);
    ASSERT_TRUE(f.has_features());
    for (int r = 0; r < m.height(); ++r) {
      for (int c = 0; c < m.width(); ++c) {
        const int64_t expect = m.IsBlocked(c, r) ? 0 : BruteForce(m, c, r);
        ASSERT_EQ(f.squared_distance_cells(c, r), expect)
            << "trial " << trial << " cell " << c << "," << r;
        // The feature is a blocked (or ring) cell at that distance.
        const Cell fc = f.nearest_obstacle(c, r);
        EXPECT_TRUE(m.IsBlocked(fc.col, fc.row));
        // Clearance is the exact distance to the nearest blocked square (corners included).
        const double expect_m = expect == 0 ? 0.0 : BruteForceSquares(m, c, r) * 0.1;
        ASSERT_NEAR(f.clearance_m(c, r), expect_m, 1e-6)
            << "trial " << trial << " cell " << c << "," << r;
      }
    }
  }
}

// A lone blocked cell: diagonal neighbours-but-one see its corner, not an inscribed disc.
TEST(DistanceFieldTest, CornersAreSquares) {
  std::vector<uint8_t> cells(21 * 21, 0);
  cells[10 * 21 + 10] = 1;
  const GridMap m = *GridMap::Create("corner", 21, 21, 0.1, std::move(cells));
  const DistanceField f = DistanceField::Compute(m);
  EXPECT_NEAR(f.clearance_m(12, 12), std::hypot(0.15, 0.15), 1e-6);  // corner at (1.5, 1.5) cells
  EXPECT_NEAR(f.clearance_m(13, 10), 0.25, 1e-6);                    // face
  EXPECT_LT(f.clearance_m(12, 12), (std::sqrt(8.0) - 0.5) * 0.1 - 0.01);
}

// Far from every obstacle the stored value is the safe bound, never above the truth.
TEST(DistanceFieldTest, FarCellsGetALowerBound) {
  const GridMap m = *GridMap::Create("open", 81, 81, 0.1, std::vector<uint8_t>(81 * 81, 0));
  const DistanceField f = DistanceField::Compute(m);
  EXPECT_LE(f.clearance_m(40, 40), 4.05 + 1e-6);  // truth: 40.5 cells to the outside
  EXPECT_GE(f.clearance_m(40, 40), 4.1 - std::sqrt(0.5) * 0.1 - 1e-6);
}

TEST(DistanceFieldTest, BorderCountsAsBlocked) {
  const GridMap m = *GridMap::Create("open", 9, 5, 0.1, std::vector<uint8_t>(45, 0));
  const DistanceField f = DistanceField::Compute(m);
  EXPECT_EQ(f.squared_distance_cells(0, 0), 1);
  EXPECT_EQ(f.squared_distance_cells(4, 2), 9);  // 3 cells to the top/bottom ring
  EXPECT_NEAR(f.clearance_m(4, 2), 0.25, 1e-6);  // = distance to the map edge
  EXPECT_NEAR(f.clearance_m(0, 2), 0.05, 1e-6);
}

TEST(DistanceFieldTest, FromClearanceValidates) {
  EXPECT_TRUE(DistanceField::FromClearance(GridFrame(2, 2, 0.1), {0.f, 1.f, 2.f, 3.f}).ok());
  EXPECT_FALSE(DistanceField::FromClearance(GridFrame(2, 2, 0.1), {0.f, 1.f, 2.f}).ok());
  EXPECT_FALSE(DistanceField::FromClearance(GridFrame(2, 2, 0.1), {0.f, -1.f, 2.f, 3.f}).ok());
  EXPECT_FALSE(
      DistanceField::FromClearance(GridFrame(2, 2, 0.1), {0.f, std::nanf(""), 2.f, 3.f}).ok());
}

}  // namespace
}  // namespace lcplan::map
