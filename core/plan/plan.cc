#include "lcplan/plan/plan.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/control/PathControl.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/plan/goal.h"
#include "core/plan/planners.h"
#include "core/plan/warm_start.h"
#include "core/plan/world_checker.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/dynamics/ompl_space.h"
#include "lcplan/learn/controller.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {
namespace ob = ompl::base;
namespace oc = ompl::control;
using Clock = std::chrono::steady_clock;

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kExactSolution:
      return "exact_solution";
    case Outcome::kApproximateSolution:
      return "approximate_solution";
    case Outcome::kNoSolution:
      return "no_solution";
    case Outcome::kStartInvalid:
      return "start_invalid";
    case Outcome::kGoalInvalid:
      return "goal_invalid";
    case Outcome::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

void ModelHealthStats::AddQuery(int out_of_range_input) {
  ++queries;
  if (out_of_range_input < 0) return;
  ++out_of_range;
  ++out_of_range_by_input[static_cast<std::size_t>(out_of_range_input)];
}

void ModelHealthStats::AddMiss(double miss_m) {
  const auto* bound =
      std::lower_bound(kModelHealthMissBucketsM.begin(), kModelHealthMissBucketsM.end(), miss_m);
  ++miss_counts[static_cast<std::size_t>(bound - kModelHealthMissBucketsM.begin())];
  miss_sum_m += miss_m;
}

double Trajectory::cost_s() const {
  long total = 0;
  for (int s : steps) total += s;
  return static_cast<double>(total) * step_s;
}

namespace {

bool Finite(double v) { return std::isfinite(v); }

// The map's extent for messages: "W x H m" for a map at the origin, else its x and y ranges.
std::string ExtentText(const dynamics::Extent& e) {
  if (e.x_min_m == 0.0 && e.y_min_m == 0.0) {
    return absl::StrFormat("%g x %g m", e.x_max_m, e.y_max_m);
  }
  return absl::StrFormat("x %g..%g m, y %g..%g m", e.x_min_m, e.x_max_m, e.y_min_m, e.y_max_m);
}

absl::Status CheckState(const std::string& field, const dynamics::Robot& robot,
                        const dynamics::State& s) {
  const double v[] = {s.x, s.y, s.theta, s.v_left, s.v_right};
  static const char* const kNames[] = {"x_m", "y_m", "theta_rad", "v_left_mps", "v_right_mps"};
  for (int i = 0; i < 5; ++i) {
    if (!Finite(v[i])) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".", kNames[i], " is not finite"));
    }
  }
  if (robot.system() == dynamics::System::kSecondOrder) {
    const double vmax = robot.wheel_speed_max_mps();
    if (std::abs(s.v_left) > vmax || std::abs(s.v_right) > vmax) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: wheel speeds (%g, %g) m/s exceed %g m/s", field, s.v_left, s.v_right, vmax));
    }
  }
  return absl::OkStatus();
}

}  // namespace

namespace {

// The bundle's free space, medial axis and collision checker are built for one disc radius; a
// model trained for another footprint would get trajectories that are wrong for it.
absl::Status CheckFootprint(const PlanWorld& world) {
  if (world.bundle == nullptr || world.controller == nullptr) return absl::OkStatus();
  const double model_m = world.controller->footprint_radius_m();
  const double bundle_m = world.bundle->radius_m();
  if (std::abs(model_m - bundle_m) <= 1e-9 * std::max(1.0, bundle_m)) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrFormat(
      "footprint: the model's robot is a disc of radius %g m but the map bundle was prepared for "
      "radius %g m (bundle the map again with lcplan-prep bundle --radius-m %g)",
      model_m, bundle_m, model_m));
}

}  // namespace

