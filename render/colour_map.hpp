// Colour maps and value ranges that turn a per-panel field into colours.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

namespace upanel::render {

/// Perceptual colour maps. Coolwarm (Moreland's diverging map) suits signed fields such as Cp;
/// Viridis (sequential) suits magnitudes; Turbo is a high-contrast rainbow; Grey for print.
enum class ColourMap { Coolwarm, Viridis, Turbo, Grey };

/// "coolwarm", "viridis", "turbo", "grey".
[[nodiscard]] std::string to_string(ColourMap map);
/// Inverse of to_string (also accepts "gray"); throws RenderOptionError naming the option.
[[nodiscard]] ColourMap colour_map_from_string(const std::string& text, const std::string& option = "colour map");

/// RGB in [0, 1] of `map` at t, t clamped to [0, 1] (non-finite t gives the t = 0 colour).
[[nodiscard]] Eigen::Vector3f map_colour(ColourMap map, double t);

/// A closed value range [min, max]; empty until a finite value is included.
struct FieldRange {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();

  [[nodiscard]] bool empty() const { return !(min <= max); }
  /// Grows the range to contain v; non-finite values are ignored.
  void include(double v);
  void include(const FieldRange& other);
  /// (v - min) / (max - min) clamped to [0, 1]; 0.5 when the range is a single value.
  [[nodiscard]] double normalise(double v) const;
  /// A copy widened to a non-zero width when min == max (by 1e-6 relative, at least 1e-12),
  /// and [0, 1] when empty, so a colour bar always has two distinct end labels.
  [[nodiscard]] FieldRange widened() const;
};

/// Position of value v on a colour map over `range`, in [0, 1]: linear; or, when `centre` is
/// finite and strictly inside the range, linear on each side with the centre at 0.5, so the
/// neutral middle of a diverging map marks e.g. Cp = 0 even for a lopsided range like [-4, 1].
[[nodiscard]] double colour_position(double v, const FieldRange& range, double centre);

/// True for maps with a neutral middle (Coolwarm), which get centred on zero.
[[nodiscard]] bool is_diverging(ColourMap map);

/// Parses "LO:HI" (LO < HI, both finite) into a range; throws RenderOptionError naming `option`.
[[nodiscard]] FieldRange parse_range(const std::string& text, const std::string& option);

}  // namespace upanel::render
