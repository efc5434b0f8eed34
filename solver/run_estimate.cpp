// The cost model of a run. Its constants were measured on the shipped cases (full runs, 2
// threads; bench/RESULTS.md "Run estimate") and are kept relative to the time of one dense
// assembly pair, which estimate_run's caller times on the machine at hand.
#include "solver/run_estimate.hpp"

#include "common/errors.hpp"
#include "common/limits.hpp"
#include "common/text.hpp"
#include "solver/wake_influence.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <string>

namespace upanel::solver {

namespace {

/// Resident memory of the program before any matrix (libraries, meshes, buffers) [bytes].
constexpr double kBaseBytes = 122e6;
/// Dense #N×#N arrays at the peak: the system matrix A (C with the Kutta-folded columns; C's
/// own trailing-edge columns come on top, 2 per trailing-edge segment), the source influence B
/// (not kept with rigid sources, where B is freed before the LU is allocated, nor for bodies
/// moving relative to each other, where only B sigma is formed) and A's LU factors.
/// Several bodies' preconditioner blocks replace that LU once GMRES takes over (a single
/// body's block is the LU itself), so they never add to it. Measured peaks of the shipped
/// cases lie within 5 % of kBaseBytes + these (bench/RESULTS.md, "Peak memory").
constexpr double kMatrices = 3.0;
constexpr double kMatricesWithoutB = 2.0;
/// One snapshot's bytes per body or wake panel (base64 VTK XML with its point and cell data).
constexpr double kSnapshotBytesPerPanel = 170.0;

// Costs in units of one assembly pair (about 40 ns on the reference machine):
/// One floating-point operation of the dense LU (2/3 N^3 of them).
constexpr double kLuFlop = 1.2e-3;
/// One matrix entry of a solve per step: a rigid configuration back-substitutes the LU; bodies
/// moving relative to each other run GMRES (about 10 matrix-vector products).
constexpr double kSolveEntryRigid = 0.026;
constexpr double kSolveEntryGmres = 0.26;
/// One wake panel on one body collocation point (velocity form and its potential rate).
constexpr double kWakeOnBodyPair = 0.075;
/// One source panel on one wake point of the free rollup (bodies and wakes on the wake).
constexpr double kRollupPair = 0.05;

}  // namespace

long long wake_panels_after(const RunShape& s, int step) {
  if (!s.unsteady || s.trailing_edge_segments == 0) return s.trailing_edge_segments;  // the fixed steady wake
  long long rows = s.start_rows + step;
  // One pair merged on every even step from step 2 merge_after on (WakeSet::coarsen; pairs near
  // a body are left as shed, so this is the fewest panels the run can have).
  if (s.merge_after > 0 && step >= 2 * s.merge_after) rows -= (step - 2 * s.merge_after) / 2 + 1;
  if (s.max_rows > 0) rows = std::min<long long>(rows, s.max_rows);
  return rows * s.trailing_edge_segments;
}

std::vector<double> step_seconds(const RunShape& s) {
  const int steps = s.unsteady ? s.steps : 0;
  const auto n = static_cast<double>(std::accumulate(s.body_panels.begin(), s.body_panels.end(), 0LL));
  std::vector<double> out(static_cast<std::size_t>(steps) + 1, 0.0);
  for (int k = 1; k <= steps; ++k) {
    const auto w = static_cast<double>(wake_panels_after(s, k));
    double cost = (s.relative_motion ? kSolveEntryGmres : kSolveEntryRigid) * n * n + kWakeOnBodyPair * n * w;
    if (s.free_rollup) cost += kRollupPair * (w + s.trailing_edge_segments) * (n + w);
    out[static_cast<std::size_t>(k)] = s.seconds_per_pair * cost + (s.relative_motion ? s.between_bodies_seconds : 0.0);
  }
  return out;
}

RunEstimate estimate_run(const RunShape& s) {
  RunEstimate e;
  e.body_panels = std::accumulate(s.body_panels.begin(), s.body_panels.end(), 0LL);
  const auto n = static_cast<double>(e.body_panels);
  const int steps = s.unsteady ? s.steps : 0;
  e.wake_panels = wake_panels_after(s, steps);

  e.matrix_bytes = 8.0 * n * n;
  // A steady normalisation solves the case again after the run has freed its matrices.
  // Bodies moving relative to each other stream B sigma with A (in blocks of 128 columns).
  e.matrices = s.rigid_sources || s.relative_motion ? kMatricesWithoutB : kMatrices;
  if (s.relative_motion && !s.rigid_sources && n > 0.0) e.matrices += std::min(1.0, 128.0 / n);
  if (n > 0.0) {
    e.matrices += std::min(1.0, 2.0 * s.trailing_edge_segments / n);
    // The wake's potential on the collocation points, summed directly below the treecode's
    // size: one #N×#W block beside A and its LU.
    const double direct_wake = std::min<double>(static_cast<double>(e.wake_panels), kTreecodeMinPanels);
    e.matrices += direct_wake / n;
  }
  e.memory_bytes = kBaseBytes + e.matrices * e.matrix_bytes;

  const double pair = s.seconds_per_pair;
  const double setup = pair * (n * n + kLuFlop * (2.0 / 3.0) * n * n * n);
  e.setup_seconds = setup * (s.steady_normalisation ? 2.0 : 1.0);

  for (int k = 0; k <= steps; ++k) {
    if (k == 0 || k == steps || k % std::max(1, s.snapshot_every) == 0) {
      e.snapshot_bytes += kSnapshotBytesPerPanel * (n + static_cast<double>(wake_panels_after(s, k)));
      ++e.snapshots;
    }
  }
  const std::vector<double> per_step = step_seconds(s);
  e.step_seconds = std::accumulate(per_step.begin(), per_step.end(), 0.0);
  return e;
}

void require_within_budget(const RunEstimate& e, const std::string& source_file) {
  std::vector<InputProblem> problems;
  const double budget = memory_budget_bytes();
  if (e.memory_bytes > budget)
    problems.push_back(InputProblem{
        source_file, 0, 0, "bodies",
        "the run needs about " + describe_bytes(e.memory_bytes) + " of memory (" + format_sig(e.matrices, 2) +
            " dense " + std::to_string(e.body_panels) + " x " + std::to_string(e.body_panels) + " matrices of " +
            describe_bytes(e.matrix_bytes) + " each), above the limit of " + describe_bytes(budget) +
            (std::getenv("UPANEL_MAX_MEMORY_MB") != nullptr ? " (set by UPANEL_MAX_MEMORY_MB)"
                                                            : " (this machine's memory)") +
            "; expected fewer panels (raise the limit with the environment variable UPANEL_MAX_MEMORY_MB)"});
  if (!problems.empty()) throw InputError(problems);
}

}  // namespace upanel::solver
