// Progress of an experiment on stderr: on a terminal one bar redrawn in place with the count,
// elapsed time and ETA; otherwise a plain line at most every kPlainIntervalS seconds (and at the
// end). Silent when disabled.
//
// Thread-safety: Done may be called from any thread.
#ifndef LCPLAN_CLIENT_EXPERIMENT_PROGRESS_H_
#define LCPLAN_CLIENT_EXPERIMENT_PROGRESS_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "lcplan/stats/duration.h"
#include "lcplan/sync/mutex.h"

namespace lcplan::client::experiment {

inline constexpr double kPlainIntervalS = 10.0;

using stats::FormatDuration;  // "1h02m", "3m05s", "42s", "4.0s"

class Progress {
 public:
  // `todo` runs to make now, `already_done` made before (resume).
  Progress(size_t todo, size_t already_done, bool enabled);
  void Done(uint64_t retries);
  void Finish();
  size_t done() const;

 private:
  void Print(bool final_line) REQUIRES(mu_);
  mutable sync::Mutex mu_;
  const size_t todo_, already_done_;
  size_t done_ GUARDED_BY(mu_) = 0;
  uint64_t retries_ GUARDED_BY(mu_) = 0;
  const bool enabled_, tty_;
  const std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_ GUARDED_BY(mu_);
};

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_PROGRESS_H_
