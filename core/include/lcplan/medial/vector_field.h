// The medial-axis expansion's vector fields (DESIGN.md §4; paper "Medial Axis Expansion"):
//   U_rep(x)  unit vector away from x's nearest obstacle (stored per cell, read at x's cell);
//   U_att(x)  per goal: unit vector from x towards the medial-axis point T(x) that x sees along a
//             straight line with clearance (every cell the segment passes has clearance >= radius)
//             and that minimises cost_to_go(T) + |x - T|; the goal itself is a candidate (cost 0)
//             when x sees it and lies within the search or goal-link radius. cost_to_go = Dijkstra
//             over the medial graph from the goal, which joins the graph through every node it sees
//             within goal_link_radius_m (then widening).
//   U_int(x) = normalise(w * U_rep(x) + (1 - w) * U_att(x)).
// Waypoint(s): from s march along U_int(s) in steps of one cell until the reach length, the
// medial axis (entered from off the axis), the goal, or the last valid point before an obstacle;
// that point is s'; the heading is the direction of U_int(s') (s' -> s''), falling back to s -> s'.
//
// Vectors are computed on request, never for the whole map. The only per-goal preparation is the
// Dijkstra (AttractiveField); VectorFields caches the most recent goals (LRU).
//
// Thread-safety: VectorFields and AttractiveField are immutable except the mutex-guarded goal
// cache: every method may be called from any number of threads at once. Lifetime: both keep
// pointers to the GridMap, DistanceField and MedialGraph they were built from (the Bundle owns all
// of them); an AttractiveField must not outlive its VectorFields / Bundle.
#ifndef LCPLAN_MEDIAL_VECTOR_FIELD_H_
#define LCPLAN_MEDIAL_VECTOR_FIELD_H_

#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/map/distance_field.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/medial/medial_axis.h"
#include "lcplan/sync/mutex.h"

namespace lcplan::medial {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

// U_rep per cell: unit vector from the nearest obstacle cell centre towards the cell centre;
// (0, 0) in blocked cells.
struct RepulsiveField {
  std::vector<float> x;
  std::vector<float> y;
};
// REQUIRES: field.has_features().
RepulsiveField ComputeRepulsiveField(const map::DistanceField& field);

struct VectorFieldOptions {
  // Weight of U_rep in U_int, in [0, 1]. Default from the experiment lcplan-bench-ma-weight
  // (bench/map/README.md): rolling out the expansion alone on the three _1_512 maps, success,
  // path length and collision-free moves all get worse as w grows (w 0: 100 % reached, 1.08 x the
  // shortest path, 96 % free moves; w 0.1: 100 %, 1.16 x, 91 %; w 0.3: 84 %, 1.63 x, 84 %),
  // because U_att already aims along clearance-checked sight lines at the medial axis. Callers
  // may still pass their own w to Integrated() / Waypoint().
  double w = 0.0;
  // The goal joins the graph through the nodes it sees within this radius, metres (doubling up to
  // max_search_radius_m until at least one is seen).
  double goal_link_radius_m = 8.0;
  // A query looks for visible medial points within this radius first, metres, doubling up to
  // max_search_radius_m when none is visible.
  double search_radius_m = 4.0;
  double max_search_radius_m = 64.0;
  // Goals whose attractive fields are kept (LRU).
  int cache_goals = 16;
};

enum class WaypointStop {
  kReach,        // the march reached reach_m
  kMedialAxis,   // the march met the medial axis
  kGoal,         // the march came within one cell of the goal: s' is the goal
  kObstacle,     // the next step would have left the free space: s' is the last valid point
  kNoDirection,  // U_int vanished (at the goal, or nothing visible): s' = s
};

struct MedialWaypoint {
  double x_m = 0.0;  // s'
  double y_m = 0.0;
  double heading_rad = 0.0;  // direction s' -> s''
  double distance_m = 0.0;   // |s' - s|
  WaypointStop stop = WaypointStop::kNoDirection;
};

class VectorFields;

// Obstacles the map does not have (a request's): true iff the robot's centre may not be at
// (x, y) for ever. Must be thread-safe.
using PointBlockedFn = std::function<bool(double x_m, double y_m)>;

// The attractive field of one goal. Immutable; thread-safe.
class AttractiveField {
 public:
  double goal_x_m() const { return goal_x_m_; }
  double goal_y_m() const { return goal_y_m_; }
  // Cost-to-go of each medial node, metres along the graph (+infinity if the goal's component of
  // the graph does not reach it).
  const std::vector<float>& node_cost_m() const { return cost_m_; }
  // Number of medial nodes the goal sees (its links into the graph).
  int goal_links() const { return goal_links_; }

