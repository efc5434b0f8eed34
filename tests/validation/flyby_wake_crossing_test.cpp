// A wing flying across another wing's tip vortex: the rolling-moment history
// must be smooth and the run must end without a numerical failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "support/capture.hpp"

namespace upanel {
namespace {

/// Smoothness metric S = max_k |C(k+1) - 2 C(k) + C(k-1)| / (max C - min C) over the rolling
/// moment C of the follower, from step 2 (step 0 -> 1 leaves the steady start). A history
/// resolved by n steps per swing has S ~ (2 pi / n)^2 / 2: the crossing takes ~10 steps per
/// half swing here, S ~ 0.1 at most; a one-step spike of the size of the range gives S >= 1.
/// Measured: S = 0.02 for the 0.66-chord pass below the sheet.
constexpr double kMaxRelativeSecondDifference = 0.1;
/// The crossing must actually happen: the follower's rolling moment changes by at least this
/// much (measured 0.051 for the near pass), else the test would pass on a wing far from the vortex.
constexpr double kMinRollRange = 0.03;

/// A generator wing (AR 4, 8 deg, steady start: its straight wake sheet lies at z ~ -0.14 m,
/// tip vortices at y = +-2 m) and a follower (span 2 m, chord 0.5 m) flying behind it at the
/// same forward speed and sliding sideways at 2.5 m/s from y = 4 m to y = 0 m, so the right
/// tip vortex passes under its span from its left tip to its right tip (and the rolling moment
/// swings through zero) at `z` below the origin.
/// `dt` and `steps` cover the same 1.6 s of flight.
solver::SimulationInput crossing_case(double z, double dt = 0.04, int steps = 40) {
  const std::string text = R"(
name: vortex_crossing
bodies:
  - name: generator
    placement: {attitude_deg: [0, 8, 0]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: wing, span: 4, chord: 1, chordwise_panels: 8, spanwise_panels: 12}
  - name: follower
    placement: {position: [4, 4, )" +
                           std::to_string(z) + R"(]}
    motion: {velocity: [-10, -2.5, 0]}
    geometry: {type: wing, span: 2, chord: 0.5, chordwise_panels: 6, spanwise_panels: 12}
time: {dt: )" + std::to_string(dt) +
                           ", steps: " + std::to_string(steps) + R"(, start: steady}
output: {section_loads: false, report: false}
)";
  return case_file::parse_case(text, "vortex_crossing.yaml").input;
}

struct Crossing {
  snapshot::RunSummary summary;
  double range = 0.0;
  double smoothness = 0.0;  ///< S of kMaxRelativeSecondDifference
  int worst_step = 0;
};

Crossing fly(const solver::SimulationInput& spec) {
  solver::Simulation sim(spec);
  testing::Capture cap;
  Crossing c;
  c.summary = sim.run({&cap});
  const std::vector<double> roll = cap.series("follower.Croll");
  if (roll.size() < 4) return c;
  const auto [lo, hi] = std::minmax_element(roll.begin(), roll.end());
  c.range = *hi - *lo;
  for (std::size_t k = 2; k + 1 < roll.size(); ++k) {
    const double d2 = std::abs(roll[k + 1] - 2.0 * roll[k] + roll[k - 1]) / c.range;
    if (!(d2 <= c.smoothness)) {  // NaN counts as the worst
      c.smoothness = std::isnan(d2) ? INFINITY : d2;
      c.worst_step = static_cast<int>(k);
    }
  }
  return c;
}

void expect_smooth(const Crossing& c) {
  EXPECT_EQ(c.summary.status, snapshot::RunStatus::Completed) << c.summary.message;
  EXPECT_GE(c.range, kMinRollRange) << "rolling-moment range " << c.range << ": the follower did not meet the vortex";
  EXPECT_LE(c.smoothness, kMaxRelativeSecondDifference)
      << "max |second difference| / range of Croll: expected <= " << kMaxRelativeSecondDifference << ", actual "
      << c.smoothness << " at step " << c.worst_step << " (range " << c.range << ")";
  std::printf("follower Croll range %.4f, smoothness %.4f (tolerance %.2f) at step %d\n", c.range, c.smoothness,
              kMaxRelativeSecondDifference, c.worst_step);
}

TEST(FlybyWakeCrossing, NearPassUnderTheTipVortexIsSmooth) {
  // 0.66 chord of the generator below its wake sheet.
  expect_smooth(fly(crossing_case(-0.8)));
}

// Through the tip vortex: 0.16 chord below the generator's sheet, the follower's span passes
// through the outer part of the tip vortex. With the paper's potential form of the wake-on-body
// influence this spiked (S = 1.5, then a rollup blow-up at step 30); the velocity form with the
// near-panel core (wake.body_influence, docs/theory.md "Wakes near bodies") gives S = 0.075.
TEST(FlybyWakeCrossing, ThroughTheTipVortexIsSmooth) { expect_smooth(fly(crossing_case(-0.3))); }

/// In the sheet itself (z = -0.14: the sheet cuts through the follower and the tip vortex's
/// 1 mm core sweeps over the follower's tip panels within about two steps: 0.167 m wide strips
/// at 2.5 m/s sideways), a real short event, so S is larger than for a resolved swing; the
/// bound says there is no spike of the size of the range. This pass runs at 0.03 s per step
/// (0.04 above), so the event spans a step more: measured S = 0.20, where the potential form
/// gives S = 1.7 on the same steps.
constexpr double kMaxInSheetSecondDifference = 0.3;
constexpr double kInSheetDt = 0.03;
constexpr int kInSheetSteps = 53;

TEST(FlybyWakeCrossing, InsideTheSheetHasNoSpike) {
  const Crossing c = fly(crossing_case(-0.14, kInSheetDt, kInSheetSteps));
  EXPECT_EQ(c.summary.status, snapshot::RunStatus::Completed) << c.summary.message;
  EXPECT_GE(c.range, kMinRollRange);
  EXPECT_LE(c.smoothness, kMaxInSheetSecondDifference)
      << "max |second difference| / range of Croll: expected <= " << kMaxInSheetSecondDifference << ", actual "
      << c.smoothness << " at step " << c.worst_step << " (range " << c.range << ")";
  std::printf("in-sheet pass: follower Croll range %.4f, smoothness %.4f (bound %.2f) at step %d\n", c.range,
              c.smoothness, kMaxInSheetSecondDifference, c.worst_step);
}

/// The paper's potential form on the same pass, to show what the velocity form fixes: it must
/// still spike (S > 1), else the test above would prove nothing about the treatment.
TEST(FlybyWakeCrossing, PotentialFormSpikesWhereVelocityFormIsSmooth) {
  solver::SimulationInput spec = crossing_case(-0.14, kInSheetDt, kInSheetSteps);
  spec.wake.body_influence = solver::WakeOptions::BodyInfluence::Potential;
  solver::Simulation sim(spec);
  testing::Capture cap;
  sim.run({&cap});
  const std::vector<double> roll = cap.series("follower.Croll");
  ASSERT_GE(roll.size(), 4u);
  const auto [lo, hi] = std::minmax_element(roll.begin(), roll.end());
  double s = 0.0;
  for (std::size_t k = 2; k + 1 < roll.size(); ++k)
    s = std::max(s, std::abs(roll[k + 1] - 2.0 * roll[k] + roll[k - 1]) / (*hi - *lo));
  std::printf("potential form, in-sheet pass: smoothness %.3f\n", s);
  EXPECT_GT(s, 1.0);
}

/// GMRES on the body blocks (solver.linear_solver: auto) against a dense LU of every step's
/// matrix: same loads to round-off, one factorisation instead of one per step.
constexpr double kMaxGmresLoadDifference = 1e-10;

/// Two runs of the crossing case (15 steps) with different solver options, both completed.
struct Pair {
  snapshot::RunSummary first, second;
  testing::Capture a, b;
};

Pair run_pair(const solver::SimulationInput& first, const solver::SimulationInput& second) {
  Pair p;
  solver::Simulation s1(first), s2(second);
  p.first = s1.run({&p.a});
  p.second = s2.run({&p.b});
  EXPECT_EQ(p.first.status, snapshot::RunStatus::Completed) << p.first.message;
  EXPECT_EQ(p.second.status, snapshot::RunStatus::Completed) << p.second.message;
  EXPECT_EQ(p.a.history.size(), p.b.history.size());
  return p;
}

TEST(FlybyWakeCrossing, BlockPreconditionedGmresMatchesDenseLu) {
  solver::SimulationInput dense = crossing_case(-0.8);
  dense.solver.linear_solver = solver::SolverOptions::Linear::Dense;
  dense.time.steps = 15;
  solver::SimulationInput gmres = dense;
  gmres.solver.linear_solver = solver::SolverOptions::Linear::Auto;
  const Pair p = run_pair(dense, gmres);
  const snapshot::RunSummary &rd = p.first, &rg = p.second;
  const testing::Capture &cd = p.a, &cg = p.b;
  ASSERT_EQ(cd.history.size(), cg.history.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < cd.history.size(); ++k)
    for (std::size_t j = 0; j < cd.history[k].size(); ++j)
      worst = std::max(worst, std::abs(cd.history[k][j] - cg.history[k][j]));
  const double fd = rd.diagnostics.at("solve.factorisations"), fg = rg.diagnostics.at("solve.factorisations");
  std::printf(
      "GMRES vs dense LU: max load difference %.3g (tolerance %.0e); factorisations %.0f vs %.0f; "
      "GMRES iterations at most %.0f\n",
      worst, kMaxGmresLoadDifference, fg, fd, rg.diagnostics.at("solve.gmres_max_iterations"));
  EXPECT_LE(worst, kMaxGmresLoadDifference);
  EXPECT_LT(fg, fd);
}

/// Treecode for every sum (two bodies: each wake acts on its own wing in potential form and on the
/// other in velocity form) against direct summation: the loads agree to the treecode's accuracy.
/// Differences are relative to each column's largest value, or to kCoefficientFloor for a column
/// that stays smaller (the generator's side force and rolling moment are round-off by symmetry).
constexpr double kMaxTreecodeLoadDifference = 2e-4;
constexpr double kCoefficientFloor = 0.01;

TEST(FlybyWakeCrossing, TreecodeMatchesDirectSummation) {
  solver::SimulationInput direct = crossing_case(-0.8);
  direct.time.steps = 15;
  direct.wake.summation = solver::WakeOptions::Summation::Direct;
  solver::SimulationInput tree = direct;
  tree.wake.summation = solver::WakeOptions::Summation::Treecode;
  const Pair p = run_pair(direct, tree);
  std::string where;
  const double worst = testing::max_relative_load_difference(p.a, p.b, kCoefficientFloor, &where);
  std::printf("treecode vs direct summation, two wings: max relative load difference %.3g in %s (tolerance %.0e)\n",
              worst, where.c_str(), kMaxTreecodeLoadDifference);
  EXPECT_LE(worst, kMaxTreecodeLoadDifference);
  EXPECT_GT(worst, 0.0);
}

}  // namespace
}  // namespace upanel
