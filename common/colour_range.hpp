// The automatic colour range of a per-panel field, shared by the frames and the report's 3-D view.
#pragma once

#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace upanel {

/// One panel's value of a field and its weight: the panel's area [m^2].
struct WeightedValue {
  double value = 0.0;
  double weight = 0.0;
};

/// How an automatic colour range leaves out extreme panels (docs/rendering.md, "Colour ranges").
/// A panel method has a handful of singular panels (Cp ~ -40 at a wing's trailing-edge tip
/// corners) that would stretch a min-to-max range until every other panel has one colour.
struct ColourRangeRule {
  /// Largest fraction of the total area left out at each end, [0, 0.25). The singular panels
  /// of cases/02_wing_steady take 0.05 % of the area on every mesh from 12x12 to 48x60; 0.2 %
  /// leaves them out with room to spare and moves the real suction peak by at most 3 %.
  double area_fraction = 0.002;
  /// Fence, in widths of the bulk (the area-weighted 5-95 % spread): values further than this
  /// beyond the bulk are left out whatever their area, so a coarse mesh whose singular panel
  /// is larger than area_fraction still gets a range that shows the flow. 5: the furthest real
  /// peak of the shipped cases (the flyby's leading-edge suction) lies 2 widths out. <= 0 or
  /// infinity: no fence.
  double fence = 5.0;
};

/// A colour range and the extremes of the values it was chosen from.
struct ColourRange {
  double min = std::numeric_limits<double>::infinity();   ///< low end of the colours
  double max = -std::numeric_limits<double>::infinity();  ///< high end
  double data_min = std::numeric_limits<double>::infinity();
  double data_max = -std::numeric_limits<double>::infinity();

  /// No finite value was given.
  [[nodiscard]] bool empty() const { return !(min <= max); }
  /// Values below min exist (drawn in the end colour).
  [[nodiscard]] bool clipped_low() const { return data_min < min; }
  /// Values above max exist.
  [[nodiscard]] bool clipped_high() const { return data_max > max; }
};

/// The automatic range of `samples` (non-finite values are ignored; non-positive or non-finite
/// weights count as zero, and when no weight is positive every value weighs the same). From
/// each end, groups of values are left out while they lie beyond the fence or the area left
/// out, added up, stays within rule.area_fraction of the total. A group is the values within
/// 1e-3 of the bulk width (a quarter of a colour level) of its outermost one, so the two panels
/// of a mirror-symmetric pair, equal to round-off, are left out together or kept together. An
/// end that would clip less than 2 % of the range's width is moved out to the extreme: so
/// little changes no colour visibly and would only put a pointed end on the colour bar.
[[nodiscard]] ColourRange automatic_colour_range(std::vector<WeightedValue> samples, const ColourRangeRule& rule = {});

/// The samples of one field over the snapshots of a run, and its range over all of them.
class ColourRangeSamples {
 public:
  /// Adds one snapshot's samples. The snapshots of steps 0 and 1 are left out of the automatic
  /// range when a later step is added: an impulsive start's first step carries the added-mass
  /// suction of the sudden start, several times the Cp of every later step.
  void add(int step, const std::vector<WeightedValue>& samples);
  /// No sample has been added.
  [[nodiscard]] bool empty() const { return start_.empty() && later_.empty(); }
  /// The automatic range over the samples (see add), or `fixed` {lo, hi} when given (the
  /// user's range, kept as it is); data_min and data_max are always those of the samples used.
  [[nodiscard]] ColourRange range(const ColourRangeRule& rule = {},
                                  const std::optional<std::pair<double, double>>& fixed = std::nullopt) const;

 private:
  std::vector<WeightedValue> start_;  // steps 0 and 1
  std::vector<WeightedValue> later_;
};

}  // namespace upanel
