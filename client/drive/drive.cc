#include "client/drive/drive.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "client/plan_check.h"
#include "client/requests.h"
#include "client/stats.h"
#include "grpcpp/client_context.h"

namespace lcplan::client::drive {
namespace {

using Clock = std::chrono::steady_clock;

// What the loop keeps between steps.
struct Loop {
  const Scenario& scenario;
  const Robot& robot;
  const check::Grid& grid;
  Prediction prediction;
  double switch_margin;
  v1::Planner::Stub* stub;
  RobotState state;
  v1::Trajectory plan;
  bool has_plan = false;
  bool plan_exact = false;  // the current plan reaches the goal
  double plan_t0_s = 0.0;   // run time at which the current plan's t = 0 was
};

double DeadlineMs(const Scenario& s) {
  return s.deadline_ms > 0 ? s.deadline_ms : s.budget_ms + 200.0;
}

// Offset along the current plan at run time t_s, whole steps, within its duration.
double OffsetS(const Loop& loop, double t_s) {
  const double steps = std::round((t_s - loop.plan_t0_s) / loop.robot.step_s);
  return std::clamp(steps * loop.robot.step_s, 0.0, DurationS(loop.plan));
}

bool HasControlLeft(const Loop& loop, double t_s) {
  double u[2];
  return loop.has_plan && ControlAt(loop.plan, OffsetS(loop, t_s), u);
}

v1::PlanRequest ReplanRequest(const Loop& loop, double t_s, int index) {
  const Scenario& sc = loop.scenario;
  v1::PlanRequest req;
  req.set_request_id(sc.name + "-" + std::to_string(index));
  req.set_map(sc.map);
  req.set_model(sc.model);
  req.set_planner(sc.planner);
  req.set_blossom(sc.blossom);
  for (double v : ValuesOf(loop.robot, loop.state)) req.mutable_start()->add_values(v);
  req.mutable_goal()->set_x_m(sc.goal_x_m);
  req.mutable_goal()->set_y_m(sc.goal_y_m);
  req.mutable_goal()->set_tolerance_m(sc.goal_tolerance_m);
  req.set_budget_ms(sc.budget_ms);
  req.set_seed(sc.seed + static_cast<uint64_t>(index));
  for (v1::Obstacle& o : SeenObstacles(sc, t_s, sc.replan_period_s, loop.prediction)) {
    *req.add_obstacles() = std::move(o);
  }
  req.set_safety_margin_m(sc.safety_margin_m);
  if (loop.has_plan) {
    *req.mutable_warm_start() = loop.plan;
    req.set_warm_start_offset_s(OffsetS(loop, t_s));
    req.set_switch_margin(loop.switch_margin);
  }
  return req;
}

// Without the server's word (no WarmStartReport): the new plan's first segment is not the old
// plan's remainder (control or the time left in the current segment differs).
bool FirstSegmentDiffers(const Loop& loop, double t_s, const v1::Trajectory& next) {
  constexpr double kEps = 1e-9;
  if (next.controls_size() == 0) return false;
  const double offset = OffsetS(loop, t_s);
  double end = 0.0;
  for (int i = 0; i < loop.plan.controls_size(); ++i) {
    end += loop.plan.durations_s(i);
    if (offset < end - kEps) {
      const auto& a = loop.plan.controls(i).values();
      const auto& b = next.controls(0).values();
      return std::abs(a[0] - b[0]) > kEps || std::abs(a[1] - b[1]) > kEps ||
             std::abs((end - offset) - next.durations_s(0)) > kEps;
    }
  }
  return false;  // the old plan was used up: nothing to switch from
}

bool IsSwitch(const Loop& loop, double t_s, const v1::PlanResponse& resp) {
  if (!HasControlLeft(loop, t_s)) return false;
  switch (resp.warm_start().outcome()) {
    case v1::WARM_START_KEPT:
      return false;
    case v1::WARM_START_REPLACED_CHEAPER:
    case v1::WARM_START_REPLACED_INVALID:
      return true;
    default:
      return FirstSegmentDiffers(loop, t_s, resp.trajectory());
  }
}

std::string WarmStartName(const v1::PlanRequest& req, const v1::PlanResponse& resp) {
  if (!req.has_warm_start()) return "";
  return v1::WarmStartOutcome_Name(resp.warm_start().outcome());
}

void Count(const v1::PlanRequest& req, const v1::PlanResponse& resp, double deadline_ms,
           ReplanRecord* rec, DriveReport* report) {
  report->iterations.push_back(static_cast<double>(resp.statistics().iterations()));
  if (rec->latency_ms <= deadline_ms) ++report->replans_within_deadline;
  if (resp.statistics().has_first_solution_iteration() &&
      resp.statistics().first_solution_iteration() == 0) {
    ++report->first_solution_at_iteration_0;
  }
  rec->warm_start = WarmStartName(req, resp);
  if (!rec->warm_start.empty()) ++report->warm_start_outcomes[rec->warm_start];
}

// Whether driving `plan` from offset_s on, from the robot's state, and then braking to rest
// could touch an obstacle as the robot now sees it (request clock: 0 = t_s) or the map, sampled
// every 10 ms. The braking tail matters: a plan that ends moving (an approximate solution, or a
// remainder) is safe only if the robot can still stop after it. Obstacles are kept at the
// footprint plus half the safety margin (the planner keeps the whole margin; the half absorbs
// the client's own integration), the map at the footprint, and while braking at the footprint
// plus one map cell: the server's map clearance is a lower bound that may be that much short of
// the exact one, and a robot at rest where it says "in collision" gets START_INVALID for ever.
bool PlanThenBrakeCollides(const Loop& loop, double t_s, const v1::Trajectory& plan,
                           double offset_s) {
  constexpr int kEvery = 10;           // fine steps between samples
  constexpr double kMaxBrakeS = 20.0;  // a robot that has not stopped by then never will
  constexpr double kStoppedMps = 1e-3;
  constexpr double kMapCapExtraM = 1.0;  // clearance cap beyond the footprint
  std::vector<check::Obstacle> seen;
  for (const v1::Obstacle& o :
       SeenObstacles(loop.scenario, t_s, loop.scenario.replan_period_s, loop.prediction)) {
    seen.push_back(CheckObstacleOf(o));
  }
  const double radius_m = loop.robot.model.radius_m;
  const double obstacle_clearance_m = radius_m + 0.5 * loop.scenario.safety_margin_m;
  bool hit = false;
  bool braking = false;
  double since_s = 0.0;
  int fine = 0;
  const auto sample = [&](double dt, const RobotState& p) {
    if (hit || ++fine % kEvery != 0) return;
    const double map_need_m = radius_m + (braking ? loop.grid.resolution_m : 0.0);
    if (check::ExactClearanceM(loop.grid, p.x_m, p.y_m, radius_m + kMapCapExtraM) < map_need_m) {
      hit = true;
      return;
    }
    for (const check::Obstacle& o : seen) {
      if (check::ObstacleDistanceM(o, since_s + dt, p.x_m, p.y_m) < obstacle_clearance_m) {
        hit = true;
        return;
      }
    }
  };
  RobotState s = loop.state;
  double u[2];
  for (double off = offset_s; !hit && ControlAt(plan, off, u);
       off += loop.robot.step_s, since_s += loop.robot.step_s) {
    s = Advance(loop.robot, s, u, loop.robot.step_s, sample);
  }
  braking = true;
  for (double braked_s = 0.0; !hit && braked_s < kMaxBrakeS;
       braked_s += loop.robot.step_s, since_s += loop.robot.step_s) {
    if (std::abs(s.v_left_mps) < kStoppedMps && std::abs(s.v_right_mps) < kStoppedMps) break;
    BrakeControl(loop.robot, s, u);
    s = Advance(loop.robot, s, u, loop.robot.step_s, sample);
  }
  return hit;
}

// The current plan's remainder at t_s, then braking (above).
bool RemainderCollides(const Loop& loop, double t_s) {
  return PlanThenBrakeCollides(loop, t_s, loop.plan, OffsetS(loop, t_s));
}

ReplanRecord Replan(Loop* loop, double t_s, int index, DriveReport* report) {
  ReplanRecord rec;
  rec.time_s = t_s;
  const v1::PlanRequest req = ReplanRequest(*loop, t_s, index);
  const double deadline_ms = DeadlineMs(loop->scenario);
  grpc::ClientContext ctx;
  const auto start = Clock::now();
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::microseconds(static_cast<int64_t>(deadline_ms * 1000)));
  v1::PlanResponse resp;
  const grpc::Status status = loop->stub->Plan(&ctx, req, &resp);
  rec.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  report->latencies_ms.push_back(rec.latency_ms);
  ++report->replans;
  if (!status.ok()) {
    rec.result = StatusCodeName(status.error_code());
  } else {
    rec.result = OutcomeShortName(resp.outcome());
    Count(req, resp, deadline_ms, &rec, report);
    const bool exact = resp.outcome() == v1::OUTCOME_EXACT_SOLUTION;
    const bool approximate_instead_of_nothing =
        resp.outcome() == v1::OUTCOME_APPROXIMATE_SOLUTION && !HasControlLeft(*loop, t_s) &&
        resp.trajectory().controls_size() > 0;  // adopted only if the robot can stop after it
    rec.adopted = exact || (approximate_instead_of_nothing &&
                            !PlanThenBrakeCollides(*loop, t_s, resp.trajectory(), 0.0));
  }
  if (rec.adopted) {
    rec.switched = IsSwitch(*loop, t_s, resp);
    report->plan_switches += rec.switched ? 1 : 0;
    ++report->replans_adopted;
    loop->plan = resp.trajectory();
    loop->has_plan = true;
    loop->plan_exact = resp.outcome() == v1::OUTCOME_EXACT_SOLUTION;
    loop->plan_t0_s = t_s;
  } else {
    ++report->replans_failed;
    ++report->failures[rec.result];
    if (HasControlLeft(*loop, t_s) && RemainderCollides(*loop, t_s)) {
      loop->has_plan = false;  // it would run into what the robot sees: brake instead
      ++report->plans_dropped;
      rec.result += ", plan dropped";
    }
  }
  if (loop->has_plan) rec.plan = Rollout(loop->robot, loop->plan, OffsetS(*loop, t_s), loop->state);
  return rec;
}

// The control for the step at t_s: the plan's (with noise), or braking.
void StepControl(Loop* loop, double t_s, double noise, std::mt19937_64* rng, double u[2],
                 DriveReport* report) {
  if (!loop->has_plan || !ControlAt(loop->plan, OffsetS(*loop, t_s), u)) {
    BrakeControl(loop->robot, loop->state, u);
    ++report->stopped_steps;
    return;
  }
  if (noise <= 0) return;
  std::normal_distribution<double> n(0.0, noise * loop->robot.control_max);
  for (int i = 0; i < 2; ++i) {
    u[i] = std::clamp(u[i] + n(*rng), -loop->robot.control_max, loop->robot.control_max);
  }
}

}  // namespace

