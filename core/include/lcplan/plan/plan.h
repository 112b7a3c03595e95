// Kinodynamic planning on a map bundle: one query in, one trajectory out.
//
// The planners (ListPlanners() gives their parameters):
//   dirt_rand  DIRT with blossom, random controls (uniform control, uniform whole-step duration).
//   dirt_lc    DIRT with blossom, learned controls towards waypoints sampled in the reachable set.
//   dirt_ma    DIRT with blossom, first blossom edge towards the medial-axis waypoint (U_int),
//              the rest as dirt_lc.
//   rrt_lc     OMPL's control RRT with the learned controller as its DirectedControlSampler.
//   sst        OMPL 1.5.2's control SST, untouched. Note: it samples plain random controls (not
//              the DirectedControlSampler) and optimises path length (endpoint distance), not
//              duration; its beaten witness representatives are never pruned (a bug of
//              OMPL 1.5.2's SST::solve). Reported cost_s is still the duration.
//   rrt        OMPL's control RRT with SimpleDirectedControlSampler(k = blossom), untouched.
//
// Costs are durations: cost_s = sum(steps) * step_s (0.1 s). The straight-line bound is
// max(0, distance to the goal position - tolerance_m) / robot.max_speed_mps(); the DIRT heuristic
// is that distance's shortest time when the second-order robot must first speed up from its
// current body speed (SpeedAwareBoundS in core/plan/goal.h; the same bound for first order).
//
// Thread-safety: every function here may run concurrently on the same PlanWorld from any number
// of threads; a PlanWorld is read-only once built (its members are immutable, shared).
// Determinism: for the DIRT planners the same query (same seed) with an iteration cap and no
// time limit reached gives an identical result on every run and thread. OMPL's own planners
// (sst, rrt, rrt_lc) draw from OMPL's process-wide seed sequence, so they are not repeatable
// per query in OMPL 1.5.2 (their results are valid, just not reproducible).
#ifndef LCPLAN_PLAN_PLAN_H_
#define LCPLAN_PLAN_PLAN_H_

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"

namespace lcplan::bundle {
class Bundle;
}  // namespace lcplan::bundle
namespace lcplan::learn {
class Controller;
}  // namespace lcplan::learn
namespace lcplan::scene {
class Scene;
struct SceneSpec;
struct SceneLimits;
}  // namespace lcplan::scene

