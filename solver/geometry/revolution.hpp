// Bodies of revolution (sphere, ellipsoid, fuselages) from a radius profile.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "solver/geometry/airfoil.hpp"
#include "solver/geometry/mesh.hpp"

namespace upanel {

/// A body of revolution about the x axis, from x = 0 (nose) to x = length (tail).
/// The radius profile is given as (x, r) rows with r = 0 at both ends, or by a shape function.
struct RevolutionSpec {
  std::string name = "body";
  Eigen::MatrixX2d profile;  ///< #P×2 (x [m], r [m]), x strictly increasing, r(0)=r(end)=0, r>0 inside
  int axial_panels = 24;     ///< panels from nose to tail
  Spacing axial_spacing = Spacing::Cosine;  ///< Cosine clusters at nose and tail (poles)
  int azimuthal_panels = 32; ///< panels around the circumference (>= 3)
};

/// Builds a closed outward mesh: triangles at the poles, quads elsewhere. Axial stations are
/// placed by arc length of the profile with the chosen spacing. Throws InputError on bad specs.
[[nodiscard]] PanelMesh make_revolution(const RevolutionSpec& spec);

/// Profile of a sphere of the given radius (centre at x = radius), sampled with n points.
[[nodiscard]] Eigen::MatrixX2d sphere_profile(double radius, int n = 401);

/// Profile of a prolate/oblate ellipsoid of revolution with semi-axes a (along x) and b.
[[nodiscard]] Eigen::MatrixX2d ellipsoid_profile(double a, double b, int n = 401);

/// Analytic fuselage: r(x) = r_max * (1 - (2x/L - 1)^2)^(exponent) style smooth nose/tail
/// (see docs/case-format.md for the exact formula), sampled with n points.
[[nodiscard]] Eigen::MatrixX2d fuselage_profile(double length, double max_radius, double nose_fraction,
                                                 double tail_fraction, int n = 401);

}  // namespace upanel