absl::StatusOr<ValidQuery> ValidQuery::Create(const PlanWorld& world, PlanQuery query) {
  const PlannerEntry* entry = FindPlannerEntry(query.planner);
  if (entry == nullptr) {
    std::string names;
    for (const PlannerInfo& p : ListPlanners())
      absl::StrAppend(&names, names.empty() ? "" : ", ", p.name);
    return absl::InvalidArgumentError(
        absl::StrCat("planner: unknown '", query.planner, "' (known: ", names, ")"));
  }
  if (query.blossom < kMinBlossom || query.blossom > kMaxBlossom) {
    return absl::InvalidArgumentError(
        absl::StrCat("blossom: ", query.blossom, " is outside ", kMinBlossom, "..", kMaxBlossom));
  }
  absl::StatusOr<ParamValues> params = ParseParams(*entry, query.params);
  if (!params.ok()) return params.status();
  if (!Finite(query.budget_ms) || query.budget_ms <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("budget_ms: must be finite and > 0, got ", query.budget_ms));
  }
  const WorldChecker checker(world);
  if (absl::Status s = CheckState("start", world.robot, query.start); !s.ok()) return s;
  if (!checker.InMap(query.start.x, query.start.y)) {
    return absl::InvalidArgumentError(absl::StrFormat("start: (%g, %g) m is outside the map (%s)",
                                                      query.start.x, query.start.y,
                                                      ExtentText(checker.extent())));
  }
  const GoalSpec& g = query.goal;
  if (!Finite(g.x_m) || !Finite(g.y_m)) {
    return absl::InvalidArgumentError("goal.x_m / goal.y_m: not finite");
  }
  if (!checker.InMap(g.x_m, g.y_m)) {
    return absl::InvalidArgumentError(absl::StrFormat("goal: (%g, %g) m is outside the map (%s)",
                                                      g.x_m, g.y_m, ExtentText(checker.extent())));
  }
  if (!Finite(g.tolerance_m) || g.tolerance_m <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("goal.tolerance_m: must be finite and > 0, got ", g.tolerance_m));
  }
  if (g.theta_rad.has_value() && (!Finite(*g.theta_rad) || !Finite(g.heading_tolerance_rad) ||
                                  g.heading_tolerance_rad <= 0.0)) {
    return absl::InvalidArgumentError(
        "goal.theta_rad / goal.heading_tolerance_rad: must be finite, tolerance > 0");
  }
  if (g.wheel_speed_tolerance_mps.has_value() &&
      (!Finite(*g.wheel_speed_tolerance_mps) || *g.wheel_speed_tolerance_mps < 0.0)) {
    return absl::InvalidArgumentError("goal.wheel_speed_tolerance_mps: must be finite and >= 0");
  }
  if (absl::Status s = CheckFootprint(world); !s.ok()) return s;
  if (world.scene != nullptr && world.scene->has_moving() && !entry->info.timed) {
    return absl::InvalidArgumentError(absl::StrCat(
        "obstacles: moving obstacles need a planner that plans in time (dirt_rand, dirt_lc, "
        "dirt_ma); ",
        query.planner, " plans without time"));
  }
  if (query.warm_start.has_value() && !entry->info.timed) {
    return absl::InvalidArgumentError(
        absl::StrCat("warm_start: needs a DIRT planner (dirt_rand, dirt_lc, dirt_ma); ",
                     query.planner, " cannot be seeded"));
  }
  if (!Finite(query.target_cost_ratio) ||
      (query.target_cost_ratio != 0.0 && query.target_cost_ratio < 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "target_cost_ratio: must be 0 (off) or finite and >= 1, got ", query.target_cost_ratio));
  }
  if (query.target_cost_ratio != 0.0 && !entry->info.timed) {
    return absl::InvalidArgumentError(
        absl::StrCat("target_cost_ratio: needs a DIRT planner (dirt_rand, dirt_lc, dirt_ma); ",
                     query.planner, " reports no improvements to stop at"));
  }
  if (entry->info.needs_controller) {
    if (world.controller == nullptr) {
      return absl::FailedPreconditionError(
          absl::StrCat("planner ", query.planner, " needs a learned controller"));
    }
    if (absl::Status s = world.controller->CheckRobot(world.robot); !s.ok()) return s;
  }
  return ValidQuery(std::move(query), *std::move(params));
}

