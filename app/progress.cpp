// Phase lines, and the stepping's progress with an ETA: a bar redrawn on a terminal, plain lines
// every 5 % (and at least every 30 s) otherwise.
#include "app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "common/text.hpp"

namespace upanel::app {

namespace {

/// Taken when the program starts (static initialisation), so the first line's time counts
/// everything the user waited for.
const std::chrono::steady_clock::time_point kProgramStart = std::chrono::steady_clock::now();

/// A plain line at least this often while stepping, in logs too [s].
constexpr double kMaxSilenceSeconds = 30.0;
/// A terminal's bar is redrawn at most this often [s].
constexpr double kRedrawSeconds = 0.1;

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

double seconds_since_start() { return seconds_between(kProgramStart, std::chrono::steady_clock::now()); }

void announce_phase(const std::string& label, const std::string& what, bool quiet) {
  if (quiet) return;
  std::fprintf(stderr, "%s: [%6.1f s] %s\n", label.c_str(), seconds_since_start(), what.c_str());
  std::fflush(stderr);
}

EtaEstimator::EtaEstimator(std::vector<double> model_seconds, std::vector<double> wake_panels, double body_panels,
                           double trailing_edges)
    : model_(std::move(model_seconds)),
      wake_(std::move(wake_panels)),
      body_panels_(body_panels),
      trailing_edges_(trailing_edges) {}

double EtaEstimator::wake(int step) const {
  if (wake_.empty()) return 0.0;
  return wake_[std::min(static_cast<std::size_t>(std::max(step, 0)), wake_.size() - 1)];
}

double EtaEstimator::wake_cost(int step) const {
  const double w = wake(step);
  return (body_panels_ + w + trailing_edges_) * std::log2(w + 2.0);
}

void EtaEstimator::step_done(int step, double seconds, double one_time, double wake_sums) {
  const double c = wake_cost(step);
  const double fixed = std::max(0.0, seconds - one_time - wake_sums);
  // The first step timed is not a typical one (no warm start, the first solve of a factorised
  // system): its fixed part stands only until a second step is timed.
  if (n_ == 0.0)
    first_fixed_seconds_ = fixed;
  else
    fixed_seconds_ += fixed;
  n_ += 1.0;
  ss_ += c;
  sss_ += c * c;
  st_ += wake_sums;
  sts_ += wake_sums * c;
}

double EtaEstimator::remaining(int step, int last_step) const {
  if (step >= last_step) return 0.0;
  double ahead_model = 0.0, ahead_cost = 0.0;
  for (int j = step + 1; j <= last_step; ++j) {
    if (static_cast<std::size_t>(j) < model_.size()) ahead_model += model_[static_cast<std::size_t>(j)];
    ahead_cost += wake_cost(j);
  }
  if (n_ == 0.0) return ahead_model;
  const double steps_ahead = last_step - step;
  // t = a + b s; one step (or one cost) gives the ratio alone; a bound that binds leaves the
  // other coefficient fitted alone.
  double a = 0.0, b = ss_ > 0.0 ? st_ / ss_ : 0.0;
  const double det = n_ * sss_ - ss_ * ss_;
  if (n_ >= 2.0 && det > 1e-9 * n_ * sss_) {
    a = (st_ * sss_ - ss_ * sts_) / det;
    b = (n_ * sts_ - ss_ * st_) / det;
    if (b < 0.0) {
      a = st_ / n_;
      b = 0.0;
    } else if (a < 0.0) {
      a = 0.0;
      b = sts_ / sss_;
    }
  }
  const double fixed = n_ >= 2.0 ? fixed_seconds_ / (n_ - 1.0) : first_fixed_seconds_;
  return (fixed + a) * steps_ahead + b * ahead_cost;
}

ProgressObserver::ProgressObserver(std::string label, int last_step, EtaEstimator eta)
    : label_(std::move(label)), tty_(isatty(STDERR_FILENO) != 0), eta_(std::move(eta)), last_step_(last_step) {}

void ProgressObserver::on_start(const std::vector<std::string>& /*load_names*/, int /*total_steps*/) {
  done_ = 0;
  next_percent_ = 5;
  start_ = last_step_end_ = last_line_ = Clock::now();
}

void ProgressObserver::on_phase(const std::string& what) { announce_phase(label_, what); }

void ProgressObserver::on_step(const solver::StepResult& result) {
  const Clock::time_point now = Clock::now();
  const int step = result.snapshot.step;
  eta_.step_done(step, seconds_between(last_step_end_, now), result.one_time_seconds, result.wake_seconds);
  last_step_end_ = now;
  ++done_;
  const double elapsed = seconds_between(start_, now);
  const double eta = eta_.remaining(step, last_step_);
  // Of the whole run: a resumed run starts where it was stopped.
  const double fraction = last_step_ > 0 ? static_cast<double>(step) / last_step_ : 1.0;
  const int percent = static_cast<int>(100.0 * fraction);
  const bool end = step >= last_step_;
  // A steady solve is step 0 of 0: shown as the one step it is.
  const int shown = last_step_ > 0 ? step : 1, shown_last = std::max(last_step_, 1);
  if (tty_) {
    if (!end && seconds_between(last_line_, now) < kRedrawSeconds) return;
    constexpr int kWidth = 30;
    std::string bar(static_cast<std::size_t>(fraction * kWidth), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3d%%  step %d/%d  t=%s s  elapsed %.1f s  ETA %.1f s ", label_.c_str(),
                 bar.c_str(), percent, shown, shown_last, format_sig(result.snapshot.time, 4).c_str(), elapsed, eta);
    if (end) std::fputc('\n', stderr);
  } else {
    // The first step (it carries the one-time work), every 5 %, at least every 30 s, the last.
    if (done_ != 1 && percent < next_percent_ && seconds_between(last_line_, now) < kMaxSilenceSeconds && !end) return;
    while (next_percent_ <= percent) next_percent_ += 5;
    std::fprintf(stderr, "%s: step %d/%d (%d%%) t=%s s elapsed %.1f s ETA %.1f s\n", label_.c_str(), shown, shown_last,
                 percent, format_sig(result.snapshot.time, 4).c_str(), elapsed, eta);
  }
  last_line_ = now;
  std::fflush(stderr);
}

}  // namespace upanel::app
