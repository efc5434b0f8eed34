// Number and quantity formatting for report text: every number a reader sees is made here (R5).
#pragma once

#include <cstdint>
#include <string>

namespace upanel::report {

/// Fixed-point text with `decimals` decimals, as aerodynamic coefficients are tabulated
/// ("0.39633"); a value that rounds to zero is "0.00000" (never "-0.00000"). NaN is "NaN",
/// infinities "∞" / "−∞" (U+2212). Decimals in [0, 12].
[[nodiscard]] std::string format_fixed(double value, int decimals);

/// `digits` significant digits (1..17) in plain notation for 1e-3 <= |value| < 1e6
/// ("0.008438", "1488", "2.95"), else scientific with a short exponent ("5.6e-15", "1.2e+07").
/// Trailing zeros after the decimal point are removed. Non-finite as format_fixed.
[[nodiscard]] std::string format_significant(double value, int digits);

/// A duration for people [s]: "0.53 ms", "42 ms", "1.08 s", "12.3 s", "2 min 05 s", "1 h 02 min".
[[nodiscard]] std::string format_duration(double seconds);

/// A fraction as a percentage with `decimals` decimals: 0.0271 -> "2.71 %" (narrow no-break space).
[[nodiscard]] std::string format_percent(double fraction, int decimals);

/// A byte count in SI units: "812 B", "38.5 kB", "1.2 MB", "3.40 GB".
[[nodiscard]] std::string format_bytes(std::uintmax_t bytes);

/// A CSS width for a bar of `fraction` of the full width, clamped to [0, 1]: "42.1%".
[[nodiscard]] std::string format_css_percent(double fraction);

/// Decimals that show `magnitude` (the largest |value| in a series) with about 4 significant
/// digits, clamped to [2, 8]: 0.4 -> 4, 0.0073 -> 6, 12.5 -> 2. For hover read-outs in plots.
[[nodiscard]] int decimals_for_magnitude(double magnitude);

}  // namespace upanel::report
