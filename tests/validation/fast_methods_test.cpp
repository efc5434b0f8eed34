// The fast paths give the direct method's answers: the treecode sums of the rollup
// and of the wake-on-body potential against direct summation, and reuse of the rigid-body
// factorisation against rebuilding every matrix and a dense LU at every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "support/capture.hpp"

namespace upanel {
namespace {

/// Rebuild vs reuse: the same matrices and the same LU up to round-off.
constexpr double kMaxRebuildRelativeDifference = 1e-10;
/// Treecode vs direct summation: the treecode's velocities and potentials are within ~4e-5 of
/// the direct sums (bench/RESULTS.md); through 40 steps of free rollup the loads may drift a
/// little more (the largest, 3e-4, is the rolling moment of this symmetric wing, 3e-6 in absolute
/// terms against the direct method's exact 0: the tree's clusters are not symmetric), but well
/// inside the allowed 0.1 %.
constexpr double kMaxTreecodeRelativeDifference = 5e-4;

/// Merged far wake (wake.merge_after) vs the full wake: the merged rows keep their strips'
/// doublet moments, so only the far wake's geometry is coarser (measured 2026-12-15: see the
/// printed value; Wagner case 3.3e-4 in bench/RESULTS.md).
constexpr double kMaxMergedRelativeDifference = 1e-3;
/// Step-to-step zig-zag of the merged-minus-full difference (merges come every second step):
/// a merged ring replaces the spanwise vortex between its two rows by the two at its ends, which
/// changes the wake's influence a little at each merge. Measured 3.7e-5 at merge_after 8; it was
/// 2.8e-4 when the merging began with the impulsive start's rows (now kept as shed), so this
/// bound also guards that rule.
constexpr double kMaxMergeZigzag = 1e-4;

/// The body list entry of an AR-8 wing started impulsively at 6 degrees.
constexpr const char* kImpulsiveWingBody = R"(  - name: wing
    placement: {attitude_deg: [0, 6, 0]}
    motion: {velocity: [-1, 0, 0]}
    geometry: {type: wing, span: 8, chord: 1, chordwise_panels: 8, spanwise_panels: 24}
)";

/// An AR-8 wing started impulsively at 6 degrees, free wake: after 40 steps its wake has
/// 40 x 24 = 960 panels, rolled up at the tips.
solver::SimulationInput impulsive_wing(const std::vector<std::string>& sets) {
  const std::string text =
      std::string("name: impulsive_wing\nbodies:\n") + kImpulsiveWingBody + R"(time: {dt: 0.25, steps: 40}
output: {section_loads: false, report: false}
)";
  return case_file::parse_case(text, "impulsive_wing.yaml", ".", sets).input;
}

/// Columns smaller than this (side force and rolling moment of a symmetric wing: round-off) are
/// compared absolutely at this scale.
constexpr double kCoefficientFloor = 0.01;

double max_relative_difference(const testing::Capture& a, const testing::Capture& b) {
  std::string where;
  const double d = testing::max_relative_load_difference(a, b, kCoefficientFloor, &where);
  std::printf("  largest difference in %s\n", where.c_str());
  return d;
}

struct Outcome {
  snapshot::RunSummary summary;
  testing::Capture capture;
};

Outcome run(const solver::SimulationInput& spec) {
  Outcome r;
  solver::Simulation sim(spec);
  r.summary = sim.run({&r.capture});
  EXPECT_EQ(r.summary.status, snapshot::RunStatus::Completed) << r.summary.message;
  return r;
}

