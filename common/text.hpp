// Numbers and times as text, one way for the whole program (every file, message and echo).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace upanel {

/// The shortest text that reads back as the same double, bit for bit, locale-independent
/// (std::to_chars): "0.1", "1e-05", "12345", "-0"; "nan", "inf", "-inf". For data files that
/// must round-trip exactly (loads.csv and the other run-directory tables).
[[nodiscard]] std::string format_exact(double value);

/// As format_exact, but negative zero as "0": every number people read (the resolved case,
/// messages, the report's tables and downloads).
[[nodiscard]] std::string format_number(double value);

/// `digits` significant digits, as printf's %g ("0.333333", "1.5e+06"); negative zero as "0".
/// For messages and labels, where a round-trip is not the point.
[[nodiscard]] std::string format_sig(double value, int digits = 6);

/// `decimals` digits after the point, as printf's %f ("12.50000"); a value that rounds to
/// zero prints without a sign. For fixed-width columns (the sweep summary, trim angles).
[[nodiscard]] std::string format_fixed(double value, int decimals);

/// "[x, y, z]" with format_number.
[[nodiscard]] std::string format_vector(const Eigen::Vector3d& v);

/// A rough duration for estimates people read: "45 s", "3.2 min", "1.5 h" (2 digits).
[[nodiscard]] std::string describe_duration(double seconds);

/// A case path's short name for labels and file names: the shortest end of a dotted path that
/// does not start with a list index ("bodies.1.placement.position.2" -> "position.2",
/// "freestream.alpha_deg" -> "alpha_deg").
[[nodiscard]] std::string short_key(const std::string& path);

/// The candidate closest to a mistyped `word` ("raduis" -> "radius", "--sett" -> "--set"),
/// case-insensitive, within a length-dependent number of edits (a clipped or extended word
/// counts as one), or "" when none is close: the "did you mean" of every message.
[[nodiscard]] std::string closest(const std::string& word, const std::vector<std::string>& candidates);

/// The current UTC time as ISO 8601, "2026-12-21T17:32:44Z" (manifests, reports).
[[nodiscard]] std::string utc_now();

}  // namespace upanel
