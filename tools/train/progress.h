// Progress of a long step on stderr. On a terminal: one bar redrawn in place with the share done,
// the elapsed time, the ETA and a caller's note. Otherwise (a pipe, a log file, CI): a plain line
// at the first update, then at most every `plain_interval_s` seconds (0: every update), and the
// last update at Finish if it was not printed, so a log is never silent for long and always shows
// where the step ended.
//
// Thread-safety: none; callers serialise Update (datagen's progress callback is called one at a
// time).
#ifndef LCPLAN_TOOLS_TRAIN_PROGRESS_H_
#define LCPLAN_TOOLS_TRAIN_PROGRESS_H_

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>

#include "lcplan/stats/duration.h"

namespace lcplan::train {

// Seconds between plain progress lines by default.
inline constexpr double kPlainProgressIntervalS = 5.0;

using stats::FormatDuration;

class ProgressBar {
 public:
  // `label` starts every line ("train", "datagen"). eta_upper_bound: the work may end before the
  // share reaches 1 (early stopping), so the ETA is printed as "ETA <= ...".
  explicit ProgressBar(std::string label, double plain_interval_s = kPlainProgressIntervalS,
                       bool eta_upper_bound = false)
      : label_(std::move(label)),
        plain_interval_s_(plain_interval_s),
        eta_upper_bound_(eta_upper_bound),
        tty_(isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { Finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // fraction in [0, 1]; `extra` is printed before the times (e.g. the epoch and its losses).
  void Update(double fraction, const std::string& extra = "") {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed_s = std::chrono::duration<double>(now - start_).count();
    const bool due = !printed_any_ ||
                     std::chrono::duration<double>(now - last_print_).count() >= plain_interval_s_;
    if (tty_ || due) {
      Print(fraction, elapsed_s, extra);
      last_print_ = now;
      pending_ = false;
    } else {
      pending_ = true;
      pending_fraction_ = fraction;
      pending_elapsed_s_ = elapsed_s;
      pending_extra_ = extra;
    }
  }

  // Ends the bar (a newline on a terminal) or prints the last update of a plain log.
  void Finish() {
    if (pending_) Print(pending_fraction_, pending_elapsed_s_, pending_extra_);
    pending_ = false;
    if (tty_ && printed_any_) std::fprintf(stderr, "\n");
    printed_any_ = false;
  }

 private:
  void Print(double fraction, double elapsed_s, const std::string& extra) {
    fraction = std::clamp(fraction, 0.0, 1.0);
    const std::string eta =
        fraction > 0 ? FormatDuration(elapsed_s * (1.0 - fraction) / fraction) : "?";
    const std::string times = std::string(FormatDuration(elapsed_s)) + " elapsed, ETA " +
                              (eta_upper_bound_ ? "<= " : "") + eta;
    const std::string note = extra.empty() ? "" : extra + ", ";
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth + 0.5);
      std::string bar(static_cast<size_t>(std::max(0, std::min(kWidth, filled))), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r%s [%s] %5.1f%% %s%s\033[K", label_.c_str(), bar.c_str(),
                   100.0 * fraction, note.c_str(), times.c_str());
    } else {
      std::fprintf(stderr, "%s: %.1f%%, %s%s\n", label_.c_str(), 100.0 * fraction, note.c_str(),
                   times.c_str());
    }
    std::fflush(stderr);
    printed_any_ = true;
  }

  const std::string label_;
  const double plain_interval_s_;
  const bool eta_upper_bound_;
  const bool tty_;
  const std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_any_ = false;
  // The last update a plain log has not printed yet.
  bool pending_ = false;
  double pending_fraction_ = 0.0, pending_elapsed_s_ = 0.0;
  std::string pending_extra_;
};

}  // namespace lcplan::train

#endif  // LCPLAN_TOOLS_TRAIN_PROGRESS_H_
