// The independent checker's space-time checks (client/check/trajectory_check.h CheckPlan): the
// request's obstacles against a brute force at a 20x finer time step with its own geometry
// (winding numbers, perpendicular feet, closed-form first-order motion), moving people, safety
// margins, the occupancy patch, and the requested start and goal.
#include <cmath>
#include <numbers>
#include <random>

#include "client/check/trajectory_check.h"
#include "gtest/gtest.h"

namespace lcplan::check {
namespace {

// A 30 m x 30 m open grid (the border 15 m away from everything below).
Grid Open() {
  Grid g;
  g.width = g.height = 300;
  g.resolution_m = 0.1;
  g.blocked.assign(300 * 300, 0);
  return g;
}

// First order, closed form: the pose after t seconds of wheel speeds (vl, vr) from (x, y, th).
std::vector<double> FirstOrderAt(const std::vector<double>& s, double vl, double vr, double t) {
  const double v = 0.5 * (vl + vr), w = (vr - vl) / 0.6;
  if (std::abs(w) < 1e-12)
    return {s[0] + v * t * std::cos(s[2]), s[1] + v * t * std::sin(s[2]), s[2]};
  return {s[0] + v / w * (std::sin(s[2] + w * t) - std::sin(s[2])),
          s[1] - v / w * (std::cos(s[2] + w * t) - std::cos(s[2])), s[2] + w * t};
}

// A first-order trajectory through the given (vl, vr, duration) segments.
Trajectory Drive(std::vector<double> start, const std::vector<std::array<double, 3>>& segments) {
  Trajectory t;
  t.states.push_back(start);
  for (const auto& [vl, vr, d] : segments) {
    t.states.push_back(FirstOrderAt(t.states.back(), vl, vr, d));
    t.controls.push_back({vl, vr});
    t.durations_s.push_back(d);
  }
  return t;
}

// The robot's centre at time t along `traj` (closed form).
std::pair<double, double> RobotAt(const Trajectory& traj, double t) {
  for (size_t i = 0; i < traj.controls.size(); ++i) {
    if (t <= traj.durations_s[i] || i + 1 == traj.controls.size()) {
      const std::vector<double> s =
          FirstOrderAt(traj.states[i], traj.controls[i][0], traj.controls[i][1],
                       std::min(t, traj.durations_s[i]));
      return {s[0], s[1]};
    }
    t -= traj.durations_s[i];
  }
  return {traj.states[0][0], traj.states[0][1]};
}

// --- brute force geometry: its own code, not the checker's -------------------------------------

// The obstacle's shape position at t by walking the path point by point.
std::pair<double, double> BruteOffset(const Obstacle& o, double t) {
  if (o.motion == Obstacle::Motion::kVelocity) return {o.vx_mps * t, o.vy_mps * t};
  if (o.motion == Obstacle::Motion::kStatic) return {0, 0};
  double x = o.path.back().x_m, y = o.path.back().y_m;
  if (t <= o.path.front().t_s) {
    x = o.path.front().x_m;
    y = o.path.front().y_m;
  }
  for (size_t i = 1; i < o.path.size(); ++i) {
    const PathPoint &a = o.path[i - 1], &b = o.path[i];
    if (a.t_s <= t && t <= b.t_s) {
      const double u = (t - a.t_s) / (b.t_s - a.t_s);
      x = (1 - u) * a.x_m + u * b.x_m;
      y = (1 - u) * a.y_m + u * b.y_m;
      break;
    }
  }
  return {x - o.path.front().x_m, y - o.path.front().y_m};
}

// Winding number of the polygon around (x, y): nonzero inside (for simple polygons).
double WindingAngle(const std::vector<Point>& v, double x, double y) {
  double total = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Point& a = v[i];
    const Point& b = v[(i + 1) % v.size()];
    total += std::atan2((a.x_m - x) * (b.y_m - y) - (a.y_m - y) * (b.x_m - x),
                        (a.x_m - x) * (b.x_m - x) + (a.y_m - y) * (b.y_m - y));
  }
  return total;
}

double BruteDistance(const Obstacle& o, double t, double x, double y) {
  const auto [dx, dy] = BruteOffset(o, t);
  x -= dx;
  y -= dy;
  if (o.shape == Obstacle::Shape::kDisc) {
    return std::max(0.0, std::sqrt((x - o.centre.x_m) * (x - o.centre.x_m) +
                                   (y - o.centre.y_m) * (y - o.centre.y_m)) -
                             o.radius_m);
  }
  if (std::abs(WindingAngle(o.vertices, x, y)) > std::numbers::pi) return 0.0;
  double best = 1e9;
  for (size_t i = 0; i < o.vertices.size(); ++i) {
    // The foot of the perpendicular when it falls on the edge, else the nearer end.
    const Point& a = o.vertices[i];
    const Point& b = o.vertices[(i + 1) % o.vertices.size()];
    const double len = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const double along = ((x - a.x_m) * (b.x_m - a.x_m) + (y - a.y_m) * (b.y_m - a.y_m)) / len;
    if (along > 0 && along < len) {
      best = std::min(
          best, std::abs((b.x_m - a.x_m) * (a.y_m - y) - (a.x_m - x) * (b.y_m - a.y_m)) / len);
    }
    best = std::min({best, std::hypot(a.x_m - x, a.y_m - y), std::hypot(b.x_m - x, b.y_m - y)});
  }
  return best;
}

TEST(ObstacleGeometry, DiscAndConcavePolygonDistances) {
  Obstacle disc;
  disc.centre = {2, 3};
  disc.radius_m = 0.5;
  EXPECT_NEAR(ObstacleDistanceM(disc, 0, 5, 7), 4.5, 1e-12);
  EXPECT_EQ(ObstacleDistanceM(disc, 0, 2.1, 3), 0.0);
  // An L: the square [0, 2]^2 without [1, 2]^2.
  Obstacle l;
  l.shape = Obstacle::Shape::kPolygon;
  l.vertices = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_EQ(ObstacleDistanceM(l, 0, 0.5, 1.5), 0.0);           // inside
  EXPECT_EQ(ObstacleDistanceM(l, 0, 1.0, 0.0), 0.0);           // on the boundary
  EXPECT_NEAR(ObstacleDistanceM(l, 0, 1.5, 1.5), 0.5, 1e-12);  // in the notch: outside
  EXPECT_NEAR(ObstacleDistanceM(l, 0, 3.0, 2.0), std::hypot(1.0, 1.0), 1e-12);
  // Moving: a constant velocity carries the shape, a path is held at its ends.
  l.motion = Obstacle::Motion::kVelocity;
  l.vx_mps = 1.0;
  EXPECT_EQ(ObstacleDistanceM(l, 2.0, 2.5, 1.5), 0.0);
  disc.motion = Obstacle::Motion::kPath;
  disc.path = {{1.0, 2, 3}, {3.0, 6, 3}};
  EXPECT_NEAR(ObstacleDistanceM(disc, -1.0, 2, 5), 1.5, 1e-12);
  EXPECT_NEAR(ObstacleDistanceM(disc, 2.0, 4, 5), 1.5, 1e-12);
  EXPECT_NEAR(ObstacleDistanceM(disc, 50.0, 6, 5), 1.5, 1e-12);
}

// A random obstacle near (cx, cy): disc or star-shaped polygon; static, velocity or timed path.
Obstacle RandomObstacle(std::mt19937_64* rng, double cx, double cy) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Obstacle o;
  const double ox = cx + (u(*rng) - 0.5) * 6, oy = cy + (u(*rng) - 0.5) * 6;
  if (u(*rng) < 0.5) {
    o.centre = {ox, oy};
    o.radius_m = 0.1 + 0.6 * u(*rng);
  } else {
    o.shape = Obstacle::Shape::kPolygon;
    const int n = 3 + static_cast<int>(u(*rng) * 6);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * std::numbers::pi * (k + 0.8 * u(*rng)) / n, r = 0.2 + 0.8 * u(*rng);
      o.vertices.push_back({ox + r * std::cos(a), oy + r * std::sin(a)});
    }
  }
  const double m = u(*rng);
  if (m < 0.3) return o;
  if (m < 0.65) {
    o.motion = Obstacle::Motion::kVelocity;
    o.vx_mps = (u(*rng) - 0.5) * 3;
    o.vy_mps = (u(*rng) - 0.5) * 3;
    return o;
  }
  o.motion = Obstacle::Motion::kPath;
  double t = -1 + 3 * u(*rng), x = ox, y = oy;
  const int n = 1 + static_cast<int>(u(*rng) * 5);
  for (int k = 0; k < n; ++k) {
    o.path.push_back({t, x, y});
    t += 0.3 + 2 * u(*rng);
    x += (u(*rng) - 0.5) * 3;
    y += (u(*rng) - 0.5) * 3;
  }
  return o;
}

