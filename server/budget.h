// The effective planning budget of a request.
#ifndef LCPLAN_SERVER_BUDGET_H_
#define LCPLAN_SERVER_BUDGET_H_

#include <chrono>

namespace lcplan::server {

// Which term set the effective budget.
enum class BudgetLimit { kRequest, kServerMax, kDeadline };

struct EffectiveBudget {
  double budget_ms = 0.0;  // min of the three terms; <= 0 means "refuse, no time left"
  BudgetLimit limit = BudgetLimit::kRequest;
};

// How much later than the client's deadline the server's view of it (ServerContext::deadline())
// can be, for a call that has `left_ms` left on arrival, milliseconds. A gRPC C-core client (C++,
// Python, ...) sends its deadline as a grpc-timeout header rounded up to three significant
// figures: whole ms below 1 s, 10 ms below 10 s, 100 ms below 100 s, 1 s below 1000 s, and so on;
// the timeout is measured from a cached clock up to about 1 ms old. The rounding step is taken
// for a timeout 1 % longer than `left_ms` (plus 1 ms), so a call that spent a little time in
// transit just past a step boundary still gets the coarser step. Result: step + 1 ms.
double TimeoutRoundingMs(double left_ms);

// With left = deadline - now: min(request_ms, max_budget_ms,
// left - margin_ms - margin_fraction * left - TimeoutRoundingMs(left)). A deadline at or beyond
// system_clock::time_point::max() (no client deadline) does not limit. REQUIRES: request_ms > 0.
EffectiveBudget ComputeBudget(double request_ms, double max_budget_ms, double margin_ms,
                              std::chrono::system_clock::time_point deadline,
                              std::chrono::system_clock::time_point now,
                              double margin_fraction = 0.0);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_BUDGET_H_
