// Whole-run rendering: ranges and framing over all frames, then frames, PNGs and the video.
#include "render/run_render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "render/errors.hpp"
#include "render/image_io.hpp"
#include "render/scene.hpp"
#include "render/video_writer.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/vtp.hpp"

namespace upanel::render {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kMaxTurntableFrames = 100000;
// Default wake framing, in body-box diagonals (AnimationOptions::wake_frame_extent).
constexpr double kAnimationWakeExtent = 2.0;
constexpr double kSteadyWakeExtent = 0.2;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string frame_name(bool turntable, int number) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), turntable ? "turntable_%04d.png" : "step_%06d.png", number);
  return buffer;
}

void remove_stale_frames(const fs::path& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool ours =
        (name.rfind("step_", 0) == 0 || name.rfind("turntable_", 0) == 0) && e.path().extension() == ".png";
    if (ours) fs::remove(e.path(), ec);
  }
}

FrameAnnotation default_annotation(const snapshot::Snapshot& s) {
  char line[128];
  std::snprintf(line, sizeof(line), "t = %.3f s   step %d", s.time, s.step);
  return FrameAnnotation{"", {line}};
}

int body_index(const snapshot::Snapshot& s, const std::string& name) {
  for (std::size_t i = 0; i < s.body_names.size(); ++i)
    if (s.body_names[i] == name) return static_cast<int>(i);
  std::string known;
  for (const std::string& b : s.body_names) known += (known.empty() ? "" : ", ") + b;
  throw RenderOptionError("follow: no body named '" + name + "' (bodies: " + known + ")");
}

}  // namespace

double video_fps(int frames) { return std::clamp(std::floor(frames / 5.0), 1.0, 25.0); }

void validate_animation_options(const AnimationOptions& o) {
  validate_style(o.style);
  if (o.every < 1) throw RenderOptionError("every: " + std::to_string(o.every) + " must be >= 1");
  if (o.turntable_frames < 0 || o.turntable_frames > kMaxTurntableFrames)
    throw RenderOptionError("turntable: " + std::to_string(o.turntable_frames) + " frames is outside 0..100000");
  if (!(o.fps >= 0.0 && o.fps <= 240.0))
    throw RenderOptionError("fps: " + std::to_string(o.fps) + " is outside (0, 240] (0: automatic)");
  if (o.video && (o.style.width % 2 != 0 || o.style.height % 2 != 0))
    throw RenderOptionError("size: " + std::to_string(o.style.width) + "x" + std::to_string(o.style.height) +
                            " must be even in both directions for --video (H.264 yuv420p)");
  if (o.wake_frame_extent && !std::isfinite(*o.wake_frame_extent))
    throw RenderOptionError("wake extent: must be a finite number of body sizes");
  for (const auto* r : {&o.body_range, &o.wake_range})
    if (*r && !((*r)->min < (*r)->max)) throw RenderOptionError("range: LO must be below HI");
  if (o.frames_dir.empty()) throw RenderOptionError("frames directory must not be empty");
  // Catches a degenerate explicit camera before any frame is rendered.
  Bounds unit;
  unit.include(Eigen::Vector3d::Zero());
  unit.include(Eigen::Vector3d::Ones());
  (void)frame_camera(o.camera, unit, framing_aspect(o.style));
}

