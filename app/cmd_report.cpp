// `upanel report` (self-contained HTML report of one or several run directories) and the
// report `upanel run` writes at the end.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <set>
#include <string>

#include "app/arguments.hpp"
#include "app/commands.hpp"
#include "app/messages.hpp"
#include "app/report_commands.hpp"
#include "common/errors.hpp"
#include "report/errors.hpp"
#include "report/report.hpp"
#include "solver/snapshot/ownership.hpp"

namespace upanel::app {
namespace {

report::ReportOptions report_options(const ReportCliOptions& o) {
  report::ReportOptions r;
  r.templates_dir = o.templates;
  r.javascript_dir = o.javascript_dir;
  r.generator = version_string();
  r.max_inline_video_bytes = static_cast<std::uintmax_t>(std::llround(o.max_video_mb * 1e6));
  r.strip_frames = o.strip;
  r.three_d_view = !o.no_3d;
  r.sweep_table = o.sweep_table;
  return r;
}

/// Writes the report of `run_dirs` and prints where it is; failures propagate as upanel::Error.
void run_report(const std::vector<std::string>& run_dirs, const ReportCliOptions& options) {
  const report::ReportResult r = report::write_report(run_dirs, options.out, report_options(options));
  for (const std::string& w : r.warnings) std::fprintf(stderr, "upanel: warning: report: %s\n", w.c_str());
  if (!options.quiet)
    std::printf("%s: %s (%s)\n", r.comparison ? "comparison report" : "report", r.file.c_str(),
                (std::to_string((r.bytes + 500) / 1000) + " kB").c_str());
}

}  // namespace

ExitCode cmd_report(const ReportCliOptions& options) {
  if (!options.out.empty())
    check_output_path("--out", options.out, ".html", {}, "<meta name=\"generator\" content=\"upanel ");
  // Each run directory locked once (one may be named twice), so no run writes while it is read.
  std::vector<snapshot::DirectoryLock> locks;
  std::set<std::string> locked;
  locks.reserve(options.run_dirs.size());
  const bool writes_into = options.out.empty() && options.run_dirs.size() == 1;  // RUN_DIR/report.html
  for (const std::string& dir : options.run_dirs) {
    std::error_code ec;
    const std::string key = std::filesystem::weakly_canonical(dir, ec).string();
    if (!locked.insert(ec ? dir : key).second) continue;
    locks.emplace_back(dir, snapshot::command_line(), writes_into);
  }
  run_report(options.run_dirs, options);
  return ExitCode::Ok;
}

ExitCode write_report_for_run(const std::string& run_dir, bool quiet) {
  ReportCliOptions o;
  o.quiet = quiet;
  try {
    run_report({run_dir}, o);
    return ExitCode::Ok;
  } catch (const upanel::Error& e) {
    // The run itself succeeded; its directory is complete without the report.
    report_warning("no report written", e, "(run `upanel report " + run_dir + "` to retry)");
    return e.exit_code();
  }
}

void register_report_commands(CLI::App& cli, ReportCliOptions& o, CLI::App** cmd) {
  CLI::App* rc = cli.add_subcommand("report", "Write a self-contained HTML report of one run, or compare several");
  rc->footer(
      "One run: RUN_DIR/report.html. Several: a comparison with their loads overlaid (comparison.html).\n"
      "The page needs no network: CSS, scripts (libjs-dygraphs, libjs-three), images and the animation\n"
      "are inside it. See docs/report.md.");
  rc->add_option("run_dirs", o.run_dirs, "Run directories written by `upanel run`")
      ->required()
      ->check(run_directory_argument("upanel report"));
  rc->add_option("--out,-o", o.out, "Report file (default: RUN_DIR/report.html; comparison.html for several runs)");
  rc->add_option("--templates", o.templates,
                 "Directory with report.mustache, partials, report.css, report.js, viewer.js")
      ->check(directory_argument());
  rc->add_option("--js-dir", o.javascript_dir, "Where Debian's JavaScript packages are")->capture_default_str();
  rc->add_option("--max-video-mb", o.max_video_mb, "Embed animations up to this size in total [MB]; link larger ones")
      ->capture_default_str()
      ->check(finite_number(0.0, 1e6));
  rc->add_option("--sweep-table", o.sweep_table,
                 "The sweep.csv of `upanel sweep` when the runs are its members: a sweep section with its polars")
      ->check(CLI::ExistingFile);
  rc->add_option("--strip", o.strip, "Frames in the frame strip")->capture_default_str()->check(CLI::Range(0, 100));
  rc->add_flag("--no-3d", o.no_3d, "Leave out the interactive 3-D view of the last snapshot");
  rc->add_flag("--quiet,-q", o.quiet, "Print only errors and warnings");
  *cmd = rc;
}

}  // namespace upanel::app
