// Pixel statistics of two images and the amplified difference picture.
#include "render/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace upanel::render {

std::string DiffResult::summary() const {
  char buffer[512];
  char rms_limit[32] = "any";
  if (tolerance.max_rms >= 0.0) std::snprintf(rms_limit, sizeof(rms_limit), "%.4f", tolerance.max_rms);
  if (!same_size) {
    std::snprintf(buffer, sizeof(buffer), "sizes differ");
    return buffer;
  }
  std::snprintf(buffer, sizeof(buffer),
                "%dx%d: %lld pixels (%.4f%%) differ by more than %d levels (allowed %.4f%%), largest difference %d, "
                "RMS %.4f levels (allowed %s) -> %s",
                width, height, differing_pixels, 100.0 * differing_fraction, tolerance.threshold,
                100.0 * tolerance.max_fraction, max_difference, rms, rms_limit, differ ? "DIFFERENT" : "same");
  return buffer;
}

DiffResult compare_images(const Image& a, const Image& b, const DiffTolerance& tolerance) {
  DiffResult r;
  r.tolerance = tolerance;
  r.width = a.width;
  r.height = a.height;
  r.same_size = a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size();
  if (!r.same_size) {
    r.differ = true;
    return r;
  }
  double sum_sq = 0.0;
  const std::size_t n = a.pixels.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(static_cast<int>(a.pixels[3 * i + c]) - static_cast<int>(b.pixels[3 * i + c]));
      worst = std::max(worst, d);
      sum_sq += static_cast<double>(d) * d;
    }
    r.max_difference = std::max(r.max_difference, worst);
    if (worst > tolerance.threshold) ++r.differing_pixels;
  }
  r.rms = n > 0 ? std::sqrt(sum_sq / (3.0 * static_cast<double>(n))) : 0.0;
  r.differing_fraction = n > 0 ? static_cast<double>(r.differing_pixels) / static_cast<double>(n) : 0.0;
  r.differ = r.differing_fraction > tolerance.max_fraction || (tolerance.max_rms >= 0.0 && r.rms > tolerance.max_rms);
  return r;
}

Image difference_image(const Image& a, const Image& b, int threshold, double gain) {
  const int w = std::min(a.width, b.width);
  const int h = std::min(a.height, b.height);
  Image out(std::max(w, 0), std::max(h, 0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* pa = a.at(x, y);
      const std::uint8_t* pb = b.at(x, y);
      std::uint8_t* po = out.at(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(static_cast<int>(pa[c]) - static_cast<int>(pb[c])));
      const int grey = (pa[0] * 3 + pa[1] * 6 + pa[2]) / 10;
      const auto dim = static_cast<std::uint8_t>(40 + grey / 5);
      if (worst == 0) {
        po[0] = po[1] = po[2] = dim;
      } else if (worst > threshold) {
        po[0] = 255;
        po[1] = 0;
        po[2] = 255;
      } else {
        po[0] = static_cast<std::uint8_t>(std::min(255.0, 96.0 + gain * worst));
        po[1] = po[2] = static_cast<std::uint8_t>(dim / 2);
      }
    }
  }
  return out;
}

}  // namespace upanel::render
