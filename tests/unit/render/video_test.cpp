// MP4s without GL: the index in front of the media data (faststart), packets copied untouched,
// what a failed rewrite leaves behind, and the box walk that checks it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "render/errors.hpp"
#include "render/mp4_faststart.hpp"
#include "render/video_writer.hpp"

namespace upanel::render {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 96;
constexpr int kHeight = 64;
constexpr int kFrames = 12;
constexpr double kFps = 6.0;

fs::path scratch_dir(const std::string& name) {
  const fs::path p = fs::path(UPANEL_BINARY_DIR) / "tests" / "unit" / "render" / "scratch" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<char> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A square moving across a gradient: every frame differs, so each is a packet of its own.
Image frame(int k) {
  Image image(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      std::uint8_t* p = image.at(x, y);
      const bool square = x >= 4 * k && x < 4 * k + 16 && y >= 20 && y < 36;
      p[0] = square ? 230 : static_cast<std::uint8_t>(2 * x);
      p[1] = square ? 40 : static_cast<std::uint8_t>(3 * y);
      p[2] = square ? 40 : 128;
    }
  return image;
}

std::string write_video(const fs::path& path, bool faststart) {
  VideoWriter writer(path.string(), kWidth, kHeight, kFps, /*allow_h264=*/true, faststart);
  for (int k = 0; k < kFrames; ++k) writer.write(frame(k));
  const VideoInfo info = writer.close();
  EXPECT_EQ(info.codec, "h264") << "Debian's OpenCV/FFmpeg has libx264";
  return info.path;
}

std::vector<std::string> box_types(const fs::path& path) {
  std::vector<std::string> types;
  for (const Mp4Box& b : mp4_top_level_boxes(path.string())) types.push_back(b.type);
  return types;
}

std::ptrdiff_t position(const std::vector<std::string>& types, const std::string& type) {
  const auto it = std::find(types.begin(), types.end(), type);
  return it == types.end() ? -1 : it - types.begin();
}

/// The payload of the file's mdat box (the coded frames).
std::vector<char> media_data(const fs::path& path) {
  const std::vector<char> bytes = bytes_of(path);
  for (const Mp4Box& b : mp4_top_level_boxes(path.string()))
    if (b.type == "mdat") {
      // A 32-bit size of 1 means a 64-bit size follows the type.
      const auto byte = [&](std::uint64_t i) { return static_cast<unsigned char>(bytes[i]); };
      const bool large =
          byte(b.offset) == 0 && byte(b.offset + 1) == 0 && byte(b.offset + 2) == 0 && byte(b.offset + 3) == 1;
      const std::size_t header = large ? 16 : 8;
      return {bytes.begin() + static_cast<std::ptrdiff_t>(b.offset + header),
              bytes.begin() + static_cast<std::ptrdiff_t>(b.offset + b.size)};
    }
  ADD_FAILURE() << path << " has no mdat box";
  return {};
}

TEST(Mp4Faststart, IndexMovesInFrontAndThePacketsStayTheSame) {
  const fs::path dir = scratch_dir("faststart");
  const fs::path original = write_video(dir / "original.mp4", /*faststart=*/false);
  const std::vector<std::string> before = box_types(original);
  ASSERT_GE(position(before, "moov"), 0);
  ASSERT_GE(position(before, "mdat"), 0);
  EXPECT_GT(position(before, "moov"), position(before, "mdat")) << "OpenCV writes the index last";
  EXPECT_FALSE(mp4_index_in_front(original.string()));

  const fs::path moved = dir / "moved.mp4";
  fs::copy_file(original, moved);
  move_mp4_index_to_front(moved.string());
  const std::vector<std::string> after = box_types(moved);
  EXPECT_LT(position(after, "moov"), position(after, "mdat")) << "index in front";
  EXPECT_TRUE(mp4_index_in_front(moved.string()));
  EXPECT_EQ(std::count(after.begin(), after.end(), "mdat"), 1);
  EXPECT_FALSE(fs::exists(dir / "moved.faststart.partial.mp4")) << "no temporary file is left";
  EXPECT_TRUE(media_data(original) == media_data(moved)) << "the coded frames are copied byte for byte";

  const DecodedVideo a = read_video(original.string());
  const DecodedVideo b = read_video(moved.string());
  ASSERT_EQ(a.frames.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(b.frames.size(), a.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) EXPECT_TRUE(a.frames[i] == b.frames[i]) << "frame " << i;
  EXPECT_EQ(b.fourcc, "avc1");
  EXPECT_DOUBLE_EQ(b.fps, a.fps);
  EXPECT_DOUBLE_EQ(b.fps, kFps);
  EXPECT_DOUBLE_EQ(b.declared_frames, a.declared_frames) << "same duration";
  EXPECT_DOUBLE_EQ(b.declared_frames, kFrames);

  // Moving an index that is already in front changes nothing a player sees.
  move_mp4_index_to_front(moved.string());
  EXPECT_TRUE(mp4_index_in_front(moved.string()));
  EXPECT_TRUE(media_data(original) == media_data(moved));
}

TEST(Mp4Faststart, VideoWriterPutsTheIndexInFrontAndTheRemuxIsDeterministic) {
  const fs::path dir = scratch_dir("writer");
  const std::string written = write_video(dir / "written.mp4", /*faststart=*/true);
  EXPECT_TRUE(mp4_index_in_front(written));
  EXPECT_FALSE(fs::exists(dir / "written.partial.mp4"));
  EXPECT_FALSE(fs::exists(dir / "written.faststart.partial.mp4"));
  EXPECT_EQ(read_video(written).frames.size(), static_cast<std::size_t>(kFrames));

  // The same file remuxed twice gives the same bytes. (Two encodes of the same frames need
  // not: at some frame sizes OpenCV 4.6's writer lets uninitialised memory reach x264;
  // docs/rendering.md, Determinism.)
  const fs::path original = write_video(dir / "original.mp4", /*faststart=*/false);
  fs::copy_file(original, dir / "a.mp4");
  fs::copy_file(original, dir / "b.mp4");
  move_mp4_index_to_front((dir / "a.mp4").string());
  move_mp4_index_to_front((dir / "b.mp4").string());
  EXPECT_TRUE(bytes_of(dir / "a.mp4") == bytes_of(dir / "b.mp4"));
  EXPECT_EQ(fs::file_size(dir / "a.mp4"), fs::file_size(original)) << "the boxes are reordered, not grown";
}

TEST(Mp4Faststart, AFailedRewriteKeepsTheFileAndNamesIt) {
  const fs::path dir = scratch_dir("failure");
  const fs::path broken = dir / "broken.mp4";
  std::ofstream(broken, std::ios::binary) << std::string(64, '\0') << "not a video";
  const std::vector<char> before = bytes_of(broken);
  try {
    move_mp4_index_to_front(broken.string());
    ADD_FAILURE() << "a file that is no MP4 cannot be rewritten";
  } catch (const ImageIoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(broken.string()), std::string::npos) << what;
    EXPECT_NE(what.find("faststart"), std::string::npos) << what;
    EXPECT_NE(what.find("left as written"), std::string::npos) << what;
  }
  EXPECT_TRUE(bytes_of(broken) == before) << "the file is left as it was";
  EXPECT_FALSE(fs::exists(dir / "broken.faststart.partial.mp4"));
  EXPECT_THROW(move_mp4_index_to_front((dir / "missing.mp4").string()), ImageIoError);
}

TEST(Mp4Faststart, BoxWalkRefusesCutFiles) {
  const fs::path dir = scratch_dir("boxes");
  const std::string video = write_video(dir / "whole.mp4", /*faststart=*/true);
  const std::vector<char> bytes = bytes_of(video);
  const fs::path cut = dir / "cut.mp4";
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  EXPECT_THROW((void)mp4_top_level_boxes(cut.string()), ImageIoError);
  EXPECT_THROW((void)mp4_top_level_boxes((dir / "missing.mp4").string()), ImageIoError);
  std::uint64_t end = 0;
  for (const Mp4Box& b : mp4_top_level_boxes(video)) {
    EXPECT_EQ(b.offset, end);
    end += b.size;
  }
  EXPECT_EQ(end, bytes.size()) << "the boxes tile the file";
}

}  // namespace
}  // namespace upanel::render
