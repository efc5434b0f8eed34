// `upanel render` (frames and animation of a run directory) and `upanel diff` (image comparison).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/arguments.hpp"
#include "app/render_commands.hpp"
#include "app/report_commands.hpp"
#include "common/text.hpp"
#include "render/errors.hpp"
#include "render/image_diff.hpp"
#include "render/image_io.hpp"
#include "render/run_render.hpp"
#include "solver/case_file/case_file.hpp"
#include "solver/snapshot/ownership.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::app {
namespace {

using render::RenderOptionError;

void parse_size(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  std::size_t used_w = 0;
  std::size_t used_h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    width = std::stoi(text.substr(0, x), &used_w);
    height = std::stoi(text.substr(x + 1), &used_h);
  } catch (const std::exception&) {
    throw RenderOptionError("--size: '" + text + "' is not WIDTHxHEIGHT (e.g. 1280x720)");
  }
  if (used_w != x || used_h != text.size() - x - 1)
    throw RenderOptionError("--size: '" + text + "' is not WIDTHxHEIGHT (e.g. 1280x720)");
}

Eigen::Vector3d vector_of(const std::vector<double>& v, const char* option) {
  if (v.size() != 3) throw RenderOptionError(std::string(option) + ": expected 3 numbers X,Y,Z");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

render::AnimationOptions animation_options(const RenderCliOptions& o) {
  render::AnimationOptions a;
  parse_size(o.size, a.style.width, a.style.height);
  a.style.field = render::field_from_string(o.field, "--field");
  if (!o.colour_map.empty()) a.style.colour_map = render::colour_map_from_string(o.colour_map, "--colormap");
  a.style.wake_colour_map = render::colour_map_from_string(o.wake_colour_map, "--wake-colormap");
  a.style.wake = render::wake_style_from_string(o.wake, "--wake");
  a.style.body_edges = !o.no_edges;
  a.style.smooth_field = o.smooth;
  if (o.background != "white" && o.background != "dark")
    throw RenderOptionError("--background: '" + o.background + "' is not one of white, dark");
  a.style.dark_background = o.background == "dark";
  a.style.samples = o.msaa;
  a.camera.preset = render::camera_preset_from_string(o.cameras.empty() ? "iso" : o.cameras.front(), "--camera");
  if (!o.eye.empty()) a.camera.eye = vector_of(o.eye, "--eye");
  if (!o.target.empty()) a.camera.target = vector_of(o.target, "--target");
  if (!o.up.empty()) a.camera.up = vector_of(o.up, "--up");
  a.camera.fov_deg = o.fov;
  a.camera.orbit_deg = o.orbit;
  a.follow_body = o.follow;
  if (!o.wake_extent.empty()) {
    char* end = nullptr;
    const double v = std::strtod(o.wake_extent.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v))
      throw RenderOptionError("--wake-extent: '" + o.wake_extent +
                              "' is not a number (body sizes; < 0 for the whole wake)");
    a.wake_frame_extent = v;
  }
  a.every = o.every;
  a.turntable_frames = o.turntable;
  a.video = o.video;
  a.fps = o.fps;
  if (!o.range.empty()) a.body_range = render::parse_range(o.range, "--range");
  if (!o.wake_range.empty()) a.wake_range = render::parse_range(o.wake_range, "--wake-range");
  a.loads = o.loads;
  a.annotate = !o.no_annotation;
  render::validate_animation_options(a);
  return a;
}

/// The views to render: one unnamed view for zero or one --camera, else one per camera.
std::vector<render::RenderView> render_views(const RenderCliOptions& o) {
  std::vector<render::RenderView> views;
  if (o.cameras.size() <= 1) {
    views.push_back({"", animation_options(o)});
    return views;
  }
  for (const std::string& camera : o.cameras) {
    RenderCliOptions one = o;
    one.cameras = {camera};
    for (const render::RenderView& v : views)
      if (v.name == camera) throw RenderOptionError("--camera: '" + camera + "' is given twice");
    views.push_back({camera, animation_options(one)});
  }
  return views;
}