Termination Termination::AfterMs(double budget_ms, CancelledFn cancelled) {
  Termination t(std::move(cancelled));
  t.StartMs(budget_ms);
  return t;
}

void Termination::StartMs(double budget_ms) {
  started_ = Clock::now();
  deadline_ = *started_ + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double, std::milli>(budget_ms));
}

absl::Status SetScene(PlanWorld* world, const scene::SceneSpec& spec,
                      const scene::SceneLimits& limits) {
  const WorldChecker checker(*world);
  const dynamics::Extent& e = checker.extent();
  const scene::RobotDisc robot{checker.radius_m(), world->robot.max_speed_mps(),
                               world->robot.step_s(), world->robot.system()};
  absl::StatusOr<std::shared_ptr<const scene::Scene>> made = scene::Scene::Create(
      spec, scene::Box{e.x_min_m, e.x_max_m, e.y_min_m, e.y_max_m}, robot, limits);
  if (!made.ok()) return made.status();
  // An empty spec is still checked (a NaN safety_margin_m is an error), but plans without a scene.
  world->scene = spec.empty() ? nullptr : *std::move(made);
  return absl::OkStatus();
}

absl::Status ValidateQuery(const PlanWorld& world, const PlanQuery& query) {
  return ValidQuery::Create(world, query).status();
}

namespace {

Trajectory FromPath(const dynamics::Robot& robot, const oc::PathControl& path) {
  Trajectory t;
  t.step_s = robot.step_s();
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    t.states.push_back(dynamics::FromOmpl(robot, path.getState(i)));
  }
  for (std::size_t i = 0; i < path.getControlCount(); ++i) {
    t.controls.push_back(dynamics::FromOmpl(path.getControl(i)));
    t.steps.push_back(static_cast<int>(std::lround(path.getControlDuration(i) / robot.step_s())));
  }
  return t;
}

// True iff a and b hold the same states, controls and durations, bit for bit.
bool Same(const Trajectory& a, const Trajectory& b) {
  if (a.states.size() != b.states.size() || a.controls.size() != b.controls.size() ||
      a.steps != b.steps || a.step_s != b.step_s) {
    return false;
  }
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    const dynamics::State &p = a.states[i], &q = b.states[i];
    if (p.x != q.x || p.y != q.y || p.theta != q.theta || p.v_left != q.v_left ||
        p.v_right != q.v_right) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.controls.size(); ++i) {
    if (a.controls[i].left != b.controls[i].left || a.controls[i].right != b.controls[i].right) {
      return false;
    }
  }
  return true;
}

// The planning-time state shared by the termination condition and the callbacks.
struct Run {
  Clock::time_point start;
  std::uint64_t max_iterations = 0;
  std::uint64_t iterations = 0;  // ptc evaluations that let planning go on
  bool cancelled = false;
  bool stop_at_first = false;
  double target_cost_s = -1.0;  // stop once an exact solution costs at most this (< 0: never)
  bool reached_target = false;
  std::optional<double> first_solution_s;
  std::optional<std::uint64_t> first_solution_iteration;

  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  void MarkFirstSolution() {
    if (first_solution_s.has_value()) return;
    first_solution_s = Elapsed();
    first_solution_iteration = iterations;
  }
};

// The outcome the request's scene decides before planning, if any: a start that touches an
// obstacle at t = 0, a goal that a static obstacle or the patch covers.
std::optional<Outcome> SceneEndpointOutcome(const scene::Scene& scene, const PlanQuery& query,
                                            std::string* message) {
  scene::Contact contact;
  const double r = scene.robot().radius_m;
  if (!(scene.ClearanceM(query.start.x, query.start.y, 0.0, &contact) >= r)) {
    *message = absl::StrFormat("start is %.3f m from %s at t = 0 (radius %.3f m)",
                               contact.clearance_m, scene::ContactName(contact), r);
    return Outcome::kStartInvalid;
  }
  if (!(scene.StaticClearanceM(query.goal.x_m, query.goal.y_m, &contact) >= r)) {
    *message = absl::StrFormat("goal is %.3f m from %s (radius %.3f m)", contact.clearance_m,
                               scene::ContactName(contact), r);
    return Outcome::kGoalInvalid;
  }
  return std::nullopt;
}

