// The client's --json output: one JSON line per answer, printed by lcplan/jsonl (the printer of
// every --json output: fields in insertion order, the documented order; doubles in their shortest
// exact form, NaN and infinities as null; invalid UTF-8 as U+FFFD).
//
// Field names are the documented ones; tests/client holds them.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_CLIENT_JSON_H_
#define LCPLAN_CLIENT_JSON_H_

#include <string>

#include "client/check/trajectory_check.h"
#include "google/protobuf/message.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

using jsonl::Json;
// `value` as one compact line (no trailing newline).
using jsonl::JsonLine;
using jsonl::PrintJsonLine;

// A proto message through protobuf's JSON printer, as one compact line: the proto field names
// (snake_case, as in planner.proto), every field present (defaults included, repeated fields as
// []), enums by name. For messages without 64-bit integers, whose proto JSON form is a string.
std::string ProtoJsonLine(const google::protobuf::Message& message);

// The trajectory as {"states": [[...]], "controls": [[...]], "durations_s": [...], "step_s": ...},
// and with samples (PlanRequest.sample_period_s) also "samples": [[time_s, state values...], ...].
Json TrajectoryJson(const v1::Trajectory& trajectory);
// The plan's fields: request_id, outcome (short name, e.g. "exact_solution"), message, seed,
// cost_s, iterations, tree_size, first_solution_s and first_solution_iteration (null when unset),
// elapsed_s, effective_budget_ms, goal_distance_m, straight_line_bound_s, lower_bound_s, refinement
// ({attempts, accepted, saved_s, time_s}), cost_trace as [time_s, iteration, cost_s] lists,
// trajectory.
Json PlanResponseJson(const v1::PlanResponse& response);

// `lcplan plan --json`: the plan's fields and latency_ms.
std::string PlanJson(const v1::PlanResponse& response, double latency_ms);
// `lcplan stream --json`: {"type": "improvement", time_s, iteration, cost_s, received_ms,
// trajectory} per improvement, then {"type": "final", the plan's fields, latency_ms}.
std::string ImprovementJson(const v1::Improvement& improvement, double received_ms);
std::string FinalJson(const v1::PlanResponse& response, double latency_ms);
// `lcplan plan|stream --check --json`: {"type": "check", verdict (check::VerdictName), detail,
// violation_time_s and obstacle_index (null when none), obstacle_id, min_clearance_m,
// min_obstacle_clearance_m, max_state_error, samples}.
std::string CheckJson(const check::CheckResult& result);
// `lcplan health --json`: {"service": ..., "status": ...}.
std::string HealthJson(const std::string& service, const std::string& status);
// `lcplan maps --json`: {"maps": [MapInfo fields, in proto order]}. Written field by field, not by
// the proto printer: free_cells is a uint64, which proto JSON prints as a string, and the
// documented output has it as a number.
std::string MapsJson(const v1::ListMapsResponse& response);
// `lcplan models --json`: the ListModelsResponse through the proto printer.
std::string ModelsJson(const v1::ListModelsResponse& response);
// `lcplan predict --json`: {"predictions": [{control, duration_s, reached, position_error_m,
// heading_error_rad}]} with control and reached as plain number lists.
std::string PredictJson(const v1::PredictResponse& response);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_JSON_H_
