// The ETA of `upanel run` replayed on the per-step times of full runs of the shipped unsteady
// cases (tests/data/progress/): from 10 % of the run on it must be within 30 % of the time that
// really remained, where the mean rate of the steps done is not (the steps grow dearer as the
// wake grows). A fake clock: the recorded seconds, so the test does not depend on the machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/progress.hpp"

namespace upanel {
namespace {

/// Largest |ETA / remaining - 1| accepted from 10 % of the run on (issue: "within 30 %").
constexpr double kEtaTolerance = 0.30;
/// Lines whose remaining time is below this are not judged: a few steps left, 0.1 s of noise.
constexpr double kMinRemainingSeconds = 0.3;

struct Step {
  int step = 0;
  double seconds = 0.0, one_time = 0.0, wake = 0.0, wake_panels = 0.0;
};

struct Recording {
  double body_panels = 0.0, trailing_edges = 0.0;
  std::vector<Step> steps;
};

Recording read_recording(const std::string& name) {
  const std::string path = std::string(UPANEL_SOURCE_DIR) + "/tests/data/progress/" + name + ".txt";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Recording r;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      const std::size_t at = line.find("body_panels");
      if (at != std::string::npos) {
        std::istringstream h(line.substr(at));
        std::string key1, key2;
        h >> key1 >> r.body_panels >> key2 >> r.trailing_edges;
      }
      continue;
    }
    std::istringstream s(line);
    Step st;
    if (!(s >> st.step >> st.seconds >> st.one_time >> st.wake >> st.wake_panels))
      throw std::runtime_error(path + ": bad line '" + line + "'");
    r.steps.push_back(st);
  }
  if (r.steps.size() < 10 || r.body_panels <= 0.0) throw std::runtime_error(path + ": too few steps or no header");
  return r;
}

struct Errors {
  double eta = 0.0, mean_rate = 0.0;
  int judged = 0;
};

Errors replay(const Recording& r) {
  const int last = r.steps.back().step;
  std::vector<double> wake(static_cast<std::size_t>(last) + 1, 0.0);
  for (const Step& s : r.steps) wake[static_cast<std::size_t>(s.step)] = s.wake_panels;
  app::EtaEstimator eta({}, wake, r.body_panels, r.trailing_edges);
  const std::size_t n = r.steps.size();
  Errors e;
  double regular_done = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Step& s = r.steps[i];
    eta.step_done(s.step, s.seconds, s.one_time, s.wake);
    regular_done += s.seconds - s.one_time;
    if (static_cast<double>(i + 1) / static_cast<double>(n) < 0.1) continue;
    double remaining = 0.0;
    for (std::size_t j = i + 1; j < n; ++j) remaining += r.steps[j].seconds - r.steps[j].one_time;
    if (remaining < kMinRemainingSeconds) continue;
    const double estimate = eta.remaining(s.step, last);
    const double mean_rate = regular_done / static_cast<double>(i + 1) * static_cast<double>(n - 1 - i);
    e.eta = std::max(e.eta, std::abs(estimate / remaining - 1.0));
    e.mean_rate = std::max(e.mean_rate, std::abs(mean_rate / remaining - 1.0));
    ++e.judged;
  }
  return e;
}

TEST(ProgressEta, WithinThirtyPercentFromTenPercentOnTheShippedCases) {
  double worst_mean_rate = 0.0;
  for (const char* name : {"wagner", "flyby", "rotor_fuselage"}) {
    const Recording r = read_recording(name);
    const Errors e = replay(r);
    std::printf("%-15s %3zu steps: largest ETA error %.0f %% over %d points (mean rate: %.0f %%)\n", name,
                r.steps.size(), 100 * e.eta, e.judged, 100 * e.mean_rate);
    EXPECT_GE(e.judged, 20) << name;
    EXPECT_LE(e.eta, kEtaTolerance) << name;
    worst_mean_rate = std::max(worst_mean_rate, e.mean_rate);
  }
  // The recordings have steps of uneven cost: the plain mean rate misses on one of them.
  EXPECT_GT(worst_mean_rate, kEtaTolerance);
}

TEST(ProgressEta, BeforeAStepIsTimedTheModelStands) {
  const app::EtaEstimator eta({0.0, 1.0, 2.0, 3.0}, {0.0, 10.0, 20.0, 30.0}, 100.0, 10.0);
  EXPECT_DOUBLE_EQ(eta.remaining(0, 3), 6.0);
  EXPECT_DOUBLE_EQ(eta.remaining(3, 3), 0.0);
}

TEST(ProgressEta, OneTimeWorkIsLeftOut) {
  // Steps of 1 s each, the first carrying 10 s of factorisation: 3 steps ahead are 3 s.
  app::EtaEstimator eta({}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, 100.0, 0.0);
  eta.step_done(1, 11.0, 10.0, 0.0);
  eta.step_done(2, 1.0, 0.0, 0.0);
  EXPECT_NEAR(eta.remaining(2, 5), 3.0, 1e-12);
}

}  // namespace
}  // namespace upanel
