#include "server/budget.h"

namespace lcplan::server {

EffectiveBudget ComputeBudget(double request_ms, double max_budget_ms, double margin_ms,
                              std::chrono::system_clock::time_point deadline,
                              std::chrono::system_clock::time_point now) {
  EffectiveBudget b{request_ms, BudgetLimit::kRequest};
  if (max_budget_ms < b.budget_ms) b = {max_budget_ms, BudgetLimit::kServerMax};
  // Deadlines years away (gRPC's "infinite" one) are no limit.
  if (deadline - now < std::chrono::hours(24 * 365)) {
    const double left_ms = std::chrono::duration<double, std::milli>(deadline - now).count();
    if (left_ms - margin_ms < b.budget_ms) b = {left_ms - margin_ms, BudgetLimit::kDeadline};
  }
  return b;
}

}  // namespace lcplan::server
