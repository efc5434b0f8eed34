// OpenCV VideoWriter/VideoCapture (FFmpeg back end) behind the Image type.
#include "render/video_writer.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "render/errors.hpp"
#include "render/mp4_faststart.hpp"

namespace upanel::render {
namespace {

constexpr int kMinSize = 16;
constexpr double kMaxFps = 240.0;
// MJPEG quality of the fallback (0–100): large files, but no visible blocking on flat colours.
constexpr double kMjpegQuality = 92.0;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string stem_of(const std::string& path) { return path.substr(0, path.size() - 4); }

}  // namespace

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  std::string temporary;
  int width = 0;
  int height = 0;
  bool faststart = true;
  bool closed = false;
  VideoInfo info;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : VideoWriter(path, width, height, fps, true) {}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, bool allow_h264, bool faststart)
    : impl_(std::make_unique<Impl>()) {
  if (!ends_with(path, ".mp4")) throw RenderOptionError("video: path '" + path + "' must end in .mp4");
  if (width < kMinSize || height < kMinSize || width % 2 != 0 || height % 2 != 0)
    throw RenderOptionError("video: size " + std::to_string(width) + "x" + std::to_string(height) +
                            " must be even in both directions and at least 16x16 (H.264 yuv420p)");
  if (!(fps > 0.0 && fps <= kMaxFps))
    throw RenderOptionError("video: fps " + std::to_string(fps) + " is outside (0, 240]");
  Impl& im = *impl_;
  im.width = width;
  im.height = height;
  im.faststart = faststart;
  const std::string stem = stem_of(path);
  if (allow_h264) {
    im.temporary = stem + ".partial.mp4";
    // 'avc1' is the MP4 tag for H.264 that Debian's FFmpeg back end accepts without
    // complaint; 'H264'/'X264' work too but print a tag fallback notice first.
    if (im.writer.open(im.temporary, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                       cv::Size(width, height), true)) {
      im.info = VideoInfo{path, "h264", "", 0};
      return;
    }
    std::error_code ec;
    std::filesystem::remove(im.temporary, ec);
  }
  const std::string avi = stem + ".avi";
  im.temporary = stem + ".partial.avi";
  if (!im.writer.open(im.temporary, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                      cv::Size(width, height), true) &&
      !im.writer.open(im.temporary, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                      cv::Size(width, height), true))
    throw ImageIoError("video: no encoder could open '" + path + "' (H.264) or '" + avi + "' (MJPEG)");
  im.writer.set(cv::VIDEOWRITER_PROP_QUALITY, kMjpegQuality);
  im.info = VideoInfo{avi, "mjpeg",
                      "no H.264 encoder in this OpenCV/FFmpeg build: wrote MJPEG '" + avi +
                          "' instead (install libavcodec with libx264 for MP4)",
                      0};
}

VideoWriter::~VideoWriter() {
  if (!impl_ || impl_->closed) return;
  // Not closed: an error happened on the way; leave no partial file behind.
  impl_->writer.release();
  std::error_code ec;
  std::filesystem::remove(impl_->temporary, ec);
}

void VideoWriter::write(const Image& frame) {
  Impl& im = *impl_;
  if (im.closed) throw RenderOptionError("video: write after close");
  if (frame.width != im.width || frame.height != im.height)
    throw RenderOptionError("video: frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                            " in a video of " + std::to_string(im.width) + "x" + std::to_string(im.height));
  cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<std::uint8_t*>(frame.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  im.writer.write(bgr);
  ++im.info.frames;
}

VideoInfo VideoWriter::close() {
  Impl& im = *impl_;
  if (im.closed) return im.info;
  im.writer.release();
  im.closed = true;
  std::error_code ec;
  std::filesystem::rename(im.temporary, im.info.path, ec);
  if (ec) {
    std::filesystem::remove(im.temporary, ec);
    throw ImageIoError("video: cannot rename '" + im.temporary + "' to '" + im.info.path + "': " + ec.message());
  }
  // OpenCV 4.6 passes no muxer options to FFmpeg, so its MP4 ends with the index; a second
  // pass copies the packets behind a leading index.
  if (im.faststart && im.info.codec == "h264") move_mp4_index_to_front(im.info.path);
  return im.info;
}

const VideoInfo& VideoWriter::info() const { return impl_->info; }

DecodedVideo read_video(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ImageIoError("cannot read video '" + path + "': no such file");
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw ImageIoError("cannot read video '" + path + "': no decoder opens it");
  DecodedVideo video;
  const int code = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  for (int i = 0; i < 4; ++i) video.fourcc += static_cast<char>((code >> (8 * i)) & 0xff);
  video.fps = capture.get(cv::CAP_PROP_FPS);
  video.declared_frames = capture.get(cv::CAP_PROP_FRAME_COUNT);
  cv::Mat bgr;
  while (capture.read(bgr)) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    Image image(rgb.cols, rgb.rows);
    for (int y = 0; y < rgb.rows; ++y) std::memcpy(image.at(0, y), rgb.ptr(y), static_cast<std::size_t>(rgb.cols) * 3);
    video.frames.push_back(std::move(image));
  }
  return video;
}

}  // namespace upanel::render
