// Parametric wings (and blades) from spanwise stations: closed, outward, trailing edge marked.
#pragma once

#include <string>
#include <vector>

#include "solver/geometry/airfoil.hpp"
#include "solver/geometry/mesh.hpp"

namespace upanel::geometry {

/// One spanwise station of a wing, in the wing frame (x aft along the chord, y spanwise to
/// starboard, z up). Between stations chord, twist and leading-edge position vary linearly.
struct WingStation {
  double y = 0.0;          ///< spanwise position [m], increasing from root to tip
  double chord = 1.0;      ///< [m], >= 0 (0 only at the outermost station: pointed tip)
  double twist_deg = 0.0;  ///< section incidence [deg], positive nose up, about the quarter chord
  double x_le = 0.0;       ///< leading-edge x [m] (sweep)
  double z_le = 0.0;       ///< leading-edge z [m] (dihedral)
  /// Section at this station: a NACA designation ("0012", "NACA 23012") or the path of a
  /// Selig/Lednicer .dat file (see load_airfoil). Sections are blended linearly between stations.
  std::string airfoil = "0012";
};

/// Analytic planforms that override the linear chord interpolation.
/// Elliptic: chord = c_root sqrt(1 - (y/y_tip)^2) with c_root = stations.front().chord and
/// y_tip = stations.back().y (other stations' chords are ignored), evaluated at every spanwise
/// panel edge; the quarter-chord line lies at x_le(y) + c_root/4, i.e. the leading edge is
/// x_le(y) + (c_root - chord(y))/4 with x_le(y) interpolated from the stations (constant x_le:
/// straight, unswept quarter-chord line, the classical elliptic wing). Tips are points.
enum class Planform { Stations, Elliptic };

struct WingSpec {
  std::string name = "wing";
  /// >= 2, strictly increasing y; the half wing from stations[0].y = 0 if mirror (required),
  /// else root to tip (e.g. a rotor blade from its root cut-out).
  std::vector<WingStation> stations;
  bool mirror = true;                      ///< mirror stations about y = 0 to make a full-span wing
  Planform planform = Planform::Stations;  ///< Elliptic: chord = c_root*sqrt(1-(y/y_tip)^2)
  int chordwise_panels = 20;               ///< panels per surface (upper and lower each) along the chord, >= 2
  Spacing chordwise_spacing = Spacing::Cosine;
  /// Panels along the whole span (full span when mirrored), >= 1. Mirrored edges are placed
  /// symmetrically over [-y_tip, y_tip]; an even count puts an edge exactly at y = 0 (an odd one
  /// cuts the root station, smoothing a root kink).
  int spanwise_panels = 20;
  /// Uniform, or Cosine over the full span (y = -y_tip cos(pi j/N) when mirrored; root and tip
  /// both clustered when not mirrored).
  Spacing spanwise_spacing = Spacing::Uniform;
  /// Add flat caps closing each end section that has a chord (a TE triangle, quads joining upper
  /// and lower points of equal chordwise index, a LE triangle), so the surface is closed.
  bool close_tips = true;
};

/// Builds the panel mesh: quads on upper and lower surfaces, strips indexed from the left
/// tip (y min) to the right tip, trailing-edge segments ordered the same way, tip caps.
/// A zero-chord tip collapses to a point (triangles, no cap). Throws InputError on bad specs
/// (field "stations[i].chord" etc.; airfoil file errors keep their file and line).
///
/// Section geometry at each spanwise edge: every station's airfoil is resampled to
/// chordwise_panels per side (resample_airfoil), blended linearly in y with chord, twist, x_le
/// and z_le; a unit-chord point (xa, za) maps to x = x_qc + dx cos(t) + dz sin(t),
/// z = z_le - dx sin(t) + dz cos(t), with dx = c (xa - 1/4), dz = c za, x_qc = x_le + c/4,
/// t = twist (nose up for t > 0); y is the edge's y (mirror: the half-wing law at |y|).
///
/// Layout (nc = chordwise_panels, N = spanwise_panels, P = 2 nc):
/// - vertices: edge j = 0..N (left to right) holds P vertices, k = 0 TE, k = 1..nc-1 upper
///   surface TE -> LE, k = nc LE, k = nc+1..P-1 lower surface LE -> TE (the TE vertex is shared
///   by both surfaces), or a single vertex (the quarter-chord point) for a zero-chord edge;
/// - faces: strip j owns faces j P + k, k = 0..P-1, corners (j,k) (j+1,k) (j+1,k+1) (j,k+1)
///   with k+1 taken mod P: k = 0..nc-1 upper TE -> LE, k = nc..P-1 lower LE -> TE; k = 0 is
///   the upper and k = P-1 the lower TE panel. Triangles where an edge is a point. The caps
///   follow all strips: left (or root) cap first, then right (tip) cap, nc faces each,
///   strip -1;
/// - trailing_edges[j] = {upper j P, lower j P + P - 1, v0 = TE vertex of edge j, v1 = of j+1}.
/// component = 0, component_names = {name}.
[[nodiscard]] PanelMesh make_wing(const WingSpec& spec);

}  // namespace upanel::geometry
