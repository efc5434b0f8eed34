// Bodies overlapping, at t = 0 and at every time step: solid-angle winding numbers of each
// body's vertices about the other bodies' closed surfaces (no CGAL: the doublet kernel already
// integrates solid angles).
#include "solver/overlap.hpp"

#include <algorithm>
#include <cstdio>

#include "common/errors.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/kinematics.hpp"

namespace upanel::solver {

namespace {

/// Points per block of the influence matrix (block x panels doubles of memory at a time).
constexpr Eigen::Index kBlock = 256;

/// A pair counts as not moved relative to each other when no point of either moved more than
/// this fraction of the smaller body's size: 1000 times below the winding test's inward offset,
/// far above the round-off of the poses (1e-16 of the distances travelled).
constexpr double kStillFraction = 1e-9;

/// The pairs not checked: ancestor and descendant, unless `check_attached`.
std::vector<std::vector<bool>> attached_pairs(const std::vector<int>& parents, bool check_attached) {
  const std::size_t n = parents.size();
  std::vector<std::vector<bool>> skip(n, std::vector<bool>(n, false));
  if (!check_attached)
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        skip[a][b] = is_ancestor(parents, static_cast<int>(a), static_cast<int>(b)) ||
                     is_ancestor(parents, static_cast<int>(b), static_cast<int>(a));
  return skip;
}

/// Boxes given by centre and half extents intersect (touching counts).
bool boxes_intersect(const Eigen::Vector3d& ca, const Eigen::Vector3d& ha, const Eigen::Vector3d& cb,
                     const Eigen::Vector3d& hb) {
  return ((ca - cb).cwiseAbs().array() <= (ha + hb).array()).all();
}

/// Unit vertex normals: the sum of the (area-weighted) normals of the faces using each
/// vertex, normalised; zero rows for vertices no face uses.
Eigen::MatrixX3d vertex_normals(const BodySurface& s) {
  Eigen::MatrixX3d n = Eigen::MatrixX3d::Zero(s.vertices.rows(), 3);
  const auto v = [&](int i) -> Eigen::Vector3d { return s.vertices.row(i).transpose(); };
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    const bool tri = s.faces(f, 3) < 0;
    const Eigen::Vector3d fn =
        tri ? Eigen::Vector3d((v(s.faces(f, 1)) - v(s.faces(f, 0))).cross(v(s.faces(f, 2)) - v(s.faces(f, 0))))
            : Eigen::Vector3d((v(s.faces(f, 2)) - v(s.faces(f, 0))).cross(v(s.faces(f, 3)) - v(s.faces(f, 1))));
    for (int c = 0; c < (tri ? 3 : 4); ++c) n.row(s.faces(f, c)) += fn.transpose();
  }
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    const double len = n.row(i).norm();
    if (len > 0.0) n.row(i) /= len;
  }
  return n;
}

}  // namespace

Eigen::VectorXd winding_numbers(const kernels::PanelSet& panels, const Eigen::MatrixX3d& points) {
  // The unit doublet potential of a flat panel is -Omega / (4 pi), Omega the solid angle it
  // subtends seen from the side its normal points to (K&P §10.4.2), so the closed surface sums
  // to -1 inside and 0 outside. The far-field point-doublet switch is exact to its ratio,
  // which is far below the gap between the inside and outside values.
  kernels::KernelOptions options;
  Eigen::VectorXd w(points.rows());
  Eigen::MatrixXd c;
  for (Eigen::Index start = 0; start < points.rows(); start += kBlock) {
    const Eigen::Index n = std::min(kBlock, points.rows() - start);
    const Eigen::MatrixX3d block = points.middleRows(start, n);
    kernels::potential_influence(panels, block, false, options, c, nullptr);
    w.segment(start, n) = c.rowwise().sum();
  }
  return w;
}

