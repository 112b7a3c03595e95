// What a request adds to the map for one plan: obstacles in space and time (discs and simple
// polygons, static, at a constant velocity or along a timed path) and a local occupancy patch.
// Mirrors PlanRequest.obstacles / safety_margin_m / occupancy (proto/lcplan/v1/planner.proto);
// the semantics are the proto's:
//   - Positions in the map's world frame, metres; times on the request's clock, seconds (t = 0 is
//     the start state's time; a trajectory's state after k steps is at k * step_s).
//   - A moving obstacle translates rigidly: velocity: by (vx, vy) * t for t >= 0 (held as given
//     before 0); path: by (x(t) - x_0, y(t) - y_0), linear between points, HELD at the first
//     point before it and at the last after it.
//   - safety_margin_m is added around every obstacle, not around the patch (lowered for an
//     obstacle the start is already inside the margin of: SceneSpec::start); the patch is merged
//     with the map (blocked where either blocks, unknown blocked, cells full squares).
//
// The check, for a disc robot of radius r: d_i(p, t) is the distance from p to obstacle i's shape
// at time t less the safety margin (0 inside the shape), and the patch's d(p) the distance to its
// nearest blocked square. d_i is 1-Lipschitz in p and v_i-Lipschitz in t (v_i: the obstacle's top
// speed), so along a step of dt = step_s from state a (time t) to state b (t + dt) on which the
// centre travels at most L (dynamics::StepTravelBoundM: the wheel speeds' bound for a second-order
// robot, max_speed_mps * dt for a first-order one), for every instant between
//     d_i(p(tau), tau) >= (d_i(a, t) + d_i(b, t + dt) - L - v_i * dt) / 2,
// and a step is free iff that bound is >= r for every obstacle and the patch. That also makes
// both ends free. It is conservative by at most (L + v_i * dt) / 2 (0.11 m for a person at
// 1.5 m/s next to the robot at its top speed of 0.7 m/s at 0.1 s; a robot at rest next to a
// static obstacle loses almost nothing, so it can leave a spot it braked to), and exact in the
// promise: a trajectory whose steps pass is collision-free against every obstacle at every
// instant. The planner and the trajectory validator call the same function, so they agree bit
// for bit.
//
// Many obstacles stay cheap: a uniform grid of cells over the map, one table per time slab, lists
// for each (slab, cell) the obstacles that can come within r + margin + one step of that cell
// during the slab; a step only looks at the list of its first state's slab and cell.
//
// Thread-safety: a Scene is immutable after Create(); every method is const and may run on any
// number of threads.
#ifndef LCPLAN_SCENE_SCENE_H_
#define LCPLAN_SCENE_SCENE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"

