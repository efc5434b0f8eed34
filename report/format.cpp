// Number and quantity formatting for report text (locale-independent: std::to_chars).
#include "report/format.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace upanel::report {
namespace {

std::string non_finite(double value) {
  if (std::isnan(value)) return "NaN";
  return value > 0 ? "\u221e" : "\u2212\u221e";
}

std::string to_chars_text(double value, std::chars_format format, int precision) {
  std::array<char, 400> buffer{};
  const std::to_chars_result r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, format, precision);
  return std::string(buffer.data(), r.ptr);
}

/// "1.2300" -> "1.23", "5.000" -> "5"; leaves integers and exponents alone.
std::string strip_trailing_zeros(std::string text) {
  const std::size_t e = text.find_first_of("eE");
  std::string mantissa = e == std::string::npos ? text : text.substr(0, e);
  const std::string exponent = e == std::string::npos ? "" : text.substr(e);
  if (mantissa.find('.') != std::string::npos) {
    while (!mantissa.empty() && mantissa.back() == '0') mantissa.pop_back();
    if (!mantissa.empty() && mantissa.back() == '.') mantissa.pop_back();
  }
  return mantissa + exponent;
}

/// "e-05" -> "e-5", "e+07" -> "e+7".
std::string short_exponent(std::string text) {
  const std::size_t e = text.find('e');
  if (e == std::string::npos || e + 2 >= text.size()) return text;
  std::size_t digits = e + 2;
  while (digits + 1 < text.size() && text[digits] == '0') text.erase(digits, 1);
  return text;
}

bool is_negative_zero_text(const std::string& text) {
  if (text.empty() || text[0] != '-') return false;
  return std::all_of(text.begin() + 1, text.end(), [](char c) { return c == '0' || c == '.'; });
}

}  // namespace

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return non_finite(value);
  decimals = std::clamp(decimals, 0, 12);
  std::string text = to_chars_text(value, std::chars_format::fixed, decimals);
  if (is_negative_zero_text(text)) text.erase(0, 1);
  return text;
}

std::string format_significant(double value, int digits) {
  if (!std::isfinite(value)) return non_finite(value);
  digits = std::clamp(digits, 1, 17);
  if (value == 0.0) return "0";
  const double magnitude = std::abs(value);
  std::string text;
  if (magnitude >= 1e-3 && magnitude < 1e6) {
    // Decimals so that `digits` significant digits show; re-check after rounding (9.9996 -> 10.00).
    const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    int decimals = std::max(0, digits - 1 - exponent);
    text = to_chars_text(value, std::chars_format::fixed, decimals);
    text = strip_trailing_zeros(text);
  } else {
    text = short_exponent(strip_trailing_zeros(to_chars_text(value, std::chars_format::scientific, digits - 1)));
  }
  if (is_negative_zero_text(text)) text.erase(0, 1);
  return text;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds)) return non_finite(seconds);
  if (seconds < 0.0) return "\u2212" + format_duration(-seconds);
  if (seconds < 0.01) return format_significant(seconds * 1e3, 2) + " ms";
  if (seconds < 1.0) return format_significant(seconds * 1e3, 3) + " ms";
  if (seconds < 60.0) return format_significant(seconds, 3) + " s";
  const auto two_digits = [](long v) { return (v < 10 ? "0" : "") + std::to_string(v); };
  if (seconds < 3600.0) {
    const long total = std::lround(seconds);
    return std::to_string(total / 60) + " min " + two_digits(total % 60) + " s";
  }
  const long total = std::lround(seconds / 60.0);
  return std::to_string(total / 60) + " h " + two_digits(total % 60) + " min";
}

std::string format_percent(double fraction, int decimals) {
  if (!std::isfinite(fraction)) return non_finite(fraction);
  return format_fixed(100.0 * fraction, decimals) + "\u202f%";
}

std::string format_bytes(std::uintmax_t bytes) {
  if (bytes < 1000) return std::to_string(bytes) + " B";
  const std::array<const char*, 4> units{"kB", "MB", "GB", "TB"};
  double v = static_cast<double>(bytes);
  std::size_t u = 0;
  v /= 1000.0;
  while (v >= 1000.0 && u + 1 < units.size()) {
    v /= 1000.0;
    ++u;
  }
  return format_significant(v, 3) + " " + units[u];
}

std::string format_css_percent(double fraction) {
  if (!std::isfinite(fraction)) fraction = 0.0;
  return format_fixed(100.0 * std::clamp(fraction, 0.0, 1.0), 1) + "%";
}

namespace {

/// 10^k for 0 <= k <= 22, exact in double (report.js holds the same table, so both sides
/// scale by the same exact factor).
double pow10(int k) {
  static constexpr std::array<double, 23> kPowers{1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  return k >= 0 && k <= 22 ? kPowers[static_cast<std::size_t>(k)] : std::pow(10.0, k);
}

/// v / 10^e, multiplying by the exact 10^-e when e < 0.
double scaled(double v, int e) { return e < 0 ? v * pow10(-e) : v / pow10(e); }

/// The e with 1 <= a / 10^e < 10 for a > 0 (log10 alone can be one off at powers of ten).
int exponent_of(double a) {
  int e = static_cast<int>(std::floor(std::log10(a)));
  const double m = scaled(a, e);
  if (m >= 10.0) ++e;
  if (m < 1.0) --e;
  return e;
}

/// The fewest decimals d (at most 15) with step * 10^d an integer to kTickTolerance.
int decimals_for_step(double step) {
  for (int d = 0; d < 15; ++d) {
    const double x = step * pow10(d);
    if (std::abs(x - std::round(x)) <= kTickTolerance * x) return d;
  }
  return 15;
}

/// Fixed text without trailing zeros and never "-0".
std::string clean_fixed(double value, int decimals) {
  std::string text = strip_trailing_zeros(to_chars_text(value, std::chars_format::fixed, decimals));
  if (text == "-0") text = "0";
  return text;
}

}  // namespace

std::vector<std::string> format_ticks(const std::vector<double>& ticks) {
  double step = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    if (!std::isfinite(ticks[i])) continue;
    largest = std::max(largest, std::abs(ticks[i]));
    if (i == 0 || !std::isfinite(ticks[i - 1])) continue;
    const double d = std::abs(ticks[i] - ticks[i - 1]);
    if (d > 0.0 && (step == 0.0 || d < step)) step = d;
  }
  if (step == 0.0) step = largest;
  const bool plain = largest >= 1e-3 && largest < 1e6;
  std::vector<std::string> out;
  out.reserve(ticks.size());
  for (const double v : ticks) {
    if (!std::isfinite(v)) {
      out.push_back(non_finite(v));
    } else if (std::abs(v) <= kTickTolerance * step) {
      out.emplace_back("0");
    } else if (plain) {
      out.push_back(clean_fixed(v, decimals_for_step(step)));
    } else {
      int e = exponent_of(std::abs(v));
      std::string mantissa = clean_fixed(scaled(v, e), decimals_for_step(scaled(step, e)));
      if (mantissa == "10" || mantissa == "-10") {  // 9.99... rounded up
        ++e;
        mantissa = clean_fixed(scaled(v, e), decimals_for_step(scaled(step, e)));
      }
      out.push_back(mantissa + (e < 0 ? "e-" : "e+") + std::to_string(std::abs(e)));
    }
  }
  return out;
}

}  // namespace upanel::report
