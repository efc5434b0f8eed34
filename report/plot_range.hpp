// What a plot's y axis shows by default: series at round-off level as zero, and the run after its
// start transient (an impulsive start's added-mass spike left out, one click away).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace upanel::report {

/// A load coefficient whose |value| stays below this throughout is zero to round-off. The
/// lateral loads of a symmetric case are ~1e-17 with a fixed wake and reach 7e-9 (CY of
/// cases/03_wagner) once the free wake's treecode sums break the symmetry at the 1e-9 level;
/// tables print coefficients to 5 decimals, so nothing below 1e-8 is ever read as a value.
inline constexpr double kRoundOffCoefficient = 1e-8;
/// ... or below this fraction of the body's largest coefficient (bodies whose coefficients are
/// large, e.g. thrust coefficients of a rotor in hover).
inline constexpr double kRoundOffRelative = 1e-9;

/// The round-off threshold of a body's coefficients: max(kRoundOffCoefficient,
/// kRoundOffRelative * scale), `scale` the body's largest |coefficient|.
[[nodiscard]] double roundoff_threshold(double scale);

/// Every finite value of `values` is below `threshold` in magnitude (and there is one).
[[nodiscard]] bool is_roundoff(const std::vector<double>& values, double threshold);

/// The label of a series drawn as zero: "0 (|CY| < 1e-8)".
[[nodiscard]] std::string roundoff_text(const std::string& name, double threshold);

/// At most how much of a run can be its start transient: the first 5 % of the rows, at least
/// one, of a run with more than two rows (the share sweep.csv's statistics leave out,
/// docs/sweeps.md).
inline constexpr double kStartRowsFraction = 0.05;
[[nodiscard]] std::size_t start_transient_rows(std::size_t rows);

/// A leading point is a spike worth leaving out of the default range when the range with it
/// is more than this many times the range without it: the rest would fill less than two thirds
/// of the plot's height.
inline constexpr double kSpikeRatio = 1.5;
/// Padding above and below the data of a default range, as a fraction of its height.
inline constexpr double kRangePad = 0.05;
/// A default range is at least this fraction of the largest |value| after the start high, so a
/// run that stays constant after its start gets a visible band around its level. A run that
/// settles to round-off (a sphere's drag: ~1e-16 after a spike of 6.5) is drawn as the flat
/// zero it is, on a range this fraction of the spike high, instead of its noise blown up.
inline constexpr double kMinRangeFraction = 0.02;

/// One curve of a plot: x and y, as long as each other (NaN = gap).
struct CurveData {
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
};

/// A default y range that leaves the start out.
struct StartRange {
  double lo = 0.0;
  double hi = 0.0;
  double x_end = 0.0;    ///< the last x left out (of any curve)
  double extreme = 0.0;  ///< the left-out y furthest outside [lo, hi] (the spike's peak)
};

/// The y range a plot shows by default when its start is a spike. Each curve (a run) is judged
/// against itself: its leading points up to x_max (the start transient's longest extent) are
/// peeled off one x at a time while each is a spike (the curve's range with it more than
/// kSpikeRatio times its range without), or until the rest is below `zero_below` (round-off).
/// The range of what every curve keeps, padded by kRangePad, at least kMinRangeFraction of its
/// largest |value| high; when that is below `zero_below`, kMinRangeFraction of the full range's
/// largest |value| high around zero. nullopt when no curve has a spike or everything is below
/// `zero_below`. x_end: the last x left out of any curve.
[[nodiscard]] std::optional<StartRange> range_after_start(const std::vector<CurveData>& curves, double x_max,
                                                          double zero_below);

}  // namespace upanel::report