AnimationResult render_sequence(const SnapshotSequence& sequence, const std::string& output_dir,
                                const AnimationOptions& o, const ProgressCallback& progress) {
  validate_animation_options(o);
  if (sequence.count <= 0 || !sequence.load) throw RenderOptionError("render: there are no snapshots to render");
  const bool turntable = o.turntable_frames > 0;
  std::vector<int> indices;
  if (turntable) {
    indices.push_back(sequence.count - 1);
  } else {
    for (int i = 0; i < sequence.count; i += o.every) indices.push_back(i);
    if (indices.back() != sequence.count - 1) indices.push_back(sequence.count - 1);
  }

  // Pass 1: framing box (in the followed body's frame) and the samples of the colour ranges.
  const bool wake_shown = o.style.wake != WakeStyle::Hidden;
  Bounds body_box;
  Bounds wake_box;
  ColourRangeSamples body_samples;
  ColourRangeSamples wake_samples;
  int follow_id = -1;
  std::vector<Eigen::Vector3d> offsets;
  snapshot::Snapshot last;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    snapshot::Snapshot s = sequence.load(indices[k]);
    validate_snapshot(s);
    if (!o.follow_body.empty() && follow_id < 0) follow_id = body_index(s, o.follow_body);
    const Eigen::Vector3d offset = follow_id >= 0 ? body_reference_point(s, follow_id) : Eigen::Vector3d::Zero();
    offsets.push_back(offset);
    body_box.include(panel_bounds(s, snapshot::PanelKind::Body).shifted(offset));
    if (wake_shown) wake_box.include(panel_bounds(s, snapshot::PanelKind::Wake).shifted(offset));
    body_samples.add(s.step, field_samples(s, o.style.field, snapshot::PanelKind::Body));
    wake_samples.add(s.step, field_samples(s, Field::Mu, snapshot::PanelKind::Wake));
    if (turntable) last = std::move(s);
  }
  const double extent =
      o.wake_frame_extent ? *o.wake_frame_extent : (sequence.count == 1 ? kSteadyWakeExtent : kAnimationWakeExtent);
  Bounds framed = body_box;
  if (!wake_box.empty()) {
    if (body_box.empty() || extent < 0.0)
      framed.include(wake_box);
    else
      framed.include(wake_box.intersected(body_box.expanded(extent * body_box.diagonal())));
  }
  const auto fixed = [](const std::optional<FieldRange>& r) {
    return r ? std::optional<std::pair<double, double>>({r->min, r->max}) : std::nullopt;
  };
  const ColourRange body_range = body_samples.range(o.style.range_rule, fixed(o.body_range));
  const ColourRange wake_range = wake_samples.range(o.style.range_rule, fixed(o.wake_range));
  FrameRanges ranges;
  ranges.body = to_field_range(body_range);
  ranges.wake = to_field_range(wake_range);

  // Pass 2: frames.
  AnimationResult result;
  result.body_range = ranges.body;
  result.wake_range = ranges.wake;
  result.body_values.include(body_range.data_min);
  result.body_values.include(body_range.data_max);
  result.wake_values.include(wake_range.data_min);
  result.wake_values.include(wake_range.data_max);
  const fs::path out(output_dir);
  const fs::path frames_dir = out / o.frames_dir;
  std::error_code ec;
  fs::create_directories(frames_dir, ec);
  if (ec) throw ImageIoError("cannot create '" + frames_dir.string() + "': " + ec.message());
  remove_stale_frames(frames_dir);

  Renderer renderer;
  result.gl_version = renderer.gl_version();
  result.gl_renderer = renderer.gl_renderer();
  std::unique_ptr<VideoWriter> video;
  const int total = turntable ? o.turntable_frames : static_cast<int>(indices.size());
  if (o.video) {
    result.video_fps = o.fps > 0.0 ? o.fps : video_fps(total);
    video =
        std::make_unique<VideoWriter>((out / o.video_name).string(), o.style.width, o.style.height, result.video_fps);
  }

  const double aspect = framing_aspect(o.style);
  CameraOptions camera = o.camera;
  if (turntable) camera.orbit_deg = 360.0;
  for (int f = 0; f < total; ++f) {
    const Clock::time_point t0 = Clock::now();
    const snapshot::Snapshot s = turntable ? last : sequence.load(indices[static_cast<std::size_t>(f)]);
    const Eigen::Vector3d offset = offsets[turntable ? 0 : static_cast<std::size_t>(f)];
    const double angle = turntable ? 360.0 * f / total : (total > 1 ? camera.orbit_deg * f / (total - 1) : 0.0);
    const Camera cam = frame_camera(camera, framed, aspect, angle, offset);
    FrameAnnotation annotation;
    if (o.annotate) annotation = sequence.annotate ? sequence.annotate(s) : default_annotation(s);
    const Image image = renderer.render(s, cam, o.style, ranges, annotation);
    const Clock::time_point t1 = Clock::now();
    result.render_seconds += std::chrono::duration<double>(t1 - t0).count();
    const std::string name = (fs::path(o.frames_dir) / frame_name(turntable, turntable ? f : s.step)).string();
    write_png((out / name).string(), image);
    result.frame_files.push_back(name);
    if (video) video->write(image);
    result.write_seconds += seconds_since(t1);
    ++result.frames;
    if (progress) progress(f + 1, total);
  }
  result.products.emplace_back("frames", o.frames_dir);
  if (video) {
    const Clock::time_point t1 = Clock::now();
    const VideoInfo info = video->close();
    result.write_seconds += seconds_since(t1);
    result.video_file = fs::path(info.path).lexically_relative(out).string();
    result.video_codec = info.codec;
    if (!info.warning.empty()) result.warnings.push_back(info.warning);
    result.products.emplace_back("animation", result.video_file);
  }
  return result;
}

