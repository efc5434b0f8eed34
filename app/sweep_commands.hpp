// `upanel sweep`: a family of runs of one case (docs/sweeps.md), on this machine or on Slurm.
#pragma once

#include <string>
#include <vector>

#include "common/errors.hpp"

namespace CLI {
class App;
}

namespace upanel::app {

/// `upanel sweep CASE.yaml --set PATH=v1,v2,... | SWEEP.yaml | --resume DIR`.
struct SweepCliOptions {
  std::string file;  ///< a case file (with swept --set) or a sweep file (top-level key `sweep`)
  /// PATH=VALUES overrides. One with several comma-separated values (commas inside [...] or {...}
  /// belong to the value) or a range {from, to, count|step} is swept; single values apply to
  /// every member.
  std::vector<std::string> overrides;
  bool zip = false;     ///< several swept keys: zipped instead of the grid
  std::string out_dir;  ///< "" = the sweep file's output, else runs/<case name>_sweep
  int jobs = -1;        ///< local engine: members at once; 0 = the core count, -1 = the file's
  std::string engine;   ///< "local" / "slurm"; "" = the sweep file's (local by default)
  bool dry_run = false;
  bool force = false;     ///< replace an earlier sweep of the same case in the directory
  std::string resume;     ///< SWEEP_DIR: run only the members that are missing or failed
  bool wait = false;      ///< slurm: wait for the sweep to end, with progress
  std::string partition;  ///< slurm settings ("" / 0 = the sweep file's)
  std::string time_limit;
  int cpus_per_task = 0;
  std::string memory;
  std::vector<std::string> sbatch_options;
  bool no_report = false;  ///< skip the comparison report
  bool quiet = false;
  // The steps a Slurm job runs (hidden from --help): one member, and the gather.
  int run_member = -1;
  std::string member_dir;
  std::string gather;
  std::string slurm_job;
};

/// Runs the sweep (or submits it) and prints a summary; returns an exit code: bad input when
/// an override or a member's case is invalid (nothing run), run failed when a member failed
/// (the others are complete).
ExitCode cmd_sweep(const SweepCliOptions& options);

/// Adds the `sweep` subcommand to `cli`, bound to `options`; *cmd receives it.
void register_sweep_commands(CLI::App& cli, SweepCliOptions& options, CLI::App** cmd);

}  // namespace upanel::app
