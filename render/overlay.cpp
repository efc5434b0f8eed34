// Colour-bar and annotation layout; glyphs themselves are drawn by image_io (DejaVu Sans).
#include "render/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/text.hpp"
#include "render/image_io.hpp"

namespace upanel::render {
namespace {

// Overlay sizes at 720 px image height [pixels]; smaller images scale down, but not below
// kMinScale: labels of 7 px capitals (DejaVu Sans at 10 px) are the smallest that stay legible.
constexpr double kMinScale = 0.6;
constexpr double kTitleCap = 16.0;
constexpr double kTextCap = 12.0;
constexpr double kMargin = 18.0;
constexpr double kBarWidth = 20.0;
constexpr double kStripWidth = 150.0;
// Superscripts: size and lift relative to the capital height of the text they follow.
constexpr double kSuperscriptSize = 0.7;
constexpr double kSuperscriptLift = 0.55;
// Opacity of the backdrop behind text and bars: keeps labels readable over geometry.
constexpr double kBackdropOpacity = 0.85;

double scale_of(int height) { return std::max(kMinScale, height / 720.0); }

void blend_rect(Image& img, int x0, int y0, int x1, int y1, const Rgb& c, double opacity) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width);
  y1 = std::min(y1, img.height);
  const int keep = static_cast<int>(std::lround(256 * (1.0 - opacity)));
  int add[3];
  for (int k = 0; k < 3; ++k) add[k] = (256 - keep) * c[static_cast<std::size_t>(k)];
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = img.at(x, y);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((keep * p[k] + add[k] + 128) >> 8);
    }
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, const Rgb& c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width);
  y1 = std::min(y1, img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
}

/// Splits "m^2/s" into runs of normal and raised text.
struct Run {
  std::string text;
  bool raised = false;
};
std::vector<Run> runs_of(const std::string& text) {
  std::vector<Run> runs(1);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '^' && i + 1 < text.size()) {
      runs.push_back(Run{std::string(1, text[i + 1]), true});
      runs.push_back(Run{});
      ++i;
    } else {
      runs.back().text += text[i];
    }
  }
  return runs;
}

int label_width(const std::string& text, double cap, FontWeight weight) {
  int w = 0;
  for (const Run& r : runs_of(text))
    if (!r.text.empty()) w += text_extent(r.text, r.raised ? cap * kSuperscriptSize : cap, weight).width;
  return w;
}

void draw_label(Image& img, const std::string& text, int x, int baseline, double cap, const Rgb& ink,
                FontWeight weight) {
  for (const Run& r : runs_of(text)) {
    if (r.text.empty()) continue;
    const double c = r.raised ? cap * kSuperscriptSize : cap;
    const int y = r.raised ? baseline - static_cast<int>(std::lround(kSuperscriptLift * cap)) : baseline;
    draw_text(img, r.text, x, y, c, ink, weight);
    x += text_extent(r.text, c, weight).width;
  }
}

/// A number's hyphens as minus signs (U+2212), as set in print: the hyphen of a real typeface
/// is a short dash that reads as a stray mark beside a digit.
std::string with_minus_signs(const std::string& number) {
  std::string out;
  for (char c : number) out += c == '-' ? std::string("\u2212") : std::string(1, c);
  return out;
}

double nice_step(double rough) {
  const double p = std::pow(10.0, std::floor(std::log10(rough)));
  const double f = rough / p;
  return (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * p;
}

}  // namespace

std::vector<double> nice_ticks(const FieldRange& range) {
  std::vector<double> ticks;
  const double width = range.max - range.min;
  if (!(width > 0.0) || !std::isfinite(width)) return ticks;
  const double step = nice_step(width / 4.0);
  for (double v = std::ceil(range.min / step) * step; v < range.max && ticks.size() < 8; v += step) {
    const double snapped = std::abs(v) < 1e-9 * step ? 0.0 : v;
    if (snapped > range.min) ticks.push_back(snapped);
  }
  return ticks;
}

