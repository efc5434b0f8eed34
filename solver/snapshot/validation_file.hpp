// validation.json: the checks and reference curves of a run (docs/file-formats.md), written by
// the app after a run and read by the report, both through this file only.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace upanel::snapshot {

inline constexpr const char* kValidationFile = "validation.json";
/// Newest validation.json schema written and read.
inline constexpr int kValidationSchemaVersion = 1;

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
  std::string
      against;  ///< the run's curve (measured_curve: a column, "cut:NAME", "chordwise:..."), "" = reference only
  /// Where x and y were read from: a CSV file (path as written in validation.json, relative to
  /// the run directory) and its columns; "" when they are given inline as arrays.
  std::string csv, x_column, y_column;
  double x_scale = 1.0;  ///< measured x = x_scale * time + x_offset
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

/// Writes RUN_DIR/validation.json (atomically) and lists it in the manifest's files. Checks are
/// written with their error and pass; curves with their CSV and columns, or inline x and y.
void write_validation(const std::string& run_directory, const Validation& validation);

/// Reads validation.json; a curve's CSV path is resolved against `run_directory`. Missing error
/// and pass of a check are computed from expected, measured and tolerance. Throws IoError naming
/// the file and the key (or the CSV's line and column).
[[nodiscard]] Validation read_validation(const std::string& path, const std::string& run_directory);

}  // namespace upanel::snapshot
