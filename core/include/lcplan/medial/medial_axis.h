// The medial axis of the robot's free space as a graph (DESIGN.md §4, paper "Medial Axis
// Expansion": points with two or more closest obstacle points).
//
// Construction, from the exact feature transform (lcplan/map/distance_field.h):
//   1. Marking. For every pair of 4-neighbour free cells p, q whose nearest obstacle cells f(p),
//      f(q) are more than min_feature_separation_cells apart (so they are two distinct, non-
//      neighbouring closest obstacle points), the bisector of f(p) and f(q) crosses between p and
//      q; the cell of the pair nearer to that bisector is marked (both on a tie). Every marked cell
//      c then has two obstacle points within one cell of its own clearance, not neighbours.
//   2. The robot's axis: only marked cells with clearance >= radius_m are kept.
//   3. Graph: one node per kept cell; edges between 8-neighbour nodes, length = centre distance.
//      A diagonal edge is left out when the two cells already share a 4-neighbour node, or when
//      neither side cell has clearance >= radius_m (the robot could not pass: see FreeSpace).
//   4. Spur pruning (documented rule): a spur is a chain from an end node (degree 1) to the first
//      node of degree >= 3. It is removed when its length is below
//          min_spur_length_m + spur_clearance_factor * clearance(junction),
//      i.e. when it barely leaves the junction's largest empty disc: such spurs come from cell
//      staircase and obstacle corners, not from streets. One pass over the spurs of the unpruned
//      graph (not repeated), so real dead-end streets longer than that survive.
//   5. Isolated pieces with fewer than min_component_nodes nodes are dropped.
// Node ids are dense [0, node_count), in increasing cell index.
//
// Thread-safety: MedialGraph is immutable after construction; share freely.
#ifndef LCPLAN_MEDIAL_MEDIAL_AXIS_H_
#define LCPLAN_MEDIAL_MEDIAL_AXIS_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/map/distance_field.h"
#include "lcplan/map/grid_map.h"

namespace lcplan::medial {

struct MedialOptions {
  // Robot disc radius, metres: the graph keeps only points the robot's centre may occupy.
  double radius_m = 0.3;
  // Two nearest obstacle cells count as distinct when their centres are more than this far apart,
  // cells (> sqrt(2): never 8-neighbours; larger values suppress staircase noise).
  double min_feature_separation_cells = 3.0;
  // Spur rule (above), metres and a factor.
  double min_spur_length_m = 0.3;
  double spur_clearance_factor = 1.0;
  // Connected pieces of the graph with fewer nodes are dropped.
  int min_component_nodes = 5;
};

struct MedialNode {
  uint32_t cell = 0;  // row * width + col
  float x_m = 0.0f;   // cell centre, world frame
  float y_m = 0.0f;
  float clearance_m = 0.0f;
};

struct MedialEdge {
  uint32_t from = 0;
  uint32_t to = 0;
  float length_m = 0.0f;
};

class MedialGraph {
 public:
  MedialGraph() = default;

  // Builds the graph (rule above). REQUIRES: field.has_features() and sizes match `map`.
  static MedialGraph Build(const map::GridMap& map, const map::DistanceField& field,
                           const MedialOptions& options);
  // Assembles a graph from stored parts (a loaded bundle), validating everything: cell indices
  // in range, strictly increasing and not blocked, edge ends in range and distinct, lengths and
  // clearances finite and non-negative. Errors: kInvalidArgument naming the node/edge index.
  static absl::StatusOr<MedialGraph> FromParts(const map::GridMap& map,
                                               std::vector<MedialNode> nodes,
                                               std::vector<MedialEdge> edges,
                                               const MedialOptions& options);

  const MedialOptions& options() const { return options_; }
  size_t node_count() const { return nodes_.size(); }
  size_t edge_count() const { return edges_.size(); }
  const std::vector<MedialNode>& nodes() const { return nodes_; }
  const std::vector<MedialEdge>& edges() const { return edges_; }

  // Neighbours of a node: (node id, edge length) pairs. REQUIRES: node < node_count().
  struct Neighbor {
    uint32_t node;
    float length_m;
  };
  std::span<const Neighbor> Neighbors(uint32_t node) const {
    return {adjacency_.data() + offsets_[node], adjacency_.data() + offsets_[node + 1]};
  }
  // Node id at a cell, or -1. REQUIRES: index < width * height.
  int32_t NodeAtCell(size_t cell_index) const { return node_of_cell_[cell_index]; }
  bool IsMedialCell(int col, int row) const {
    return col >= 0 && row >= 0 && col < width_ && row < height_ &&
           node_of_cell_[static_cast<size_t>(row) * width_ + col] >= 0;
  }

 private:
  // Fills offsets_/adjacency_/node_of_cell_ from nodes_/edges_.
  void Index(int width, int height);

  MedialOptions options_;
  int width_ = 0;
  int height_ = 0;
  std::vector<MedialNode> nodes_;
  std::vector<MedialEdge> edges_;
  std::vector<uint32_t> offsets_;
  std::vector<Neighbor> adjacency_;
  std::vector<int32_t> node_of_cell_;
};

}  // namespace lcplan::medial

#endif  // LCPLAN_MEDIAL_MEDIAL_AXIS_H_
