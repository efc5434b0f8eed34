// A plane's crossing of a panel mesh: the panels a surface line (a row of pressure taps, a
// section of a blade) passes through, ordered along it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "solver/geometry/mesh.hpp"

namespace upanel::geometry {

/// One panel a plane crosses.
struct CutPoint {
  int panel = 0;             ///< face index
  Eigen::Vector3d midpoint;  ///< [m] midpoint of the plane's crossing segment of the face
  double s = 0.0;            ///< [m] (midpoint - point) . along, along normalised in the plane
};

/// The faces of `mesh` that the plane through `point` with normal `normal` crosses, each once:
/// a face is crossed when its vertices lie on both sides, one on the plane counting as the
/// positive side, so a plane along mesh edges takes the faces on its negative side only.
/// With `side` non-zero only faces whose outward normal has n . side > 0 are kept (the upper
/// half of a centreline cut) and the points are ordered by s; with `side` zero the whole
/// closed section is kept, ordered around it (by angle about its centroid in the plane,
/// starting at the largest s). `along` is projected onto the plane and normalised; the caller
/// makes sure it is not parallel to `normal` and that `normal` is not zero.
[[nodiscard]] std::vector<CutPoint> plane_cut(const PanelMesh& mesh, const Eigen::Vector3d& point,
                                              const Eigen::Vector3d& normal, const Eigen::Vector3d& side,
                                              const Eigen::Vector3d& along);

}  // namespace upanel::geometry
