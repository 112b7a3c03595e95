#include "server/convert.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace lcplan::server {
namespace {

std::vector<double> StateValues(const dynamics::State& s, const dynamics::Robot& robot) {
  if (robot.state_dim() == 3) return {s.x, s.y, s.theta};
  return {s.x, s.y, s.theta, s.v_left, s.v_right};
}

absl::Status CheckFinite(double v, std::string_view field) {
  if (std::isfinite(v)) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s is %s", field, std::isnan(v) ? "NaN" : "inf"));
}

absl::Status CheckLength(std::string_view value, int max_bytes, std::string_view field) {
  if (value.size() <= static_cast<size_t>(max_bytes)) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s is %d bytes long; at most %d", field, value.size(), max_bytes));
}

}  // namespace

absl::Status CheckPlanRequestBounds(const v1::PlanRequest& request, const RequestLimits& limits) {
  if (absl::Status s = CheckLength(request.request_id(), limits.max_request_id_bytes, "request_id");
      !s.ok()) {
    return s;
  }
  for (const char c : request.request_id()) {
    if (c < 0x20 || c > 0x7e) {
      return absl::InvalidArgumentError(
          absl::StrFormat("request_id contains byte 0x%02x; only printable ASCII is allowed",
                          static_cast<unsigned char>(c)));
    }
  }
  for (auto [value, field] :
       {std::pair{&request.map(), "map"}, std::pair{&request.model(), "model"},
        std::pair{&request.planner(), "planner"}}) {
    if (absl::Status s = CheckLength(*value, limits.max_name_bytes, field); !s.ok()) return s;
  }
  if (request.planner_params_size() > limits.max_planner_params) {
    return absl::InvalidArgumentError(absl::StrFormat("planner_params has %d entries; at most %d",
                                                      request.planner_params_size(),
                                                      limits.max_planner_params));
  }
  for (const auto& [key, value] : request.planner_params()) {
    if (absl::Status s = CheckLength(key, limits.max_param_key_bytes, "planner_params key");
        !s.ok()) {
      return s;
    }
    if (absl::Status s = CheckLength(value, limits.max_param_value_bytes,
                                     absl::StrCat("planner_params[", key, "]"));
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

absl::Status CheckPredictRequestBounds(const v1::PredictRequest& request,
                                       const RequestLimits& limits) {
  return CheckLength(request.model(), limits.max_name_bytes, "model");
}

std::vector<std::string> StateNames(const dynamics::Robot& robot) {
  std::vector<std::string> names = {"x_m", "y_m", "theta_rad"};
  if (robot.state_dim() == 5) {
    names.push_back("v_left_mps");
    names.push_back("v_right_mps");
  }
  return names;
}

std::vector<std::string> ControlNames(const dynamics::Robot& robot) {
  if (robot.state_dim() == 3) return {"v_left_mps", "v_right_mps"};
  return {"a_left_mps2", "a_right_mps2"};
}

absl::StatusOr<dynamics::State> StateFromProto(const v1::State& proto, const dynamics::Robot& robot,
                                               std::string_view field) {
  // Field names are formatted only for an error: Predict converts up to 4096 states per call.
  if (proto.values_size() != robot.state_dim()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s has %d values; the model's %s state needs %d (%s)", field,
                        proto.values_size(), dynamics::SystemName(robot.system()),
                        robot.state_dim(), absl::StrJoin(StateNames(robot), ", ")));
  }
  for (int i = 0; i < proto.values_size(); ++i) {
    if (!std::isfinite(proto.values(i))) {
      return CheckFinite(proto.values(i), absl::StrFormat("%s.%s", field, StateNames(robot)[i]));
    }
  }
  dynamics::State state{proto.values(0), proto.values(1), proto.values(2)};
  if (robot.state_dim() == 5) {
    state.v_left = proto.values(3);
    state.v_right = proto.values(4);
  }
  return state;
}

void StateToProto(const dynamics::State& state, const dynamics::Robot& robot, v1::State* proto) {
  for (double v : StateValues(state, robot)) proto->add_values(v);
}

absl::StatusOr<plan::PlanQuery> QueryFromRequest(const v1::PlanRequest& request,
                                                 const dynamics::Robot& robot, std::uint64_t seed) {
  const plan::PlanQuery defaults;
  plan::PlanQuery q;
  q.planner = request.planner();
  // Out-of-range blossoms stay out of range (1..64 is checked by ValidateQuery) without overflow.
  q.blossom = request.blossom() == 0
                  ? defaults.blossom
                  : static_cast<int>(std::min<uint32_t>(request.blossom(), 1u << 20));
  q.params = {request.planner_params().begin(), request.planner_params().end()};
  absl::StatusOr<dynamics::State> start = StateFromProto(request.start(), robot, "start");
  if (!start.ok()) return start.status();
  q.start = *start;

  const v1::Goal& g = request.goal();
  for (auto [v, name] : {std::pair{g.x_m(), "goal.x_m"}, std::pair{g.y_m(), "goal.y_m"},
                         std::pair{g.tolerance_m(), "goal.tolerance_m"},
                         std::pair{g.heading_tolerance_rad(), "goal.heading_tolerance_rad"}}) {
    absl::Status s = CheckFinite(v, name);
    if (!s.ok()) return s;
  }
  q.goal.x_m = g.x_m();
  q.goal.y_m = g.y_m();
  q.goal.tolerance_m = g.tolerance_m() == 0.0 ? defaults.goal.tolerance_m : g.tolerance_m();
  q.goal.heading_tolerance_rad = g.heading_tolerance_rad() == 0.0
                                     ? defaults.goal.heading_tolerance_rad
                                     : g.heading_tolerance_rad();
  if (g.has_theta_rad()) {
    absl::Status s = CheckFinite(g.theta_rad(), "goal.theta_rad");
    if (!s.ok()) return s;
    q.goal.theta_rad = g.theta_rad();
  }
  if (g.has_wheel_speed_tolerance_mps()) {
    absl::Status s = CheckFinite(g.wheel_speed_tolerance_mps(), "goal.wheel_speed_tolerance_mps");
    if (!s.ok()) return s;
    if (robot.state_dim() != 5) {
      return absl::InvalidArgumentError(
          "goal.wheel_speed_tolerance_mps is set, but the model is first order (no wheel speeds)");
    }
    q.goal.wheel_speed_tolerance_mps = g.wheel_speed_tolerance_mps();
  }
  q.budget_ms = request.budget_ms();  // checked (finite, > 0) by plan::ValidQuery::Create
  q.max_iterations = request.max_iterations();
  q.seed = request.has_seed() ? request.seed() : seed;
  q.stop_at_first_solution = request.stop_at_first_solution();
  q.target_cost_ratio = request.target_cost_ratio();  // checked by plan::ValidQuery::Create
  return q;
}

namespace {

absl::StatusOr<scene::ObstacleSpec> ObstacleFromProto(const v1::Obstacle& o, int index) {
  scene::ObstacleSpec spec;
  spec.id = o.id();
  switch (o.shape_case()) {
    case v1::Obstacle::kDisc:
      spec.shape = scene::ShapeKind::kDisc;
      spec.centre = {o.disc().x_m(), o.disc().y_m()};
      spec.radius_m = o.disc().radius_m();
      break;
    case v1::Obstacle::kPolygon:
      spec.shape = scene::ShapeKind::kPolygon;
      for (const v1::Point2& p : o.polygon().vertices())
        spec.vertices.push_back({p.x_m(), p.y_m()});
      break;
    case v1::Obstacle::SHAPE_NOT_SET:
      return absl::InvalidArgumentError(
          absl::StrFormat("obstacles[%d]: no shape (set disc or polygon)", index));
  }
  switch (o.motion_case()) {
    case v1::Obstacle::kVelocity:
      spec.motion = scene::MotionKind::kVelocity;
      spec.vx_mps = o.velocity().vx_mps();
      spec.vy_mps = o.velocity().vy_mps();
      break;
    case v1::Obstacle::kPath:
      spec.motion = scene::MotionKind::kPath;
      for (const v1::TimedPoint& p : o.path().points()) {
        spec.path.push_back({p.t_s(), p.x_m(), p.y_m()});
      }
      break;
    case v1::Obstacle::MOTION_NOT_SET:
      spec.motion = scene::MotionKind::kStatic;
      break;
  }
  return spec;
}

scene::OccupancySpec OccupancyFromProto(const v1::OccupancyGrid& g) {
  scene::OccupancySpec spec;
  spec.origin_x_m = g.origin_x_m();
  spec.origin_y_m = g.origin_y_m();
  spec.resolution_m = g.resolution_m();
  spec.width = g.width();
  spec.height = g.height();
  spec.data.assign(g.data().begin(), g.data().end());
  spec.occupied_threshold = static_cast<int>(std::min<std::uint32_t>(g.occupied_threshold(), 1000));
  return spec;
}

}  // namespace

absl::StatusOr<scene::SceneSpec> SceneSpecFromRequest(const v1::PlanRequest& request) {
  scene::SceneSpec spec;
  spec.safety_margin_m = request.safety_margin_m();
  if (request.start().values_size() >= 2) {
    spec.start = scene::Point{request.start().values(0), request.start().values(1)};
  }
  for (int i = 0; i < request.obstacles_size(); ++i) {
    absl::StatusOr<scene::ObstacleSpec> o = ObstacleFromProto(request.obstacles(i), i);
    if (!o.ok()) return o.status();
    spec.obstacles.push_back(*std::move(o));
  }
  if (request.has_occupancy()) spec.occupancy = OccupancyFromProto(request.occupancy());
  return spec;
}

absl::StatusOr<SamplePeriod> SamplePeriodFromRequest(const v1::PlanRequest& request,
                                                     const dynamics::Robot& robot,
                                                     const SampleLimits& limits) {
  const double period_s = request.sample_period_s();
  if (period_s == 0.0) return SamplePeriod{};
  if (absl::Status s = CheckFinite(period_s, "sample_period_s"); !s.ok()) return s;
  const double step_s = robot.step_s();
  const double steps = period_s / step_s;
  const double whole = std::round(steps);
  if (period_s < 0.0 || period_s > limits.max_period_s || whole < 1.0 ||
      std::abs(steps - whole) > 1e-9 * whole) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "sample_period_s is %g s; it must be 0 (off) or a whole multiple of the model's step "
        "%g s in [%g, %g] s",
        period_s, step_s, step_s, limits.max_period_s));
  }
  return SamplePeriod{period_s, static_cast<int>(whole)};
}

