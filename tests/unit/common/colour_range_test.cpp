// The automatic colour range (common/colour_range.hpp): singular panels, mirror pairs, fixed ranges.
#include "common/colour_range.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace upanel {
namespace {

/// n x n panels of equal area over a smooth field in [-1.5, 1] (a wing-like Cp: the low end
/// a narrow band, the bulk near zero).
std::vector<WeightedValue> smooth_mesh(int n) {
  std::vector<WeightedValue> s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) / n;
      const double y = (j + 0.5) / n;
      s.push_back({1.0 - 2.5 * std::pow(x, 3.0) * (0.8 + 0.2 * y), 1.0});
    }
  return s;
}

double min_value(const std::vector<WeightedValue>& s) {
  double m = std::numeric_limits<double>::infinity();
  for (const WeightedValue& v : s) m = std::min(m, v.value);
  return m;
}

double max_value(const std::vector<WeightedValue>& s) {
  double m = -std::numeric_limits<double>::infinity();
  for (const WeightedValue& v : s) m = std::max(m, v.value);
  return m;
}

TEST(ColourRange, SingularPanelsOnASmallMeshAreLeftOut) {
  // 100 equal panels: each is 1 % of the area, five times the area budget, so only the fence
  // can leave the two singular corner panels (a mirror pair at Cp -40) out.
  std::vector<WeightedValue> s = smooth_mesh(10);
  const double bulk_min = min_value(s);
  const double bulk_max = max_value(s);
  s.push_back({-40.2, 1.0});
  s.push_back({-40.2, 1.0});
  const ColourRange r = automatic_colour_range(s);
  std::printf("small mesh: range [%.4f, %.4f], panels [%.4f, %.4f] plus two at -40.2\n", r.min, r.max, bulk_min,
              bulk_max);
  EXPECT_DOUBLE_EQ(r.min, bulk_min) << "both singular panels left out, nothing else";
  EXPECT_DOUBLE_EQ(r.max, bulk_max);
  EXPECT_DOUBLE_EQ(r.data_min, -40.2);
  EXPECT_TRUE(r.clipped_low());
  EXPECT_FALSE(r.clipped_high());
}

TEST(ColourRange, SmallAreaTailLeftOutByArea) {
  // A fine mesh's singular panels are tiny: within the fence, but 0.05 % of the area in all
  // (as at the trailing-edge tips of cases/02_wing_steady), so the area budget takes them.
  std::vector<WeightedValue> s = smooth_mesh(40);
  const double bulk_min = min_value(s);
  for (const double v : {-5.7, -4.46, -3.95, -2.88}) {
    s.push_back({v, 0.1});
    s.push_back({v, 0.1});
  }
  const ColourRange r = automatic_colour_range(s);
  EXPECT_GE(r.min, bulk_min) << "range [" << r.min << ", " << r.max << "]";
  EXPECT_DOUBLE_EQ(r.data_min, -5.7);
  // Without a budget and a fence the range is min to max.
  const ColourRange all = automatic_colour_range(s, ColourRangeRule{0.0, 0.0});
  EXPECT_DOUBLE_EQ(all.min, -5.7);
  EXPECT_DOUBLE_EQ(all.max, max_value(s));
  EXPECT_FALSE(all.clipped_low());
}

