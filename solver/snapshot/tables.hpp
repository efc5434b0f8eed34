// The run directory's side tables: sections.csv (loads per spanwise strip) and probes.csv (Cp
// histories at named surface points), written and read here only (docs/file-formats.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/curve_names.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::snapshot {

inline constexpr const char* kSectionsFile = "sections.csv";
inline constexpr const char* kProbesFile = "probes.csv";
inline constexpr const char* kStepsFile = "steps.csv";
inline constexpr const char* kChordwiseFile = "chordwise.csv";
inline constexpr const char* kCutsFile = "cuts.csv";
inline constexpr const char* kFlightFile = "flight.csv";

/// One row of chordwise.csv: Cp at one panel of a strip chosen for its span station.
struct ChordwiseRow {
  int step = 0;
  double time = 0.0;  ///< [s]
  std::string body;
  std::string component;
  int strip = 0;
  double station = 0.0;  ///< the station asked for (|eta|)
  double eta = 0.0;      ///< the strip's own eta (SectionRow::eta)
  std::string side;      ///< "upper" or "lower"
  double x_c = 0.0;      ///< panel centroid's chordwise position from the leading edge, per chord
  double cp = 0.0;
};

/// Appends rows to the run's chordwise.csv.
void append_chordwise(RunDirectoryWriter& writer, const std::vector<ChordwiseRow>& rows);

/// Reads chordwise.csv (columns by name). A last row cut short by a kill is dropped. Throws
/// IoError "PATH:LINE:COLUMN: ..." for malformed content.
[[nodiscard]] std::vector<ChordwiseRow> read_chordwise(const std::string& path);

/// One row of cuts.csv: Cp at one panel a plane cut crosses (output.cuts).
struct CutRow {
  int step = 0;
  double time = 0.0;  ///< [s]
  std::string cut;    ///< the cut's name
  std::string body;
  int panel = 0;                     ///< the body's own panel index
  double s = 0.0;                    ///< [m] along the cut from its point: (midpoint - point) . along
  double x = 0.0, y = 0.0, z = 0.0;  ///< [m] body frame: midpoint of the plane's crossing of the panel
  double cp = 0.0;
};

/// Appends rows to the run's cuts.csv.
void append_cuts(RunDirectoryWriter& writer, const std::vector<CutRow>& rows);

/// Reads cuts.csv (columns by name). A last row cut short by a kill is dropped. Throws IoError
/// "PATH:LINE:COLUMN: ..." for malformed content.
[[nodiscard]] std::vector<CutRow> read_cuts(const std::string& path);

/// One row of flight.csv: a free body's state and its aerodynamic loads at one step
/// (docs/file-formats.md). The state columns are written to 17 significant digits, so a
/// resumed run reads back the state it stopped in bit for bit.
struct FlightRow {
  int step = 0;
  double time = 0.0;  ///< [s]
  std::string body;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     ///< of the centre of gravity, world [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();     ///< of the centre of gravity, world [m/s]
  Eigen::Vector4d attitude{1.0, 0.0, 0.0, 0.0};           ///< unit quaternion (w, x, y, z), body to world
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();        ///< p, q, r: angular velocity, body axes [rad/s]
  Eigen::Vector3d euler_deg = Eigen::Vector3d::Zero();    ///< roll, pitch, yaw [deg] (R = Rz Ry Rx)
  Eigen::Vector3d load_factor = Eigen::Vector3d::Zero();  ///< (aerodynamic + thrust) / weight, body axes [-]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();        ///< aerodynamic force, world [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();       ///< aerodynamic moment about the CG, body axes [N m]
  /// Whether these loads drive the motion (0 on the first step of an impulsive start, whose
  /// pressures carry the impulse that sets the flow going).
  bool coupled = true;
  /// How many times the step was solved: 1, or more with sub-iteration (time.coupling).
  int solves = 1;
  /// The corrector's last change of this body's state at this step (solver/free_flight.hpp,
  /// FreeFlight::correct), without dimension; 0 where there is no corrector (the first coupled
  /// step). Below time.coupling.tolerance when the sub-iteration converged.
  double change = 0.0;
};

/// Appends rows to the run's flight.csv.
void append_flight(RunDirectoryWriter& writer, const std::vector<FlightRow>& rows);

