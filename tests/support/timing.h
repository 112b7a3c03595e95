// Wall-clock thresholds of tests, in one place. A few tests must measure the wall clock (budgets,
// cancellation latency, "refused at once"); on a shared or slow machine one descheduling can
// exceed any fixed threshold, so every such check here
//   - scales its threshold by the slack factor $LCPLAN_TEST_TIME_SLACK (a number >= 1; default 1,
//     unset, unparsable or smaller values mean 1), and
//   - measures again once when the first measurement exceeds the threshold, keeping the smaller.
// The same factor scales the wall-clock budgets of statistical tests ("solves 90 % within 1 s"),
// whose iteration counts drop under a sanitizer. `make test-sanitize` sets it; the normal build
// runs with 1.
// Speed targets belong in benchmarks (bench/), never here; these thresholds only catch a
// behaviour that is wrong by a wide margin (a budget ignored, a cancel never seen).
//
// Thread-safety: pure functions (reads the environment).
#ifndef LCPLAN_TESTS_SUPPORT_TIMING_H_
#define LCPLAN_TESTS_SUPPORT_TIMING_H_

#include <chrono>
#include <cstdlib>
#include <functional>

namespace lcplan::testing {

// $LCPLAN_TEST_TIME_SLACK as a factor >= 1.
inline double TimeSlack() {
  const char* v = std::getenv("LCPLAN_TEST_TIME_SLACK");
  if (v == nullptr) return 1.0;
  char* end = nullptr;
  const double f = std::strtod(v, &end);
  return end != v && f >= 1.0 ? f : 1.0;
}

// A threshold of `ms` milliseconds, scaled by the slack factor.
inline double ThresholdMs(double ms) { return ms * TimeSlack(); }

// Milliseconds since `t0` on the steady clock.
inline double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Runs `measure_ms` (one timed attempt returning milliseconds); when it exceeds `limit_ms` (a
// limit built with ThresholdMs), runs it once more. Returns the last measurement, for the caller
// to compare with the same limit (the attempt's other results are then those of that run).
inline double MeasureWithRetryMs(const std::function<double()>& measure_ms, double limit_ms) {
  const double first = measure_ms();
  if (first <= limit_ms) return first;
  return measure_ms();
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_TIMING_H_
