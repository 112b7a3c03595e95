#include "lcplan/plan/scenarios.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/plan/world_checker.h"

namespace lcplan::plan {
namespace {

using Rng = std::mt19937_64;

// A person's footprint and walking speeds (DESIGN: people 0.3 m, 1-1.5 m/s).
constexpr double kPersonRadiusM = 0.3;
constexpr double kPersonMinSpeedMps = 1.0;
constexpr double kPersonMaxSpeedMps = 1.5;
// Obstacles keep this far from the start and the goal, metres beyond the robot's radius.
constexpr double kEndpointKeepOutM = 1.0;
// Draws before an obstacle is given up.
constexpr int kMaxDraws = 50;

double Uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// The obstacle-free plan's positions every step, with their times.
struct PathSample {
  double t_s, x_m, y_m, dx, dy;  // (dx, dy): unit direction of travel there
};

std::vector<PathSample> PathSamples(const PlanWorld& world, const Trajectory& plan) {
  const std::vector<TimedState> s = SampleTrajectory(plan, world.robot, world.robot.step_s(), 1);
  std::vector<PathSample> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const TimedState& a = s[i == 0 ? 0 : i - 1];
    const TimedState& b = s[std::min(i + 1, s.size() - 1)];
    double dx = b.state.x - a.state.x, dy = b.state.y - a.state.y;
    const double n = std::hypot(dx, dy);
    if (n > 1e-9) {
      dx /= n;
      dy /= n;
    } else {
      dx = std::cos(s[i].state.theta);
      dy = std::sin(s[i].state.theta);
    }
    out.push_back({s[i].time_s, s[i].state.x, s[i].state.y, dx, dy});
  }
  return out;
}

// Distance from p along the unit direction (ux, uy) to the first blocked point of the map (for
// the robot's centre, so walls stand radius_m off), metres, at most max_m.
double RayToWallM(const WorldChecker& checker, double x, double y, double ux, double uy,
                  double max_m) {
  const double step_m = 0.05;
  for (double d = 0.0; d < max_m; d += step_m) {
    if (checker.ClearanceM(x + d * ux, y + d * uy) <= 0.0) return d;
  }
  return max_m;
}

scene::ObstacleSpec Rectangle(const PathSample& p, double along_m, double left_m, double right_m) {
  // Corners of the box [-along/2, along/2] x [-right, left] in the path's frame at p.
  const double nx = -p.dy, ny = p.dx;  // left normal
  scene::ObstacleSpec o;
  o.shape = scene::ShapeKind::kPolygon;
  const double a = 0.5 * along_m;
  for (auto [s, l] : {std::pair{-a, -right_m}, {a, -right_m}, {a, left_m}, {-a, left_m}}) {
    o.vertices.push_back({p.x_m + s * p.dx + l * nx, p.y_m + s * p.dy + l * ny});
  }
  return o;
}

// One static obstacle on the path: a box across the street from wall to wall (closing it), or a
// disc or box leaving a gap on one side.
scene::ObstacleSpec BlockingObstacle(const WorldChecker& checker, const PathSample& p, Rng& rng) {
  const double r = checker.radius_m();
  const double left = RayToWallM(checker, p.x_m, p.y_m, -p.dy, p.dx, 20.0) + r + 0.1;
  const double right = RayToWallM(checker, p.x_m, p.y_m, p.dy, -p.dx, 20.0) + r + 0.1;
  const double along = Uniform(rng, 0.6, 1.5);
  switch (rng() % 3) {
    case 0:
      return Rectangle(p, along, left, right);  // closes the street
    case 1: {                                   // from one wall to just past the path
      const bool from_left = rng() % 2 == 0;
      return from_left ? Rectangle(p, along, left, 0.3) : Rectangle(p, along, 0.3, right);
    }
    default: {
      scene::ObstacleSpec o;
      o.centre = {p.x_m, p.y_m};
      o.radius_m = Uniform(rng, 0.4, 1.2);
      return o;
    }
  }
}

// A person crossing the path at sample p, at about the time the plan is there.
scene::ObstacleSpec CrossingPerson(const PathSample& p, Rng& rng) {
  const double side = rng() % 2 == 0 ? 1.0 : -1.0;
  const double angle = std::atan2(p.dy, p.dx) + side * (M_PI / 2 + Uniform(rng, -0.5, 0.5));
  const double speed = Uniform(rng, kPersonMinSpeedMps, kPersonMaxSpeedMps);
  const double at_s = std::max(0.0, p.t_s + Uniform(rng, -1.0, 1.0));
  scene::ObstacleSpec o;
  o.motion = scene::MotionKind::kVelocity;
  o.vx_mps = speed * std::cos(angle);
  o.vy_mps = speed * std::sin(angle);
  o.centre = {p.x_m - o.vx_mps * at_s, p.y_m - o.vy_mps * at_s};
  o.radius_m = kPersonRadiusM;
  return o;
}

// True iff `o` keeps clear of the start at t = 0 and (when static) of the goal.
bool KeepsEndpointsFree(const PlanWorld& world, const Problem& problem,
                        const scene::ObstacleSpec& o) {
  scene::SceneSpec one;
  one.obstacles = {o};
  PlanWorld w = world;
  if (!SetScene(&w, one, {}).ok()) return false;
  const double keep = w.scene->robot().radius_m + kEndpointKeepOutM;
  return w.scene->ClearanceM(problem.start.x, problem.start.y, 0.0) >= keep &&
         w.scene->StaticClearanceM(problem.goal.x_m, problem.goal.y_m) >= keep;
}

template <typename MakeFn>
void AddObstacles(const PlanWorld& world, const Problem& problem,
                  const std::vector<PathSample>& path, int count, double lo, double hi, Rng& rng,
                  MakeFn make, scene::SceneSpec* spec) {
  for (int i = 0; i < count; ++i) {
    for (int draw = 0; draw < kMaxDraws; ++draw) {
      const double u = Uniform(rng, lo, hi);
      const PathSample& p = path[static_cast<std::size_t>(u * (path.size() - 1))];
      scene::ObstacleSpec o = make(p, rng);
      if (!KeepsEndpointsFree(world, problem, o)) continue;
      o.id = absl::StrCat(o.motion == scene::MotionKind::kStatic ? "block" : "person", "_",
                          spec->obstacles.size());
      spec->obstacles.push_back(std::move(o));
      break;
    }
  }
}

}  // namespace