namespace lcplan::plan {

// Mirrors lcplan.v1.Outcome (values differ: there is no UNSPECIFIED here).
enum class Outcome {
  kExactSolution,        // the trajectory reaches the goal within its tolerances
  kApproximateSolution,  // ends as close to the goal as the planner got; never a success
  kNoSolution,           // no trajectory left the start before the budget / cap ran out
  kStartInvalid,         // start collides with the map or is outside the robot's bounds
  kGoalInvalid,          // the goal position collides with the map
  kCancelled,            // cancelled; the best trajectory so far is returned
};
// "exact_solution", "approximate_solution", ...
const char* OutcomeName(Outcome outcome);

// Where the robot must arrive. Mirrors lcplan.v1.Goal (0 defaults resolved by the caller).
struct GoalSpec {
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 0.5;  // position tolerance, metres, > 0
  // Heading, radians; checked only when set, with heading_tolerance_rad (> 0).
  std::optional<double> theta_rad;
  double heading_tolerance_rad = 0.5235987755982988;  // pi / 6
  // Second order only: when set, both wheel speeds must end within this of zero, m/s (>= 0).
  std::optional<double> wheel_speed_tolerance_mps;
};

// True iff `s` satisfies `goal` (position strictly within tolerance_m, heading / wheel speeds when
// set). Distance to the goal position in metres into *distance_m when non-null.
bool GoalSatisfied(const GoalSpec& goal, const dynamics::State& s, double* distance_m = nullptr);

// What is left of an earlier answer's trajectory, to apply from the query's start (replanning;
// mirrors PlanRequest.warm_start / switch_margin; WarmStartFrom makes one). Plan() re-propagates
// the controls from the start, keeps the longest prefix of whole steps that is valid in the world
// (with the planner's own edge check, the scene at each step's time), seeds DIRT's tree with it
// and, when it reaches the goal, takes it as the incumbent from iteration 0.
struct WarmStart {
  std::vector<dynamics::Control> controls;
  std::vector<int> steps;      // whole steps per control, each >= 1
  double switch_margin = 0.0;  // [0, 1): the answer stays the warm start unless cheaper by more
};

// Blossom sizes of a query (PlanQuery::blossom): DIRT's edges at a node's first expansion, rrt's k.
inline constexpr int kMinBlossom = 1;
inline constexpr int kMaxBlossom = 64;
inline constexpr int kDefaultBlossom = 8;

// One planning problem and how to solve it. Mirrors lcplan.v1.PlanRequest; its defaults are the
// defaults of the request's "0 means default" fields.
struct PlanQuery {
  std::string planner = "dirt_ma";  // one of ListPlanners()
  int blossom = kDefaultBlossom;    // kMinBlossom..kMaxBlossom: blossom size (DIRT), k (rrt)
  // Further planner parameters by name, values as text (ListPlanners() names them).
  std::map<std::string, std::string> params;
  dynamics::State start;  // wheel speeds ignored (must be 0 or finite) for first order
  GoalSpec goal;
  // > 0, wall time: the budget of Plan(world, query, cancelled, ...); a caller that hands Plan a
  // Termination of its own (the server: the effective budget) sets the deadline there.
  double budget_ms = 1000.0;
  std::uint64_t max_iterations = 0;  // 0 = no cap
  // Nodes the planner's tree may hold, 0 = no cap: a plan's memory bound. A plan that reaches it
  // stops there with its best solution (exact, else approximate) and its message says so.
  std::uint64_t max_tree_nodes = 0;
  std::uint64_t seed = 1;
  bool stop_at_first_solution = false;
  std::optional<WarmStart> warm_start;  // DIRT planners only
  // 0 = off, else >= 1 (DIRT planners only): stop at the first exact solution whose cost is at
  // most target_cost_ratio * PlanStats::lower_bound_s (the answer is then that good, provably).
  double target_cost_ratio = 0.0;
};

// What became of a query's warm start (mirrors lcplan.v1.WarmStartOutcome).
enum class WarmOutcome {
  kNone,             // the query had none
  kKept,             // the answer is the warm start: nothing cheaper by more than the margin
  kReplacedCheaper,  // it reaches the goal, but something cheaper by more than the margin won
  kReplacedInvalid,  // its remainder no longer reaches the goal in this world
};
// "none", "kept", "replaced_cheaper", "replaced_invalid".
const char* WarmOutcomeName(WarmOutcome outcome);

struct WarmStartReport {
  WarmOutcome outcome = WarmOutcome::kNone;
  long valid_steps = 0;  // of the remainder, from the start, that stayed valid
  double cost_s = 0.0;   // the valid prefix's duration (its cost when it reaches the goal)
  std::string reason;
};

// A piecewise-constant-control trajectory: applying controls[i] for steps[i] * step_s from
// states[i] reaches states[i + 1] bit for bit (Robot::Propagate). |states| = |controls| + 1 =
// |steps| + 1 when non-empty; empty for NO_SOLUTION, START_INVALID, GOAL_INVALID.
struct Trajectory {
  std::vector<dynamics::State> states;
  std::vector<dynamics::Control> controls;
  std::vector<int> steps;  // whole propagation steps per control, each >= 1
  double step_s = 0.1;

