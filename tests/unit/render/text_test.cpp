// Frame text without GL: DejaVu Sans through FreeType, its sizes, advances, weights, and the
// error a missing font gives.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "render/errors.hpp"
#include "render/image_io.hpp"

namespace upanel::render {
namespace {

namespace fs = std::filesystem;

constexpr Rgb kInk{0, 0, 0};
// A pixel darker than this is ink; anti-aliased rims are lighter.
constexpr int kInkLevel = 128;
// Hinting snaps stems and heights to whole pixels.
constexpr int kCapTolerance = 1;  ///< [pixels]

Image paper(int width = 200, int height = 60) { return Image(width, height, 255, 255, 255); }

/// Rows [first, last] holding ink; {-1, -1} when none do.
std::pair<int, int> ink_rows(const Image& image) {
  std::pair<int, int> rows{-1, -1};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y)[0] < kInkLevel) {
        if (rows.first < 0) rows.first = y;
        rows.second = y;
        break;
      }
  return rows;
}

long darkness(const Image& image) {
  long sum = 0;
  for (std::uint8_t v : image.pixels) sum += 255 - v;
  return sum;
}

TEST(FrameText, DejaVuSansLoadsAndAMissingFontNamesItsPackage) {
  EXPECT_EQ(fs::path(font_file(FontWeight::Regular)).filename(), "DejaVuSans.ttf");
  EXPECT_EQ(fs::path(font_file(FontWeight::Bold)).filename(), "DejaVuSans-Bold.ttf");
  EXPECT_NO_THROW(require_font(font_file(FontWeight::Regular)));
  EXPECT_NO_THROW(require_font(font_file(FontWeight::Bold)));

  const fs::path dir = fs::path(UPANEL_BINARY_DIR) / "tests" / "unit" / "render" / "scratch" / "fonts";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path not_a_font = dir / "DejaVuSans.ttf";
  std::ofstream(not_a_font) << "not a TrueType file\n";
  for (const fs::path& bad : {dir / "missing" / "DejaVuSans.ttf", not_a_font}) {
    try {
      require_font(bad.string());
      ADD_FAILURE() << bad << " loaded";
    } catch (const RenderError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(bad.string()), std::string::npos) << what;
      EXPECT_NE(what.find("fonts-dejavu-core"), std::string::npos) << what;
    }
  }
}

TEST(FrameText, CapitalsAreAsTallAsAsked) {
  // 7.2 px: labels at the golden size 320x240 (the smallest scale); 12 and 16: labels and
  // titles at 1280x720.
  for (double cap : {7.2, 9.6, 12.0, 16.0, 24.0}) {
    for (FontWeight weight : {FontWeight::Regular, FontWeight::Bold}) {
      Image image = paper();
      draw_text(image, "HE", 10, 40, cap, kInk, weight);
      const auto [top, bottom] = ink_rows(image);
      ASSERT_GE(top, 0) << cap;
      EXPECT_EQ(bottom, 39) << "capitals sit on the baseline (the row above it), cap " << cap;
      EXPECT_NEAR(bottom - top + 1, cap, kCapTolerance + 0.5) << "cap " << cap;
    }
  }
}

TEST(FrameText, RunsDrawnOneAfterAnotherJoinAtTheAdvance) {
  for (double cap : {7.2, 12.0}) {
    Image whole = paper();
    draw_text(whole, "wake mu [m/s] -40.2", 4, 30, cap, kInk);
    Image pieces = paper();
    const int w1 = text_extent("wake mu ", cap).width;
    const int w2 = text_extent("[m/s] ", cap).width;
    draw_text(pieces, "wake mu ", 4, 30, cap, kInk);
    draw_text(pieces, "[m/s] ", 4 + w1, 30, cap, kInk);
    draw_text(pieces, "-40.2", 4 + w1 + w2, 30, cap, kInk);
    EXPECT_TRUE(whole == pieces) << "cap " << cap;
    EXPECT_EQ(text_extent("wake mu [m/s] -40.2", cap).width, w1 + w2 + text_extent("-40.2", cap).width);
  }
  EXPECT_EQ(text_extent("", 12.0).width, 0);
  EXPECT_GT(text_extent("x y", 12.0).width, text_extent("xy", 12.0).width) << "spaces advance";
}

TEST(FrameText, SameTextSamePixelsAntiAliasedBoldIsHeavier) {
  Image a = paper();
  Image b = paper();
  draw_text(a, "Cp  max 0.985", 5, 30, 12.0, kInk);
  draw_text(b, "Cp  max 0.985", 5, 30, 12.0, kInk);
  EXPECT_TRUE(a == b);
  int grey = 0;
  for (std::uint8_t v : a.pixels) grey += v > 20 && v < 235;
  EXPECT_GT(grey, 30) << "glyph edges are anti-aliased, not a 1-bit raster";

  Image bold = paper();
  draw_text(bold, "Cp  max 0.985", 5, 30, 12.0, kInk, FontWeight::Bold);
  EXPECT_GT(darkness(bold), darkness(a) * 5 / 4);
  EXPECT_GT(text_extent("Cp  max 0.985", 12.0, FontWeight::Bold).width, text_extent("Cp  max 0.985", 12.0).width);

  // Colour, and text running off every edge of the image, are drawn without complaint.
  Image small = paper(40, 12);
  draw_text(small, "clipped text", -6, 4, 12.0, Rgb{200, 0, 0});
  draw_text(small, "clipped text", 30, 20, 12.0, Rgb{200, 0, 0});
  bool red = false;
  for (int y = 0; y < small.height; ++y)
    for (int x = 0; x < small.width; ++x) red |= small.at(x, y)[0] > 150 && small.at(x, y)[1] < 100;
  EXPECT_TRUE(red);
}

}  // namespace
}  // namespace upanel::render