TEST(FastMethods, TreecodeSumsMatchDirectSummation) {
  const Outcome direct = run(impulsive_wing({"wake.summation=direct"}));
  const Outcome tree = run(impulsive_wing({"wake.summation=treecode"}));
  const double diff = max_relative_difference(direct.capture, tree.capture);
  const int cl = direct.capture.column("wing.CL");
  std::printf(
      "treecode vs direct summation, %d steps, %d wake panels: max relative load difference %.3g "
      "(tolerance %.0e); CL %.6f vs %.6f\n",
      direct.summary.steps_completed, direct.summary.wake_panels, diff, kMaxTreecodeRelativeDifference,
      direct.capture.loads[static_cast<std::size_t>(cl)], tree.capture.loads[static_cast<std::size_t>(cl)]);
  EXPECT_LE(diff, kMaxTreecodeRelativeDifference);
  // The treecode must actually have run (and only there).
  const auto sums = [](const snapshot::RunSummary& s) {
    const auto it = s.diagnostics.find("wake.treecode_sums");
    return it == s.diagnostics.end() ? 0.0 : it->second;
  };
  std::printf("treecode sums: %.0f (direct run: %.0f)\n", sums(tree.summary), sums(direct.summary));
  EXPECT_GT(sums(tree.summary), 0.0);
  EXPECT_EQ(sums(direct.summary), 0.0);
  EXPECT_GT(diff, 0.0);
  EXPECT_GE(direct.summary.wake_panels, 900);
}

TEST(FastMethods, ReusedFactorisationMatchesRebuildEveryStep) {
  const Outcome rebuild = run(impulsive_wing({"solver.linear_solver=rebuild", "time.steps=15"}));
  const Outcome reuse = run(impulsive_wing({"time.steps=15"}));
  const double diff = max_relative_difference(rebuild.capture, reuse.capture);
  const double fr = rebuild.summary.diagnostics.at("solve.factorisations");
  const double fa = reuse.summary.diagnostics.at("solve.factorisations");
  std::printf(
      "reused factorisation vs rebuild every step: max relative load difference %.3g (tolerance %.0e); "
      "factorisations %.0f vs %.0f\n",
      diff, kMaxRebuildRelativeDifference, fa, fr);
  EXPECT_LE(diff, kMaxRebuildRelativeDifference);
  // Rebuild: one LU per solve (step 0 and every step); reuse: the rigid wing's, once.
  EXPECT_GE(fr, rebuild.summary.steps_completed);
  EXPECT_LE(fa, 2.0);
}