  // Total duration, seconds: sum(steps) * step_s.
  double cost_s() const;
  bool empty() const { return controls.empty(); }
};

// A state of a trajectory at a time since the trajectory's start.
struct TimedState {
  double time_s = 0.0;
  dynamics::State state;
};

// How many states SampleTrajectory(trajectory, period_steps) returns: one every period_steps
// steps from the start (included), plus the last state when the total is not a multiple; 0 for
// an empty trajectory. REQUIRES: period_steps >= 1.
std::size_t SampleCount(const Trajectory& trajectory, int period_steps);

// The states of `trajectory` every period_steps propagation steps (REQUIRES: >= 1 and
// period_s == period_steps * trajectory.step_s up to rounding; the caller checks it), made by
// re-propagating controls[i] from states[i] with robot.Propagate: sample k is the state after
// k * period_steps steps from the start, at time_s = k * period_s exactly. The last sample is
// always the trajectory's last state (bit for bit), at time_s = cost_s() when the total number of
// steps is not a multiple of period_steps. Empty for an empty trajectory. `robot` must be the
// dynamics the trajectory was made with (ValidateTrajectory passes).
std::vector<TimedState> SampleTrajectory(const Trajectory& trajectory, const dynamics::Robot& robot,
                                         double period_s, int period_steps);

// One point of the anytime cost curve.
struct CostSample {
  double time_s = 0.0;          // since planning started
  std::uint64_t iteration = 0;  // planner iteration at which the solution was found
  double cost_s = 0.0;          // duration of the solution
};

// Most inputs of a learned controller (= learn::kMaxFeatures: second order's seven).
inline constexpr int kModelHealthInputs = 7;
// Upper bounds of ModelHealthStats' miss histogram, metres: from a hundredth of the paper's
// epsilon_E to beyond any one edge's reach (3.5 m for the shipped robots).
inline constexpr std::array<double, 10> kModelHealthMissBucketsM = {0.01, 0.02, 0.05, 0.1, 0.2,
                                                                    0.5,  1.0,  2.0,  5.0, 10.0};

// How the learned controller's edges fared in one plan (dirt_lc, dirt_ma; all zero for the other
// planners), for watching a model in production. Filled by the learned expanders
// (core/plan/expanders/learned_expanders.h), reported through PlannerAdapter::AddStats.
struct ModelHealthStats {
  // Learned edges proposed (one controller query each), and those of them with a network input
  // outside the model's training range (learn::Controller::OutOfRangeInput); by_input counts each
  // such query under its first input outside, index in the model's input order.
  std::uint64_t queries = 0;
  std::uint64_t out_of_range = 0;
  std::array<std::uint64_t, kModelHealthInputs> out_of_range_by_input{};
  // Every kModelHealthMeasureEvery-th learned edge (counted per expander, no randomness) is
  // propagated and its end compared with the waypoint it aimed at: how many were measured, how
  // many ended within the paper's epsilon (dynamics::PaperEpsilon, every part), and a histogram
  // of their position miss d_E: miss_counts[i] edges missed by at most
  // kModelHealthMissBucketsM[i] metres and more than the bound before (the last: more than every
  // bound), miss_sum_m their total, metres. Fixed size: a long plan keeps no list.
  std::uint64_t measured = 0;
  std::uint64_t within_epsilon = 0;
  std::array<std::uint64_t, kModelHealthMissBucketsM.size() + 1> miss_counts{};
  double miss_sum_m = 0.0;
  // Counts one controller query whose first input outside the training range is
  // out_of_range_input (-1: none; learn::Prediction::out_of_range_input).
  void AddQuery(int out_of_range_input);
  // Adds one measured edge's miss, metres.
  void AddMiss(double miss_m);
};

struct PlanStats {
  std::uint64_t iterations = 0;  // node selections / expansions (ptc evaluations for OMPL's)
  std::uint64_t tree_size = 0;   // nodes in the tree at the end (OMPL planners: nodes added)
  std::optional<double> first_solution_s;
  std::optional<std::uint64_t> first_solution_iteration;
  double cost_s = 0.0;  // of the returned trajectory (0 when empty)
  // Wall time of Plan(), from the start of its Termination's clock (Termination::started; Plan's
  // own start for one without). The times below count from there too.
  double elapsed_s = 0.0;
  // Every improvement of the exact solution, in order, costs strictly decreasing. For sst / rrt /
  // rrt_lc (OMPL planners do not report improvements with their controls) it holds the final
  // solution only; first_solution_* still come from the first goal hit.
  std::vector<CostSample> cost_trace;
  double goal_distance_m = 0.0;        // trajectory end (or start when empty) to goal position
  double straight_line_bound_s = 0.0;  // see the header comment
  // An admissible lower bound on the cost of any valid trajectory of the query, seconds (>=
  // straight_line_bound_s): the shortest time to cover the map's cost-to-go distance from the
  // start (map::CostToGo, with the request's static obstacles and patch; the straight line without
  // a map or where the map shows no path), counting the second-order robot's speed-up from its
  // start speed (SpeedAwareBoundS). cost_s / lower_bound_s is how far an answer can be from the
  // optimum at most. Computed within the plan's budget (the search stops at the start's cell).
  double lower_bound_s = 0.0;
  // DIRT's refinement attempts (planner parameter refine_every): made, accepted, the cost the
  // accepted ones took off the incumbents and the wall time they took, seconds (0 for other
  // planners).
  std::uint64_t refine_attempts = 0;
  std::uint64_t refine_accepted = 0;
  double refine_saved_s = 0.0;
  double refine_time_s = 0.0;
  // The learned controller's edges (dirt_lc, dirt_ma; empty for the other planners).
  ModelHealthStats model_health;
};

struct PlanResult {
  Outcome outcome = Outcome::kNoSolution;
  Trajectory trajectory;
  PlanStats stats;
  std::string message;  // human-readable detail of the outcome
  WarmStartReport warm_start;
};

// What planning happens in. Shared, immutable, borrowed by every Plan() call.
struct PlanWorld {
  // The map (grid, distance field, medial axis, ...). Required for Plan / ValidateTrajectory;
  // when null the world is an obstacle-free rectangle `free_extent_m` (tests, demos).
  std::shared_ptr<const bundle::Bundle> bundle;
  // The learned controller; required by dirt_lc, dirt_ma and rrt_lc only (else ValidateQuery
  // fails with FAILED_PRECONDITION). Its robot must match `robot`.
  std::shared_ptr<const learn::Controller> controller;
  // The robot's dynamics (the controller model's robot when there is one).
  dynamics::Robot robot{dynamics::FirstOrderParams{}};
  // Disc footprint radius, metres, for the obstacle-free world only (<= 0: 0.3 m). With a bundle
  // the radius is always the bundle's radius_m (its checker, free space and medial axis are built
  // for it).
  double radius_m = 0.0;
  // Used only when bundle is null: width and height of the free world, origin (0, 0).
  double free_width_m = 25.6;
  double free_height_m = 25.6;
  // What one request adds to the map (lcplan/scene/scene.h): obstacles in space and time and an
  // occupancy patch; null for none. Built for this world's robot (radius, top speed, step) by
  // the caller; every planner, the validator and the statistics see it. Moving obstacles need a
  // planner with PlannerInfo::timed (ValidQuery::Create refuses others).
  std::shared_ptr<const scene::Scene> scene;
};

// Sets world->scene to the scene of `spec` (null when spec is empty), built for the world's robot:
// its radius (the bundle's radius_m, else world->radius_m or 0.3 m), top speed and step, over the
// map's extent. INVALID_ARGUMENT naming the field (Scene::Create) otherwise, world unchanged.
absl::Status SetScene(PlanWorld* world, const scene::SceneSpec& spec,
                      const scene::SceneLimits& limits);

// The remainder of `trajectory` (an earlier answer for this world's model) after offset_s
// seconds (rounded to a whole step), as a WarmStart with `switch_margin`. INVALID_ARGUMENT naming
// the field ("warm_start.controls[2]: ...", "warm_start_offset_s: ...", "switch_margin: ...")
// when: it has no controls, its step_s is not the robot's, a control is not finite or outside the
// robot's bounds, a duration is < 1 step, a state does not re-propagate bit for bit from the one
// before it (a trajectory of another model or robot), the offset is not finite or outside
// [0, duration], or the margin is not finite or outside [0, 1). The world's obstacles are not
// checked here (Plan does, at this request's times).
absl::StatusOr<WarmStart> WarmStartFrom(const PlanWorld& world, const Trajectory& trajectory,
                                        double offset_s, double switch_margin);

// A planner parameter, OMPL declareParam style.
struct ParamInfo {
  std::string name;
  std::string type;  // "bool" (0/1/true/false), "int" or "double"
  std::string default_value;
  std::string range;  // OMPL range string, e.g. "0:1", "1:64", "0.:0.01:1."
  std::string description;
};
struct PlannerInfo {
  std::string name;
  std::string description;
  bool needs_controller = false;
  // Plans in time: every step of its trajectories is checked at its time, so it can plan among
  // moving obstacles (the DIRT planners; OMPL's plan without time).
  bool timed = false;
  std::vector<ParamInfo> params;  // accepted in PlanQuery::params (blossom is separate)
};
// The planners this library knows, in a fixed order.
const std::vector<PlannerInfo>& ListPlanners();
// The entry of ListPlanners() named `name`, or nullptr.
const PlannerInfo* FindPlanner(const std::string& name);

// The values of a planner's parameters for one query: every parameter ListPlanners() declares
// for it, the query's value where it gives one, else the default (bool values are 0 or 1). The
// planners read them through their declared fields (core/plan/params.h), never by a name typed
// twice.
class ParamValues {
 public:
  // The value of `name`. A name the planner does not declare is a programming error (a misspelt
  // key): it aborts, naming the key, instead of reading as 0.
  double Double(std::string_view name) const;
  bool Bool(std::string_view name) const { return Double(name) != 0.0; }
  void Set(std::string name, double value) { values_[std::move(name)] = value; }

