// The run estimate of `upanel check`: its wake growth is the solver's, its memory and disk
// arithmetic are what the header promises.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "solver/run_estimate.hpp"
#include "solver/simulation.hpp"
#include "support/test_cases.hpp"

namespace upanel {
namespace {

/// Wake panels of the last step of a real run of `input`.
long long wake_panels_of_run(const solver::SimulationInput& input) {
  solver::Simulation sim(input);
  return sim.run({}).wake_panels;
}

TEST(RunEstimate, WakeGrowthIsTheSolvers) {
  // A small impulsively started wing: 8 trailing-edge segments per step; half a chord of travel
  // per step, so the rows merge_after merges are clear of the wing.
  solver::SimulationInput in = testing::wagner_case(4.0, "0012", 4, 8, 5.0, 0.5, 20);
  struct Variant {
    const char* name;
    int max_rows, merge_after;
  };
  for (const Variant v : {Variant{"every row", 0, 0}, Variant{"max_rows 9", 9, 0}, Variant{"merge_after 4", 0, 4}}) {
    in.wake.max_rows = v.max_rows;
    in.wake.merge_after = v.merge_after;
    const solver::Simulation sim(in);
    const solver::RunShape shape = sim.run_shape(1, false);
    const long long estimated = solver::estimate_run(shape).wake_panels;
    const long long ran = wake_panels_of_run(in);
    std::printf("%s: estimated %lld wake panels, the run has %lld\n", v.name, estimated, ran);
    EXPECT_EQ(shape.trailing_edge_segments, 8) << v.name;
    EXPECT_EQ(estimated, ran) << v.name;
  }
}

TEST(RunEstimate, MemoryDiskAndSnapshotsFollowTheSizes) {
  solver::RunShape s;
  s.body_panels = {1000, 500};
  s.trailing_edge_segments = 10;
  s.unsteady = true;
  s.steps = 20;
  s.snapshot_every = 5;
  s.seconds_per_pair = 40e-9;
  const solver::RunEstimate e = solver::estimate_run(s);
  EXPECT_EQ(e.body_panels, 1500);
  EXPECT_EQ(e.wake_panels, 200);
  EXPECT_EQ(e.snapshots, 5);  // steps 0, 5, 10, 15, 20
  EXPECT_DOUBLE_EQ(e.matrix_bytes, 8.0 * 1500 * 1500);
  EXPECT_GT(e.memory_bytes, 3 * e.matrix_bytes);
  // Each snapshot holds the bodies and the wake of its step.
  EXPECT_GT(e.snapshot_bytes, 5 * 1500 * 100.0);
  EXPECT_GT(e.step_seconds, 0.0);

  // A steady normalisation solves the case once more, after the run has freed its matrices:
  // twice the set-up time, the same peak.
  s.steady_normalisation = true;
  const solver::RunEstimate twice = solver::estimate_run(s);
  EXPECT_DOUBLE_EQ(twice.matrices, e.matrices);
  EXPECT_DOUBLE_EQ(twice.setup_seconds, 2 * e.setup_seconds);
  // A, B and A's LU, C's trailing-edge columns (2 of 1500 per segment) and the direct wake
  // sum's block (200 wake panels); several bodies' preconditioner blocks take the LU's place.
  solver::RunShape one = s, two = s;
  one.body_panels = {1500};
  two.body_panels = {1000, 500};
  EXPECT_DOUBLE_EQ(solver::estimate_run(one).matrices, 3.0 + (20.0 + 200.0) / 1500.0);
  EXPECT_DOUBLE_EQ(solver::estimate_run(two).matrices, 3.0 + (20.0 + 200.0) / 1500.0);
  // Rigid sources: B is freed before the LU exists; bodies moving relative to each other
  // stream B sigma (128 source columns at a time).
  one.rigid_sources = true;
  EXPECT_DOUBLE_EQ(solver::estimate_run(one).matrices, 2.0 + (20.0 + 200.0) / 1500.0);
  two.relative_motion = true;
  EXPECT_DOUBLE_EQ(solver::estimate_run(two).matrices, 2.0 + (128.0 + 20.0 + 200.0) / 1500.0);

  // The one-time work grows as N^3 (factorisation), the per-step work with the wake.
  solver::RunShape big = s;
  big.body_panels = {3000, 0};
  EXPECT_GT(solver::estimate_run(big).setup_seconds, 6 * twice.setup_seconds);
}

}  // namespace
}  // namespace upanel
