#include "lcplan/medial/medial_axis.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace lcplan::medial {
namespace {

using map::Cell;

int64_t Sq(int64_t v) { return v * v; }
int64_t Dist2(int ac, int ar, const Cell& b) { return Sq(ac - b.col) + Sq(ar - b.row); }

// A per-cell flag grid with a one-cell false border for neighbourhood tests.
class FlagGrid {
 public:
  FlagGrid(int w, int h) : w_(w), v_(static_cast<size_t>(w + 2) * (h + 2), 0) {}
  bool operator()(int c, int r) const { return v_[Idx(c, r)] != 0; }
  void Set(int c, int r, bool on) { v_[Idx(c, r)] = on; }

 private:
  size_t Idx(int c, int r) const { return static_cast<size_t>(r + 1) * (w_ + 2) + (c + 1); }
  int w_;
  std::vector<uint8_t> v_;
};

// Step 1 and 2: marks cells nearer to the bisector of distinct feature pairs, with clearance.
std::vector<uint32_t> MarkCells(const map::GridMap& map, const map::DistanceField& field,
                                const MedialOptions& options, FlagGrid* marked) {
  const int w = map.width(), h = map.height();
  const int64_t sep2 = static_cast<int64_t>(
      std::floor(options.min_feature_separation_cells * options.min_feature_separation_cells));
  auto consider = [&](int pc, int pr, int qc, int qr) {
    if (map.IsBlocked(qc, qr)) return;
    const Cell fp = field.nearest_obstacle(pc, pr), fq = field.nearest_obstacle(qc, qr);
    if (Sq(fp.col - fq.col) + Sq(fp.row - fq.row) <= sep2) return;
    const int64_t dp = Dist2(pc, pr, fq) - Dist2(pc, pr, fp);
    const int64_t dq = Dist2(qc, qr, fp) - Dist2(qc, qr, fq);
    if (dp <= dq) marked->Set(pc, pr, true);
    if (dq <= dp) marked->Set(qc, qr, true);
  };
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (map.IsBlocked(c, r)) continue;
      if (c + 1 < w) consider(c, r, c + 1, r);
      if (r + 1 < h) consider(c, r, c, r + 1);
    }
  }
  std::vector<uint32_t> cells;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (!(*marked)(c, r)) continue;
      if (field.clearance_m(c, r) >= options.radius_m) {
        cells.push_back(static_cast<uint32_t>(map.Index(c, r)));
      } else {
        marked->Set(c, r, false);
      }
    }
  }
  return cells;
}

// Zhang-Suen thinning restricted to the marked cells (keeps 8-connectivity and end points).
void Thin(int width, FlagGrid* g, std::vector<uint32_t>* cells) {
  const int dc[8] = {0, 1, 1, 1, 0, -1, -1, -1};  // P2..P9: N, NE, E, SE, S, SW, W, NW
  const int dr[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  bool changed = true;
  std::vector<uint32_t> remove;
  while (changed) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      remove.clear();
      for (uint32_t cell : *cells) {
        const int c = static_cast<int>(cell % width), r = static_cast<int>(cell / width);
        if (!(*g)(c, r)) continue;
        bool p[8];
        int b = 0;
        for (int k = 0; k < 8; ++k) b += p[k] = (*g)(c + dc[k], r + dr[k]);
        if (b < 2 || b > 6) continue;
        int a = 0;
        for (int k = 0; k < 8; ++k) a += !p[k] && p[(k + 1) % 8];
        if (a != 1) continue;
        // p[0]=P2 N, p[2]=P4 E, p[4]=P6 S, p[6]=P8 W.
        const bool ok = pass == 0 ? !(p[0] && p[2] && p[4]) && !(p[2] && p[4] && p[6])
                                  : !(p[0] && p[2] && p[6]) && !(p[0] && p[4] && p[6]);
        if (ok) remove.push_back(cell);
      }
      for (uint32_t cell : remove)
        g->Set(static_cast<int>(cell % width), static_cast<int>(cell / width), false);
      changed |= !remove.empty();
    }
  }
  std::erase_if(*cells, [&](uint32_t cell) {
    return !(*g)(static_cast<int>(cell % width), static_cast<int>(cell / width));
  });
}

// A graph under construction: node ids index `cells`.
struct RawGraph {
  std::vector<uint32_t> cells;
  std::vector<std::vector<uint32_t>> adj;
};

