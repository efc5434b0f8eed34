// Numbers and times as text: std::to_chars for round-trips, fmt for everything else.
#include "solver/common/text.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>

namespace upanel {

std::string format_exact(double value) {
  if (std::isnan(value)) return "nan";  // not "-nan": one spelling for every reader
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string format_number(double value) { return format_exact(value == 0.0 ? 0.0 : value); }

std::string format_sig(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (value == 0.0) value = 0.0;
  return fmt::format("{:.{}g}", value, digits < 1 ? 1 : digits);
}

std::string format_fixed(double value, int decimals) {
  if (std::isnan(value)) return "nan";
  const int d = decimals < 0 ? 0 : decimals;
  std::string out = fmt::format("{:.{}f}", value, d);
  if (out.front() == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);
  return out;
}

std::string format_vector(const Eigen::Vector3d& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
}

std::string utc_now() {
  const auto now = std::chrono::time_point_cast<std::chrono::seconds>(std::chrono::system_clock::now());
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", fmt::gmtime(std::chrono::system_clock::to_time_t(now)));
}

}  // namespace upanel
