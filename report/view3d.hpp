// The interactive 3-D view of a run's snapshots: geometry, colours and wakes as compact binary arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/colour_range.hpp"
#include "report/view.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::report {

/// Limits of the 3-D view.
struct View3DOptions {
  /// Panels (body + wake) of the last snapshot above which no view is made: a 200k-panel scene
  /// makes a laptop browser sluggish.
  int max_panels = 200000;
  /// Body panels above which panel edges are left out (dense edges read as a solid colour).
  int max_edge_panels = 40000;
  /// Snapshots the view steps through at most, evenly spaced from the first to the last: enough
  /// to follow a wake rolling up or a rotor turning, while a run written every step (hundreds
  /// of snapshots) does not make the page hundreds of times heavier.
  int max_snapshots = 24;
  /// Embedded snapshot data [bytes of base64] at most: fewer snapshots are chosen when the last
  /// one (the largest: the wake grows) times their number would exceed it. 12 MB keeps a report
  /// mailable with the 20 MB default video budget (the Wagner case embeds 1.7 MB for its 11
  /// snapshots).
  std::uintmax_t max_bytes = 12'000'000;
};

/// The view of `snapshots` (in step order; the view opens at the last): body panels coloured by
/// Cp (Moreland coolwarm, centred on Cp = 0 when the range spans it) over `cp_range` (the run's,
/// add_cp_samples: the rule `upanel render` colours its frames by; when empty, that rule over
/// these snapshots), translucent wake panels and panel edges. data_json holds, per snapshot,
/// base64 little-endian Float32 vertex positions [m] of the body and the wake, Int32 faces (4
/// per panel, -1 for triangles; body faces shared while the body mesh stays the same) and a
/// Uint8 colour index per body panel into a 256-colour palette; the colour bar is the same for
/// every snapshot, and each snapshot says how many of its panels lie beyond the range.
/// `steps_note` says when the snapshots are a subsample of the run's. Absent when there is no
/// snapshot, the last has no body panels or more than options.max_panels panels.
[[nodiscard]] std::optional<View3D> make_view3d(const std::vector<snapshot::Snapshot>& snapshots,
                                                const View3DOptions& options, const ColourRange& cp_range = {},
                                                const std::string& steps_note = "");

/// The view of one snapshot: make_view3d({snapshot}, ...).
[[nodiscard]] std::optional<View3D> make_view3d(const snapshot::Snapshot& snapshot, const View3DOptions& options,
                                                const ColourRange& cp_range = {});

/// The view of a run: reads its snapshot files (in time order), colours them by the run's Cp
/// range over every snapshot and embeds at most options.max_snapshots of them (and
/// options.max_bytes), evenly spaced, first and last included, saying so when they are fewer
/// than the run's. Appends to `warnings` what could not be read or shown.
[[nodiscard]] std::optional<View3D> make_run_view3d(const std::vector<std::string>& snapshot_files,
                                                    const View3DOptions& options, std::vector<std::string>& warnings);

/// Which of `count` snapshots a view embeds when it takes at most `limit` (>= 1): all when they
/// fit, else `limit` evenly spaced indices, the first and the last included.
[[nodiscard]] std::vector<std::size_t> choose_snapshots(std::size_t count, std::size_t limit);

/// Adds the area-weighted Cp of a snapshot's body panels to `samples`: over every snapshot of a
/// run, samples.range() is the run's Cp range as `upanel render` chooses it for its frames
/// (steps 0 and 1 left out when later steps are added).
void add_cp_samples(ColourRangeSamples& samples, const snapshot::Snapshot& snapshot);

}  // namespace upanel::report
