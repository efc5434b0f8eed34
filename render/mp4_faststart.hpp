// MP4s with their index in front of the media data, so a browser can play them while loading.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace upanel::render {

/// One top-level box of an MP4 (ISO base media) file.
struct Mp4Box {
  std::string type;          ///< four characters, e.g. "ftyp", "moov", "mdat"
  std::uint64_t offset = 0;  ///< [bytes] from the start of the file
  std::uint64_t size = 0;    ///< [bytes], header included
};

/// The top-level boxes of the MP4 at `path` in file order (a walk over their sizes and types).
/// Throws ImageIoError naming the path when it cannot be read or a box runs past the end.
[[nodiscard]] std::vector<Mp4Box> mp4_top_level_boxes(const std::string& path);

/// True when the file's `moov` box (the index: sample sizes, offsets, times) comes before its
/// `mdat` box (the media data). Throws as mp4_top_level_boxes.
[[nodiscard]] bool mp4_index_in_front(const std::string& path);

/// Rewrites the MP4 at `path` with its index in front of its media data (libavformat, streams
/// copied packet for packet without re-encoding, movflags=+faststart), so a browser starts
/// playing before the whole file has arrived. Writes a temporary file in the same directory
/// and renames it over `path`. Throws ImageIoError naming the path and libavformat's reason;
/// `path` is then left as it was (a playable video with its index at the end) and the
/// temporary file removed.
void move_mp4_index_to_front(const std::string& path);

}  // namespace upanel::render