// The outcome decided before planning, if any: a start or a goal in collision.
std::optional<Outcome> EndpointOutcome(const WorldChecker& checker, const dynamics::Robot& robot,
                                       const PlanQuery& query, std::string* message) {
  if (!checker.StateFree(robot, query.start)) {
    *message =
        absl::StrFormat("start is %.3f m from an obstacle (radius %.3f m)",
                        checker.ClearanceM(query.start.x, query.start.y), checker.radius_m());
    return Outcome::kStartInvalid;
  }
  if (!checker.DiscFree(query.goal.x_m, query.goal.y_m)) {
    *message =
        absl::StrFormat("goal is %.3f m from an obstacle (radius %.3f m)",
                        checker.ClearanceM(query.goal.x_m, query.goal.y_m), checker.radius_m());
    return Outcome::kGoalInvalid;
  }
  if (checker.scene() != nullptr) return SceneEndpointOutcome(*checker.scene(), query, message);
  return std::nullopt;
}

// The robot's state space over the map, valid where the disc (plus the step margin) is free.
// Borrows `checker` and `robot`.
oc::SpaceInformationPtr MakeSpace(const WorldChecker& checker, const dynamics::Robot& robot) {
  oc::SpaceInformationPtr si = dynamics::MakeSpaceInformation(robot, checker.extent());
  const double margin_m = StepMarginM(robot);
  si->setStateValidityChecker([&checker, &robot, margin_m](const ob::State* s) {
    const dynamics::State state = dynamics::FromOmpl(robot, s);
    return checker.StateFree(robot, state, margin_m) &&
           checker.SceneStaticFree(state.x, state.y, margin_m);
  });
  si->setStateValidityCheckingResolution(0.01);
  return si;
}

ob::ProblemDefinitionPtr MakeProblem(const oc::SpaceInformationPtr& si,
                                     const dynamics::Robot& robot, const dynamics::State& start,
                                     const std::shared_ptr<SpecGoal>& goal) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si);
  dynamics::ToOmpl(robot, start, s.get());
  pdef->addStartState(s);
  pdef->setGoal(goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  return pdef;
}

// Improvements as the planner reports them: the cost trace, and on_improvement for each one that
// passes ValidateTrajectory (the last of them kept, so that the final result is not checked
// again).
struct Improvements {
  std::vector<CostSample>* trace = nullptr;
  std::optional<double> first_time_s;
  std::optional<Trajectory> checked;
};

// The hooks of one run: edges checked step by step in the world, improvements recorded in
// `out`, goal hits marking the first solution.
RunHooks Hooks(const PlanWorld& world, const WorldChecker& checker, const GoalSpec& goal, Run* run,
               const ImprovementFn& on_improvement, Improvements* out) {
  const dynamics::Robot& robot = world.robot;
  RunHooks hooks;
  hooks.edge_valid = [&checker, &robot](const std::vector<dynamics::State>& s, long start_steps) {
    return checker.EdgeFree(robot, s, start_steps);
  };
  hooks.improved = [&world, &goal, run, &on_improvement, out](const oc::PathControl& path) {
    run->MarkFirstSolution();
    Trajectory t = FromPath(world.robot, path);
    const CostSample sample{run->Elapsed(), run->iterations, t.cost_s()};
    if (sample.cost_s <= run->target_cost_s) run->reached_target = true;
    if (out->trace->empty()) out->first_time_s = sample.time_s;
    out->trace->push_back(sample);
    if (!on_improvement || !ValidateTrajectory(world, t, &goal).ok()) return;
    on_improvement(sample, t);
    out->checked = std::move(t);
  };
  hooks.goal_reached = [run] { run->MarkFirstSolution(); };
  return hooks;
}

