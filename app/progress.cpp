// Progress bar with ETA (terminals) or one line every few steps (logs, CI).
#include "app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace upanel::app {

ProgressObserver::ProgressObserver(std::string label) : label_(std::move(label)), tty_(isatty(STDERR_FILENO) != 0) {}

void ProgressObserver::on_start(const std::vector<std::string>& /*load_names*/, int total_steps) {
  total_ = std::max(1, total_steps);
  done_ = 0;
  // About twenty lines over a run when the output is a log file.
  every_ = std::max(1, total_ / 20);
  start_ = std::chrono::steady_clock::now();
}

void ProgressObserver::on_step(const solver::StepResult& result) {
  const snapshot::Snapshot& snapshot = result.snapshot;
  ++done_;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
  const double fraction = static_cast<double>(done_) / total_;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3.0f%%  step %d/%d  t=%.4g s  elapsed %.1f s  ETA %.1f s ", label_.c_str(),
                 bar.c_str(), 100.0 * fraction, done_, total_, snapshot.time, elapsed, eta);
    if (done_ == total_) std::fputc('\n', stderr);
  } else if (done_ % every_ == 0 || done_ == total_) {
    std::fprintf(stderr, "%s: step %d/%d (%.0f%%) t=%.4g s elapsed %.1f s ETA %.1f s\n", label_.c_str(), done_, total_,
                 100.0 * fraction, snapshot.time, elapsed, eta);
  }
  std::fflush(stderr);
}

}  // namespace upanel::app
