#include "client/plan_check.h"

#include <fstream>
#include <numbers>
#include <sstream>

namespace lcplan::client {
namespace {

constexpr double kDefaultGoalToleranceM = 0.5;
constexpr double kDefaultHeadingToleranceRad = std::numbers::pi / 6;
constexpr int kDefaultOccupiedThreshold = 65;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

check::Goal CheckGoalOf(const v1::Goal& g) {
  check::Goal out;
  out.x_m = g.x_m();
  out.y_m = g.y_m();
  out.tolerance_m = g.tolerance_m() > 0 ? g.tolerance_m() : kDefaultGoalToleranceM;
  if (g.has_theta_rad()) out.theta_rad = g.theta_rad();
  out.heading_tolerance_rad =
      g.heading_tolerance_rad() > 0 ? g.heading_tolerance_rad() : kDefaultHeadingToleranceRad;
  if (g.has_wheel_speed_tolerance_mps()) {
    out.wheel_speed_tolerance_mps = g.wheel_speed_tolerance_mps();
  }
  return out;
}

}  // namespace

check::Trajectory CheckTrajectoryOf(const v1::Trajectory& t) {
  check::Trajectory out;
  for (const v1::State& s : t.states())
    out.states.emplace_back(s.values().begin(), s.values().end());
  for (const v1::Control& c : t.controls()) {
    out.controls.emplace_back(c.values().begin(), c.values().end());
  }
  out.durations_s.assign(t.durations_s().begin(), t.durations_s().end());
  out.step_s = t.step_s();
  return out;
}

check::Obstacle CheckObstacleOf(const v1::Obstacle& o) {
  check::Obstacle out;
  out.id = o.id();
  if (o.has_disc()) {
    out.shape = check::Obstacle::Shape::kDisc;
    out.centre = {o.disc().x_m(), o.disc().y_m()};
    out.radius_m = o.disc().radius_m();
  } else {
    out.shape = check::Obstacle::Shape::kPolygon;
    for (const v1::Point2& v : o.polygon().vertices()) out.vertices.push_back({v.x_m(), v.y_m()});
  }
  if (o.has_velocity()) {
    out.motion = check::Obstacle::Motion::kVelocity;
    out.vx_mps = o.velocity().vx_mps();
    out.vy_mps = o.velocity().vy_mps();
  } else if (o.has_path()) {
    out.motion = check::Obstacle::Motion::kPath;
    for (const v1::TimedPoint& p : o.path().points())
      out.path.push_back({p.t_s(), p.x_m(), p.y_m()});
  }
  return out;
}

std::optional<check::Grid> CheckPatchOf(const v1::OccupancyGrid& g) {
  const size_t cells = static_cast<size_t>(g.width()) * g.height();
  if (cells == 0 || g.data().size() != cells) return std::nullopt;
  const int threshold = g.occupied_threshold() > 0 ? static_cast<int>(g.occupied_threshold())
                                                   : kDefaultOccupiedThreshold;
  check::Grid out;
  out.width = static_cast<int>(g.width());
  out.height = static_cast<int>(g.height());
  out.resolution_m = g.resolution_m();
  out.origin_x_m = g.origin_x_m();
  out.origin_y_m = g.origin_y_m();
  out.blocked.resize(cells);
  for (size_t i = 0; i < cells; ++i) {
    const int v = static_cast<int8_t>(g.data()[i]);
    out.blocked[i] = (v < 0 || v > 100 || v >= threshold) ? 1 : 0;
  }
  return out;
}

check::Request CheckRequestOf(const v1::PlanRequest& request, bool with_goal) {
  check::Request out;
  out.start.assign(request.start().values().begin(), request.start().values().end());
  if (with_goal) out.goal = CheckGoalOf(request.goal());
  for (const v1::Obstacle& o : request.obstacles()) out.obstacles.push_back(CheckObstacleOf(o));
  out.safety_margin_m = request.safety_margin_m();
  if (request.has_occupancy()) out.patch = CheckPatchOf(request.occupancy());
  return out;
}

check::RobotModel CheckRobotOf(const v1::ModelInfo& m, double radius_m) {
  check::RobotModel robot;
  robot.system =
      m.system() == "second_order" ? check::System::kSecondOrder : check::System::kFirstOrder;
  robot.track_m = m.track_width_m();
  robot.wheel_speed_max_mps = m.wheel_speed_max_mps();
  if (robot.system == check::System::kSecondOrder && m.control_max_size() > 0) {
    robot.accel_max_mps2 = m.control_max(0);
  }
  robot.radius_m = radius_m;
  return robot;
}

bool LoadCheckGrid(const std::string& map_file, const v1::MapInfo& info, check::Grid* grid,
                   std::string* error) {
  if (EndsWith(map_file, ".yaml") || EndsWith(map_file, ".yml")) {
    if (!check::LoadRosMapGrid(map_file, grid, error)) return false;
  } else {
    std::ifstream in(map_file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) {
      *error = map_file + ": cannot read";
      return false;
    }
    if (!check::ParseMovingAiGrid(text.str(), info.resolution_m(), grid, error)) {
      *error = map_file + ": " + *error;
      return false;
    }
    grid->origin_x_m = info.origin_x_m();
    grid->origin_y_m = info.origin_y_m();
  }
  if (grid->width != static_cast<int>(info.width_cells()) ||
      grid->height != static_cast<int>(info.height_cells())) {
    *error = map_file + " is not the server's " + info.name() + " (its size differs)";
    return false;
  }
  return true;
}

check::CheckResult CheckAnswer(const check::Grid& grid, const v1::MapInfo& info,
                               const v1::ModelInfo& model, const v1::PlanRequest& request,
                               const v1::PlanResponse& response) {
  const double radius_m = info.radius_m() > 0 ? info.radius_m() : model.footprint_radius_m();
  const bool exact = response.outcome() == v1::OUTCOME_EXACT_SOLUTION;
  return check::CheckPlan(grid, CheckRobotOf(model, radius_m), CheckRequestOf(request, exact),
                          CheckTrajectoryOf(response.trajectory()));
}

}  // namespace lcplan::client
