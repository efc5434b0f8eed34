// OSMesa rendering against baseline images, determinism, MP4/AVI animations and run directories.
//
// Baselines live in tests/data/golden/NAME.png. A missing baseline fails; UPANEL_UPDATE_GOLDEN=1
// rewrites them (review the new images before committing). On a mismatch the actual image and
// an amplified difference are written to <build>/tests/golden/failures/.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "fixtures.hpp"
#include "render/errors.hpp"
#include "render/image_diff.hpp"
#include "render/image_io.hpp"
#include "render/mp4_faststart.hpp"
#include "render/renderer.hpp"
#include "render/run_render.hpp"
#include "render/video_writer.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/vtp.hpp"

namespace upanel::render {
namespace {

namespace fs = std::filesystem;

// Same machine, same Mesa: frames are bit-identical (checked below). The tolerance only
// absorbs llvmpipe on another CPU (AVX2 vs AVX-512 code paths round interpolated colours and
// edge coverage differently): a few levels on most pixels, more on a thin rim of edge pixels.
constexpr int kGoldenThreshold = 24;          ///< levels (0–255) per channel before a pixel counts
constexpr double kGoldenMaxFraction = 0.004;  ///< 0.4 % of 320×240 = 307 pixels may exceed it
constexpr double kGoldenMaxRms = 2.0;         ///< levels over the whole image
constexpr int kGoldenWidth = 320;
constexpr int kGoldenHeight = 240;
// Consecutive animation frames of a growing wake differ visibly (mean over all channels).
constexpr double kMinFrameChange = 0.5;  ///< levels
// H.264 is lossy; a decoded frame matches the PNG on average to within this.
constexpr double kMaxCodecRms = 8.0;  ///< levels

/// The rasteriser and its thread count are pinned before the first context (docs/rendering.md);
/// softpipe or another driver would need baselines of its own.
const bool kDriverPinned = [] {
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  setenv("LP_NUM_THREADS", "2", 0);
  return true;
}();

fs::path golden_dir() { return fs::path(UPANEL_SOURCE_DIR) / "tests" / "data" / "golden"; }
fs::path failure_dir() { return fs::path(UPANEL_BINARY_DIR) / "tests" / "golden" / "failures"; }
fs::path scratch_dir(const std::string& name) {
  const fs::path p = fs::path(UPANEL_BINARY_DIR) / "tests" / "golden" / "scratch" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

Renderer& renderer() {
  static Renderer r;
  return r;
}

double mean_abs_difference(const Image& a, const Image& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return sum / static_cast<double>(a.pixels.size());
}

/// Compares with the baseline NAME.png (or rewrites it when UPANEL_UPDATE_GOLDEN=1).
void expect_matches_golden(const std::string& name, const Image& actual) {
  const fs::path baseline = golden_dir() / (name + ".png");
  const char* update = std::getenv("UPANEL_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    fs::create_directories(golden_dir());
    write_png(baseline.string(), actual, 9);
    std::printf("[golden] rewrote %s\n", baseline.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(baseline)) << "missing baseline " << baseline
                                    << "\n  create it on purpose with UPANEL_UPDATE_GOLDEN=1 and review the image";
  const Image expected = read_image(baseline.string());
  const DiffResult diff =
      compare_images(actual, expected, DiffTolerance{kGoldenThreshold, kGoldenMaxFraction, kGoldenMaxRms});
  if (diff.differ) {
    fs::create_directories(failure_dir());
    const fs::path actual_path = failure_dir() / (name + ".actual.png");
    const fs::path diff_path = failure_dir() / (name + ".diff.png");
    write_png(actual_path.string(), actual);
    if (diff.same_size) write_png(diff_path.string(), difference_image(actual, expected, kGoldenThreshold));
    ADD_FAILURE() << name << ": " << diff.summary() << "\n  expected " << baseline << "\n  actual   " << actual_path
                  << "\n  diff     " << diff_path << "\n  tolerance: threshold " << kGoldenThreshold << " levels, "
                  << 100.0 * kGoldenMaxFraction << "% of pixels, RMS " << kGoldenMaxRms;
  }
}

Image render_fixture(const snapshot::Snapshot& s, const RenderStyle& style, const CameraOptions& camera,
                     const FrameAnnotation& annotation = {}) {
  const Camera cam = frame_camera(camera, scene_bounds(s), framing_aspect(style));
  return renderer().render(s, cam, style, {}, annotation);
}

RenderStyle golden_style() {
  RenderStyle style;
  style.width = kGoldenWidth;
  style.height = kGoldenHeight;
  return style;
}

snapshot::Snapshot golden_wing(int rows = 30, double time = 1.5) {
  fixtures::WingFixture wf;
  wf.chordwise_panels = 10;
  wf.spanwise_panels = 24;
  wf.wake_rows = rows;
  wf.time = time;
  return fixtures::wing(wf);
}

TEST(RenderGolden, SphereCpIso) {
  const RenderStyle style = golden_style();
  expect_matches_golden("sphere_cp_iso", render_fixture(fixtures::sphere(16, 24), style, CameraOptions{},
                                                        FrameAnnotation{"sphere", {"t = 0.000 s   step 0"}}));
}

TEST(RenderGolden, WingWakeIsoDark) {
  RenderStyle style = golden_style();
  style.dark_background = true;
  expect_matches_golden("wing_wake_iso_dark",
                        render_fixture(golden_wing(), style, CameraOptions{},
                                       FrameAnnotation{"wing", {"t = 1.500 s   step 10", "wing.CL = 0.4321"}}));
}

TEST(RenderGolden, WingFilamentsTopVelocitySmooth) {
  RenderStyle style = golden_style();
  style.field = Field::VelocityMagnitude;
  style.wake = WakeStyle::Filaments;
  style.smooth_field = true;
  CameraOptions camera;
  camera.preset = CameraPreset::Top;
  expect_matches_golden("wing_filaments_top", render_fixture(golden_wing(), style, camera));
}

TEST(RenderGolden, TwoBodiesSideSigmaTurbo) {
  RenderStyle style = golden_style();
  style.field = Field::Sigma;
  style.colour_map = ColourMap::Turbo;
  style.body_edges = false;
  CameraOptions camera;
  camera.preset = CameraPreset::Side;
  const snapshot::Snapshot both =
      fixtures::merge(fixtures::sphere(12, 18, 0.6, Eigen::Vector3d(-2.0, 0.0, 0.8)), golden_wing(12, 0.5));
  expect_matches_golden("two_bodies_side", render_fixture(both, style, camera));
}

TEST(RenderGolden, WingFrontMuGreyNoMsaa) {
  RenderStyle style = golden_style();
  style.field = Field::Mu;
  style.colour_map = ColourMap::Grey;
  style.samples = 0;
  CameraOptions camera;
  camera.preset = CameraPreset::Front;
  expect_matches_golden("wing_front_mu", render_fixture(golden_wing(), style, camera));
}

TEST(RenderGolden, ExplicitCameraNoOverlay) {
  RenderStyle style = golden_style();
  style.colour_bars = false;
  style.wake = WakeStyle::Hidden;
  CameraOptions camera;
  camera.eye = Eigen::Vector3d(-2.5, -2.0, 1.5);
  camera.target = Eigen::Vector3d(0.3, 0.0, 0.0);
  camera.fov_deg = 40.0;
  expect_matches_golden("sphere_explicit_camera", render_fixture(fixtures::sphere(16, 24), style, camera));
}

snapshot::Snapshot frozen(const std::string& name) {
  return snapshot::read_vtp((fs::path(UPANEL_SOURCE_DIR) / "tests" / "data" / "snapshots" / name).string());
}

TEST(RenderGoldenFrozen, WingRollupFromVtp) {
  RenderStyle style = golden_style();
  style.field = Field::Mu;
  expect_matches_golden("frozen_wing_rollup",
                        render_fixture(frozen("wing_rollup.vtp"), style, CameraOptions{},
                                       FrameAnnotation{"wing_rollup.vtp", {"t = 1.200 s   step 12"}}));
}

TEST(RenderGoldenFrozen, WingSteadySuctionPeakShows) {
  // The default case's solution: 22 singular trailing-edge tip panels (Cp down to -40.2) are
  // left out of the range, so the leading-edge suction (-1.63 at mid-span) is the blue end of
  // the map and the bar's pointed ends name the extremes beyond it.
  const snapshot::Snapshot s = frozen("wing_steady.vtp");
  RenderStyle style = golden_style();
  style.wake = WakeStyle::Hidden;
  // Close to the root from ahead, port and above: the mid-span leading edge fills the view.
  CameraOptions camera;
  camera.eye = Eigen::Vector3d(-1.6, -2.2, 1.6);
  camera.target = Eigen::Vector3d(0.45, 0.4, 0.0);
  camera.fov_deg = 40.0;
  const Camera cam = frame_camera(camera, panel_bounds(s, snapshot::PanelKind::Body), framing_aspect(style));
  expect_matches_golden("frozen_wing_steady",
                        renderer().render(s, cam, style, {}, FrameAnnotation{"wing_steady", {"t = 0.000 s   step 0"}}));
}

TEST(RenderGoldenFrozen, TwoBodiesFollowAndFixedRange) {
  const snapshot::Snapshot s = frozen("sphere_and_wing.vtp");
  ASSERT_EQ(s.body_names.size(), 2u);
  RenderStyle style = golden_style();
  style.wake = WakeStyle::Filaments;
  FrameRanges ranges;
  ranges.body = FieldRange{-1.0, 1.0};
  CameraOptions camera;
  camera.preset = CameraPreset::Iso;
  const Eigen::Vector3d offset = body_reference_point(s, 0);
  const Camera cam = frame_camera(camera, scene_bounds(s).shifted(offset), framing_aspect(style), 30.0, offset);
  expect_matches_golden("frozen_two_bodies", renderer().render(s, cam, style, ranges));
}

TEST(RenderLayout, SteadyWakeNeverRunsBehindTheColourBars) {
  // The default case's steady solution seen from the side, as `upanel render --camera side`
  // frames it: its wake runs tens of spans downstream, far out of the framed box and across
  // the image to the right edge, where the bars are.
  const snapshot::Snapshot s = frozen("wing_steady.vtp");
  ASSERT_GT(panel_bounds(s, snapshot::PanelKind::Wake).diagonal(),
            5 * panel_bounds(s, snapshot::PanelKind::Body).diagonal());
  for (const auto& [width, height] : {std::pair{320, 240}, std::pair{1280, 720}}) {
    SnapshotSequence one;
    one.count = 1;
    one.load = [&](int) { return s; };
    AnimationOptions options;
    options.style.width = width;
    options.style.height = height;
    options.camera.preset = CameraPreset::Side;
    const fs::path out = scratch_dir("layout_" + std::to_string(width));
    const AnimationResult r = render_sequence(one, out.string(), options);
    const Image frame = read_image((out / r.frame_files.front()).string());

    // The same bars over nothing: the camera looks away from every panel.
    CameraOptions away;
    away.eye = Eigen::Vector3d(0.0, -100.0, 0.0);
    away.target = Eigen::Vector3d(0.0, -200.0, 0.0);
    const Camera cam = frame_camera(away, scene_bounds(s), framing_aspect(options.style));
    const Image bars_only = renderer().render(s, cam, options.style, FrameRanges{r.body_range, r.wake_range});

    const int strip_left = width - colour_bar_strip_width(width, height);
    int differing = 0;
    for (int y = 0; y < height; ++y)
      for (int x = strip_left; x < width; ++x) differing += std::memcmp(frame.at(x, y), bars_only.at(x, y), 3) != 0;
    EXPECT_EQ(differing, 0) << width << "x" << height << ": pixels of the bars' strip (x >= " << strip_left
                            << ") hold something besides bars, backdrops, labels and background";
    // And the wake does reach the strip: the column left of it is not background.
    int wake_rows = 0;
    for (int y = 0; y < height; ++y)
      wake_rows += std::memcmp(frame.at(strip_left - 1, y), bars_only.at(strip_left - 1, y), 3) != 0;
    EXPECT_GT(wake_rows, height / 40) << width << "x" << height << ": the wake runs up to the strip";
  }
}

TEST(RenderDeterminism, SameInputSamePixels) {
  const snapshot::Snapshot s = golden_wing();
  const RenderStyle style = golden_style();
  const Image a = render_fixture(s, style, CameraOptions{});
  const Image b = render_fixture(s, style, CameraOptions{});
  Renderer other;
  const Image c = other.render(s, frame_camera(CameraOptions{}, scene_bounds(s), framing_aspect(style)), style);
  EXPECT_TRUE(a == b) << "same renderer, same frame";
  EXPECT_TRUE(a == c) << "a new context renders the same frame";
  EXPECT_TRUE(encode_png(a) == encode_png(c)) << "and the same PNG bytes";
}

TEST(RenderDeterminism, ContextIsCoreProfile) {
  EXPECT_NE(renderer().gl_version().find("Core Profile"), std::string::npos) << renderer().gl_version();
  EXPECT_GE(renderer().max_samples(), 1);
}

TEST(RenderErrors, BadStyleAndSnapshotThrow) {
  RenderStyle style = golden_style();
  style.width = 4;
  const snapshot::Snapshot s = fixtures::sphere(6, 8);
  const Camera cam = frame_camera(CameraOptions{}, scene_bounds(s), 1.0);
  EXPECT_THROW((void)renderer().render(s, cam, style), RenderOptionError);
  snapshot::Snapshot broken = s;
  broken.kind(0) = 7;
  EXPECT_THROW((void)renderer().render(broken, cam, golden_style()), RenderError);
}

SnapshotSequence growing_wake(int count) {
  SnapshotSequence seq;
  seq.count = count;
  seq.load = [](int i) {
    fixtures::WingFixture wf;
    wf.chordwise_panels = 8;
    wf.spanwise_panels = 16;
    wf.wake_rows = 2 + 2 * i;
    wf.time = 0.1 + 0.1 * i;
    wf.step = i;
    return fixtures::wing(wf);
  };
  return seq;
}

TEST(RenderAnimation, Mp4IsH264WithEveryFrame) {
  const fs::path out = scratch_dir("mp4");
  AnimationOptions options;
  options.style = golden_style();
  options.video = true;
  int calls = 0;
  const AnimationResult r = render_sequence(growing_wake(12), out.string(), options, [&](int, int) { ++calls; });
  EXPECT_EQ(r.frames, 12);
  EXPECT_EQ(calls, 12);
  ASSERT_EQ(r.video_codec, "h264") << "Debian's OpenCV/FFmpeg has libx264; a fallback here is a packaging problem";
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_FALSE(fs::exists(out / "animation.partial.mp4"));
  EXPECT_TRUE(mp4_index_in_front((out / r.video_file).string())) << "moov before mdat: a browser streams it";
  const DecodedVideo video = read_video((out / r.video_file).string());
  EXPECT_EQ(video.fourcc, "avc1");
  EXPECT_DOUBLE_EQ(video.declared_frames, 12.0);
  ASSERT_EQ(video.frames.size(), 12u);
  for (const Image& f : video.frames) {
    EXPECT_EQ(f.width, kGoldenWidth);
    EXPECT_EQ(f.height, kGoldenHeight);
  }
  EXPECT_GT(mean_abs_difference(video.frames.front(), video.frames.back()), kMinFrameChange);
  for (std::size_t i = 1; i < video.frames.size(); ++i)
    EXPECT_FALSE(video.frames[i] == video.frames[i - 1]) << "frame " << i << " repeats its predecessor";
  // The video shows what the PNGs show, up to compression.
  const Image png = read_image((out / r.frame_files.back()).string());
  EXPECT_LT(compare_images(png, video.frames.back()).rms, kMaxCodecRms);
}

TEST(RenderAnimation, EveryKthFrameStaleFramesRemovedAndFixedRanges) {
  const fs::path out = scratch_dir("every");
  fs::create_directories(out / "frames");
  std::ofstream(out / "frames" / "step_000099.png") << "stale";
  AnimationOptions options;
  options.style = golden_style();
  options.every = 4;
  const AnimationResult r = render_sequence(growing_wake(10), out.string(), options);
  const std::vector<std::string> expected = {"frames/step_000000.png", "frames/step_000004.png",
                                             "frames/step_000008.png", "frames/step_000009.png"};
  EXPECT_EQ(r.frame_files, expected) << "every 4th and the last";
  EXPECT_FALSE(fs::exists(out / "frames" / "step_000099.png"));
  // Ranges are over all frames, so they cover the last frame's wake too.
  const FieldRange last = field_range(growing_wake(10).load(9), Field::Mu, snapshot::PanelKind::Wake);
  EXPECT_LE(r.wake_range.min, last.min);
  EXPECT_GE(r.wake_range.max, last.max);
}

TEST(RenderAnimation, TurntableAndMjpegFallback) {
  const fs::path out = scratch_dir("turntable");
  AnimationOptions options;
  options.style = golden_style();
  options.turntable_frames = 4;
  const AnimationResult r = render_sequence(growing_wake(3), out.string(), options);
  ASSERT_EQ(r.frames, 4);
  EXPECT_EQ(r.frame_files.front(), "frames/turntable_0000.png");
  EXPECT_FALSE(read_image((out / r.frame_files[0]).string()) == read_image((out / r.frame_files[1]).string()));

  VideoWriter writer((out / "fallback.mp4").string(), kGoldenWidth, kGoldenHeight, 10.0, /*allow_h264=*/false);
  for (const std::string& f : r.frame_files) writer.write(read_image((out / f).string()));
  const VideoInfo info = writer.close();
  EXPECT_EQ(info.codec, "mjpeg");
  EXPECT_FALSE(info.warning.empty());
  EXPECT_EQ(fs::path(info.path).extension(), ".avi");
  EXPECT_EQ(read_video(info.path).frames.size(), 4u);
  EXPECT_THROW(VideoWriter((out / "odd.mp4").string(), 321, 240, 10.0), RenderOptionError);
}

TEST(RenderRunDirectory, RendersSnapshotsAnnotatesLoadsAndRecordsProducts) {
  const fs::path dir = scratch_dir("run");
  snapshot::RunInfo info;
  info.case_name = "synthetic_wing";
  {
    snapshot::RunDirectoryWriter writer(dir.string(), info, {"wing.CL", "wing.CD"});
    const SnapshotSequence seq = growing_wake(3);
    for (int i = 0; i < 3; ++i) {
      const snapshot::Snapshot s = seq.load(i);
      writer.write_step(s, {0.1 * (i + 1), 0.01 * (i + 1)});
    }
    snapshot::RunSummary summary;
    summary.steps_completed = 3;
    writer.finish(summary);
  }
  AnimationOptions options;
  options.style = golden_style();
  options.video = true;
  const AnimationResult r = render_run(dir.string(), options);
  EXPECT_EQ(r.frames, 3);
  for (const std::string& f : r.frame_files) EXPECT_TRUE(fs::exists(dir / f)) << f;
  const snapshot::RunDirectory run = snapshot::read_run_directory(dir.string());
  bool frames = false;
  bool animation = false;
  for (const auto& [key, path] : run.info.products) {
    frames |= key == "frames" && path == "frames";
    animation |= key == "animation" && path == "animation.mp4";
  }
  EXPECT_TRUE(frames && animation) << "manifest.json lists frames and animation";
  expect_matches_golden("run_directory_last_frame", read_image((dir / r.frame_files.back()).string()));

  options.loads = {"wing.CX"};
  EXPECT_THROW((void)render_run(dir.string(), options), RenderOptionError);
  options.loads = {};
  options.follow_body = "nobody";
  EXPECT_THROW((void)render_run(dir.string(), options), RenderOptionError);
}

TEST(RenderRunDirectory, TwoViewsGiveTwoDecodableVideosAndManifestEntries) {
  const fs::path dir = scratch_dir("run_views");
  snapshot::RunInfo info;
  info.case_name = "synthetic_wing";
  {
    snapshot::RunDirectoryWriter writer(dir.string(), info, {"wing.CL"});
    const SnapshotSequence seq = growing_wake(4);
    for (int i = 0; i < 4; ++i) writer.write_step(seq.load(i), {0.1 * (i + 1)});
    snapshot::RunSummary summary;
    summary.steps_completed = 4;
    writer.finish(summary);
  }
  // An earlier single-view render, whose entries the two-view render must replace.
  AnimationOptions single;
  single.style = golden_style();
  single.video = true;
  (void)render_run(dir.string(), single);

  std::vector<RenderView> views(2);
  views[0].name = "top";
  views[0].options = single;
  views[0].options.camera.preset = CameraPreset::Top;
  views[1].name = "iso";
  views[1].options = single;
  int last_done = 0;
  int last_total = 0;
  const std::vector<ViewResult> r = render_run_views(dir.string(), views, [&](int done, int total) {
    EXPECT_GT(done, last_done);
    last_done = done;
    last_total = total;
  });
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(last_done, 8);
  EXPECT_EQ(last_total, 8);
  std::vector<Image> last_frames;
  for (const ViewResult& v : r) {
    EXPECT_EQ(v.result.frames, 4);
    EXPECT_EQ(v.result.frame_files.front(), "frames/" + v.name + "/step_000000.png");
    EXPECT_EQ(v.result.video_file, "animation_" + v.name + ".mp4");
    EXPECT_TRUE(mp4_index_in_front((dir / v.result.video_file).string())) << v.name;
    const DecodedVideo video = read_video((dir / v.result.video_file).string());
    EXPECT_EQ(video.fourcc, "avc1");
    ASSERT_EQ(video.frames.size(), 4u) << v.name;
    EXPECT_EQ(video.frames[0].width, kGoldenWidth);
    last_frames.push_back(read_image((dir / v.result.frame_files.back()).string()));
  }
  EXPECT_GT(mean_abs_difference(last_frames[0], last_frames[1]), kMinFrameChange) << "top and iso views differ";
  std::map<std::string, std::string> files;
  for (const auto& [key, path] : snapshot::read_run_directory(dir.string()).info.products) files[key] = path;
  EXPECT_EQ(files["frames.top"], "frames/top");
  EXPECT_EQ(files["frames.iso"], "frames/iso");
  EXPECT_EQ(files["animation.top"], "animation_top.mp4");
  EXPECT_EQ(files["animation.iso"], "animation_iso.mp4");
  EXPECT_EQ(files.at("frames"), "") << "the single-view entries are cleared";
  EXPECT_EQ(files.at("animation"), "");

  // And back: a single view clears the named entries.
  (void)render_run(dir.string(), single);
  files.clear();
  for (const auto& [key, path] : snapshot::read_run_directory(dir.string()).info.products) files[key] = path;
  EXPECT_EQ(files["frames"], "frames");
  EXPECT_EQ(files.at("frames.top"), "");
  EXPECT_EQ(files.at("animation.iso"), "");

  views[1].name = "top";
  EXPECT_THROW((void)render_run_views(dir.string(), views), RenderOptionError) << "duplicate view name";
  views[1].name = "bad/name";
  EXPECT_THROW((void)render_run_views(dir.string(), views), RenderOptionError) << "view name with a slash";
}

}  // namespace
}  // namespace upanel::render