// The brute force's smallest clearance (distance less margin) to any obstacle, and the first time
// at which it is below `below`.
struct Brute {
  double min_clearance_m = 1e9;
  double first_below_s = -1;
};

Brute BruteForce(const Trajectory& traj, const Request& req, double step_s, double below) {
  Brute b;
  double total = 0;
  for (double d : traj.durations_s) total += d;
  const int n = static_cast<int>(std::lround(total / step_s));
  for (int k = 0; k <= n; ++k) {
    const double t = k * step_s;
    const auto [x, y] = RobotAt(traj, t);
    for (const Obstacle& o : req.obstacles) {
      const double c = BruteDistance(o, t, x, y) - req.safety_margin_m;
      b.min_clearance_m = std::min(b.min_clearance_m, c);
      if (c < below && b.first_below_s < 0) b.first_below_s = t;
    }
  }
  return b;
}

TEST(CheckPlanObstacles, AgreesWithBruteForceAtATwentyTimesFinerStep) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Grid grid = Open();
  RobotModel robot;
  const CheckOptions options;  // 1 ms, eps 1 mm
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<std::array<double, 3>> segments;
    for (int s = 0; s < 3; ++s) {
      segments.push_back({(u(rng) * 2 - 0.5) * 0.7 * 0.66, (u(rng) * 2 - 0.5) * 0.7 * 0.66,
                          0.1 * (5 + static_cast<int>(u(rng) * 25))});
    }
    const Trajectory traj = Drive({15, 15, u(rng) * 6.28}, segments);
    Request req;
    req.safety_margin_m = u(rng) < 0.5 ? 0.0 : 0.2 * u(rng);
    for (int k = 0; k < 4; ++k) req.obstacles.push_back(RandomObstacle(&rng, 15, 15));
    const double contact = robot.radius_m - options.clearance_eps_m;
    const Brute brute = BruteForce(traj, req, options.fine_step_s / 20, contact);
    const CheckResult r = CheckPlan(grid, robot, req, traj, options);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": brute min clearance " +
                 std::to_string(brute.min_clearance_m) + ", checker " + r.detail);
    // The sampled minimum is never below the true one, and at most the sampling gap above it.
    if (brute.min_clearance_m < robot.radius_m + 1.0) {
      EXPECT_GE(r.min_obstacle_clearance_m, brute.min_clearance_m - 1e-4);
      EXPECT_LE(r.min_obstacle_clearance_m, brute.min_clearance_m + 3e-3);
    }
    if (brute.min_clearance_m >= robot.radius_m) {
      // Brute force accepts: so does the checker.
      EXPECT_EQ(r.verdict, Verdict::kValid);
      ++accepted;
    } else if (brute.min_clearance_m < contact - 3e-3) {
      // A real contact beyond the checker's eps and sampling gap: rejected, at a time that is a
      // violation and never before the brute force's first.
      ASSERT_EQ(r.verdict, Verdict::kObstacleCollision);
      ASSERT_GE(r.obstacle_index, 0);
      EXPECT_GE(r.violation_time_s, brute.first_below_s - 1e-9);
      const auto [x, y] = RobotAt(traj, r.violation_time_s);
      EXPECT_LT(BruteDistance(req.obstacles[r.obstacle_index], r.violation_time_s, x, y) -
                    req.safety_margin_m,
                contact + 1e-6);
      ++rejected;
    }
  }
  // The random scenes cover both answers.
  EXPECT_GE(accepted, 8);
  EXPECT_GE(rejected, 8);
}

