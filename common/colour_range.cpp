// Area-weighted, outlier-proof colour ranges: the rule of docs/rendering.md, "Colour ranges".
#include "common/colour_range.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace upanel {
namespace {

// The bulk whose width scales the fence and the grouping of near-equal values: the middle
// 90 % of the area, wide enough to be the flow itself on a coarse mesh with a few outliers.
constexpr double kBulkTail = 0.05;
// Sorted neighbours closer than this fraction of the bulk width are one group: a quarter of
// one of the 256 colour levels, far above the round-off between mirror-symmetric panels
// (1e-9 relative in a steady solve, 1e-5 in a free-wake run).
constexpr double kGroupFraction = 1e-3;
// A range end this close to the extreme beyond it (as a fraction of the range's width, about
// five of the 256 colour levels) moves out to it: clipping so little shows nothing but the
// pointed end of the colour bar (the sphere's stagnation points, Cp 0.995 against 1).
constexpr double kNegligibleClip = 0.02;
// Largest accepted area_fraction: a quarter at each end still leaves the middle half.
constexpr double kMaxAreaFraction = 0.25;

/// Value at which the cumulative weight from the low end (or the high end) reaches `target`.
double quantile_from_low(const std::vector<WeightedValue>& s, double target) {
  double sum = 0.0;
  for (const WeightedValue& v : s) {
    sum += v.weight;
    if (sum >= target) return v.value;
  }
  return s.back().value;
}

double quantile_from_high(const std::vector<WeightedValue>& s, double target) {
  double sum = 0.0;
  for (auto it = s.rbegin(); it != s.rend(); ++it) {
    sum += it->weight;
    if (sum >= target) return it->value;
  }
  return s.front().value;
}

}  // namespace

ColourRange automatic_colour_range(std::vector<WeightedValue> samples, const ColourRangeRule& rule) {
  std::erase_if(samples, [](const WeightedValue& v) { return !std::isfinite(v.value); });
  ColourRange r;
  if (samples.empty()) return r;
  double total = 0.0;
  for (WeightedValue& v : samples) {
    if (!(std::isfinite(v.weight) && v.weight > 0.0)) v.weight = 0.0;
    total += v.weight;
  }
  if (!(total > 0.0 && std::isfinite(total))) {
    for (WeightedValue& v : samples) v.weight = 1.0;
    total = static_cast<double>(samples.size());
  }
  std::sort(samples.begin(), samples.end(),
            [](const WeightedValue& a, const WeightedValue& b) { return a.value < b.value; });
  const std::size_t n = samples.size();
  r.data_min = samples.front().value;
  r.data_max = samples.back().value;

  const double bulk_low = quantile_from_low(samples, kBulkTail * total);
  const double bulk_high = quantile_from_high(samples, kBulkTail * total);
  const double width = bulk_high - bulk_low;
  double fence_low = -std::numeric_limits<double>::infinity();
  double fence_high = std::numeric_limits<double>::infinity();
  if (rule.fence > 0.0 && std::isfinite(rule.fence) && width > 0.0) {
    fence_low = bulk_low - rule.fence * width;
    fence_high = bulk_high + rule.fence * width;
  }
  const double tie = kGroupFraction * width;
  const double budget = std::clamp(rule.area_fraction, 0.0, kMaxAreaFraction) * total;

  // Low end: [0, lo) is left out; the area left out beyond the fence counts against the budget
  // too, so the range end is the inner of the two rules' ends. A group never takes the last
  // sample, so something stays.
  std::size_t lo = 0;
  double clipped = 0.0;
  while (lo < n) {
    std::size_t end = lo + 1;
    double area = samples[lo].weight;
    while (end < n && samples[end].value - samples[lo].value <= tie) area += samples[end++].weight;
    if (end == n) break;
    const bool fenced = samples[end - 1].value < fence_low;
    if (!fenced && (!(budget > 0.0) || clipped + area > budget)) break;
    clipped += area;
    lo = end;
  }
  // High end: [hi, n) is left out, never reaching the low end's first kept sample.
  std::size_t hi = n;
  clipped = 0.0;
  while (hi > lo + 1) {
    std::size_t begin = hi - 1;
    double area = samples[begin].weight;
    while (begin > lo && samples[hi - 1].value - samples[begin - 1].value <= tie) area += samples[--begin].weight;
    if (begin <= lo) break;
    const bool fenced = samples[begin].value > fence_high;
    if (!fenced && (!(budget > 0.0) || clipped + area > budget)) break;
    clipped += area;
    hi = begin;
  }
  r.min = samples[lo].value;
  r.max = samples[hi - 1].value;
  const double negligible = kNegligibleClip * (r.max - r.min);
  if (r.min - r.data_min <= negligible) r.min = r.data_min;
  if (r.data_max - r.max <= negligible) r.max = r.data_max;
  return r;
}

void ColourRangeSamples::add(int step, const std::vector<WeightedValue>& samples) {
  std::vector<WeightedValue>& to = step <= 1 ? start_ : later_;
  to.insert(to.end(), samples.begin(), samples.end());
}

ColourRange ColourRangeSamples::range(const ColourRangeRule& rule,
                                      const std::optional<std::pair<double, double>>& fixed) const {
  const std::vector<WeightedValue>& used = later_.empty() ? start_ : later_;
  if (!fixed) return automatic_colour_range(used, rule);
  ColourRange r;
  r.min = fixed->first;
  r.max = fixed->second;
  for (const WeightedValue& v : used) {
    if (!std::isfinite(v.value)) continue;
    r.data_min = std::min(r.data_min, v.value);
    r.data_max = std::max(r.data_max, v.value);
  }
  return r;
}

}  // namespace upanel
