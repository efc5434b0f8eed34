// Names of a run's curves that a validation reference is compared with (case file `against`),
// read alike by the case parser (which checks them) and the run directory's readers.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace upanel {

/// The parts of a "chordwise:WHO@ETA:SIDE" name: WHO "BODY.COMPONENT" (or "BODY" for a body
/// whose one component has the body's name), ETA a span station, SIDE "upper" or "lower".
struct ChordwiseName {
  std::string who, side;
  double station = 0.0;
  /// Whether a chordwise.csv row of this body, component and station belongs to this name
  /// (the station within 1e-9).
  [[nodiscard]] bool matches(const std::string& body, const std::string& component, double row_station) const;
};

/// The parts of `against`, or nullopt when it is not a well-formed chordwise name.
[[nodiscard]] std::optional<ChordwiseName> parse_chordwise_name(const std::string& against);

/// The parts of a "flight:BODY.COLUMN" name: a free body's column of flight.csv against time.
struct FlightName {
  std::string body, column;
};

/// The parts of `against` (split at its last '.'; body names have none), or nullopt when it does
/// not start with "flight:" or has no BODY or no COLUMN. The column is not checked: see
/// flight_curve_columns.
[[nodiscard]] std::optional<FlightName> parse_flight_name(const std::string& against);

/// The flight.csv columns (docs/file-formats.md) a validation curve may name: the state and the
/// loads, in the file's order (not step, time, body or the coupled flag).
[[nodiscard]] const std::vector<std::string>& flight_curve_columns();

}  // namespace upanel
