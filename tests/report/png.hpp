// A minimal PNG writer for test fixtures (RGB8, zlib "stored" blocks: no compression library).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace upanel::testing {

/// PNG file bytes of a width x height RGB image, rows top to bottom, 3 bytes per pixel.
[[nodiscard]] std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgb);

/// Writes encode_png(...) to `path`; throws std::runtime_error when it cannot.
void write_png_file(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace upanel::testing
