// Influence of constant-strength source and doublet panels: potential and velocity.
//
// Conventions (unit strength, point p, panel surface S with unit normal n):
//   doublet potential  phi_d(p) = +1/(4 pi) * integral_S n.(p - q) / |p - q|^3 dS
//                      (-> -1/2 just below the panel, +1/2 just above: the jump across the
//                       sheet, outside minus inside, equals mu, so mu is the perturbation
//                       potential on the surface when the interior potential is zero)
//   source potential   phi_s(p) = -1/(4 pi) * integral_S 1 / |p - q| dS
//                      (normal velocity jumps by sigma across the sheet)
// Velocities are gradients with respect to p. A constant doublet panel induces the velocity
// of a vortex ring of circulation mu along its perimeter (Katz & Plotkin §10.4.2).
// Formulas: Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., §10.4.1 (source), §10.4.2 (doublet).
#pragma once

#include <Eigen/Core>

#include "solver/panels.hpp"

namespace upanel {

struct KernelOptions {
  /// Beyond |p - centroid| > far_field_ratio * radius, point-source/point-doublet expansions
  /// replace the exact integrals. The default keeps the relative error below the figure
  /// documented in docs/theory.md (measured in tests/unit/influence_test.cpp).
  double far_field_ratio = 10.0;
  /// Vortex-core radius [m] for velocities of doublet panels (vortex rings): 0 = the paper's
  /// cut-off only (segment contributions vanish when the point is within `cutoff` of the
  /// segment), > 0 = smooth Rosenhead–Moore style regularisation.
  double core_radius = 0.0;
  /// Cut-off distance [m]: a segment's contribution is zero when the point lies closer than
  /// this to the segment line (paper: 0.001 c). Also guards the exact formulas against 0/0.
  double cutoff = 1e-10;
};

/// Potential at a point due to unit-strength constant doublet and source panels.
struct UnitPotential {
  double doublet = 0.0;
  double source = 0.0;
};

/// Exact panel integrals (with the far-field switch of `options`) of panel j at point p.
/// A point in the panel plane inside the panel gets the interior limit (doublet -1/2).
[[nodiscard]] UnitPotential panel_potential(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                            const KernelOptions& options);

/// Velocity [m/s per unit strength] at p induced by unit doublet / unit source on panel j.
[[nodiscard]] Eigen::Vector3d doublet_velocity(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                               const KernelOptions& options);
[[nodiscard]] Eigen::Vector3d source_velocity(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                              const KernelOptions& options);

/// Dense potential influence matrices of all panels on all points (OpenMP over points):
/// C(i, j) doublet, B(i, j) source, both #P×#N. When `points_are_centroids`, point i is the
/// collocation point of panel i (its centroid, taken from the interior side): C(i, i) = -1/2.
/// Pass B = nullptr to skip the source matrix (wake panels).
void potential_influence(const PanelSet& panels, const Eigen::MatrixX3d& points, bool points_are_centroids,
                         const KernelOptions& options, Eigen::MatrixXd& C, Eigen::MatrixXd* B);

/// Velocity at each point induced by all panels with strengths mu (doublet) and sigma (source,
/// may be empty for wakes): #P×3 (OpenMP over points).
[[nodiscard]] Eigen::MatrixX3d induced_velocity(const PanelSet& panels, const Eigen::VectorXd& mu,
                                                const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points,
                                                const KernelOptions& options);

}  // namespace upanel
