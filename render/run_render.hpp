// Rendering a whole run: fixed colour ranges and framing over all frames, PNGs and a video.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::render {

/// Options of `upanel render` (docs/rendering.md lists them with the CLI flags).
struct AnimationOptions {
  RenderStyle style;
  CameraOptions camera;
  /// Name of the body the camera follows (translating with its mean vertex); "" = fixed camera.
  std::string follow_body;
  /// How much wake the automatic framing keeps in view: the bodies' box grown by this many
  /// box diagonals, intersected with the wake's box. Negative: the whole wake. Absent: 2 for
  /// an animation (the starting vortex stays in view over a few chords of travel), 0.2 for a
  /// run with a single snapshot (a steady solve, whose fixed wake is tens of spans long and
  /// would shrink the bodies to a dot).
  std::optional<double> wake_frame_extent;
  int every = 1;  ///< render every k-th snapshot (the last one always), k ≥ 1
  /// > 0: instead of an animation over time, this many frames of the last snapshot with the
  /// camera orbiting 360° (a turntable for steady runs).
  int turntable_frames = 0;
  bool video = false;  ///< also encode animation.mp4 from the frames
  /// Video frame rate [1/s], (0, 240]; 0 = automatic (video_fps): a short run's few frames
  /// would otherwise flash by in a fraction of a second.
  double fps = 0.0;
  /// Fixed body colour range, kept as it is; absent: style.range_rule over the panels of all
  /// rendered frames together, except those of steps 0 and 1 (the impulsive start) when later
  /// ones are rendered (ColourRangeSamples).
  std::optional<FieldRange> body_range;
  std::optional<FieldRange> wake_range;  ///< fixed wake mu range; absent: as the body's, over wake panels
  bool annotate = true;                  ///< case name, time, step and loads in the corner
  /// loads.csv columns written in the annotation, e.g. "wing.CL". Empty: every BODY.CL column.
  std::vector<std::string> loads;
  std::string frames_dir = "frames";         ///< relative to the output directory
  std::string video_name = "animation.mp4";  ///< relative to the output directory
};

/// Checks every option (and the style); throws RenderOptionError naming the offending one.
/// The automatic frame rate of a video of `frames` frames: the frames over 5 s, rounded down,
/// between 1 and 25 per second, so a default animation lasts at least about 5 s (11 frames
/// of an impulsive start: 2 fps, 5.5 s) and a long one plays at 25 fps.
[[nodiscard]] double video_fps(int frames);

void validate_animation_options(const AnimationOptions& options);

/// Where the frames of an animation come from.
struct SnapshotSequence {
  int count = 0;                                ///< number of snapshots
  std::function<snapshot::Snapshot(int)> load;  ///< the i-th snapshot, 0 ≤ i < count
  /// Annotation lines of a frame; absent: title "" and "t = … s   step …".
  std::function<FrameAnnotation(const snapshot::Snapshot&)> annotate;
};

/// What was rendered.
struct AnimationResult {
  int frames = 0;
  std::vector<std::string> frame_files;  ///< relative to the output directory, in order
  std::string video_file;                ///< relative to the output directory; "" when none
  std::string video_codec;               ///< "h264" or "mjpeg"
  double video_fps = 0.0;                ///< the frame rate it was encoded at [1/s]
  std::vector<std::string> warnings;     ///< for the app to print (e.g. the MJPEG fallback)
  FieldRange body_range;                 ///< colour ranges used
  FieldRange wake_range;
  FieldRange body_values;  ///< lowest and highest value over the frames the ranges were chosen from
  FieldRange wake_values;
  std::string gl_version;
  std::string gl_renderer;
  double render_seconds = 0.0;  ///< GL and overlay
  double write_seconds = 0.0;   ///< PNG and video encoding
  /// (name, relative path) pairs for the manifest: {"frames", "frames"}, {"animation", "animation.mp4"}.
  std::vector<std::pair<std::string, std::string>> products;
};

/// Called after each frame with (frames done, frames in all).
using ProgressCallback = std::function<void(int, int)>;

/// Renders a sequence into `output_dir` (frames_dir/step_NNNNNN.png or turntable_NNNN.png,
/// and the video). Two passes: the first computes colour ranges and the framing box over
/// every selected snapshot, so neither changes between frames. Stale frames of an earlier
/// render in frames_dir are removed. Throws RenderOptionError, RenderError, ImageIoError.
[[nodiscard]] AnimationResult render_sequence(const SnapshotSequence& sequence, const std::string& output_dir,
                                              const AnimationOptions& options, const ProgressCallback& progress = {});

/// One of several views of a run (`upanel render --camera top --camera iso`, or a case's
/// `output.render.views`).
struct RenderView {
  /// Letters, digits, '_' and '-': the view renders into frames/NAME/ and animation_NAME.mp4
  /// and is recorded as files."frames.NAME" and files."animation.NAME". "" = the single-view
  /// layout: frames/ and animation.mp4, files.frames and files.animation.
  std::string name;
  AnimationOptions options;  ///< frames_dir and video_name are set from the name
};

/// What one view rendered.
struct ViewResult {
  std::string name;
  AnimationResult result;
};

/// True for a valid view name (non-empty; letters, digits, '_', '-').
[[nodiscard]] bool is_valid_view_name(const std::string& name);

/// Renders every view of a run directory into itself (see RenderView for the layout) and
/// records the products in its manifest.json. Entries of earlier renders that this one does
/// not replace (frames, animation, frames.NAME, animation.NAME) are set to "" (no product),
/// so the report shows what was rendered last. Progress counts the frames of all views.
/// Throws what render_run throws, and RenderOptionError for bad or duplicate view names.
[[nodiscard]] std::vector<ViewResult> render_run_views(const std::string& run_dir, std::vector<RenderView> views,
                                                       const ProgressCallback& progress = {});

/// Renders a run directory (manifest.json, loads.csv, snapshots.pvd, snapshots/*.vtp) into
/// itself and records the products in its manifest.json; annotations show the case name,
/// time, step and the chosen loads. Throws IoError
/// (snapshot module) for unreadable run files and what render_sequence throws.
[[nodiscard]] AnimationResult render_run(const std::string& run_dir, const AnimationOptions& options,
                                         const ProgressCallback& progress = {});

}  // namespace upanel::render
