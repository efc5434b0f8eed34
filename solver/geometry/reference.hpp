// Reference lengths and areas of shapes, from which a body's default reference values come:
// profiles of revolution, wing planforms and closed panel meshes.
#pragma once

#include <Eigen/Core>
#include <utility>

#include "solver/geometry/mesh.hpp"
#include "solver/geometry/wing.hpp"

namespace upanel::geometry {

/// Size of a body of revolution (or of a mesh taken as one about x).
struct RevolutionStats {
  double length = 0.0;      ///< [m] along the axis
  double max_radius = 0.0;  ///< [m]
  double centroid_x = 0.0;  ///< [m] volume centroid on the axis
};

/// Length, largest radius and volume centroid (x) of a piecewise-linear profile (frusta).
[[nodiscard]] RevolutionStats profile_stats(const Eigen::MatrixX2d& profile);

/// Planform area (projected on the wing's x-y plane, both halves when mirrored) and tip-to-tip
/// span [m^2, m].
[[nodiscard]] std::pair<double, double> wing_area_span(const WingSpec& wing);

/// A closed mesh's reference values as if it were a body of revolution about x: length = x
/// extent, max_radius = half the mean of the y and z extents (so pi max_radius^2 is the frontal
/// area of an axisymmetric body), centroid = volume centroid (x only, as a profile's).
[[nodiscard]] RevolutionStats mesh_stats(const PanelMesh& mesh);

}  // namespace upanel::geometry
