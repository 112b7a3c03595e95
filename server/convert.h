// Conversions between the lcplan.v1 messages and the core's plan / dynamics types. Request
// conversions check what only the wire format can get wrong (vector sizes, NaN/inf) and name the
// field; everything else is left to plan::ValidQuery::Create.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_SERVER_CONVERT_H_
#define LCPLAN_SERVER_CONVERT_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"
#include "lcplan/scene/scene.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::server {

// Bounds of PlanRequest.sample_period_s and of the samples an answer carries (the server's come
// from ServerOptions).
struct SampleLimits {
  double max_period_s = 0.0;  // longest period, seconds
  int max_samples = 0;        // most samples in one trajectory of an answer
};

// A request's sample period: off (period_steps 0) or period_s = period_steps * the robot's step.
struct SamplePeriod {
  double period_s = 0.0;
  int period_steps = 0;
  bool on() const { return period_steps > 0; }
};

// Size bounds on the free-form request fields, so no request can make the server echo or log
// megabytes. Each is declared here once with its default.
struct RequestLimits {
  int max_request_id_bytes = 128;  // printable ASCII (0x20..0x7e) only: it is logged verbatim
  int max_name_bytes = 128;        // map, model, planner
  int max_planner_params = 32;
  int max_param_key_bytes = 64;
  int max_param_value_bytes = 256;
};

// INVALID_ARGUMENT naming the first field of `request` outside `limits`; OK otherwise. Checked
// before anything else reads the request (names are looked up, ids are logged after this).
absl::Status CheckPlanRequestBounds(const v1::PlanRequest& request,
                                    const RequestLimits& limits = {});
absl::Status CheckPredictRequestBounds(const v1::PredictRequest& request,
                                       const RequestLimits& limits = {});

// Names of the state / control vector entries for the robot's system, with units.
std::vector<std::string> StateNames(const dynamics::Robot& robot);
std::vector<std::string> ControlNames(const dynamics::Robot& robot);

// A state vector of exactly robot.state_dim() finite entries; INVALID_ARGUMENT naming
// `field` (e.g. "start") otherwise. First order leaves the wheel speeds 0.
absl::StatusOr<dynamics::State> StateFromProto(const v1::State& proto, const dynamics::Robot& robot,
                                               std::string_view field);
void StateToProto(const dynamics::State& state, const dynamics::Robot& robot, v1::State* proto);

// The query of a request, with `seed` used when the request has none and plan::PlanQuery's
// defaults (its goal's too) for the request's "0 means default" fields. The budget is the
// request's (the server plans with the effective one, see PlanJob).
absl::StatusOr<plan::PlanQuery> QueryFromRequest(const v1::PlanRequest& request,
                                                 const dynamics::Robot& robot, std::uint64_t seed);

// The request's obstacles, safety_margin_m and occupancy as a scene spec (empty when it has
// none of them), with the start's position (SceneSpec::start: a start inside an obstacle's
// margin lowers that margin). INVALID_ARGUMENT naming the field for what only the wire format can
// get wrong (an obstacle without a shape); every other check is Scene::Create's (plan::SetScene).
absl::StatusOr<scene::SceneSpec> SceneSpecFromRequest(const v1::PlanRequest& request);

// The request's sample_period_s checked against the robot and `limits`: 0 is off; otherwise it
// must be finite, a whole multiple (to 1e-9 relative) of robot.step_s() and within
// [step_s, limits.max_period_s]. INVALID_ARGUMENT naming sample_period_s otherwise.
absl::StatusOr<SamplePeriod> SamplePeriodFromRequest(const v1::PlanRequest& request,
                                                     const dynamics::Robot& robot,
                                                     const SampleLimits& limits);

// Fills proto->samples with plan::SampleTrajectory(trajectory, robot, period) when the period is
// on and the trajectory non-empty (else leaves proto unchanged). INVALID_ARGUMENT naming
// sample_period_s, and proto unchanged, when that would be more than limits.max_samples samples.
absl::Status SamplesToProto(const plan::Trajectory& trajectory, const dynamics::Robot& robot,
                            const SamplePeriod& period, const SampleLimits& limits,
                            v1::Trajectory* proto);

v1::Outcome OutcomeToProto(plan::Outcome outcome);
void TrajectoryToProto(const plan::Trajectory& trajectory, const dynamics::Robot& robot,
                       v1::Trajectory* proto);
// The inverse of TrajectoryToProto: states of robot.state_dim() finite entries, two values per
// control, one duration per control that is a whole number (>= 1) of step_s. INVALID_ARGUMENT
// naming `field` (e.g. "trajectory") and the bad entry otherwise.
absl::StatusOr<plan::Trajectory> TrajectoryFromProto(const v1::Trajectory& proto,
                                                     const dynamics::Robot& robot,
                                                     std::string_view field);
void SampleToProto(const plan::CostSample& sample, v1::CostSample* proto);
// The request's warm_start, warm_start_offset_s and switch_margin into query->warm_start
// (plan::WarmStartFrom for the world's robot); nothing without a warm start. INVALID_ARGUMENT
// naming the field: the trajectory's sizes, NaN, states of another layout, durations that are not
// whole steps (TrajectoryFromProto), then WarmStartFrom's checks; an offset without a warm start;
// a switch_margin outside [0, 1).
absl::Status WarmStartFromRequest(const v1::PlanRequest& request, const plan::PlanWorld& world,
                                  plan::PlanQuery* query);
void WarmStartToProto(const plan::WarmStartReport& report, const dynamics::Robot& robot,
                      v1::WarmStartReport* proto);
// Fills outcome, trajectory, statistics, message and (with a warm start) warm_start (not
// request_id / seed).
void ResultToResponse(const plan::PlanResult& result, const dynamics::Robot& robot,
                      double effective_budget_ms, v1::PlanResponse* response);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_CONVERT_H_
