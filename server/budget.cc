#include "server/budget.h"

#include <algorithm>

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
                              std::chrono::system_clock::time_point now, double margin_fraction,
                              double lateness_ms) {
  EffectiveBudget b{request_ms, BudgetLimit::kRequest};
  if (max_budget_ms < b.budget_ms) b = {max_budget_ms, BudgetLimit::kServerMax};
  // Deadlines years away (gRPC's "infinite" one) are no limit.
  if (deadline - now < std::chrono::hours(24 * 365)) {
    const double left_ms = std::chrono::duration<double, std::milli>(deadline - now).count();
    double usable_ms = left_ms - margin_ms - margin_fraction * left_ms - TimeoutRoundingMs(left_ms);
    if (usable_ms > 0.0) usable_ms -= std::clamp(lateness_ms, 0.0, 0.5 * usable_ms);
    if (usable_ms < b.budget_ms) b = {usable_ms, BudgetLimit::kDeadline};
  }
  return b;
}

void LatenessTracker::Record(double late_ms, Clock::time_point now) {
  const sync::MutexLock lock(&mu_);
  samples_[next_] = {now, std::max(late_ms, 0.0)};
  next_ = (next_ + 1) % kSamples;
  count_ = std::min(count_ + 1, kSamples);
}

double LatenessTracker::MarginMs(Clock::time_point now) const {
  const sync::MutexLock lock(&mu_);
  double margin_ms = 0.0;
  for (int i = 0; i < count_; ++i) {
    if (now - samples_[i].at <= kWindow) margin_ms = std::max(margin_ms, samples_[i].late_ms);
  }
  return margin_ms;
}

}  // namespace lcplan::server
