// A bounded load generator for lcplan.v1.Planner (what ghz reports, for our RPCs).
//
// Closed loop (--concurrency N): N calls outstanding; each completion sends the next.
// Open loop (--rate R): call i is due at start + i / R and its latency is measured from that
// intended send time, so a slow server shows up as latency, not as fewer calls (no coordinated
// omission). At most kMaxOutstanding calls are outstanding; a due call beyond that is not sent and
// counted under errors.
// Always bounded: stops issuing at --count calls or after --duration-s, whichever comes first, and
// every call has a deadline.
// Retries (--max-attempts N > 1): a call refused with UNAVAILABLE or RESOURCE_EXHAUSTED (after
// the channel's own retries) is sent again after a jittered exponential backoff, up to N attempts
// and only while its deadline, set when it was first sent, leaves time. A refusal is then
// recorded only when the servers stay refusing for about that long, e.g. not for the seconds a
// replica is down and the others run at capacity. Latency is measured over all attempts.
// LoadReport::retries counts these resends only: the service config's retryPolicy retries inside
// each of them, within gRPC, and the client never sees those (the servers' refusals are counted
// by their lcplan_rejected_total).
//
// Thread-safety: RunLoad blocks; callbacks run on gRPC threads, guarded internally.
#ifndef LCPLAN_CLIENT_LOAD_H_
#define LCPLAN_CLIENT_LOAD_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "client/stats.h"
#include "lcplan/v1/planner.grpc.pb.h"

namespace lcplan::client {

inline constexpr int kMaxOutstanding = 4096;
inline constexpr double kMaxDurationS = 3600.0;
inline constexpr uint64_t kMaxCount = 10'000'000;
inline constexpr int kMaxAttempts = 30;
// Backoff before retry k (k = 1, 2, ...): min(kRetryMaxBackoffMs, kRetryFirstBackoffMs * 2^(k-1)),
// times a uniform factor in [0.5, 1).
inline constexpr double kRetryFirstBackoffMs = 50.0;
inline constexpr double kRetryMaxBackoffMs = 1000.0;

enum class LoadRpc { kPredict, kPlan, kListModels };

struct LoadOptions {
  LoadRpc rpc = LoadRpc::kPredict;
  int concurrency = 1;           // closed loop when rate_rps <= 0
  double rate_rps = 0.0;         // > 0: open loop at this rate
  double duration_s = 0.0;       // 0: no time bound (count must be set)
  uint64_t count = 0;            // 0: no count bound (duration must be set)
  double deadline_ms = 10000.0;  // per call; plans: budget + this
  int max_attempts = 1;          // 1..kMaxAttempts; > 1: retries (see above)
  v1::PredictRequest predict;
  // Plan request of call i (e.g. varying budgets); required for kPlan.
  std::function<v1::PlanRequest(uint64_t i)> plan_request;
  bool progress = false;  // a progress line on stderr
};

struct CallRecord {
  double latency_ms = 0.0;
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::string error;  // status message when not OK
  int attempts = 1;   // calls sent (1 + retries)
  // Plans only.
  v1::Outcome outcome = v1::OUTCOME_UNSPECIFIED;
  double budget_ms = 0.0;
  double cost_s = 0.0;
  uint64_t iterations = 0;
};

struct LoadReport {
  uint64_t count = 0;  // calls completed (any status)
  double elapsed_s = 0.0;
  double rps = 0.0;  // completed calls per second
  Summary latency_ms;
  std::map<std::string, uint64_t> codes;   // by status code name
  std::map<std::string, uint64_t> errors;  // "CODE: message" -> count
  uint64_t retries = 0;                    // --max-attempts resends beyond each call's first
  uint64_t failed = 0;                     // calls not OK, and calls not sent
  // The channel's own attempts per call at most (ServiceConfigMaxAttempts; 1: none), set by the
  // caller for the report's note on which retries it counts.
  int channel_max_attempts = 1;
  // Plans: share of OK calls with an exact solution, and distributions over those.
  bool plans = false;
  double solved_share = 0.0;
  Summary cost_s;
  Summary iterations;
  std::vector<CallRecord> records;  // in completion order
};

// Checks the bounds; empty when fine, else a message for the user.
std::string CheckLoadOptions(const LoadOptions& options);

// REQUIRES: CheckLoadOptions(options).empty().
LoadReport RunLoad(v1::Planner::Stub* stub, const LoadOptions& options);

// One JSON line / a human-readable report.
std::string LoadReportJson(const LoadReport& report);
std::string LoadReportText(const LoadReport& report);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_LOAD_H_
