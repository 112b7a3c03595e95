// The robot's free space {cells whose centre clearance >= radius_m}: its connected components and
// grid shortest paths through it (the geometric lower bound for problem generators and reports).
//
// Connectivity is 4-neighbour (two free cells touching only at a corner are not connected), the
// same set the 16-connected shortest path can move through (each move's straight segment between
// cell centres only crosses free cells).
// Thread-safety: immutable after construction; const methods are safe from any number of threads.
#ifndef LCPLAN_MAP_FREE_SPACE_H_
#define LCPLAN_MAP_FREE_SPACE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/map/distance_field.h"

namespace lcplan::map {

class FreeSpace {
 public:
  FreeSpace() = default;
  // Labels the components of {clearance >= radius_m}. O(cells).
  static FreeSpace Compute(const DistanceField& field, double radius_m);

  static constexpr int32_t kNotFree = -1;
  int width() const { return width_; }
  int height() const { return height_; }
  double radius_m() const { return radius_m_; }
  double resolution_m() const { return resolution_m_; }
  int component_count() const { return component_count_; }
  // Cells of each component, indexed by label.
  const std::vector<int64_t>& component_sizes() const { return component_sizes_; }
  // Label of a cell in [0, component_count), or kNotFree (also outside the map).
  int32_t Label(int col, int row) const;
  // Label of the cell containing the point (kNotFree outside the map or not free).
  int32_t LabelAt(double x_m, double y_m) const;
  bool SameComponent(double ax_m, double ay_m, double bx_m, double by_m) const;

  // Length, metres, of the shortest 16-connected grid path between the centres of the cells of a
  // and b (plus the straight pieces from a and b to those centres) through free cells. It is within
  // 2.7 % above the shortest continuous path through the free cells, so
  // kGridPathLowerBoundFactor * length is a lower bound on any valid path's length (and
  // / max speed, on any trajectory's duration). Errors: kInvalidArgument (a or b not free, naming
  // which), kNotFound (different components). A* with the Euclidean heuristic; O(cells log cells).
  absl::StatusOr<double> ShortestPathLengthM(double ax_m, double ay_m, double bx_m,
                                             double by_m) const;
  static constexpr double kGridPathLowerBoundFactor = 0.973;

 private:
  GridFrame frame_;
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.0;
  double radius_m_ = 0.0;
  int component_count_ = 0;
  std::vector<int32_t> labels_;
  std::vector<int64_t> component_sizes_;
};

// The bottleneck clearance between two points: the largest c such that a 4-connected chain of
// cells whose centre clearance is >= c joins the cell of a to the cell of b (the narrowest point
// of the widest path), metres. A chain at c >= radius + resolution_m / 2 is a path every point of
// which a disc of that radius clears (each point is within half a cell of a chain centre).
// Errors: kInvalidArgument when a or b lies outside the map or in a blocked cell (naming which).
// O(cells log cells).
absl::StatusOr<double> BottleneckClearanceM(const DistanceField& field, double ax_m, double ay_m,
                                            double bx_m, double by_m);

}  // namespace lcplan::map

#endif  // LCPLAN_MAP_FREE_SPACE_H_