namespace {

/// A run directory's snapshots with the annotation of `upanel render` (case name, time,
/// step, chosen loads).
class RunSequence {
 public:
  explicit RunSequence(const std::string& run_dir) : run_dir_(run_dir), run_(snapshot::read_run_directory(run_dir)) {
    if (run_.snapshots.empty()) throw RenderOptionError("render: run directory '" + run_dir + "' has no snapshots");
  }
  RunSequence(const RunSequence&) = delete;  // the sequences' functions point at this object
  RunSequence& operator=(const RunSequence&) = delete;
  const snapshot::RunDirectory& run() const { return run_; }

  /// The sequence annotated with these loads.csv columns (every BODY.CL when empty); throws
  /// RenderOptionError for a column loads.csv does not have.
  SnapshotSequence sequence(const std::vector<std::string>& loads) {
    SnapshotSequence sequence;
    sequence.count = static_cast<int>(run_.snapshots.size());
    sequence.load = [this](int i) {
      return snapshot::read_vtp((fs::path(run_.directory.empty() ? run_dir_ : run_.directory) /
                                 run_.snapshots[static_cast<std::size_t>(i)].second)
                                    .string());
    };
    std::vector<std::size_t> columns = load_columns(loads);
    sequence.annotate = [this, columns](const snapshot::Snapshot& s) { return annotate(s, columns); };
    return sequence;
  }

 private:
  std::vector<std::size_t> load_columns(const std::vector<std::string>& loads) const {
    const snapshot::RunDirectory& run = run_;
    std::vector<std::size_t> columns;
    if (loads.empty()) {
      for (std::size_t c = 0; c < run.loads.names.size(); ++c) {
        const std::string& n = run.loads.names[c];
        if (n.size() > 3 && n.compare(n.size() - 3, 3, ".CL") == 0 && std::count(n.begin(), n.end(), '.') == 1)
          columns.push_back(c);
      }
    } else {
      for (const std::string& want : loads) {
        const auto it = std::find(run.loads.names.begin(), run.loads.names.end(), want);
        if (it == run.loads.names.end()) {
          std::string known;
          for (const std::string& n : run.loads.names) known += (known.empty() ? "" : ", ") + n;
          throw RenderOptionError("loads: '" + want + "' is not a column of loads.csv (columns: " + known + ")");
        }
        columns.push_back(static_cast<std::size_t>(it - run.loads.names.begin()));
      }
    }
    return columns;
  }