TEST(FastMethods, MergedFarWakeKeepsTheLoadsWithHalfTheFarPanels) {
  // wake.merge_after: rows older than 8 are merged in pairs every second step. The merged
  // rings keep each strip's doublet moment and the potential jump is taken out of dPhi/dt, so
  // the loads move only by the coarser far wake's geometry.
  constexpr int kMergeAfter = 8;
  const Outcome full = run(impulsive_wing({}));
  const Outcome merged = run(impulsive_wing({"wake.merge_after=" + std::to_string(kMergeAfter)}));
  const double diff = max_relative_difference(full.capture, merged.capture);
  // Largest step-to-step change of CL: a pulse at the merges would show here.
  const auto max_increment = [](const testing::Capture& c, int col, int from) {
    double m = 0.0;
    for (std::size_t k = static_cast<std::size_t>(from) + 1; k < c.history.size(); ++k)
      m = std::max(
          m, std::abs(c.history[k][static_cast<std::size_t>(col)] - c.history[k - 1][static_cast<std::size_t>(col)]));
    return m;
  };
  const int cl = full.capture.column("wing.CL");
  // Merges happen every second step, so their effect zig-zags from step to step. Largest |d_k - (d_{k-1} + d_{k+1}) /
  // 2| of d = merged - full, over CL and CD, relative to each coefficient's largest value.
  double zigzag = 0.0;
  for (const char* name : {"wing.CL", "wing.CD"}) {
    const auto col = static_cast<std::size_t>(full.capture.column(name));
    double scale = 0.0;
    for (const auto& row : full.capture.history) scale = std::max(scale, std::abs(row[col]));
    for (std::size_t k = kMergeAfter + 1; k + 1 < full.capture.history.size(); ++k) {
      const auto d = [&](std::size_t i) { return merged.capture.history[i][col] - full.capture.history[i][col]; };
      zigzag = std::max(zigzag, std::abs(d(k) - 0.5 * (d(k - 1) + d(k + 1))) / scale);
    }
  }
  const double inc_full = max_increment(full.capture, cl, kMergeAfter + 2);
  const double inc_merged = max_increment(merged.capture, cl, kMergeAfter + 2);
  const int spanwise = 24;
  const int rows_full = full.summary.wake_panels / spanwise;
  const int rows_merged = merged.summary.wake_panels / spanwise;
  std::printf(
      "merge_after %d vs the full wake, %d steps: max relative load difference %.3g (tolerance %.0e); wake rows "
      "%d vs %d; largest CL step change after the first merge %.3g vs %.3g; zig-zag of the difference %.3g "
      "(tolerance %.0e); Kelvin %.2e\n",
      kMergeAfter, full.summary.steps_completed, diff, kMaxMergedRelativeDifference, rows_merged, rows_full, inc_merged,
      inc_full, zigzag, kMaxMergeZigzag, merged.summary.diagnostics.at("kelvin.max_relative_error"));
  EXPECT_LE(zigzag, kMaxMergeZigzag) << "the merges leave a step-to-step pulse in the loads";
  EXPECT_LE(diff, kMaxMergedRelativeDifference);
  // One merge on every even step from step 2 x 8 = 16 to 40 (the rows of the start stay as shed).
  const int steps = full.summary.steps_completed;
  EXPECT_EQ(rows_full, steps);
  EXPECT_EQ(rows_merged, steps - ((steps - 2 * kMergeAfter) / 2 + 1));
  EXPECT_LE(inc_merged, inc_full * (1.0 + kMaxMergedRelativeDifference) + 1e-12)
      << "a merge made CL jump more than the impulsive start's decay does";
  EXPECT_LE(merged.summary.diagnostics.at("kelvin.max_relative_error"), 1e-12);
}

TEST(FastMethods, NoMergesNextToABody) {
  // A sphere flying with the wing, 2 chords behind its trailing edge in the wake's plane: the rows
  // at age 8 (2 chords) pass it, so every merge is skipped (a merged ring next to a body's panels
  // would change its loads by a step). The same sphere 6 chords above the wake changes nothing.
  const auto with_sphere = [](double z) {
    const std::string text = std::string("name: wing_and_sphere\nbodies:\n") + kImpulsiveWingBody + R"(  - name: ball
    placement: {position: [3.0, 0, )" +
                             std::to_string(z) + R"(]}
    motion: {velocity: [-1, 0, 0]}
    geometry: {type: sphere, radius: 0.4, axial_panels: 10, azimuthal_panels: 16}
time: {dt: 0.25, steps: 24}
wake: {merge_after: 8}
output: {section_loads: false, report: false}
)";
    return case_file::parse_case(text, "wing_and_sphere.yaml").input;
  };
  const Outcome near = run(with_sphere(-0.3));
  const Outcome far = run(with_sphere(6.0));
  const auto skipped = [](const snapshot::RunSummary& s) {
    const auto it = s.diagnostics.find("wake.merges_skipped_near_bodies");
    return it == s.diagnostics.end() ? 0.0 : it->second;
  };
  const int merge_steps = (24 - 2 * 8) / 2 + 1;  // even steps 16 ... 24
  std::printf("merges skipped next to the sphere: %.0f of %d (wake %d panels); far from it: %.0f (wake %d panels)\n",
              skipped(near.summary), merge_steps, near.summary.wake_panels, skipped(far.summary),
              far.summary.wake_panels);
  EXPECT_EQ(skipped(near.summary), merge_steps);
  EXPECT_EQ(near.summary.wake_panels, 24 * 24);
  EXPECT_EQ(skipped(far.summary), 0.0);
  EXPECT_EQ(far.summary.wake_panels, 24 * (24 - merge_steps));
}

}  // namespace
}  // namespace upanel