// The robot drives east along y = 10 at 0.5 m/s for 12 s from x = 4 (at x = 7 at t = 6 s).
Trajectory EastAlongY10() { return Drive({4, 10, 0}, {{0.5, 0.5, 6.0}, {0.5, 0.5, 6.0}}); }

Obstacle Person(double x, double y) {
  Obstacle p;
  p.id = "person";
  p.centre = {x, y};
  p.radius_m = 0.3;
  return p;
}

TEST(CheckPlanObstacles, RejectsAPersonCrossingTheRobotsPathAndAcceptsOneThatWaits) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;
  req.obstacles.push_back(Person(20, 20));  // far away, index 0
  // Walking north at 1.25 m/s along x = 7, on y = 10 at t = 6 s: meets the robot there.
  Obstacle crossing = Person(7, 2.5);
  crossing.motion = Obstacle::Motion::kVelocity;
  crossing.vy_mps = 1.25;
  req.obstacles.push_back(crossing);
  CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  ASSERT_EQ(r.verdict, Verdict::kObstacleCollision) << r.detail;
  EXPECT_EQ(r.obstacle_index, 1);
  EXPECT_EQ(r.obstacle_id, "person");
  EXPECT_NE(r.detail.find("obstacle 1 (person)"), std::string::npos) << r.detail;
  // Contact (centres 0.6 m apart) first at about t = 5.4 s.
  EXPECT_GT(r.violation_time_s, 5.0);
  EXPECT_LT(r.violation_time_s, 6.0);
  // The same person, 4 s later: the robot has passed (by x = 9 at t = 10 s).
  req.obstacles[1].centre.y_m = 2.5 - 1.25 * 4;
  r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kValid) << r.detail;
  EXPECT_GT(r.min_obstacle_clearance_m, 0.3);
}