// The edges of a warm start's valid prefix, for PlannerAdapter::SetWarmStart.
std::vector<Edge> WarmEdges(const Trajectory& prefix) {
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < prefix.controls.size(); ++i) {
    edges.push_back({prefix.controls[i], prefix.steps[i]});
  }
  return edges;
}

// The switch-margin decision (ChooseAnswer) on the planner's answer in *result; a kept warm start
// is checked like every answer (it passed the planners' stricter edge rule, so it always does).
void KeepWarmStart(const PlanWorld& world, const PlanQuery& query, const WarmPrefix& warm,
                   PlanResult* result, std::string* message) {
  PlanResult chosen = *result;
  ChooseAnswer(warm, query.goal, query.warm_start->switch_margin, &chosen);
  if (chosen.warm_start.outcome == WarmOutcome::kKept) {
    if (absl::Status s = ValidateTrajectory(world, chosen.trajectory, &query.goal); !s.ok()) {
      result->warm_start = chosen.warm_start;
      result->warm_start.outcome = WarmOutcome::kReplacedInvalid;
      result->warm_start.reason = absl::StrCat("invalid: ", s.message());
      return;
    }
    *message = absl::StrCat(*message, "; warm start ", chosen.warm_start.reason);
  }
  *result = std::move(chosen);
}

// Stops at the iteration cap, the node cap, stop's deadline or cancel, or the first solution when
// asked to; counts the iterations that go on.
ob::PlannerTerminationCondition PlannerStop(Run* run, PlannerAdapter* planner,
                                            const Termination& stop) {
  return ob::PlannerTerminationCondition([run, planner, &stop] {
    if (run->max_iterations != 0 && run->iterations >= run->max_iterations) return true;
    if (planner->AtNodeCap()) return true;
    if (stop.Expired(Clock::now())) return true;
    if (stop.Cancelled()) {
      run->cancelled = true;
      return true;
    }
    if (run->stop_at_first && run->first_solution_s.has_value()) return true;
    if (run->reached_target) return true;
    ++run->iterations;
    return false;
  });
}

// The problem's solution as the result's trajectory and outcome, checked once (skipped when it
// is the last improvement, already checked); kNoSolution with an internal-error message when the
// planner's trajectory fails the check.
Outcome TakeSolution(const PlanWorld& world, const ob::ProblemDefinition& pdef,
                     const GoalSpec& goal, const std::optional<Trajectory>& checked,
                     PlanResult* result, std::string* message) {
  if (!pdef.hasSolution()) return Outcome::kNoSolution;
  const auto path = std::dynamic_pointer_cast<oc::PathControl>(pdef.getSolutionPath());
  if (path == nullptr || path->getControlCount() == 0) return Outcome::kNoSolution;
  result->trajectory = FromPath(world.robot, *path);
  const bool exact = pdef.hasExactSolution();
  const bool already_checked = exact && checked.has_value() && Same(*checked, result->trajectory);
  if (absl::Status s = already_checked
                           ? absl::OkStatus()
                           : ValidateTrajectory(world, result->trajectory, exact ? &goal : nullptr);
      !s.ok()) {
    result->trajectory = Trajectory{};
    result->trajectory.step_s = world.robot.step_s();
    *message = absl::StrCat("internal error: the planner's trajectory is invalid: ", s.message());
    return Outcome::kNoSolution;
  }
  return exact ? Outcome::kExactSolution : Outcome::kApproximateSolution;
}

