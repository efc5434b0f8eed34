// Numbers and times as text: std::to_chars for round-trips, fmt for everything else.
#include "common/text.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>

namespace upanel {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions), case-insensitive:
/// "raduis" is one edit from "radius".
std::size_t edit_distance(const std::string& a_in, const std::string& b_in) {
  const std::string a = lower(a_in), b = lower(b_in);
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

}  // namespace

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

/// The closest candidate within a length-dependent number of edits, or "".
std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::size_t allowed = word.size() <= 3 ? 1 : word.size() <= 6 ? 2 : word.size() / 3;
  std::string best;
  std::size_t best_d = allowed + 1;
  for (const std::string& c : candidates) {
    std::size_t dist = edit_distance(word, c);
    // A clipped or extended key ("far_field" for "far_field_ratio") is a near miss too.
    const std::string& shorter = word.size() < c.size() ? word : c;
    const std::string& longer = word.size() < c.size() ? c : word;
    if (shorter.size() >= 4 && lower(longer).rfind(lower(shorter), 0) == 0) dist = std::min<std::size_t>(dist, 1);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

std::string utc_now() {
  const auto now = std::chrono::time_point_cast<std::chrono::seconds>(std::chrono::system_clock::now());
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", fmt::gmtime(std::chrono::system_clock::to_time_t(now)));
}

std::string describe_duration(double s) {
  if (s >= 5400.0) return format_sig(s / 3600.0, 2) + " h";
  if (s >= 90.0) return format_sig(s / 60.0, 2) + " min";
  return format_sig(s, 2) + " s";
}

std::string short_key(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  const auto is_index = [](const std::string& s) {
    return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
  };
  std::size_t first = parts.size() - 1;
  while (first > 0 && is_index(parts[first])) --first;
  std::string out;
  for (std::size_t i = first; i < parts.size(); ++i) out += (i > first ? "." : "") + parts[i];
  return out;
}

}  // namespace upanel
