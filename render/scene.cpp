// Fields, ranges and bounds of snapshots, and their triangulation with crease-aware normals.
#include "render/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "render/errors.hpp"
#include "solver/snapshot/panel_samples.hpp"

namespace upanel::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

int corner_count(const snapshot::Snapshot& s, int f) { return s.faces(f, 3) < 0 ? 3 : 4; }

/// Fan-summed normal: area-weighted (|n| = 2·area for a planar polygon), also for warped quads.
Eigen::Vector3d newell_normal(const snapshot::Snapshot& s, int f) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const int k = corner_count(s, f);
  const Eigen::Vector3d o = s.vertices.row(s.faces(f, 0)).transpose();
  for (int i = 1; i + 1 < k; ++i) {
    const Eigen::Vector3d a = s.vertices.row(s.faces(f, i)).transpose() - o;
    const Eigen::Vector3d b = s.vertices.row(s.faces(f, i + 1)).transpose() - o;
    n += a.cross(b);
  }
  return n;
}

void check_rows(const std::string& name, Eigen::Index rows, int faces) {
  if (rows != faces)
    throw RenderError("snapshot: array '" + name + "' has " + std::to_string(rows) + " rows, expected one per face (" +
                      std::to_string(faces) + ")");
}

}  // namespace

std::string to_string(Field field) {
  switch (field) {
    case Field::Cp: return "cp";
    case Field::Mu: return "mu";
    case Field::Sigma: return "sigma";
    case Field::VelocityMagnitude: return "velocity";
  }
  return "cp";
}

Field field_from_string(const std::string& text, const std::string& option) {
  if (text == "cp") return Field::Cp;
  if (text == "mu") return Field::Mu;
  if (text == "sigma") return Field::Sigma;
  if (text == "velocity" || text == "vmag" || text == "|v|") return Field::VelocityMagnitude;
  throw RenderOptionError(option + ": '" + text + "' is not one of cp, mu, sigma, velocity");
}

std::string field_name(Field field) {
  switch (field) {
    case Field::Cp: return "Cp";
    case Field::Mu: return "mu";
    case Field::Sigma: return "sigma";
    case Field::VelocityMagnitude: return "|V|";
  }
  return "";
}

std::string field_unit(Field field) {
  switch (field) {
    case Field::Cp: return "";
    case Field::Mu: return "m^2/s";
    case Field::Sigma: return "m/s";
    case Field::VelocityMagnitude: return "m/s";
  }
  return "";
}

ColourMap default_colour_map(Field field) {
  return field == Field::VelocityMagnitude ? ColourMap::Viridis : ColourMap::Coolwarm;
}

void validate_snapshot(const snapshot::Snapshot& s) {
  const int nf = s.num_faces();
  const auto nv = s.vertices.rows();
  check_rows("kind", s.kind.size(), nf);
  check_rows("body_id", s.body_id.size(), nf);
  for (int f = 0; f < nf; ++f) {
    for (int i = 0; i < 4; ++i) {
      const int v = s.faces(f, i);
      if (i == 3 && v == -1) break;
      if (v < 0 || v >= nv)
        throw RenderError("snapshot: face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " of " +
                          std::to_string(nv));
    }
    if (s.kind(f) != static_cast<int>(snapshot::PanelKind::Body) &&
        s.kind(f) != static_cast<int>(snapshot::PanelKind::Wake))
      throw RenderError("snapshot: face " + std::to_string(f) + " has kind " + std::to_string(s.kind(f)) +
                        " (expected 0 body or 1 wake)");
  }
}

Eigen::VectorXd field_values(const snapshot::Snapshot& s, Field field) {
  const int nf = s.num_faces();
  switch (field) {
    case Field::Cp: check_rows("cp", s.cp.size(), nf); return s.cp;
    case Field::Mu: check_rows("mu", s.mu.size(), nf); return s.mu;
    case Field::Sigma: check_rows("sigma", s.sigma.size(), nf); return s.sigma;
    case Field::VelocityMagnitude: check_rows("velocity", s.velocity.rows(), nf); return s.velocity.rowwise().norm();
  }
  return Eigen::VectorXd::Zero(nf);
}