// What the request's static obstacles and patch close for the map heuristic (CostToGo's
// `closed`: a cell centre closer to them than the radius less the allowed slack), so that the
// heuristic leads around a street they close instead of into it; empty without such a scene.
map::CostToGo::PointBlockedFn StaticSceneClosed(const PlanWorld& world) {
  if (world.bundle == nullptr) return {};
  return StaticSceneBlockedFn(world, -map::CostToGo::ClosedSlackM(world.bundle->distance_field()));
}

// The map's cost-to-go to the goal when the planner bounds its heuristic by it (and there is a
// map), else null.
std::shared_ptr<const map::CostToGo> MapCostToGo(const PlanWorld& world,
                                                 const WorldChecker& checker,
                                                 const PlanQuery& query,
                                                 const PlannerAdapter& planner) {
  if (!planner.map_heuristic() || world.bundle == nullptr) return nullptr;
  return std::make_shared<const map::CostToGo>(map::CostToGo::Compute(
      world.bundle->distance_field(), query.goal.x_m, query.goal.y_m, query.goal.tolerance_m,
      checker.radius_m(), query.start.x, query.start.y, StaticSceneClosed(world)));
}

// PlanStats::lower_bound_s: the map's cost-to-go at the start (from `field` when the planner
// computed one, else a search that ends at the start's cell), as time; the map part is dropped
// where it finds no path (+infinity is not a useful number to report).
double ProblemLowerBoundS(const PlanWorld& world, const WorldChecker& checker,
                          const PlanQuery& query, const map::CostToGo* field) {
  double path_m = 0.0;
  if (field != nullptr) {
    path_m = field->LowerBoundM(query.start.x, query.start.y);
  } else if (world.bundle != nullptr) {
    path_m = map::CostToGo::StartLowerBoundM(
        world.bundle->distance_field(), query.goal.x_m, query.goal.y_m, query.goal.tolerance_m,
        checker.radius_m(), query.start.x, query.start.y, StaticSceneClosed(world));
  }
  if (!std::isfinite(path_m)) path_m = 0.0;
  return SpeedAwareBoundS(world.robot, query.goal, query.start, path_m);
}

// "; safety margin lowered to 0.055 m for request obstacle 2 ('car') (the start is that close)"
// for each obstacle whose margin the start lowered (SceneSpec::start); empty when none.
std::string LoweredMarginsNote(const scene::Scene* scene) {
  std::string note;
  if (scene == nullptr) return note;
  for (const scene::Contact& c : scene->lowered_margins()) {
    absl::StrAppend(&note, absl::StrFormat("; safety margin lowered to %.3f m for %s (the start "
                                           "is that close)",
                                           c.clearance_m, scene::ContactName(c)));
  }
  return note;
}

}  // namespace

PlanResult Plan(const PlanWorld& world, const ValidQuery& valid, const CancelledFn& cancelled,
                const ImprovementFn& on_improvement) {
  return Plan(world, valid, Termination::AfterMs(valid.query().budget_ms, cancelled),
              on_improvement);
}

