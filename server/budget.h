// The effective planning budget of a request.
#ifndef LCPLAN_SERVER_BUDGET_H_
#define LCPLAN_SERVER_BUDGET_H_

#include <array>
#include <chrono>

#include "lcplan/sync/mutex.h"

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

// With left = deadline - now and usable = left - margin_ms - margin_fraction * left -
// TimeoutRoundingMs(left): min(request_ms, max_budget_ms, usable - min(lateness_ms, usable / 2)).
// lateness_ms (>= 0, LatenessTracker::MarginMs) is kept back as well, but never more than half of
// what the fixed terms leave. A deadline at or beyond system_clock::time_point::max() (no client
// deadline) does not limit. REQUIRES: request_ms > 0.
EffectiveBudget ComputeBudget(double request_ms, double max_budget_ms, double margin_ms,
                              std::chrono::system_clock::time_point deadline,
                              std::chrono::system_clock::time_point now,
                              double margin_fraction = 0.0, double lateness_ms = 0.0);

// How late this server's recent plans answered: for each plan that ran until its budget ended,
// the time from its planned end (when its worker started it, plus its budget) to its answer being
// handed to gRPC, milliseconds. On a machine whose cores are all busy a worker waits to be
// scheduled, so plans end several milliseconds after their budget (lcplan-bench-deadline with
// both cores busy: 5 ms at the median, 23 ms at most), which the fixed margin does not cover at
// short deadlines. MarginMs is the largest lateness among the last kSamples recorded within the
// last kWindow: it rises with the first late plan and falls back once late plans stop and their
// samples age out. Thread-safe.
class LatenessTracker {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kSamples = 32;
  static constexpr Clock::duration kWindow = std::chrono::seconds(10);

  // Records one plan's lateness at `now` (a negative one, an early answer, counts as 0).
  void Record(double late_ms, Clock::time_point now);
  // The largest lateness recorded in the window, 0 when none.
  double MarginMs(Clock::time_point now) const;

 private:
  struct Sample {
    Clock::time_point at;
    double late_ms = 0.0;
  };
  mutable sync::Mutex mu_;
  std::array<Sample, kSamples> samples_ GUARDED_BY(mu_);  // a ring; the oldest is overwritten
  int next_ GUARDED_BY(mu_) = 0;
  int count_ GUARDED_BY(mu_) = 0;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_BUDGET_H_
