// Default y ranges of plots: round-off series (see plot_range.hpp).
#include "report/plot_range.hpp"

#include <algorithm>
#include <cmath>

#include "report/format.hpp"

namespace upanel::report {

double roundoff_threshold(double scale) {
  return std::max(kRoundOffCoefficient, std::isfinite(scale) ? kRoundOffRelative * std::abs(scale) : 0.0);
}

bool is_roundoff(const std::vector<double>& values, double threshold) {
  bool any = false;
  for (const double v : values) {
    if (std::isnan(v)) continue;
    if (!(std::abs(v) < threshold)) return false;
    any = true;
  }
  return any;
}

std::string roundoff_text(const std::string& name, double threshold) {
  return "0 (|" + name + "| < " + format_significant(threshold, 2) + ")";
}

}  // namespace upanel::report
