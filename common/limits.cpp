#include "common/limits.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace upanel {

namespace {

/// The positive number in environment variable `name`, or `fallback` when it is unset or not
/// a positive finite number.
double from_environment(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr) return fallback;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0' || !std::isfinite(x) || !(x > 0.0) || x > 1e15) return fallback;
  return x;
}

}  // namespace

std::uintmax_t max_input_bytes() {
  return static_cast<std::uintmax_t>(from_environment("UPANEL_MAX_INPUT_MB", 1000.0) * 1e6);
}

std::int64_t max_panels() { return static_cast<std::int64_t>(from_environment("UPANEL_MAX_PANELS", 2e6)); }

double memory_budget_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  const double physical = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
  return from_environment("UPANEL_MAX_MEMORY_MB", physical / 1e6) * 1e6;
}

std::int64_t max_image_pixels() {
  return static_cast<std::int64_t>(from_environment("UPANEL_MAX_IMAGE_PIXELS", 8192.0 * 8192.0));
}

std::string describe_bytes(double bytes) {
  char text[64];
  if (bytes >= 1e9) {
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  } else {
    std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  }
  return text;
}

}  // namespace upanel
