// Frame composition: snapshot → triangle batches → GL → pixels → overlay.
#include "render/renderer.hpp"

#include <cmath>
#include <limits>

#include "render/errors.hpp"
#include "render/gl_osmesa.hpp"

namespace upanel::render {
namespace {

constexpr int kMinSize = 16;
constexpr int kMaxSize = 8192;
constexpr int kMaxSamples = 8;
// Edges are the panel colour pulled this far towards black: visible, but not louder than
// the field they sit on.
constexpr float kBodyEdgeDarkening = 0.45f;
constexpr float kWakeEdgeDarkening = 0.5f;
constexpr float kWakeEdgeLightening = 0.45f;
// Edge lines are drawn more opaque than the sheet so the panelling reads through it.
constexpr float kWakeEdgeExtraOpacity = 0.35f;
// Filament lines are a little wider than panel edges: they are the only thing drawn.
constexpr double kFilamentWidthFactor = 1.4;

bool has_kind(const snapshot::Snapshot& s, snapshot::PanelKind kind) {
  for (int f = 0; f < s.num_faces(); ++f)
    if (s.kind(f) == static_cast<int>(kind)) return true;
  return false;
}

}  // namespace

std::string to_string(WakeStyle style) {
  switch (style) {
    case WakeStyle::Surface: return "surface";
    case WakeStyle::Filaments: return "filaments";
    case WakeStyle::Hidden: return "none";
  }
  return "surface";
}

WakeStyle wake_style_from_string(const std::string& text, const std::string& option) {
  if (text == "surface") return WakeStyle::Surface;
  if (text == "filaments") return WakeStyle::Filaments;
  if (text == "none" || text == "hidden") return WakeStyle::Hidden;
  throw RenderOptionError(option + ": '" + text + "' is not one of surface, filaments, none");
}

void validate_style(const RenderStyle& style) {
  const auto size_ok = [](int v) { return v >= kMinSize && v <= kMaxSize; };
  if (!size_ok(style.width) || !size_ok(style.height))
    throw RenderOptionError("size: " + std::to_string(style.width) + "x" + std::to_string(style.height) +
                            " is outside 16x16 .. 8192x8192");
  if (!(style.wake_opacity >= 0.0 && style.wake_opacity <= 1.0))
    throw RenderOptionError("wake opacity: " + std::to_string(style.wake_opacity) + " is outside [0, 1]");
  if (style.samples < 0 || style.samples > kMaxSamples)
    throw RenderOptionError("msaa: " + std::to_string(style.samples) + " samples is outside 0..8");
  if (!(style.crease_angle_deg >= 0.0 && style.crease_angle_deg <= 180.0))
    throw RenderOptionError("crease angle: " + std::to_string(style.crease_angle_deg) + " deg is outside [0, 180]");
  if (!(style.range_rule.area_fraction >= 0.0 && style.range_rule.area_fraction < 0.25))
    throw RenderOptionError("range area fraction: " + std::to_string(style.range_rule.area_fraction) +
                            " is outside [0, 0.25)");
  if (!(style.range_rule.fence >= 0.0))
    throw RenderOptionError("range fence: " + std::to_string(style.range_rule.fence) + " must be >= 0");
  if (!(style.line_width >= 0.0 && style.line_width <= 20.0))
    throw RenderOptionError("line width: " + std::to_string(style.line_width) + " px is outside [0, 20]");
}

double framing_aspect(const RenderStyle& style) {
  const int strip = style.colour_bars ? colour_bar_strip_width(style.width, style.height) : 0;
  return static_cast<double>(style.width - strip) / style.height;
}

struct Renderer::Impl {
  GlContext gl;
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

std::string Renderer::gl_version() const { return impl_->gl.version(); }
std::string Renderer::gl_renderer() const { return impl_->gl.renderer(); }
int Renderer::max_samples() const { return impl_->gl.max_samples(); }

Image Renderer::render(const snapshot::Snapshot& snapshot, const Camera& camera, const RenderStyle& style,
                       const FrameRanges& ranges, const FrameAnnotation& annotation) {
  validate_style(style);
  validate_snapshot(snapshot);

  Camera cam = camera;
  cam.fit_clip_planes(scene_bounds(snapshot));
  const Eigen::Vector3d origin = cam.target;
  Camera local = cam;
  local.eye -= origin;
  local.target -= origin;
  // With colour bars the view is framed left of their strip: an off-centre projection maps
  // the camera's frustum onto that part of the image.
  const double aspect = framing_aspect(style);
  const double used = aspect * style.height / style.width;
  Eigen::Matrix4d lens = Eigen::Matrix4d::Identity();
  lens(0, 0) = used;
  lens(0, 3) = used - 1.0;
  const Eigen::Vector3d forward = (cam.target - cam.eye).normalized();
  const Eigen::Vector3d no_sort = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double line_width = style.line_width > 0.0 ? style.line_width : std::max(0.8, style.height / 720.0);

  GlFrame frame;
  frame.width = style.width;
  frame.height = style.height;
  frame.samples = style.samples;
  frame.background =
      style.dark_background ? Eigen::Vector3f(0.094f, 0.102f, 0.122f) : Eigen::Vector3f(1.0f, 1.0f, 1.0f);
  frame.view = local.view_matrix().cast<float>();
  frame.projection = (lens * local.projection_matrix(aspect)).cast<float>();

  std::vector<ColourBar> bars;
  TriangleMesh body_mesh;
  TriangleMesh wake_mesh;
  if (has_kind(snapshot, snapshot::PanelKind::Body)) {
    MeshStyle ms;
    ms.values = field_values(snapshot, style.field);
    ms.range =
        (ranges.body.empty() ? automatic_range(snapshot, style.field, snapshot::PanelKind::Body, style.range_rule)
                             : ranges.body)
            .widened();
    ms.colour_map = style.colour_map ? *style.colour_map : default_colour_map(style.field);
    if (style.centre_at_zero && is_diverging(ms.colour_map)) ms.centre = 0.0;
    ms.smooth_values = style.smooth_field;
    ms.crease_angle_deg = style.crease_angle_deg;
    body_mesh = build_mesh(snapshot, snapshot::PanelKind::Body, ms, origin, no_sort, forward);
    GlBatch batch;
    batch.mesh = &body_mesh;
    batch.mode = BatchMode::Opaque;
    batch.edges = style.body_edges;
    batch.edge_width_px = static_cast<float>(line_width);
    batch.edge_tint = Eigen::Vector3f::Zero();
    batch.edge_tint_amount = kBodyEdgeDarkening;
    frame.batches.push_back(batch);
    const FieldRange all = field_range(snapshot, style.field, snapshot::PanelKind::Body);
    bars.push_back(ColourBar{field_name(style.field), field_unit(style.field), ms.range, ms.colour_map, ms.centre,
                             (all.min < ms.range.min), (all.max > ms.range.max), all.min, all.max});
  }
  if (style.wake != WakeStyle::Hidden && has_kind(snapshot, snapshot::PanelKind::Wake)) {
    MeshStyle ms;
    ms.values = field_values(snapshot, Field::Mu);
    ms.range = (ranges.wake.empty() ? automatic_range(snapshot, Field::Mu, snapshot::PanelKind::Wake, style.range_rule)
                                    : ranges.wake)
                   .widened();
    ms.colour_map = style.wake_colour_map;
    if (style.centre_at_zero && is_diverging(ms.colour_map)) ms.centre = 0.0;
    ms.alpha = static_cast<float>(style.wake_opacity);
    ms.smooth_values = style.smooth_field;
    ms.crease_angle_deg = style.crease_angle_deg;
    const bool sheet = style.wake == WakeStyle::Surface;
    wake_mesh = build_mesh(snapshot, snapshot::PanelKind::Wake, ms, origin, sheet ? cam.eye : no_sort, forward);
    GlBatch batch;
    batch.mesh = &wake_mesh;
    if (sheet) {
      batch.mode = BatchMode::Translucent;
      batch.edges = style.wake_edges;
      batch.edge_width_px = static_cast<float>(line_width);
      batch.edge_alpha = std::min(1.0f, static_cast<float>(style.wake_opacity) + kWakeEdgeExtraOpacity);
    } else {
      batch.mode = BatchMode::EdgesOnly;
      batch.edges = true;
      batch.edge_width_px = static_cast<float>(kFilamentWidthFactor * line_width);
    }
    batch.edge_tint = style.dark_background ? Eigen::Vector3f::Ones() : Eigen::Vector3f::Zero();
    batch.edge_tint_amount = style.dark_background ? kWakeEdgeLightening : kWakeEdgeDarkening;
    if (!sheet) batch.edge_tint_amount *= 0.4f;
    frame.batches.push_back(batch);
    const FieldRange all = field_range(snapshot, Field::Mu, snapshot::PanelKind::Wake);
    bars.push_back(ColourBar{"wake mu", "m^2/s", ms.range, ms.colour_map, ms.centre, (all.min < ms.range.min),
                             (all.max > ms.range.max), all.min, all.max});
  }

  if (!style.colour_bars) bars.clear();
  // The scene stops at the bars' strip: a long wake ends at its edge instead of running on
  // behind the bars, as a plot ends at its axes beside a legend.
  frame.scene_width = scene_width(style.width, style.height, bars);
  Image image = impl_->gl.draw(frame);
  draw_overlay(image, bars, annotation, style.dark_background);
  return image;
}

}  // namespace upanel::render