TEST(CheckPlanObstacles, TimedPathIsHeldBeforeItsFirstAndAfterItsLastPoint) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;
  // On the robot's route ahead of it, arriving only after the robot passed: but it stands at its
  // first point (x = 9.5) until t = 20 s, and the robot reaches x = 9.5 at t = 11 s.
  Obstacle early = Person(9.5, 10);
  early.motion = Obstacle::Motion::kPath;
  early.path = {{20, 9.5, 10}, {25, 9.5, 15}};
  req.obstacles.push_back(early);
  CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  ASSERT_EQ(r.verdict, Verdict::kObstacleCollision) << r.detail;
  EXPECT_NEAR(r.violation_time_s, (9.5 - 0.6 - 4) / 0.5, 0.01);
  // Ending on the route at t = 1 s and staying there.
  Obstacle late = Person(9.5, 15);
  late.motion = Obstacle::Motion::kPath;
  late.path = {{0, 9.5, 15}, {1, 9.5, 10}};
  req.obstacles = {late};
  r = CheckPlan(grid, robot, req, EastAlongY10());
  ASSERT_EQ(r.verdict, Verdict::kObstacleCollision) << r.detail;
  EXPECT_NEAR(r.violation_time_s, (9.5 - 0.6 - 4) / 0.5, 0.01);
  // Gone from the route before the robot comes: valid.
  late.path = {{0, 9.5, 10}, {1, 9.5, 15}};
  req.obstacles = {late};
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
}

TEST(CheckPlanObstacles, SafetyMarginWidensEveryObstacle) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;
  Obstacle box;
  box.shape = Obstacle::Shape::kPolygon;
  box.vertices = {{6, 10.35}, {8, 10.35}, {8, 11}, {6, 11}};  // 0.35 m from the robot's centre
  req.obstacles.push_back(box);
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
  req.safety_margin_m = 0.1;
  const CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kObstacleCollision);
  EXPECT_NEAR(r.min_obstacle_clearance_m, 0.25, 1e-9);
}

TEST(CheckPlanPatch, BlockedAndUnknownCellsAreFullSquaresOutsideIsFree) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;
  Grid patch;  // 2 m x 1 m at 0.05 m, lower-left corner at (8, 10.5): beside the route
  patch.width = 40;
  patch.height = 20;
  patch.resolution_m = 0.05;
  patch.origin_x_m = 8;
  patch.origin_y_m = 10.5;
  patch.blocked.assign(800, 0);
  req.patch = patch;
  // Valid: the route lies outside the patch (a map's outside would be blocked).
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
  // Cell (4, 0) covers [8.2, 8.25] x [10.5, 10.55]: 0.5 m from the route, still clear.
  req.patch->blocked[4] = 1;
  CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kValid) << r.detail;
  EXPECT_NEAR(r.min_clearance_m, 0.5, 1e-9);
  // Move the patch down so that the cell's square reaches 0.25 m from the route.
  req.patch->origin_y_m = 10.25;
  r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kCollision);
  EXPECT_NE(r.detail.find("occupancy patch"), std::string::npos) << r.detail;
  EXPECT_NEAR(r.min_clearance_m, 0.25, 1e-9);
  EXPECT_NEAR(r.violation_time_s, (8.2 - std::sqrt(0.3 * 0.3 - 0.25 * 0.25) - 4) / 0.5, 0.01);
}

