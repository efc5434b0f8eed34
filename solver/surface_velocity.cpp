// Least-squares surface gradients on unstructured panel meshes.
#include "solver/surface_velocity.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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
  stencil.shared_corners.resize(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    std::vector<std::pair<int, std::uint8_t>> found;  // neighbour, corners of f it shares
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
        found.emplace_back(g, static_cast<std::uint8_t>(1u << c));
      }
    }
    std::sort(found.begin(), found.end());
    std::vector<int>& nb = stencil.neighbours[static_cast<std::size_t>(f)];
    std::vector<std::uint8_t>& shared = stencil.shared_corners[static_cast<std::size_t>(f)];
    for (const auto& [g, bit] : found)
      if (!nb.empty() && nb.back() == g)
        shared.back() |= bit;
      else {
        nb.push_back(g);
        shared.push_back(bit);
      }
  }
  return stencil;
}

namespace {

/// Centroid of panel j rotated into the plane of panel i about the corners of i they share
/// (`shared`, bit c for corner slot c): the rotation takes j's normal to i's, about the shared
/// edge or, for a vertex neighbour, about the axis normal to both normals through the vertex.
/// On a flat mesh it is the identity; across a fold it keeps the distance along the surface,
/// where the straight line between the centroids cuts the corner (half the surface path
/// across a coarse leading edge, which doubled the fitted velocity there).
Eigen::Vector3d unfolded(const kernels::PanelSet& panels, int i, int j, std::uint8_t shared) {
  Eigen::Vector3d hinge = Eigen::Vector3d::Zero();
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), last = Eigen::Vector3d::Zero();
  int count = 0;
  for (int c = 0; c < 4; ++c) {
    if ((shared & (1u << c)) == 0) continue;
    const Eigen::Vector3d corner = panels.corners.row(i).segment<3>(3 * c).transpose();
    if (count == 0) first = corner;
    last = corner;
    hinge += corner;
    ++count;
  }
  const Eigen::Vector3d cj = panels.centroid.row(j).transpose();
  if (count == 0) return cj;
  hinge /= count;
  const Eigen::Vector3d ni = panels.normal.row(i).transpose();
  const Eigen::Vector3d nj = panels.normal.row(j).transpose();
  const Eigen::Vector3d r = cj - hinge;
  Eigen::Vector3d axis = nj.cross(ni);
  const double s = axis.norm();
  const double cosine = std::clamp(nj.dot(ni), -1.0, 1.0);
  if (s < 1e-12) {
    if (cosine > 0.0) return cj;  // coplanar
    // Folded flat back on itself: turn half a revolution about the shared edge, or about the
    // in-plane line through the vertex normal to the neighbour's direction.
    axis = count >= 2 ? Eigen::Vector3d(last - first) : Eigen::Vector3d(ni.cross(r));
    if (axis.norm() <= 0.0) return cj;
  }
  return hinge + Eigen::AngleAxisd(std::atan2(s, cosine), axis.normalized()) * r;
}

}  // namespace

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
      const Eigen::Vector3d d =
          unfolded(panels, i, j, stencil.shared_corners[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)]) - c;
      const double x = d.dot(l);
      const double y = d.dot(m);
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
