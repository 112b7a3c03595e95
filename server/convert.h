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

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::server {

// Server defaults of the request's "0 means default" fields.
struct RequestDefaults {
  int blossom = 8;
  double tolerance_m = 0.5;
  double heading_tolerance_rad = 0.5235987755982988;  // pi / 6
};

// Names of the state / control vector entries for the robot's system, with units.
std::vector<std::string> StateNames(const dynamics::Robot& robot);
std::vector<std::string> ControlNames(const dynamics::Robot& robot);

// A state vector of exactly robot.state_dim() finite entries; INVALID_ARGUMENT naming
// `field` (e.g. "start") otherwise. First order leaves the wheel speeds 0.
absl::StatusOr<dynamics::State> StateFromProto(const v1::State& proto, const dynamics::Robot& robot,
                                               std::string_view field);
void StateToProto(const dynamics::State& state, const dynamics::Robot& robot, v1::State* proto);

// The query of a request, with `seed` used when the request has none. The budget is the
// request's; the caller replaces it with the effective one after validation.
absl::StatusOr<plan::PlanQuery> QueryFromRequest(const v1::PlanRequest& request,
                                                 const dynamics::Robot& robot, std::uint64_t seed,
                                                 const RequestDefaults& defaults = {});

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
// Fills outcome, trajectory, statistics and message (not request_id / seed).
void ResultToResponse(const plan::PlanResult& result, const dynamics::Robot& robot,
                      double effective_budget_ms, v1::PlanResponse* response);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_CONVERT_H_