std::string format_tick(double value, const FieldRange& range) {
  const double width = range.max - range.min;
  const double magnitude = std::max(std::abs(range.min), std::abs(range.max));
  char buffer[64];
  if (magnitude >= 1e5 || (magnitude > 0.0 && magnitude < 1e-3)) {
    std::snprintf(buffer, sizeof(buffer), "%.3g", value);
    return buffer;
  }
  // Two significant digits of the tick spacing.
  const double spacing = width > 0.0 ? nice_step(width / 4.0) : std::max(magnitude, 1.0);
  const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(spacing))), 0, 6);
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string s = buffer;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // no "-0.00"
  return s;
}

std::string format_extreme(const std::string& word, double value) { return word + " " + format_sig(value, 3); }

int colour_bar_strip_width(int width, int height) {
  return std::min(width / 3, static_cast<int>(std::lround(kStripWidth * scale_of(height))));
}

namespace {

/// Sizes of the overlay on an image `height` pixels tall [pixels].
struct Metrics {
  explicit Metrics(int height)
      : s(scale_of(height)),
        margin(static_cast<int>(std::lround(kMargin * s))),
        title_cap(kTitleCap * s),
        text_cap(kTextCap * s),
        pad(std::max(2, static_cast<int>(std::lround(6 * s)))),
        title_step(static_cast<int>(std::lround(title_cap * 1.75))),
        line_step(static_cast<int>(std::lround(text_cap * 1.8))),
        bar_w(std::max(6, static_cast<int>(std::lround(kBarWidth * s)))),
        tick_len(std::max(3, static_cast<int>(std::lround(6 * s)))) {}
  double s;
  int margin;
  double title_cap;
  double text_cap;
  int pad;
  int title_step;
  int line_step;
  int bar_w;
  int tick_len;
};

struct Tick {
  double value;
  std::string text;
};

/// Where one bar goes and what it says.
struct BarLayout {
  FieldRange range;  ///< widened
  std::vector<Tick> ticks;
  std::string low_text;   ///< the extreme at a pointed low end, or ""
  std::string high_text;  ///< the extreme at a pointed high end, or ""
  int left = 0;           ///< of the title, the bar and the labels
  int top = 0;            ///< of the title
  int bar_top = 0;
  int bar_h = 0;
  PixelBox box;  ///< the backdrop: everything of this bar lies inside
};

/// The bars stacked down the right edge of a width×height image, each block right-aligned:
/// name, unit, then the bar with its labels.
std::vector<BarLayout> layout_bars(int width, int height, const std::vector<ColourBar>& bars) {
  std::vector<BarLayout> layout;
  if (bars.empty()) return layout;
  const Metrics m(height);
  const int n = static_cast<int>(bars.size());
  int header_total = 0;
  for (const ColourBar& bar : bars)
    header_total +=
        m.title_step + (bar.unit.empty() ? 0 : m.line_step) + static_cast<int>(std::lround(0.6 * m.text_cap));
  // Room below each bar for half a label, and a margin between blocks.
  const int fixed = 2 * m.margin + header_total + n * static_cast<int>(m.text_cap) + (n - 1) * 2 * m.margin;
  const int bar_h = std::max(20, std::min(static_cast<int>(0.45 * height), (height - fixed) / n));
  int top = m.margin;
  for (const ColourBar& bar : bars) {
    BarLayout b;
    b.range = bar.range.widened();
    const FieldRange& range = b.range;
    b.ticks = {{range.min, with_minus_signs(format_tick(range.min, range))},
               {range.max, with_minus_signs(format_tick(range.max, range))}};
    // Round values between the ends, unless a label would touch an end label.
    const double min_gap = (2.0 * m.text_cap + 2.0) / (0.8 * bar_h) * (range.max - range.min);
    for (double v : nice_ticks(range))
      if (v - range.min > min_gap && range.max - v > min_gap)
        b.ticks.push_back({v, with_minus_signs(format_tick(v, range))});
    // A pointed end carries the extreme beyond it at its tip.
    if (bar.extends_low && std::isfinite(bar.lowest)) b.low_text = with_minus_signs(format_extreme("min", bar.lowest));
    if (bar.extends_high && std::isfinite(bar.highest))
      b.high_text = with_minus_signs(format_extreme("max", bar.highest));
    int labels_w = std::max(label_width(b.low_text, m.text_cap, FontWeight::Regular),
                            label_width(b.high_text, m.text_cap, FontWeight::Regular));
    for (const Tick& t : b.ticks) labels_w = std::max(labels_w, label_width(t.text, m.text_cap, FontWeight::Regular));
    const int unit_w = bar.unit.empty() ? 0 : label_width("[" + bar.unit + "]", m.text_cap, FontWeight::Regular);
    const int header_w = std::max(label_width(bar.name, m.title_cap, FontWeight::Bold), unit_w);
    const int block_w = std::max(header_w, m.bar_w + m.tick_len + m.pad + labels_w);
    const int right = width - m.margin;
    b.left = right - block_w;
    b.top = top;
    // Half a label of room above the bar: the top end label is centred on its edge.
    b.bar_top =
        top + m.title_step + (bar.unit.empty() ? 0 : m.line_step) + static_cast<int>(std::lround(0.6 * m.text_cap));
    b.bar_h = bar_h;
    b.box = PixelBox{b.left - m.pad, top - m.pad, right + m.pad, b.bar_top + bar_h + static_cast<int>(m.text_cap)};
    layout.push_back(std::move(b));
    top = layout.back().bar_top + bar_h + static_cast<int>(m.text_cap) + 2 * m.margin;
  }
  return layout;
}

}  // namespace

