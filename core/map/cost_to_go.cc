#include "lcplan/map/cost_to_go.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lcplan::map {
namespace {

constexpr double kHalfDiagonalCells = 0.7071067811865476;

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
  // The cells a valid disc centre can touch.
  const float min_clearance = static_cast<float>(radius_m - kHalfDiagonalCells * res);
  std::vector<uint8_t> open(cells);
  for (size_t i = 0; i < cells; ++i) {
    const float cl = field.clearance_m(i);
    open[i] = cl > 0.0f && cl >= min_clearance ? 1 : 0;
    if (open[i] != 0 && closed &&
        closed(c.frame_.CellCenterX(static_cast<int>(i % w)),
               c.frame_.CellCenterY(static_cast<int>(i / w)))) {
      open[i] = 0;
    }
  }
  c.distance_units_.assign(cells, kUnreachedUnits);
  // Dial's algorithm: a ring of buckets by distance, one more than the longest move.
  std::vector<std::vector<uint32_t>> ring(kDiagonalUnits + 1);
  size_t queued = 0;
  // Seeds: the open cells whose centre lies within the goal disc grown by half a cell diagonal.
  const double seed_m = tolerance_m + kHalfDiagonalCells * res;
  const int span = static_cast<int>(std::ceil(seed_m / res)) + 1;
  const int gc = static_cast<int>(std::floor(c.frame_.CellX(goal_x_m)));
  const int gr = static_cast<int>(std::floor(c.frame_.CellY(goal_y_m)));
  for (int row = std::max(0, gr - span); row <= std::min(h - 1, gr + span); ++row) {
    for (int col = std::max(0, gc - span); col <= std::min(w - 1, gc + span); ++col) {
      const uint32_t i = static_cast<uint32_t>(row) * w + col;
      if (open[i] == 0 || std::hypot(c.frame_.CellCenterX(col) - goal_x_m,
                                     c.frame_.CellCenterY(row) - goal_y_m) > seed_m) {
        continue;
      }
      c.distance_units_[i] = 0;
      ring[0].push_back(i);
      ++queued;
    }
  }
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static constexpr uint32_t kLen[8] = {kStraightUnits, kStraightUnits, kStraightUnits,
                                       kStraightUnits, kDiagonalUnits, kDiagonalUnits,
                                       kDiagonalUnits, kDiagonalUnits};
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
        if (open[j] == 0 || nd >= c.distance_units_[j]) continue;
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

double CostToGo::LowerBoundM(double x_m, double y_m) const {
  int col = 0, row = 0;
  if (empty() || !frame_.WorldToCell(x_m, y_m, &col, &row)) return 0.0;
  uint32_t d = distance_units_[static_cast<size_t>(row) * frame_.width() + col];
  d = std::min(d, frontier_units_);  // beyond the frontier a cell's value is not final
  if (d == kUnreachedUnits) return std::numeric_limits<double>::infinity();
  const double cells = static_cast<double>(d) / kStraightUnits;
  return std::max(0.0, (cells / kOctileStretch - kSlackCells) * frame_.resolution_m());
}

}  // namespace lcplan::map
