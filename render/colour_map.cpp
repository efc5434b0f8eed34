// Colour map tables (Moreland coolwarm, matplotlib viridis, Google turbo) and value ranges.
#include "render/colour_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "common/colour_tables.hpp"
#include "render/errors.hpp"

namespace upanel::render {
namespace {

Eigen::Vector3f sample_table(const ColourSamples& table, double t) {
  const double x = t * 8.0;
  const int i = std::min(7, static_cast<int>(std::floor(x)));
  const float f = static_cast<float>(x - i);
  Eigen::Vector3f c;
  for (int k = 0; k < 3; ++k)
    c[k] = ((1.0f - f) * static_cast<float>(table[i][k]) + f * static_cast<float>(table[i + 1][k])) / 255.0f;
  return c;
}

// Turbo: A. Mikhailov, Google AI blog (2019), polynomial approximation by the author.
Eigen::Vector3f turbo(double x) {
  const double r =
      0.13572138 + x * (4.61539260 + x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const double g =
      0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const double b =
      0.10667330 + x * (12.64194608 + x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  return Eigen::Vector3f(static_cast<float>(std::clamp(r, 0.0, 1.0)), static_cast<float>(std::clamp(g, 0.0, 1.0)),
                         static_cast<float>(std::clamp(b, 0.0, 1.0)));
}

}  // namespace

std::string to_string(ColourMap map) {
  switch (map) {
    case ColourMap::Coolwarm: return "coolwarm";
    case ColourMap::Viridis: return "viridis";
    case ColourMap::Turbo: return "turbo";
    case ColourMap::Grey: return "grey";
  }
  return "coolwarm";
}

ColourMap colour_map_from_string(const std::string& text, const std::string& option) {
  if (text == "coolwarm") return ColourMap::Coolwarm;
  if (text == "viridis") return ColourMap::Viridis;
  if (text == "turbo") return ColourMap::Turbo;
  if (text == "grey" || text == "gray") return ColourMap::Grey;
  throw RenderOptionError(option + ": '" + text + "' is not one of coolwarm, viridis, turbo, grey");
}

Eigen::Vector3f map_colour(ColourMap map, double t) {
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  switch (map) {
    case ColourMap::Coolwarm: return sample_table(kCoolwarm, t);
    case ColourMap::Viridis: return sample_table(kViridis, t);
    case ColourMap::Turbo: return turbo(t);
    case ColourMap::Grey: {
      // Not down to black: a black panel shows no shading.
      const float v = static_cast<float>(0.15 + 0.8 * t);
      return Eigen::Vector3f(v, v, v);
    }
  }
  return Eigen::Vector3f::Zero();
}

void FieldRange::include(double v) {
  if (!std::isfinite(v)) return;
  min = std::min(min, v);
  max = std::max(max, v);
}

void FieldRange::include(const FieldRange& other) {
  if (other.empty()) return;
  include(other.min);
  include(other.max);
}

double FieldRange::normalise(double v) const {
  if (empty() || !(max > min)) return 0.5;
  return std::clamp((v - min) / (max - min), 0.0, 1.0);
}

FieldRange FieldRange::widened() const {
  if (empty()) return FieldRange{0.0, 1.0};
  if (max > min) return *this;
  const double h = std::max(1e-12, 1e-6 * std::abs(min));
  return FieldRange{min - h, max + h};
}

double colour_position(double v, const FieldRange& range, double centre) {
  if (std::isfinite(centre) && range.min < centre && centre < range.max && std::isfinite(v)) {
    if (v <= centre) return 0.5 * std::clamp((v - range.min) / (centre - range.min), 0.0, 1.0);
    return 0.5 + 0.5 * std::clamp((v - centre) / (range.max - centre), 0.0, 1.0);
  }
  return range.normalise(v);
}

bool is_diverging(ColourMap map) { return map == ColourMap::Coolwarm; }

FieldRange parse_range(const std::string& text, const std::string& option) {
  const std::size_t colon = text.find(':', text.empty() ? 0 : 1);  // allow a leading '-'
  const auto fail = [&]() -> FieldRange {
    throw RenderOptionError(option + ": '" + text + "' is not a range LO:HI with finite LO < HI (e.g. -2:1)");
  };
  if (colon == std::string::npos) return fail();
  const std::string lo = text.substr(0, colon);
  const std::string hi = text.substr(colon + 1);
  char* end = nullptr;
  const double a = std::strtod(lo.c_str(), &end);
  if (lo.empty() || *end != '\0') return fail();
  const double b = std::strtod(hi.c_str(), &end);
  if (hi.empty() || *end != '\0') return fail();
  if (!std::isfinite(a) || !std::isfinite(b) || !(a < b)) return fail();
  return FieldRange{a, b};
}

}  // namespace upanel::render
