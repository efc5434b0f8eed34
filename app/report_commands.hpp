// `upanel report`: options as parsed from the command line, the command, and the report that
// `upanel run` writes at the end of a run.
#pragma once

#include <string>
#include <vector>

#include "common/errors.hpp"

namespace CLI {
class App;
}

namespace upanel::app {

/// `upanel report RUN_DIR [RUN_DIR ...]` (docs/report.md documents every flag).
struct ReportCliOptions {
  std::vector<std::string> run_dirs;
  std::string out;        ///< "" = RUN_DIR/report.html (one run), comparison.html (several)
  std::string templates;  ///< "" = the project's templates/
  std::string javascript_dir = "/usr/share/javascript";  ///< Debian libjs-* root
  double max_video_mb = 20.0;                            ///< embed animations up to this size [MB], else link them
  int strip = 6;                                         ///< frames in the frame strip
  bool no_3d = false;                                    ///< leave out the interactive 3-D view
  std::string sweep_table;  ///< sweep.csv when the runs are a sweep's members (upanel sweep passes it)
  bool quiet = false;
};

/// Writes the report; returns an exit code (app/exit_codes.hpp).
ExitCode cmd_report(const ReportCliOptions& options);

/// Adds the `report` subcommand to `cli`, bound to `options`; *cmd receives it.
void register_report_commands(CLI::App& cli, ReportCliOptions& options, CLI::App** cmd);

/// The report `upanel run` writes at the end (RUN_DIR/report.html, default options). Prints
/// its path (unless quiet) and warnings; a report that cannot be written is a warning, never a
/// failed run. Returns ExitCode::Ok, or the exit code the failure would have as `upanel report`.
ExitCode write_report_for_run(const std::string& run_dir, bool quiet);

}  // namespace upanel::app
