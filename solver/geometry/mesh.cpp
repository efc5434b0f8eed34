// Panel mesh validity checks (closed, manifold, outward, non-degenerate) and mesh editing.
#include "solver/geometry/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace upanel::geometry {

namespace {

/// How many problems require_valid_mesh quotes before summarising the rest as a count.
constexpr std::size_t kQuotedProblems = 8;

/// A closed component whose |volume| is below this fraction of area^(3/2) encloses nothing
/// (e.g. two panels glued back to back); round-off on real bodies is ~1e-15.
constexpr double kFlatVolumeFraction = 1e-12;

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey& o) const { return i == o.i && j == o.j && k == o.k; }
};

struct CellHash {
  std::size_t operator()(const CellKey& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(c.j) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.k) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

/// rep[v]: the first vertex (in index order) within `tolerance` of v, greedily, so every
/// cluster is named by its lowest original index. Non-finite vertices stay alone.
std::vector<int> vertex_representatives(const Eigen::MatrixX3d& v, double tolerance) {
  const int n = static_cast<int>(v.rows());
  std::vector<int> rep(static_cast<std::size_t>(n));
  std::iota(rep.begin(), rep.end(), 0);
  if (n == 0) return rep;
  if (tolerance <= 0.0) {
    std::map<std::array<double, 3>, int> exact;
    for (int i = 0; i < n; ++i) {
      const std::array<double, 3> key{v(i, 0), v(i, 1), v(i, 2)};
      if (!std::isfinite(key[0]) || !std::isfinite(key[1]) || !std::isfinite(key[2])) continue;
      auto [it, inserted] = exact.emplace(key, i);
      rep[static_cast<std::size_t>(i)] = it->second;
    }
    return rep;
  }
  std::unordered_map<CellKey, std::vector<int>, CellHash> cells;
  cells.reserve(static_cast<std::size_t>(n));
  const double tol2 = tolerance * tolerance;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = v.row(i).transpose();
    if (!p.allFinite()) continue;
    const CellKey c{static_cast<std::int64_t>(std::floor(p.x() / tolerance)),
                    static_cast<std::int64_t>(std::floor(p.y() / tolerance)),
                    static_cast<std::int64_t>(std::floor(p.z() / tolerance))};
    int found = -1;
    for (int di = -1; di <= 1 && found < 0; ++di) {
      for (int dj = -1; dj <= 1 && found < 0; ++dj) {
        for (int dk = -1; dk <= 1 && found < 0; ++dk) {
          auto it = cells.find(CellKey{c.i + di, c.j + dj, c.k + dk});
          if (it == cells.end()) continue;
          for (int r : it->second) {
            if ((v.row(r).transpose() - p).squaredNorm() <= tol2) {
              if (found < 0 || r < found) found = r;
            }
          }
        }
      }
    }
    if (found >= 0) {
      rep[static_cast<std::size_t>(i)] = found;
    } else {
      cells[c].push_back(i);
    }
  }
  return rep;
}

/// Corner count of face f as stored (3 or 4).
int corners(const PanelMesh& mesh, int f) { return mesh.is_triangle(f) ? 3 : 4; }

/// Vector area of a face with the header's normal convention; |result| / 2 is the area.
Eigen::Vector3d twice_vector_area(const PanelMesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0)).transpose();
  const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1)).transpose();
  const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2)).transpose();
  if (mesh.is_triangle(f)) return (b - a).cross(c - a);
  const Eigen::Vector3d d = mesh.vertices.row(mesh.faces(f, 3)).transpose();
  return (c - a).cross(d - b);
}

/// Six times the signed volume of the cone from `origin` to face f. Quads average both
/// diagonal splits, so the result does not depend on which diagonal a warped quad "has".
double six_cone_volume(const PanelMesh& mesh, int f, const Eigen::Vector3d& origin) {
  auto p = [&](int k) -> Eigen::Vector3d { return mesh.vertices.row(mesh.faces(f, k)).transpose() - origin; };
  auto tet = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return a.dot(b.cross(c));
  };
  if (mesh.is_triangle(f)) return tet(p(0), p(1), p(2));
  const Eigen::Vector3d a = p(0), b = p(1), c = p(2), d = p(3);
  return 0.5 * (tet(a, b, c) + tet(a, c, d) + tet(a, b, d) + tet(b, c, d));
}

