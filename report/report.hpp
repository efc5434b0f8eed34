// Run directories -> one self-contained HTML report: case, geometry, loads, section loads,
// probes, validation, images, animation, 3-D view and solver diagnostics (docs/report.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "report/view3d.hpp"

namespace upanel::report {

/// How a report is made. Every field has a default that suits `upanel report`.
struct ReportOptions {
  /// Directory with report.mustache, its partials (*.mustache), report.css, report.js and
  /// viewer.js; "" = default_templates_dir() (the project's templates/). Users point this at
  /// their own copy to restyle reports.
  std::string templates_dir;
  /// Root of Debian's JavaScript packages: dygraphs/dygraph.min.js (libjs-dygraphs) and
  /// three/three.min.js (libjs-three) are inlined into the page from here.
  std::string javascript_dir = "/usr/share/javascript";
  /// Program and version named in the page ("upanel 0.1.0 (git abc1234)").
  std::string generator = "upanel";
  /// ISO 8601 UTC time shown as "report generated"; "" = now. Tests pin it.
  std::string generated_utc;
  /// Animations up to this many bytes in total are embedded as data URIs; a larger one is
  /// linked relative to the report. 20 MB keeps the page quick to open and to e-mail.
  std::uintmax_t max_inline_video_bytes = 20'000'000;
  /// Frames in the frame strip between the first and the last (full PNGs, ~200 kB each at 1280x720).
  int strip_frames = 6;
  /// Single-run reports: an interactive WebGL view of the snapshots (needs libjs-three).
  bool three_d_view = true;
  View3DOptions view3d;
  /// A comparison of a sweep's members: its sweep.csv (BuildOptions::sweep_table), or "".
  std::string sweep_table;
};

/// The rendered page and the remarks for the user (missing libraries, unreadable snapshots).
struct RenderedReport {
  std::string html;
  std::vector<std::string> warnings;
  bool comparison = false;
};

/// What write_report wrote.
struct ReportResult {
  std::string file;  ///< absolute path of the report
  std::uintmax_t bytes = 0;
  std::vector<std::string> warnings;
  bool comparison = false;
  bool recorded = false;  ///< listed in the run's manifest.json "files" as "report"
};

/// The project's templates/ directory (compiled in).
[[nodiscard]] std::string default_templates_dir();

/// RUN_DIR/report.html for one run; "comparison.html" (current directory) for several.
[[nodiscard]] std::string default_report_path(const std::vector<std::string>& run_dirs);

/// Renders the report of `run_dirs` (one: a case report; several: a comparison with loads
/// overlaid, one legend entry per run) as it would be written to `out_file` (relative links
/// are made from its directory). Reads the run directories only (architecture R2, R3).
/// Throws std::invalid_argument for no runs, upanel::IoError from the run-directory reader,
/// ReportIoError and TemplateError.
[[nodiscard]] RenderedReport render_report(const std::vector<std::string>& run_dirs, const std::string& out_file,
                                           const ReportOptions& options);

/// render_report, then writes `out_file` atomically ("" = default_report_path). A single-run
/// report written inside its run directory is recorded in manifest.json "files" as "report".
[[nodiscard]] ReportResult write_report(const std::vector<std::string>& run_dirs, const std::string& out_file,
                                        const ReportOptions& options);

}  // namespace upanel::report
