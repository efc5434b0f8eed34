// Bodies of revolution (sphere, ellipsoid, fuselages) from a radius profile.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "solver/geometry/airfoil.hpp"
#include "solver/geometry/mesh.hpp"

namespace upanel::geometry {

/// A body of revolution about the x axis, from x = 0 (nose) to x = length (tail).
/// The radius profile is given as (x, r) rows with r = 0 at both ends, or by a shape function.
struct RevolutionSpec {
  std::string name = "body";
  Eigen::MatrixX2d profile;                 ///< #P×2 (x [m], r [m]), x strictly increasing, r(0)=r(end)=0, r>0 inside
  int axial_panels = 24;                    ///< panels from nose to tail
  Spacing axial_spacing = Spacing::Cosine;  ///< Cosine clusters at nose and tail (poles)
  int azimuthal_panels = 32;                ///< panels around the circumference (>= 3)
};

/// Builds a closed outward mesh: triangles at the poles, quads elsewhere. Axial stations are
/// placed by arc length of the profile with the chosen spacing (linear interpolation between
/// profile points, so sample the profile densely). Throws InputError on bad specs.
/// Layout (na = axial_panels, nz = azimuthal_panels): vertex 0 the nose pole, ring i = 1..na-1
/// at vertices 1 + (i-1) nz + m with azimuth 2 pi m / nz measured from +y towards +z, the tail
/// pole last. Faces: nose fan (nz triangles), then the bands of quads nose to tail, then the
/// tail fan, each in azimuth order. strip = -1, no trailing edges, component_names = {name}.
[[nodiscard]] PanelMesh make_revolution(const RevolutionSpec& spec);

/// Profile of a sphere of the given radius (centre at x = radius), sampled with n points
/// equally spaced in polar angle (x = R (1 - cos t), r = R sin t). Throws InputError for
/// radius <= 0 or n < 3.
[[nodiscard]] Eigen::MatrixX2d sphere_profile(double radius, int n = 401);

/// Profile of a prolate/oblate ellipsoid of revolution with semi-axes a (along x) and b, from
/// x = 0 to 2a, sampled with n points equally spaced in the angle t (x = a (1 - cos t),
/// r = b sin t).
[[nodiscard]] Eigen::MatrixX2d ellipsoid_profile(double a, double b, int n = 401);

/// Analytic fuselage of length L = `length`, radius R = `max_radius`, nose length
/// Ln = nose_fraction L, tail length Lt = tail_fraction L:
///   nose      0 <= x <= Ln:          r = R sqrt(1 - (1 - x/Ln)^2)   (half ellipse, blunt)
///   cylinder  Ln <= x <= L - Lt:     r = R
///   tail      L - Lt <= x <= L:      r = R (1 - e^2), e = (x - (L - Lt))/Lt   (parabolic,
///             pointed, slope-continuous with the cylinder)
/// Volume pi R^2 (2/3 Ln + (L - Ln - Lt) + 8/15 Lt). Sampled with exactly n points (n >= 8),
/// shared out in proportion to the arc length of each part; the nose is sampled in its ellipse
/// angle. Fractions in (0, 1] with nose_fraction + tail_fraction <= 1, else InputError.
[[nodiscard]] Eigen::MatrixX2d fuselage_profile(double length, double max_radius, double nose_fraction,
                                                double tail_fraction, int n = 401);

}  // namespace upanel::geometry
