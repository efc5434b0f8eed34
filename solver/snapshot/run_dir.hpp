// The run directory: the only interface between the solver and rendering/reporting.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "solver/snapshot/snapshot.hpp"

namespace upanel::snapshot {

/// The fixed names of a run directory (docs/file-formats.md).
inline constexpr const char* kManifestFile = "manifest.json";
inline constexpr const char* kLoadsFile = "loads.csv";
inline constexpr const char* kPvdFile = "snapshots.pvd";
inline constexpr const char* kSnapshotDir = "snapshots";
inline constexpr const char* kReportFile = "report.html";

/// Current manifest.json schema version; readers reject newer major versions.
inline constexpr int kManifestSchemaVersion = 1;

/// Facts about a run that go into manifest.json besides the summary.
struct RunInfo {
  std::string case_name;
  std::string case_description;
  std::string case_file;  ///< as given on the command line
  std::string case_yaml;  ///< resolved case (every default filled in)
  std::string upanel_version;
  std::string git_revision;  ///< "" when unknown
  std::string started_utc;   ///< ISO 8601
  std::string machine;       ///< e.g. "x86_64, 2 cores"
  int threads = 1;
  /// Per body: name, panel count, trailing-edge segments, reference values as text pairs.
  std::vector<std::vector<std::pair<std::string, std::string>>> bodies;
  /// Relative paths of products written by other stages (e.g. {"animation", "animation.mp4"}).
  std::vector<std::pair<std::string, std::string>> products;
};

/// Writes a run directory as the run proceeds. Layout (architecture.md §4, docs/file-formats.md):
///   manifest.json, loads.csv, snapshots/step_NNNNNN.vtp, snapshots.pvd
/// Every file except loads.csv is written to a temporary name and renamed. loads.csv gets its
/// header that way and then one appended row per step (one write(2) each), since rewriting it whole
/// every step costs I/O quadratic in the steps (bench/RESULTS.md, "Run directory"). A row cut short by a kill
/// is the file's last line, lacks its newline and is dropped by read_loads_csv; and
/// manifest.json (rewritten after every row, status "interrupted" until finish) records how
/// many rows were complete, which read_run_directory trusts for an interrupted run.
/// Not thread-safe; call from one thread.
class RunDirectoryWriter {
 public:
  /// Creates `directory` (and parents) and snapshots/; throws IoError when it cannot.
  /// Existing snapshot files (step_*.vtp) and stale temporaries of an earlier run in the same
  /// directory are removed; loads.csv, snapshots.pvd and manifest.json are written at once
  /// (header only, empty, status "interrupted"), so the directory is readable from the start.
  /// Throws std::invalid_argument for duplicate load names or names holding a line break.
  RunDirectoryWriter(std::string directory, RunInfo info, std::vector<std::string> load_names);

  /// Where a resumed run continues: its last complete snapshot.
  struct ResumeFrom {
    int step = 0;
    double time = 0.0;  ///< [s]
  };
  /// Reopens the run directory of an interrupted run to continue after `from`: rows of
  /// loads.csv and of the other tables (sections.csv, probes.csv) later than from.time, and
  /// snapshots after from.step, are removed, so the directory reads as if the run had stopped
  /// right after that snapshot. Throws IoError when the directory is not a readable run.
  RunDirectoryWriter(std::string directory, RunInfo info, std::vector<std::string> load_names, ResumeFrom from);

