// Panel meshes: the surface description every body is made of, and its validity checks.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace upanel::geometry {

/// One trailing-edge segment: the edge (v0, v1) shared by an upper and a lower surface panel,
/// from which one wake strip is shed. Kutta condition: mu_wake = mu[upper] - mu[lower].
struct TrailingEdgeSegment {
  int upper_panel = -1;  ///< panel index on the upper (suction) side, touching the edge
  int lower_panel = -1;  ///< panel index on the lower side, touching the edge
  int v0 = -1;           ///< vertex index of one edge end
  int v1 = -1;           ///< vertex index of the other edge end
};

/// Vertex layout for faces: quads use all four columns, triangles have faces(f, 3) == -1.
inline constexpr int kNoVertex = -1;

/// A surface of flat-ish panels (quads and triangles) in its own frame.
/// Convention: vertices of a face are ordered counter-clockwise seen from outside the body,
/// so the right-hand normal (v2 - v0) x (v3 - v1) (triangles: (v1 - v0) x (v2 - v0)) points
/// into the fluid.
struct PanelMesh {
  Eigen::MatrixX3d vertices;                        ///< #V×3 [m], component/body frame
  Eigen::MatrixX4i faces;                           ///< #F×4 vertex indices, column 3 == kNoVertex for triangles
  Eigen::VectorXi component;                        ///< #F index into component_names
  std::vector<std::string> component_names;         ///< at least one entry
  Eigen::VectorXi strip;                            ///< #F spanwise strip index for section loads, -1 if none
  std::vector<TrailingEdgeSegment> trailing_edges;  ///< wake-shedding edges, ordered along the span

  [[nodiscard]] int num_faces() const { return static_cast<int>(faces.rows()); }
  [[nodiscard]] int num_vertices() const { return static_cast<int>(vertices.rows()); }
  [[nodiscard]] bool is_triangle(int f) const { return faces(f, 3) == kNoVertex; }
};

/// Options of the mesh checks.
struct MeshCheckOptions {
  /// Panels with area below this fraction of the mean panel area are degenerate. 1e-10: only
  /// truly collapsed panels fail; very small but real panels (cosine-spaced tips) pass.
  double min_relative_area = 1e-10;
  /// Vertices closer than this fraction of the bounding-box diagonal are merged before the
  /// topology check (generators may emit duplicate seam vertices).
  double merge_tolerance = 1e-9;
};

/// Result of check_mesh: empty problems means the mesh is closed, manifold, outward and
/// non-degenerate.
struct MeshCheckReport {
  std::vector<std::string> problems;  ///< each names the panel/edge, e.g. "panel 12: area 0 (degenerate)"
  double volume = 0.0;                ///< enclosed volume [m^3] (divergence theorem), > 0 when outward
  double area = 0.0;                  ///< total surface area [m^2]
  [[nodiscard]] bool ok() const { return problems.empty(); }
};

/// Checks closedness (every edge shared by exactly two faces, traversed in opposite
/// directions), consistent outward orientation (positive enclosed volume) and degenerate panels.
/// Works on a copy whose vertices closer than merge_tolerance x bounding-box diagonal are
/// merged (a quad with one collapsed edge then counts as a triangle); vertex indices in the
/// messages are the lowest original index of each merged cluster. Reports, in this order:
/// array sizes (component and strip must have #F entries or be empty), component ids without a
/// name, non-finite vertices, out-of-range indices, degenerate panels ("panel 12: area 0
/// (degenerate, ...)"; also corners collapsing onto < 3 vertices), open edges ("edge (a, b) of
/// panel f is open ..."), non-manifold edges ("edge (a, b) is non-manifold: shared by 3 panels
/// (...)"), inconsistently oriented neighbours ("panels 3 and 5 are inconsistently oriented
/// ..."), then per connected component with no edge problems: inside out (volume < 0) or no
/// volume; and trailing-edge segments whose panels do not contain both edge vertices.
/// volume sums all components (cone volumes about the bbox centre; a quad counts as the mean of
/// its two diagonal splits); area is the sum of 0.5 |(v2 - v0) x (v3 - v1)|.
[[nodiscard]] MeshCheckReport check_mesh(const PanelMesh& mesh, const MeshCheckOptions& options = {});

/// Throws InputError naming `what` (e.g. "body 'wing'") and the first problems if check fails:
/// one InputProblem with field = `what` and message "invalid panel mesh (N problems): p1; p2;
/// ... and K more" (the first 8 are quoted).
void require_valid_mesh(const PanelMesh& mesh, const std::string& what, const MeshCheckOptions& options = {});

/// Merges vertices closer than `tolerance` [m] and renumbers faces (duplicate seam vertices).
/// Each cluster keeps its lowest-index vertex (position included); surviving vertices keep
/// their relative order. A quad with exactly one collapsed edge becomes a triangle (same
/// orientation); faces are never removed, so per-face arrays and panel indices stay valid.
/// trailing_edges vertices are renumbered. tolerance 0 merges exact duplicates only; a negative
/// tolerance throws InputError.
void merge_close_vertices(PanelMesh& mesh, double tolerance);

/// Appends `part` (already placed in the common frame) to `mesh`, offsetting indices;
/// component names of `part` are appended and its component ids shifted. Strip values are
/// copied unchanged (renumber them before appending if strips must be unique), trailing-edge
/// panels and vertices are offset. An empty component/strip array is treated as all 0 / all -1;
/// a part without component names gets "component <k>".
void append_mesh(PanelMesh& mesh, const PanelMesh& part);

/// Applies x' = R x + t to all vertices.
void transform_mesh(PanelMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

}  // namespace upanel::geometry
