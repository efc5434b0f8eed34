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
// of a vortex ring of circulation mu along its perimeter (Katz & Plotkin §10.4.2); with the
// sign of phi_d above the ring runs clockwise seen from the +n side, i.e. circulation -mu in
// corner order (the flow crosses a positive-mu panel along -n).
// Formulas: Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., §10.4.1 (source), §10.4.2 (doublet);
// derivations, sign checks and measured accuracy: docs/theory.md, "Influence kernels".
#pragma once

#include <Eigen/Core>

#include "solver/kernels/panels.hpp"

namespace upanel::kernels {

struct KernelOptions {
  /// Beyond |p - centroid| > far_field_ratio * radius, the point source / point doublet of the
  /// panel's area at its centroid replace the exact integrals (potentials and both velocities).
  /// Range (0, +inf]; +inf = always exact. Default 20: at the switch the far-field error is at
  /// most 1.6e-3 of the potential's scale and 3.1e-3 of the velocity's (worst of square, skewed,
  /// triangular and 8:1 slender panels; 10 gives 6.3e-3 / 1.3e-2), and on a 3042-panel sphere it
  /// moves the Dirichlet solution by 8e-6 against a discretisation error of 1.1e-3 (ratio 10:
  /// 1.3e-4). Measured in tests/unit/influence_test.cpp; cost in bench/RESULTS.md.
  double far_field_ratio = 20.0;
  /// Vortex-core radius [m] for velocities of doublet panels (vortex rings): 0 = the paper's
  /// cut-off only (segment contributions vanish when the point is within `cutoff` of the
  /// segment), > 0 = the Rosenhead–Moore kernel r / (|r|^2 + core^2)^(3/2) integrated exactly
  /// along each segment (velocity ~ h / (h^2 + core^2) at distance h from it), and beyond the
  /// far-field switch the point doublet regularised the same way (docs/theory.md).
  double core_radius = 0.0;
  /// Cut-off distance [m], >= 0: a segment's contribution is zero when the point lies closer than
  /// this to the segment line (paper: 0.001 c). Also guards the exact formulas against 0/0: an
  /// edge's log term in the source kernels is dropped inside the spheroid with foci at the edge
  /// ends and semi-minor axis `cutoff` (where it is log-singular). Default 1e-10: a guard only.
  double cutoff = 1e-10;
};

/// Potential at a point due to unit-strength constant doublet and source panels.
struct UnitPotential {
  double doublet = 0.0;
  double source = 0.0;
};

/// Exact panel integrals (with the far-field switch of `options`) of panel j at point p [world
/// frame, m]. A point in the panel plane (|z| <= 1e-12 radius) inside the panel gets the interior
/// limit (doublet -1/2); outside the panel in its plane the doublet potential is exactly 0.
/// Throws std::invalid_argument for invalid options, std::out_of_range for a bad j.
[[nodiscard]] UnitPotential panel_potential(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                            const KernelOptions& options);

/// Velocity [m/s per unit strength] at p induced by unit doublet / unit source on panel j,
/// world frame. Doublet: vortex ring through the panel's corners as given (PanelSet::corners, so
/// neighbouring rings share edges), point doublet in the far field. Source: exact flat-panel
/// formula (K&P §10.4.1; normal component +-1/2 on the two sides of the panel, interior
/// limit -1/2 in the plane), point source in the far field.
[[nodiscard]] Eigen::Vector3d doublet_velocity(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                               const KernelOptions& options);
[[nodiscard]] Eigen::Vector3d source_velocity(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                              const KernelOptions& options);

/// Dense potential influence matrices of all panels on all points [world frame, m]:
/// C(i, j) doublet, B(i, j) source, both #P×#N (resized). When `points_are_centroids`, point i
/// is the collocation point of panel i (its centroid, taken from the interior side):
/// C(i, i) = -1/2 and B(i, i) is the in-plane value at the centroid; then #P must equal #N
/// (std::invalid_argument otherwise). Pass B = nullptr to skip the source matrix (wake panels).
/// OpenMP over panels (each thread fills whole columns); entries equal panel_potential's.
void potential_influence(const PanelSet& panels, const Eigen::MatrixX3d& points, bool points_are_centroids,
                         const KernelOptions& options, Eigen::MatrixXd& C, Eigen::MatrixXd* B);
/// As potential_influence, but the source matrix only as its product with `sigma` (#N):
/// b_sigma = B sigma (#P), B never held; C as there, or not kept when C = nullptr. The columns
/// are taken in fixed blocks and each block's product added in order, so the result does not
/// depend on the thread count.
void potential_influence(const PanelSet& panels, const Eigen::MatrixX3d& points, bool points_are_centroids,
                         const KernelOptions& options, Eigen::MatrixXd* C, const Eigen::VectorXd& sigma,
                         Eigen::VectorXd& b_sigma);

/// Velocity at each point induced by all panels with strengths mu (doublet, #N) and sigma
/// (source, #N or empty for wakes): #P×3 [m/s], world frame. OpenMP over tiles of points; each
/// point sums its panels in index order, so the result does not depend on the thread count.
[[nodiscard]] Eigen::MatrixX3d induced_velocity(const PanelSet& panels, const Eigen::VectorXd& mu,
                                                const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points,
                                                const KernelOptions& options);

/// Wake-on-body influence in velocity form (the wake as part of the onset flow; docs/theory.md,
/// "Wakes near bodies"). For doublet panels `rings` (vortex rings, strengths mu #N) and points
/// with velocities `point_velocity` (#P×3, m/s, world frame):
///  - velocity #P×3 [m/s]: induced velocity as induced_velocity(rings, mu, {}, points, options),
///    except that every segment is regularised Rosenhead–Moore style with the core radius
///    max(options.core_radius, point_core(i)) for point i, so a vortex line passing within a
///    panel size of a collocation point induces a bounded velocity there;
///  - potential_rate #P [m/s^2 · m]: d(phi)/dt of the rings' potential following each point,
///    when the ring corners move with `corner_velocity` (#N×12: panel j's corners 0..3 as
///    [x0 y0 z0 x1 ... z3], m/s, world frame) and the strengths stay fixed. Only the vortex lines
///    move the potential of a closed ring (its solid angle changes with the boundary), so
///    d(phi)/dt = -sum over segments (u_segment - V_point) . v_segment(point), with u_segment the
///    mean of its end velocities and v_segment the (regularised) Biot–Savart velocity: finite and
///    continuous even when a sheet sweeps over the point, where phi itself jumps by mu.
/// Panels farther than far_field_ratio radii act as point doublets moving with their mean corner
/// velocity (the rate of change of the doublet moment from stretching is neglected there).
/// Pass corner_velocity = nullptr to skip potential_rate (left empty). OpenMP over points; each
/// point sums its panels in index order (results independent of the thread count).
struct WakeOnPoints {
  Eigen::MatrixX3d velocity;
  Eigen::VectorXd potential_rate;
};
/// `ring_group` (#N) and `point_group` (#P), when both non-empty: a ring acts on no point of
/// its own group (the caller treats those pairs in potential form).
[[nodiscard]] WakeOnPoints wake_on_points(const PanelSet& rings, const Eigen::VectorXd& mu,
                                          const Eigen::MatrixXd* corner_velocity, const Eigen::MatrixX3d& points,
                                          const Eigen::MatrixX3d& point_velocity, const Eigen::VectorXd& point_core,
                                          const KernelOptions& options, const Eigen::VectorXi& ring_group = {},
                                          const Eigen::VectorXi& point_group = {});

}  // namespace upanel::kernels
