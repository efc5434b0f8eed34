// Sweep files: a family of runs of one case, as YAML (docs/sweeps.md). Read here, beside the
// case reader, so a sweep file's problems carry file:line:column as a case file's do.
#pragma once

#include <string>
#include <vector>

namespace upanel::case_file {

/// One swept key: the case path it overrides and the value of every member, as YAML text
/// ("4", "[0, 0, 1.5]"), so each becomes one `--set PATH=VALUE` of its member.
struct SweepAxis {
  std::string path;
  std::vector<std::string> values;
  /// Axes of one group are zipped, and the groups form the grid: a sweep file's `NAME: {zip:
  /// {PATH: [...], ...}, labels: [...]}` (the crossing angle as a velocity and a heading that
  /// change together). "" = a group of its own.
  std::string group;
  std::vector<std::string> labels;  ///< the group's member labels ("90", "45"); empty = the values
};

/// How members are formed from several axes.
enum class SweepCombine {
  Grid,  ///< the cartesian product, the last axis varying fastest
  Zip    ///< member k takes the k-th value of every axis (equal lengths)
};

/// What `upanel sweep --engine slurm` asks the scheduler for; "" / 0 = the cluster's default.
struct SlurmOptions {
  std::string partition;
  std::string time;                  ///< sbatch --time, e.g. "00:30:00"
  int cpus_per_task = 0;             ///< 0: 1 per member
  std::string memory;                ///< sbatch --mem, e.g. "4G"
  std::vector<std::string> options;  ///< further sbatch options, one per element ("--account=x")
};

/// A sweep file as read: paths absolute, values as YAML text.
struct SweepFile {
  std::string source;     ///< the sweep file ("" when the sweep comes from the command line)
  std::string case_file;  ///< absolute path of the case every member runs
  SweepCombine combine = SweepCombine::Grid;
  std::vector<SweepAxis> axes;
  std::vector<std::string> fixed;  ///< "PATH=VALUE" applied to every member
  std::string out_dir;             ///< "" = runs/<case>_sweep
  std::string engine = "local";    ///< "local" or "slurm"
  int jobs = 0;                    ///< members at once for the local engine; 0 = the core count
  SlurmOptions slurm;
};

/// True when `path` is a YAML file whose top level is a map with the key `sweep` (a sweep
/// file, not a case file). False for anything unreadable: the case reader then reports it.
[[nodiscard]] bool is_sweep_file(const std::string& path);

/// Reads a sweep file. Relative paths (`case`, `output`) are taken from the sweep file's
/// folder. Throws InputError listing every problem with file:line:column, field, value and
/// what was expected; IoError when the file cannot be read.
[[nodiscard]] SweepFile read_sweep_file(const std::string& path);

/// Same, from YAML text; `source_name` is used in messages, `base_dir` for relative paths.
[[nodiscard]] SweepFile parse_sweep(const std::string& yaml_text, const std::string& source_name,
                                    const std::string& base_dir);

/// The member values of one `--set PATH=TEXT` of the command line: TEXT split at commas outside
/// brackets, braces and quotes ("1,2,3" is three values, "[1,2,3]" one), or a range written as
/// a YAML map ("{from: 0, to: 8, count: 5}" or "{from: 0, to: 8, step: 2}"). Throws InputError
/// (file "--set") naming the override.
/// *is_range (when given) says whether TEXT was a range: a range is swept even when it gives
/// one value.
[[nodiscard]] SweepAxis sweep_axis_from_override(const std::string& text, bool* is_range = nullptr);

/// The values of a range: `count` equally spaced values from `from` to `to` inclusive, or from
/// `from` in steps of `step` up to `to` (inclusive within a relative 1e-9 of a step), each the
/// shortest text that reads back the same double. Returns "" in `why` and the values, or the
/// reason they cannot be formed (count < 2, a step of the wrong sign or zero, more than
/// kMaxSweepMembers values).
[[nodiscard]] std::vector<std::string> range_values(double from, double to, double count, double step, bool by_count,
                                                    std::string& why);

/// A bound on the members of one sweep: each is a run directory and a process.
inline constexpr std::size_t kMaxSweepMembers = 10000;

}  // namespace upanel::case_file