ContactMonitor::ContactMonitor(const check::Grid& grid, const Scenario& scenario, double radius_m)
    : grid_(grid), radius_m_(radius_m) {
  for (const WorldObstacle& w : scenario.obstacles) {
    obstacles_.push_back(CheckObstacleOf(w.obstacle));
    appears_at_s_.push_back(w.appears_at_s);
  }
  in_contact_.assign(obstacles_.size(), false);
}

void ContactMonitor::Sample(double t_s, const RobotState& s) {
  constexpr double kCapExtraM = 1.0;
  const bool map_contact =
      check::ExactClearanceM(grid_, s.x_m, s.y_m, radius_m_ + kCapExtraM) < radius_m_;
  if (map_contact && !in_map_contact_) ++map_collisions_;
  in_map_contact_ = map_contact;
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    if (t_s < appears_at_s_[i]) continue;
    const double sep = check::ObstacleDistanceM(obstacles_[i], t_s, s.x_m, s.y_m) - radius_m_;
    smallest_separation_m_ = std::min(smallest_separation_m_, sep);
    const bool contact = sep < 0.0;
    if (contact && !in_contact_[i]) ++obstacle_collisions_;
    in_contact_[i] = contact;
  }
}

bool Drive(v1::Planner::Stub* stub, const Scenario& scenario, const v1::ModelInfo& model,
           const v1::MapInfo& map, const check::Grid& grid, const DriveOptions& options,
           DriveLog* log, DriveReport* report, std::string* error) {
  if (static_cast<int>(scenario.start.size()) != model.state_names_size()) {
    *error = scenario.name + ": start: " + std::to_string(scenario.start.size()) +
             " values, model " + model.name() + " has " + std::to_string(model.state_names_size());
    return false;
  }
  const double radius_m = map.radius_m() > 0 ? map.radius_m() : model.footprint_radius_m();
  const Robot robot = RobotOf(model, radius_m);
  Loop loop{scenario,
            robot,
            grid,
            options.prediction.value_or(scenario.prediction),
            options.switch_margin.value_or(scenario.switch_margin),
            stub,
            StateOf(scenario.start),
            v1::Trajectory(),
            false,
            false,
            0.0};
  const double noise = options.noise.value_or(scenario.actuation_noise);
  std::mt19937_64 rng(options.noise_seed);
  ContactMonitor monitor(grid, scenario, radius_m);
  const int period_steps =
      std::max(1, static_cast<int>(std::lround(scenario.replan_period_s / robot.step_s)));
  const int max_steps = static_cast<int>(std::ceil(scenario.duration_limit_s / robot.step_s));
  const auto wall0 = Clock::now();
  monitor.Sample(0.0, loop.state);
  for (int k = 0;; ++k) {
    const double t = k * robot.step_s;
    log->times_s.push_back(t);
    log->states.push_back(loop.state);
    log->end_s = t;
    if (std::hypot(loop.state.x_m - scenario.goal_x_m, loop.state.y_m - scenario.goal_y_m) <=
        scenario.goal_tolerance_m) {
      report->arrived = true;
      report->time_to_goal_s = t;
      break;
    }
    if (k >= max_steps) break;
    if (k % period_steps == 0) {
      log->replans.push_back(Replan(&loop, t, static_cast<int>(log->replans.size()), report));
    }
    if (options.realtime) {
      std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t));
    }
    double u[2];
    StepControl(&loop, t, noise, &rng, u, report);
    const RobotState before = loop.state;
    loop.state = Advance(robot, loop.state, u, robot.step_s,
                         [&](double dt, const RobotState& p) { monitor.Sample(t + dt, p); });
    report->path_length_m += std::hypot(loop.state.x_m - before.x_m, loop.state.y_m - before.y_m);
  }
  report->map_collisions = monitor.map_collisions();
  report->collisions = monitor.obstacle_collisions() + monitor.map_collisions();
  report->smallest_separation_m = monitor.smallest_separation_m();
  return true;
}