/// Union-find over faces.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

struct HalfEdge {
  int a, b;  // undirected key, a < b
  int face;
  bool forward;  // traversed a -> b
};

}  // namespace

MeshCheckReport check_mesh(const PanelMesh& mesh, const MeshCheckOptions& options) {
  MeshCheckReport report;
  std::vector<std::string>& problems = report.problems;
  const int nf = mesh.num_faces();
  const int nv = mesh.num_vertices();
  if (nf == 0) {
    problems.emplace_back("mesh has no panels");
    return report;
  }
  if (mesh.component.size() != 0 && mesh.component.size() != nf) {
    problems.push_back("component has " + std::to_string(mesh.component.size()) + " entries, expected " +
                       std::to_string(nf) + " (one per panel)");
  }
  if (mesh.component_names.empty()) problems.emplace_back("component_names is empty, expected at least one name");
  for (Eigen::Index f = 0; f < mesh.component.size() && f < nf; ++f) {
    const int c = mesh.component(f);
    if (c < 0 || c >= static_cast<int>(mesh.component_names.size())) {
      problems.push_back("panel " + std::to_string(f) + ": component " + std::to_string(c) + " has no name (" +
                         std::to_string(mesh.component_names.size()) + " component names)");
      break;
    }
  }
  if (mesh.strip.size() != 0 && mesh.strip.size() != nf) {
    problems.push_back("strip has " + std::to_string(mesh.strip.size()) + " entries, expected " + std::to_string(nf) +
                       " (one per panel)");
  }
  for (int v = 0; v < nv; ++v) {
    if (!mesh.vertices.row(v).allFinite())
      problems.push_back("vertex " + std::to_string(v) + ": non-finite coordinates");
  }

  // Faces with valid indices take part in the geometric and topological checks.
  std::vector<char> valid(static_cast<std::size_t>(nf), 1);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < corners(mesh, f); ++k) {
      const int vi = mesh.faces(f, k);
      if (vi < 0 || vi >= nv) {
        problems.push_back("panel " + std::to_string(f) + ": vertex index " + std::to_string(vi) +
                           " out of range [0, " + std::to_string(nv) + ")");
        valid[static_cast<std::size_t>(f)] = 0;
        break;
      }
      if (!mesh.vertices.row(vi).allFinite()) valid[static_cast<std::size_t>(f)] = 0;
    }
  }

  // Areas and degenerate panels.
  std::vector<double> area(static_cast<std::size_t>(nf), 0.0);
  int counted = 0;
  for (int f = 0; f < nf; ++f) {
    if (!valid[static_cast<std::size_t>(f)]) continue;
    area[static_cast<std::size_t>(f)] = 0.5 * twice_vector_area(mesh, f).norm();
    report.area += area[static_cast<std::size_t>(f)];
    ++counted;
  }
  const double mean_area = counted > 0 ? report.area / counted : 0.0;
  for (int f = 0; f < nf; ++f) {
    if (!valid[static_cast<std::size_t>(f)]) continue;
    const double a = area[static_cast<std::size_t>(f)];
    if (!(a > options.min_relative_area * mean_area) || a == 0.0) {
      problems.push_back("panel " + std::to_string(f) + ": area " + format_sig(a) + " (degenerate, below " +
                         format_sig(options.min_relative_area) + " x mean panel area " + format_sig(mean_area) + ")");
    }
  }

  // Topology on a copy with near-duplicate vertices merged (seams of generators).
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  bool first = true;
  for (int v = 0; v < nv; ++v) {
    if (!mesh.vertices.row(v).allFinite()) continue;
    const Eigen::Vector3d p = mesh.vertices.row(v).transpose();
    if (first) {
      lo = hi = p;
      first = false;
    } else {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double diagonal = (hi - lo).norm();
  const std::vector<int> rep = vertex_representatives(mesh.vertices, options.merge_tolerance * diagonal);

  std::vector<HalfEdge> edges;
  edges.reserve(static_cast<std::size_t>(nf) * 4);
  std::vector<std::vector<int>> polygon(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    if (!valid[static_cast<std::size_t>(f)]) continue;
    std::vector<int> poly;
    for (int k = 0; k < corners(mesh, f); ++k) poly.push_back(rep[static_cast<std::size_t>(mesh.faces(f, k))]);
    // Remove cyclically repeated corners: a quad with a collapsed edge is a triangle.
    std::vector<int> reduced;
    for (std::size_t k = 0; k < poly.size(); ++k)
      if (poly[k] != poly[(k + 1) % poly.size()]) reduced.push_back(poly[k]);
    std::vector<int> sorted = reduced;
    std::sort(sorted.begin(), sorted.end());
    if (reduced.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      problems.push_back("panel " + std::to_string(f) + ": corners collapse onto " + std::to_string(sorted.size()) +
                         " distinct vertices (degenerate)");
      valid[static_cast<std::size_t>(f)] = 0;
      continue;
    }
    for (std::size_t k = 0; k < reduced.size(); ++k) {
      const int a = reduced[k];
      const int b = reduced[(k + 1) % reduced.size()];
      edges.push_back(HalfEdge{std::min(a, b), std::max(a, b), f, a < b});
    }
    polygon[static_cast<std::size_t>(f)] = std::move(reduced);
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });

  DisjointSets sets(nf);
  std::vector<char> face_in_bad_edge(static_cast<std::size_t>(nf), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    const std::size_t count = j - i;
    const std::string edge = "edge (" + std::to_string(edges[i].a) + ", " + std::to_string(edges[i].b) + ")";
    for (std::size_t k = i + 1; k < j; ++k) sets.unite(edges[i].face, edges[k].face);
    if (count == 1) {
      problems.push_back(edge + " of panel " + std::to_string(edges[i].face) +
                         " is open: it borders only one panel (expected a closed surface)");
      face_in_bad_edge[static_cast<std::size_t>(edges[i].face)] = 1;
    } else if (count == 2) {
      if (edges[i].forward == edges[i + 1].forward) {
        problems.push_back("panels " + std::to_string(edges[i].face) + " and " + std::to_string(edges[i + 1].face) +
                           " are inconsistently oriented: both traverse " + edge +
                           " in the same direction (one of them is flipped)");
        face_in_bad_edge[static_cast<std::size_t>(edges[i].face)] = 1;
        face_in_bad_edge[static_cast<std::size_t>(edges[i + 1].face)] = 1;
      }
    } else {
      std::string list;
      for (std::size_t k = i; k < j; ++k) {
        if (k > i) list += ", ";
        list += std::to_string(edges[k].face);
        face_in_bad_edge[static_cast<std::size_t>(edges[k].face)] = 1;
      }
      problems.push_back(edge + " is non-manifold: shared by " + std::to_string(count) + " panels (" + list +
                         "), expected exactly 2");
    }
    i = j;
  }

  // Enclosed volume per connected component (divergence theorem about the bbox centre).
  const Eigen::Vector3d origin = 0.5 * (lo + hi);
  std::map<int, double> component_volume;
  std::map<int, double> component_area;
  std::map<int, int> component_size;
  std::map<int, bool> component_clean;
  for (int f = 0; f < nf; ++f) {
    if (!valid[static_cast<std::size_t>(f)]) continue;
    const int root = sets.find(f);
    const double vol = six_cone_volume(mesh, f, origin) / 6.0;
    report.volume += vol;
    component_volume[root] += vol;
    component_area[root] += area[static_cast<std::size_t>(f)];
    component_size[root] += 1;
    if (!component_clean.count(root)) component_clean[root] = true;
    if (face_in_bad_edge[static_cast<std::size_t>(f)]) component_clean[root] = false;
  }
  for (const auto& [root, vol] : component_volume) {
    if (!component_clean[root]) continue;  // an open or misoriented surface has no meaningful volume
    const std::string which = component_volume.size() == 1 ? std::string("mesh")
                                                           : "component of " + std::to_string(component_size[root]) +
                                                                 " panels containing panel " + std::to_string(root);
    const double scale = std::pow(component_area[root], 1.5);
    if (std::abs(vol) <= kFlatVolumeFraction * scale) {
      problems.push_back(which + " encloses no volume (volume " + format_sig(vol) + "), expected a closed body");
    } else if (vol < 0.0) {
      problems.push_back(which + " is inside out (enclosed volume " + format_sig(vol) +
                         " < 0): panels must be counter-clockwise seen from outside");
    }
  }

  // Trailing edges: both panels must touch the edge.
  for (std::size_t s = 0; s < mesh.trailing_edges.size(); ++s) {
    const TrailingEdgeSegment& te = mesh.trailing_edges[s];
    const std::string name = "trailing edge " + std::to_string(s);
    if (te.v0 < 0 || te.v0 >= nv || te.v1 < 0 || te.v1 >= nv) {
      problems.push_back(name + ": vertex " + std::to_string(te.v0 < 0 || te.v0 >= nv ? te.v0 : te.v1) +
                         " out of range [0, " + std::to_string(nv) + ")");
      continue;
    }
    if (rep[static_cast<std::size_t>(te.v0)] == rep[static_cast<std::size_t>(te.v1)]) {
      problems.push_back(name + ": vertices " + std::to_string(te.v0) + " and " + std::to_string(te.v1) +
                         " coincide (zero-length edge)");
    }
    for (int side = 0; side < 2; ++side) {
      const int f = side == 0 ? te.upper_panel : te.lower_panel;
      const char* label = side == 0 ? "upper" : "lower";
      if (f < 0 || f >= nf) {
        problems.push_back(name + ": " + label + " panel " + std::to_string(f) + " out of range [0, " +
                           std::to_string(nf) + ")");
        continue;
      }
      const std::vector<int>& poly = polygon[static_cast<std::size_t>(f)];
      for (int v : {te.v0, te.v1}) {
        if (std::find(poly.begin(), poly.end(), rep[static_cast<std::size_t>(v)]) == poly.end()) {
          problems.push_back(name + ": " + label + " panel " + std::to_string(f) + " does not contain vertex " +
                             std::to_string(v));
        }
      }
    }
    if (te.upper_panel == te.lower_panel) {
      problems.push_back(name + ": upper and lower panel are the same panel " + std::to_string(te.upper_panel));
    }
  }
  return report;
}