  // The point T(x) that U_att(x) aims at.
  struct Target {
    bool found = false;    // false: nothing visible within max_search_radius_m
    bool is_goal = false;  // T is the goal itself
    int32_t node = -1;     // medial node id when !is_goal
    double x_m = 0.0;
    double y_m = 0.0;
    double cost_m = 0.0;  // cost_to_go(T) + |x - T|
  };
  Target FindTarget(double x_m, double y_m) const;
  // U_att(x): unit vector towards T(x); (0, 0) if none is found or x is at T.
  Vec2 Attractive(double x_m, double y_m) const;
  // U_int(x) with weight w of U_rep (w in [0, 1]); (0, 0) if both vanish or cancel.
  Vec2 Integrated(double x_m, double y_m, double w) const;
  // The online query of the lc_ma expansion (rule in the file comment). reach_m: how far the
  // robot can get in the controller's t_max (e.g. max speed * t_max). Uses options().w.
  MedialWaypoint Waypoint(const dynamics::State& s, double reach_m) const;
  MedialWaypoint Waypoint(const dynamics::State& s, double reach_m, double w) const;

 private:
  friend class VectorFields;
  AttractiveField(const VectorFields* fields, double gx, double gy);

  // True iff the cell of (x, y) is free for the robot: the map's clearance and blocked_.
  bool CellFree(double x_m, double y_m) const;

  const VectorFields* fields_;
  double goal_x_m_;
  double goal_y_m_;
  // Extra obstacles (empty: none): nodes where they block are unreachable, and sight lines and
  // the waypoint march stop at them.
  PointBlockedFn blocked_;
  std::vector<float> cost_m_;
  int goal_links_ = 0;
  // Radius within which the goal linked into the graph, metres.
  double link_radius_m_ = 0.0;
};

class VectorFields {
 public:
  // Keeps pointers to map, field, graph and repulsive (they must outlive this object).
  VectorFields(const map::GridMap& map, const map::DistanceField& field, const MedialGraph& graph,
               const RepulsiveField& repulsive, const VectorFieldOptions& options);
  VectorFields(const VectorFields&) = delete;
  VectorFields& operator=(const VectorFields&) = delete;

  const VectorFieldOptions& options() const { return options_; }
  double radius_m() const { return graph_->options().radius_m; }
  const map::GridMap& map() const { return *map_; }
  const map::DistanceField& distance_field() const { return *field_; }
  const MedialGraph& graph() const { return *graph_; }

  // U_rep at the cell containing x; (0, 0) outside the map or in blocked cells.
  Vec2 Repulsive(double x_m, double y_m) const;

  // The attractive field of a goal, from the cache or computed now (one Dijkstra; the cache lock
  // is not held while computing). Errors: kInvalidArgument when the goal is outside the map or
  // its cell's clearance is below radius_m (message gives the goal and its clearance).
  absl::StatusOr<std::shared_ptr<const AttractiveField>> ForGoal(double goal_x_m,
                                                                 double goal_y_m) const;
  // The same among extra obstacles (a request's): computed now, never cached; the cached field
  // when `blocked` is empty. The field keeps `blocked` (and what it captures).
  absl::StatusOr<std::shared_ptr<const AttractiveField>> ForGoal(double goal_x_m, double goal_y_m,
                                                                 PointBlockedFn blocked) const;

  // True iff every cell the segment a-b passes through has clearance >= radius_m and both ends
  // lie inside the map. Where the segment runs exactly through a cell corner, one of the two
  // cells it only touches there must be clear too (the 4-connected rule of map::FreeSpace).
  bool LineOfSight(double ax_m, double ay_m, double bx_m, double by_m) const;
  // The same, where a cell whose centre `blocked` blocks is not clear either (null: none).
  bool LineOfSight(double ax_m, double ay_m, double bx_m, double by_m,
                   const PointBlockedFn* blocked) const;

  // Medial node ids whose cell centre lies within radius_m of (x, y) (bucket lookup).
  void NodesNear(double x_m, double y_m, double radius_m, std::vector<uint32_t>* out) const;

 private:
  friend class AttractiveField;
  // ForGoal's errors: the goal outside the map or its cell's clearance below radius_m.
  absl::Status CheckGoal(double goal_x_m, double goal_y_m) const;
  std::shared_ptr<const AttractiveField> Compute(double gx, double gy,
                                                 PointBlockedFn blocked) const;
  // Calls fn(node id, squared distance m^2) for the nodes within radius_m (defined in the .cc).
  template <typename Fn>
  void ForEachNodeNear(double x_m, double y_m, double radius_m, Fn&& fn) const;

  const map::GridMap* map_;
  const map::DistanceField* field_;
  const MedialGraph* graph_;
  const RepulsiveField* repulsive_;
  VectorFieldOptions options_;
  // Spatial buckets of medial nodes: bucket_cells_ x bucket_cells_ cells each, CSR layout.
  int bucket_cells_ = 16;
  int buckets_x_ = 0;
  int buckets_y_ = 0;
  std::vector<uint32_t> bucket_offsets_;
  std::vector<uint32_t> bucket_nodes_;

  mutable sync::Mutex cache_mu_;
  // Most recent first: ((goal x, goal y), field).
  mutable std::list<std::pair<std::pair<double, double>, std::shared_ptr<const AttractiveField>>>
      cache_ GUARDED_BY(cache_mu_);
};

}  // namespace lcplan::medial

#endif  // LCPLAN_MEDIAL_VECTOR_FIELD_H_
