#include "solver/geometry/plane_cut.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace upanel::geometry {

std::vector<CutPoint> plane_cut(const PanelMesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                const Eigen::Vector3d& side, const Eigen::Vector3d& along) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d u = (along - along.dot(n) * n).normalized();
  const Eigen::Vector3d w = n.cross(u);
  // Distances below this fraction of the mesh size count as on the plane, so a plane laid
  // along a row of edges picks one row of faces, not both or neither.
  const double size = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
  const double on_plane = 1e-12 * std::max(size, 1e-300);
  std::vector<CutPoint> out;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int corners = mesh.is_triangle(f) ? 3 : 4;
    Eigen::Vector3d v[4];
    double d[4];
    double lo = 0.0, hi = 0.0;
    int on = 0;
    for (int k = 0; k < corners; ++k) {
      v[k] = mesh.vertices.row(mesh.faces(f, k)).transpose();
      d[k] = (v[k] - point).dot(n);
      if (std::abs(d[k]) < on_plane) d[k] = 0.0;
      on += d[k] == 0.0 ? 1 : 0;
      lo = k == 0 ? d[k] : std::min(lo, d[k]);
      hi = k == 0 ? d[k] : std::max(hi, d[k]);
    }
    // Crossed, or an edge lies in the plane and the face is on its negative side; a face that
    // only touches the plane at a corner is not crossed.
    if (!(lo < 0.0 && (hi > 0.0 || on >= 2))) continue;
    if (side.squaredNorm() > 0.0) {
      const Eigen::Vector3d area = corners == 3 ? Eigen::Vector3d((v[1] - v[0]).cross(v[2] - v[0]))
                                                : Eigen::Vector3d((v[2] - v[0]).cross(v[3] - v[1]));
      if (area.dot(side) <= 0.0) continue;
    }
    // The crossing points of the edges that change sign (a vertex on the plane is one).
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    int found = 0;
    for (int k = 0; k < corners && found < 2; ++k) {
      const int j = (k + 1) % corners;
      if (d[k] == 0.0) {
        (found == 0 ? a : b) = v[k];
        ++found;
      } else if ((d[k] < 0.0) != (d[j] < 0.0) && d[j] != 0.0) {
        (found == 0 ? a : b) = v[k] + d[k] / (d[k] - d[j]) * (v[j] - v[k]);
        ++found;
      }
    }
    if (found < 2) b = a;
    CutPoint c;
    c.panel = f;
    c.midpoint = 0.5 * (a + b);
    c.s = (c.midpoint - point).dot(u);
    out.push_back(c);
  }
  if (side.squaredNorm() > 0.0 || out.empty()) {
    std::stable_sort(out.begin(), out.end(), [](const CutPoint& p, const CutPoint& q) { return p.s < q.s; });
    return out;
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const CutPoint& c : out) centre += c.midpoint;
  centre /= static_cast<double>(out.size());
  const CutPoint* first =
      &*std::max_element(out.begin(), out.end(), [](const auto& p, const auto& q) { return p.s < q.s; });
  const Eigen::Vector3d r0 = first->midpoint - centre;
  const double a0 = std::atan2(r0.dot(w), r0.dot(u));
  const auto angle = [&](const CutPoint& c) {
    const Eigen::Vector3d r = c.midpoint - centre;
    double a = std::atan2(r.dot(w), r.dot(u)) - a0;
    if (a < -1e-12) a += 2.0 * std::numbers::pi;
    return a;
  };
  std::stable_sort(out.begin(), out.end(), [&](const CutPoint& p, const CutPoint& q) { return angle(p) < angle(q); });
  return out;
}

}  // namespace upanel::geometry