void require_valid_mesh(const PanelMesh& mesh, const std::string& what, const MeshCheckOptions& options) {
  const MeshCheckReport report = check_mesh(mesh, options);
  if (report.ok()) return;
  std::string message = "invalid panel mesh (" + std::to_string(report.problems.size()) +
                        (report.problems.size() == 1 ? " problem" : " problems") + "): ";
  for (std::size_t i = 0; i < report.problems.size() && i < kQuotedProblems; ++i) {
    if (i) message += "; ";
    message += report.problems[i];
  }
  if (report.problems.size() > kQuotedProblems) {
    message += "; and " + std::to_string(report.problems.size() - kQuotedProblems) + " more";
  }
  InputProblem p;
  p.field = what;
  p.message = message;
  throw InputError(p);
}

void merge_close_vertices(PanelMesh& mesh, double tolerance) {
  if (!(tolerance >= 0.0)) {
    InputProblem p;
    p.field = "merge tolerance";
    p.message = "got " + format_sig(tolerance) + ", expected >= 0 [m]";
    throw InputError(p);
  }
  const std::vector<int> rep = vertex_representatives(mesh.vertices, tolerance);
  const int nv = mesh.num_vertices();
  std::vector<int> new_index(static_cast<std::size_t>(nv), -1);
  int kept = 0;
  for (int v = 0; v < nv; ++v)
    if (rep[static_cast<std::size_t>(v)] == v) new_index[static_cast<std::size_t>(v)] = kept++;
  Eigen::MatrixX3d vertices(kept, 3);
  for (int v = 0; v < nv; ++v)
    if (rep[static_cast<std::size_t>(v)] == v)
      vertices.row(new_index[static_cast<std::size_t>(v)]) = mesh.vertices.row(v);
  auto map = [&](int v) {
    return (v < 0 || v >= nv) ? v : new_index[static_cast<std::size_t>(rep[static_cast<std::size_t>(v)])];
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int n = corners(mesh, f);
    std::array<int, 4> c{kNoVertex, kNoVertex, kNoVertex, kNoVertex};
    for (int k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] = map(mesh.faces(f, k));
    if (n == 4) {
      // A quad whose one edge collapsed is a triangle: drop the repeated corner, keep the order.
      int repeated = -1;
      int repeats = 0;
      for (int k = 0; k < 4; ++k) {
        if (c[static_cast<std::size_t>(k)] == c[static_cast<std::size_t>((k + 1) % 4)]) {
          repeated = k;
          ++repeats;
        }
      }
      if (repeats == 1) {
        std::array<int, 4> t{kNoVertex, kNoVertex, kNoVertex, kNoVertex};
        int m = 0;
        for (int k = 0; k < 4; ++k)
          if (k != repeated) t[static_cast<std::size_t>(m++)] = c[static_cast<std::size_t>(k)];
        c = t;
      }
    }
    for (int k = 0; k < 4; ++k) mesh.faces(f, k) = c[static_cast<std::size_t>(k)];
  }
  for (TrailingEdgeSegment& te : mesh.trailing_edges) {
    te.v0 = map(te.v0);
    te.v1 = map(te.v1);
  }
  mesh.vertices = std::move(vertices);
}

