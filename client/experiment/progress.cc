#include "client/experiment/progress.h"

#include <unistd.h>

#include <cstdio>

namespace lcplan::client::experiment {

Progress::Progress(size_t todo, size_t already_done, bool enabled)
    : todo_(todo),
      already_done_(already_done),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {
  sync::MutexLock lock(&mu_);
  if (enabled_ && already_done_ > 0) {
    std::fprintf(stderr, "resuming: %zu runs already done, %zu to make\n", already_done_, todo_);
  }
  if (enabled_ && tty_) Print(false);
}

size_t Progress::done() const {
  sync::MutexLock lock(&mu_);
  return done_;
}

void Progress::Done(uint64_t retries) {
  sync::MutexLock lock(&mu_);
  ++done_;
  retries_ = retries;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_ || std::chrono::duration<double>(now - last_print_).count() >= kPlainIntervalS) {
    last_print_ = now;
    Print(false);
  }
}

void Progress::Finish() {
  sync::MutexLock lock(&mu_);
  if (enabled_) Print(true);
}

void Progress::Print(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const size_t total = todo_ + already_done_;
  const size_t have = done_ + already_done_;
  const double share = total > 0 ? static_cast<double>(have) / total : 1.0;
  const std::string eta =
      done_ > 0 ? FormatDuration(elapsed / done_ * (todo_ - done_)) : std::string("?");
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(share * kWidth);
    std::string bar(filled, '#');
    bar.append(kWidth - filled, '.');
    std::fprintf(stderr, "\r\033[K[%s] %zu/%zu %5.1f%%  %s elapsed  ETA %s  %llu retries%s",
                 bar.c_str(), have, total, 100.0 * share, FormatDuration(elapsed).c_str(),
                 eta.c_str(), static_cast<unsigned long long>(retries_), final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "progress: %zu/%zu runs (%.1f%%), %s elapsed, ETA %s, %llu retries\n",
                 have, total, 100.0 * share, FormatDuration(elapsed).c_str(), eta.c_str(),
                 static_cast<unsigned long long>(retries_));
  }
  std::fflush(stderr);
}

}  // namespace lcplan::client::experiment
