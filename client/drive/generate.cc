// `lcplan drive-scenarios` (command.h RunDriveScenarios): seeded benchmark scenarios.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "client/channel.h"
#include "client/drive/command.h"
#include "client/plan_check.h"
#include "client/requests.h"
#include "grpcpp/client_context.h"

namespace lcplan::client::drive {
namespace {

constexpr double kPersonRadiusM = 0.3;
constexpr double kPersonClearanceM = 0.35;  // a person's centre stays this far from buildings
constexpr double kMaxWalkM = 6.0;           // each leg of a walk at most this long
constexpr double kMinWalkM = 1.0;
constexpr double kKeepAwayFromStartM = 2.0;
constexpr int kAttemptsPerScenario = 60;

struct Context {
  const GenerateFlags& flags;
  const check::Grid& grid;
  const Robot& robot;
  std::mt19937_64 rng;
};

double Uniform(Context* c, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(c->rng);
}

bool Free(const Context& c, double x, double y, double clearance_m) {
  return check::ExactClearanceM(c.grid, x, y, clearance_m + 0.1) >= clearance_m;
}

// A random point whose clearance is at least clearance_m.
bool RandomFree(Context* c, double clearance_m, double* x, double* y) {
  const double w = c->grid.width * c->grid.resolution_m, h = c->grid.height * c->grid.resolution_m;
  for (int i = 0; i < 1000; ++i) {
    *x = c->grid.origin_x_m + Uniform(c, 0, w);
    *y = c->grid.origin_y_m + Uniform(c, 0, h);
    if (Free(*c, *x, *y, clearance_m)) return true;
  }
  return false;
}

// How far one can walk from (x, y) along (dx, dy) in free space, up to kMaxWalkM.
double FreeExtentM(const Context& c, double x, double y, double dx, double dy) {
  constexpr double kStepM = 0.2;
  double d = 0.0;
  while (d + kStepM <= kMaxWalkM &&
         Free(c, x + (d + kStepM) * dx, y + (d + kStepM) * dy, kPersonClearanceM)) {
    d += kStepM;
  }
  return d;
}

void AddPoint(v1::TimedPath* path, double t, double x, double y) {
  v1::TimedPoint* p = path->add_points();
  p->set_t_s(t);
  p->set_x_m(x);
  p->set_y_m(y);
}

// A person who reaches route point `at` when the route's robot is there (t_s), walking across
// it; a turner first walks along the street beside the route and turns there to cross (a
// constant-velocity prediction made before the turn misses the crossing). False when the street
// leaves no room or the person would stand near the start or on the goal.
bool Person(Context* c, const RobotState& at, double t_s, int index, const Scenario& sc,
            WorldObstacle* out) {
  const double speed = Uniform(c, 1.0, 1.5);
  const double side = Uniform(c, 0, 1) < 0.5 ? -1.0 : 1.0;
  const double nx = -std::sin(at.theta_rad) * side, ny = std::cos(at.theta_rad) * side;
  const double before = FreeExtentM(*c, at.x_m, at.y_m, -nx, -ny);
  const double after = FreeExtentM(*c, at.x_m, at.y_m, nx, ny);
  if (before < kMinWalkM) return false;
  const double cx = at.x_m - before * nx, cy = at.y_m - before * ny;  // the kerb it crosses from
  const bool turns = Uniform(c, 0, 1) < c->flags.turn_share;
  const double along = Uniform(c, 0, 1) < 0.5 ? -1.0 : 1.0;
  const double dx = std::cos(at.theta_rad) * along, dy = std::sin(at.theta_rad) * along;
  const double beside = turns ? FreeExtentM(*c, cx, cy, -dx, -dy) : 0.0;
  if (turns && beside < kMinWalkM) return false;
  v1::Obstacle& o = out->obstacle;
  o.set_id((turns ? "turner" : "walker") + std::to_string(index));
  const double x0 = cx - beside * dx, y0 = cy - beside * dy;
  o.mutable_disc()->set_x_m(x0);
  o.mutable_disc()->set_y_m(y0);
  o.mutable_disc()->set_radius_m(kPersonRadiusM);
  v1::TimedPath* path = o.mutable_path();
  if (turns) AddPoint(path, t_s - (before + beside) / speed, x0, y0);
  AddPoint(path, t_s - before / speed, cx, cy);
  AddPoint(path, t_s, at.x_m, at.y_m);
  if (after > 0) AddPoint(path, t_s + after / speed, at.x_m + after * nx, at.y_m + after * ny);
  const v1::TimedPoint& last = path->points(path->points_size() - 1);
  if (std::hypot(last.x_m() - sc.goal_x_m, last.y_m() - sc.goal_y_m) <
      sc.goal_tolerance_m + kPersonRadiusM + c->robot.model.radius_m) {
    return false;  // would stand on the goal for ever
  }
  // Where the person is at t = 0 (held at the first point before it): away from the start.
  double px = x0, py = y0;
  for (int i = 0; i + 1 < path->points_size(); ++i) {
    const v1::TimedPoint &a = path->points(i), &b = path->points(i + 1);
    if (a.t_s() <= 0 && b.t_s() > 0) {
      const double f = -a.t_s() / (b.t_s() - a.t_s());
      px = a.x_m() + f * (b.x_m() - a.x_m());
      py = a.y_m() + f * (b.y_m() - a.y_m());
    } else if (b.t_s() <= 0) {
      px = b.x_m();
      py = b.y_m();
    }
  }
  return std::hypot(px - sc.start[0], py - sc.start[1]) >= kKeepAwayFromStartM;
}

bool Route(v1::Planner::Stub* stub, Context* c, const Scenario& sc, uint64_t seed,
           v1::Trajectory* route, double* cost_s) {
  v1::PlanRequest req;
  req.set_map(sc.map);
  req.set_model(sc.model);
  req.set_planner(sc.planner);
  for (double v : sc.start) req.mutable_start()->add_values(v);
  req.mutable_goal()->set_x_m(sc.goal_x_m);
  req.mutable_goal()->set_y_m(sc.goal_y_m);
  req.mutable_goal()->set_tolerance_m(sc.goal_tolerance_m);
  req.set_budget_ms(c->flags.route_budget_ms);
  req.set_seed(seed);
  grpc::ClientContext ctx;
  ctx.set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::milliseconds(static_cast<int64_t>(c->flags.route_budget_ms) + 10000));
  v1::PlanResponse resp;
  const grpc::Status s = stub->Plan(&ctx, req, &resp);
  if (!s.ok() || resp.outcome() != v1::OUTCOME_EXACT_SOLUTION) return false;
  *route = resp.trajectory();
  *cost_s = resp.statistics().cost_s();
  return true;
}

// One scenario: start, goal, route, people. False when this draw does not make one.
bool Draw(v1::Planner::Stub* stub, Context* c, const v1::ModelInfo& model, int k, Scenario* sc) {
  const GenerateFlags& f = c->flags;
  sc->map = f.map;
  sc->model = f.model;
  sc->replan_period_s = f.replan_period_s;
  sc->budget_ms = f.budget_ms;
  sc->safety_margin_m = 0.1;
  sc->seed = f.seed * 1000 + static_cast<uint64_t>(k);
  double sx, sy, gx, gy;
  const double clearance = c->robot.model.radius_m + 0.3;
  if (!RandomFree(c, clearance, &sx, &sy) || !RandomFree(c, clearance, &gx, &gy)) return false;
  const double d = std::hypot(gx - sx, gy - sy);
  if (d < f.min_distance_m || d > f.max_distance_m) return false;
  sc->start = {sx, sy, Uniform(c, -M_PI, M_PI)};
  if (model.state_names_size() == 5) sc->start.insert(sc->start.end(), {0.0, 0.0});
  sc->goal_x_m = gx;
  sc->goal_y_m = gy;
  v1::Trajectory route;
  double cost_s = 0.0;
  if (!Route(stub, c, *sc, sc->seed, &route, &cost_s)) return false;
  sc->reference_duration_s = cost_s;
  sc->duration_limit_s = std::max(60.0, 3.0 * cost_s);
  const std::vector<RobotState> path = Rollout(c->robot, route, 0.0, StateOf(sc->start));
  const int people = std::uniform_int_distribution<int>(f.people_min, f.people_max)(c->rng);
  for (int i = 0, tries = 0; i < people && tries < 10 * people; ++tries) {
    const double t = Uniform(c, 0.15, 0.85) * cost_s;
    const size_t idx = std::min(path.size() - 1, static_cast<size_t>(t / c->robot.step_s));
    WorldObstacle w;
    if (Person(c, path[idx], idx * c->robot.step_s, i, *sc, &w)) {
      sc->obstacles.push_back(std::move(w));
      ++i;
    }
  }
  return !sc->obstacles.empty();
}

}  // namespace