void append_mesh(PanelMesh& mesh, const PanelMesh& part) {
  const int v_offset = mesh.num_vertices();
  const int f_offset = mesh.num_faces();
  const int c_offset = static_cast<int>(mesh.component_names.size());
  const int nf_part = part.num_faces();
  const int nf = f_offset + nf_part;

  // Keep the one-entry-per-panel invariant even when either side left the optional arrays empty.
  if (mesh.component.size() != f_offset) mesh.component = Eigen::VectorXi::Zero(f_offset);
  if (mesh.strip.size() != f_offset) mesh.strip = Eigen::VectorXi::Constant(f_offset, -1);

  Eigen::MatrixX3d vertices(v_offset + part.num_vertices(), 3);
  vertices.topRows(v_offset) = mesh.vertices;
  vertices.bottomRows(part.num_vertices()) = part.vertices;
  mesh.vertices = std::move(vertices);

  Eigen::MatrixX4i faces(nf, 4);
  faces.topRows(f_offset) = mesh.faces;
  for (int f = 0; f < nf_part; ++f)
    for (int k = 0; k < 4; ++k) {
      const int v = part.faces(f, k);
      faces(f_offset + f, k) = v == kNoVertex ? kNoVertex : v + v_offset;
    }
  mesh.faces = std::move(faces);

  std::vector<std::string> part_names = part.component_names;
  if (part_names.empty() && nf_part > 0) part_names.push_back("component " + std::to_string(c_offset));
  Eigen::VectorXi component(nf);
  component.head(f_offset) = mesh.component;
  for (int f = 0; f < nf_part; ++f)
    component(f_offset + f) = (part.component.size() == nf_part ? part.component(f) : 0) + c_offset;
  mesh.component = std::move(component);
  mesh.component_names.insert(mesh.component_names.end(), part_names.begin(), part_names.end());

  Eigen::VectorXi strip(nf);
  strip.head(f_offset) = mesh.strip;
  for (int f = 0; f < nf_part; ++f) strip(f_offset + f) = part.strip.size() == nf_part ? part.strip(f) : -1;
  mesh.strip = std::move(strip);

  for (TrailingEdgeSegment te : part.trailing_edges) {
    te.upper_panel += f_offset;
    te.lower_panel += f_offset;
    te.v0 += v_offset;
    te.v1 += v_offset;
    mesh.trailing_edges.push_back(te);
  }
}

void transform_mesh(PanelMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Eigen::MatrixX3d moved = mesh.vertices * rotation.transpose();
  moved.rowwise() += translation.transpose();
  mesh.vertices = std::move(moved);
}

}  // namespace upanel::geometry
