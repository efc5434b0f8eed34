// What a run will cost before it starts: memory, disk and time, for `upanel check`.
#pragma once

#include <string>
#include <vector>

namespace upanel::solver {

/// The sizes a run's cost follows, known from the case and the built meshes.
struct RunShape {
  std::vector<int> body_panels;    ///< #panels of each body
  int trailing_edge_segments = 0;  ///< of all bodies: wake panels shed per step
  bool unsteady = false;
  int steps = 0;        ///< time steps (0 for a steady solve)
  int start_rows = 0;   ///< wake rows at step 0 (a steady start), else 0
  int max_rows = 0;     ///< WakeOptions::max_rows (0 = keep all)
  int merge_after = 0;  ///< WakeOptions::merge_after (0 = off)
  bool free_rollup = true;
  bool relative_motion = false;  ///< bodies move relative to each other (GMRES, re-assembly, B sigma streamed)
  bool rigid_sources = false;    ///< sigma stays the bodies' rigid motion: B is not kept (BodySystem)
  int snapshot_every = 1;
  bool steady_normalisation = false;  ///< a validation curve divides by a steady solve after the run
  /// Seconds per panel-on-point influence (doublet and source) of the dense assembly on this
  /// machine, timed on a sample of the case's own panels.
  double seconds_per_pair = 0.0;
  /// Seconds to assemble the blocks between bodies once (timed the same way), when they move
  /// relative to each other.
  double between_bodies_seconds = 0.0;
};

/// The estimate. Memory and disk follow from the sizes; the times scale costs measured on the
/// shipped cases (bench/RESULTS.md, "Run estimate") by this machine's timed sample: expect the
/// right order of magnitude (the shipped cases run within a factor of 2 of it), not a promise.
struct RunEstimate {
  long long body_panels = 0;
  long long wake_panels = 0;  ///< at the end of the run
  int snapshots = 0;
  double matrix_bytes = 0.0;    ///< one dense #N×#N matrix of doubles
  double matrices = 0.0;        ///< dense #N×#N arrays held at the peak (body blocks as fractions)
  double memory_bytes = 0.0;    ///< peak resident memory
  double snapshot_bytes = 0.0;  ///< all snapshot files on disk
  double setup_seconds = 0.0;   ///< assembly and factorisation, once (twice with a steady normalisation)
  double step_seconds = 0.0;    ///< every time step together
};

[[nodiscard]] RunEstimate estimate_run(const RunShape& shape);

/// Throws InputError (field "bodies") when the estimate's peak memory exceeds
/// memory_budget_bytes() (common/limits.hpp), saying how much the run needs, how much there is
/// and how to raise the limit: the run is refused before it allocates, where it would
/// otherwise fail part-way (or be killed by the kernel's out-of-memory killer).
void require_within_budget(const RunEstimate& estimate, const std::string& source_file);

/// The estimated seconds of each step k = 0..steps of the stepping, without the one-time
/// assembly and factorisation (step 0, the steady start or the steady solve, is 0 for an
/// impulsive start). Their shape is what a progress display needs: the steps grow dearer as
/// the wake grows.
[[nodiscard]] std::vector<double> step_seconds(const RunShape& shape);

/// Wake panels after `step` steps: the shed rows, less those max_rows drops and merge_after
/// merges (all of them: pairs a run leaves as shed near a body are not foreseen).
[[nodiscard]] long long wake_panels_after(const RunShape& shape, int step);

}  // namespace upanel::solver