PlanResult Plan(const PlanWorld& world, const ValidQuery& valid, const Termination& stop,
                const ImprovementFn& on_improvement) {
  const PlanQuery& query = valid.query();
  const dynamics::Robot& robot = world.robot;
  Run run;
  run.start = stop.started().value_or(Clock::now());
  run.max_iterations = query.max_iterations;
  run.stop_at_first = query.stop_at_first_solution;

  PlanResult result;
  result.trajectory.step_s = robot.step_s();
  result.stats.straight_line_bound_s = StraightLineBoundS(robot, query.goal, query.start);
  result.stats.lower_bound_s = result.stats.straight_line_bound_s;
  result.stats.goal_distance_m =
      std::hypot(query.start.x - query.goal.x_m, query.start.y - query.goal.y_m);
  const std::string margin_note = LoweredMarginsNote(world.scene.get());
  auto finish = [&](Outcome outcome, std::string message) {
    result.outcome = outcome;
    result.message = margin_note.empty() ? std::move(message) : absl::StrCat(message, margin_note);
    result.stats.elapsed_s = run.Elapsed();
    return result;
  };

  // 1. Outcomes that need no planning.
  const WorldChecker checker(world);
  std::string message;
  if (std::optional<Outcome> o = EndpointOutcome(checker, robot, query, &message)) {
    return finish(*o, std::move(message));
  }
  if (GoalSatisfied(query.goal, query.start)) {
    result.trajectory.states = {query.start};
    result.stats.first_solution_s = run.Elapsed();
    result.stats.first_solution_iteration = 0;
    result.stats.cost_trace.push_back({*result.stats.first_solution_s, 0, 0.0});
    if (on_improvement) on_improvement(result.stats.cost_trace.back(), result.trajectory);
    return finish(Outcome::kExactSolution, "the start satisfies the goal");
  }

  // 2. The planner and its problem.
  oc::SpaceInformationPtr si = MakeSpace(checker, robot);
  absl::StatusOr<std::unique_ptr<PlannerAdapter>> made = MakePlanner(world, valid, si);
  if (!made.ok()) return finish(Outcome::kNoSolution, std::string(made.status().message()));
  PlannerAdapter& planner = **made;
  si->setup();
  std::shared_ptr<const map::CostToGo> cost_to_go = MapCostToGo(world, checker, query, planner);
  result.stats.lower_bound_s = ProblemLowerBoundS(world, checker, query, cost_to_go.get());
  if (query.target_cost_ratio != 0.0) {
    run.target_cost_s = query.target_cost_ratio * result.stats.lower_bound_s;
  }
  auto goal = std::make_shared<SpecGoal>(si, robot, query.goal, std::move(cost_to_go));
  const ob::ProblemDefinitionPtr pdef = MakeProblem(si, robot, query.start, goal);
  Improvements improvements;
  improvements.trace = &result.stats.cost_trace;
  planner.Attach(goal.get(),
                 Hooks(world, checker, query.goal, &run, on_improvement, &improvements));
  std::optional<WarmPrefix> warm;
  if (query.warm_start.has_value()) {
    warm = ValidWarmPrefix(world, checker, query.start, query.goal, *query.warm_start);
    planner.SetWarmStart(WarmEdges(warm->trajectory));
  }
  planner.planner()->setProblemDefinition(pdef);
  planner.planner()->setup();

  // 3. Solve.
  const ob::PlannerStatus status = planner.planner()->solve(PlannerStop(&run, &planner, stop));

  // 4. Statistics and the solution.
  result.stats.iterations = run.iterations;
  result.stats.first_solution_s =
      improvements.first_time_s ? improvements.first_time_s : run.first_solution_s;
  result.stats.first_solution_iteration = run.first_solution_iteration;
  result.stats.tree_size = planner.tree_size();
  planner.AddStats(&result.stats);
  message = absl::StrCat("planner status: ", status.asString());
  if (run.reached_target) {
    absl::StrAppend(
        &message, absl::StrFormat("; stopped early: cost within target_cost_ratio %g of the lower "
                                  "bound %.2f s",
                                  query.target_cost_ratio, result.stats.lower_bound_s));
  }
  if (planner.hit_node_cap()) {
    absl::StrAppend(&message, "; stopped early: the tree reached its cap of ", query.max_tree_nodes,
                    " nodes (max_tree_nodes, the plan's memory bound)");
  }
  Outcome outcome = TakeSolution(world, *pdef, query.goal, improvements.checked, &result, &message);
  if (status == ob::PlannerStatus::INVALID_START) {
    // OMPL's planners ask every state, the start too, to keep the step margin (DIRT does not).
    outcome = Outcome::kStartInvalid;
    absl::StrAppend(&message,
                    absl::StrFormat("; the start is closer to the map or a static "
                                    "request obstacle than radius + step margin %.3f m, "
                                    "which planner %s asks of every state (dirt does not)",
                                    checker.radius_m() + StepMarginM(robot), query.planner));
  }
  if (!result.trajectory.empty()) {
    const dynamics::State& end = result.trajectory.states.back();
    result.stats.goal_distance_m = std::hypot(end.x - query.goal.x_m, end.y - query.goal.y_m);
    result.stats.cost_s = result.trajectory.cost_s();
    if (outcome == Outcome::kExactSolution && !planner.reports_improvements()) {
      // A planner that reports no improvements (OMPL's): its one solution is the trace.
      result.stats.cost_trace.push_back({run.first_solution_s.value_or(run.Elapsed()),
                                         run.first_solution_iteration.value_or(0),
                                         result.stats.cost_s});
      if (on_improvement) on_improvement(result.stats.cost_trace.back(), result.trajectory);
    }
  }
  if (run.cancelled) outcome = Outcome::kCancelled;
  result.outcome = outcome;
  if (warm.has_value()) KeepWarmStart(world, query, *warm, &result, &message);
  return finish(result.outcome, std::move(message));
}