absl::Status SamplesToProto(const plan::Trajectory& trajectory, const dynamics::Robot& robot,
                            const SamplePeriod& period, const SampleLimits& limits,
                            v1::Trajectory* proto) {
  if (!period.on() || trajectory.empty()) return absl::OkStatus();
  const std::size_t count = plan::SampleCount(trajectory, period.period_steps);
  if (count > static_cast<std::size_t>(limits.max_samples)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "sample_period_s %g s over the %.1f s trajectory gives %d samples, more than the %d an "
        "answer may carry; ask with sample_period_s >= %g s",
        period.period_s, trajectory.cost_s(), count, limits.max_samples,
        std::ceil(trajectory.cost_s() / (limits.max_samples - 2) / robot.step_s()) *
            robot.step_s()));
  }
  for (const plan::TimedState& t :
       plan::SampleTrajectory(trajectory, robot, period.period_s, period.period_steps)) {
    v1::TimedState* out = proto->add_samples();
    out->set_time_s(t.time_s);
    StateToProto(t.state, robot, out->mutable_state());
  }
  return absl::OkStatus();
}

v1::Outcome OutcomeToProto(plan::Outcome outcome) {
  switch (outcome) {
    case plan::Outcome::kExactSolution:
      return v1::OUTCOME_EXACT_SOLUTION;
    case plan::Outcome::kApproximateSolution:
      return v1::OUTCOME_APPROXIMATE_SOLUTION;
    case plan::Outcome::kNoSolution:
      return v1::OUTCOME_NO_SOLUTION;
    case plan::Outcome::kStartInvalid:
      return v1::OUTCOME_START_INVALID;
    case plan::Outcome::kGoalInvalid:
      return v1::OUTCOME_GOAL_INVALID;
    case plan::Outcome::kCancelled:
      return v1::OUTCOME_CANCELLED;
  }
  return v1::OUTCOME_UNSPECIFIED;
}

