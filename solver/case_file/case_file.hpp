// A case file as read: the simulation input, what the run writes and what it is compared with,
// and the resolved YAML echo. Only app/ handles the whole of it; the solver takes `input`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "solver/simulation_input.hpp"

namespace upanel::case_file {

/// One view of `output.render.views`: its own frames/NAME/ and animation_NAME.mp4.
struct RenderViewSpec {
  std::string name;            ///< directory and file name part; defaults to the camera
  std::string camera = "iso";  ///< iso, top, side, front
  std::string field;           ///< cp, mu, sigma, velocity; "" = the render's field
  /// Where camera and field were written (message empty), so the app, which checks these words
  /// against the renderer's, names the place in the case file.
  InputProblem camera_at, field_at;
};

/// Frames and an animation rendered at the end of `upanel run` (the same as running
/// `upanel render` with these options; docs/rendering.md).
struct RenderRequest {
  bool enabled = false;        ///< render at the end of the run
  std::string camera = "iso";  ///< iso, top, side, front (the single view when `views` is empty)
  /// Several views, each into frames/NAME/ and animation_NAME.mp4; empty: one view `camera`
  /// into frames/ and animation.mp4.
  std::vector<RenderViewSpec> views;
  std::string field = "cp";          ///< cp, mu, sigma, velocity
  InputProblem camera_at, field_at;  ///< where camera and field were written (see RenderViewSpec)
  int width = 1280;                  ///< [pixels]
  int height = 720;                  ///< [pixels]
  int every = 1;                     ///< render every k-th snapshot (and the last)
  bool video = true;                 ///< also encode animation.mp4 (unsteady runs)
  double fps = 0.0;                  ///< video frame rate [1/s], (0, 240]; 0 = automatic
  /// Framing keeps the wake within this many body-box diagonals (< 0: the whole wake);
  /// absent: the renderer's default (2 for animations).
  std::optional<double> wake_extent;
};

/// What the run writes.
struct OutputOptions {
  std::string directory;   ///< run directory; "" = runs/<case name> under the working directory
  int snapshot_every = 1;  ///< write a .vtp every k steps (the first and last always), >= 1
  RenderRequest render;    ///< frames/animation at the end of the run
  bool report = true;      ///< write report.html at the end of the run
};

/// A reference curve the run is compared with (written to validation.json for the report):
/// the measured curve is x = x_scale t + x_offset, y = y_scale value + y_offset of the loads
/// column `against`, optionally divided by that column's value in a steady solve of the case.
struct ValidationSpec {
  std::string name;       ///< plot title
  std::string reference;  ///< absolute path of the reference CSV (header row, # comments)
  std::string x_column, y_column;
  std::string against;  ///< snapshot::measured_curve's name: "wing.CL", "cut:NAME", "chordwise:..."
  double x_scale = 1.0, x_offset = 0.0, y_scale = 1.0, y_offset = 0.0;
  bool normalise_by_steady = false;      ///< divide by `against` of a steady solve (C_L(inf))
  double x_min = -1e300, x_max = 1e300;  ///< range compared and shown
  double tolerance = 0.0;                ///< > 0: a check that the largest error over the range <= tolerance
  enum class Error { Relative, Absolute } error_kind = Error::Relative;  ///< |y/y_ref - 1| or |y - y_ref|
  std::string x_label = "x", y_label = "y", reference_label = "reference", source;
  /// The reference curve, read from columns x_column and y_column when the case is parsed (so
  /// a bad cell is bad input before any solving): x strictly increasing, every value finite.
  std::vector<double> reference_x, reference_y;
};

/// The whole case file; sections.csv and probes.csv are asked for in input (section_loads,
/// probes), since the solver computes them.
struct CaseFile {
  std::string name;  ///< identifier: [A-Za-z0-9_-]+
  std::string description;
  std::string source_file;  ///< path of the case file as given ("" when parsed from a string)
  solver::SimulationInput input;
  OutputOptions output;
  std::vector<ValidationSpec> validation;  ///< reference curves (validation.json)
  std::string resolved_yaml;               ///< the case with every default filled in, as YAML text
};

}  // namespace upanel::case_file