 private:
  std::map<std::string, double, std::less<>> values_;
};

// A query that passed validation against a world, with its planner's parameters parsed: what
// Plan() takes, so a query is validated once, where it is made. Only Create() makes one. It
// keeps no reference to the world; plan it in the world it was validated against.
class ValidQuery {
 public:
  // Checks `query` against `world` without planning. INVALID_ARGUMENT naming the field for:
  // NaN/inf values, start outside the map or the robot's wheel-speed bounds, goal position
  // outside the map, tolerances <= 0, budget_ms <= 0 or not finite, blossom outside 1..64, an
  // unknown planner, an unknown parameter for that planner or a value it cannot parse / outside
  // its range. FAILED_PRECONDITION when the planner needs a controller and the world has none, or
  // the controller's robot differs from world.robot, or the controller's footprint radius differs
  // from the bundle's radius_m (whatever the planner). INVALID_ARGUMENT naming "obstacles" when the
  // world's scene has moving obstacles and the planner is not timed, naming "target_cost_ratio"
  // when it is not finite, neither 0 nor >= 1, or set for a planner that is not a DIRT one. A start
  // or goal in collision (with the map or the scene) is NOT an error (Plan reports it as an
  // outcome).
  static absl::StatusOr<ValidQuery> Create(const PlanWorld& world, PlanQuery query);

