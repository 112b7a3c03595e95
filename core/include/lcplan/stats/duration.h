// Durations for people: the one format of every progress line and ETA (lcplan-train, lcplan
// experiment). Thread-safety: pure function.
#ifndef LCPLAN_STATS_DURATION_H_
#define LCPLAN_STATS_DURATION_H_

#include <string>

namespace lcplan::stats {

// "1h02m", "3m05s", "42s", "0.4s" (tenths below 10 s); negative or NaN as "0.0s".
std::string FormatDuration(double seconds);

}  // namespace lcplan::stats

#endif  // LCPLAN_STATS_DURATION_H_