std::optional<Overlap> find_overlap(const std::vector<BodySurface>& bodies, const std::vector<std::vector<bool>>& skip,
                                    const OverlapOptions& options) {
  const int n = static_cast<int>(bodies.size());
  std::vector<Eigen::Vector3d> lo(bodies.size()), hi(bodies.size());
  std::vector<kernels::PanelSet> panels(bodies.size());
  std::vector<bool> have_panels(bodies.size(), false);
  std::vector<Eigen::MatrixX3d> normals(bodies.size());
  for (int b = 0; b < n; ++b) {
    const Eigen::MatrixX3d& v = bodies[static_cast<std::size_t>(b)].vertices;
    if (v.rows() == 0) continue;
    lo[static_cast<std::size_t>(b)] = v.colwise().minCoeff().transpose();
    hi[static_cast<std::size_t>(b)] = v.colwise().maxCoeff().transpose();
  }
  for (int a = 0; a < n; ++a) {
    const BodySurface& inner = bodies[static_cast<std::size_t>(a)];
    for (int b = 0; b < n; ++b) {
      const BodySurface& outer = bodies[static_cast<std::size_t>(b)];
      if (a == b || inner.vertices.rows() == 0 || outer.faces.rows() == 0) continue;
      if (skip[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)]) continue;
      const Eigen::Vector3d& blo = lo[static_cast<std::size_t>(b)];
      const Eigen::Vector3d& bhi = hi[static_cast<std::size_t>(b)];
      const Eigen::Vector3d& alo = lo[static_cast<std::size_t>(a)];
      const Eigen::Vector3d& ahi = hi[static_cast<std::size_t>(a)];
      // Disjoint boxes: no vertex of one is in the other's box (and no vertex normals needed).
      if (!boxes_intersect(0.5 * (alo + ahi), 0.5 * (ahi - alo), 0.5 * (blo + bhi), 0.5 * (bhi - blo))) continue;
      if (normals[static_cast<std::size_t>(a)].rows() == 0)
        normals[static_cast<std::size_t>(a)] = vertex_normals(inner);
      const Eigen::MatrixX3d& vn = normals[static_cast<std::size_t>(a)];
      const double offset =
          options.inward_offset * (hi[static_cast<std::size_t>(a)] - lo[static_cast<std::size_t>(a)]).norm();
      std::vector<int> candidates;
      for (Eigen::Index i = 0; i < inner.vertices.rows(); ++i) {
        const Eigen::Vector3d p = inner.vertices.row(i).transpose();
        if (vn.row(i).squaredNorm() == 0.0) continue;  // unused vertex
        if ((p.array() >= blo.array()).all() && (p.array() <= bhi.array()).all())
          candidates.push_back(static_cast<int>(i));
      }
      if (candidates.empty()) continue;
      if (!have_panels[static_cast<std::size_t>(b)]) {
        panels[static_cast<std::size_t>(b)] = kernels::make_panel_set(outer.vertices, outer.faces);
        have_panels[static_cast<std::size_t>(b)] = true;
      }
      Eigen::MatrixX3d points(static_cast<Eigen::Index>(candidates.size()), 3);
      for (std::size_t k = 0; k < candidates.size(); ++k)
        points.row(static_cast<Eigen::Index>(k)) = inner.vertices.row(candidates[k]) - offset * vn.row(candidates[k]);
      const Eigen::VectorXd w = winding_numbers(panels[static_cast<std::size_t>(b)], points);
      for (Eigen::Index k = 0; k < w.size(); ++k) {
        if (w(k) < options.inside_winding) {
          Overlap o;
          o.inner = a;
          o.outer = b;
          o.vertex = candidates[static_cast<std::size_t>(k)];
          o.point = inner.vertices.row(o.vertex).transpose();
          o.winding = w(k);
          return o;
        }
      }
    }
  }
  return std::nullopt;
}

std::vector<BodySurface> bodies_at_start(const SimulationInput& spec, const std::vector<geometry::PanelMesh>& meshes) {
  const KinematicTree tree(spec.bodies);
  const std::vector<FrameState> s0 = tree.states(0.0);
  std::vector<BodySurface> out;
  out.reserve(spec.bodies.size());
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    const geometry::PanelMesh& mesh = meshes[b];
    BodySurface s;
    s.name = spec.bodies[b].name;
    s.faces = mesh.faces;
    s.vertices.resize(mesh.vertices.rows(), 3);
    for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
      s.vertices.row(i) = s0[b].pose.apply(mesh.vertices.row(i).transpose()).transpose();
    out.push_back(std::move(s));
  }
  return out;
}

void require_no_overlap_at_start(const SimulationInput& spec, const std::vector<geometry::PanelMesh>& meshes,
                                 const OverlapOptions& options) {
  if (spec.bodies.size() < 2) return;
  const KinematicTree tree(spec.bodies);
  const std::vector<std::vector<bool>> skip = attached_pairs(tree.parents(), options.check_attached);
  const std::optional<Overlap> o = find_overlap(bodies_at_start(spec, meshes), skip, options);
  if (!o) return;
  const std::string& inner = spec.bodies[static_cast<std::size_t>(o->inner)].name;
  const std::string& outer = spec.bodies[static_cast<std::size_t>(o->outer)].name;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "bodies '%s' and '%s' overlap at t = 0: vertex %d of '%s' at (%.6g, %.6g, %.6g) m is inside '%s' "
                "(winding number %.3f; move them apart with bodies[].placement)",
                inner.c_str(), outer.c_str(), o->vertex, inner.c_str(), o->point.x(), o->point.y(), o->point.z(),
                outer.c_str(), o->winding);
  throw InputError(InputProblem{spec.source_file, 0, 0, "bodies", buf});
}

