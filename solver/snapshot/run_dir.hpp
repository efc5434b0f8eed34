// The run directory: the only interface between the solver and rendering/reporting.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "solver/snapshot/snapshot.hpp"

namespace upanel {

/// Current manifest.json schema version; readers reject newer major versions.
inline constexpr int kManifestSchemaVersion = 1;

/// Facts about a run that go into manifest.json besides the summary.
struct RunInfo {
  std::string case_name;
  std::string case_description;
  std::string case_file;        ///< as given on the command line
  std::string case_yaml;        ///< resolved case (every default filled in)
  std::string upanel_version;
  std::string git_revision;     ///< "" when unknown
  std::string started_utc;      ///< ISO 8601
  std::string machine;          ///< e.g. "x86_64, 2 cores"
  int threads = 1;
  /// Per body: name, panel count, trailing-edge segments, reference values as text pairs.
  std::vector<std::vector<std::pair<std::string, std::string>>> bodies;
  /// Relative paths of products written by other stages (e.g. {"animation", "animation.mp4"}).
  std::vector<std::pair<std::string, std::string>> products;
};

/// Writes a run directory as the run proceeds. Layout (architecture.md §4):
///   manifest.json, loads.csv, snapshots/step_NNNNNN.vtp, snapshots.pvd
/// Every file is written to a temporary name and renamed; loads.csv is rewritten whole
/// (atomically) after each step so a killed run leaves only complete rows.
class RunDirectoryWriter {
 public:
  /// Creates `directory` (and parents) and snapshots/; throws IoError when it cannot.
  /// Existing snapshot files of an earlier run in the same directory are removed.
  RunDirectoryWriter(std::string directory, RunInfo info, std::vector<std::string> load_names);

  /// Writes snapshots/step_NNNNNN.vtp, appends it to snapshots.pvd, appends a loads row.
  void write_step(const Snapshot& snapshot, const std::vector<double>& loads);
  /// Appends a loads row without a snapshot (when snapshots are written every k steps).
  void write_loads(double time, const std::vector<double>& loads);
  /// Writes manifest.json with the summary; call at the end (and it is also written, with
  /// status "interrupted", after each step so a killed run has a manifest).
  void finish(const RunSummary& summary);

  [[nodiscard]] const std::string& directory() const { return directory_; }

 private:
  void write_manifest(const RunSummary& summary);
  std::string directory_;
  RunInfo info_;
  LoadsTable loads_;
  std::vector<std::pair<double, std::string>> pvd_entries_;
};

/// Everything a reader (render, report) needs from a run directory.
struct RunDirectory {
  std::string directory;
  RunInfo info;
  RunSummary summary;
  LoadsTable loads;
  std::vector<std::pair<double, std::string>> snapshots;  ///< (time, path relative to directory)
};

/// Reads manifest.json, loads.csv and snapshots.pvd (not the .vtp files). Throws IoError.
[[nodiscard]] RunDirectory read_run_directory(const std::string& directory);

/// Reads loads.csv. Throws IoError naming file and line for malformed content.
[[nodiscard]] LoadsTable read_loads_csv(const std::string& path);

/// Writes `content` to `path` atomically (temporary file + rename). Throws IoError.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace upanel
