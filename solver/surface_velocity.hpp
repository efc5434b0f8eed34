// Tangential surface velocity from the doublet distribution: least-squares surface gradient.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "solver/geometry/mesh.hpp"
#include "solver/kernels/panels.hpp"

namespace upanel::solver {

/// Neighbour lists for the surface gradient: panels sharing a vertex with panel i, except
/// across trailing edges (where mu jumps by the wake strength), so vertices on trailing
/// edges do not connect panels. Built once per body mesh (topology only).
struct SurfaceStencil {
  std::vector<std::vector<int>> neighbours;  ///< per panel, indices into the same mesh
  /// Per panel and neighbour, the panel's own corners (bit c for corner slot c) that the
  /// neighbour shares: one (a vertex neighbour) or two (an edge neighbour). The neighbour is
  /// unfolded about them into the panel's plane.
  std::vector<std::vector<std::uint8_t>> shared_corners;
};

[[nodiscard]] SurfaceStencil make_surface_stencil(const geometry::PanelMesh& mesh);

/// Surface gradient of a panel-centred field (e.g. mu, so the tangential perturbation
/// velocity, Katz & Plotkin §12.2 eq. 12.21-12.22 in least-squares form): #F×3, world frame,
/// tangent to each panel. Each neighbour's centroid is first unfolded into the panel's plane
/// by the rotation about the corners they share that takes its normal to the panel's (the
/// hinge of a developed surface), so a fit across a sharp fold, such as a coarse leading edge,
/// measures distances along the surface. A quadratic fit in the panel's (l, m) plane is used
/// where a panel has >= 6 neighbours (second-order on irregular stencils), else a linear fit.
/// `offset` is the index of the mesh's first panel in `panels` (bodies share one PanelSet);
/// `field` has one value per panel of this mesh (#F).
[[nodiscard]] Eigen::MatrixX3d surface_gradient(const SurfaceStencil& stencil, const kernels::PanelSet& panels,
                                                int offset, const Eigen::VectorXd& field);

}  // namespace upanel::solver
