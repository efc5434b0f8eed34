// `upanel render` and `upanel diff`: options as parsed from the command line, and the commands.
#pragma once

#include <string>
#include <vector>

#include "common/errors.hpp"
#include "render/run_render.hpp"

namespace CLI {
class App;
}
namespace upanel::case_file {
struct RenderRequest;
}

namespace upanel::app {

/// `upanel render RUN_DIR ...` (docs/rendering.md documents every flag).
struct RenderCliOptions {
  std::string run_dir;
  std::string field = "cp";  ///< cp, mu, sigma, velocity
  /// --camera, repeatable: iso, top, side, front. None or one: one view into frames/ and
  /// animation.mp4 (iso when none); several: one view per camera into frames/CAMERA/ and
  /// animation_CAMERA.mp4.
  std::vector<std::string> cameras;
  std::string size = "1280x720";  ///< WIDTHxHEIGHT [pixels]
  int every = 1;                  ///< every k-th snapshot (and the last)
  bool video = false;             ///< also write animation.mp4
  double fps = 0.0;               ///< 0 = automatic (render::video_fps)
  std::string colour_map;         ///< "" = per-field default
  std::string wake_colour_map = "viridis";
  std::string range;                 ///< "LO:HI" body colour range; "" = over the run
  std::string wake_range;            ///< "LO:HI" wake mu range; "" = over the run
  std::string wake = "surface";      ///< surface, filaments, none
  bool no_edges = false;             ///< hide body panel edges
  bool smooth = false;               ///< interpolate the field across panels
  std::string background = "white";  ///< white, dark
  int msaa = 4;                      ///< MSAA samples (0 = off)
  std::vector<double> eye;           ///< X,Y,Z [m]
  std::vector<double> target;        ///< X,Y,Z [m]
  std::vector<double> up;            ///< X,Y,Z
  double fov = 30.0;                 ///< vertical field of view [deg]
  std::string follow;                ///< body name the camera follows
  double orbit = 0.0;                ///< azimuth swept over the animation [deg]
  int turntable = 0;                 ///< frames of a 360° turntable of the last snapshot
  std::string wake_extent;           ///< framing: wake within this many body sizes (<0: all); "" = auto
  std::vector<std::string> loads;    ///< loads.csv columns in the annotation
  bool no_annotation = false;
  bool quiet = false;
};

/// `upanel diff A.png B.png ...`.
struct DiffCliOptions {
  std::string a;
  std::string b;
  std::string out;            ///< amplified difference image; "" = none
  int threshold = 0;          ///< per-pixel channel difference that counts [0–255 levels]
  double max_rms = -1.0;      ///< largest RMS difference allowed [levels]; < 0 = not checked
  double max_fraction = 0.0;  ///< fraction of pixels allowed over the threshold
  bool quiet = false;
};

/// The views a case's output.render asks for, checked against the renderer's words and ranges
/// (InputError at the word's place in the case file), so `check` and `run` refuse a bad one
/// before anything runs. `video`: encode the animations too.
[[nodiscard]] std::vector<render::RenderView> case_render_views(const case_file::RenderRequest& request, bool video);
/// Renders views of a run directory with progress, printing what was written.
void render_case_views(const std::string& run_dir, const std::vector<render::RenderView>& views, bool quiet);

/// Renders a run directory's snapshots; returns an exit code.
ExitCode cmd_render(const RenderCliOptions& options);
/// Compares two images; 0 when within the tolerance, 1 when they differ.
ExitCode cmd_diff(const DiffCliOptions& options);

/// Adds the `render` and `diff` subcommands to `cli`, bound to `render` and `diff`.
void register_render_commands(CLI::App& cli, RenderCliOptions& render, DiffCliOptions& diff, CLI::App** render_cmd,
                              CLI::App** diff_cmd);

}  // namespace upanel::app
