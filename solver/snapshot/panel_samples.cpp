// Panel areas from the snapshot's vertices and faces, and the field samples they weight.
#include "solver/snapshot/panel_samples.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace upanel::snapshot {

Eigen::VectorXd panel_areas(const Snapshot& s) {
  const int nf = s.num_faces();
  const auto nv = static_cast<int>(s.vertices.rows());
  Eigen::VectorXd areas = Eigen::VectorXd::Zero(nf);
  for (int f = 0; f < nf; ++f) {
    const int corners = s.faces(f, 3) < 0 ? 3 : 4;
    bool valid = true;
    for (int i = 0; i < corners; ++i) valid = valid && s.faces(f, i) >= 0 && s.faces(f, i) < nv;
    if (!valid) continue;
    const auto p = [&](int i) -> Eigen::Vector3d { return s.vertices.row(s.faces(f, i)).transpose(); };
    const Eigen::Vector3d twice_area = corners == 3 ? Eigen::Vector3d((p(1) - p(0)).cross(p(2) - p(0)))
                                                    : Eigen::Vector3d((p(2) - p(0)).cross(p(3) - p(1)));
    areas(f) = 0.5 * twice_area.norm();
  }
  return areas;
}

std::vector<WeightedValue> area_weighted(const Snapshot& s, const Eigen::VectorXd& values, PanelKind kind) {
  const int nf = s.num_faces();
  if (values.size() != nf)
    throw std::invalid_argument("area_weighted: " + std::to_string(values.size()) + " values for " +
                                std::to_string(nf) + " faces");
  const Eigen::VectorXd areas = panel_areas(s);
  std::vector<WeightedValue> out;
  out.reserve(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f)
    if (s.kind(f) == static_cast<int>(kind) && std::isfinite(values(f))) out.push_back({values(f), areas(f)});
  return out;
}

}  // namespace upanel::snapshot
