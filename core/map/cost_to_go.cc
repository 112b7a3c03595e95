#include "lcplan/map/cost_to_go.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lcplan::map {
namespace {

constexpr double kHalfDiagonalCells = 0.7071067811865476;

constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr uint32_t kLen[8] = {CostToGo::kStraightUnits, CostToGo::kStraightUnits,
                              CostToGo::kStraightUnits, CostToGo::kStraightUnits,
                              CostToGo::kDiagonalUnits, CostToGo::kDiagonalUnits,
                              CostToGo::kDiagonalUnits, CostToGo::kDiagonalUnits};

// The cells a valid disc centre of radius_m can touch (see the header), each decided on first use
// (a search reads only the cells it reaches, and asks `closed` once per cell at most), or all at
// once (DecideAll: cheaper for a search that reaches most of them, 11.9 against 13.5 ms for
// Compute on a 1024-cell map).
class OpenCells {
 public:
  OpenCells(const DistanceField& field, double radius_m, const CostToGo::PointBlockedFn& closed)
      : field_(field),
        closed_(closed),
        min_clearance_(static_cast<float>(radius_m - kHalfDiagonalCells * field.resolution_m())),
        state_(static_cast<size_t>(field.width()) * field.height(), kUnknown) {}

  bool operator()(uint32_t i) {
    uint8_t& s = state_[i];
    if (s == kUnknown) s = Decide(i) ? kOpen : kShut;
    return s == kOpen;
  }
  // Decides every cell now, in one pass.
  void DecideAll() {
    for (uint32_t i = 0; i < state_.size(); ++i) state_[i] = Decide(i) ? kOpen : kShut;
  }

 private:
  static constexpr uint8_t kUnknown = 0, kOpen = 1, kShut = 2;
  bool Decide(uint32_t i) const {
    const float cl = field_.clearance_m(i);
    if (!(cl > 0.0f && cl >= min_clearance_)) return false;
    const int w = field_.width();
    return !closed_ || !closed_(field_.frame().CellCenterX(static_cast<int>(i % w)),
                                field_.frame().CellCenterY(static_cast<int>(i / w)));
  }

  const DistanceField& field_;
  const CostToGo::PointBlockedFn& closed_;
  const float min_clearance_;
  std::vector<uint8_t> state_;
};

// The search's sources: the open cells whose centre lies within the goal disc grown by half a
// cell diagonal (every cell where a valid path can end).
std::vector<uint32_t> GoalCells(const DistanceField& field, double goal_x_m, double goal_y_m,
                                double tolerance_m, OpenCells& open) {
  const GridFrame& frame = field.frame();
  const double res = field.resolution_m();
  const double seed_m = tolerance_m + kHalfDiagonalCells * res;
  const int span = static_cast<int>(std::ceil(seed_m / res)) + 1;
  const int gc = static_cast<int>(std::floor(frame.CellX(goal_x_m)));
  const int gr = static_cast<int>(std::floor(frame.CellY(goal_y_m)));
  std::vector<uint32_t> seeds;
  for (int row = std::max(0, gr - span); row <= std::min(field.height() - 1, gr + span); ++row) {
    for (int col = std::max(0, gc - span); col <= std::min(field.width() - 1, gc + span); ++col) {
      const uint32_t i = static_cast<uint32_t>(row) * field.width() + col;
      if (std::hypot(frame.CellCenterX(col) - goal_x_m, frame.CellCenterY(row) - goal_y_m) >
              seed_m ||
          !open(i)) {
        continue;
      }
      seeds.push_back(i);
    }
  }
  return seeds;
}

// LowerBoundM's conversion of a distance in units, metres.
double UnitsToBoundM(uint32_t d, double resolution_m) {
  if (d == CostToGo::kUnreachedUnits) return std::numeric_limits<double>::infinity();
  const double cells = static_cast<double>(d) / CostToGo::kStraightUnits;
  return std::max(0.0, (cells / CostToGo::kOctileStretch - CostToGo::kSlackCells) * resolution_m);
}

}  // namespace

double CostToGo::ClosedSlackM(const DistanceField& field) {
  return kHalfDiagonalCells * field.resolution_m();
}