RawGraph Connect(int width, const FlagGrid& g, const map::DistanceField& field, double radius_m,
                 std::vector<uint32_t> cells) {
  RawGraph raw;
  raw.adj.resize(cells.size());
  auto id_of = [&](int c, int r) -> int64_t {
    const uint32_t cell = static_cast<uint32_t>(r) * width + c;
    auto it = std::lower_bound(cells.begin(), cells.end(), cell);
    return (it != cells.end() && *it == cell) ? it - cells.begin() : -1;
  };
  for (size_t i = 0; i < cells.size(); ++i) {
    const int c = static_cast<int>(cells[i] % width), r = static_cast<int>(cells[i] / width);
    auto link = [&](int nc, int nr) {
      const int64_t j = id_of(nc, nr);
      raw.adj[i].push_back(static_cast<uint32_t>(j));
      raw.adj[j].push_back(static_cast<uint32_t>(i));
    };
    if (g(c + 1, r)) link(c + 1, r);
    if (g(c, r + 1)) link(c, r + 1);
    // A diagonal step needs one clear side cell (4-connected free space, as line of sight).
    auto clear = [&](int cc, int rr) {
      return cc >= 0 && rr >= 0 && cc < field.width() && rr < field.height() &&
             field.clearance_m(cc, rr) >= radius_m;
    };
    if (g(c + 1, r + 1) && !g(c + 1, r) && !g(c, r + 1) && (clear(c + 1, r) || clear(c, r + 1))) {
      link(c + 1, r + 1);
    }
    if (g(c - 1, r + 1) && !g(c - 1, r) && !g(c, r + 1) && (clear(c - 1, r) || clear(c, r + 1))) {
      link(c - 1, r + 1);
    }
  }
  raw.cells = std::move(cells);
  return raw;
}

double CellDistance(int width, uint32_t a, uint32_t b) {
  const int dc = static_cast<int>(a % width) - static_cast<int>(b % width);
  const int dr = static_cast<int>(a / width) - static_cast<int>(b / width);
  return std::sqrt(static_cast<double>(dc * dc + dr * dr));
}

// Step 4: marks the nodes of short spurs (one pass on the unpruned degrees).
void MarkSpurs(const RawGraph& raw, int width, double res, const map::DistanceField& field,
               const MedialOptions& options, std::vector<uint8_t>* removed) {
  for (size_t end = 0; end < raw.cells.size(); ++end) {
    if (raw.adj[end].size() != 1) continue;
    std::vector<uint32_t> chain{static_cast<uint32_t>(end)};
    uint32_t prev = static_cast<uint32_t>(end), cur = raw.adj[end][0];
    double length_m = CellDistance(width, raw.cells[prev], raw.cells[cur]) * res;
    while (raw.adj[cur].size() == 2) {
      chain.push_back(cur);
      const uint32_t next = raw.adj[cur][0] == prev ? raw.adj[cur][1] : raw.adj[cur][0];
      length_m += CellDistance(width, raw.cells[cur], raw.cells[next]) * res;
      prev = cur;
      cur = next;
      if (cur == end) break;  // a loop: not a spur
    }
    if (raw.adj[cur].size() < 3) continue;  // an isolated chain, not a spur
    const double junction_clearance = field.clearance_m(raw.cells[cur]);
    if (length_m < options.min_spur_length_m + options.spur_clearance_factor * junction_clearance) {
      for (uint32_t n : chain) (*removed)[n] = 1;
    }
  }
}

}  // namespace

