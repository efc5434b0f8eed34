// The interactive 3-D view of a snapshot: triangles, colours and edges as compact binary arrays.
#pragma once

#include <optional>

#include "common/colour_range.hpp"
#include "report/view.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::report {

/// Limits of the 3-D view.
struct View3DOptions {
  /// Panels (body + wake) above which no view is made: each panel costs ~100 bytes of page
  /// and a 200k-panel scene makes a laptop browser sluggish.
  int max_panels = 200000;
  /// Panels above which body panel edges are left out (dense edges read as a solid colour).
  int max_edge_panels = 40000;
};

/// Body panels coloured by Cp (Moreland coolwarm, centred on Cp = 0 when the range spans it)
/// over `cp_range`, and translucent wake panels, as JSON with base64 little-endian Float32
/// positions [m] and Uint8 RGB colours (three vertices per triangle; quads split along a-c).
/// `cp_range` is the run's (add_cp_samples), the rule `upanel render` colours its frames by; when
/// empty, that rule over this snapshot alone. Panels beyond the range take the end colours and
/// the colour bar says how many and how far. Absent when the snapshot has no body panels or
/// more than options.max_panels panels.
[[nodiscard]] std::optional<View3D> make_view3d(const snapshot::Snapshot& snapshot, const View3DOptions& options,
                                                const ColourRange& cp_range = {});

/// Adds the area-weighted Cp of a snapshot's body panels to `samples`: over every snapshot of a
/// run, samples.range() is the run's Cp range as `upanel render` chooses it for its frames
/// (steps 0 and 1 left out when later steps are added).
void add_cp_samples(ColourRangeSamples& samples, const snapshot::Snapshot& snapshot);

}  // namespace upanel::report