absl::Status ValidateTrajectory(const PlanWorld& world, const Trajectory& t, const GoalSpec* goal) {
  const dynamics::Robot& robot = world.robot;
  if (t.states.empty()) return absl::InvalidArgumentError("trajectory: no states");
  if (t.controls.size() + 1 != t.states.size() || t.steps.size() != t.controls.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "trajectory: %d states, %d controls, %d durations (need states = controls + 1 = "
        "durations + 1)",
        t.states.size(), t.controls.size(), t.steps.size()));
  }
  if (t.step_s != robot.step_s()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "trajectory.step_s: %g differs from the robot's %g", t.step_s, robot.step_s()));
  }
  if (absl::Status s = CheckState("trajectory.states[0]", robot, t.states[0]); !s.ok()) return s;
  const WorldChecker checker(world);
  if (!checker.StateFree(robot, t.states[0])) {
    return absl::InvalidArgumentError("trajectory.states[0]: in collision or out of bounds");
  }
  std::vector<dynamics::State> steps;
  long start_steps = 0;  // of segment i, from the trajectory's start (t = 0)
  for (std::size_t i = 0; i < t.controls.size(); ++i) {
    const dynamics::Control& u = t.controls[i];
    const dynamics::Control clamped = robot.ClampControl(u);
    if (!Finite(u.left) || !Finite(u.right) || clamped.left != u.left || clamped.right != u.right) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "trajectory.controls[%d]: (%g, %g) is outside the bounds", i, u.left, u.right));
    }
    if (t.steps[i] < 1) {
      return absl::InvalidArgumentError(
          absl::StrFormat("trajectory.steps[%d]: %d is not >= 1", i, t.steps[i]));
    }
    const dynamics::State end = robot.Propagate(t.states[i], u, t.steps[i], &steps);
    const dynamics::State& want = t.states[i + 1];
    if (end.x != want.x || end.y != want.y || end.theta != want.theta ||
        end.v_left != want.v_left || end.v_right != want.v_right) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "trajectory.states[%d]: re-propagation gives (%.17g, %.17g, %.17g), stored (%.17g, "
          "%.17g, %.17g)",
          i + 1, end.x, end.y, end.theta, want.x, want.y, want.theta));
    }
    if (!checker.PathFree(steps)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("trajectory.controls[%d]: the robot collides along this segment", i));
    }
    if (!checker.SceneStepsFree(steps, start_steps)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "trajectory.controls[%d]: the robot may touch a request obstacle between %g s and %g s",
          i, start_steps * t.step_s, (start_steps + t.steps[i]) * t.step_s));
    }
    start_steps += t.steps[i];
  }
  if (goal != nullptr) {
    double d = 0.0;
    if (!GoalSatisfied(*goal, t.states.back(), &d)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "trajectory: the last state is %.3f m from the goal (tolerance %.3f m) or misses its "
          "heading / wheel speeds",
          d, goal->tolerance_m));
    }
  }
  return absl::OkStatus();
}

}  // namespace lcplan::plan