/// A renderer word of the case file (camera or field): the renderer's parser, its message at
/// the word's place in the case file.
template <class Parse>
auto case_word(Parse parse, const std::string& word, const InputProblem& at) {
  try {
    return parse(word, at.field.empty() ? std::string("output.render") : at.field);
  } catch (const RenderOptionError& e) {
    InputProblem p = at;
    p.field.clear();
    p.message = e.what();
    throw InputError(std::move(p));
  }
}

render::AnimationOptions case_animation(const case_file::RenderRequest& r, const std::string& camera,
                                        const InputProblem& camera_at, const std::string& field,
                                        const InputProblem& field_at, bool video) {
  render::AnimationOptions a;
  a.style.width = r.width;
  a.style.height = r.height;
  a.style.field = case_word(render::field_from_string, field, field_at);
  a.camera.preset = case_word(render::camera_preset_from_string, camera, camera_at);
  a.every = r.every;
  a.video = video;
  a.fps = r.fps;
  if (r.wake_extent) a.wake_frame_extent = *r.wake_extent;
  render::validate_animation_options(a);
  return a;
}

/// Renders `views` of `run_dir` with a progress line, prints what was written.
void render_and_report(const std::string& run_dir, const std::vector<render::RenderView>& views, bool quiet) {
  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  int last_line = -1;
  const render::ProgressCallback progress = [&](int done, int total) {
    if (quiet) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (tty) {
      std::fprintf(stderr, "\rrendering frame %d/%d  %.1f s ", done, total, elapsed);
      if (done == total) std::fputc('\n', stderr);
    } else if (const int tenth = 10 * done / total; tenth != last_line || done == total) {
      last_line = tenth;
      std::fprintf(stderr, "rendering: frame %d/%d (%.0f%%) elapsed %.1f s\n", done, total, 100.0 * done / total,
                   elapsed);
    }
    std::fflush(stderr);
  };
  const std::vector<render::ViewResult> results = render::render_run_views(run_dir, views, progress);
  for (const render::ViewResult& v : results)
    for (const std::string& w : v.result.warnings) std::fprintf(stderr, "upanel: warning: %s\n", w.c_str());
  if (quiet) return;
  const std::filesystem::path dir = std::filesystem::absolute(run_dir).lexically_normal();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const render::AnimationOptions& animation = views[i].options;
    const render::AnimationResult& result = results[i].result;
    if (!results[i].name.empty()) std::printf("view %s: ", results[i].name.c_str());
    std::printf("rendered %d frame(s) %dx%d, field %s, camera %s (%s; %s)\n", result.frames, animation.style.width,
                animation.style.height, render::to_string(animation.style.field).c_str(),
                render::to_string(animation.camera.preset).c_str(), result.gl_version.c_str(),
                result.gl_renderer.c_str());
    // The values beyond a range, so a reader knows what the pointed ends of the bars hide.
    const auto beyond = [](const render::FieldRange& range, const render::FieldRange& values) {
      std::string text;
      if (values.min < range.min) text += "min " + format_sig(values.min, 3);
      if (values.max > range.max) text += (text.empty() ? "" : ", ") + ("max " + format_sig(values.max, 3));
      return text.empty() ? text : " (clipped: " + text + ")";
    };
    std::printf("colour range %s [%g, %g]%s", render::field_name(animation.style.field).c_str(), result.body_range.min,
                result.body_range.max, beyond(result.body_range, result.body_values).c_str());
    if (!result.wake_range.empty())
      std::printf(", wake mu [%g, %g]%s", result.wake_range.min, result.wake_range.max,
                  beyond(result.wake_range, result.wake_values).c_str());
    std::printf("\ntime: %.3f s per frame rendering, %.3f s per frame writing\n",
                result.render_seconds / std::max(1, result.frames), result.write_seconds / std::max(1, result.frames));
    const std::string frames_dir = results[i].name.empty() ? "frames" : "frames/" + results[i].name;
    std::printf("frames: %s\n", (dir / frames_dir).c_str());
    if (!result.video_file.empty())
      std::printf("video: %s (%s, %d frames at %s fps: %s s%s)\n", (dir / result.video_file).c_str(),
                  result.video_codec == "h264" ? "H.264" : "MJPEG", result.frames, format_sig(result.video_fps).c_str(),
                  format_sig(result.frames / result.video_fps, 3).c_str(),
                  animation.fps > 0.0 ? "" : "; the rate is chosen for about 5 s at least: --fps sets it");
  }
}

}  // namespace

