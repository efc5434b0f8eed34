// The colour maps of the frames and of the report's 3-D view, sampled once for both.
#pragma once

#include <array>

namespace upanel {

/// Nine evenly spaced samples of a colour map, 0..255 per channel; linear interpolation between
/// them is within 2/255 of the full 256-entry tables, below what a shaded surface can show.
using ColourSamples = std::array<std::array<unsigned char, 3>, 9>;

/// Coolwarm: K. Moreland, "Diverging Color Maps for Scientific Visualization", ISVC 2009.
inline constexpr ColourSamples kCoolwarm{{{59, 76, 192},
                                          {98, 130, 234},
                                          {141, 176, 254},
                                          {184, 208, 249},
                                          {221, 221, 221},
                                          {245, 196, 173},
                                          {244, 154, 123},
                                          {222, 96, 77},
                                          {180, 4, 38}}};

/// Viridis: S. van der Walt and N. Smith, matplotlib (2015).
inline constexpr ColourSamples kViridis{{{68, 1, 84},
                                         {71, 44, 122},
                                         {59, 82, 139},
                                         {44, 114, 142},
                                         {33, 145, 140},
                                         {40, 174, 128},
                                         {94, 201, 98},
                                         {170, 220, 50},
                                         {253, 231, 37}}};

}  // namespace upanel