/// Reads flight.csv (columns by name). A last row cut short by a kill is dropped. Throws
/// IoError "PATH:LINE:COLUMN: ..." for malformed content.
[[nodiscard]] std::vector<FlightRow> read_flight(const std::string& path);

/// The value of flight.csv column `column` (one of flight_curve_columns(), common/curve_names.hpp)
/// in `row`, as written (p in rad/s, roll_deg in degrees); nullopt for any other name.
[[nodiscard]] std::optional<double> flight_value(const FlightRow& row, const std::string& column);

/// A run's curve that a reference is compared with (validation `against`):
///   "COLUMN"                           loads.csv or probes.csv column against time;
///   "cut:NAME"                         Cp along cut NAME (cuts.csv) against s, at its last step;
///   "chordwise:BODY.COMPONENT@ETA:SIDE" Cp of the strip written for station ETA of the
///                                      component (chordwise.csv) against x/c, SIDE "upper" or
///                                      "lower", at its last step ("BODY@..." for a body whose
///                                      one component has the body's name);
///   "flight:BODY.COLUMN"               column COLUMN of free body BODY's rows of flight.csv
///                                      (flight_value) against time.
struct MeasuredCurve {
  std::vector<double> x, y;
  std::string x_name;  ///< "time", "s" or "x_c"
};

/// The curve `against` names, or nullopt when the run has none of that name.
[[nodiscard]] std::optional<MeasuredCurve> measured_curve(const std::string& against, const LoadsTable& loads,
                                                          const LoadsTable* probes, const std::vector<CutRow>& cuts,
                                                          const std::vector<ChordwiseRow>& chordwise,
                                                          const std::vector<FlightRow>& flight);

/// The phases of a step timed in steps.csv (columns "seconds.PHASE"), in the order of a step.
[[nodiscard]] const std::vector<std::string>& step_phases();

/// One row of steps.csv: what one step cost and how its linear solve went.
struct StepRow {
  int step = 0;
  double time = 0.0;                  ///< [s]
  int wake_panels = 0;                ///< after the step
  std::string solver;                 ///< "lu" or "gmres"
  int iterations = 0;                 ///< GMRES iterations (0 for the LU)
  double residual = 0.0;              ///< |A mu - b| / |b|
  double seconds = 0.0;               ///< wall time of the step, writing its output excluded
  std::vector<double> phase_seconds;  ///< per step_phases() entry [s]
};

/// Appends one step's row to the run's steps.csv.
void append_step(RunDirectoryWriter& writer, const StepRow& row);

/// Reads steps.csv (columns by name; a phase column missing reads as 0). A last row cut short
/// by a kill is dropped. Throws IoError "PATH:LINE:COLUMN: ..." for malformed content.
[[nodiscard]] std::vector<StepRow> read_steps(const std::string& path);

/// One row of sections.csv: the loads of one spanwise strip of a wing at one step.
struct SectionRow {
  int step = 0;
  double time = 0.0;  ///< [s]
  std::string body;
  std::string component;  ///< the body's component (a rotor's blade: "blade1", ...)
  int strip = 0;
  double span = 0.0;   ///< [m] spanwise station in the component's frame (a blade: radius r)
  double eta = 0.0;    ///< span over the component's tip station: 2y/b of a wing, r/R of a blade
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

/// Reads sections.csv (columns by name, any order, extra columns ignored; a table without
/// component, span and eta, as written before they were added, reads as one unnamed component
/// with span = y and eta = 0). A last row cut short
/// by a kill is dropped. Throws IoError "PATH:LINE:COLUMN: ..." for malformed content.
[[nodiscard]] std::vector<SectionRow> read_sections(const std::string& path);

/// Appends one step's probe values to the run's probes.csv: "time" then "NAME.Cp" per probe, in
/// `names` order (the layout of loads.csv).
void append_probes(RunDirectoryWriter& writer, double time, const std::vector<std::string>& names,
                   const std::vector<double>& cp);

/// Reads probes.csv as a LoadsTable (columns "NAME.Cp"); read_loads_csv's rules and errors.
[[nodiscard]] LoadsTable read_probes(const std::string& path);

}  // namespace upanel::snapshot