FieldRange field_range(const snapshot::Snapshot& s, Field field, snapshot::PanelKind kind) {
  FieldRange r;
  const int k = static_cast<int>(kind);
  bool any = false;
  for (int f = 0; f < s.num_faces() && !any; ++f) any = s.kind(f) == k;
  if (!any) return r;
  const Eigen::VectorXd v = field_values(s, field);
  for (int f = 0; f < s.num_faces(); ++f)
    if (s.kind(f) == k) r.include(v(f));
  return r;
}

std::vector<WeightedValue> field_samples(const snapshot::Snapshot& s, Field field, snapshot::PanelKind kind) {
  const int k = static_cast<int>(kind);
  bool any = false;
  for (int f = 0; f < s.num_faces() && !any; ++f) any = s.kind(f) == k;
  if (!any) return {};
  return snapshot::area_weighted(s, field_values(s, field), kind);
}

FieldRange automatic_range(const snapshot::Snapshot& s, Field field, snapshot::PanelKind kind,
                           const ColourRangeRule& rule) {
  return to_field_range(automatic_colour_range(field_samples(s, field, kind), rule));
}

FieldRange to_field_range(const ColourRange& range) {
  FieldRange r;
  r.include(range.min);
  r.include(range.max);
  return r;
}

Bounds panel_bounds(const snapshot::Snapshot& s, snapshot::PanelKind kind) {
  Bounds b;
  const int k = static_cast<int>(kind);
  for (int f = 0; f < s.num_faces(); ++f) {
    if (s.kind(f) != k) continue;
    for (int i = 0; i < corner_count(s, f); ++i) b.include(Eigen::Vector3d(s.vertices.row(s.faces(f, i)).transpose()));
  }
  return b;
}

Bounds scene_bounds(const snapshot::Snapshot& s) {
  Bounds b = panel_bounds(s, snapshot::PanelKind::Body);
  b.include(panel_bounds(s, snapshot::PanelKind::Wake));
  return b;
}