namespace lcplan::scene {

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct TimedPoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

enum class ShapeKind { kDisc, kPolygon };
enum class MotionKind { kStatic, kVelocity, kPath };

// One obstacle as the request gives it (field names as the proto's).
struct ObstacleSpec {
  std::string id;
  ShapeKind shape = ShapeKind::kDisc;
  Point centre;                 // disc
  double radius_m = 0.0;        // disc, > 0
  std::vector<Point> vertices;  // polygon: >= 3, simple
  MotionKind motion = MotionKind::kStatic;
  double vx_mps = 0.0;  // velocity
  double vy_mps = 0.0;
  std::vector<TimedPoint> path;  // path: >= 1 point, t_s strictly increasing
};

// A local occupancy grid (nav_msgs/OccupancyGrid without rotation): cell (c, r) covers
// [origin_x_m + c * resolution_m, ...) x [origin_y_m + r * resolution_m, ...), row 0 at the
// bottom, data row-major, values 0..100 or -1 (unknown).
struct OccupancySpec {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double resolution_m = 0.05;
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::vector<std::int8_t> data;
  int occupied_threshold = 0;  // 1..100; 0 = kDefaultOccupiedThreshold
};

struct SceneSpec {
  std::vector<ObstacleSpec> obstacles;
  double safety_margin_m = 0.0;
  std::optional<OccupancySpec> occupancy;
  // The plan's start position (t = 0), when known. An obstacle from which the start keeps less
  // than safety_margin_m + s (s = max_speed_mps * step_s / 2 + the obstacle's top speed * step_s,
  // room for a first step in any direction) keeps, for this plan, only what the start keeps less
  // s, at least 0 (Scene::lowered_margins): a robot inside the margin (it braked there, or the
  // obstacle appeared next to it) can still move away instead of being refused.
  std::optional<Point> start;
  bool empty() const { return obstacles.empty() && !occupancy.has_value(); }
};

// map_server's occupied_thresh 0.65, in percent.
inline constexpr int kDefaultOccupiedThreshold = 65;

// Request-size limits (the server's flags set the first and the last).
struct SceneLimits {
  int max_obstacles = 1024;
  int max_polygon_vertices = 256;
  int max_path_points = 1024;
  double max_safety_margin_m = 5.0;
  double max_obstacle_speed_mps = 50.0;                      // a velocity or a path segment
  std::int64_t max_occupancy_cells = std::int64_t{1} << 22;  // 4,194,304
};

// The map's planar extent in the world frame, metres.
struct Box {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
};

// The robot the scene is checked for.
struct RobotDisc {
  double radius_m = 0.3;       // footprint radius, > 0
  double max_speed_mps = 0.7;  // top speed of the disc's centre, > 0
  double step_s = 0.1;         // propagation step, > 0
  // Second order: the states carry wheel speeds, which bound each step's travel
  // (dynamics::StepTravelBoundM); first order: every step may travel max_speed_mps * step_s.
  dynamics::System system = dynamics::System::kFirstOrder;
};

// Why a state is not free, for messages.
struct Contact {
  int obstacle = -1;         // index into SceneSpec::obstacles; -1: the occupancy patch
  std::string id;            // the obstacle's id (may be empty)
  double clearance_m = 0.0;  // distance from the robot's centre to it, less the margin
};

// "request obstacle 3 ('car')", "request obstacle 3" without an id, or "the occupancy patch":
// how messages name a contact.
std::string ContactName(const Contact& contact);

class Scene {
 public:
  // Checks `spec` and builds its index. INVALID_ARGUMENT naming the first offending field as the
  // proto spells it ("obstacles[3].path.points[2].t_s: ...", "occupancy.data: ..."): NaN or inf
  // anywhere, a radius <= 0, a polygon with < 3 or more than the limit's vertices, zero area or
  // self-intersecting, path times not strictly increasing, a speed above the limit, more
  // obstacles or path points than the limits, a margin outside [0, max_safety_margin_m], patch
  // data size != width * height, values outside -1..100, a threshold outside 0..100, resolution
  // <= 0, a patch with more cells than the limit or wholly outside `map`.
  static absl::StatusOr<std::shared_ptr<const Scene>> Create(const SceneSpec& spec, const Box& map,
                                                             const RobotDisc& robot,
                                                             const SceneLimits& limits = {});
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const RobotDisc& robot() const { return robot_; }
  std::size_t obstacle_count() const;
  bool has_patch() const { return patch_ != nullptr; }
  // True iff some obstacle moves (its position depends on time).
  bool has_moving() const { return has_moving_; }
  // True iff something stays for ever: a static obstacle or the patch.
  bool has_static() const { return has_static_ || patch_ != nullptr; }

  // The step rule above for consecutive states, states[k] at time (start_steps + k) * step_s:
  // true iff every step is free. A single state is free iff its clearance is >= radius_m.
  bool PathFree(std::span<const dynamics::State> states, long start_steps) const;
  // The smallest clearance of a robot centre at (x, y) at time t over every obstacle and the
  // patch (metres less radius_m is what is left; +infinity when none is within reach); the
  // nearest contact into *contact when non-null. Brute force: for single queries.
  double ClearanceM(double x_m, double y_m, double t_s, Contact* contact = nullptr) const;
  // As ClearanceM over the static obstacles and the patch only (what stays for ever).
  double StaticClearanceM(double x_m, double y_m, Contact* contact = nullptr) const;
  // StaticallyFree(centre, margin_m) negated, rasterised: for the grid of width x height cells of
  // resolution_m from (x0_m, y0_m), cell (c, r) at index r * width + c is 1 iff the robot's centre
  // at the cell's centre does not keep radius_m + margin_m from a static obstacle or the patch.
  // Only the cells near them are evaluated (their boxes grown by what they can reach), so it is
  // cheap for a few obstacles on a large map. Same REQUIRES as StaticallyFree.
  std::vector<std::uint8_t> StaticMask(double x0_m, double y0_m, double resolution_m, int width,
                                       int height, double margin_m) const;
  // The obstacles whose margin SceneSpec::start lowered, each with the margin it keeps
  // (Contact::clearance_m, metres, >= 0), in obstacle order.
  const std::vector<Contact>& lowered_margins() const { return lowered_margins_; }
  // True iff the robot's centre at (x, y) keeps radius_m + margin_m from every static obstacle
  // and the patch, through the index (for per-state checks; a negative margin asks less than the
  // radius). REQUIRES: -radius_m <= margin_m <=
  // max_speed_mps * step_s.
  bool StaticallyFree(double x_m, double y_m, double margin_m) const;

  struct Body;  // one obstacle, normalised (scene.cc)
  struct Index;
  struct Patch;

 private:
  explicit Scene(RobotDisc robot);

  RobotDisc robot_;
  bool has_moving_ = false;
  bool has_static_ = false;
  std::vector<Body> bodies_;
  std::vector<Contact> lowered_margins_;
  std::unique_ptr<Index> index_;
  std::unique_ptr<Patch> patch_;
};

}  // namespace lcplan::scene

#endif  // LCPLAN_SCENE_SCENE_H_
