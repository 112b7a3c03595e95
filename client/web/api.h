// `lcplan web`'s translation between HTTP and gRPC, without any HTTP or network code: the JSON the
// page reads, the server-sent events of a streamed plan, the map's cells as bytes, the experiment
// views, and the checks of what a request may name (hosts, map and experiment names).
//
// Thread-safety: pure functions (experiment functions read files; nothing is cached here).
#ifndef LCPLAN_CLIENT_WEB_API_H_
#define LCPLAN_CLIENT_WEB_API_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/draw.h"
#include "grpcpp/support/status.h"
#include "lcplan/v1/planner.pb.h"
#include "nlohmann/json.hpp"

namespace lcplan::client::web {

using Json = nlohmann::json;

// The planners PlanRequest.planner accepts (planner.proto), for the page's selector: the service
// has no RPC that lists them. Each {"name", "description", "default_blossom"}.
Json PlannersJson();

// {"error": {"code": 3, "code_name": "INVALID_ARGUMENT", "message": ..., "source": source}}:
// source "server" for a gRPC status from the planner service, "web" for lcplan web's own refusal.
Json ErrorJson(int code, const std::string& code_name, const std::string& message,
               const std::string& source);
Json StatusErrorJson(const grpc::Status& status);

// One server-sent event: "event: NAME\ndata: DATA\n\n". `data` must be one line (compact JSON
// is); any newline in it is replaced by a space so that the event stays one event.
std::string SseEvent(const std::string& name, const std::string& data);

// The page's plan request: PlanRequest in protobuf's JSON mapping (proto field names or their
// lowerCamel forms; unknown fields refused). kInvalidArgument with the parser's message when the
// body is not such JSON; the request is otherwise passed on as is (the server validates it).
absl::StatusOr<v1::PlanRequest> ParsePlanRequest(const std::string& body);

// A map's cells for the page, one byte per cell in image order (top row, the map's largest y,
// first; left to right): 0 free, 1 blocked, 2 unknown. width x height bytes.
inline constexpr uint8_t kCellFree = 0, kCellBlocked = 1, kCellUnknown = 2;
std::string MapCellBytes(const DrawnMap& map);

// Whether `name` may be used as a map or experiment name in a path: IsPlainFileNameComponent's
// rule ([A-Za-z0-9._-], 1..128 bytes, not "." or "..").
bool IsSafeName(const std::string& name);

// The Host header values a loopback-bound lcplan web accepts: "127.0.0.1:PORT", "localhost:PORT",
// "[::1]:PORT" and the address it is bound to, `bound_host` ("127.0.0.2"; an IPv6 one in
// brackets), with PORT (and the same without a port when PORT is 80). Refusing any other Host
// stops a page of another origin from reaching this one through DNS rebinding.
bool IsLoopbackHost(const std::string& host_header, const std::string& bound_host, int port);

// --- the results view (an `lcplan experiment run --out DIR` directory) ---

// The experiments under `root`: root itself when it holds runs.jsonl (named "."), and each
// directory directly in root (not a symbolic link) that holds runs.jsonl, by its name; sorted, at
// most kMaxExperiments.
inline constexpr int kMaxExperiments = 500;
std::vector<std::string> ListExperiments(const std::string& root);

// {"experiments": [{"name", "runs", "robots": [...], "maps": [...], "groups": [...]}]}.
Json ExperimentsJson(const std::string& root);

// The curves of one experiment for one robot, over every map or only `map` (empty: all):
// {"name", "robot", "map", "runs", "groups": [...], "summary": [{group, runs, solved,
// median_norm_cost, median_first_solution_s}], "curves": experiment::CurvesJson}.
// kNotFound when `name` is not an experiment of root (as ListExperiments names them) or the robot
// has no runs there.
absl::StatusOr<Json> ExperimentCurvesJson(const std::string& root, const std::string& name,
                                          const std::string& robot, const std::string& map);

}  // namespace lcplan::client::web

#endif  // LCPLAN_CLIENT_WEB_API_H_