const char* SceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::kBlocking:
      return "blocking";
    case SceneKind::kCrossing:
      return "crossing";
    case SceneKind::kBoth:
      return "both";
  }
  return "unknown";
}

absl::StatusOr<SceneKind> SceneKindFromName(std::string_view name) {
  for (SceneKind k : {SceneKind::kBlocking, SceneKind::kCrossing, SceneKind::kBoth}) {
    if (name == SceneKindName(k)) return k;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("scene kind '", std::string(name), "' is unknown (blocking, crossing, both)"));
}

absl::StatusOr<scene::SceneSpec> MakeScene(const PlanWorld& world, const Problem& problem,
                                           const Trajectory& free_plan, SceneKind kind,
                                           std::uint64_t seed) {
  if (free_plan.empty()) {
    return absl::InvalidArgumentError("free_plan: the obstacle-free plan is empty");
  }
  Rng rng(seed);
  const WorldChecker checker(world);
  const std::vector<PathSample> path = PathSamples(world, free_plan);
  scene::SceneSpec spec;
  if (kind != SceneKind::kCrossing) {
    const int blocks = 1 + static_cast<int>(rng() % 3);
    AddObstacles(
        world, problem, path, blocks, 0.25, 0.75, rng,
        [&checker](const PathSample& p, Rng& r) { return BlockingObstacle(checker, p, r); }, &spec);
  }
  if (kind != SceneKind::kBlocking) {
    const int people = 5 + static_cast<int>(rng() % 16);
    AddObstacles(
        world, problem, path, people, 0.1, 0.9, rng,
        [](const PathSample& p, Rng& r) { return CrossingPerson(p, r); }, &spec);
  }
  return spec;
}

}  // namespace lcplan::plan
