// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#ifndef LCPLAN_TOOLS_TRAIN_PROGRESS_H_
#define LCPLAN_TOOLS_TRAIN_PROGRESS_H_

#include <unistd.h>

#include <cstdio>
#include <string>

namespace lcplan::train {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), tty_(isatty(2) == 1) {}
  ~ProgressBar() { Finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // fraction in [0, 1]; `extra` is printed after the bar (e.g. the losses).
  void Update(double fraction, const std::string& extra = "") {
    if (!tty_) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    std::string bar(static_cast<size_t>(std::max(0, std::min(kWidth, filled))), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %5.1f%% %s\033[K", label_.c_str(), bar.c_str(),
                 100.0 * fraction, extra.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  void Finish() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  std::string label_;
  bool tty_;
  bool drawn_ = false;
};

}  // namespace lcplan::train

#endif  // LCPLAN_TOOLS_TRAIN_PROGRESS_H_
