// Reference lengths and areas of shapes (reference.hpp).
#include "solver/geometry/reference.hpp"

#include <Eigen/Geometry>
#include <numbers>

namespace upanel::geometry {

RevolutionStats profile_stats(const Eigen::MatrixX2d& p) {
  RevolutionStats s;
  if (p.rows() < 2) return s;
  s.length = p(p.rows() - 1, 0) - p(0, 0);
  s.max_radius = p.col(1).maxCoeff();
  double volume = 0.0, moment = 0.0;
  for (Eigen::Index i = 0; i + 1 < p.rows(); ++i) {
    const double x0 = p(i, 0), h = p(i + 1, 0) - p(i, 0), r0 = p(i, 1), dr = p(i + 1, 1) - p(i, 1);
    const double a = r0 * r0 + r0 * dr + dr * dr / 3.0;                    // int_0^1 r^2 dt
    const double b = r0 * r0 / 2.0 + 2.0 * r0 * dr / 3.0 + dr * dr / 4.0;  // int_0^1 t r^2 dt
    volume += h * a;
    moment += h * (x0 * a + h * b);
  }
  s.centroid_x = volume > 0.0 ? moment / volume : 0.5 * (p(0, 0) + p(p.rows() - 1, 0));
  return s;
}

std::pair<double, double> wing_area_span(const WingSpec& w) {
  const double y0 = w.stations.front().y, y1 = w.stations.back().y;
  double half = 0.0;
  if (w.planform == Planform::Elliptic) {
    half = std::numbers::pi / 4.0 * w.stations.front().chord * y1;
  } else {
    for (std::size_t i = 0; i + 1 < w.stations.size(); ++i)
      half += 0.5 * (w.stations[i].chord + w.stations[i + 1].chord) * (w.stations[i + 1].y - w.stations[i].y);
  }
  return w.mirror ? std::pair{2.0 * half, 2.0 * y1} : std::pair{half, y1 - y0};
}

RevolutionStats mesh_stats(const PanelMesh& m) {
  RevolutionStats s;
  if (m.num_vertices() == 0) return s;
  const Eigen::Vector3d lo = m.vertices.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = m.vertices.colwise().maxCoeff().transpose();
  s.length = hi.x() - lo.x();
  s.max_radius = 0.25 * ((hi.y() - lo.y()) + (hi.z() - lo.z()));
  // Volume centroid from signed tetrahedra (centre, a, b, c); quads as two triangles.
  const Eigen::Vector3d o = 0.5 * (lo + hi);
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int f = 0; f < m.num_faces(); ++f) {
    const int corners = m.is_triangle(f) ? 3 : 4;
    for (int k = 1; k + 1 < corners; ++k) {
      const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)).transpose() - o;
      const Eigen::Vector3d b = m.vertices.row(m.faces(f, k)).transpose() - o;
      const Eigen::Vector3d c = m.vertices.row(m.faces(f, k + 1)).transpose() - o;
      const double v = a.dot(b.cross(c)) / 6.0;
      volume += v;
      moment += v * (a + b + c) / 4.0;
    }
  }
  s.centroid_x = (volume > 0.0 ? moment.x() / volume : 0.0) + o.x();
  return s;
}

}  // namespace upanel::geometry