MedialGraph MedialGraph::Build(const map::GridMap& map, const map::DistanceField& field,
                               const MedialOptions& options) {
  const int w = map.width();
  FlagGrid grid(w, map.height());
  std::vector<uint32_t> cells = MarkCells(map, field, options, &grid);
  Thin(w, &grid, &cells);
  RawGraph raw = Connect(w, grid, field, options.radius_m, std::move(cells));
  std::vector<uint8_t> removed(raw.cells.size(), 0);
  MarkSpurs(raw, w, map.resolution_m(), field, options, &removed);
  // Step 5: components of the remaining graph; small ones are dropped.
  std::vector<int32_t> comp(raw.cells.size(), -1);
  std::vector<uint32_t> stack, members;
  for (size_t s = 0; s < raw.cells.size(); ++s) {
    if (removed[s] || comp[s] >= 0) continue;
    members.clear();
    comp[s] = static_cast<int32_t>(s);
    stack.push_back(static_cast<uint32_t>(s));
    while (!stack.empty()) {
      const uint32_t n = stack.back();
      stack.pop_back();
      members.push_back(n);
      for (uint32_t m : raw.adj[n]) {
        if (!removed[m] && comp[m] < 0) {
          comp[m] = static_cast<int32_t>(s);
          stack.push_back(m);
        }
      }
    }
    if (static_cast<int>(members.size()) < options.min_component_nodes) {
      for (uint32_t n : members) removed[n] = 1;
    }
  }
  MedialGraph out;
  out.options_ = options;
  std::vector<int32_t> new_id(raw.cells.size(), -1);
  for (size_t i = 0; i < raw.cells.size(); ++i) {
    if (removed[i]) continue;
    new_id[i] = static_cast<int32_t>(out.nodes_.size());
    const uint32_t cell = raw.cells[i];
    const int c = static_cast<int>(cell % w), r = static_cast<int>(cell / w);
    out.nodes_.push_back(MedialNode{cell, static_cast<float>(map.CellCenterX(c)),
                                    static_cast<float>(map.CellCenterY(r)),
                                    field.clearance_m(cell)});
  }
  for (size_t i = 0; i < raw.cells.size(); ++i) {
    if (new_id[i] < 0) continue;
    for (uint32_t j : raw.adj[i]) {
      if (j <= i || new_id[j] < 0) continue;
      out.edges_.push_back(MedialEdge{
          static_cast<uint32_t>(new_id[i]), static_cast<uint32_t>(new_id[j]),
          static_cast<float>(CellDistance(w, raw.cells[i], raw.cells[j]) * map.resolution_m())});
    }
  }
  out.Index(map.width(), map.height());
  return out;
}

absl::StatusOr<MedialGraph> MedialGraph::FromParts(const map::GridMap& map,
                                                   std::vector<MedialNode> nodes,
                                                   std::vector<MedialEdge> edges,
                                                   const MedialOptions& options) {
  const size_t cells = map.cell_count();
  for (size_t i = 0; i < nodes.size(); ++i) {
    const MedialNode& n = nodes[i];
    if (n.cell >= cells) {
      return absl::InvalidArgumentError(absl::StrCat("medial node ", i, ": cell ", n.cell,
                                                     " outside the map (", cells, " cells)"));
    }
    if (i > 0 && n.cell <= nodes[i - 1].cell) {
      return absl::InvalidArgumentError(
          absl::StrCat("medial node ", i, ": cells are not strictly increasing"));
    }
    if (map.occupancy()[n.cell] != 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("medial node ", i, ": cell ", n.cell, " is blocked"));
    }
    if (!std::isfinite(n.x_m) || !std::isfinite(n.y_m) || !std::isfinite(n.clearance_m) ||
        n.clearance_m < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("medial node ", i, ": non-finite position or bad clearance"));
    }
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    const MedialEdge& e = edges[i];
    if (e.from >= nodes.size() || e.to >= nodes.size() || e.from == e.to) {
      return absl::InvalidArgumentError(absl::StrCat("medial edge ", i, ": ends ", e.from, ", ",
                                                     e.to, " invalid for ", nodes.size(),
                                                     " nodes"));
    }
    if (!std::isfinite(e.length_m) || e.length_m < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("medial edge ", i, ": bad length ", e.length_m));
    }
  }
  MedialGraph out;
  out.options_ = options;
  out.nodes_ = std::move(nodes);
  out.edges_ = std::move(edges);
  out.Index(map.width(), map.height());
  return out;
}

void MedialGraph::Index(int width, int height) {
  width_ = width;
  height_ = height;
  node_of_cell_.assign(static_cast<size_t>(width) * height, -1);
  for (size_t i = 0; i < nodes_.size(); ++i)
    node_of_cell_[nodes_[i].cell] = static_cast<int32_t>(i);
  offsets_.assign(nodes_.size() + 1, 0);
  for (const MedialEdge& e : edges_) {
    ++offsets_[e.from + 1];
    ++offsets_[e.to + 1];
  }
  for (size_t i = 0; i < nodes_.size(); ++i) offsets_[i + 1] += offsets_[i];
  adjacency_.resize(offsets_.back());
  std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const MedialEdge& e : edges_) {
    adjacency_[fill[e.from]++] = Neighbor{e.to, e.length_m};
    adjacency_[fill[e.to]++] = Neighbor{e.from, e.length_m};
  }
}

}  // namespace lcplan::medial
