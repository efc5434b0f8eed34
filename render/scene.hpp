// Snapshot → drawable triangles: fields, ranges, bounds, normals and colours (CPU side, no GL).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "common/colour_range.hpp"
#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::render {

/// The per-panel quantity that colours the bodies.
enum class Field { Cp, Mu, Sigma, VelocityMagnitude };

/// "cp", "mu", "sigma", "velocity".
[[nodiscard]] std::string to_string(Field field);
/// Inverse of to_string (also "vmag", "|v|"); throws RenderOptionError naming `option`.
[[nodiscard]] Field field_from_string(const std::string& text, const std::string& option = "field");
/// Colour-bar name: "Cp", "mu", "sigma", "|V|".
[[nodiscard]] std::string field_name(Field field);
/// Unit for the colour bar ('^' raises the next character): "", "m^2/s", "m/s", "m/s".
[[nodiscard]] std::string field_unit(Field field);
/// The colour map a field gets when none is asked for: Coolwarm for signed fields, Viridis
/// for |V|.
[[nodiscard]] ColourMap default_colour_map(Field field);

/// Checks index ranges and array sizes (#F rows for kind, body_id and the arrays used); throws
/// RenderError naming the array and its size.
void validate_snapshot(const snapshot::Snapshot& snapshot);

/// Per-face values of `field` (#F); |velocity| row norms for VelocityMagnitude.
[[nodiscard]] Eigen::VectorXd field_values(const snapshot::Snapshot& snapshot, Field field);
/// Range of `field` over the faces of `kind`, min to max (empty when there are none).
[[nodiscard]] FieldRange field_range(const snapshot::Snapshot& snapshot, Field field, snapshot::PanelKind kind);
/// Values of `field` on the faces of `kind`, each weighted by its area [m^2]; non-finite values
/// left out. What ColourRangeSamples collects over the frames of a run.
[[nodiscard]] std::vector<WeightedValue> field_samples(const snapshot::Snapshot& snapshot, Field field,
                                                       snapshot::PanelKind kind);
/// The automatic colour range of `field` over the faces of `kind` of this snapshot alone
/// (common/colour_range.hpp: area-weighted, singular panels left out; empty when there are
/// no faces of `kind`).
[[nodiscard]] FieldRange automatic_range(const snapshot::Snapshot& snapshot, Field field, snapshot::PanelKind kind,
                                         const ColourRangeRule& rule = {});
/// The colour range of a ColourRange (min, max), dropping the data extremes.
[[nodiscard]] FieldRange to_field_range(const ColourRange& range);
/// Box of the vertices of the faces of `kind` [m], world frame.
[[nodiscard]] Bounds panel_bounds(const snapshot::Snapshot& snapshot, snapshot::PanelKind kind);
/// Box of every vertex used by a face [m].
[[nodiscard]] Bounds scene_bounds(const snapshot::Snapshot& snapshot);
/// Reference point of body `body_id` [m]: mean of the vertices its body panels use. Throws
/// RenderOptionError when the body has no panels in this snapshot.
[[nodiscard]] Eigen::Vector3d body_reference_point(const snapshot::Snapshot& snapshot, int body_id);

/// Floats per vertex of a TriangleMesh: position (3), normal (3), colour RGBA (4), edge
/// coordinates (3; barycentric, with hidden quad diagonals set to 1).
inline constexpr int kFloatsPerVertex = 13;

/// Non-indexed triangles, interleaved as kFloatsPerVertex floats per vertex, positions
/// relative to `origin` [m] so single precision keeps sub-micrometre detail far from 0.
struct TriangleMesh {
  std::vector<float> data;
  [[nodiscard]] int vertex_count() const { return static_cast<int>(data.size() / kFloatsPerVertex); }
};

/// How faces of one kind become triangles.
struct MeshStyle {
  Eigen::VectorXd values;  ///< #F value per face (only rows of the selected kind are read)
  FieldRange range;        ///< maps values to [0, 1]
  double centre = std::numeric_limits<double>::quiet_NaN();  ///< see colour_position
  ColourMap colour_map = ColourMap::Coolwarm;
  float alpha = 1.0f;              ///< stored in the colour's A
  bool smooth_values = false;      ///< interpolate values to vertices (area-weighted) instead of flat panels
  double crease_angle_deg = 40.0;  ///< neighbouring panels bent more than this keep a sharp edge
};

/// Triangles of the faces of `kind` (quads split along the 0–2 diagonal, which is hidden from
/// edge drawing). When `sort_eye` is finite the faces are ordered far to near as seen from it
/// (for translucent drawing); else in face order.
[[nodiscard]] TriangleMesh build_mesh(const snapshot::Snapshot& snapshot, snapshot::PanelKind kind,
                                      const MeshStyle& style, const Eigen::Vector3d& origin,
                                      const Eigen::Vector3d& sort_eye, const Eigen::Vector3d& sort_forward);

}  // namespace upanel::render
