// Rotor generator: N identical twisted blades, each a wing with its own trailing edge.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "solver/geometry/airfoil.hpp"
#include "solver/geometry/wing.hpp"

namespace upanel::geometry {

/// One point of a tabulated chord distribution.
struct RotorChordStation {
  double r_over_r = 0.0;  ///< radial position r/R [-], in [0, 1]
  double chord = 0.0;     ///< blade chord [m], > 0
};

/// Parameters of a rotor, in the rotor frame: hub at the origin, shaft (rotor axis) +z (up),
/// blade 1 along +y at azimuth 0. A blade is a non-mirrored wing in its own frame (x along the
/// chord towards the trailing edge, y along the blade, z up), pitch axis on the quarter-chord
/// line (x = 0), so pitch changes turn each section about its quarter chord.
///
/// Section pitch (paper: "linear twist of 13 deg from tip to root, with the larger angle at
/// root"): theta(r) = collective_deg + twist_deg (0.75 R - r) / (R - r_root), so
/// theta(0.75 R) = collective_deg and theta(r_root) - theta(R) = twist_deg (positive twist_deg
/// is the usual washout: pitch falls towards the tip). Positive pitch is leading edge up, which
/// gives thrust along +z for either sense of rotation.
struct RotorSpec {
  int blades = 2;            ///< number of blades, >= 1
  double radius = 1.0;       ///< tip radius R [m], > 0
  double root_cutout = 0.2;  ///< r_root / R [-], in (0, 1): where the blade (and its root cap) starts
  /// Chord law: one station = constant chord; several = piecewise linear in r/R (r/R strictly
  /// increasing, the first <= root_cutout, the last = 1).
  std::vector<RotorChordStation> chord = {{0.0, 0.1}, {1.0, 0.1}};
  double twist_deg = 0.0;       ///< theta(root) - theta(tip) [deg], linear in r
  double collective_deg = 0.0;  ///< theta(0.75 R) [deg]
  /// Azimuth of blade 1 at t = 0 [deg], from +y, counted in the sense of rotation; blade k
  /// (k = 1..N) is (k - 1) 360/N further on.
  double azimuth_deg = 0.0;
  std::string airfoil = "0012";  ///< NACA designation or absolute airfoil file path (every section)
  /// Sense of rotation seen from above (from +z): Ccw is a right-handed (positive) spin about
  /// +z, Cw a negative one. The blades are built so that they move leading edge first: a Cw
  /// rotor is the mirror image of a Ccw rotor.
  enum class Direction { Ccw, Cw };
  Direction direction = Direction::Ccw;
  int chordwise_panels = 10;  ///< per surface (upper and lower each), >= 2
  Spacing chordwise_spacing = Spacing::Cosine;
  int spanwise_panels = 16;  ///< from root to tip, >= 1
  /// Cosine clusters both the root and the tip (where the bound circulation changes fastest).
  Spacing spanwise_spacing = Spacing::Cosine;
};

/// One generated blade: its wing in the blade frame and the yaw that turns it into place.
struct RotorBlade {
  std::string name;      ///< prefix + "blade" + k (k = 1..N)
  WingSpec wing;         ///< non-mirrored, closed tips, stations from root to tip (Cw: tip to root)
  double yaw_deg = 0.0;  ///< rotation about the rotor's +z taking blade frame to rotor frame [deg]
};

/// Chord c(r) [m] at radius r [m] (linear in r/R between stations, held outside them).
[[nodiscard]] double rotor_chord(const RotorSpec& spec, double r);

/// Section pitch theta(r) [deg] at radius r [m] (see RotorSpec).
[[nodiscard]] double rotor_pitch_deg(const RotorSpec& spec, double r);

/// Blade area N * integral of c dr over [r_root, R] [m^2] (the solidity is this / (pi R^2)).
[[nodiscard]] double rotor_blade_area(const RotorSpec& spec);

/// The blades, in order k = 1..N. Each wing has stations at r_root, at every chord station
/// strictly between r_root and R, and at R, with chord c(r), twist theta(r) and x_le = -c/4
/// (quarter chord on the blade's y axis). Ccw: stations at y = r along +y, yaw = azimuth of the
/// blade. Cw: the stations are mirrored to y = -r (the wing generator keeps the surface
/// outward) and the blade is yawed by 180 deg more, so it again lies along its azimuth with the
/// leading edge facing the motion. Azimuths: (azimuth_deg + (k - 1) 360/N) in the sense of
/// rotation, i.e. yaw = +that (Ccw) or -that (Cw). Throws InputError (field named after the
/// RotorSpec member) when the spec is invalid, e.g. blades overlapping at the root.
[[nodiscard]] std::vector<RotorBlade> make_rotor_blades(const RotorSpec& spec, const std::string& name_prefix = "");

}  // namespace upanel::geometry
