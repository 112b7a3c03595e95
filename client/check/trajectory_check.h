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
// Thread-safety: pure functions of their arguments.
#ifndef LCPLAN_CLIENT_CHECK_TRAJECTORY_CHECK_H_
#define LCPLAN_CLIENT_CHECK_TRAJECTORY_CHECK_H_

#include <cstdint>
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
  kCollision,          // clearance below radius_m - clearance_eps_m somewhere
};

struct CheckResult {
  Verdict verdict = Verdict::kValid;
  std::string detail;            // what failed, where (empty when valid)
  double max_state_error = 0.0;  // largest |re-propagated - returned| component
  double min_clearance_m = 0.0;  // smallest sampled clearance (capped at radius_m + 1 m)
  double duration_s = 0.0;       // sum of durations_s
  std::uint64_t samples = 0;     // positions checked
  std::vector<std::pair<double, double>> polyline;  // see CheckOptions::polyline_every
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

}  // namespace lcplan::check

#endif  // LCPLAN_CLIENT_CHECK_TRAJECTORY_CHECK_H_
