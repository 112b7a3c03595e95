#include "lcplan/medial/medial_axis.h"

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace lcplan::medial {
namespace {

using map::DistanceField;
using map::GridMap;

GridMap Load(const std::string& name) {
  absl::StatusOr<GridMap> m =
      map::LoadMovingAiMap(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + name + ".map");
  EXPECT_TRUE(m.ok()) << m.status();
  return *std::move(m);
}

// Random rectangles ("buildings") on an open map.
GridMap Blocks(uint32_t seed) {
  std::mt19937 rng(seed);
  const int w = 120, h = 90;
  std::vector<uint8_t> cells(w * h, 0);
  std::uniform_int_distribution<int> x(0, w - 1), y(0, h - 1), len(3, 25);
  for (int k = 0; k < 14; ++k) {
    const int x0 = x(rng), y0 = y(rng), bw = len(rng), bh = len(rng);
    for (int r = y0; r < std::min(h, y0 + bh); ++r)
      for (int c = x0; c < std::min(w, x0 + bw); ++c) cells[r * w + c] = 1;
  }
  return *GridMap::Create("blocks", w, h, 0.1, cells);
}

// The paper's definition, checked by brute force: two obstacle points (blocked or ring cell
// centres) within one cell of the node's clearance distance that are not 8-neighbours.
void ExpectTwoClosestObstacles(const GridMap& m, const DistanceField& f, const MedialGraph& g) {
  for (size_t i = 0; i < g.node_count(); ++i) {
    const MedialNode& n = g.nodes()[i];
    const int col = static_cast<int>(n.cell % m.width()),
              row = static_cast<int>(n.cell / m.width());
    const double d = std::sqrt(static_cast<double>(f.squared_distance_cells(col, row)));
    const int reach = static_cast<int>(std::ceil(d + 1.0));
    std::vector<map::Cell> close;
    for (int r = row - reach; r <= row + reach; ++r) {
      for (int c = col - reach; c <= col + reach; ++c) {
        if (c < -1 || r < -1 || c > m.width() || r > m.height() || !m.IsBlocked(c, r)) continue;
        if (std::hypot(c - col, r - row) <= d + 1.0 + 1e-9) close.push_back({c, r});
      }
    }
    bool found = false;
    for (size_t a = 0; a < close.size() && !found; ++a) {
      for (size_t b = a + 1; b < close.size() && !found; ++b) {
        found = std::max(std::abs(close[a].col - close[b].col),
                         std::abs(close[a].row - close[b].row)) > 1;
      }
    }
    ASSERT_TRUE(found) << m.name() << " node " << i << " at cell " << col << "," << row;
    EXPECT_GE(n.clearance_m, g.options().radius_m);
    EXPECT_NEAR(n.clearance_m, f.clearance_m(col, row), 1e-6);
    EXPECT_NEAR(n.x_m, m.CellCenterX(col), 1e-5);
    EXPECT_NEAR(n.y_m, m.CellCenterY(row), 1e-5);
  }
}

void ExpectWellFormedGraph(const GridMap& m, const MedialGraph& g) {
  for (const MedialEdge& e : g.edges()) {
    const uint32_t a = g.nodes()[e.from].cell, b = g.nodes()[e.to].cell;
    const int dc = static_cast<int>(a % m.width()) - static_cast<int>(b % m.width());
    const int dr = static_cast<int>(a / m.width()) - static_cast<int>(b / m.width());
    ASSERT_LE(std::max(std::abs(dc), std::abs(dr)), 1);
    EXPECT_NEAR(e.length_m, std::hypot(dc, dr) * m.resolution_m(), 1e-6);
  }
  for (size_t i = 0; i < g.node_count(); ++i) {
    EXPECT_EQ(g.NodeAtCell(g.nodes()[i].cell), static_cast<int32_t>(i));
    if (i > 0) {
      EXPECT_LT(g.nodes()[i - 1].cell, g.nodes()[i].cell);
    }
  }
}

TEST(MedialAxisTest, NodesHaveTwoDistinctClosestObstacles) {
  for (const char* name : {"Berlin_0_256", "Boston_0_256", "London_0_256"}) {
    const GridMap m = Load(name);
    const DistanceField f = DistanceField::Compute(m);
    const MedialGraph g = MedialGraph::Build(m, f, MedialOptions{});
    ASSERT_GT(g.node_count(), 500u) << name;
    ExpectTwoClosestObstacles(m, f, g);
    ExpectWellFormedGraph(m, g);
  }
  for (uint32_t seed : {1u, 2u, 3u}) {
    const GridMap m = Blocks(seed);
    const DistanceField f = DistanceField::Compute(m);
    const MedialGraph g = MedialGraph::Build(m, f, MedialOptions{});
    ASSERT_GT(g.node_count(), 20u);
    ExpectTwoClosestObstacles(m, f, g);
    ExpectWellFormedGraph(m, g);
  }
}

TEST(MedialAxisTest, CorridorAxisIsItsCentreLine) {
  // A 9-cell wide corridor (rows 0..8) along x: the axis is row 4.
  const int w = 60, h = 9;
  const GridMap m = *GridMap::Create("corridor", w, h, 0.1, std::vector<uint8_t>(w * h, 0));
  const DistanceField f = DistanceField::Compute(m);
  const MedialGraph g = MedialGraph::Build(m, f, MedialOptions{.radius_m = 0.2});
  ASSERT_GT(g.node_count(), 30u);
  for (const MedialNode& n : g.nodes()) EXPECT_EQ(n.cell / w, 4u);
}

TEST(MedialAxisTest, SpursArePrunedByTheRule) {
  const GridMap m = Load("Berlin_1_512");
  const DistanceField f = DistanceField::Compute(m);
  MedialOptions no_pruning;
  no_pruning.min_spur_length_m = 0.0;
  no_pruning.spur_clearance_factor = 0.0;
  const MedialGraph raw = MedialGraph::Build(m, f, no_pruning);
  const MedialGraph pruned = MedialGraph::Build(m, f, MedialOptions{});
  EXPECT_LT(pruned.node_count(), raw.node_count());
  EXPECT_GT(pruned.node_count(), raw.node_count() / 4);
  // Moderate size: a few percent of the free cells.
  EXPECT_LT(pruned.node_count(), m.free_cells() / 10);

  // The rule itself, walked here on the unpruned graph: every spur (an end node, then nodes of
  // degree 2, up to the first node of degree >= 3) shorter than min_spur_length_m +
  // spur_clearance_factor * clearance(junction) is gone, every longer one is kept whole (unless
  // its whole piece went, step 5).
  const MedialOptions rule;
  std::vector<std::vector<uint32_t>> adj(raw.node_count());
  for (const MedialEdge& e : raw.edges()) {
    adj[e.from].push_back(e.to);
    adj[e.to].push_back(e.from);
  }
  std::set<uint32_t> kept_cells;
  for (const MedialNode& n : pruned.nodes()) kept_cells.insert(n.cell);
  auto kept = [&](uint32_t node) { return kept_cells.count(raw.nodes()[node].cell) > 0; };
  auto cell_distance_m = [&](uint32_t a, uint32_t b) {
    const int w = m.width();
    const int ca = raw.nodes()[a].cell, cb = raw.nodes()[b].cell;
    return std::hypot(ca % w - cb % w, ca / w - cb / w) * m.resolution_m();
  };
  int short_spurs = 0, long_spurs = 0;
  for (uint32_t end = 0; end < raw.node_count(); ++end) {
    if (adj[end].size() != 1) continue;
    std::vector<uint32_t> chain{end};
    uint32_t prev = end, cur = adj[end][0];
    double length_m = cell_distance_m(prev, cur);
    for (std::size_t guard = 0; adj[cur].size() == 2 && cur != end && guard < raw.node_count();
         ++guard) {
      chain.push_back(cur);
      const uint32_t next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      length_m += cell_distance_m(cur, next);
      prev = cur;
      cur = next;
    }
    if (adj[cur].size() < 3) continue;  // an isolated chain or a loop, not a spur
    const double limit_m =
        rule.min_spur_length_m + rule.spur_clearance_factor * f.clearance_m(raw.nodes()[cur].cell);
    if (length_m < limit_m) {
      ++short_spurs;
      for (uint32_t n : chain) EXPECT_FALSE(kept(n)) << "short spur, node " << n;
    } else if (kept(cur)) {
      ++long_spurs;
      for (uint32_t n : chain) EXPECT_TRUE(kept(n)) << "long spur, node " << n;
    }
  }
  EXPECT_GT(short_spurs, 10);
  EXPECT_GT(long_spurs, 10);
}

TEST(MedialAxisTest, FromPartsValidates) {
  const GridMap m = Blocks(4);
  const DistanceField f = DistanceField::Compute(m);
  const MedialGraph g = MedialGraph::Build(m, f, MedialOptions{});
  ASSERT_GT(g.node_count(), 3u);
  EXPECT_TRUE(MedialGraph::FromParts(m, g.nodes(), g.edges(), g.options()).ok());
  std::vector<MedialNode> nodes = g.nodes();
  nodes[1].cell = static_cast<uint32_t>(m.cell_count());
  EXPECT_FALSE(MedialGraph::FromParts(m, nodes, g.edges(), g.options()).ok());
  nodes = g.nodes();
  std::swap(nodes[0], nodes[1]);
  EXPECT_FALSE(MedialGraph::FromParts(m, nodes, g.edges(), g.options()).ok());
  std::vector<MedialEdge> edges = g.edges();
  edges.push_back(MedialEdge{0, static_cast<uint32_t>(g.node_count()), 0.1f});
  absl::Status s = MedialGraph::FromParts(m, g.nodes(), edges, g.options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("medial edge"), std::string::npos);
}

}  // namespace
}  // namespace lcplan::medial