void TrajectoryToProto(const plan::Trajectory& trajectory, const dynamics::Robot& robot,
                       v1::Trajectory* proto) {
  proto->Clear();
  proto->set_step_s(trajectory.step_s);
  for (const dynamics::State& s : trajectory.states) StateToProto(s, robot, proto->add_states());
  for (const dynamics::Control& u : trajectory.controls) {
    v1::Control* c = proto->add_controls();
    c->add_values(u.left);
    c->add_values(u.right);
  }
  for (int steps : trajectory.steps) proto->add_durations_s(steps * trajectory.step_s);
}

absl::StatusOr<plan::Trajectory> TrajectoryFromProto(const v1::Trajectory& proto,
                                                     const dynamics::Robot& robot,
                                                     std::string_view field) {
  if (!(proto.step_s() > 0.0) || !std::isfinite(proto.step_s())) {
    return absl::InvalidArgumentError(absl::StrFormat("%s.step_s is %g", field, proto.step_s()));
  }
  if (proto.controls_size() != proto.durations_s_size() ||
      (proto.controls_size() > 0 && proto.states_size() != proto.controls_size() + 1)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s has %d states, %d controls and %d durations", field,
                        proto.states_size(), proto.controls_size(), proto.durations_s_size()));
  }
  plan::Trajectory t;
  t.step_s = proto.step_s();
  for (int i = 0; i < proto.states_size(); ++i) {
    absl::StatusOr<dynamics::State> s =
        StateFromProto(proto.states(i), robot, absl::StrFormat("%s.states[%d]", field, i));
    if (!s.ok()) return s.status();
    t.states.push_back(*s);
  }
  for (int i = 0; i < proto.controls_size(); ++i) {
    const v1::Control& c = proto.controls(i);
    if (c.values_size() != 2 || !std::isfinite(c.values(0)) || !std::isfinite(c.values(1))) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s.controls[%d] is not two finite values", field, i));
    }
    const double steps = proto.durations_s(i) / t.step_s;
    const double whole = std::round(steps);
    if (!std::isfinite(steps) || whole < 1 || std::abs(steps - whole) > 1e-6) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s.durations_s[%d] = %g s is not a whole number of %g s steps", field, i,
                          proto.durations_s(i), t.step_s));
    }
    t.controls.push_back({c.values(0), c.values(1)});
    t.steps.push_back(static_cast<int>(whole));
  }
  return t;
}

