// World-frame panel geometry in struct-of-arrays form, as the influence kernels need it.
#pragma once

#include <Eigen/Core>

namespace upanel::kernels {

/// Geometry of N flat panels (quads or triangles). Non-planar quads are projected onto the
/// plane through their centroid normal to (d1 x d2) (Katz & Plotkin §12.1 style), so each
/// panel is treated as flat.
struct PanelSet {
  Eigen::MatrixX3d centroid;    ///< #N×3 [m] area centroid (of the projected panel), world frame
  Eigen::MatrixX3d normal;      ///< #N×3 unit normal, into the fluid for body panels
  Eigen::MatrixX3d l;           ///< #N×3 unit in-plane axis (centroid -> midpoint of edge 1-2 direction)
  Eigen::MatrixX3d m;           ///< #N×3 unit in-plane axis, m = normal x l
  Eigen::VectorXd area;         ///< #N [m^2]
  Eigen::VectorXd radius;       ///< #N [m] largest centroid-to-corner distance
  Eigen::MatrixXd corners;      ///< #N×12 [m] world corners as given, not projected (x0 y0 z0 x1 ... z3);
                                ///< triangle: corner 3 = corner 2. Doublet vortex rings run through these,
                                ///< so neighbouring rings share edges exactly.
  Eigen::MatrixXd local;        ///< #N×8 [m] projected corners in (l, m) coordinates about the centroid
                                ///< (x0 y0 x1 y1 ... y3); the exact potentials integrate this flat polygon
  Eigen::VectorXi num_corners;  ///< #N 3 or 4

  [[nodiscard]] int size() const { return static_cast<int>(area.size()); }
};

/// Builds a PanelSet from world-frame vertices (#V×3) and faces (#F×4, column 3 == -1 for
/// triangles). Vertex order counter-clockwise about the desired normal. The projection plane
/// passes through the mean of the corners. A panel collapsed to a line or point gets area 0 and
/// an arbitrary orthonormal frame, so it has no influence. Throws InputError for a vertex index
/// out of range.
[[nodiscard]] PanelSet make_panel_set(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX4i& faces);

}  // namespace upanel::kernels
