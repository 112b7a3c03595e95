// Building requests from command-line values and rendering answers as text (client/json.h: JSON).
#ifndef LCPLAN_CLIENT_REQUESTS_H_
#define LCPLAN_CLIENT_REQUESTS_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "grpcpp/support/status.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

// Plan parameters as given on the command line.
struct PlanFlags {
  std::string map;
  std::string model;
  std::string planner = "dirt_ma";
  uint32_t blossom = 0;             // 0: the planner's default
  std::vector<std::string> params;  // "name=value"
  std::string start;                // "x,y,theta[,v_l,v_r]"
  std::string goal;                 // "x,y[,theta]"
  double tolerance_m = 0.5;
  double budget_ms = 1000.0;
  uint64_t max_iterations = 0;
  std::optional<uint64_t> seed;
  bool stop_at_first_solution = false;
  double target_cost_ratio = 0.0;  // 0: off (PlanRequest.target_cost_ratio)
  std::string request_id;
  double sample_period_s = 0.0;  // 0: no samples in the answer
};

// "1,2.5,-0.3" -> {1, 2.5, -0.3}. Accepts "nan" / "inf" (the server rejects them).
// kInvalidArgument naming `what` on anything else (an empty item, a non-number, empty text).
absl::StatusOr<std::vector<double>> ParseNumbers(const std::string& text, const std::string& what);

// The request the flags describe. kInvalidArgument naming the flag on a malformed one (--param
// without name=value, --start or --goal not numbers, --goal not x,y or x,y,theta).
absl::StatusOr<v1::PlanRequest> BuildPlanRequest(const PlanFlags& flags);

// "INVALID_ARGUMENT: start.x_m is NaN".
std::string StatusLine(const grpc::Status& status);
const char* StatusCodeName(grpc::StatusCode code);

// The trajectory's samples as a table: a header naming the columns with their units (time_s, then
// `names`, the model's state_names), then one row per sample.
//   kCsv: comma-separated, full precision, one line per row; empty when there are no samples.
//   kText: "samples: " before the header, rows indented on their own lines, times to 1 ms and
//   states to 4 decimals, no final newline.
enum class SamplesFormat { kCsv, kText };
std::string SamplesTable(const v1::Trajectory& trajectory, const std::vector<std::string>& names,
                         SamplesFormat format);
// A short human-readable summary of a plan.
std::string PlanSummary(const v1::PlanResponse& response);
// "exact_solution" for OUTCOME_EXACT_SOLUTION, ...: the spelling people read (the server's log,
// text output, JSON); the wire keeps the enum.
std::string OutcomeShortName(v1::Outcome outcome);

// A duration for people, rounded to what matters: "123 s" from 100 s, 3 significant digits in
// seconds from 1 s ("1.13 s"), in milliseconds below ("45.2 ms", "0.898 ms"); "-" when not
// finite.
std::string FormatSeconds(double seconds);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_REQUESTS_H_
