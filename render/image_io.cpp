// OpenCV behind the Image type: PNG decoding/encoding, and text in DejaVu Sans through FreeType.
#include "render/image_io.hpp"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/freetype.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "common/file_io.hpp"
#include "common/limits.hpp"
#include "render/errors.hpp"

namespace upanel::render {
namespace {

// DejaVu Sans's capital height per em (OS/2 sCapHeight 1493 of 2048 units), to turn a
// requested capital height into the font's pixel size.
constexpr double kCapHeightPerEm = 1493.0 / 2048.0;
constexpr const char* kFontPackage = "fonts-dejavu-core";

/// A cv::Mat header over the image's RGB bytes (no copy).
cv::Mat wrap(Image& image) { return cv::Mat(image.height, image.width, CV_8UC3, image.pixels.data()); }

cv::Ptr<cv::freetype::FreeType2> load_font(const std::string& path) {
  const auto failure = [&](const std::string& why) {
    return RenderError("frame text: cannot load the font '" + path + "': " + why + "; install the Debian package " +
                       kFontPackage + " (DejaVu Sans)");
  };
  if (const std::string why = input_file_problem(path); !why.empty()) throw failure(why);
  try {
    cv::Ptr<cv::freetype::FreeType2> font = cv::freetype::createFreeType2();
    font->loadFontData(path, 0);
    return font;
  } catch (const cv::Exception&) {
    // OpenCV reports only the failed assertion, which says nothing a user could act on.
    throw failure("FreeType reads no font in it");
  }
}

/// The two faces of frame text, loaded on first use and kept for the process. A FreeType face
/// is not safe to share between threads, so every use holds the lock.
struct Fonts {
  cv::Ptr<cv::freetype::FreeType2> regular = load_font(font_file(FontWeight::Regular));
  cv::Ptr<cv::freetype::FreeType2> bold = load_font(font_file(FontWeight::Bold));
  std::mutex lock;
  /// Extents by (weight, pixel size, text): measuring shapes and hints every glyph three
  /// times, and a frame measures the same labels as the frame before.
  std::map<std::tuple<FontWeight, int, std::string>, TextExtent> extents;
};
// Enough for every label of a long animation; a bound, as labels may change every frame.
constexpr std::size_t kMaxCachedExtents = 4096;

Fonts& fonts() {
  // A throwing initialiser leaves the static uninitialised: the next call tries again.
  static Fonts loaded;
  return loaded;
}

cv::freetype::FreeType2& face(Fonts& f, FontWeight weight) { return weight == FontWeight::Bold ? *f.bold : *f.regular; }

int pixel_size(double cap_height) { return std::max(1, static_cast<int>(std::lround(cap_height / kCapHeightPerEm))); }

/// Width of the ink box of `text` [pixels] (FreeType2::getTextSize).
int ink_width(cv::freetype::FreeType2& f, const std::string& text, int size) {
  int baseline = 0;
  return f.getTextSize(text, size, -1, &baseline).width;
}

}  // namespace

Image read_image(const std::string& path) {
  if (const std::string why = input_file_problem(path); !why.empty())
    throw ImageIoError("cannot read image '" + path + "': " + why);
  // The size is checked before decoding: a 1 MB PNG can hold 20000 x 20000 pixels, 1.2 GB
  // decoded and more in the copies. A PNG's IHDR gives it in its first 24 bytes; for other
  // formats OpenCV's own pixel limit is set to ours before its first decode.
  const std::int64_t limit = max_image_pixels();
  {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[24] = {};
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (in.read(reinterpret_cast<char*>(head), sizeof head) && std::memcmp(head, kPng, 8) == 0) {
      const auto be32 = [&](int at) {
        return (std::int64_t{head[at]} << 24) | (std::int64_t{head[at + 1]} << 16) | (std::int64_t{head[at + 2]} << 8) |
               std::int64_t{head[at + 3]};
      };
      const std::int64_t width = be32(16), height = be32(20);
      if (width * height > limit)
        throw ImageIoError("cannot read image '" + path + "': " + std::to_string(width) + " x " +
                           std::to_string(height) + " pixels, above the limit of " + std::to_string(limit) +
                           " pixels (raise it with the environment variable UPANEL_MAX_IMAGE_PIXELS)");
    }
  }
  static const bool opencv_limit_set = [&] {
    return ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(limit).c_str(), 0) == 0;
  }();
  (void)opencv_limit_set;
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ImageIoError("cannot read image '" + path + "': " + e.what());
  }
  if (m.empty()) throw ImageIoError("cannot read image '" + path + "': not an image format OpenCV can decode");
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw ImageIoError("cannot read image '" + path + "': unsupported sample type");
  cv::Mat rgb;
  switch (m.channels()) {
    case 1: cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB); break;
    default: throw ImageIoError("cannot read image '" + path + "': " + std::to_string(m.channels()) + " channels");
  }
  Image image(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y) std::memcpy(image.at(0, y), rgb.ptr(y), static_cast<std::size_t>(rgb.cols) * 3);
  return image;
}