  const PlanQuery& query() const { return query_; }
  // The planner's parameters, typed, defaults filled in.
  const ParamValues& params() const { return params_; }

 private:
  ValidQuery(PlanQuery query, ParamValues params)
      : query_(std::move(query)), params_(std::move(params)) {}
  PlanQuery query_;
  ParamValues params_;
};

// ValidQuery::Create(world, query).status().
absl::Status ValidateQuery(const PlanWorld& world, const PlanQuery& query);

using CancelledFn = std::function<bool()>;
using ImprovementFn = std::function<void(const CostSample&, const Trajectory&)>;

// When a plan must stop besides its own limits (max_iterations, max_tree_nodes,
// stop_at_first_solution): a deadline on the steady clock and a cancellation poll. The caller
// builds it once (the server: from the call's cancellation when it admits the call, and the
// deadline from the effective budget when a worker starts it) and hands it to Plan, which polls
// Expired and Cancelled once per iteration.
// Thread-safety: Cancelled() may be called from any thread (it reads only what the constructor
// set; the poll must be thread-safe itself); StartMs must not run concurrently with Plan.
class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  // Never expires until StartMs sets a deadline; cancelled when `cancelled` (may be empty) says so.
  explicit Termination(CancelledFn cancelled = {}) : cancelled_(std::move(cancelled)) {}
  // Expires budget_ms of wall time from now (at once for budget_ms <= 0).
  static Termination AfterMs(double budget_ms, CancelledFn cancelled = {});

