// Surface import (STL/OBJ/OFF/PLY), isotropic remeshing, mesh quality and an AABB-tree surface
// locator; CGAL does the work in remesh_cgal.cpp, this header exposes std + Eigen only (R1/R4).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "solver/geometry/mesh.hpp"

namespace upanel::surface {

/// Options of import_surface.
struct SurfaceImportOptions {
  /// Uniform factor applied to every vertex coordinate [-] (file units -> m). 1: files are in
  /// metres; e.g. 0.001 for files in millimetres. Must be finite and > 0.
  double scale = 1.0;
  /// When the closed surface encloses a negative volume (normals pointing inwards), flip every
  /// face and add a note instead of failing. true: inverted exports are common and harmless.
  bool fix_orientation = true;
  /// Vertices closer than this fraction of the bounding-box diagonal are merged on import
  /// (STL stores every triangle with its own copies of the corners). 1e-9: merges exact and
  /// round-off duplicates only, never distinct nearby vertices.
  double merge_tolerance = 1e-9;
  /// Faces with area below this fraction of the mean face area are degenerate (an error).
  /// 1e-10: same criterion as check_mesh.
  double min_relative_area = 1e-10;
  /// Run the self-intersection test (O(F log F) with an AABB tree). true: an intersecting
  /// surface gives a singular panel system, so catch it at import time.
  bool check_self_intersections = true;
  /// Name given to the single component of the imported mesh ("" -> file stem).
  std::string component_name;
};

/// Reads a closed surface from `path`; the format is chosen by the (case-insensitive)
/// extension: .stl (ASCII and binary), .obj, .off, .ply (ASCII and binary). Polygons with more
/// than three corners are fan-triangulated (the output holds triangles only; planar quads
/// could be kept but the remesher and the locator want triangles anyway). Vertices are scaled by
/// options.scale and merged (merge_tolerance). Checks, in this order: readable, non-empty,
/// finite coordinates, no degenerate faces, closed (every edge shared by two faces), edge-
/// manifold, consistently oriented, no self-intersections, outward (positive volume; flipped
/// with a note in `notes` when fix_orientation, else an error).
/// Output: vertices #V×3 [m], triangles (faces(f, 3) == kNoVertex), component = 0, strip = -1,
/// no trailing edges, one component name.
/// Throws InputError (field = the path) naming what is wrong and where (face / edge / vertex
/// indices, 0-based, in the file's order after merging; count of offending items); IoError
/// when the file does not exist or cannot be opened.
[[nodiscard]] geometry::PanelMesh import_surface(const std::string& path, const SurfaceImportOptions& options = {},
                                                 std::vector<std::string>* notes = nullptr);

/// Box in which the remeshing target edge length is divided by `factor`.
struct RefineBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  ///< min corner [m], mesh frame
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();  ///< max corner [m], mesh frame (hi >= lo componentwise)
  double factor = 1.0;                           ///< > 0; 2 halves the edge length inside (about 4x the panel density)
};

/// Options of remesh_surface. Exactly one of target_edge and target_panels must be > 0.
struct RemeshOptions {
  /// Target edge length [m] outside refine boxes. 0: use target_panels instead.
  double target_edge = 0.0;
  /// Target number of triangles; the edge length is iterated until the count is within
  /// panel_tolerance of it. 0: use target_edge instead.
  int target_panels = 0;
  /// Relative tolerance on the triangle count when target_panels is set [-]. 0.05: a few
  /// remeshing passes get there; tighter targets would just oscillate.
  double panel_tolerance = 0.05;
  /// Edges whose dihedral angle exceeds this [deg] are sharp features: kept (constrained) so
  /// trailing edges, cylinder/cap rims and box edges survive. 30: smooth curvature of
  /// reasonably fine inputs stays well below, real corners above. Range (0, 180).
  double feature_angle_deg = 30.0;
  /// Boxes with a locally finer target (the smallest edge of all boxes containing an edge
  /// midpoint wins).
  std::vector<RefineBox> refine;
  /// Split/collapse/flip/smooth/project passes of CGAL's isotropic remeshing. 5: converges for
  /// inputs not too far from the target; more passes improve angles only marginally.
  int iterations = 5;
  /// Maximum number of remeshing runs when searching the edge length for target_panels. 8:
  /// the area-based first guess is usually within 10 %, one or two corrections suffice.
  int max_count_iterations = 8;
  /// After remeshing, move every vertex along its (area-weighted) vertex normal by one common
  /// offset [m] so that the enclosed volume equals the input's. The remeshed vertices lie on the
  /// input surface, so flat triangles cut chords through it and lose volume ~ (edge / radius)^2
  /// (about 8 % for ~500 triangles on a slender fuselage); the offset removes that bias and, on
  /// smooth bodies, leaves the area close to the input's as well. false: vertices stay exactly on
  /// the input surface (imported geometry and sharp edges reproduced exactly).
  bool preserve_volume = false;
};

