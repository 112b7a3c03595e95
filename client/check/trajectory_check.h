// An independent check of a returned trajectory: it shares no code with the planning core (no
// core/dynamics, core/map or core/plan). It re-propagates every control with its own integrator
// (RK4 at a fine step, wheel speeds in closed form with saturation) and measures, at every fine
// step, the exact Euclidean distance from the disc's centre to the nearest blocked cell, each
// blocked cell a full square and everything outside the map blocked.
//
// Robots (differential drive, track L): first order, state (x, y, theta), control (v_l, v_r);
// second order, state (x, y, theta, v_l, v_r), control (a_l, a_r), wheel speeds clamped to
// +-wheel_speed_max_mps. v = (v_l + v_r) / 2, omega = (v_r - v_l) / L.
//
// Between two fine samples the centre moves at most wheel_speed_max_mps * fine_step_s, so the true
// minimum clearance is at most half that below the smallest sampled one (0.35 mm by default).
//
// Request obstacles (discs, polygons; static, constant velocity or a timed path) and the occupancy
// patch are checked in space and time with the checker's own geometry (CheckPlan), and so are the
// requested start and goal.
//
// Thread-safety: pure functions of their arguments.
#ifndef LCPLAN_CLIENT_CHECK_TRAJECTORY_CHECK_H_
#define LCPLAN_CLIENT_CHECK_TRAJECTORY_CHECK_H_

#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lcplan::check {

// An occupancy grid: row 0 at the BOTTOM, cell (col, row) covers [ox + col * res, ox + (col + 1) *
// res) x [oy + row * res, oy + (row + 1) * res) with (ox, oy) = (origin_x_m, origin_y_m); blocked
// has width * height bytes, row-major, nonzero = blocked.
struct Grid {
  int width = 0;
  int height = 0;
  double resolution_m = 0.1;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  std::vector<std::uint8_t> blocked;
};

// Parses MovingAI .map text ("type", "height H", "width W", "map", H rows; '.', 'G', 'S' free,
// anything else blocked; the LAST text row is row 0). False with *error naming the line.
bool ParseMovingAiGrid(std::string_view text, double resolution_m, Grid* grid, std::string* error);

// Reads a ROS map_server map: its YAML ("key: value" lines: image, resolution, origin [x, y, 0],
// negate, occupied_thresh, free_thresh; mode, if given, trinary or scale) and the PGM it names
// (P5 or P2, maxval <= 255; relative to the YAML's directory). A pixel v (scaled to 0..255,
// 255 - v with negate) is free iff (255 - v) / 255 < free_thresh; the image's top row is the
// grid's last. PNG images are not read (this reader stays standard library only). False with
// *error.
bool LoadRosMapGrid(const std::string& yaml_path, Grid* grid, std::string* error);

enum class System { kFirstOrder, kSecondOrder };

struct RobotModel {
  System system = System::kFirstOrder;
  double track_m = 0.6;
  double wheel_speed_max_mps = 0.7;  // first order: control bound; second order: the speed clamp
  double accel_max_mps2 = 0.2;       // second order: control bound
  double radius_m = 0.3;
};

// One trajectory as the wire carries it: states[i] -> controls[i] for durations_s[i] ->
// states[i+1].
struct Trajectory {
  std::vector<std::vector<double>> states;
  std::vector<std::vector<double>> controls;
  std::vector<double> durations_s;
  double step_s = 0.1;
};

struct CheckOptions {
  double fine_step_s = 0.001;  // the checker's integration and sampling step, seconds
  // Largest accepted difference between a re-propagated state and the returned one: metres for
  // x and y, radians for theta (wrapped), m/s for wheel speeds. The checker chains its own states
  // over the whole trajectory, so the two integrators' differences add up: first order (closed
  // form) agrees to ~1e-10, second order (RK4 at 0.1 s in the server) drifts by up to ~1e-6 over
  // a few hundred segments (1.03e-6 seen once in 216 second-order runs of quick.yaml).
  double state_tolerance = 1e-5;
  // Clearance may be this much below radius_m (covers the sampling gap above), metres.
  double clearance_eps_m = 1e-3;
  // When > 0, CheckResult::polyline gets the centre every this many fine steps (for drawing).
  int polyline_every = 0;
};

enum class Verdict {
  kValid,
  kMalformed,          // sizes inconsistent, wrong state/control dimension, non-finite values
  kControlOutOfRange,  // |control| above the robot's bound, or a duration not a whole step
  kStateMismatch,      // a returned state is not where the controls lead
  kCollision,          // map (or patch) clearance below radius_m - clearance_eps_m somewhere
  kObstacleCollision,  // a request obstacle nearer than radius_m + safety margin - clearance_eps_m
  kStartMismatch,      // the first state is not the requested start
  kGoalMissed,         // the last state does not satisfy the requested goal
};

// A point in the map's world frame, metres.
struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

// One point of a timed path: time on the request's clock (t = 0 at the start state), position.
struct PathPoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

