// Programmatic case specs shared by validation tests (independent of the YAML parser).
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "solver/geometry/revolution.hpp"
#include "solver/simulation_input.hpp"

namespace upanel::testing {

/// A sphere of radius r centred at `centre`, moving with `velocity`, lat-long paneled.
inline solver::SimulationInput sphere_case(double r, int axial, int azimuthal, const Eigen::Vector3d& velocity,
                                           const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  solver::SimulationInput c;
  solver::BodySpec b;
  b.name = "sphere";
  solver::ComponentSpec s;
  s.name = "sphere";
  s.kind = solver::ComponentSpec::Kind::Revolution;
  s.revolution.profile = geometry::sphere_profile(r);
  s.revolution.axial_panels = axial;
  s.revolution.azimuthal_panels = azimuthal;
  s.placement.position = Eigen::Vector3d(-r, 0.0, 0.0);  // profile nose at x = 0, centre at x = r
  b.components.push_back(s);
  b.placement.position = centre;
  b.motion.velocity = velocity;
  b.reference.area = std::numbers::pi * r * r;
  b.reference.chord = 2.0 * r;
  b.reference.span = 2.0 * r;
  b.reference.moment_point = Eigen::Vector3d::Zero();
  c.bodies.push_back(b);
  return c;
}

/// A wing of the given planform (rectangular when `elliptic` is false), NACA section,
/// pitched by alpha_deg, moving at `velocity` (or fixed in `freestream`).
inline solver::SimulationInput wing_case(double span, double root_chord, bool elliptic, const std::string& airfoil,
                                         double alpha_deg, int chordwise, int spanwise,
                                         geometry::Spacing spanwise_spacing) {
  solver::SimulationInput c;
  solver::BodySpec b;
  b.name = "wing";
  solver::ComponentSpec w;
  w.name = "wing";
  w.kind = solver::ComponentSpec::Kind::Wing;
  w.wing.mirror = true;
  w.wing.planform = elliptic ? geometry::Planform::Elliptic : geometry::Planform::Stations;
  geometry::WingStation root, tip;
  root.y = 0.0;
  root.chord = root_chord;
  root.airfoil = airfoil;
  tip = root;
  tip.y = 0.5 * span;
  tip.chord = elliptic ? 0.0 : root_chord;
  // Elliptic planform: the leading edge follows x_le = c_root/4 - c/4 so the quarter-chord
  // line is straight (unswept), as lifting-line theory assumes.
  w.wing.stations = {root, tip};
  w.wing.chordwise_panels = chordwise;
  w.wing.spanwise_panels = spanwise;
  w.wing.spanwise_spacing = spanwise_spacing;
  b.components.push_back(w);
  b.placement.attitude_deg = Eigen::Vector3d(0.0, alpha_deg, 0.0);
  b.motion.velocity = Eigen::Vector3d(-1.0, 0.0, 0.0);
  const double area = elliptic ? std::numbers::pi * span * root_chord / 4.0 : span * root_chord;
  b.reference.area = area;
  b.reference.span = span;
  b.reference.chord = area / span;
  b.reference.moment_point = Eigen::Vector3d(0.25 * root_chord, 0.0, 0.0);
  c.bodies.push_back(b);
  return c;
}

}  // namespace upanel::testing

namespace upanel::testing {

/// The paper's impulsive start (Fig. 2): a rectangular wing of aspect ratio `ar` started
/// impulsively at speed U = 1 m/s at incidence alpha_deg, time step dt_c chords per step.
inline solver::SimulationInput wagner_case(double ar, const std::string& airfoil, int chordwise, int spanwise,
                                           double alpha_deg, double dt_c, int steps) {
  solver::SimulationInput c =
      wing_case(ar, 1.0, false, airfoil, alpha_deg, chordwise, spanwise, geometry::Spacing::Cosine);
  c.time.unsteady = true;
  c.time.dt = dt_c;  // U = 1 m/s, c = 1 m
  c.time.steps = steps;
  c.time.start = solver::TimeSpec::Start::Impulsive;
  return c;
}

}  // namespace upanel::testing
