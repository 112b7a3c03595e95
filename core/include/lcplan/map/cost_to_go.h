// A per-goal lower bound on the length of the rest of any path of a disc robot through the map:
// the obstacle-aware part of the planners' heuristic (a street around a block is longer than the
// straight line through it).
//
// The field is an 8-connected Dijkstra (Dial's bucket queue, integer move lengths) over the cells
// whose centre clearance is at least radius_m - sqrt(2)/2 * resolution (every cell a path of the
// disc centre with clearance >= radius_m can touch, since clearance is 1-Lipschitz), from every
// such cell whose centre lies within tolerance_m + sqrt(2)/2 * resolution of the goal (every cell
// where such a path can end). Diagonal moves need only their two end cells. An 8-connected path is
// at most kOctileStretch times longer than the straight pieces it follows, so
//     LowerBoundM(p) = max(0, D(cell of p) / kOctileStretch - kSlackCells * resolution)
// bounds the length of any such path from p into the goal disc from below (kSlackCells covers the
// pieces from p and from the path's end to their cell centres). Cells the Dijkstra cannot reach
// (another component, or blocked) give +infinity; points outside the map give 0 (no claim).
//
// Bounded work. The Dijkstra stops once its frontier passes kHorizonFactor times the start's
// distance plus kHorizonExtraM, or after kMaxSettledCells cells; a cell it has not settled then
// gets the frontier's distance, which Dijkstra's order makes a lower bound too. A search tree
// rarely strays farther than that, and a 16384-cell-square map costs no more than a 2048 one.
//
// Thread-safety: immutable after Compute(); share freely. Memory: 4 bytes per cell.
#ifndef LCPLAN_MAP_COST_TO_GO_H_
#define LCPLAN_MAP_COST_TO_GO_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "lcplan/map/distance_field.h"

namespace lcplan::map {

class CostToGo {
 public:
  // sec(22.5 deg) = 1 / cos(pi / 8): the longest an octile path gets relative to a straight line.
  static constexpr double kOctileStretch = 1.0823922002923938;
  static constexpr double kSlackCells = 2.0;
  // Move lengths in integer units (Dial's algorithm): a straight move is kStraightUnits, a diagonal
  // kDiagonalUnits, 41 / 29 = 1.41379 just under sqrt(2) (shorter moves keep the bound a bound).
  static constexpr uint32_t kStraightUnits = 29;
  static constexpr uint32_t kDiagonalUnits = 41;
  static constexpr uint32_t kUnreachedUnits = 0xffffffffu;
  static constexpr float kHorizonFactor = 2.0f;
  static constexpr double kHorizonExtraM = 10.0;
  static constexpr size_t kMaxSettledCells = size_t{1} << 22;

  // True for a point that is blocked besides the field's map (a request's static obstacles).
  using PointBlockedFn = std::function<bool(double x_m, double y_m)>;

  CostToGo() = default;
  // The field for a disc of radius_m that must end within tolerance_m of the goal, searched out to
  // the horizon of (start_x_m, start_y_m) (see the file comment). O(cells) time; 5 bytes per cell.
  // `closed`, when set, is asked for the centre of every open cell and closes those it is true
  // for; to keep the bound a bound it must be true only where the disc's clearance from what it
  // adds is below radius_m - sqrt(2)/2 * resolution (no valid centre can touch such a cell).
  static CostToGo Compute(const DistanceField& field, double goal_x_m, double goal_y_m,
                          double tolerance_m, double radius_m, double start_x_m, double start_y_m,
                          const PointBlockedFn& closed = {});
  // LowerBoundM(start_x_m, start_y_m) of the field Compute(same arguments) makes, without the
  // rest of the field: an A* search towards the start's cell that ends there (a fraction of
  // Compute's work; with kMaxSettledCells reached first, a smaller bound). An admissible bound on
  // the length of any valid path from the start into the goal disc, metres (+infinity when none
  // exists in the map; 0 for a start outside it). O(cells) memory, 5 bytes per cell.
  static double StartLowerBoundM(const DistanceField& field, double goal_x_m, double goal_y_m,
                                 double tolerance_m, double radius_m, double start_x_m,
                                 double start_y_m, const PointBlockedFn& closed = {});
  // The slack `closed` is allowed: sqrt(2)/2 of a cell of `field`, metres.
  static double ClosedSlackM(const DistanceField& field);

  // See the file comment. Metres.
  double LowerBoundM(double x_m, double y_m) const;
  // False for a default-constructed field (LowerBoundM is then 0 everywhere).
  bool empty() const { return distance_units_.empty(); }

 private:
  GridFrame frame_;
  // 8-connected distance to the goal cells, units; kUnreachedUnits where not reached.
  std::vector<uint32_t> distance_units_;
  uint32_t frontier_units_ = 0;  // where the search stopped (kUnreachedUnits: it ran out of cells)
};

}  // namespace lcplan::map

#endif  // LCPLAN_MAP_COST_TO_GO_H_
