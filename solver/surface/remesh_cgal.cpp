// Surface import, isotropic remeshing, quality statistics and the surface locator; the only
// translation unit of the project that includes CGAL (docs/architecture.md R1/R4).
#include "solver/surface/surface.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/limits.hpp"
#include "common/text.hpp"
#include "solver/surface/mesh_file_check.hpp"

namespace upanel::surface {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using EdgeIndex = SurfaceMesh::Edge_index;
namespace PMP = CGAL::Polygon_mesh_processing;

constexpr double kPi = 3.14159265358979323846;
/// How many offending items an error message lists before "... and K more".
constexpr int kMaxListed = 6;

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  InputProblem p;
  p.file = path;
  p.field = path.empty() ? std::string("mesh") : std::string();
  p.message = message;
  throw InputError(std::move(p));
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// "a, b, c and K more" of the first kMaxListed strings.
std::string list_items(const std::vector<std::string>& items) {
  std::string s;
  const int n = static_cast<int>(items.size());
  for (int i = 0; i < std::min(n, kMaxListed); ++i) {
    if (i > 0) s += "; ";
    s += items[static_cast<std::size_t>(i)];
  }
  if (n > kMaxListed) s += "; ... and " + std::to_string(n - kMaxListed) + " more";
  return s;
}

Eigen::Vector3d row(const Eigen::MatrixX3d& v, int i) { return v.row(i).transpose(); }

double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

/// Signed volume of a triangle soup about `origin` (divergence theorem; > 0 when outward).
double soup_volume(const Eigen::MatrixX3d& v, const Eigen::MatrixX4i& f, const Eigen::Vector3d& origin) {
  double vol = 0.0;
  const auto tri = [&](int a, int b, int c) {
    const Eigen::Vector3d pa = row(v, a) - origin;
    const Eigen::Vector3d pb = row(v, b) - origin;
    const Eigen::Vector3d pc = row(v, c) - origin;
    return pa.dot(pb.cross(pc)) / 6.0;
  };
  for (int i = 0; i < f.rows(); ++i) {
    if (f(i, 3) == geometry::kNoVertex) {
      vol += tri(f(i, 0), f(i, 1), f(i, 2));
    } else {  // mean of the two diagonal splits, as check_mesh does
      vol += 0.5 * (tri(f(i, 0), f(i, 1), f(i, 2)) + tri(f(i, 0), f(i, 2), f(i, 3)) + tri(f(i, 0), f(i, 1), f(i, 3)) +
                    tri(f(i, 1), f(i, 2), f(i, 3)));
    }
  }
  return vol;
}

Eigen::Vector3d bbox_centre(const Eigen::MatrixX3d& v) {
  if (v.rows() == 0) return Eigen::Vector3d::Zero();
  return 0.5 * (v.colwise().minCoeff() + v.colwise().maxCoeff()).transpose();
}

double bbox_diagonal(const Eigen::MatrixX3d& v) {
  if (v.rows() == 0) return 0.0;
  return (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
}

/// Triangles of a PanelMesh-style face array: quads split along v0-v2; row of each triangle.
void split_faces(const Eigen::MatrixX4i& faces, std::vector<std::array<int, 3>>& tris, std::vector<int>* rows) {
  tris.clear();
  if (rows) rows->clear();
  for (int f = 0; f < faces.rows(); ++f) {
    tris.push_back({faces(f, 0), faces(f, 1), faces(f, 2)});
    if (rows) rows->push_back(f);
    if (faces(f, 3) != geometry::kNoVertex) {
      tris.push_back({faces(f, 0), faces(f, 2), faces(f, 3)});
      if (rows) rows->push_back(f);
    }
  }
}

/// Topology and geometry problems of a triangle mesh (after merging), in import order.
/// Returns "" when closed, edge-manifold, consistently oriented and non-degenerate.
std::string topology_problems(const Eigen::MatrixX3d& v, const Eigen::MatrixX4i& f, double min_relative_area) {
  const int nf = static_cast<int>(f.rows());
  // Degenerate faces (repeated corners or ~zero area).
  double total_area = 0.0;
  std::vector<double> areas(static_cast<std::size_t>(nf));
  for (int i = 0; i < nf; ++i) {
    areas[static_cast<std::size_t>(i)] = triangle_area(row(v, f(i, 0)), row(v, f(i, 1)), row(v, f(i, 2)));
    total_area += areas[static_cast<std::size_t>(i)];
  }
  const double mean_area = nf > 0 ? total_area / nf : 0.0;
  std::vector<std::string> degenerate;
  for (int i = 0; i < nf; ++i) {
    const bool repeated = f(i, 0) == f(i, 1) || f(i, 1) == f(i, 2) || f(i, 2) == f(i, 0);
    if (repeated || !(areas[static_cast<std::size_t>(i)] > min_relative_area * mean_area)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "face %d (vertices %d, %d, %d): area %.3g", i, f(i, 0), f(i, 1), f(i, 2),
                    areas[static_cast<std::size_t>(i)]);
      degenerate.emplace_back(buf);
    }
  }
  if (!degenerate.empty())
    return std::to_string(degenerate.size()) +
           " degenerate face(s) (zero area or repeated vertex): " + list_items(degenerate);

  // Edge use: undirected edge -> (face, +1 if traversed low->high else -1).
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edges;
  for (int i = 0; i < nf; ++i)
    for (int k = 0; k < 3; ++k) {
      const int a = f(i, k), b = f(i, (k + 1) % 3);
      edges[{std::min(a, b), std::max(a, b)}].push_back({i, a < b ? 1 : -1});
    }
  std::vector<std::string> open, nonmanifold, flipped;
  for (const auto& [e, uses] : edges) {
    char buf[200];
    if (uses.size() == 1) {
      std::snprintf(buf, sizeof buf, "edge (%d, %d) of face %d", e.first, e.second, uses[0].first);
      open.emplace_back(buf);
    } else if (uses.size() > 2) {
      std::string fl;
      for (std::size_t u = 0; u < uses.size() && u < 5; ++u) fl += (u ? ", " : "") + std::to_string(uses[u].first);
      std::snprintf(buf, sizeof buf, "edge (%d, %d) shared by %zu faces (%s)", e.first, e.second, uses.size(),
                    fl.c_str());
      nonmanifold.emplace_back(buf);
    } else if (uses[0].second == uses[1].second) {
      std::snprintf(buf, sizeof buf, "faces %d and %d across edge (%d, %d)", uses[0].first, uses[1].first, e.first,
                    e.second);
      flipped.emplace_back(buf);
    }
  }
  if (!open.empty())
    return "surface is not closed: " + std::to_string(open.size()) +
           " open (boundary) edge(s), i.e. a hole: " + list_items(open);
  if (!nonmanifold.empty())
    return std::to_string(nonmanifold.size()) +
           " non-manifold edge(s) (shared by more than 2 faces): " + list_items(nonmanifold);
  if (!flipped.empty())
    return std::to_string(flipped.size()) + " edge(s) between inconsistently oriented faces: " + list_items(flipped);
  return {};
}

/// Builds a Surface_mesh of the triangles; returns the index of the first face add_face refused
/// (non-manifold vertex), or -1.
int to_surface_mesh(const Eigen::MatrixX3d& v, const std::vector<std::array<int, 3>>& tris, SurfaceMesh& sm) {
  sm.clear();
  std::vector<VertexIndex> vi(static_cast<std::size_t>(v.rows()));
  for (int i = 0; i < v.rows(); ++i) vi[static_cast<std::size_t>(i)] = sm.add_vertex(Point(v(i, 0), v(i, 1), v(i, 2)));
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const FaceIndex fi = sm.add_face(vi[static_cast<std::size_t>(tris[t][0])], vi[static_cast<std::size_t>(tris[t][1])],
                                     vi[static_cast<std::size_t>(tris[t][2])]);
    if (fi == SurfaceMesh::null_face()) return static_cast<int>(t);
  }
  return -1;
}