CostToGo CostToGo::Compute(const DistanceField& field, double goal_x_m, double goal_y_m,
                           double tolerance_m, double radius_m, double start_x_m, double start_y_m,
                           const PointBlockedFn& closed) {
  CostToGo c;
  c.frame_ = field.frame();
  const int w = field.width(), h = field.height();
  const double res = field.resolution_m();
  const size_t cells = static_cast<size_t>(w) * h;
  OpenCells open(field, radius_m, closed);
  open.DecideAll();
  c.distance_units_.assign(cells, kUnreachedUnits);
  // Dial's algorithm: a ring of buckets by distance, one more than the longest move.
  std::vector<std::vector<uint32_t>> ring(kDiagonalUnits + 1);
  size_t queued = 0;
  for (const uint32_t i : GoalCells(field, goal_x_m, goal_y_m, tolerance_m, open)) {
    c.distance_units_[i] = 0;
    ring[0].push_back(i);
    ++queued;
  }
  int start_col = -1, start_row = -1;
  const size_t start = c.frame_.WorldToCell(start_x_m, start_y_m, &start_col, &start_row)
                           ? static_cast<size_t>(start_row) * w + start_col
                           : cells;
  uint32_t horizon = kUnreachedUnits;
  size_t settled = 0;
  c.frontier_units_ = kUnreachedUnits;
  for (uint32_t d = 0; queued > 0; ++d) {
    if (d > horizon || settled >= kMaxSettledCells) {
      c.frontier_units_ = d;  // every cell not settled yet lies at least this far
      break;
    }
    std::vector<uint32_t>& bucket = ring[d % ring.size()];
    for (const uint32_t i : bucket) {           // relaxed cells land in other buckets
      if (c.distance_units_[i] != d) continue;  // reached cheaper since
      ++settled;
      if (i == start) {
        horizon = static_cast<uint32_t>(std::min<double>(
            kUnreachedUnits - 1, kHorizonFactor * d + kHorizonExtraM / res * kStraightUnits));
      }
      const int col = static_cast<int>(i % w), row = static_cast<int>(i / w);
      for (int k = 0; k < 8; ++k) {
        const int nc = col + kDc[k], nr = row + kDr[k];
        if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
        const uint32_t j = static_cast<uint32_t>(nr) * w + nc;
        const uint32_t nd = d + kLen[k];
        if (nd >= c.distance_units_[j] || !open(j)) continue;
        c.distance_units_[j] = nd;
        ring[nd % ring.size()].push_back(j);
        ++queued;
      }
    }
    queued -= bucket.size();
    bucket.clear();
  }
  return c;
}

double CostToGo::StartLowerBoundM(const DistanceField& field, double goal_x_m, double goal_y_m,
                                  double tolerance_m, double radius_m, double start_x_m,
                                  double start_y_m, const PointBlockedFn& closed) {
  // A* from the goal cells to the start's cell: the same 8-connected distance as Compute's
  // Dijkstra, ordered by distance + the octile distance to the start (consistent: it is the
  // distance on the empty grid), so that it settles the cells towards the start only.
  int sc = 0, sr = 0;
  if (!field.frame().WorldToCell(start_x_m, start_y_m, &sc, &sr)) return 0.0;
  const int w = field.width(), h = field.height();
  const uint32_t start = static_cast<uint32_t>(sr) * w + sc;
  const auto to_start = [&](uint32_t i) {
    const uint32_t dc = std::abs(static_cast<int>(i % w) - sc);
    const uint32_t dr = std::abs(static_cast<int>(i / w) - sr);
    return kStraightUnits * (std::max(dc, dr) - std::min(dc, dr)) +
           kDiagonalUnits * std::min(dc, dr);
  };
  OpenCells open(field, radius_m, closed);
  std::vector<uint32_t> g(static_cast<size_t>(w) * h, kUnreachedUnits);
  const std::vector<uint32_t> seeds = GoalCells(field, goal_x_m, goal_y_m, tolerance_m, open);
  if (seeds.empty()) return std::numeric_limits<double>::infinity();
  uint32_t f = kUnreachedUnits, f_max = 0;
  for (const uint32_t i : seeds) {
    f = std::min(f, to_start(i));
    f_max = std::max(f_max, to_start(i));
  }
  // Buckets by f = g + to_start: queued values lie within the seeds' spread plus twice the
  // longest move (a move raises f by at most twice its length) of the bucket being read.
  std::vector<std::vector<uint32_t>> ring(f_max - f + 2 * kDiagonalUnits + 1);
  for (const uint32_t i : seeds) {
    g[i] = 0;
    ring[to_start(i) % ring.size()].push_back(i);
  }
  size_t queued = seeds.size();
  for (size_t settled = 0; queued > 0; ++f) {
    std::vector<uint32_t>& bucket = ring[f % ring.size()];
    for (size_t k = 0; k < bucket.size(); ++k) {  // moves that keep f append to this bucket
      const uint32_t i = bucket[k];
      if (g[i] + to_start(i) != f) continue;  // reached cheaper since
      if (i == start) return UnitsToBoundM(g[i], field.resolution_m());
      // Past the cap, f is a lower bound on the start's distance (to_start(start) = 0).
      if (++settled >= kMaxSettledCells) return UnitsToBoundM(f, field.resolution_m());
      const int col = static_cast<int>(i % w), row = static_cast<int>(i / w);
      for (int m = 0; m < 8; ++m) {
        const int nc = col + kDc[m], nr = row + kDr[m];
        if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
        const uint32_t j = static_cast<uint32_t>(nr) * w + nc;
        const uint32_t nd = g[i] + kLen[m];
        if (nd >= g[j] || !open(j)) continue;
        g[j] = nd;
        ring[(nd + to_start(j)) % ring.size()].push_back(j);
        ++queued;
      }
    }
    queued -= bucket.size();
    bucket.clear();
  }
  return std::numeric_limits<double>::infinity();  // the start's cell is out of reach
}

double CostToGo::LowerBoundM(double x_m, double y_m) const {
  int col = 0, row = 0;
  if (empty() || !frame_.WorldToCell(x_m, y_m, &col, &row)) return 0.0;
  uint32_t d = distance_units_[static_cast<size_t>(row) * frame_.width() + col];
  d = std::min(d, frontier_units_);  // beyond the frontier a cell's value is not final
  return UnitsToBoundM(d, frame_.resolution_m());
}

}  // namespace lcplan::map