  /// Appends a loads row at snapshot.time (write_loads), then writes and lists the snapshot
  /// (write_snapshot). Throws IoError, and std::invalid_argument when loads.size() differs
  /// from the number of load names.
  void write_step(const Snapshot& snapshot, const std::vector<double>& loads);
  /// Writes snapshots/step_NNNNNN.vtp (NNNNNN = snapshot.step, 6 digits or more) and lists it
  /// in snapshots.pvd (replacing an entry for the same file). A resumed run continues after the
  /// last listed snapshot and keeps the rows of loads.csv and the tables up to its time, so call
  /// this after every row of that step is written: a kill in between then costs the step, never
  /// its rows. Throws IoError, std::invalid_argument for a negative step.
  void write_snapshot(const Snapshot& snapshot);
  /// Appends a loads row without a snapshot (when snapshots are written every k steps) and
  /// rewrites manifest.json with status "interrupted". Throws as write_step.
  void write_loads(double time, const std::vector<double>& loads);
  /// Appends rows to the CSV table `file` (a name in the run directory, e.g. "sections.csv"),
  /// writing `header` first when this writer has not written the file yet (an older file of
  /// that name is replaced). Cells are written as given, quoted when they need it; format
  /// numbers with format_number. Each call is one append, so a killed run leaves whole rows.
  /// The file is listed in manifest.json under its stem ("sections"). Throws IoError.
  void append_table(const std::string& file, const std::vector<std::string>& header,
                    const std::vector<std::vector<std::string>>& rows);
  /// Writes manifest.json with the summary; call at the end (and it is also written, with
  /// status "interrupted", after each step so a killed run has a manifest).
  void finish(const RunSummary& summary);
  /// Writes manifest.json for a run that cannot go on (out of memory): `status`, `message` and
  /// the counts of what was written, which stays as it is.
  void abandon(RunStatus status, const std::string& message);

  [[nodiscard]] const std::string& directory() const { return directory_; }

 private:
  void write_manifest(const RunSummary& summary);
  void write_progress_manifest();
  std::string directory_;
  RunInfo info_;
  LoadsTable loads_;
  std::vector<std::pair<double, std::string>> pvd_entries_;
  std::vector<std::string> tables_;                ///< files append_table has started
  std::chrono::steady_clock::time_point started_;  ///< for wall_seconds of an unfinished run
  int last_step_ = -1;                             ///< step of the last snapshot, -1 before one
  double last_time_ = 0.0;                         ///< [s] time of the last loads row
  int body_panels_ = 0;                            ///< in the last snapshot
  int wake_panels_ = 0;                            ///< in the last snapshot
};

/// Everything a reader (render, report) needs from a run directory.
struct RunDirectory {
  std::string directory;
  RunInfo info;
  RunSummary summary;
  LoadsTable loads;
  std::vector<std::pair<double, std::string>> snapshots;  ///< (time, path relative to directory)
};

/// Reads manifest.json, loads.csv and snapshots.pvd (not the .vtp files), at the paths the
/// manifest's "files" names. Non-finite numbers (stored as null) read back as NaN. For an
/// interrupted run, loads rows beyond the manifest's progress.loads_rows (written after the
/// last manifest, possibly torn) are dropped. Throws IoError naming the file and the key or
/// line that is wrong, also for a schema_version newer than kManifestSchemaVersion.
[[nodiscard]] RunDirectory read_run_directory(const std::string& directory);

/// Why `relative` (a path from manifest.json or snapshots.pvd) is not a file inside the run
/// directory `directory`, or "" when it is: absolute paths, ".." out of it and symbolic links
/// (of the file or of a folder on the way) that resolve outside it are refused, since a run
/// directory is something people mail on, and its report embeds what it names.
[[nodiscard]] std::string outside_run_directory(const std::string& directory, const std::string& relative);

/// Reads loads.csv: header "time,NAME1,..." (RFC 4180 quoting allowed), one row per step.
/// Accepts CRLF line ends and trailing blank lines. A malformed last line without a final
/// newline is an append cut short by a kill and is dropped. Throws IoError naming file and
/// line ("PATH:LINE: ...") for other malformed content.
[[nodiscard]] LoadsTable read_loads_csv(const std::string& path);

/// Records products of a later stage (e.g. {"frames", "frames"}, {"animation", "animation.mp4"},
/// paths relative to the directory) in the "files" object of DIRECTORY/manifest.json, keeping
/// every other key as it is; rewrites it atomically. Throws IoError (missing or unreadable
/// manifest, newer schema) and std::invalid_argument for the reserved keys "loads" and
/// "snapshots".
void record_products(const std::string& directory, const std::vector<std::pair<std::string, std::string>>& products);

/// Writes `content` to `path` atomically: a hidden temporary ".NAME.tmp.PID.N" in the same
/// directory, then rename(2), so readers see the old file or the new one, never a part. This
/// protects against a killed process, not against power loss (no fsync: it would cost more
/// than the step). Throws IoError naming the path and the OS reason; no temporary is left.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace upanel::snapshot
