// Default y ranges of plots: round-off series and the start transient (see plot_range.hpp).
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

std::size_t start_transient_rows(std::size_t rows) {
  if (rows <= 2) return 0;
  return std::max<std::size_t>(1, static_cast<std::size_t>(kStartRowsFraction * static_cast<double>(rows)));
}

namespace {

struct Extent {
  double lo = INFINITY;
  double hi = -INFINITY;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return !(lo <= hi); }
  [[nodiscard]] double height() const { return hi - lo; }
  [[nodiscard]] double magnitude() const { return std::max(std::abs(lo), std::abs(hi)); }
};

}  // namespace

std::optional<StartRange> range_after_start(const std::vector<CurveData>& curves, double x_max, double zero_below) {
  struct Point {
    double x, y;
  };
  Extent full, kept;
  bool peeled = false;
  double x_end = -INFINITY;
  std::vector<Point> left_out;
  for (const CurveData& c : curves) {
    if (c.x == nullptr || c.y == nullptr) continue;
    std::vector<Point> points;
    for (std::size_t i = 0; i < c.x->size() && i < c.y->size(); ++i)
      if (std::isfinite((*c.x)[i]) && std::isfinite((*c.y)[i])) points.push_back({(*c.x)[i], (*c.y)[i]});
    std::stable_sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    const auto extent_from = [&](std::size_t first) {
      Extent e;
      for (std::size_t i = first; i < points.size(); ++i) e.add(points[i].y);
      return e;
    };
    // Each run is judged against itself: its leading points peeled off one x at a time while
    // each is a spike, or until the rest is round-off.
    Extent own = extent_from(0);
    std::size_t first = 0;
    while (first < points.size() && points[first].x <= x_max) {
      std::size_t next = first;
      while (next < points.size() && points[next].x == points[first].x) ++next;
      const Extent rest = extent_from(next);
      if (rest.empty()) break;
      const bool roundoff = rest.magnitude() < zero_below;
      if (!roundoff && !(own.height() > kSpikeRatio * rest.height())) break;
      for (std::size_t i = first; i < next; ++i) left_out.push_back(points[i]);
      x_end = std::max(x_end, points[first].x);
      peeled = true;
      own = rest;
      first = next;
      if (roundoff) break;
    }
    for (const Point& p : points) full.add(p.y);
    for (std::size_t i = first; i < points.size(); ++i) kept.add(points[i].y);
  }
  if (!peeled || full.magnitude() < zero_below) return std::nullopt;
  StartRange r;
  r.x_end = x_end;
  double half = 0.5 * kMinRangeFraction * full.magnitude(), centre = 0.0;
  if (kept.magnitude() >= zero_below) {
    half = 0.5 * std::max(kept.height() * (1.0 + 2.0 * kRangePad), kMinRangeFraction * kept.magnitude());
    centre = 0.5 * (kept.lo + kept.hi);
  }
  r.lo = centre - half;
  r.hi = centre + half;
  double beyond = -INFINITY;
  for (const Point& p : left_out) {
    const double out = std::max(r.lo - p.y, p.y - r.hi);
    if (out > beyond) {
      beyond = out;
      r.extreme = p.y;
    }
  }
  return r;
}

}  // namespace upanel::report