geometry::PanelMesh from_surface_mesh(SurfaceMesh sm, const std::string& name) {
  sm.collect_garbage();
  geometry::PanelMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (VertexIndex vi : sm.vertices()) {
    const Point& p = sm.point(vi);
    m.vertices.row(static_cast<Eigen::Index>(vi.idx())) << p.x(), p.y(), p.z();
  }
  m.faces.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 4);
  Eigen::Index r = 0;
  for (FaceIndex fi : sm.faces()) {
    int k = 0;
    for (VertexIndex vi : CGAL::vertices_around_face(sm.halfedge(fi), sm)) {
      if (k < 3) m.faces(r, k) = static_cast<int>(vi.idx());
      ++k;
    }
    m.faces(r, 3) = geometry::kNoVertex;
    ++r;
  }
  m.component = Eigen::VectorXi::Zero(m.faces.rows());
  m.strip = Eigen::VectorXi::Constant(m.faces.rows(), -1);
  m.component_names = {name.empty() ? std::string("surface") : name};
  return m;
}

using SoupPoints = std::vector<Point>;
using SoupPolygons = std::vector<std::vector<std::size_t>>;

bool read_soup(const std::string& path, const std::string& ext, SoupPoints& pts, SoupPolygons& polys) {
  const auto np = CGAL::parameters::verbose(false);
  if (ext == ".stl") return CGAL::IO::read_STL(path, pts, polys, np);
  if (ext == ".obj") return CGAL::IO::read_OBJ(path, pts, polys, np);
  // CGAL 5.5's OFF and PLY readers trust the counts and types a file declares (a garbled one
  // allocates gigabytes or dereferences a null pointer, found by fuzzing): mesh_file_check.hpp
  // walks the file's bytes first and names what is wrong, then CGAL reads those same bytes.
  if (ext == ".off" || ext == ".ply") {
    std::string bytes = read_file(path);
    const bool off = ext == ".off";
    if (const std::string why = off ? mesh_file::off_problem(bytes) : mesh_file::ply_problem(bytes); !why.empty())
      fail(path, "cannot parse as " + ext.substr(1) + ": " + why);
    std::istringstream is(std::move(bytes));
    return off ? CGAL::IO::read_OFF(is, pts, polys, np) : CGAL::IO::read_PLY(is, pts, polys, np);
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// import

geometry::PanelMesh import_surface(const std::string& path, const SurfaceImportOptions& options,
                                   std::vector<std::string>* notes) {
  if (!(std::isfinite(options.scale) && options.scale > 0.0))
    fail(path, "scale " + std::to_string(options.scale) + ": expected a finite value > 0");
  if (!(options.merge_tolerance >= 0.0)) fail(path, "merge tolerance must be >= 0");
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".off" && ext != ".ply")
    fail(path, "unknown surface format '" + ext + "': expected one of .stl, .obj, .off, .ply");

  std::error_code ec;
  if (const std::string why = input_file_problem(path); !why.empty())
    throw IoError("cannot read surface '" + path + "': " + why);
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IoError("cannot read surface '" + path + "': cannot open the file (permissions?)");
  }
  if (std::filesystem::file_size(path, ec) == 0) fail(path, "file is empty: expected a surface mesh");

  SoupPoints pts;
  SoupPolygons polys;
  bool ok = false;
  try {
    ok = read_soup(path, ext, pts, polys);
  } catch (const InputError&) {
    throw;
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, std::string("cannot parse as ") + ext.substr(1) + " (garbled or truncated file?): " + e.what());
  }
  if (!ok) fail(path, "cannot parse as " + ext.substr(1) + " file (garbled, truncated or not a surface mesh)");
  if (polys.empty())
    fail(path, "no faces found (" + std::to_string(pts.size()) +
                   " vertices; truncated or garbled file?): expected a closed surface of triangles");
  if (static_cast<double>(polys.size()) > static_cast<double>(max_panels()))
    fail(path,
         std::to_string(polys.size()) + " faces, above the limit of " + std::to_string(max_panels()) +
             " panels; expected a coarser surface (raise the limit with the environment variable UPANEL_MAX_PANELS, "
             "e.g. for `upanel mesh --target-panels N` to make a coarser copy)");

  // Vertices, scaled, checked for finiteness; polygons fan-triangulated.
  const int nv = static_cast<int>(pts.size());
  Eigen::MatrixX3d v(nv, 3);
  std::vector<std::string> bad;
  for (int i = 0; i < nv; ++i) {
    const Point& p = pts[static_cast<std::size_t>(i)];
    v.row(i) << options.scale * p.x(), options.scale * p.y(), options.scale * p.z();
    if (!v.row(i).allFinite()) bad.push_back("vertex " + std::to_string(i));
  }
  if (!bad.empty()) fail(path, std::to_string(bad.size()) + " non-finite vertex coordinate(s): " + list_items(bad));
  std::vector<std::array<int, 3>> tris;
  for (std::size_t k = 0; k < polys.size(); ++k) {
    const auto& poly = polys[k];
    if (poly.size() < 3) {
      bad.push_back("face " + std::to_string(k) + " has " + std::to_string(poly.size()) + " corner(s)");
      continue;
    }
    for (std::size_t c : poly)
      if (c >= pts.size()) {
        bad.push_back("face " + std::to_string(k) + " references vertex " + std::to_string(c) + " of " +
                      std::to_string(nv));
        break;
      }
    for (std::size_t c = 1; c + 1 < poly.size(); ++c)
      tris.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[c]), static_cast<int>(poly[c + 1])});
  }
  if (!bad.empty()) fail(path, std::to_string(bad.size()) + " invalid face(s): " + list_items(bad));

  geometry::PanelMesh mesh;
  mesh.vertices = v;
  mesh.faces.resize(static_cast<Eigen::Index>(tris.size()), 4);
  for (std::size_t t = 0; t < tris.size(); ++t)
    mesh.faces.row(static_cast<Eigen::Index>(t)) << tris[t][0], tris[t][1], tris[t][2], geometry::kNoVertex;
  mesh.component = Eigen::VectorXi::Zero(mesh.faces.rows());
  mesh.strip = Eigen::VectorXi::Constant(mesh.faces.rows(), -1);
  mesh.component_names = {options.component_name.empty() ? std::filesystem::path(path).stem().string()
                                                         : options.component_name};
  geometry::merge_close_vertices(mesh, options.merge_tolerance * bbox_diagonal(mesh.vertices));
  // Drop vertices no face uses (OBJ/OFF may carry extras) so indices stay compact.
  {
    std::vector<int> remap(static_cast<std::size_t>(mesh.vertices.rows()), -1);
    int used = 0;
    for (int f = 0; f < mesh.faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        int& r = remap[static_cast<std::size_t>(mesh.faces(f, k))];
        if (r < 0) r = used++;
      }
    Eigen::MatrixX3d compact(used, 3);
    for (std::size_t i = 0; i < remap.size(); ++i)
      if (remap[i] >= 0) compact.row(remap[i]) = mesh.vertices.row(static_cast<Eigen::Index>(i));
    for (int f = 0; f < mesh.faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) mesh.faces(f, k) = remap[static_cast<std::size_t>(mesh.faces(f, k))];
    mesh.vertices = compact;
  }

  const std::string topo = topology_problems(mesh.vertices, mesh.faces, options.min_relative_area);
  if (!topo.empty()) fail(path, topo);

  split_faces(mesh.faces, tris, nullptr);
  SurfaceMesh sm;
  const int refused = to_surface_mesh(mesh.vertices, tris, sm);
  if (refused >= 0)
    fail(path, "non-manifold vertex at face " + std::to_string(refused) + " (vertices " +
                   std::to_string(tris[static_cast<std::size_t>(refused)][0]) + ", " +
                   std::to_string(tris[static_cast<std::size_t>(refused)][1]) + ", " +
                   std::to_string(tris[static_cast<std::size_t>(refused)][2]) +
                   "): several surface sheets meet at one vertex");

  if (options.check_self_intersections) {
    std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
    PMP::self_intersections(sm, std::back_inserter(pairs));
    if (!pairs.empty()) {
      std::vector<std::string> items;
      for (const auto& [a, b] : pairs)
        items.push_back("faces " + std::to_string(a.idx()) + " and " + std::to_string(b.idx()));
      fail(path, "surface intersects itself: " + std::to_string(pairs.size()) +
                     " intersecting face pair(s): " + list_items(items));
    }
  }

  const double volume = soup_volume(mesh.vertices, mesh.faces, bbox_centre(mesh.vertices));
  const double diag = bbox_diagonal(mesh.vertices);
  if (!(std::abs(volume) > 1e-12 * diag * diag * diag))
    fail(path, "surface encloses no volume (" + std::to_string(volume) + "): expected a closed solid");
  if (volume < 0.0) {
    if (!options.fix_orientation)
      fail(path, "surface is inside out (enclosed volume " + std::to_string(volume) +
                     " < 0, normals point inwards): reverse the face order or enable orientation fixing");
    for (int f = 0; f < mesh.faces.rows(); ++f) std::swap(mesh.faces(f, 1), mesh.faces(f, 2));
    if (notes)
      notes->push_back(path + ": surface was inside out (volume " + std::to_string(volume) + "); all " +
                       std::to_string(mesh.faces.rows()) + " faces flipped to point outwards");
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// remeshing

namespace {

/// Target edge length at a point: the smallest of the base target and every box containing it.
double target_at(const Eigen::Vector3d& p, double base, const std::vector<RefineBox>& boxes) {
  double t = base;
  for (const RefineBox& b : boxes)
    if ((p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all()) t = std::min(t, base / b.factor);
  return t;
}

/// One remeshing of `input` with base edge `edge`: faces are grouped by their local target
/// (centroid in boxes) and remeshed coarse to fine, so every group is projected onto the still
/// unchanged input geometry and the finest box wins.
SurfaceMesh remesh_once(const SurfaceMesh& input, double edge, const RemeshOptions& options) {
  SurfaceMesh sm = input;
  auto [feature, created] = sm.add_property_map<EdgeIndex, bool>("e:upanel_feature", false);
  (void)created;
  PMP::detect_sharp_edges(sm, options.feature_angle_deg, feature);

  std::vector<double> targets = {edge};
  for (const RefineBox& b : options.refine) targets.push_back(edge / b.factor);
  std::sort(targets.begin(), targets.end(), std::greater<>());
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());

  for (double t : targets) {
    std::vector<FaceIndex> group;
    for (FaceIndex fi : sm.faces()) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (VertexIndex vi : CGAL::vertices_around_face(sm.halfedge(fi), sm)) {
        const Point& p = sm.point(vi);
        c += Eigen::Vector3d(p.x(), p.y(), p.z()) / 3.0;
      }
      if (target_at(c, edge, options.refine) == t) group.push_back(fi);
    }
    if (group.empty()) continue;
    PMP::isotropic_remeshing(group, t, sm,
                             CGAL::parameters::number_of_iterations(static_cast<unsigned int>(options.iterations))
                                 .edge_is_constrained_map(feature)
                                 .protect_constraints(false));
    sm.collect_garbage();
  }
  return sm;
}

/// Offsets every vertex along its area-weighted normal by one common distance so that the
/// enclosed volume becomes `target` (secant iteration on the offset; V is cubic in it).
void restore_volume(geometry::PanelMesh& m, double target) {
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(m.vertices.rows(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d n = (row(m.vertices, m.faces(f, 1)) - row(m.vertices, m.faces(f, 0)))
                                  .cross(row(m.vertices, m.faces(f, 2)) - row(m.vertices, m.faces(f, 0)));
    for (int k = 0; k < 3; ++k) normals.row(m.faces(f, k)) += n.transpose();
  }
  for (int i = 0; i < normals.rows(); ++i) {
    const double len = normals.row(i).norm();
    if (len > 0.0) normals.row(i) /= len;
  }
  const Eigen::MatrixX3d base = m.vertices;
  const Eigen::Vector3d origin = bbox_centre(base);
  const auto volume_at = [&](double d) {
    m.vertices = base + d * normals;
    return soup_volume(m.vertices, m.faces, origin);
  };
  double area = 0.0;
  for (int f = 0; f < m.num_faces(); ++f)
    area += triangle_area(row(base, m.faces(f, 0)), row(base, m.faces(f, 1)), row(base, m.faces(f, 2)));
  double d0 = 0.0, v0 = volume_at(0.0);
  double d1 = area > 0.0 ? (target - v0) / area : 0.0;  // dV/dd ~ area
  double v1 = volume_at(d1);
  for (int it = 0; it < 20 && std::abs(v1 - target) > 1e-13 * std::abs(target) && v1 != v0; ++it) {
    const double d2 = d1 + (target - v1) * (d1 - d0) / (v1 - v0);
    d0 = d1;
    v0 = v1;
    d1 = d2;
    v1 = volume_at(d1);
  }
}

}  // namespace

geometry::PanelMesh remesh_surface(const geometry::PanelMesh& mesh, const RemeshOptions& options) {
  const bool by_edge = options.target_edge > 0.0;
  const bool by_count = options.target_panels > 0;
  if (by_edge == by_count)
    fail("", "remeshing needs exactly one of target edge length (> 0) and target panel count (> 0)");
  if (by_edge && !std::isfinite(options.target_edge)) fail("", "target edge length must be finite");
  if (!(options.feature_angle_deg > 0.0 && options.feature_angle_deg < 180.0))
    fail("", "feature angle " + std::to_string(options.feature_angle_deg) + " deg: expected in (0, 180)");
  if (options.iterations < 1)
    fail("", "remeshing iterations " + std::to_string(options.iterations) + ": expected >= 1");
  if (!(options.panel_tolerance > 0.0)) fail("", "panel tolerance must be > 0");
  for (std::size_t b = 0; b < options.refine.size(); ++b) {
    const RefineBox& box = options.refine[b];
    if (!(box.factor > 0.0 && std::isfinite(box.factor)))
      fail("", "refine box " + std::to_string(b) + ": factor " + std::to_string(box.factor) + ", expected > 0");
    if (!box.lo.allFinite() || !box.hi.allFinite() || !(box.lo.array() <= box.hi.array()).all())
      fail("", "refine box " + std::to_string(b) + ": expected finite corners with lo <= hi");
  }

  geometry::PanelMesh merged = mesh;
  geometry::merge_close_vertices(merged, 1e-9 * bbox_diagonal(merged.vertices));
  std::vector<std::array<int, 3>> tris;
  split_faces(merged.faces, tris, nullptr);
  Eigen::MatrixX4i tri_faces(static_cast<Eigen::Index>(tris.size()), 4);
  for (std::size_t t = 0; t < tris.size(); ++t)
    tri_faces.row(static_cast<Eigen::Index>(t)) << tris[t][0], tris[t][1], tris[t][2], geometry::kNoVertex;
  const std::string topo = topology_problems(merged.vertices, tri_faces, 1e-10);
  if (!topo.empty()) fail("", "cannot remesh: " + topo);
  SurfaceMesh input;
  if (to_surface_mesh(merged.vertices, tris, input) >= 0 || !CGAL::is_closed(input))
    fail("", "cannot remesh: input is not a closed manifold surface");
  const std::string name = mesh.component_names.empty() ? std::string("surface") : mesh.component_names.front();

  const auto finish = [&](SurfaceMesh sm) {
    geometry::PanelMesh out = from_surface_mesh(std::move(sm), name);
    if (options.preserve_volume)
      restore_volume(out, soup_volume(merged.vertices, tri_faces, bbox_centre(merged.vertices)));
    return out;
  };
  double area = 0.0;
  for (const auto& t : tris)
    area += triangle_area(row(merged.vertices, t[0]), row(merged.vertices, t[1]), row(merged.vertices, t[2]));
  // The triangle count the target asks for, before any memory is spent on it: equilateral
  // triangles of the target edge covering the area, every refine box's factor squared where it
  // applies (counted over the whole area: an upper bound).
  {
    double finest = 1.0;
    for (const RefineBox& box : options.refine) finest = std::max(finest, box.factor);
    const double count = by_edge ? 4.0 * area / (std::sqrt(3.0) * options.target_edge * options.target_edge)
                                 : static_cast<double>(options.target_panels);
    const double bound = count * (by_edge ? finest * finest : 1.0);
    if (!(bound <= static_cast<double>(max_panels())))
      fail("", "remeshing to " +
                   (by_edge ? "edge " + format_sig(options.target_edge, 3) + " m" : std::string("that count")) +
                   " would make about " + format_sig(bound, 3) + " triangles (surface area " + format_sig(area, 4) +
                   " m^2), above the limit of " + std::to_string(max_panels()) +
                   " panels; expected a coarser target (raise the limit with the environment variable "
                   "UPANEL_MAX_PANELS)");
  }
  if (by_edge) return finish(remesh_once(input, options.target_edge, options));

  // Target count: first guess from equilateral triangles covering the area, then scale the edge
  // by sqrt(count / target) (count ~ 1 / edge^2) until within tolerance; keep the best.
  double edge = std::sqrt(4.0 * area / (std::sqrt(3.0) * options.target_panels));
  SurfaceMesh best;
  double best_err = std::numeric_limits<double>::infinity();
  for (int it = 0; it < std::max(1, options.max_count_iterations); ++it) {
    SurfaceMesh sm = remesh_once(input, edge, options);
    const double count = static_cast<double>(sm.number_of_faces());
    const double err = std::abs(count - options.target_panels) / options.target_panels;
    if (err < best_err) {
      best_err = err;
      best = std::move(sm);
    }
    if (err <= options.panel_tolerance) break;
    edge *= std::sqrt(count / options.target_panels);
  }
  return finish(std::move(best));
}

// ---------------------------------------------------------------------------------------------
// quality and output

MeshQuality mesh_quality(const geometry::PanelMesh& mesh) {
  MeshQuality q;
  q.panels = mesh.num_faces();
  q.vertices = mesh.num_vertices();
  if (q.panels == 0) return q;
  double amin = std::numeric_limits<double>::infinity(), amax = 0.0;
  double min_angle = kPi, edge_sum = 0.0;
  int edge_count = 0;
  for (int f = 0; f < q.panels; ++f) {
    const int n = mesh.is_triangle(f) ? 3 : 4;
    std::array<Eigen::Vector3d, 4> p;
    for (int k = 0; k < n; ++k) p[static_cast<std::size_t>(k)] = row(mesh.vertices, mesh.faces(f, k));
    const double a = n == 3 ? triangle_area(p[0], p[1], p[2]) : 0.5 * (p[2] - p[0]).cross(p[3] - p[1]).norm();
    q.area += a;
    amin = std::min(amin, a);
    amax = std::max(amax, a);
    double emin = std::numeric_limits<double>::infinity(), emax = 0.0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d& c = p[static_cast<std::size_t>(k)];
      const Eigen::Vector3d& nx = p[static_cast<std::size_t>((k + 1) % n)];
      const Eigen::Vector3d& pr = p[static_cast<std::size_t>((k + n - 1) % n)];
      const double e = (nx - c).norm();
      emin = std::min(emin, e);
      emax = std::max(emax, e);
      edge_sum += e;
      ++edge_count;
      const Eigen::Vector3d u = nx - c, w = pr - c;
      const double un = u.norm(), wn = w.norm();
      const double ang = (un > 0 && wn > 0) ? std::acos(std::clamp(u.dot(w) / (un * wn), -1.0, 1.0)) : 0.0;
      min_angle = std::min(min_angle, ang);
    }
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, emin > 0 ? emax / emin : std::numeric_limits<double>::infinity());
  }
  q.volume = soup_volume(mesh.vertices, mesh.faces, bbox_centre(mesh.vertices));
  q.area_ratio = amin > 0 ? amax / amin : std::numeric_limits<double>::infinity();
  q.min_angle_deg = min_angle * 180.0 / kPi;
  q.mean_edge = edge_count > 0 ? edge_sum / edge_count : 0.0;
  return q;
}