std::string describe_overlap(const Overlap& o, const std::vector<std::string>& names, double t, int step) {
  const std::string& inner = names[static_cast<std::size_t>(o.inner)];
  const std::string& outer = names[static_cast<std::size_t>(o.outer)];
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "bodies '%s' and '%s' overlap at t = %.6g s (step %d): vertex %d of '%s' at (%.6g, %.6g, %.6g) m is "
                "inside '%s' (winding number %.3f; their motions bring them together)",
                inner.c_str(), outer.c_str(), t, step, o.vertex, inner.c_str(), o.point.x(), o.point.y(), o.point.z(),
                outer.c_str(), o.winding);
  return buf;
}

OverlapWatch::OverlapWatch(const BodySet& bodies, const std::vector<int>& parents, const OverlapOptions& options)
    : options_(options), skip_(attached_pairs(parents, options.check_attached)) {
  const std::size_t n = bodies.bodies.size();
  body_.resize(n);
  clear_.assign(n, std::vector<Clear>(n));
  for (std::size_t b = 0; b < n; ++b) {
    const Eigen::MatrixX3d& v = bodies.bodies[b].mesh.vertices;
    Body& body = body_[b];
    if (v.rows() == 0) {
      body.centre.setZero();
      body.half.setZero();
      continue;
    }
    const Eigen::Vector3d lo = v.colwise().minCoeff().transpose(), hi = v.colwise().maxCoeff().transpose();
    body.centre = 0.5 * (lo + hi);
    body.half = 0.5 * (hi - lo);
    body.reach = lo.cwiseAbs().cwiseMax(hi.cwiseAbs()).norm();
    body.size = (hi - lo).norm();
  }
}

std::optional<Overlap> OverlapWatch::check(const BodySet& placed) {
  const std::size_t n = body_.size();
  const std::vector<std::vector<bool>> none(2, std::vector<bool>(2, false));
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (skip_[a][b]) continue;
      const Pose& pa = placed.states[a].pose;
      const Pose& pb = placed.states[b].pose;
      const Pose relative = pa.inverse().compose(pb);
      Clear& clear = clear_[a][b];
      if (clear.known) {
        // A bound on how far any point of either body moved relative to the other since the
        // pair was found clear (the change of their relative pose over the body's reach): far
        // below the winding test's inward offset, the pair is as clear as it was.
        const Pose inverse = relative.inverse(), inverse0 = clear.relative.inverse();
        const double moved_b = (relative.rotation - clear.relative.rotation).norm() * body_[b].reach +
                               (relative.translation - clear.relative.translation).norm();
        const double moved_a = (inverse.rotation - inverse0.rotation).norm() * body_[a].reach +
                               (inverse.translation - inverse0.translation).norm();
        if (std::max(moved_a, moved_b) <= kStillFraction * std::min(body_[a].size, body_[b].size)) {
          ++counts_.unmoved;
          continue;
        }
      }
      // World boxes of the body-frame boxes: a little larger than the bodies' own, never smaller.
      const Eigen::Vector3d ca = pa.apply(body_[a].centre), cb = pb.apply(body_[b].centre);
      const Eigen::Vector3d ha = pa.rotation.cwiseAbs() * body_[a].half, hb = pb.rotation.cwiseAbs() * body_[b].half;
      if (!boxes_intersect(ca, ha, cb, hb)) {
        ++counts_.boxes_disjoint;
        clear = Clear{true, relative};
        continue;
      }
      ++counts_.tested;
      std::vector<BodySurface> pair(2);
      for (int k = 0; k < 2; ++k) {
        const BodyRuntime& rt = placed.bodies[k == 0 ? a : b];
        pair[static_cast<std::size_t>(k)].name = rt.spec.name;
        pair[static_cast<std::size_t>(k)].vertices =
            placed.vertices.middleRows(rt.vertex_offset, rt.mesh.num_vertices());
        pair[static_cast<std::size_t>(k)].faces = rt.mesh.faces;
      }
      std::optional<Overlap> o = find_overlap(pair, none, options_);
      if (o) {
        o->inner = static_cast<int>(o->inner == 0 ? a : b);
        o->outer = static_cast<int>(o->outer == 0 ? a : b);
        return o;
      }
      clear = Clear{true, relative};
    }
  }
  return std::nullopt;
}

}  // namespace upanel::solver
