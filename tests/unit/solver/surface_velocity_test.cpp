// Least-squares surface gradient: exactness on linear/quadratic fields, trailing-edge cut.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "solver/kernels/panels.hpp"
#include "solver/surface_velocity.hpp"

namespace upanel {
namespace {

/// A flat n×n grid of unit quads in the z = 0 plane with interior vertices perturbed.
geometry::PanelMesh flat_grid(int n, double jitter) {
  geometry::PanelMesh m;
  m.vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && i < n && j > 0 && j < n;
      const double dx = interior ? jitter * std::sin(3.1 * i + 1.7 * j) : 0.0;
      const double dy = interior ? jitter * std::cos(2.3 * i - 0.9 * j) : 0.0;
      m.vertices.row(j * (n + 1) + i) << i + dx, j + dy, 0.0;
    }
  m.faces.resize(n * n, 4);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      m.faces.row(j * n + i) << v, v + 1, v + n + 2, v + n + 1;
    }
  m.component = Eigen::VectorXi::Zero(n * n);
  m.component_names = {"grid"};
  m.strip = Eigen::VectorXi::Constant(n * n, -1);
  return m;
}

TEST(SurfaceGradient, ExactForLinearAndQuadraticFieldsOnIrregularGrid) {
  // Both fits reproduce a linear field exactly; the quadratic fit (interior panels have 8
  // neighbours) reproduces a quadratic field exactly. Tolerance: round-off of a small QR.
  constexpr double kRoundOff = 1e-9;
  const geometry::PanelMesh mesh = flat_grid(8, 0.2);
  const kernels::PanelSet panels = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const solver::SurfaceStencil stencil = solver::make_surface_stencil(mesh);
  Eigen::VectorXd lin(mesh.num_faces()), quad(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double x = panels.centroid(f, 0), y = panels.centroid(f, 1);
    lin(f) = 2.0 * x - 3.0 * y + 1.0;
    quad(f) = 0.5 * x * x - x * y + 0.25 * y * y + x;
  }
  const Eigen::MatrixX3d gl = solver::surface_gradient(stencil, panels, 0, lin);
  const Eigen::MatrixX3d gq = solver::surface_gradient(stencil, panels, 0, quad);
  double err_lin = 0.0, err_quad = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double x = panels.centroid(f, 0), y = panels.centroid(f, 1);
    err_lin = std::max(err_lin, (gl.row(f) - Eigen::RowVector3d(2.0, -3.0, 0.0)).norm());
    // Border panels have fewer than 6 neighbours and use the linear fit, which is only
    // first-order for a quadratic field; the exactness claim is for the quadratic fit.
    if (stencil.neighbours[static_cast<std::size_t>(f)].size() >= 6)
      err_quad = std::max(err_quad, (gq.row(f) - Eigen::RowVector3d(x - y + 1.0, -x + 0.5 * y, 0.0)).norm());
  }
  std::printf("linear field max error %.2e, quadratic field max error %.2e (tolerance %.0e)\n", err_lin, err_quad,
              kRoundOff);
  EXPECT_LE(err_lin, kRoundOff);
  EXPECT_LE(err_quad, kRoundOff);
}

/// The flat grid of flat_grid(n, 0) folded along its middle line x = n/2 by `fold_deg`: the
/// half x < n/2 turned about that line (0: flat; 180: folded back on itself, a sharp edge).
geometry::PanelMesh folded_grid(int n, double fold_deg) {
  geometry::PanelMesh m = flat_grid(n, 0.0);
  const double a = fold_deg * std::numbers::pi / 180.0;
  for (int v = 0; v < m.vertices.rows(); ++v) {
    const double u = m.vertices(v, 0) - 0.5 * n;  // developed distance from the fold
    if (u < 0.0) m.vertices.row(v) << 0.5 * n + u * std::cos(a), m.vertices(v, 1), -u * std::sin(a);
  }
  return m;
}

TEST(SurfaceGradient, ExactAcrossASharpFoldForAFieldLinearAlongTheSurface) {
  // A field linear in the developed (along-the-surface) coordinates, f = 2 u - 3 v + 1, has
  // the surface gradient 2 e_u - 3 e_v on every panel, e_u the panel's own direction across the
  // fold. Unfolding a neighbour about the edge or vertex it shares keeps that field linear in
  // the fit's coordinates, so the fits are exact up to a fold of 170 deg. With the straight
  // distance between centroids the largest error was 0.063 at 30 deg, 0.63 at 90, 4.7 at 150
  // and 19 at 170 deg (a coarse leading edge), against a gradient of size 3.6.
  constexpr double kRoundOff = 1e-9;
  constexpr int kN = 8;
  for (double fold : {30.0, 90.0, 150.0, 170.0}) {
    const geometry::PanelMesh mesh = folded_grid(kN, fold);
    const kernels::PanelSet panels = kernels::make_panel_set(mesh.vertices, mesh.faces);
    const solver::SurfaceStencil stencil = solver::make_surface_stencil(mesh);
    const double a = fold * std::numbers::pi / 180.0;
    Eigen::VectorXd field(mesh.num_faces());
    std::vector<Eigen::Vector3d> e_u(static_cast<std::size_t>(mesh.num_faces()));
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const bool turned = (f % kN) < kN / 2;  // column i < n/2 lies in the turned half
      const double v = panels.centroid(f, 1);
      double u = panels.centroid(f, 0) - 0.5 * kN;
      if (turned) u = -std::hypot(u, panels.centroid(f, 2));
      field(f) = 2.0 * u - 3.0 * v + 1.0;
      e_u[static_cast<std::size_t>(f)] =
          turned ? Eigen::Vector3d(std::cos(a), 0.0, -std::sin(a)) : Eigen::Vector3d(1.0, 0.0, 0.0);
    }
    const Eigen::MatrixX3d g = solver::surface_gradient(stencil, panels, 0, field);
    double err = 0.0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const Eigen::Vector3d expected = 2.0 * e_u[static_cast<std::size_t>(f)] - 3.0 * Eigen::Vector3d::UnitY();
      err = std::max(err, (g.row(f).transpose() - expected).norm());
    }
    std::printf("fold %.0f deg: largest gradient error %.2e (tolerance %.0e)\n", fold, err, kRoundOff);
    EXPECT_LE(err, kRoundOff) << "fold " << fold << " deg";
  }
}

TEST(SurfaceGradient, TrailingEdgeVerticesDoNotConnectPanels) {
  // Mark the grid's middle row of vertices as a "trailing edge": panels that touch each other
  // only through those vertices must not be neighbours (mu jumps across a trailing edge).
  geometry::PanelMesh mesh = flat_grid(4, 0.0);
  for (int i = 0; i < 4; ++i) {
    geometry::TrailingEdgeSegment te;
    te.v0 = 2 * 5 + i;
    te.v1 = 2 * 5 + i + 1;
    te.upper_panel = 2 * 4 + i;
    te.lower_panel = 1 * 4 + i;
    mesh.trailing_edges.push_back(te);
  }
  const solver::SurfaceStencil stencil = solver::make_surface_stencil(mesh);
  for (int f = 4; f < 8; ++f)
    for (int g : stencil.neighbours[static_cast<std::size_t>(f)]) EXPECT_LT(g, 8) << "panel " << f << " sees " << g;
}

}  // namespace
}  // namespace upanel
