// 2-D overlay drawn over a rendered frame: colour bars with labelled ranges and annotation text.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "render/colour_map.hpp"
#include "render/image.hpp"

namespace upanel::render {

/// One vertical colour bar: the map from range.min (bottom) to range.max (top), titled with
/// the field's name and unit, its two end values and round values in between.
struct ColourBar {
  std::string name;  ///< e.g. "Cp", "wake mu"
  std::string unit;  ///< e.g. "m^2/s" ('^' raises the next character); "" for none
  FieldRange range;
  ColourMap colour_map = ColourMap::Coolwarm;
  double centre = std::numeric_limits<double>::quiet_NaN();  ///< see colour_position
  bool extends_low = false;                                  ///< values below range.min exist (drawn as a pointed end)
  bool extends_high = false;                                 ///< values above range.max exist
  /// The lowest and highest value shown, written at the tip of a pointed end ("min -40.2") so
  /// a reader sees how far the clipped values go; NaN: not written.
  double lowest = std::numeric_limits<double>::quiet_NaN();
  double highest = std::numeric_limits<double>::quiet_NaN();
};

/// Text drawn in the top-left corner: a title line (e.g. the case name), then smaller lines
/// (e.g. "t = 0.250 s   step 25", "wing CL = 0.4123").
struct FrameAnnotation {
  std::string title;
  std::vector<std::string> lines;
};

/// Round tick values strictly inside `range` (steps of 1, 2 or 5 × 10^k, 2–6 of them).
[[nodiscard]] std::vector<double> nice_ticks(const FieldRange& range);

/// Label text for `value` on a bar spanning `range`: enough decimals to tell the ticks apart,
/// exponent form for very large or small magnitudes, never "-0".
[[nodiscard]] std::string format_tick(double value, const FieldRange& range);

/// Text of a clipped end's extreme: "min -40.2", "max 0.985" (three significant digits, never
/// "-0").
[[nodiscard]] std::string format_extreme(const std::string& word, double value);

/// Width of the strip on the right of a width×height image that the colour bars occupy
/// [pixels]; the 3-D view is framed in the rest.
[[nodiscard]] int colour_bar_strip_width(int width, int height);

/// A rectangle of pixels: columns [x0, x1), rows [y0, y1).
struct PixelBox {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
};

/// Where draw_overlay puts each of `bars` on a width×height image: the box of its backdrop,
/// which holds its title, unit, gradient and labels. In the order of `bars`, top to bottom.
[[nodiscard]] std::vector<PixelBox> colour_bar_boxes(int width, int height, const std::vector<ColourBar>& bars);

/// The columns [0, scene_width) of a width×height image that the 3-D scene may draw in
/// [pixels]: left of the colour-bar strip, and of every bar's box should labels make one
/// wider than the strip, so no geometry ever runs behind a bar. `width` without bars.
[[nodiscard]] int scene_width(int width, int height, const std::vector<ColourBar>& bars);

/// Draws the bars (stacked down the right edge) and the annotation (top left) over `image`,
/// with text in a dark colour on a light background and vice versa. Sizes scale with the
/// image height (720 px = 1).
void draw_overlay(Image& image, const std::vector<ColourBar>& bars, const FrameAnnotation& annotation,
                  bool dark_background);

}  // namespace upanel::render
