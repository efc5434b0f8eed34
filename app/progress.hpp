// What a run is doing, on stderr: a line as each phase begins, and the stepping's progress
// with an ETA (a redrawn bar on a terminal, plain lines in logs and pipes).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "solver/simulation.hpp"

namespace upanel::app {

/// Seconds since the program started.
[[nodiscard]] double seconds_since_start();

/// "LABEL: [  1.2 s] WHAT" on stderr, at once (nothing when `quiet`): the line a user sees as
/// each phase of a run begins (reading, meshing, assembly, stepping, validation, report, frames).
void announce_phase(const std::string& label, const std::string& what, bool quiet = false);

/// The remaining time of a run's steps from the seconds its finished steps took. A step is a
/// part that does not grow with the wake (solve, pressures, output), taken as its mean over the
/// steps done after the first (which is not typical: no warm start, the first solve), and the wake's sums, whose cost
/// follows the treecode's s = (N + w) log2 w for N body and w wake panels: their measured seconds are fitted as a + b s
/// over the steps done (least squares, a, b >= 0; a takes what a busy machine adds to every step's parallel sums).
/// One-time work (the first assembly, factorisations) is left out. Measured on the shipped unsteady cases
/// (bench/RESULTS.md, "Progress and ETA"): within 30 % from 10 % of the run on, where a mean rate was 39 % short on the
/// rotor. Before a step is timed, the cost model's estimate of each step stands.
class EtaEstimator {
 public:
  /// `model_seconds` and `wake_panels` hold the estimate of steps 0..steps (solver::step_seconds,
  /// solver::wake_panels_after); `body_panels` and `trailing_edges` size the wake's sums.
  EtaEstimator(std::vector<double> model_seconds, std::vector<double> wake_panels, double body_panels,
               double trailing_edges);
  /// Step `step` is done: it took `seconds`, of which `one_time` were one-time work and `wake`
  /// the wake's sums.
  void step_done(int step, double seconds, double one_time, double wake);
  /// Seconds still to go after `step`, for a run whose last step is `last_step`.
  [[nodiscard]] double remaining(int step, int last_step) const;

 private:
  [[nodiscard]] double wake(int step) const;
  /// The cost shape of the wake's sums at step `step`.
  [[nodiscard]] double wake_cost(int step) const;
  std::vector<double> model_, wake_;
  double body_panels_ = 0.0, trailing_edges_ = 0.0;
  double first_fixed_seconds_ = 0.0;  ///< of the first step timed, which is not a typical one
  double fixed_seconds_ = 0.0;        ///< of the later steps: their seconds that do not grow with the wake
  // Sums over the steps done for the fit of the wake's seconds t on their cost shape s:
  // n, s, s^2, t, t s.
  double n_ = 0.0, ss_ = 0.0, sss_ = 0.0, st_ = 0.0, sts_ = 0.0;
};

class ProgressObserver : public solver::StepObserver {
 public:
  /// `label` starts every line (the case name); `last_step` is the run's last step index (its
  /// time.steps, 0 for a steady solve); `eta` foresees the steps ahead.
  ProgressObserver(std::string label, int last_step, EtaEstimator eta);
  void on_start(const std::vector<std::string>& load_names, int total_steps) override;
  void on_phase(const std::string& what) override;
  void on_step(const solver::StepResult& result) override;

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  bool tty_ = false;
  EtaEstimator eta_;
  int last_step_ = 0;
  int done_ = 0;
  int next_percent_ = 0;  ///< plain lines: the next multiple of 5 % that prints a line
  Clock::time_point start_, last_step_end_, last_line_;
};

}  // namespace upanel::app
