#include "common/curve_names.hpp"

#include <cmath>
#include <cstdlib>

namespace upanel {

std::optional<ChordwiseName> parse_chordwise_name(const std::string& against) {
  if (against.rfind("chordwise:", 0) != 0) return std::nullopt;
  const std::string spec = against.substr(10);
  const std::size_t at = spec.find('@'), colon = spec.rfind(':');
  if (at == 0 || at == std::string::npos || colon == std::string::npos || colon < at + 2) return std::nullopt;
  ChordwiseName n;
  n.who = spec.substr(0, at);
  n.side = spec.substr(colon + 1);
  if (n.side != "upper" && n.side != "lower") return std::nullopt;
  const std::string number = spec.substr(at + 1, colon - at - 1);
  char* end = nullptr;
  n.station = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !std::isfinite(n.station)) return std::nullopt;
  return n;
}

std::optional<FlightName> parse_flight_name(const std::string& against) {
  if (against.rfind("flight:", 0) != 0) return std::nullopt;
  const std::string spec = against.substr(7);
  const std::size_t dot = spec.rfind('.');
  if (dot == 0 || dot == std::string::npos || dot + 1 == spec.size()) return std::nullopt;
  return FlightName{spec.substr(0, dot), spec.substr(dot + 1)};
}

const std::vector<std::string>& flight_curve_columns() {
  static const std::vector<std::string> c{"x",        "y",         "z",              // CG position, world [m]
                                          "vx",       "vy",        "vz",             // CG velocity, world [m/s]
                                          "qw",       "qx",        "qy",      "qz",  // attitude quaternion
                                          "p",        "q",         "r",              // body rates [rad/s]
                                          "roll_deg", "pitch_deg", "yaw_deg",        // Euler angles [deg]
                                          "nx",       "ny",        "nz",             // load factor, body axes
                                          "Fx",       "Fy",        "Fz",             // aerodynamic force, world [N]
                                          "L",        "M",         "N"};  // its moment about the CG, body axes [N m]
  return c;
}

bool ChordwiseName::matches(const std::string& body, const std::string& component, double row_station) const {
  const bool named = who == body + "." + component || (who == body && (component == body || component.empty()));
  return named && std::abs(row_station - station) <= 1e-9;
}

}  // namespace upanel
