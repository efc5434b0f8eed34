// What a plot's y axis shows by default: series at round-off level as zero.
#pragma once

#include <string>
#include <vector>

namespace upanel::report {

/// A load coefficient whose |value| stays below this throughout is zero to round-off. The
/// lateral loads of a symmetric case are ~1e-17 with a fixed wake and reach 7e-9 (CY of
/// cases/03_wagner) once the free wake's treecode sums break the symmetry at the 1e-9 level;
/// tables print coefficients to 5 decimals, so nothing below 1e-8 is ever read as a value.
inline constexpr double kRoundOffCoefficient = 1e-8;
/// ... or below this fraction of the body's largest coefficient (bodies whose coefficients are
/// large, e.g. thrust coefficients of a rotor in hover).
inline constexpr double kRoundOffRelative = 1e-9;

/// The round-off threshold of a body's coefficients: max(kRoundOffCoefficient,
/// kRoundOffRelative * scale), `scale` the body's largest |coefficient|.
[[nodiscard]] double roundoff_threshold(double scale);

/// Every finite value of `values` is below `threshold` in magnitude (and there is one).
[[nodiscard]] bool is_roundoff(const std::vector<double>& values, double threshold);

/// The label of a series drawn as zero: "0 (|CY| < 1e-8)".
[[nodiscard]] std::string roundoff_text(const std::string& name, double threshold);

}  // namespace upanel::report
