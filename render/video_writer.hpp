// Animations: frames → H.264 MP4 (MJPEG AVI where no H.264 encoder exists), and decoding for checks.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace upanel::render {

/// What a VideoWriter produced.
struct VideoInfo {
  std::string path;     ///< file written (the .avi path after a fallback)
  std::string codec;    ///< "h264" or "mjpeg"
  std::string warning;  ///< "" unless the writer fell back to MJPEG; the app prints it
  int frames = 0;
};

/// Encodes equally sized RGB frames into a video. H.264 (yuv420p, MP4 container: plays in
/// Chromium and Firefox) through OpenCV's FFmpeg back end with fourcc 'avc1'; when that
/// encoder is missing, MJPEG in an AVI next to the requested path. The file is written under
/// a temporary name and renamed by close(), so an interrupted render leaves no partial video.
/// An MP4 then gets its index moved in front of the media data (move_mp4_index_to_front), so
/// a browser streams it instead of loading it whole first.
class VideoWriter {
 public:
  /// `path` must end in .mp4; width and height must be even (yuv420p) and ≥ 16; fps in
  /// (0, 240]. Throws RenderOptionError for bad arguments, ImageIoError when no encoder opens.
  VideoWriter(const std::string& path, int width, int height, double fps);
  /// Test hooks: `allow_h264 = false` goes straight to the MJPEG fallback; `faststart = false`
  /// leaves the MP4 as OpenCV wrote it (index at the end).
  VideoWriter(const std::string& path, int width, int height, double fps, bool allow_h264, bool faststart = true);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends a frame of the size given at construction. Throws RenderOptionError otherwise.
  void write(const Image& frame);
  /// Finishes the file and moves it into place, index in front. Idempotent. Throws
  /// ImageIoError; when only moving the index fails, the video stays at its path as written.
  VideoInfo close();
  [[nodiscard]] const VideoInfo& info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A decoded video: its frames as RGB images and the container's fourcc (e.g. "avc1", "MJPG").
struct DecodedVideo {
  std::vector<Image> frames;
  std::string fourcc;
  double fps = 0.0;
  /// The frame count the container declares (its duration times its frame rate), before
  /// decoding: what a player shows as the length.
  double declared_frames = 0.0;
};

/// Decodes every frame of a video file (for tests and checks). Throws ImageIoError.
[[nodiscard]] DecodedVideo read_video(const std::string& path);

}  // namespace upanel::render