int RunDriveScenarios(const CommonFlags& common, const GenerateFlags& flags) {
  std::string error;
  std::shared_ptr<grpc::Channel> channel = MakeChannel(common.server, common.channel, &error);
  if (!channel || flags.out_dir.empty() || flags.count < 1 || flags.people_min < 1 ||
      flags.people_max < flags.people_min) {
    std::cerr << (channel ? "--out, --count >= 1 and 1 <= --people-min <= --people-max needed"
                          : error)
              << "\n";
    return 2;
  }
  auto stub = v1::Planner::NewStub(channel);
  v1::ListMapsResponse maps;
  v1::ListModelsResponse models;
  grpc::ClientContext c1, c2;
  c1.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  c2.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::Status s = stub->ListMaps(&c1, {}, &maps);
  if (s.ok()) s = stub->ListModels(&c2, {}, &models);
  if (!s.ok()) {
    std::cerr << StatusLine(s) << "\n";
    return 1;
  }
  v1::MapInfo map;
  v1::ModelInfo model;
  for (const auto& m : maps.maps())
    if (m.name() == flags.map) map = m;
  for (const auto& m : models.models())
    if (m.name() == flags.model) model = m;
  if (map.name().empty() || model.name().empty()) {
    std::cerr << "NOT_FOUND: the server has no map '" << flags.map << "' or no model '"
              << flags.model << "'\n";
    return 1;
  }
  check::Grid grid;
  if (!LoadCheckGrid(flags.map_dir + "/" + flags.map + ".map", map, &grid, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  const Robot robot = RobotOf(model, map.radius_m());
  Context ctx{flags, grid, robot, std::mt19937_64(flags.seed)};
  std::filesystem::create_directories(flags.out_dir);
  int written = 0;
  for (int attempt = 0; written < flags.count && attempt < kAttemptsPerScenario * flags.count;
       ++attempt) {
    Scenario sc;
    if (!Draw(stub.get(), &ctx, model, written, &sc)) continue;
    const std::string file = flags.out_dir + "/" + flags.map + "_" + flags.model + "_" +
                             std::to_string(written) + ".yaml";
    std::ofstream(file) << "# lcplan drive-scenarios --map " << flags.map << " --model "
                        << flags.model << " --seed " << flags.seed << " (scenario " << written
                        << ")\n"
                        << ScenarioYaml(sc);
    if (common.json) {
      PrintJsonLine(Json{{"file", file},
                         {"reference_duration_s", sc.reference_duration_s},
                         {"people", sc.obstacles.size()}});
    } else {
      std::cout << file << "\n";
    }
    ++written;
  }
  if (written < flags.count) {
    std::cerr << "drive-scenarios: only " << written << " of " << flags.count
              << " scenarios could be made on " << flags.map << "\n";
    return 1;
  }
  return 0;
}

}  // namespace lcplan::client::drive