Goal GoalAt(double x_m, double y_m, double tolerance_m) {
  Goal g;
  g.x_m = x_m;
  g.y_m = y_m;
  g.tolerance_m = tolerance_m;
  return g;
}

TEST(CheckPlanEndpoints, FirstStateMustBeTheRequestedStart) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;
  req.start = {4, 10, 0};
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
  req.start = {4, 10, 0.5};  // planned from another heading
  CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kStartMismatch);
  EXPECT_EQ(r.violation_time_s, 0.0);
  req.start = {4.001, 10, 0};
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kStartMismatch);
  req.start = {4, 10, 0, 0, 0};
  r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kStartMismatch);
  EXPECT_NE(r.detail.find("5 values"), std::string::npos) << r.detail;
}

TEST(CheckPlanEndpoints, LastStateMustSatisfyTheGoal) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;  // the trajectory ends at (10, 10), heading 0
  req.goal = GoalAt(10.3, 10.4, 0.5);
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
  req.goal->tolerance_m = 0.49;
  CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kGoalMissed);
  EXPECT_NEAR(r.violation_time_s, 12.0, 1e-9);
  req.goal->tolerance_m = 0.5;
  req.goal->theta_rad = 0.5;
  req.goal->heading_tolerance_rad = 0.6;
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
  req.goal->heading_tolerance_rad = 0.4;
  r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kGoalMissed);
  EXPECT_NE(r.detail.find("heading"), std::string::npos) << r.detail;
  // Heading is compared wrapped: 2 pi away is the same heading.
  req.goal->theta_rad = 2 * std::numbers::pi;
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kValid);
}

TEST(CheckPlanEndpoints, SecondOrderWheelSpeedTolerance) {
  const Grid grid = Open();
  RobotModel robot;
  robot.system = System::kSecondOrder;
  // From rest, both wheels at +0.2 m/s^2 for 1 s: straight, ending at 0.2 m/s, 0.1 m further.
  Trajectory t{{{5, 10, 0, 0, 0}, {5.1, 10, 0, 0.2, 0.2}}, {{0.2, 0.2}}, {1.0}, 0.1};
  Request req;
  req.goal = GoalAt(5.1, 10, 0.1);
  EXPECT_EQ(CheckPlan(grid, robot, req, t).verdict, Verdict::kValid);
  req.goal->wheel_speed_tolerance_mps = 0.25;
  EXPECT_EQ(CheckPlan(grid, robot, req, t).verdict, Verdict::kValid);
  req.goal->wheel_speed_tolerance_mps = 0.1;
  const CheckResult r = CheckPlan(grid, robot, req, t);
  EXPECT_EQ(r.verdict, Verdict::kGoalMissed);
  EXPECT_NE(r.detail.find("wheel-speed tolerance"), std::string::npos) << r.detail;
}

TEST(CheckPlanEndpoints, FirstViolationInTimeDecides) {
  const Grid grid = Open();
  const RobotModel robot;
  Request req;
  req.start = {4, 10, 0.5};                // at t = 0
  req.obstacles.push_back(Person(7, 10));  // at t ~ 4.8 s
  req.goal = GoalAt(0, 0, 0.5);            // at t = 12 s
  EXPECT_EQ(CheckPlan(grid, robot, req, EastAlongY10()).verdict, Verdict::kStartMismatch);
  req.start.clear();
  const CheckResult r = CheckPlan(grid, robot, req, EastAlongY10());
  EXPECT_EQ(r.verdict, Verdict::kObstacleCollision);
  EXPECT_NEAR(r.violation_time_s, (7 - 0.6 - 4) / 0.5, 0.01);
}

}  // namespace
}  // namespace lcplan::check
