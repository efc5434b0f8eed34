// Image comparison: per-pixel threshold plus RMS, and an amplified difference image.
#pragma once

#include <string>

#include "render/image.hpp"

namespace upanel::render {

/// When two images count as the same. Differences are in 8-bit levels (0–255).
struct DiffTolerance {
  /// A pixel differs when its largest channel difference exceeds this [levels], 0–255.
  /// 0: any change counts.
  int threshold = 0;
  /// Largest fraction of pixels allowed to differ, [0, 1]. 0: none.
  double max_fraction = 0.0;
  /// Largest root-mean-square difference over all channels of all pixels [levels].
  /// Negative: not checked (only the per-pixel test applies).
  double max_rms = -1.0;
};

struct DiffResult {
  bool same_size = false;
  int width = 0;  ///< of the first image
  int height = 0;
  long long differing_pixels = 0;  ///< pixels over the threshold
  double differing_fraction = 0.0;
  int max_difference = 0;  ///< largest channel difference [levels]
  double rms = 0.0;        ///< over all channels [levels]
  bool differ = false;     ///< outside the tolerance (or sizes differ)
  /// Human-readable verdict with the figures and the tolerance.
  [[nodiscard]] std::string summary() const;
  DiffTolerance tolerance;
};

/// Compares `a` with `b` (sizes must match for a pixel comparison; otherwise differ = true).
[[nodiscard]] DiffResult compare_images(const Image& a, const Image& b, const DiffTolerance& tolerance = {});

/// A picture of the difference: `a` faded to a dim grey for context, every changed pixel
/// red with brightness gain·difference (so a 1-level change is visible), pixels over the
/// threshold in full magenta. For different sizes: the overlapping part.
[[nodiscard]] Image difference_image(const Image& a, const Image& b, int threshold = 0, double gain = 16.0);

}  // namespace upanel::render
