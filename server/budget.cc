#include "server/budget.h"

namespace lcplan::server {

double TimeoutRoundingMs(double left_ms) {
  const double sent_ms = left_ms * 1.01 + 1.0;
  double step_ms = 1.0;
  // Three significant figures: the step is 1 ms below 1000 ms and grows tenfold per decade.
  for (int decade = 0; decade < 12 && sent_ms >= 1000.0 * step_ms; ++decade) step_ms *= 10.0;
  return step_ms + 1.0;
}

EffectiveBudget ComputeBudget(double request_ms, double max_budget_ms, double margin_ms,
                              std::chrono::system_clock::time_point deadline,
                              std::chrono::system_clock::time_point now, double margin_fraction) {
  EffectiveBudget b{request_ms, BudgetLimit::kRequest};
  if (max_budget_ms < b.budget_ms) b = {max_budget_ms, BudgetLimit::kServerMax};
  // Deadlines years away (gRPC's "infinite" one) are no limit.
  if (deadline - now < std::chrono::hours(24 * 365)) {
    const double left_ms = std::chrono::duration<double, std::milli>(deadline - now).count();
    const double usable_ms =
        left_ms - margin_ms - margin_fraction * left_ms - TimeoutRoundingMs(left_ms);
    if (usable_ms < b.budget_ms) b = {usable_ms, BudgetLimit::kDeadline};
  }
  return b;
}

}  // namespace lcplan::server
