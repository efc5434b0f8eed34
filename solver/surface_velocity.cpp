// Least-squares surface gradients on unstructured panel meshes.
#include "solver/surface_velocity.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <unordered_set>

namespace upanel::solver {

SurfaceStencil make_surface_stencil(const geometry::PanelMesh& mesh) {
  const int nf = mesh.num_faces();
  const int nv = mesh.num_vertices();
  std::vector<char> on_trailing_edge(static_cast<std::size_t>(nv), 0);
  for (const geometry::TrailingEdgeSegment& te : mesh.trailing_edges) {
    on_trailing_edge[static_cast<std::size_t>(te.v0)] = 1;
    on_trailing_edge[static_cast<std::size_t>(te.v1)] = 1;
  }
  std::vector<std::vector<int>> vertex_faces(static_cast<std::size_t>(nv));
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 4; ++c) {
      const int v = mesh.faces(f, c);
      if (v >= 0) vertex_faces[static_cast<std::size_t>(v)].push_back(f);
    }
  const bool wing_strips = mesh.strip.size() == nf;
  SurfaceStencil stencil;
  stencil.neighbours.resize(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    std::vector<int>& nb = stencil.neighbours[static_cast<std::size_t>(f)];
    for (int c = 0; c < 4; ++c) {
      const int v = mesh.faces(f, c);
      if (v < 0 || on_trailing_edge[static_cast<std::size_t>(v)]) continue;
      for (int g : vertex_faces[static_cast<std::size_t>(v)]) {
        if (g == f) continue;
        // A wing's surface (its strips) meets its flat tip and root caps at a sharp edge: a fit
        // across it mixes the potentials of faces at 90 deg, and the strip next to a cap took
        // twice its neighbour's lift (docs/theory.md, "Surface velocity"). The caps keep their
        // neighbours on both surfaces: the flow around the tip crosses them.
        if (wing_strips && mesh.strip(f) >= 0 && mesh.strip(g) < 0) continue;
        nb.push_back(g);
      }
    }
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return stencil;
}

Eigen::MatrixX3d surface_gradient(const SurfaceStencil& stencil, const kernels::PanelSet& panels, int offset,
                                  const Eigen::VectorXd& field) {
  const int nf = static_cast<int>(stencil.neighbours.size());
  Eigen::MatrixX3d grad = Eigen::MatrixX3d::Zero(nf, 3);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nf; ++f) {
    const std::vector<int>& nb = stencil.neighbours[static_cast<std::size_t>(f)];
    const int i = f + offset;
    const Eigen::Vector3d c = panels.centroid.row(i).transpose();
    const Eigen::Vector3d l = panels.l.row(i).transpose();
    const Eigen::Vector3d m = panels.m.row(i).transpose();
    const int n = static_cast<int>(nb.size());
    if (n < 2) continue;
    const bool quadratic = n >= 6;
    const int cols = quadratic ? 5 : 2;
    Eigen::MatrixXd a(n, cols);
    Eigen::VectorXd b(n);
    for (int k = 0; k < n; ++k) {
      const int j = nb[static_cast<std::size_t>(k)] + offset;
      const Eigen::Vector3d d = panels.centroid.row(j).transpose() - c;
      // Unfold the neighbour into the tangent plane keeping its distance (a first-order
      // geodesic map): plain projection shortens distances where the surface curves strongly,
      // as around a leading edge, and biases the gradient there.
      double x = d.dot(l);
      double y = d.dot(m);
      const double projected = std::sqrt(x * x + y * y);
      if (projected > 1e-12 * d.norm()) {
        const double stretch = d.norm() / projected;
        x *= stretch;
        y *= stretch;
      }
      // Inverse-distance weights keep the fit local where neighbour sizes differ.
      const double w = 1.0 / std::max(std::sqrt(x * x + y * y), 1e-300);
      a(k, 0) = w * x;
      a(k, 1) = w * y;
      if (quadratic) {
        a(k, 2) = w * x * x;
        a(k, 3) = w * x * y;
        a(k, 4) = w * y * y;
      }
      b(k) = w * (field(nb[static_cast<std::size_t>(k)]) - field(f));
    }
    const Eigen::VectorXd g = a.colPivHouseholderQr().solve(b);
    grad.row(f) = (g(0) * l + g(1) * m).transpose();
  }
  return grad;
}

}  // namespace upanel::solver