/// Isotropic remeshing (CGAL Polygon Mesh Processing) to a target edge length or a target
/// triangle count, keeping sharp feature edges (dihedral > feature_angle_deg) and refining
/// inside boxes; vertices are projected back onto the input surface. Input: closed, outward
/// PanelMesh (quads are split along the v0-v2 diagonal, vertices are merged). Output: closed,
/// outward triangle PanelMesh (see preserve_volume), one component named after the input's first component,
/// strip = -1, no trailing edges. Throws InputError for bad options or an invalid input mesh.
[[nodiscard]] geometry::PanelMesh remesh_surface(const geometry::PanelMesh& mesh, const RemeshOptions& options);

/// Summary statistics of a panel mesh (quads and triangles).
struct MeshQuality {
  int panels = 0;                 ///< number of faces
  int vertices = 0;               ///< number of vertices
  double area = 0.0;              ///< total area [m^2]
  double volume = 0.0;            ///< enclosed volume [m^3] (> 0 when outward; meaningful if closed)
  double area_ratio = 0.0;        ///< max / min panel area [-]
  double max_aspect_ratio = 0.0;  ///< max over panels of longest edge / shortest edge [-]
  double min_angle_deg = 0.0;     ///< smallest corner angle of any panel [deg]
  double mean_edge = 0.0;         ///< mean edge length [m] (each face's edges, shared edges twice)
};

/// Computes MeshQuality; an empty mesh gives all zeros.
[[nodiscard]] MeshQuality mesh_quality(const geometry::PanelMesh& mesh);

/// Writes the mesh for inspection: .obj (Wavefront, 1-based indices, quads kept) or .vtp (VTK
/// XML PolyData, ASCII, cell data "component"), chosen by extension. Throws InputError for an
/// unknown extension, IoError when the file cannot be written.
void write_surface(const geometry::PanelMesh& mesh, const std::string& path);

/// AABB tree over closed body surfaces (world-frame triangles), e.g. for keeping wake points
/// outside bodies. Build once per step; every query is const and thread-safe (usable inside
/// OpenMP loops concurrently). Several disjoint closed bodies may be put in one build.
class SurfaceLocator {
 public:
  SurfaceLocator();
  ~SurfaceLocator();
  SurfaceLocator(SurfaceLocator&&) noexcept;
  SurfaceLocator& operator=(SurfaceLocator&&) noexcept;
  SurfaceLocator(const SurfaceLocator&) = delete;
  SurfaceLocator& operator=(const SurfaceLocator&) = delete;

  /// vertices #V×3 [m], faces #F×4 (column 3 == kNoVertex for triangles; quads are split
  /// along v0-v2, face indices reported by nearest() are the input rows). The surface must be
  /// closed and outward (not checked, for speed: check_mesh before). Replaces any previous build.
  /// Empty input gives an empty locator. Throws InputError for out-of-range indices (the
  /// previous build is then kept).
  void build(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX4i& faces);

  /// True when nothing is built (then inside() is false and nearest() throws std::logic_error).
  [[nodiscard]] bool empty() const;

  /// True when p [m] is strictly inside the closed surface (points on the boundary: false).
  [[nodiscard]] bool inside(const Eigen::Vector3d& p) const;

  /// Closest point of the surface to a query point.
  struct Nearest {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< closest surface point [m]
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< outward unit normal of that face (triangle) [-]
    double distance = 0.0;                             ///< |p - point| [m], unsigned
    int face = -1;                                     ///< row of `faces` passed to build()
  };

  /// Closest point of the surface to p [m].
  [[nodiscard]] Nearest nearest(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace upanel::surface
