// libavformat remuxing behind a std-only interface (the only FFmpeg file of render/).
#include "render/mp4_faststart.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
}

#include "render/errors.hpp"

namespace upanel::render {
namespace {

namespace fs = std::filesystem;

// ISO/IEC 14496-12 §4.2: a box starts with a 32-bit size and a 4-character type; size 1 means
// a 64-bit size follows, size 0 that the box runs to the end of the file.
constexpr std::uint64_t kBoxHeader = 8;
constexpr std::uint64_t kLargeBoxHeader = 16;

std::string av_reason(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct InputClose {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct OutputClose {
  void operator()(AVFormatContext* c) const {
    if (c->pb && !(c->oformat->flags & AVFMT_NOFILE)) avio_closep(&c->pb);
    avformat_free_context(c);
  }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct DictFree {
  void operator()(AVDictionary* d) const { av_dict_free(&d); }
};

/// Thrown inside remux with the step and libavformat's reason; the caller adds the paths.
struct RemuxFailure {
  std::string what;
};

void check(int code, const char* step) {
  if (code < 0) throw RemuxFailure{std::string(step) + ": " + av_reason(code)};
}

/// Copies every audio and video packet of `from` into a new MP4 `to`, index in front.
void remux(const std::string& from, const std::string& to) {
  AVFormatContext* raw_in = nullptr;
  check(avformat_open_input(&raw_in, from.c_str(), nullptr, nullptr), "opening it");
  const std::unique_ptr<AVFormatContext, InputClose> in(raw_in);
  check(avformat_find_stream_info(in.get(), nullptr), "reading its streams");

  AVFormatContext* raw_out = nullptr;
  check(avformat_alloc_output_context2(&raw_out, nullptr, "mp4", to.c_str()), "creating the MP4 muxer");
  const std::unique_ptr<AVFormatContext, OutputClose> out(raw_out);
  std::vector<int> stream_of(in->nb_streams, -1);
  for (unsigned i = 0; i < in->nb_streams; ++i) {
    const AVStream* source = in->streams[i];
    const AVMediaType type = source->codecpar->codec_type;
    if (type != AVMEDIA_TYPE_VIDEO && type != AVMEDIA_TYPE_AUDIO) continue;
    AVStream* copy = avformat_new_stream(out.get(), nullptr);
    if (!copy) throw RemuxFailure{"adding a stream: out of memory"};
    check(avcodec_parameters_copy(copy->codecpar, source->codecpar), "copying the stream parameters");
    // The muxer chooses the MP4 sample entry ('avc1' for H.264) itself.
    copy->codecpar->codec_tag = 0;
    copy->time_base = source->time_base;
    stream_of[i] = copy->index;
  }
  if (out->nb_streams == 0) throw RemuxFailure{"it holds no video stream"};
  check(avio_open(&out->pb, to.c_str(), AVIO_FLAG_WRITE), "creating the temporary file");

  AVDictionary* raw_options = nullptr;
  check(av_dict_set(&raw_options, "movflags", "+faststart", 0), "setting movflags");
  const int header = avformat_write_header(out.get(), &raw_options);
  const std::unique_ptr<AVDictionary, DictFree> unused(raw_options);
  check(header, "writing the MP4 header");
  if (av_dict_count(unused.get()) > 0) throw RemuxFailure{"this libavformat's MP4 muxer has no movflags=+faststart"};

  const std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
  if (!packet) throw RemuxFailure{"allocating a packet: out of memory"};
  int read = 0;
  while ((read = av_read_frame(in.get(), packet.get())) >= 0) {
    const int target = stream_of[static_cast<std::size_t>(packet->stream_index)];
    if (target < 0) {
      av_packet_unref(packet.get());
      continue;
    }
    av_packet_rescale_ts(packet.get(), in->streams[packet->stream_index]->time_base, out->streams[target]->time_base);
    packet->stream_index = target;
    packet->pos = -1;
    check(av_interleaved_write_frame(out.get(), packet.get()), "writing a packet");
  }
  if (read != AVERROR_EOF) check(read, "reading a packet");
  // With faststart the trailer moves the index in front: the muxer reads the file back and
  // shifts the media data behind it.
  check(av_write_trailer(out.get()), "writing the index");
}

std::uint64_t big_endian(const unsigned char* bytes, int count) {
  std::uint64_t v = 0;
  for (int i = 0; i < count; ++i) v = (v << 8) | bytes[i];
  return v;
}

}  // namespace

std::vector<Mp4Box> mp4_top_level_boxes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageIoError("cannot read MP4 '" + path + "': cannot open it");
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(path, ec);
  if (ec) throw ImageIoError("cannot read MP4 '" + path + "': " + ec.message());
  std::vector<Mp4Box> boxes;
  std::uint64_t offset = 0;
  while (offset < file_size) {
    unsigned char head[kLargeBoxHeader] = {};
    in.seekg(static_cast<std::streamoff>(offset));
    if (file_size - offset < kBoxHeader || !in.read(reinterpret_cast<char*>(head), kBoxHeader))
      throw ImageIoError("cannot read MP4 '" + path + "': a box header is cut off at byte " + std::to_string(offset));
    Mp4Box box;
    box.offset = offset;
    box.type.assign(reinterpret_cast<const char*>(head + 4), 4);
    box.size = big_endian(head, 4);
    std::uint64_t header = kBoxHeader;
    if (box.size == 1) {
      if (!in.read(reinterpret_cast<char*>(head + kBoxHeader), kLargeBoxHeader - kBoxHeader))
        throw ImageIoError("cannot read MP4 '" + path + "': the box at byte " + std::to_string(offset) + " is cut off");
      box.size = big_endian(head + kBoxHeader, 8);
      header = kLargeBoxHeader;
    } else if (box.size == 0) {
      box.size = file_size - offset;
    }
    if (box.size < header || box.size > file_size - offset)
      throw ImageIoError("cannot read MP4 '" + path + "': box '" + box.type + "' at byte " + std::to_string(offset) +
                         " claims " + std::to_string(box.size) + " bytes of the " + std::to_string(file_size - offset) +
                         " left");
    boxes.push_back(box);
    offset += box.size;
  }
  return boxes;
}

bool mp4_index_in_front(const std::string& path) {
  for (const Mp4Box& box : mp4_top_level_boxes(path)) {
    if (box.type == "moov") return true;
    if (box.type == "mdat") return false;
  }
  return false;
}

void move_mp4_index_to_front(const std::string& path) {
  const fs::path target(path);
  const std::string temporary = (target.parent_path() / (target.stem().string() + ".faststart.partial.mp4")).string();
  const auto fail = [&](const std::string& reason) {
    std::error_code ec;
    fs::remove(temporary, ec);
    return ImageIoError("video: cannot move the index of '" + path + "' in front of its media data (faststart): " +
                        reason + "; the video is left as written (it plays, but a browser loads it whole first)");
  };
  try {
    remux(path, temporary);
  } catch (const RemuxFailure& e) {
    throw fail(e.what);
  }
  // A muxer that ignored the flag would leave a file no better than the original.
  bool in_front = false;
  try {
    in_front = mp4_index_in_front(temporary);
  } catch (const ImageIoError& e) {
    throw fail(e.what());
  }
  if (!in_front) throw fail("the rewritten file still has its index at the end");
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) throw fail("cannot rename '" + temporary + "' over it: " + ec.message());
}

}  // namespace upanel::render
