// Run data -> ReportView: chooses what to show and formats every number (R5).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "report/run_data.hpp"
#include "report/view.hpp"
#include "report/view3d.hpp"

namespace upanel::report {

/// What build_view needs besides the runs.
struct BuildOptions {
  std::string out_directory;                           ///< directory the report is written to (for relative links)
  std::string generator;                               ///< program and version that writes the report
  std::string generated_utc;                           ///< ISO 8601 time the report is generated
  std::uintmax_t max_inline_video_bytes = 20'000'000;  ///< per report, over all runs
  int strip_frames = 6;                                ///< thumbnails between the first and the last frame
  bool three_d_view = true;                            ///< single-run reports: interactive view of the snapshots
  View3DOptions view3d;
  /// sweep.csv of the sweep whose members are the runs (docs/sweeps.md), or "": adds the sweep's
  /// table and its loads against the swept values.
  std::string sweep_table;
};

/// Builds the report of `runs` (one: a case report; several: a comparison with loads
/// overlaid, one legend entry per run). Labels of the runs must be set and unique.
/// Appends remarks for the user (a snapshot that could not be read, an unplayable video)
/// to `warnings`. Throws ReportIoError when an embedded file cannot be read.
[[nodiscard]] ReportView build_view(const std::vector<RunData>& runs, const BuildOptions& options,
                                    std::vector<std::string>& warnings);

/// Gives every run a unique label: the case name; the directory name where names repeat;
/// "NAME (k)" where those repeat too.
void assign_labels(std::vector<RunData>& runs);

}  // namespace upanel::report
