// Parametric wings (and blades) from spanwise stations: closed, outward, trailing edge marked.
#pragma once

#include <string>
#include <vector>

#include "solver/geometry/airfoil.hpp"
#include "solver/geometry/mesh.hpp"

namespace upanel {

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
enum class Planform { Stations, Elliptic };

struct WingSpec {
  std::string name = "wing";
  std::vector<WingStation> stations;  ///< >= 2, strictly increasing y; half-wing if mirror
  bool mirror = true;          ///< mirror stations about y = 0 to make a full-span wing
  Planform planform = Planform::Stations;  ///< Elliptic: chord = c_root*sqrt(1-(y/y_tip)^2)
  int chordwise_panels = 20;   ///< panels per surface (upper and lower each) along the chord
  Spacing chordwise_spacing = Spacing::Cosine;
  int spanwise_panels = 20;    ///< panels along the whole span (full span when mirrored)
  Spacing spanwise_spacing = Spacing::Uniform;  ///< Cosine clusters at the tips (and root if not mirrored)
  bool close_tips = true;      ///< add flat tip caps (triangle fans) so the surface is closed
};

/// Builds the panel mesh: quads on upper and lower surfaces, strips indexed from the left
/// tip (y min) to the right tip, trailing-edge segments ordered the same way, tip caps.
/// A zero-chord tip collapses to a point (triangles, no cap). Throws InputError on bad specs.
[[nodiscard]] PanelMesh make_wing(const WingSpec& spec);

}  // namespace upanel