TEST(ColourRange, MirrorPairsAreLeftOutTogetherOrKeptTogether) {
  // A mirror-symmetric pair equal to round-off (1e-12 relative). Each panel alone fits the
  // 0.2 % budget, the pair does not: the pair stays, both of it, where a rule counting panels
  // one by one would have left out one and kept the other.
  std::vector<WeightedValue> s = smooth_mesh(20);  // 400 panels, area 400
  const double pair = -2.0;
  const double twin = pair * (1.0 + 1e-12);
  const double each = 0.6;  // 0.15 % of the area
  s.push_back({pair, each});
  s.push_back({twin, each});
  const ColourRange kept = automatic_colour_range(s);
  EXPECT_DOUBLE_EQ(kept.min, twin) << "the pair's outer value: both panels kept";
  EXPECT_FALSE(kept.clipped_low());
  // Half as large, the pair fits the budget: both go.
  s[s.size() - 2].weight = s.back().weight = 0.3;
  const ColourRange left_out = automatic_colour_range(s);
  EXPECT_GT(left_out.min, pair) << "both panels left out";
  EXPECT_TRUE(left_out.clipped_low());
  // The order the panels come in changes nothing.
  std::mt19937 random(18);
  for (int k = 0; k < 5; ++k) {
    std::shuffle(s.begin(), s.end(), random);
    const ColourRange again = automatic_colour_range(s);
    EXPECT_EQ(again.min, left_out.min);
    EXPECT_EQ(again.max, left_out.max);
  }
}

TEST(ColourRange, NegligibleClippingWidensToTheExtreme) {
  // The last 0.2 % of the area lies within 2 % of the range's width beyond it (a stagnation
  // point): the range takes it in rather than point the bar's end at it.
  std::vector<WeightedValue> s = smooth_mesh(20);
  s.push_back({1.01, 0.5});
  const ColourRange r = automatic_colour_range(s);
  EXPECT_DOUBLE_EQ(r.max, 1.01);
  EXPECT_FALSE(r.clipped_high());
}

TEST(ColourRange, WeightsNonFiniteValuesAndEmptyInput) {
  EXPECT_TRUE(automatic_colour_range({}).empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(automatic_colour_range({{nan, 1.0}}).empty());
  const ColourRange one = automatic_colour_range({{0.5, 1.0}, {nan, 1.0}});
  EXPECT_DOUBLE_EQ(one.min, 0.5);
  EXPECT_DOUBLE_EQ(one.max, 0.5);
  // Without a positive weight every value weighs the same (and none is lost to zero area).
  std::vector<WeightedValue> zero = smooth_mesh(10);
  for (WeightedValue& v : zero) v.weight = 0.0;
  const ColourRange equal = automatic_colour_range(zero);
  EXPECT_DOUBLE_EQ(equal.min, min_value(zero));
  EXPECT_DOUBLE_EQ(equal.max, max_value(zero));
}

TEST(ColourRange, FixedRangeIsKeptAndTheDataSayWhatItClips) {
  ColourRangeSamples samples;
  std::vector<WeightedValue> s = smooth_mesh(10);
  s.push_back({-40.2, 1.0});
  samples.add(3, s);
  const ColourRange fixed = samples.range({}, std::pair{-1.0, 0.5});
  EXPECT_EQ(fixed.min, -1.0);
  EXPECT_EQ(fixed.max, 0.5);
  EXPECT_DOUBLE_EQ(fixed.data_min, -40.2);
  EXPECT_TRUE(fixed.clipped_low());
  EXPECT_TRUE(fixed.clipped_high());
  const ColourRange wide = samples.range({}, std::pair{-50.0, 2.0});
  EXPECT_FALSE(wide.clipped_low() || wide.clipped_high());
}

TEST(ColourRange, StartStepsLeftOutWhenLaterStepsExist) {
  // Step 1 of an impulsive start: added-mass suction several times any later Cp.
  std::vector<WeightedValue> start = smooth_mesh(10);
  for (WeightedValue& v : start) v.value *= 6.0;
  ColourRangeSamples samples;
  samples.add(0, start);
  samples.add(1, start);
  const ColourRange first = samples.range();
  EXPECT_DOUBLE_EQ(first.min, min_value(start)) << "only the start: it is all there is";
  samples.add(5, smooth_mesh(10));
  samples.add(9, smooth_mesh(12));
  const ColourRange run = samples.range();
  EXPECT_DOUBLE_EQ(run.min, std::min(min_value(smooth_mesh(10)), min_value(smooth_mesh(12))));
  EXPECT_DOUBLE_EQ(run.data_min, run.min) << "the extremes are those of the samples used";
  EXPECT_FALSE(samples.empty());
}

}  // namespace
}  // namespace upanel
