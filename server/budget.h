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

// min(request_ms, max_budget_ms, deadline - now - margin_ms). A deadline at or beyond
// system_clock::time_point::max() (no client deadline) does not limit. REQUIRES: request_ms > 0.
EffectiveBudget ComputeBudget(double request_ms, double max_budget_ms, double margin_ms,
                              std::chrono::system_clock::time_point deadline,
                              std::chrono::system_clock::time_point now);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_BUDGET_H_