std::vector<std::uint8_t> encode_png(const Image& image, int compression) {
  if (image.empty()) throw ImageIoError("cannot encode an empty image as PNG");
  Image copy = image;
  cv::Mat bgr;
  cv::cvtColor(wrap(copy), bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, std::clamp(compression, 0, 9)};
  if (!cv::imencode(".png", bgr, bytes, params)) throw ImageIoError("PNG encoding failed");
  return bytes;
}

void write_png(const std::string& path, const Image& image, int compression) {
  const std::vector<std::uint8_t> bytes = encode_png(image, compression);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw ImageIoError("cannot write '" + tmp + "': " + std::strerror(errno));
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool closed = std::fclose(f) == 0;
  if (written != bytes.size() || !closed) {
    std::remove(tmp.c_str());
    throw ImageIoError("cannot write '" + tmp + "': " + std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw ImageIoError("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

std::string font_file(FontWeight weight) {
  return (std::filesystem::path(UPANEL_FONT_DIR) /
          (weight == FontWeight::Bold ? "DejaVuSans-Bold.ttf" : "DejaVuSans.ttf"))
      .string();
}

void require_font(const std::string& path) { (void)load_font(path); }

TextExtent text_extent(const std::string& text, double cap_height, FontWeight weight) {
  if (text.empty()) return {};
  Fonts& f = fonts();
  const std::lock_guard<std::mutex> held(f.lock);
  const int size = pixel_size(cap_height);
  auto key = std::make_tuple(weight, size, text);
  if (const auto it = f.extents.find(key); it != f.extents.end()) return it->second;
  cv::freetype::FreeType2& ft = face(f, weight);
  // getTextSize measures ink, not the pen's advance; between two capitals the difference of
  // the two ink boxes is exactly the advance, as pens move in whole pixels.
  const int advance = ink_width(ft, "H" + text + "H", size) - ink_width(ft, "HH", size);
  int descent = 0;
  const cv::Size box = ft.getTextSize(text, size, -1, &descent);
  const TextExtent extent{advance, box.height - 1, descent};
  if (f.extents.size() >= kMaxCachedExtents) f.extents.clear();
  f.extents.emplace(std::move(key), extent);
  return extent;
}

void draw_text(Image& image, const std::string& text, int x, int baseline_y, double cap_height, const Rgb& colour,
               FontWeight weight) {
  if (image.empty() || text.empty()) return;
  Fonts& f = fonts();
  const std::lock_guard<std::mutex> held(f.lock);
  cv::Mat m = wrap(image);
  // Filled (thickness -1), anti-aliased glyph bitmaps; the origin is the baseline's start.
  face(f, weight).putText(m, text, cv::Point(x, baseline_y), pixel_size(cap_height),
                          cv::Scalar(colour[0], colour[1], colour[2]), -1, cv::LINE_AA, true);
}

}  // namespace upanel::render