void write_surface(const geometry::PanelMesh& mesh, const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".vtp") fail(path, "unknown output format '" + ext + "': expected .obj or .vtp");
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os(tmp);
    if (!os) throw IoError("cannot write '" + path + "': cannot create '" + tmp + "'");
    os.precision(17);
    const int nf = mesh.num_faces();
    if (ext == ".obj") {
      os << "# upanel surface: " << mesh.num_vertices() << " vertices, " << nf << " faces\n";
      for (int i = 0; i < mesh.num_vertices(); ++i)
        os << "v " << mesh.vertices(i, 0) << ' ' << mesh.vertices(i, 1) << ' ' << mesh.vertices(i, 2) << '\n';
      for (int f = 0; f < nf; ++f) {
        os << 'f';
        for (int k = 0; k < (mesh.is_triangle(f) ? 3 : 4); ++k) os << ' ' << mesh.faces(f, k) + 1;
        os << '\n';
      }
    } else {
      long connectivity = 0;
      for (int f = 0; f < nf; ++f) connectivity += mesh.is_triangle(f) ? 3 : 4;
      os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
         << "<PolyData>\n<Piece NumberOfPoints=\"" << mesh.num_vertices() << "\" NumberOfPolys=\"" << nf << "\">\n"
         << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (int i = 0; i < mesh.num_vertices(); ++i)
        os << mesh.vertices(i, 0) << ' ' << mesh.vertices(i, 1) << ' ' << mesh.vertices(i, 2) << '\n';
      os << "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (int f = 0; f < nf; ++f) {
        for (int k = 0; k < (mesh.is_triangle(f) ? 3 : 4); ++k) os << mesh.faces(f, k) << ' ';
        os << '\n';
      }
      os << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      long off = 0;
      for (int f = 0; f < nf; ++f) {
        off += mesh.is_triangle(f) ? 3 : 4;
        os << off << '\n';
      }
      os << "</DataArray>\n</Polys>\n<CellData Scalars=\"component\">\n"
         << "<DataArray type=\"Int32\" Name=\"component\" format=\"ascii\">\n";
      for (int f = 0; f < nf; ++f) os << (mesh.component.size() == nf ? mesh.component(f) : 0) << '\n';
      os << "</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
      (void)connectivity;
    }
    os.flush();
    if (!os) throw IoError("cannot write '" + path + "': write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError("cannot write '" + path + "': " + ec.message());
  }
}

