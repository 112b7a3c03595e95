// Exact Euclidean distance transform of a GridMap (Meijster et al. 2000, linear in cells) and its
// feature transform (the nearest obstacle cell of every cell).
//
// Obstacle model (used by every clearance in lcplan): each blocked cell is its full square, and
// everything outside the map is blocked. So, for a point p,
//     clearance(p) = Euclidean distance from p to the nearest blocked or outside square,
// which is 1-Lipschitz. The field stores clearance at every free cell's centre (0 in blocked
// cells), in metres: exact wherever the nearest obstacle centre is within 32 cells (found among the
// squares whose centres lie within (sqrt(2) - 1) / 2 cells of the nearest centre, which must hold
// the nearest square), and the safe lower bound (centre distance - sqrt(2) / 2 cells) farther out.
// The feature transform keeps the nearest blocked/outside cell CENTRE (exact squared centre
// distance in cells, an integer), which the medial axis uses.
//
// Thread-safety: immutable after construction; share freely.
#ifndef LCPLAN_MAP_DISTANCE_FIELD_H_
#define LCPLAN_MAP_DISTANCE_FIELD_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/map/grid_map.h"

namespace lcplan::map {

// A cell position that may lie on the blocked ring outside the map: col in [-1, width],
// row in [-1, height].
struct Cell {
  int col = 0;
  int row = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

class DistanceField {
 public:
  DistanceField() = default;

  // Exact EDT + feature transform of `map`. O(cells) time and memory.
  static DistanceField Compute(const GridMap& map);
  // A field without feature transform from stored clearances (a loaded bundle). `clearance_m`
  // has frame.width() * frame.height() entries. Errors: kInvalidArgument on size mismatch or a
  // negative / non-finite value (message names the cell).
  static absl::StatusOr<DistanceField> FromClearance(const GridFrame& frame,
                                                     std::vector<float> clearance_m);

  // The map's frame (size, resolution, origin): world <-> cell conversions.
  const GridFrame& frame() const { return frame_; }
  int width() const { return frame_.width(); }
  int height() const { return frame_.height(); }
  double resolution_m() const { return frame_.resolution_m(); }

  // Clearance of the cell's centre, metres (0 for blocked cells). REQUIRES: in bounds.
  float clearance_m(size_t index) const { return clearance_m_[index]; }
  float clearance_m(int col, int row) const { return clearance_m_[Index(col, row)]; }
  const std::vector<float>& clearance() const { return clearance_m_; }

  // Only after Compute (has_features() true):
  bool has_features() const { return !feature_.empty(); }
  // Squared distance, in cells, from the cell's centre to its nearest blocked/outside cell centre
  // (0 for blocked cells).
  int64_t squared_distance_cells(int col, int row) const;
  // The nearest blocked or outside cell (ties broken deterministically).
  Cell nearest_obstacle(int col, int row) const;

 private:
  size_t Index(int col, int row) const { return static_cast<size_t>(row) * width() + col; }

  GridFrame frame_;
  std::vector<float> clearance_m_;
  // Nearest obstacle per cell, packed as (row + 1) * (width + 2) + (col + 1) in the padded grid.
  std::vector<uint32_t> feature_;
};

}  // namespace lcplan::map

#endif  // LCPLAN_MAP_DISTANCE_FIELD_H_
