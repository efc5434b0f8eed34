// Everything a report shows about one run, read from its run directory (architecture R2, R3).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/snapshot/run_dir.hpp"

namespace upanel::report {

/// One row of sections.csv: the loads of one spanwise strip at one step.
struct SectionRow {
  int step = 0;
  double time = 0.0;  ///< [s]
  std::string body;
  int strip = 0;
  double y = 0.0;      ///< [m] spanwise station, body frame
  double chord = 0.0;  ///< [m] local chord
  double cl = 0.0;     ///< section lift coefficient (local chord)
  double cd = 0.0;     ///< section drag coefficient (local chord)
  double cm = 0.0;     ///< section pitching moment coefficient (local chord)
};

/// One check of validation.json (docs/file-formats.md, "validation.json").
struct ValidationCheck {
  std::string name;
  std::string quantity;    ///< what was measured, e.g. "wing.CL" or "max |CL/CL∞/φ − 1|, 2 ≤ s ≤ 16"
  std::string unit;        ///< of expected and measured, "" = dimensionless
  std::string error_kind;  ///< "relative" (error and tolerance are fractions) or "absolute"
  std::string source;      ///< where the expected value comes from; "" = not given
  double expected = 0.0;
  double measured = 0.0;
  double error = 0.0;      ///< given, or from expected and measured per error_kind
  double tolerance = 0.0;  ///< largest |error| that passes
  bool pass = false;       ///< given, or |error| <= tolerance
};

/// One reference curve of validation.json, with the loads column it is compared with.
struct ReferenceCurve {
  std::string name;     ///< plot title
  std::string x_label;  ///< axis label with unit
  std::string y_label;
  std::string reference_label;  ///< legend entry of the reference ("" = "reference")
  std::string measured_label;   ///< legend entry of the run's curve ("" = the against column)
  std::string source;
  std::vector<double> x;  ///< reference abscissae (from x[] or the CSV)
  std::vector<double> y;  ///< reference ordinates
  std::string against;    ///< loads.csv or probes.csv column, "" = reference only
  double x_scale = 1.0;   ///< measured x = x_scale * time + x_offset
  double x_offset = 0.0;
  double y_scale = 1.0;  ///< measured y = y_scale * value + y_offset
  double y_offset = 0.0;
  std::optional<double> x_min;  ///< reference shown for x_min <= x <= x_max; absent: the measured x range
  std::optional<double> x_max;
};

/// The contents of validation.json.
struct Validation {
  std::string file;  ///< path read
  std::vector<ValidationCheck> checks;
  std::vector<ReferenceCurve> curves;
};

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
  std::string directory;                       ///< absolute, normalised
  snapshot::RunDirectory run;                  ///< manifest, loads, snapshot list
  std::string label;                           ///< legend entry / heading, unique within a report
  std::vector<SectionRow> sections;            ///< sections.csv rows, empty when absent
  std::optional<snapshot::LoadsTable> probes;  ///< probes.csv ("time,NAME.Cp,..."), absent when not written
  std::optional<Validation> validation;
  /// Rendered views in the manifest's order (views without frames are left out).
  std::vector<RenderedView> views;
  std::vector<Frame> frames;  ///< the first view's frames, sorted by file name
  std::string video;          ///< the first view's animation (absolute path), "" when not rendered
  std::uintmax_t video_bytes = 0;
  std::string last_snapshot;  ///< absolute path of the last .vtp, "" when none
};

/// Reads one run directory: read_run_directory, then sections.csv, probes.csv, validation.json,
/// frames and animation (through manifest "files", R3). Throws upanel::IoError from the run
/// directory reader and ReportIoError (path, line, key) for malformed optional files.
[[nodiscard]] RunData read_run_data(const std::string& directory);

/// Reads validation.json (schema in docs/file-formats.md); relative reference CSV paths are
/// resolved against the run directory `run_directory`. Throws ReportIoError naming the key.
[[nodiscard]] Validation read_validation(const std::string& path, const std::string& run_directory);

/// Reads sections.csv (step,time,body,strip,y,chord,Cl,Cd,Cm, any column order, extra columns
/// ignored). Throws ReportIoError "PATH:LINE: ..." for malformed content.
[[nodiscard]] std::vector<SectionRow> read_sections_csv(const std::string& path);

/// A numeric CSV table: header names and rows; lines starting with '#' and blank lines are
/// skipped (reference files carry their provenance in such comments).
struct NumericTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
};
/// Reads a numeric CSV table. Throws ReportIoError "PATH:LINE: ..." for malformed content.
[[nodiscard]] NumericTable read_numeric_csv(const std::string& path);

/// Splits one CSV line into fields (RFC 4180 quotes; a trailing '\r' is dropped).
[[nodiscard]] std::vector<std::string> split_csv_line(const std::string& line);

/// The field quoted for CSV when it holds a comma, quote, line break or outer spaces.
[[nodiscard]] std::string csv_field(const std::string& text);

}  // namespace upanel::report