// A request obstacle (lcplan.v1.Obstacle in the checker's own types): a disc or a polygon that
// translates rigidly, never rotates.
//   kStatic    where it is given, always.
//   kVelocity  at time t the shape moved by (vx_mps * t, vy_mps * t).
//   kPath      at time t moved by p(t) - path[0], p interpolating linearly between the points
//              around t; HELD at path[0] before it and at path.back() after it.
// REQUIRES: disc radius_m > 0; a polygon has >= 3 vertices (even-odd inside); a path has >= 1
// point with strictly increasing t_s; every number finite.
struct Obstacle {
  enum class Shape { kDisc, kPolygon };
  enum class Motion { kStatic, kVelocity, kPath };
  std::string id;  // for messages (may be empty)
  Shape shape = Shape::kDisc;
  Point centre;                 // kDisc
  double radius_m = 0.0;        // kDisc
  std::vector<Point> vertices;  // kPolygon, in order
  Motion motion = Motion::kStatic;
  double vx_mps = 0.0;          // kVelocity
  double vy_mps = 0.0;          // kVelocity
  std::vector<PathPoint> path;  // kPath
};

// How far the shape has moved at time t_s (see Obstacle).
Point ObstacleOffsetAt(const Obstacle& obstacle, double t_s);

// Distance from (x_m, y_m) to the obstacle's shape at time t_s, metres: a disc's centre distance
// less its radius, a polygon's distance to its nearest edge; 0 on or inside the shape.
double ObstacleDistanceM(const Obstacle& obstacle, double t_s, double x_m, double y_m);

// The goal the plan had to reach (lcplan.v1.Goal with its defaults already applied).
struct Goal {
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 0.5;                             // > 0
  std::optional<double> theta_rad;                      // heading, only checked when set
  double heading_tolerance_rad = std::numbers::pi / 6;  // with theta_rad
  std::optional<double> wheel_speed_tolerance_mps;      // second order: |v_l|, |v_r| at the end
};

// What the request asked for besides the map; every part optional (empty: not checked).
struct Request {
  // When non-empty, states[0] must equal it (CheckOptions::state_tolerance, theta wrapped).
  std::vector<double> start;
  // When set, the last state must satisfy it (give it for exact solutions only).
  std::optional<Goal> goal;
  // Checked at every fine step at that step's time: distance to each obstacle's shape must be at
  // least radius_m + safety_margin_m - clearance_eps_m.
  std::vector<Obstacle> obstacles;
  double safety_margin_m = 0.0;
  // The request's occupancy patch as a Grid whose blocked cells are the patch's blocked ones
  // (value >= its threshold, or unknown); outside the patch is NOT blocked. Merged with the map:
  // the clearance is the smaller of the two.
  std::optional<Grid> patch;
};

struct CheckResult {
  Verdict verdict = Verdict::kValid;
  std::string detail;            // what failed, where, when (empty when valid)
  double max_state_error = 0.0;  // largest |re-propagated - returned| component
  double min_clearance_m = 0.0;  // smallest sampled clearance (capped at radius_m + 1 m)
  double duration_s = 0.0;       // sum of durations_s
  std::uint64_t samples = 0;     // positions checked
  std::vector<std::pair<double, double>> polyline;  // see CheckOptions::polyline_every
  // The first violation: its time on the request's clock (-1 when none or not tied to a time)
  // and, for kObstacleCollision, the obstacle's index in Request::obstacles (else -1) and id.
  double violation_time_s = -1.0;
  int obstacle_index = -1;
  std::string obstacle_id;
  // Smallest sampled distance from the centre to any request obstacle less the safety margin
  // (capped at radius_m + 1 m; the cap when there are none).
  double min_obstacle_clearance_m = 0.0;
};

const char* VerdictName(Verdict v);

// Exact distance from (x, y) to the nearest blocked square (outside the map counts as blocked),
// capped at cap_m. Negative never: inside a blocked cell it is 0.
double ExactClearanceM(const Grid& grid, double x_m, double y_m, double cap_m);

// Re-propagates `trajectory` from states[0], segment by segment from the checker's own state,
// compares every segment end with the returned state and samples the clearance at every fine
// step. The first failure decides the verdict; the measurements cover what was checked.
CheckResult CheckTrajectory(const Grid& grid, const RobotModel& robot, const Trajectory& trajectory,
                            const CheckOptions& options = {});

// CheckTrajectory, and the request: states[0] against request.start (before anything else), at
// every fine step (time t on the request's clock: the sum of the earlier durations plus the time
// into the segment) the patch merged with the map and each obstacle at time t, then the last
// state against request.goal. Between two fine samples the distance to an obstacle moving at up
// to s m/s changes by at most (wheel_speed_max_mps + s) * fine_step_s, so a contact deeper than
// clearance_eps_m plus half that is always found (1.1 mm for a person at 1.5 m/s). An empty
// trajectory is valid (nothing to check). The first violation in time decides the verdict.
CheckResult CheckPlan(const Grid& grid, const RobotModel& robot, const Request& request,
                      const Trajectory& trajectory, const CheckOptions& options = {});

// ExactClearanceM for a patch: outside the grid is free, not blocked.
double ExactPatchClearanceM(const Grid& patch, double x_m, double y_m, double cap_m);

}  // namespace lcplan::check

#endif  // LCPLAN_CLIENT_CHECK_TRAJECTORY_CHECK_H_
