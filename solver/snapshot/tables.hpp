// The run directory's side tables: sections.csv (loads per spanwise strip) and probes.csv (Cp
// histories at named surface points), written and read here only (docs/file-formats.md).
#pragma once

#include <string>
#include <vector>

#include "solver/snapshot/run_dir.hpp"

namespace upanel::snapshot {

inline constexpr const char* kSectionsFile = "sections.csv";
inline constexpr const char* kProbesFile = "probes.csv";

/// One row of sections.csv: the loads of one spanwise strip of a wing at one step.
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

/// The columns of sections.csv, in the order written.
[[nodiscard]] const std::vector<std::string>& section_columns();

/// Appends one step's strips to the run's sections.csv (created with its header on the first
/// call). Numbers round-trip exactly.
void append_sections(RunDirectoryWriter& writer, const std::vector<SectionRow>& rows);

/// Reads sections.csv (columns by name, any order, extra columns ignored). A last row cut short
/// by a kill is dropped. Throws IoError "PATH:LINE:COLUMN: ..." for malformed content.
[[nodiscard]] std::vector<SectionRow> read_sections(const std::string& path);

/// Appends one step's probe values to the run's probes.csv: "time" then "NAME.Cp" per probe, in
/// `names` order (the layout of loads.csv).
void append_probes(RunDirectoryWriter& writer, double time, const std::vector<std::string>& names,
                   const std::vector<double>& cp);

/// Reads probes.csv as a LoadsTable (columns "NAME.Cp"); read_loads_csv's rules and errors.
[[nodiscard]] LoadsTable read_probes(const std::string& path);

}  // namespace upanel::snapshot
