// The resource limits of upanel: how large an input file, a mesh, a run or an image may be
// before upanel refuses it rather than take the machine's memory or disk. Each has a default
// and an environment variable a user raises it with (docs/errors.md, "Resource limits").
#pragma once

#include <cstdint>
#include <string>

namespace upanel {

/// The largest input file upanel reads [bytes]: 1 GB, or UPANEL_MAX_INPUT_MB megabytes. A
/// case file or mesh larger than this is a mistake (a log or a core dump given by accident),
/// and reading it whole would take the memory first.
[[nodiscard]] std::uintmax_t max_input_bytes();

/// The most panels a mesh may have, imported, generated or remeshed: 2 000 000, or
/// UPANEL_MAX_PANELS. Remeshing checks its estimate (area over the target triangle's) before
/// it starts, so a tiny edge length is refused at once instead of growing without bound.
[[nodiscard]] std::int64_t max_panels();

/// The memory a run may plan for [bytes]: the machine's physical memory, or UPANEL_MAX_MEMORY_MB
/// megabytes. A run whose estimate (solver/run_estimate.hpp) exceeds it is refused before it starts.
[[nodiscard]] double memory_budget_bytes();

/// The most pixels an image upanel reads may have (upanel diff, frames in a report):
/// 67 108 864 (8192 x 8192), or UPANEL_MAX_IMAGE_PIXELS. The header is read first: a small
/// compressed file can decode to gigabytes.
[[nodiscard]] std::int64_t max_image_pixels();

/// "about 12.8 GB" style text of a byte count, for the limit messages.
[[nodiscard]] std::string describe_bytes(double bytes);

}  // namespace upanel
