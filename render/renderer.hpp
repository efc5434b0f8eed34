// Snapshot → Image: the frame renderer (OSMesa/llvmpipe behind a GL-free interface).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "render/image.hpp"
#include "render/overlay.hpp"
#include "render/scene.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::render {

/// How wakes are drawn.
enum class WakeStyle {
  Surface,    ///< translucent sheets coloured by mu, with their panel edges
  Filaments,  ///< only the panel edges (the vortex-ring filaments) as lines coloured by mu
  Hidden,     ///< not drawn
};

/// "surface", "filaments", "none".
[[nodiscard]] std::string to_string(WakeStyle style);
/// Inverse of to_string (also "hidden"); throws RenderOptionError naming `option`.
[[nodiscard]] WakeStyle wake_style_from_string(const std::string& text, const std::string& option = "wake");

/// Everything about the look of a frame except the camera and the colour ranges.
struct RenderStyle {
  int width = 1280;                                ///< [pixels], 16–8192; even sizes suit H.264 (yuv420p needs even)
  int height = 720;                                ///< [pixels], 16–8192
  Field field = Field::Cp;                         ///< colours the bodies
  std::optional<ColourMap> colour_map;             ///< absent: default_colour_map(field)
  ColourMap wake_colour_map = ColourMap::Viridis;  ///< sequential: distinct from the body's diverging map
  WakeStyle wake = WakeStyle::Surface;
  double wake_opacity = 0.55;  ///< [0, 1]: translucent enough to see the body behind the sheet
  bool body_edges = true;      ///< panel edges on bodies (thin, darkened)
  bool wake_edges = true;      ///< panel edges on wake sheets (Surface style)
  bool smooth_field = false;   ///< interpolate the field across panels instead of flat panel colours
  /// How an automatic colour range leaves out the handful of singular panels a panel method
  /// produces (area_fraction in [0, 0.25); fence >= 0, 0 or infinity: none). The same rule
  /// colours the report's 3-D view.
  ColourRangeRule range_rule;
  /// With a diverging map (coolwarm) and a range spanning 0, put its neutral middle at 0
  /// (two-slope scale): suction blue, pressure red, whatever the range's lopsidedness.
  bool centre_at_zero = true;
  double crease_angle_deg = 40.0;  ///< sharper bends (trailing edges, tips) stay sharp in the shading
  /// MSAA samples: 0 or 1 off, else 2–8 (clamped to the driver's maximum, 4 on llvmpipe).
  int samples = 4;
  bool dark_background = false;  ///< white by default (prints and reports); dark for slides
  bool colour_bars = true;       ///< the body field's bar, and the wake's when a wake is drawn
  /// Panel-edge line width [pixels]; 0: automatic (1 px per 720 px of height, at least 0.8).
  double line_width = 0.0;
};

/// Checks ranges of every field of `style`; throws RenderOptionError naming the field.
void validate_style(const RenderStyle& style);

/// Width/height of the part of the image the 3-D view is framed in (left of the colour-bar
/// strip when colour bars are drawn): pass it to frame_camera.
[[nodiscard]] double framing_aspect(const RenderStyle& style);

/// Colour ranges of one frame (fixed over an animation by the caller).
struct FrameRanges {
  FieldRange body;  ///< of style.field over body panels; empty: this snapshot's own range
  FieldRange wake;  ///< of mu over wake panels; empty: this snapshot's own range
};

/// Draws snapshots offscreen. Owns an OSMesa context (created in the constructor); use one
/// Renderer per thread. Output is deterministic for the same input, options, Mesa build and
/// CPU (docs/rendering.md explains what to pin).
class Renderer {
 public:
  /// Creates the GL context. Throws RenderError when OSMesa offers no core profile ≥ 3.3.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  /// Renders one frame: shaded bodies, wake, colour bars and annotation. The camera's clip
  /// planes are fitted to the snapshot. Throws RenderOptionError for bad options, RenderError
  /// for malformed snapshots or GL failures.
  [[nodiscard]] Image render(const snapshot::Snapshot& snapshot, const Camera& camera, const RenderStyle& style,
                             const FrameRanges& ranges = {}, const FrameAnnotation& annotation = {});

  /// GL_VERSION of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  [[nodiscard]] std::string gl_version() const;
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  [[nodiscard]] std::string gl_renderer() const;
  /// The largest MSAA sample count the context offers.
  [[nodiscard]] int max_samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace upanel::render
