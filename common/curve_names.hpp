// Names of a run's curves that a validation reference is compared with (case file `against`),
// read alike by the case parser (which checks them) and the run directory's readers.
#pragma once

#include <optional>
#include <string>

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

}  // namespace upanel