void SampleToProto(const plan::CostSample& sample, v1::CostSample* proto) {
  proto->set_time_s(sample.time_s);
  proto->set_iteration(sample.iteration);
  proto->set_cost_s(sample.cost_s);
}

void ResultToResponse(const plan::PlanResult& result, const dynamics::Robot& robot,
                      double effective_budget_ms, v1::PlanResponse* response) {
  response->set_outcome(OutcomeToProto(result.outcome));
  response->set_message(result.message);
  if (!result.trajectory.empty()) {
    TrajectoryToProto(result.trajectory, robot, response->mutable_trajectory());
  }
  const plan::PlanStats& st = result.stats;
  v1::PlanStatistics* out = response->mutable_statistics();
  out->set_iterations(st.iterations);
  out->set_tree_size(st.tree_size);
  if (st.first_solution_s) out->set_first_solution_s(*st.first_solution_s);
  if (st.first_solution_iteration) out->set_first_solution_iteration(*st.first_solution_iteration);
  out->set_cost_s(st.cost_s);
  out->set_elapsed_s(st.elapsed_s);
  out->set_effective_budget_ms(effective_budget_ms);
  for (const plan::CostSample& c : st.cost_trace) SampleToProto(c, out->add_cost_trace());
  out->set_goal_distance_m(st.goal_distance_m);
  out->set_straight_line_bound_s(st.straight_line_bound_s);
  out->set_lower_bound_s(st.lower_bound_s);
  v1::RefineStatistics* refine = out->mutable_refinement();
  refine->set_attempts(st.refine_attempts);
  refine->set_accepted(st.refine_accepted);
  refine->set_saved_s(st.refine_saved_s);
  refine->set_time_s(st.refine_time_s);
  if (result.warm_start.outcome != plan::WarmOutcome::kNone) {
    WarmStartToProto(result.warm_start, robot, response->mutable_warm_start());
  }
}

void WarmStartToProto(const plan::WarmStartReport& report, const dynamics::Robot& robot,
                      v1::WarmStartReport* proto) {
  switch (report.outcome) {
    case plan::WarmOutcome::kNone:
      proto->set_outcome(v1::WARM_START_NONE);
      break;
    case plan::WarmOutcome::kKept:
      proto->set_outcome(v1::WARM_START_KEPT);
      break;
    case plan::WarmOutcome::kReplacedCheaper:
      proto->set_outcome(v1::WARM_START_REPLACED_CHEAPER);
      break;
    case plan::WarmOutcome::kReplacedInvalid:
      proto->set_outcome(v1::WARM_START_REPLACED_INVALID);
      break;
  }
  proto->set_valid_steps(static_cast<std::uint32_t>(report.valid_steps));
  proto->set_valid_duration_s(static_cast<double>(report.valid_steps) * robot.step_s());
  proto->set_cost_s(report.outcome == plan::WarmOutcome::kReplacedInvalid ? 0.0 : report.cost_s);
  proto->set_reason(report.reason);
}

absl::Status WarmStartFromRequest(const v1::PlanRequest& request, const plan::PlanWorld& world,
                                  plan::PlanQuery* query) {
  if (!request.has_warm_start()) {  // with one, plan::WarmStartFrom checks both
    if (request.warm_start_offset_s() != 0.0) {
      return absl::InvalidArgumentError("warm_start_offset_s: set without a warm_start");
    }
    if (!std::isfinite(request.switch_margin()) || request.switch_margin() < 0.0 ||
        request.switch_margin() >= 1.0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("switch_margin: %g is outside [0, 1)", request.switch_margin()));
    }
    return absl::OkStatus();
  }
  absl::StatusOr<plan::Trajectory> t =
      TrajectoryFromProto(request.warm_start(), world.robot, "warm_start");
  if (!t.ok()) return t.status();
  absl::StatusOr<plan::WarmStart> warm =
      plan::WarmStartFrom(world, *t, request.warm_start_offset_s(), request.switch_margin());
  if (!warm.ok()) return warm.status();
  query->warm_start = *std::move(warm);
  return absl::OkStatus();
}

}  // namespace lcplan::server
