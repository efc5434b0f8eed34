// Progress display on stderr: a bar with ETA on a terminal, plain lines otherwise.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "solver/simulation.hpp"

namespace upanel::app {

class ProgressObserver : public solver::StepObserver {
 public:
  /// `label` is printed before the bar (e.g. the case name).
  explicit ProgressObserver(std::string label);
  void on_start(const std::vector<std::string>& load_names, int total_steps) override;
  void on_step(const solver::StepResult& result) override;

 private:
  std::string label_;
  bool tty_ = false;
  int total_ = 1;
  int done_ = 0;
  int every_ = 1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace upanel::app