  FrameAnnotation annotate(const snapshot::Snapshot& s, const std::vector<std::size_t>& columns) const {
    const snapshot::RunDirectory& run = run_;
    FrameAnnotation a = default_annotation(s);
    a.title = run.info.case_name;
    if (!run.loads.time.empty() && !columns.empty()) {
      // The loads row nearest in time to the snapshot.
      std::size_t row = 0;
      for (std::size_t r = 1; r < run.loads.time.size(); ++r)
        if (std::abs(run.loads.time[r] - s.time) < std::abs(run.loads.time[row] - s.time)) row = r;
      for (std::size_t c : columns) {
        if (c >= run.loads.rows[row].size()) continue;
        char value[64];
        std::snprintf(value, sizeof(value), "%.4f", run.loads.rows[row][c]);
        std::string text = value;
        if (text == "-0.0000") text = "0.0000";  // a zero load rounded from below
        a.lines.push_back(run.loads.names[c] + " = " + text);
      }
    }
    return a;
  }

  std::string run_dir_;
  snapshot::RunDirectory run_;
};

std::string view_option_error(const std::string& name) {
  return "view name '" + name +
         "': expected letters, digits, '_' and '-' (it names frames/NAME/ and animation_NAME.mp4)";
}

/// Frames a sequence renders (as render_sequence selects them).
int frame_count(int snapshots, const AnimationOptions& o) {
  if (o.turntable_frames > 0) return o.turntable_frames;
  if (snapshots <= 0 || o.every < 1) return 0;
  const int n = (snapshots - 1) / o.every + 1;
  return (snapshots - 1) % o.every == 0 ? n : n + 1;
}

}  // namespace

bool is_valid_view_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

std::vector<ViewResult> render_run_views(const std::string& run_dir, std::vector<RenderView> views,
                                         const ProgressCallback& progress) {
  if (views.empty()) throw RenderOptionError("render: no views to render");
  for (std::size_t i = 0; i < views.size(); ++i) {
    RenderView& v = views[i];
    if (v.name.empty()) {
      if (views.size() > 1) throw RenderOptionError("render: every one of several views needs a name");
    } else {
      if (!is_valid_view_name(v.name)) throw RenderOptionError(view_option_error(v.name));
      for (std::size_t k = 0; k < i; ++k)
        if (views[k].name == v.name) throw RenderOptionError("render: view '" + v.name + "' is given twice");
      v.options.frames_dir = (fs::path("frames") / v.name).string();
      v.options.video_name = "animation_" + v.name + ".mp4";
    }
    validate_animation_options(v.options);
  }
  RunSequence source(run_dir);
  const int snapshots = static_cast<int>(source.run().snapshots.size());
  int total = 0;
  std::vector<SnapshotSequence> sequences;  // checks every view's loads before any frame
  for (const RenderView& v : views) {
    total += frame_count(snapshots, v.options);
    sequences.push_back(source.sequence(v.options.loads));
  }

  std::vector<ViewResult> results;
  std::vector<std::pair<std::string, std::string>> products;
  int done = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const RenderView& v = views[i];
    const ProgressCallback each = [&](int k, int) {
      if (progress) progress(std::min(done + k, total), total);
    };
    AnimationResult r = render_sequence(sequences[i], run_dir, v.options, each);
    done += r.frames;
    for (const auto& [key, path] : r.products) products.emplace_back(v.name.empty() ? key : key + "." + v.name, path);
    results.push_back(ViewResult{v.name, std::move(r)});
  }
  // Entries of an earlier render with other views no longer describe this render.
  for (const auto& [key, path] : source.run().info.products) {
    const bool view_product =
        key == "frames" || key == "animation" || key.rfind("frames.", 0) == 0 || key.rfind("animation.", 0) == 0;
    if (!view_product || path.empty()) continue;
    const std::string& name = key;  // clang 14 cannot capture a structured binding
    const bool replaced = std::any_of(products.begin(), products.end(), [&](const auto& p) { return p.first == name; });
    if (!replaced) products.emplace_back(key, "");
  }
  // The report finds frames and video through the manifest (architecture.md R3).
  snapshot::record_products(run_dir, products);
  return results;
}

AnimationResult render_run(const std::string& run_dir, const AnimationOptions& options,
                           const ProgressCallback& progress) {
  std::vector<ViewResult> r = render_run_views(run_dir, {RenderView{"", options}}, progress);
  return std::move(r.front().result);
}

}  // namespace upanel::render