Eigen::Vector3d body_reference_point(const snapshot::Snapshot& s, int body_id) {
  std::vector<char> used(static_cast<std::size_t>(s.vertices.rows()), 0);
  for (int f = 0; f < s.num_faces(); ++f) {
    if (s.kind(f) != static_cast<int>(snapshot::PanelKind::Body) || s.body_id(f) != body_id) continue;
    for (int i = 0; i < corner_count(s, f); ++i) used[static_cast<std::size_t>(s.faces(f, i))] = 1;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (Eigen::Index v = 0; v < s.vertices.rows(); ++v) {
    if (!used[static_cast<std::size_t>(v)]) continue;
    sum += s.vertices.row(v).transpose();
    ++n;
  }
  if (n == 0)
    throw RenderOptionError("follow: body " + std::to_string(body_id) + " has no panels in step " +
                            std::to_string(s.step));
  return sum / n;
}

TriangleMesh build_mesh(const snapshot::Snapshot& s, snapshot::PanelKind kind, const MeshStyle& style,
                        const Eigen::Vector3d& origin, const Eigen::Vector3d& sort_eye,
                        const Eigen::Vector3d& sort_forward) {
  const int nf = s.num_faces();
  const int k = static_cast<int>(kind);
  const auto nv = static_cast<std::size_t>(s.vertices.rows());
  std::vector<int> faces;
  for (int f = 0; f < nf; ++f)
    if (s.kind(f) == k) faces.push_back(f);
  TriangleMesh mesh;
  if (faces.empty()) return mesh;
  if (style.values.size() != nf) throw RenderError("build_mesh: values must have one row per face");

  // Vertex → incident faces of this kind (compressed rows), for normals and smoothed values.
  std::vector<int> start(nv + 1, 0);
  for (int f : faces)
    for (int i = 0; i < corner_count(s, f); ++i) ++start[static_cast<std::size_t>(s.faces(f, i)) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> incident(static_cast<std::size_t>(start.back()));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int f : faces)
      for (int i = 0; i < corner_count(s, f); ++i)
        incident[static_cast<std::size_t>(fill[static_cast<std::size_t>(s.faces(f, i))]++)] = f;
  }
  std::vector<Eigen::Vector3d> normal(static_cast<std::size_t>(nf), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> unit(static_cast<std::size_t>(nf), Eigen::Vector3d::Zero());
  for (int f : faces) {
    normal[static_cast<std::size_t>(f)] = newell_normal(s, f);
    const double len = normal[static_cast<std::size_t>(f)].norm();
    if (len > 0.0) unit[static_cast<std::size_t>(f)] = normal[static_cast<std::size_t>(f)] / len;
  }
  std::vector<double> vertex_value;
  if (style.smooth_values) {
    vertex_value.assign(nv, 0.0);
    for (std::size_t v = 0; v < nv; ++v) {
      double sum = 0.0;
      double weight = 0.0;
      for (int j = start[v]; j < start[v + 1]; ++j) {
        const int g = incident[static_cast<std::size_t>(j)];
        if (s.body_id(g) != s.body_id(incident[static_cast<std::size_t>(start[v])])) continue;
        const double w = normal[static_cast<std::size_t>(g)].norm() + 1e-300;
        sum += w * style.values(g);
        weight += w;
      }
      vertex_value[v] = weight > 0.0 ? sum / weight : 0.0;
    }
  }

  if (sort_eye.allFinite()) {
    std::vector<double> depth(static_cast<std::size_t>(nf), 0.0);
    for (int f : faces) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i = 0; i < corner_count(s, f); ++i) c += s.vertices.row(s.faces(f, i)).transpose();
      depth[static_cast<std::size_t>(f)] = (c / corner_count(s, f) - sort_eye).dot(sort_forward);
    }
    // Stable, with the face index as tie-break: the same input always draws in the same order.
    std::stable_sort(faces.begin(), faces.end(), [&](int a, int b) {
      return depth[static_cast<std::size_t>(a)] > depth[static_cast<std::size_t>(b)];
    });
  }

  const double cos_crease = std::cos(style.crease_angle_deg * kPi / 180.0);
  mesh.data.reserve(faces.size() * 6 * kFloatsPerVertex);
  const auto corner_normal = [&](int f, int v) -> Eigen::Vector3d {
    const Eigen::Vector3d& nf_unit = unit[static_cast<std::size_t>(f)];
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int j = start[static_cast<std::size_t>(v)]; j < start[static_cast<std::size_t>(v) + 1]; ++j) {
      const int g = incident[static_cast<std::size_t>(j)];
      if (s.body_id(g) != s.body_id(f)) continue;
      if (unit[static_cast<std::size_t>(g)].dot(nf_unit) >= cos_crease) n += normal[static_cast<std::size_t>(g)];
    }
    const double len = n.norm();
    return len > 0.0 ? Eigen::Vector3d(n / len) : nf_unit;
  };
  const auto emit = [&](int f, int v, const Eigen::Vector3f& rgb, float e0, float e1, float e2) {
    const Eigen::Vector3d p = s.vertices.row(v).transpose() - origin;
    const Eigen::Vector3d n = corner_normal(f, v);
    Eigen::Vector3f c = rgb;
    if (style.smooth_values)
      c = map_colour(style.colour_map,
                     colour_position(vertex_value[static_cast<std::size_t>(v)], style.range, style.centre));
    const float row[kFloatsPerVertex] = {static_cast<float>(p.x()),
                                         static_cast<float>(p.y()),
                                         static_cast<float>(p.z()),
                                         static_cast<float>(n.x()),
                                         static_cast<float>(n.y()),
                                         static_cast<float>(n.z()),
                                         c.x(),
                                         c.y(),
                                         c.z(),
                                         style.alpha,
                                         e0,
                                         e1,
                                         e2};
    mesh.data.insert(mesh.data.end(), row, row + kFloatsPerVertex);
  };
  for (int f : faces) {
    if (unit[static_cast<std::size_t>(f)].squaredNorm() == 0.0) continue;  // degenerate panel
    const Eigen::Vector3f rgb =
        map_colour(style.colour_map, colour_position(style.values(f), style.range, style.centre));
    const int a = s.faces(f, 0);
    const int b = s.faces(f, 1);
    const int c = s.faces(f, 2);
    if (corner_count(s, f) == 3) {
      emit(f, a, rgb, 1, 0, 0);
      emit(f, b, rgb, 0, 1, 0);
      emit(f, c, rgb, 0, 0, 1);
    } else {
      // Diagonal a–c: the coordinate of the vertex opposite it is 1 everywhere, so no edge shows.
      const int d = s.faces(f, 3);
      emit(f, a, rgb, 1, 1, 0);
      emit(f, b, rgb, 0, 1, 0);
      emit(f, c, rgb, 0, 1, 1);
      emit(f, a, rgb, 1, 0, 1);
      emit(f, c, rgb, 0, 1, 1);
      emit(f, d, rgb, 0, 0, 1);
    }
  }
  return mesh;
}

}  // namespace upanel::render
