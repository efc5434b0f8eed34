// Aerodynamic loads: pressure integration (paper eq. 17), coefficients, Trefftz-plane drag.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/kinematics.hpp"
#include "solver/simulation_input.hpp"
#include "solver/snapshot/tables.hpp"
#include "solver/wake.hpp"

namespace upanel::solver {

/// Names of the coefficients written per body (and per component when a body has several),
/// in loads.csv order. Axes and signs: docs/theory.md "Loads".
inline const std::vector<std::string>& load_coefficient_names() {
  static const std::vector<std::string> names{"CL", "CD", "CY", "Croll", "CM", "Cn", "CFx", "CFy", "CFz"};
  return names;
}

/// Force and moment resultants on a set of panels, world frame.
struct Resultant {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  ///< [N m] about the body's moment point
};

/// Sum of panel forces dF = -Cp q A n (paper eq. 17) and their moments about `moment_point`
/// (world frame). Arrays are for the selected panels: cp #K, q_ref #K [Pa], area #K,
/// normal #K×3, centroid #K×3.
[[nodiscard]] Resultant integrate_pressure(const Eigen::VectorXd& cp, const Eigen::VectorXd& q_ref,
                                           const Eigen::VectorXd& area, const Eigen::MatrixX3d& normal,
                                           const Eigen::MatrixX3d& centroid, const Eigen::Vector3d& moment_point);

/// Wind axes of a body: drag along the relative wind, lift normal to it in the body's x-z
/// plane, side force completing the right-handed set (drag, side, lift). Body axes: x aft,
/// y starboard, z up.
struct WindAxes {
  Eigen::Vector3d drag, side, lift;  ///< unit vectors, world frame
};

/// `relative_wind` is the velocity of the undisturbed fluid relative to the body [m/s], world.
[[nodiscard]] WindAxes wind_axes(const Eigen::Matrix3d& body_rotation, const Eigen::Vector3d& relative_wind);

/// Coefficients in load_coefficient_names() order:
///   CL, CD, CY = F . (lift, drag, side) / (q S)
///   Croll = -Mx_body / (q S b/2)  (positive right wing down; paper's b/2 normalisation)
///   CM    =  My_body / (q S c)    (positive nose up)
///   Cn    = -Mz_body / (q S b)    (positive nose right)
///   CFx, CFy, CFz = body-axis force components / (q S)
[[nodiscard]] std::vector<double> load_coefficients(const Resultant& r, const Eigen::Matrix3d& body_rotation,
                                                    const WindAxes& axes, double q_ref, const ReferenceValues& ref);

/// One wake strip's trace for the Trefftz-plane analysis: its trailing-edge end points and
/// its doublet strength (world frame), with the doublet normal (upper side) of the strip.
struct WakeTrace {
  Eigen::Vector3d a, b;    ///< [m]
  Eigen::Vector3d normal;  ///< unit, side where the potential is higher by mu
  double mu = 0.0;         ///< [m^2/s]
};

/// Induced drag [N] from the far-wake (Trefftz plane) integral
///   D_i = -(rho/2) * sum_j mu_j (v_j . nu_j) ds_j
/// (kinetic energy of the cross-flow, Katz & Plotkin §8.3 / §12.4), with the cross-flow v
/// induced by the piecewise-constant doublet traces (point vortices at strip ends) projected
/// onto the plane normal to `drag_direction`.
[[nodiscard]] double trefftz_induced_drag(const std::vector<WakeTrace>& traces, const Eigen::Vector3d& drag_direction,
                                          double density);

/// What the pressures and loads of a step are computed from.
struct LoadsInput {
  const BodySet& bodies;                    ///< placed, with W and sigma of this step
  const std::vector<WakeSheet>& wakes;      ///< for the Trefftz-plane drag
  const Eigen::VectorXd& mu;                ///< body doublet strengths of this step
  const Eigen::VectorXd* mu_prev;           ///< of the previous step; nullptr when there is none
  const Eigen::MatrixX3d& frozen_velocity;  ///< FrozenWake::velocity, #N×3
  const Eigen::VectorXd& frozen_rate;       ///< FrozenWake::rate, #N
  const Eigen::VectorXd& drop_rate;         ///< WakeSet::drop_rate, #N
  const Eigen::Vector3d& freestream;
  double dt = 0.0;  ///< [s]; 0 for a steady solution (no dPhi/dt)
  bool section_loads = true;
  const std::vector<int>& probe_panels;  ///< global panel of each probe
  /// Stations |eta| whose nearest strips get chordwise Cp rows this step; empty: none.
  const std::vector<double>* chordwise_stations = nullptr;
};

/// Pressure, surface velocity and loads of one step.
struct StepLoads {
  std::vector<double> loads;                      ///< per body: coefficients, CT/CQ of spinning bodies, per component
  std::vector<snapshot::SectionRow> sections;     ///< per strip of each wing (step and time left 0)
  std::vector<double> probes;                     ///< Cp at each probe panel
  std::vector<snapshot::ChordwiseRow> chordwise;  ///< when asked (step and time left 0)
  Eigen::VectorXd cp;                             ///< #N
  Eigen::MatrixX3d velocity;                      ///< #N×3, fluid velocity relative to the surface [m/s]
  /// Per body: the pressure force and its moment about the body origin, world frame, in
  /// newtons at the body's reference density (zero at density 0).
  std::vector<Resultant> resultants;
};

/// Cp of every body panel by the unsteady Bernoulli equation (paper eq. 15, dPhi/dt following
/// the panel), loads by pressure integration (eq. 17) in the order of Simulation::load_names(),
/// section loads and probes; the Trefftz-plane induced drag of each body with a wake goes into
/// `diagnostics` (BODY.CDi_trefftz).
[[nodiscard]] StepLoads compute_loads(const LoadsInput& in, std::map<std::string, double>& diagnostics);

}  // namespace upanel::solver