  // Starts the plan's clock now, with the deadline budget_ms of wall time from now.
  void StartMs(double budget_ms);
  // When StartMs was called (Plan's statistics count their times from it); empty before.
  std::optional<Clock::time_point> started() const { return started_; }
  // Clock::time_point::max() until StartMs.
  Clock::time_point deadline() const { return deadline_; }
  bool Expired(Clock::time_point now) const { return now >= deadline_; }
  bool Cancelled() const { return cancelled_ && cancelled_(); }

 private:
  std::optional<Clock::time_point> started_;
  Clock::time_point deadline_ = Clock::time_point::max();
  CancelledFn cancelled_;
};

// Plans `query` in `world` (the world it was validated against). Stops at the first of:
// stop.Expired(now), max_iterations, stop.Cancelled() (both polled once per iteration, so within
// one expansion; outcome kCancelled), the first exact solution if stop_at_first_solution
// (DIRT/sst; rrt and rrt_lc always stop at their first solution), the first exact solution within
// target_cost_ratio of the lower bound when set (the message says so). query.budget_ms is not read:
// the deadline is stop's. on_improvement (may be empty) is called from the calling thread for
// every improved exact solution.
// The promise: every returned non-empty trajectory passes ValidateTrajectory(world, trajectory,
// exact ? &goal : nullptr), and every trajectory passed to on_improvement passes
// ValidateTrajectory(world, trajectory, &goal); Plan checks each once, here, so callers need not
// (a planner's trajectory that fails is dropped: not reported, or returned as kNoSolution with an
// "internal error" message).
PlanResult Plan(const PlanWorld& world, const ValidQuery& query, const Termination& stop,
                const ImprovementFn& on_improvement);

// Plan(world, query, Termination::AfterMs(query.budget_ms, cancelled), on_improvement): the
// query's own budget from now. cancelled may be empty.
PlanResult Plan(const PlanWorld& world, const ValidQuery& query, const CancelledFn& cancelled,
                const ImprovementFn& on_improvement);

// Checks a trajectory: sizes consistent, step_s equal to the robot's, every steps[i] >= 1, the
// start within the robot's bounds, every control within bounds, re-propagating controls[i] for
// steps[i] from states[i] gives states[i + 1] bit for bit, every propagated step state is free of
// collision with the world's disc checker (world.radius_m), every step is free of the world's
// scene at its time (Scene::PathFree, the trajectory starting at t = 0), and, when goal is
// non-null, the last state satisfies it. INVALID_ARGUMENT naming the first offending index
// otherwise.
absl::Status ValidateTrajectory(const PlanWorld& world, const Trajectory& trajectory,
                                const GoalSpec* goal);

}  // namespace lcplan::plan

#endif  // LCPLAN_PLAN_PLAN_H_
