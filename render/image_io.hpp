// Image files and text drawing (implemented with OpenCV and its FreeType module; the rest of
// render/ never sees them).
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

/// Weight of frame text.
enum class FontWeight { Regular, Bold };

/// The TrueType file frame text of this weight is set in: DejaVu Sans (DejaVuSans.ttf,
/// DejaVuSans-Bold.ttf) from the Debian package fonts-dejavu-core, in the directory found
/// at build time (CMake's UPANEL_FONT_DIR).
[[nodiscard]] std::string font_file(FontWeight weight);

/// Loads the TrueType font at `path` as frame text does. Throws RenderError naming the path
/// and the Debian package to install when the file is missing or no font FreeType reads.
void require_font(const std::string& path);

/// Size of a text line drawn by draw_text [pixels]: width (the pen's advance, so runs of text
/// drawn one after the other at x + width join up), height above the baseline (ascent) and
/// below it (descent).
struct TextExtent {
  int width = 0;
  int ascent = 0;
  int descent = 0;
};

/// Extent of `text` drawn with capital letters `cap_height` pixels tall. Throws as draw_text.
[[nodiscard]] TextExtent text_extent(const std::string& text, double cap_height,
                                     FontWeight weight = FontWeight::Regular);

/// Draws `text` (UTF-8) anti-aliased in DejaVu Sans with its baseline starting at
/// (x, baseline_y), capital letters `cap_height` pixels tall (rounded to a whole pixel size
/// of the font, so text stays hinted and crisp). The fonts are loaded once per process, on
/// first use; throws RenderError (require_font) when they cannot be.
void draw_text(Image& image, const std::string& text, int x, int baseline_y, double cap_height, const Rgb& colour,
               FontWeight weight = FontWeight::Regular);

}  // namespace upanel::render
