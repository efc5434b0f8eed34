// `upanel sweep`: one run per value of a case parameter, in parallel child processes.
#pragma once

#include <string>
#include <vector>

#include "common/errors.hpp"

namespace CLI {
class App;
}

namespace upanel::app {

/// `upanel sweep CASE.yaml --set PATH=v1,v2,... [--jobs N] [--out DIR]`.
struct SweepCliOptions {
  std::string case_file;
  /// PATH=VALUE overrides. One with several comma-separated values (commas inside [...] or {...}
  /// belong to the value) is swept; several swept overrides must list equally many values and
  /// are zipped (member k takes the k-th of each); single values apply to every member.
  std::vector<std::string> overrides;
  std::string out_dir;     ///< "" = runs/<case name>_sweep
  int jobs = 0;            ///< members run at once; 0 = the core count
  bool no_report = false;  ///< skip the comparison report (upanel report over all members)
  bool quiet = false;
};

/// Runs the sweep and prints a summary table; returns an exit code (app/exit_codes.hpp): bad
/// input when an override or a member's case is invalid (nothing run), run failed when a member
/// failed (the others are complete).
ExitCode cmd_sweep(const SweepCliOptions& options);

/// Adds the `sweep` subcommand to `cli`, bound to `options`; *cmd receives it.
void register_sweep_commands(CLI::App& cli, SweepCliOptions& options, CLI::App** cmd);

}  // namespace upanel::app