std::vector<render::RenderView> case_render_views(const case_file::RenderRequest& request, bool video) {
  std::vector<render::RenderView> views;
  if (request.views.empty()) {
    views.push_back(
        {"", case_animation(request, request.camera, request.camera_at, request.field, request.field_at, video)});
    return views;
  }
  for (const case_file::RenderViewSpec& v : request.views) {
    const bool own_field = !v.field.empty();
    views.push_back({v.name, case_animation(request, v.camera, v.camera_at, own_field ? v.field : request.field,
                                            own_field ? v.field_at : request.field_at, video)});
  }
  return views;
}

void render_case_views(const std::string& run_dir, const std::vector<render::RenderView>& views, bool quiet) {
  render_and_report(run_dir, views, quiet);
}

ExitCode cmd_render(const RenderCliOptions& options) {
  const snapshot::DirectoryLock lock(options.run_dir, snapshot::command_line());
  render_and_report(options.run_dir, render_views(options), options.quiet);
  // The run's report embeds its frames and animations: the one the run wrote is written again
  // (it said "No frames rendered"); a report that fails is a warning, the frames stand.
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::path(options.run_dir) / snapshot::kReportFile, ec))
    (void)write_report_for_run(options.run_dir, options.quiet);
  return ExitCode::Ok;
}

ExitCode cmd_diff(const DiffCliOptions& options) {
  if (!options.out.empty()) check_output_path("--out", options.out, ".png", {options.a, options.b}, "");
  render::DiffTolerance tolerance;
  tolerance.threshold = options.threshold;
  tolerance.max_rms = options.max_rms;
  tolerance.max_fraction = options.max_fraction;
  const render::Image a = render::read_image(options.a);
  const render::Image b = render::read_image(options.b);
  const render::DiffResult result = render::compare_images(a, b, tolerance);
  if (!options.out.empty()) render::write_png(options.out, render::difference_image(a, b, options.threshold));
  if (!options.quiet) {
    if (result.same_size)
      std::printf("%s vs %s: %s\n", options.a.c_str(), options.b.c_str(), result.summary().c_str());
    else
      std::printf("%s (%dx%d) vs %s (%dx%d): sizes differ -> DIFFERENT\n", options.a.c_str(), a.width, a.height,
                  options.b.c_str(), b.width, b.height);
    if (!options.out.empty()) std::printf("difference image: %s\n", options.out.c_str());
  }
  return result.differ ? ExitCode::RunFailed : ExitCode::Ok;
}

