// Number and quantity formatting for report text (locale-independent: std::to_chars).
#include "report/format.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>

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

int decimals_for_magnitude(double magnitude) {
  if (!std::isfinite(magnitude) || magnitude <= 0.0) return 4;
  const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  return std::clamp(3 - exponent, 2, 8);
}

}  // namespace upanel::report
