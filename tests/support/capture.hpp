// A StepObserver that keeps what validation tests compare: loads of every step, the last snapshot.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "solver/simulation.hpp"

namespace upanel::testing {

struct Capture : solver::StepObserver {
  snapshot::Snapshot snapshot;  ///< the last step's
  std::vector<double> loads;    ///< the last step's
  std::vector<std::string> names;
  std::vector<double> times;                 ///< every step
  std::vector<std::vector<double>> history;  ///< loads of every step
  std::vector<std::vector<snapshot::SectionRow>> sections;
  std::vector<std::vector<double>> probes;
  std::vector<snapshot::CutRow> cuts;  ///< every step's
  bool keep_snapshots = false;
  std::vector<snapshot::Snapshot> snapshots;  ///< every step, when keep_snapshots

  void on_start(const std::vector<std::string>& n, int) override { names = n; }
  void on_step(const solver::StepResult& r) override {
    snapshot = r.snapshot;
    loads = r.loads;
    times.push_back(r.snapshot.time);
    history.push_back(r.loads);
    sections.push_back(r.sections);
    probes.push_back(r.probes);
    cuts.insert(cuts.end(), r.cuts.begin(), r.cuts.end());
    if (keep_snapshots) snapshots.push_back(r.snapshot);
  }
  [[nodiscard]] int column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no load column " << name;
    return -1;
  }
  /// The named load at the last step.
  [[nodiscard]] double load(const std::string& name) const {
    const int c = column(name);
    return c < 0 ? NAN : loads[static_cast<std::size_t>(c)];
  }
  /// The named load over all steps.
  [[nodiscard]] std::vector<double> series(const std::string& name) const {
    std::vector<double> s;
    const int c = column(name);
    for (const std::vector<double>& row : history) s.push_back(c < 0 ? NAN : row[static_cast<std::size_t>(c)]);
    return s;
  }
};

/// Largest |a - b| over all steps, per load column divided by that column's largest |a|, or by
/// `floor` for a column that stays smaller (near-zero columns, e.g. the side force of a symmetric
/// wing, compared absolutely); `where` receives the column. Both runs must have the same columns.
inline double max_relative_load_difference(const Capture& a, const Capture& b, double floor,
                                           std::string* where = nullptr) {
  EXPECT_EQ(a.names, b.names);
  EXPECT_EQ(a.history.size(), b.history.size());
  double worst = 0.0;
  for (std::size_t c = 0; c < std::min(a.names.size(), b.names.size()); ++c) {
    double scale = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < std::min(a.history.size(), b.history.size()); ++k) {
      scale = std::max(scale, std::abs(a.history[k][c]));
      diff = std::max(diff, std::abs(a.history[k][c] - b.history[k][c]));
    }
    const double relative = diff / std::max(scale, floor);
    if (relative > worst) {
      worst = relative;
      if (where) *where = a.names[c];
    }
  }
  return worst;
}

}  // namespace upanel::testing