void register_render_commands(CLI::App& cli, RenderCliOptions& r, DiffCliOptions& d, CLI::App** render_cmd,
                              CLI::App** diff_cmd) {
  CLI::App* rc = cli.add_subcommand("render", "Render a run directory's snapshots to frames/*.png (and animation.mp4)");
  rc->footer("Colour ranges and framing are fixed over all frames. See docs/rendering.md.");
  rc->add_option("run_dir", r.run_dir, "Run directory written by `upanel run`")
      ->required()
      ->check(run_directory_argument("upanel render"));
  rc->add_option("--field", r.field, "Body colouring: cp, mu, sigma, velocity")->capture_default_str();
  rc->add_option("--camera", r.cameras,
                 "View: iso (default), top, side, front; repeat for several views, each into frames/CAMERA/ and "
                 "animation_CAMERA.mp4")
      ->type_name("CAMERA");
  rc->add_option("--size", r.size, "Image size WIDTHxHEIGHT [pixels]")->capture_default_str();
  rc->add_option("--every", r.every, "Render every k-th snapshot (the last one always)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  rc->add_flag("--video", r.video, "Also encode animation.mp4 (H.264; MJPEG .avi where H.264 is missing)");
  rc->add_option("--fps", r.fps,
                 "Video frame rate [1/s] (default: the frames over 5 s, 1 to 25 per second, so a short run's "
                 "video still lasts about 5 s)")
      ->check(finite_number(0.0, 240.0, true));
  rc->add_option("--colormap", r.colour_map, "Body colour map: coolwarm, viridis, turbo, grey (default: per field)");
  rc->add_option("--wake-colormap", r.wake_colour_map, "Wake colour map")->capture_default_str();
  rc->add_option("--range", r.range, "Fixed body colour range LO:HI (default: over the whole run)")->type_name("LO:HI");
  rc->add_option("--wake-range", r.wake_range, "Fixed wake mu range LO:HI [m^2/s]")->type_name("LO:HI");
  rc->add_option("--wake", r.wake, "Wake drawing: surface, filaments, none")->capture_default_str();
  rc->add_flag("--no-edges", r.no_edges, "Hide body panel edges");
  rc->add_flag("--smooth", r.smooth, "Interpolate the field across panels (default: one colour per panel)");
  rc->add_option("--background", r.background, "white or dark")->capture_default_str();
  rc->add_option("--msaa", r.msaa, "Multisample anti-aliasing samples (0 = off)")->capture_default_str();
  rc->add_option("--eye", r.eye, "Explicit eye position [m] (no automatic framing)")
      ->delimiter(',')
      ->expected(3)
      ->type_name("X,Y,Z");
  rc->add_option("--target", r.target, "Point looked at [m]")->delimiter(',')->expected(3)->type_name("X,Y,Z");
  rc->add_option("--up", r.up, "Up direction on screen")->delimiter(',')->expected(3)->type_name("X,Y,Z");
  rc->add_option("--fov", r.fov, "Vertical field of view [deg]")->capture_default_str();
  rc->add_option("--follow", r.follow, "Camera follows this body (by name)");
  rc->add_option("--orbit", r.orbit, "Azimuth swept about the vertical over the animation [deg]")
      ->capture_default_str();
  rc->add_option("--turntable", r.turntable, "Render N frames orbiting 360 deg around the last snapshot")
      ->type_name("N");
  rc->add_option("--wake-extent", r.wake_extent,
                 "Framing keeps wake within this many body sizes (<0: whole wake; default 2, 0.2 for a steady run)")
      ->type_name("SIZES");
  rc->add_option("--loads", r.loads, "loads.csv columns shown per frame (default: every BODY.CL)")
      ->delimiter(',')
      ->type_name("NAME,...");
  rc->add_flag("--no-annotation", r.no_annotation, "No case name, time or loads in the corner");
  rc->add_flag("--quiet,-q", r.quiet, "Print only errors and warnings");

  CLI::App* dc = cli.add_subcommand("diff", "Compare two images; exit 0 when they match, 1 when they differ");
  dc->footer("A pixel differs when a channel differs by more than --threshold levels (0-255).");
  dc->add_option("a", d.a, "First image (PNG)")->required();
  dc->add_option("b", d.b, "Second image (PNG)")->required();
  dc->add_option("--out,-o", d.out, "Write an amplified difference image here (PNG)");
  dc->add_option("--threshold", d.threshold, "Per-pixel channel difference that counts [levels]")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  dc->add_option("--max-rms", d.max_rms, "Largest RMS difference allowed [levels] (default: not checked)")
      ->check(finite_number(0.0, 255.0));
  dc->add_option("--max-fraction", d.max_fraction, "Fraction of pixels allowed over the threshold")
      ->capture_default_str()
      ->check(finite_number(0.0, 1.0));
  dc->add_flag("--quiet,-q", d.quiet, "Print nothing; only the exit code tells");
  *render_cmd = rc;
  *diff_cmd = dc;
}

}  // namespace upanel::app
