// Everything a report shows about one run, read from its run directory (architecture R2, R3).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"
#include "solver/snapshot/validation_file.hpp"

namespace upanel::report {

/// A rendered frame of the run.
struct Frame {
  std::string path;   ///< absolute path of the PNG
  int step = -1;      ///< from step_NNNNNN.png; -1 for other names (turntable frames)
  double time = 0.0;  ///< [s] of that step's snapshot, NaN when unknown
};

/// The frames and animation of one rendered view: files.frames/files.animation (name "") or
/// files."frames.NAME"/files."animation.NAME" of the manifest (docs/file-formats.md).
struct RenderedView {
  std::string name;           ///< "" for the single-view layout (frames/, animation.mp4)
  std::vector<Frame> frames;  ///< sorted by file name
  std::string video;          ///< absolute path of the animation, "" when not rendered
  std::uintmax_t video_bytes = 0;
};

/// One run directory with the optional tables and products the report shows.
struct RunData {
  std::string directory;                          ///< absolute, normalised
  snapshot::RunDirectory run;                     ///< manifest, loads, snapshot list
  std::string label;                              ///< legend entry / heading, unique within a report
  std::vector<snapshot::SectionRow> sections;     ///< sections.csv rows, empty when absent
  std::optional<snapshot::LoadsTable> probes;     ///< probes.csv ("time,NAME.Cp,..."), absent when not written
  std::vector<snapshot::StepRow> steps;           ///< steps.csv rows (cost and convergence), empty when absent
  std::vector<snapshot::CutRow> cuts;             ///< cuts.csv rows, empty when absent
  std::vector<snapshot::ChordwiseRow> chordwise;  ///< chordwise.csv rows, empty when absent
  std::vector<snapshot::FlightRow> flight;        ///< flight.csv rows (free bodies), empty when absent
  std::optional<snapshot::Validation> validation;
  /// Rendered views in the manifest's order (views without frames are left out).
  std::vector<RenderedView> views;
  std::vector<Frame> frames;  ///< the first view's frames, sorted by file name
  std::string video;          ///< the first view's animation (absolute path), "" when not rendered
  std::uintmax_t video_bytes = 0;
  std::string last_snapshot;           ///< absolute path of the last .vtp, "" when none
  std::vector<std::string> snapshots;  ///< absolute paths of every .vtp, in time order (the last is last_snapshot)
};

/// Reads one run directory: read_run_directory, then sections.csv, probes.csv, flight.csv,
/// validation.json, frames and animation (through manifest "files", R3). Throws upanel::IoError
/// from the run directory reader and ReportIoError (path, line, key) for malformed optional files.
[[nodiscard]] RunData read_run_data(const std::string& directory);

}  // namespace upanel::report