namespace {

Json OrNull(bool has, double v) { return has ? Json(v) : Json(nullptr); }

}  // namespace

Json DriveReportJson(const Scenario& scenario, const DriveOptions& options, const DriveReport& r,
                     const DriveLog& log) {
  const Summary lat = Summarize(r.latencies_ms);
  const Summary it = Summarize(r.iterations);
  double total_iterations = 0.0;
  for (double i : r.iterations) total_iterations += i;
  const bool has_ref = scenario.reference_duration_s > 0;
  Json j;
  j["scenario"] = scenario.name;
  j["map"] = scenario.map;
  j["model"] = scenario.model;
  j["prediction"] = PredictionName(options.prediction.value_or(scenario.prediction));
  j["switch_margin"] = options.switch_margin.value_or(scenario.switch_margin);
  j["arrived"] = r.arrived;
  j["time_to_goal_s"] = OrNull(r.arrived, r.time_to_goal_s);
  j["reference_duration_s"] = OrNull(has_ref, scenario.reference_duration_s);
  j["time_ratio"] = OrNull(has_ref && r.arrived, r.time_to_goal_s / scenario.reference_duration_s);
  j["simulated_s"] = log.end_s;
  j["collisions"] = r.collisions;
  j["obstacle_collisions"] = r.collisions - r.map_collisions;
  j["map_collisions"] = r.map_collisions;
  j["smallest_separation_m"] = OrNull(!scenario.obstacles.empty(), r.smallest_separation_m);
  j["replans"] = r.replans;
  j["replans_adopted"] = r.replans_adopted;
  j["replans_failed"] = r.replans_failed;
  j["plans_dropped"] = r.plans_dropped;
  j["replans_within_deadline"] = r.replans_within_deadline;
  j["plan_switches"] = r.plan_switches;
  j["stopped_steps"] = r.stopped_steps;
  j["replan_latency_ms"] = {{"p50", lat.p50}, {"p99", lat.p99}, {"max", lat.max}};
  j["iterations"] = {{"total", total_iterations}, {"p50", it.p50}};
  j["first_solution_at_iteration_0"] = r.first_solution_at_iteration_0;
  j["warm_start_outcomes"] = Json::object();
  for (const auto& [k, v] : r.warm_start_outcomes) j["warm_start_outcomes"][k] = v;
  j["failures"] = Json::object();
  for (const auto& [k, v] : r.failures) j["failures"][k] = v;
  j["path_length_m"] = r.path_length_m;
  return j;
}

}  // namespace lcplan::client::drive