std::vector<PixelBox> colour_bar_boxes(int width, int height, const std::vector<ColourBar>& bars) {
  std::vector<PixelBox> boxes;
  for (const BarLayout& b : layout_bars(width, height, bars)) boxes.push_back(b.box);
  return boxes;
}

int scene_width(int width, int height, const std::vector<ColourBar>& bars) {
  if (bars.empty()) return width;
  int x = width - colour_bar_strip_width(width, height);
  for (const PixelBox& box : colour_bar_boxes(width, height, bars)) x = std::min(x, box.x0);
  return std::max(0, x);
}

void draw_overlay(Image& image, const std::vector<ColourBar>& bars, const FrameAnnotation& annotation,
                  bool dark_background) {
  if (image.empty()) return;
  const Metrics m(image.height);
  const Rgb ink = dark_background ? Rgb{232, 232, 236} : Rgb{28, 28, 32};
  const Rgb paper = dark_background ? Rgb{24, 26, 31} : Rgb{255, 255, 255};
  constexpr FontWeight bold = FontWeight::Bold;
  constexpr FontWeight regular = FontWeight::Regular;
  const double title_cap = m.title_cap;
  const double text_cap = m.text_cap;
  const int margin = m.margin;
  const int pad = m.pad;

  // Annotation, top left.
  if (!annotation.title.empty() || !annotation.lines.empty()) {
    int width = 0;
    int height = 0;
    if (!annotation.title.empty()) {
      width = label_width(annotation.title, title_cap, bold);
      height += m.title_step;
    }
    for (const std::string& line : annotation.lines) {
      width = std::max(width, label_width(line, text_cap, regular));
      height += m.line_step;
    }
    blend_rect(image, margin - pad, margin - pad, margin + width + pad, margin + height - m.line_step / 3, paper,
               kBackdropOpacity);
    int y = margin;
    if (!annotation.title.empty()) {
      draw_label(image, annotation.title, margin, y + static_cast<int>(std::lround(title_cap)), title_cap, ink, bold);
      y += m.title_step;
    }
    for (const std::string& line : annotation.lines) {
      draw_label(image, line, margin, y + static_cast<int>(std::lround(text_cap)), text_cap, ink, regular);
      y += m.line_step;
    }
  }

  // Colour bars, stacked down the right edge.
  const std::vector<BarLayout> layout = layout_bars(image.width, image.height, bars);
  for (std::size_t k = 0; k < layout.size(); ++k) {
    const ColourBar& bar = bars[k];
    const BarLayout& b = layout[k];
    const FieldRange& range = b.range;
    const int left = b.left;
    const int bar_top = b.bar_top;
    const int bar_h = b.bar_h;
    const int bar_w = m.bar_w;
    blend_rect(image, b.box.x0, b.box.y0, b.box.x1, b.box.y1, paper, kBackdropOpacity);
    int y = b.top;
    draw_label(image, bar.name, left, y + static_cast<int>(std::lround(title_cap)), title_cap, ink, bold);
    y += m.title_step;
    if (!bar.unit.empty())
      draw_label(image, "[" + bar.unit + "]", left, y + static_cast<int>(std::lround(text_cap)), text_cap, ink,
                 regular);
    // Gradient between the end caps; a clipped end is a triangle in the end colour.
    const int cap_h = std::min(bar_h / 6, bar_w);
    const int g_top = bar_top + (bar.extends_high ? cap_h : 0);
    const int g_bottom = bar_top + bar_h - (bar.extends_low ? cap_h : 0);
    const int g_h = std::max(1, g_bottom - g_top);
    const auto rgb_of = [&](double t) {
      const Eigen::Vector3f c = map_colour(bar.colour_map, t);
      return Rgb{static_cast<std::uint8_t>(std::lround(255 * c.x())),
                 static_cast<std::uint8_t>(std::lround(255 * c.y())),
                 static_cast<std::uint8_t>(std::lround(255 * c.z()))};
    };
    for (int row = 0; row < g_h; ++row) {
      const double v = range.max - (row + 0.5) / g_h * (range.max - range.min);
      fill_rect(image, left, g_top + row, left + bar_w, g_top + row + 1, rgb_of(colour_position(v, range, bar.centre)));
    }
    const auto cap = [&](int base_y, int tip_y, const Rgb& rgb) {
      const int rows = std::abs(tip_y - base_y);
      const int dir = tip_y < base_y ? -1 : 1;
      for (int i = 0; i <= rows; ++i) {
        const double half = 0.5 * bar_w * (1.0 - static_cast<double>(i) / std::max(1, rows));
        const int row_y = base_y + dir * i;
        const int x0 = left + static_cast<int>(std::lround(0.5 * bar_w - half));
        const int x1 = left + static_cast<int>(std::lround(0.5 * bar_w + half));
        fill_rect(image, x0 - 1, row_y, x1 + 1, row_y + 1, ink);
        fill_rect(image, x0, row_y, x1, row_y + 1, rgb);
      }
    };
    if (bar.extends_high) cap(g_top - 1, bar_top, rgb_of(1.0));
    if (bar.extends_low) cap(g_bottom, bar_top + bar_h, rgb_of(0.0));
    if (!bar.extends_high) fill_rect(image, left - 1, g_top - 1, left + bar_w + 1, g_top, ink);
    if (!bar.extends_low) fill_rect(image, left - 1, g_bottom, left + bar_w + 1, g_bottom + 1, ink);
    fill_rect(image, left - 1, g_top - 1, left, g_bottom + 1, ink);
    fill_rect(image, left + bar_w, g_top - 1, left + bar_w + 1, g_bottom + 1, ink);
    for (const Tick& t : b.ticks) {
      const int yy = g_bottom - static_cast<int>(std::lround(g_h * range.normalise(t.value)));
      fill_rect(image, left + bar_w, std::max(g_top - 1, yy - 1), left + bar_w + m.tick_len,
                std::min(g_bottom + 1, yy + 1), ink);
      draw_label(image, t.text, left + bar_w + m.tick_len + pad, yy + static_cast<int>(std::lround(text_cap / 2)),
                 text_cap, ink, regular);
    }
    const int text_x = left + bar_w + m.tick_len + pad;
    const int half_cap = static_cast<int>(std::lround(text_cap / 2));
    if (!b.high_text.empty()) draw_label(image, b.high_text, text_x, bar_top + half_cap, text_cap, ink, regular);
    if (!b.low_text.empty()) draw_label(image, b.low_text, text_x, bar_top + bar_h + half_cap, text_cap, ink, regular);
  }
}

}  // namespace upanel::render
