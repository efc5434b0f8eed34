// Image files and text drawing (implemented with OpenCV; the rest of render/ never sees it).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace upanel::render {

/// Reads a PNG (or any image OpenCV decodes: JPEG, BMP, ...) as 8-bit RGB; grey and alpha
/// are converted, 16-bit is scaled to 8. Throws ImageIoError naming the path.
[[nodiscard]] Image read_image(const std::string& path);

/// Encodes an image as PNG bytes (zlib level `compression`, 0–9; 3 balances size and speed).
[[nodiscard]] std::vector<std::uint8_t> encode_png(const Image& image, int compression = 3);

/// Writes a PNG atomically (temporary name, then rename). Throws ImageIoError.
void write_png(const std::string& path, const Image& image, int compression = 3);

/// An 8-bit RGB colour.
using Rgb = std::array<std::uint8_t, 3>;

/// Size of a text line drawn by draw_text [pixels]: width, height above the baseline (ascent)
/// and below it (descent).
struct TextExtent {
  int width = 0;
  int ascent = 0;
  int descent = 0;
};

/// Extent of `text` drawn with capital letters `cap_height` pixels tall.
[[nodiscard]] TextExtent text_extent(const std::string& text, double cap_height, int thickness = 1);

/// Draws `text` (ASCII; a sans-serif vector font) anti-aliased with its baseline starting at
/// (x, baseline_y), capital letters `cap_height` pixels tall.
void draw_text(Image& image, const std::string& text, int x, int baseline_y, double cap_height, const Rgb& colour,
               int thickness = 1);

}  // namespace upanel::render
