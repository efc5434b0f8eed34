// Number and quantity formatting for report text: every number a reader sees is made here (R5).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

/// The labels of one plot axis's ticks (evenly spaced, as a plotting library chooses them), in
/// format_significant's notation with only the digits the tick step needs: plain when the
/// largest |tick| lies in [1e-3, 1e6), else mantissa and short exponent, one choice for the whole
/// axis. {0, 0.05, 0.1} -> "0", "0.05", "0.1"; {-5e-9, 0, 5e-9} -> "-5e-9", "0", "5e-9";
/// {2e-6, 4e-6} -> "2e-6", "4e-6"; {2e6, 4e6} -> "2e+6", "4e+6". A tick within
/// kTickTolerance of a step from zero is "0". templates/report.js carries the same rule for the
/// ticks dygraphs chooses in the browser (ReportBrowser checks that the two agree).
[[nodiscard]] std::vector<std::string> format_ticks(const std::vector<double>& ticks);

/// Relative tolerance of the tick arithmetic: a step s needs d decimals when s * 10^d is an
/// integer to this fraction (ticks are sums of steps: 0.1 + 0.2 is 0.30000000000000004).
inline constexpr double kTickTolerance = 1e-6;

}  // namespace upanel::report
