// Treecode (Barnes–Hut with Cartesian multipole expansions) for the velocity and potential of
// many constant-strength doublet (and optional source) panels at many points: O(N log N).
//
// Far field: each cluster of panels carries the Cartesian moments of its exact surface dipole
// (and source) density about its centre, so panel extent is included to the expansion order.
// With a vortex core the doublets' far field is expanded in the regularised kernel
// (|x|^2 + delta^2)^(-1/2) the rings integrate exactly, so no cluster needs keeping away from the
// core. Near field: the exact kernels of influence.hpp (vortex rings with core / cut-off, exact
// solid angle, their far-field switch), evaluated panel by panel, so close to the sheet the
// result is the direct one. Expansion, acceptance criterion and measured error: docs/theory.md, "Treecode".
#pragma once

#include <Eigen/Core>

#include "solver/kernels/influence.hpp"
#include "solver/kernels/panels.hpp"

namespace upanel::kernels {

struct TreecodeOptions {
  /// Opening ratio: a source cluster (bounding radius r_c about its centre, panel extents
  /// included) is replaced by its expansion for a batch of points when every point p of the batch
  /// has r_c <= theta * |p - centre| (tested first in bulk as r_c + r_batch <= theta * d; a leaf
  /// that fails for some points of a velocity batch is split point by point).
  /// Range [0, 1); 0 = direct summation. The truncation error falls like theta^(order+1).
  /// Default 0.35 with order 5: the cheapest pair measured with max error below 1e-4 of max |v|
  /// and of max |phi| against the exact integrals on the benchmark wakes (bench/RESULTS.md).
  double theta = 0.35;
  /// Expansion order P: the moments of the panels' dipole density up to degree P about the
  /// cluster centre (P = 1: dipole + quadrupole of the far field). Range [1, 8]. Default 5
  /// (order 4 at theta 0.35 is ~20 % faster for the velocity, but its potential error on body
  /// points near a wake is 1.1e-4; 5 gives 1.7e-5).
  int order = 5;
  /// Largest number of panels in a leaf of the source tree, >= 1. Default 16.
  int leaf_size = 16;
  /// Largest number of target points in a batch (leaf of the target tree), >= 1: one batch shares
  /// one traversal, and the far-field and ring loops vectorise over its points. Default 64 (32
  /// was ~10 % slower, 16 ~40 % slower on the benchmark wakes).
  int batch_size = 64;
};

/// Velocity [m/s] at points (#P×3, world frame) induced by panels with doublet strengths mu (#N)
/// and source strengths sigma (#N, or empty: doublets only, e.g. wakes): #P×3. Same result as
/// induced_velocity(panels, mu, sigma, points, kernel) within the treecode error (below 1e-4 of
/// max |v| at the defaults on wake-like sheets); near field exact with kernel's core radius,
/// cut-off and far-field switch. Tree built once per call over the panels and once over the
/// points; OpenMP over batches of points, each point sums its clusters and near panels in a fixed
/// order, so the result does not depend on the thread count. Throws std::invalid_argument for
/// bad sizes or options. Cost O((N + P) log N); below ~5000 panels the direct loops are as fast
/// or faster (bench/RESULTS.md, "Wake treecode").
[[nodiscard]] Eigen::MatrixX3d treecode_velocity(const PanelSet& panels, const Eigen::VectorXd& mu,
                                                 const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points,
                                                 const KernelOptions& kernel, const TreecodeOptions& options);

/// Doublets only (wake on wake / wake on body).
[[nodiscard]] Eigen::MatrixX3d treecode_velocity(const PanelSet& panels, const Eigen::VectorXd& mu,
                                                 const Eigen::MatrixX3d& points, const KernelOptions& kernel,
                                                 const TreecodeOptions& options);

/// Potential at points (#P×3 [m], world frame) of the panels: #P, equal to C mu (+ B sigma) with
/// C, B from potential_influence(panels, points, false, kernel, ...) within the treecode error.
/// sigma may be empty. Points on a panel get its in-plane value (doublet: -1/2 inside, as
/// potential_influence). Same threading and determinism as treecode_velocity.
[[nodiscard]] Eigen::VectorXd treecode_potential(const PanelSet& panels, const Eigen::VectorXd& mu,
                                                 const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points,
                                                 const KernelOptions& kernel, const TreecodeOptions& options);

/// Doublets only (the wake-on-body right-hand side: sum_j C(i, j) mu_j).
[[nodiscard]] Eigen::VectorXd treecode_potential(const PanelSet& panels, const Eigen::VectorXd& mu,
                                                 const Eigen::MatrixX3d& points, const KernelOptions& kernel,
                                                 const TreecodeOptions& options);

}  // namespace upanel::kernels