// ---------------------------------------------------------------------------------------------
// surface locator

struct SurfaceLocator::Impl {
  using Triangle = Kernel::Triangle_3;
  using Iterator = std::vector<Triangle>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
  using Traits = CGAL::AABB_traits<Kernel, Primitive>;
  using Tree = CGAL::AABB_tree<Traits>;

  std::vector<Triangle> triangles;  // never resized after the tree is built (the tree holds iterators)
  std::vector<int> rows;            // input face row of each triangle
  std::vector<Eigen::Vector3d> normals;
  Tree tree;
  CGAL::Bbox_3 bbox;
  double ray_length = 0.0;  // longer than the bbox diagonal, so a ray segment leaves the box
};

SurfaceLocator::SurfaceLocator() = default;
SurfaceLocator::~SurfaceLocator() = default;
SurfaceLocator::SurfaceLocator(SurfaceLocator&&) noexcept = default;
SurfaceLocator& SurfaceLocator::operator=(SurfaceLocator&&) noexcept = default;

void SurfaceLocator::build(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX4i& faces) {
  const int nv = static_cast<int>(vertices.rows());
  const int ncol = faces.cols();
  for (int f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < ncol; ++k) {
      const int i = faces(f, k);
      if ((k < 3 || i != geometry::kNoVertex) && (i < 0 || i >= nv))
        fail("", "surface locator: face " + std::to_string(f) + " references vertex " + std::to_string(i) + " of " +
                     std::to_string(nv));
    }
  impl_.reset();  // only after validation: a rejected build leaves the previous one usable
  if (faces.rows() == 0) return;
  auto impl = std::make_unique<Impl>();
  std::vector<std::array<int, 3>> tris;
  std::vector<int> rows;
  split_faces(faces, tris, &rows);
  impl->triangles.reserve(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Eigen::Vector3d a = row(vertices, tris[t][0]), b = row(vertices, tris[t][1]), c = row(vertices, tris[t][2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;  // zero-area triangles change neither parity nor distance
    impl->triangles.emplace_back(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z()), Point(c.x(), c.y(), c.z()));
    impl->rows.push_back(rows[t]);
    impl->normals.push_back(n.normalized());
  }
  if (impl->triangles.empty()) return;
  impl->tree.rebuild(impl->triangles.cbegin(), impl->triangles.cend());
  impl->tree.build();
  impl->tree.accelerate_distance_queries();  // builds the kd-tree now, so const queries never build
  impl->bbox = impl->tree.bbox();
  const double dx = impl->bbox.xmax() - impl->bbox.xmin(), dy = impl->bbox.ymax() - impl->bbox.ymin(),
               dz = impl->bbox.zmax() - impl->bbox.zmin();
  impl->ray_length = 2.0 * std::sqrt(dx * dx + dy * dy + dz * dz) + 1.0;
  impl_ = std::move(impl);
}

bool SurfaceLocator::empty() const { return !impl_; }

bool SurfaceLocator::inside(const Eigen::Vector3d& p) const {
  if (!impl_) return false;
  const CGAL::Bbox_3& bb = impl_->bbox;
  if (p.x() <= bb.xmin() || p.x() >= bb.xmax() || p.y() <= bb.ymin() || p.y() >= bb.ymax() || p.z() <= bb.zmin() ||
      p.z() >= bb.zmax())
    return false;
  // Parity of crossings of a segment from p leaving the box, decided with exact orientation
  // predicates; a segment through an edge or vertex (degenerate) is retried in another direction.
  static const std::array<std::array<double, 3>, 6> kDirections = {
      {{0.5773502691896258, 0.5570860145311556, 0.5969700114839355},
       {-0.3090169943749474, 0.8660254037844386, 0.3930148773049413},
       {0.7071067811865476, -0.1732050807568877, 0.6855425676276640},
       {-0.6324555320336759, -0.5477225575051661, 0.5477225575051661},
       {0.2672612419124244, -0.5345224838248488, -0.8017837257372732},
       {-0.8944271909999159, 0.2236067977499790, -0.3872983346207417}}};
  const Point pp(p.x(), p.y(), p.z());
  std::vector<Impl::Iterator> hits;
  for (const auto& d : kDirections) {
    const Point q(p.x() + impl_->ray_length * d[0], p.y() + impl_->ray_length * d[1], p.z() + impl_->ray_length * d[2]);
    hits.clear();
    impl_->tree.all_intersected_primitives(Kernel::Segment_3(pp, q), std::back_inserter(hits));
    int crossings = 0;
    bool degenerate = false;
    for (const Impl::Iterator& it : hits) {
      const Point& a = it->vertex(0);
      const Point& b = it->vertex(1);
      const Point& c = it->vertex(2);
      const CGAL::Orientation o1 = CGAL::orientation(pp, q, a, b);
      const CGAL::Orientation o2 = CGAL::orientation(pp, q, b, c);
      const CGAL::Orientation o3 = CGAL::orientation(pp, q, c, a);
      if (o1 == CGAL::COPLANAR || o2 == CGAL::COPLANAR || o3 == CGAL::COPLANAR) {
        degenerate = true;  // through an edge or a vertex, or in the triangle's plane
        break;
      }
      if (!(o1 == o2 && o2 == o3)) continue;  // the line misses the triangle
      const CGAL::Orientation sp = CGAL::orientation(a, b, c, pp);
      if (sp == CGAL::COPLANAR) return false;  // p lies on the surface
      if (sp != CGAL::orientation(a, b, c, q)) ++crossings;
    }
    if (!degenerate) return (crossings % 2) == 1;
  }
  // Every direction grazed an edge (practically impossible): fall back on the nearest normal.
  const Nearest n = nearest(p);
  return n.distance > 0.0 && (p - n.point).dot(n.normal) < 0.0;
}

SurfaceLocator::Nearest SurfaceLocator::nearest(const Eigen::Vector3d& p) const {
  if (!impl_) throw std::logic_error("SurfaceLocator::nearest on an empty locator");
  const auto [q, it] = impl_->tree.closest_point_and_primitive(Point(p.x(), p.y(), p.z()));
  const std::size_t t = static_cast<std::size_t>(it - impl_->triangles.cbegin());
  Nearest n;
  n.point = Eigen::Vector3d(q.x(), q.y(), q.z());
  n.normal = impl_->normals[t];
  n.distance = (p - n.point).norm();
  n.face = impl_->rows[t];
  return n;
}

}  // namespace upanel::surface
