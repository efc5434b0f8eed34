// Builds the struct-of-arrays panel geometry (frames, areas, projected corners) the kernels use.
#include "solver/kernels/panels.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "common/errors.hpp"

namespace upanel::kernels {
namespace {

/// A normal whose length is below this fraction of the squared panel size marks a panel that
/// has collapsed to a line or a point; it gets zero area and an arbitrary frame, so its
/// influence vanishes instead of turning into NaN (a wake row can be shed with zero length).
constexpr double kDegenerateRelativeArea = 1e-14;

Eigen::Vector3d any_unit_perpendicular(const Eigen::Vector3d& v) {
  // Cross with the coordinate axis least aligned with v, so the result is never tiny.
  Eigen::Index axis = 0;
  v.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
  const Eigen::Vector3d p = v.cross(e);
  const double len = p.norm();
  return len > 0.0 ? Eigen::Vector3d(p / len) : Eigen::Vector3d::UnitZ();
}

}  // namespace

PanelSet make_panel_set(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX4i& faces) {
  const int num_faces = static_cast<int>(faces.rows());
  const int num_vertices = static_cast<int>(vertices.rows());

  PanelSet set;
  set.centroid.resize(num_faces, 3);
  set.normal.resize(num_faces, 3);
  set.l.resize(num_faces, 3);
  set.m.resize(num_faces, 3);
  set.area.resize(num_faces);
  set.radius.resize(num_faces);
  set.corners.resize(num_faces, 12);
  set.local.resize(num_faces, 8);
  set.num_corners.resize(num_faces);

  for (int f = 0; f < num_faces; ++f) {
    const bool triangle = faces(f, 3) < 0;
    const int nc = triangle ? 3 : 4;
    std::array<Eigen::Vector3d, 4> v;
    for (int k = 0; k < 4; ++k) {
      const int index = faces(f, (triangle && k == 3) ? 2 : k);
      if (index < 0 || index >= num_vertices) {
        throw InputError(InputProblem{"", 0, 0, "faces[" + std::to_string(f) + "][" + std::to_string(k) + "]",
                                      "got vertex index " + std::to_string(index) + ", expected 0 <= index < " +
                                          std::to_string(num_vertices) + (k == 3 ? " (or -1 for a triangle)" : "")});
      }
      v[k] = vertices.row(index).transpose();
    }

    // Katz & Plotkin §12.1: the panel normal is along the cross product of the diagonals,
    // (v2 - v0) x (v3 - v1); for a triangle (v3 = v2) this equals (v1 - v0) x (v2 - v0).
    const Eigen::Vector3d diagonal_cross = triangle ? Eigen::Vector3d((v[1] - v[0]).cross(v[2] - v[0]))
                                                    : Eigen::Vector3d((v[2] - v[0]).cross(v[3] - v[1]));
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k = 0; k < nc; ++k) mean += v[k];
    mean /= nc;
    double size2 = 0.0;
    for (int k = 0; k < nc; ++k) size2 = std::max(size2, (v[k] - mean).squaredNorm());

    const double cross_norm = diagonal_cross.norm();
    const bool degenerate = !(cross_norm > kDegenerateRelativeArea * size2);
    Eigen::Vector3d n;
    if (!degenerate) {
      n = diagonal_cross / cross_norm;
    } else {
      // Frame only; area is zero below. Pick a normal perpendicular to the longest chord.
      Eigen::Vector3d chord = Eigen::Vector3d::UnitX();
      double best = 0.0;
      for (int a = 0; a < nc; ++a) {
        for (int b = a + 1; b < nc; ++b) {
          const double len2 = (v[b] - v[a]).squaredNorm();
          if (len2 > best) {
            best = len2;
            chord = v[b] - v[a];
          }
        }
      }
      n = any_unit_perpendicular(chord);
    }

    // Project the corners onto the plane through their mean, normal to n (flat-panel model).
    std::array<Eigen::Vector3d, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = v[k] - ((v[k] - mean).dot(n)) * n;

    // Area centroid of the projected polygon from the two triangles (q0 q1 q2), (q0 q2 q3).
    const double area1 = 0.5 * (q[1] - q[0]).cross(q[2] - q[0]).dot(n);
    const double area2 = 0.5 * (q[2] - q[0]).cross(q[3] - q[0]).dot(n);
    const double area = degenerate ? 0.0 : area1 + area2;
    Eigen::Vector3d c = mean;
    if (area > 0.0) {
      c = (area1 * (q[0] + q[1] + q[2]) + area2 * (q[0] + q[2] + q[3])) / (3.0 * (area1 + area2));
    }

    // In-plane axis l: from the centroid towards the midpoint of edge 1-2.
    Eigen::Vector3d l = 0.5 * (q[1] + q[2]) - c;
    l -= l.dot(n) * n;
    if (!(l.norm() > 1e-12 * std::sqrt(size2))) l = q[2] - q[1];
    l -= l.dot(n) * n;
    l = l.norm() > 0.0 ? Eigen::Vector3d(l.normalized()) : any_unit_perpendicular(n);
    const Eigen::Vector3d m = n.cross(l);

    double radius = 0.0;
    for (int k = 0; k < nc; ++k) radius = std::max(radius, (v[k] - c).norm());

    set.centroid.row(f) = c.transpose();
    set.normal.row(f) = n.transpose();
    set.l.row(f) = l.transpose();
    set.m.row(f) = m.transpose();
    set.area(f) = area;
    set.radius(f) = radius;
    set.num_corners(f) = nc;
    for (int k = 0; k < 4; ++k) {
      set.corners.block<1, 3>(f, 3 * k) = v[k].transpose();
      const Eigen::Vector3d rel = q[k] - c;
      set.local(f, 2 * k) = rel.dot(l);
      set.local(f, 2 * k + 1) = rel.dot(m);
    }
  }
  return set;
}

}  // namespace upanel::kernels
