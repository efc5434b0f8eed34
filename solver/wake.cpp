// Free wakes: topology from trailing edges, shedding, convection, coarsening, keep-out and the
// flattening of rows into panels (wake.hpp).
#include "solver/wake.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "common/errors.hpp"
#include "solver/kernels/influence.hpp"

namespace upanel::solver {

namespace {

/// Trailing-edge node positions, the bisector direction and the kinematic velocity of each
/// node, for one sheet, at the current body placement.
struct TrailingEdgeNow {
  Eigen::MatrixX3d position, bisector, velocity;
};
TrailingEdgeNow trailing_edge_now(const WakeSheet& w, const BodySet& st, const Eigen::Vector3d& freestream) {
  const BodyRuntime& rt = st.bodies[static_cast<std::size_t>(w.body)];
  const FrameState& fs = st.states[static_cast<std::size_t>(w.body)];
  TrailingEdgeNow te;
  const int nn = w.num_nodes();
  te.position.resize(nn, 3);
  te.bisector = Eigen::MatrixX3d::Zero(nn, 3);
  te.velocity.resize(nn, 3);
  for (int n = 0; n < nn; ++n) {
    const Eigen::Vector3d p =
        st.vertices.row(rt.vertex_offset + w.node_vertex[static_cast<std::size_t>(n)]).transpose();
    te.position.row(n) = p.transpose();
    te.velocity.row(n) = (fs.point_velocity(p) - freestream).transpose();
  }
  // Bisector of the upper and lower surfaces at each segment (paper: "the latest wake
  // element leaves along the bisector"), averaged onto the nodes.
  for (int s = 0; s < w.num_segments(); ++s) {
    const int a = w.segment_nodes[static_cast<std::size_t>(s)][0], b = w.segment_nodes[static_cast<std::size_t>(s)][1];
    const Eigen::Vector3d mid = 0.5 * (te.position.row(a) + te.position.row(b)).transpose();
    const Eigen::Vector3d tu =
        (mid - st.panels.centroid.row(w.upper[static_cast<std::size_t>(s)]).transpose()).normalized();
    const Eigen::Vector3d tl =
        (mid - st.panels.centroid.row(w.lower[static_cast<std::size_t>(s)]).transpose()).normalized();
    const Eigen::Vector3d bis = (tu + tl).normalized();
    te.bisector.row(a) += bis.transpose();
    te.bisector.row(b) += bis.transpose();
  }
  for (int n = 0; n < nn; ++n) te.bisector.row(n).normalize();
  return te;
}

/// Sets each segment's corner order so the wake panel normal points to the upper surface:
/// the potential jump across it is then mu_upper - mu_lower.
void orient_segments(WakeSheet& w, const BodySet& st) {
  for (int s = 0; s < w.num_segments(); ++s) {
    const int a = w.segment_nodes[static_cast<std::size_t>(s)][0], b = w.segment_nodes[static_cast<std::size_t>(s)][1];
    const Eigen::Vector3d p0 = w.rows[0].row(a).transpose(), p1 = w.rows[0].row(b).transpose();
    const Eigen::Vector3d p2 = w.rows[1].row(b).transpose(), p3 = w.rows[1].row(a).transpose();
    const Eigen::Vector3d n = (p2 - p0).cross(p3 - p1);
    const Eigen::Vector3d side = st.panels.normal.row(w.upper[static_cast<std::size_t>(s)]).transpose() -
                                 st.panels.normal.row(w.lower[static_cast<std::size_t>(s)]).transpose();
    w.flip[static_cast<std::size_t>(s)] = n.dot(side) < 0.0 ? 1 : 0;
  }
}

}  // namespace

WakeSheet make_wake_topology(const geometry::PanelMesh& mesh, int body, int panel_offset, int component_offset) {
  WakeSheet sheet;
  sheet.body = body;
  std::map<int, int> node_of_vertex;
  auto node = [&](int v) {
    const auto it = node_of_vertex.find(v);
    if (it != node_of_vertex.end()) return it->second;
    const int id = static_cast<int>(sheet.node_vertex.size());
    node_of_vertex.emplace(v, id);
    sheet.node_vertex.push_back(v);
    return id;
  };
  for (const geometry::TrailingEdgeSegment& te : mesh.trailing_edges) {
    sheet.segment_nodes.push_back({node(te.v0), node(te.v1)});
    sheet.upper.push_back(panel_offset + te.upper_panel);
    sheet.lower.push_back(panel_offset + te.lower_panel);
    sheet.component.push_back(component_offset + mesh.component(te.upper_panel));
    sheet.flip.push_back(0);
  }
  return sheet;
}

void append_wake_panels(const WakeSheet& sheet, int first_row, int last_row, std::vector<Eigen::Vector3d>& vertices,
                        std::vector<Eigen::Vector4i>& faces, std::vector<double>& strengths,
                        std::vector<int>* segment_of) {
  if (last_row <= first_row) return;
  const int nodes = sheet.num_nodes();
  // Point rows first_row .. last_row, each appended once; panels index into them.
  const int base = static_cast<int>(vertices.size());
  for (int r = first_row; r <= last_row; ++r)
    for (int n = 0; n < nodes; ++n) vertices.push_back(sheet.rows[static_cast<std::size_t>(r)].row(n).transpose());
  for (int r = first_row; r < last_row; ++r) {
    const int row0 = base + (r - first_row) * nodes;
    const int row1 = row0 + nodes;
    for (int s = 0; s < sheet.num_segments(); ++s) {
      const int a = sheet.segment_nodes[static_cast<std::size_t>(s)][0];
      const int b = sheet.segment_nodes[static_cast<std::size_t>(s)][1];
      const Eigen::Vector4i f = sheet.flip[static_cast<std::size_t>(s)]
                                    ? Eigen::Vector4i(row0 + a, row1 + a, row1 + b, row0 + b)
                                    : Eigen::Vector4i(row0 + a, row0 + b, row1 + b, row1 + a);
      faces.push_back(f);
      strengths.push_back(sheet.mu[static_cast<std::size_t>(r)](s));
      if (segment_of) segment_of->push_back(s);
    }
  }
}

kernels::PanelSet panel_set_of(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Eigen::Vector4i>& corners) {
  Eigen::MatrixX3d verts(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) verts.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Eigen::MatrixX4i faces(static_cast<Eigen::Index>(corners.size()), 4);
  for (std::size_t i = 0; i < corners.size(); ++i) faces.row(static_cast<Eigen::Index>(i)) = corners[i].transpose();
  return kernels::make_panel_set(verts, faces);
}

WakePanels WakeSet::panels(int first_row, int last_row) const {
  WakePanels p;
  for (std::size_t k = 0; k < sheets.size(); ++k) {
    const std::size_t before = p.faces.size();
    append_wake_panels(sheets[k], first_row, std::min(last_row, sheets[k].num_panel_rows()), p.vertices, p.faces, p.mu,
                       &p.segment);
    p.sheet.insert(p.sheet.end(), p.faces.size() - before, static_cast<int>(k));
  }
  return p;
}

void WakeSet::convect(double dt) {
  // Explicit Euler convection of the free wake points (eq. 14) with last step's velocities.
  for (std::size_t s = 0; s < sheets.size(); ++s) {
    WakeSheet& w = sheets[s];
    for (std::size_t r = 1; r < w.rows.size(); ++r)
      w.rows[r] += dt * velocity[s].middleRows(static_cast<Eigen::Index>(r - 1) * w.num_nodes(), w.num_nodes());
  }
}

void WakeSet::apply_kutta(const Eigen::VectorXd& mu, int fold_rows) {
  // Kutta condition (paper, after eq. 13): the newest rows take mu_upper - mu_lower.
  for (WakeSheet& w : sheets)
    for (int r = 0; r < std::min(fold_rows, w.num_panel_rows()); ++r)
      for (int s = 0; s < w.num_segments(); ++s)
        w.mu[static_cast<std::size_t>(r)](s) =
            mu(w.upper[static_cast<std::size_t>(s)]) - mu(w.lower[static_cast<std::size_t>(s)]);
}

double WakeSet::kelvin_error(const Eigen::VectorXd& mu) const {
  // Kelvin (eq. 9): the circulation shed into each wake strip (the sum of its spanwise
  // vortex lines, mu_0 - mu_1 + mu_1 - ... + mu_last) equals the bound circulation
  // mu_upper - mu_lower, so the total of body plus wake stays zero.
  double kelvin = 0.0;
  for (const WakeSheet& w : sheets)
    for (int s = 0; s < w.num_segments(); ++s) {
      double shed = 0.0;
      for (int r = 0; r < w.num_panel_rows(); ++r) {
        const double next = r + 1 < w.num_panel_rows() ? w.mu[static_cast<std::size_t>(r + 1)](s) : 0.0;
        shed += w.mu[static_cast<std::size_t>(r)](s) - next;
      }
      const double bound = mu(w.upper[static_cast<std::size_t>(s)]) - mu(w.lower[static_cast<std::size_t>(s)]);
      kelvin = std::max(kelvin, std::abs(bound - shed) / std::max(1e-300, std::abs(bound) + std::abs(shed)));
    }
  return kelvin;
}

void WakeSet::shed(const BodySet& bodies, double dt, double shed_fraction, const Eigen::Vector3d& freestream) {
  for (WakeSheet& w : sheets) {
    const TrailingEdgeNow te = trailing_edge_now(w, bodies, freestream);
    Eigen::MatrixX3d fresh(w.num_nodes(), 3);
    for (int n = 0; n < w.num_nodes(); ++n) {
      const double travel = te.velocity.row(n).norm() * dt;
      fresh.row(n) = te.position.row(n) + shed_fraction * travel * te.bisector.row(n);
    }
    const bool first = w.rows.empty();
    if (first) {
      w.rows = {te.position, fresh};
      w.mu = {Eigen::VectorXd::Zero(w.num_segments())};
      orient_segments(w, bodies);
    } else {
      w.rows[0] = te.position;
      w.rows.insert(w.rows.begin() + 1, fresh);
      w.mu.insert(w.mu.begin(), Eigen::VectorXd::Zero(w.num_segments()));
    }
  }
}

void WakeSet::build_steady(const BodySet& bodies, const SimulationInput& input, bool unsteady_start) {
  for (WakeSheet& w : sheets) {
    const TrailingEdgeNow te = trailing_edge_now(w, bodies, input.freestream);
    const BodyRuntime& rt = bodies.bodies[static_cast<std::size_t>(w.body)];
    const double length = input.solver.steady_wake_length * rt.spec.reference.span;
    w.rows.assign(1, te.position);
    // Straight along the relative wind at each node (the steady, force-free wake of a
    // translating body; Katz & Plotkin §12.3).
    Eigen::MatrixX3d downstream(w.num_nodes(), 3);
    for (int n = 0; n < w.num_nodes(); ++n) {
      const Eigen::Vector3d v = te.velocity.row(n).transpose();
      downstream.row(n) =
          v.norm() > 0.0
              ? Eigen::RowVector3d(-v.normalized().transpose())
              : Eigen::RowVector3d(bodies.states[static_cast<std::size_t>(w.body)].pose.rotation.col(0).transpose());
    }
    if (unsteady_start) {
      // As if the body had flown steadily: a newest row along the bisector, then rows one
      // step's travel apart, then one long row to steady_wake_length (paper's flyby start).
      const double dt = input.time.dt;
      Eigen::MatrixX3d row(w.num_nodes(), 3);
      for (int n = 0; n < w.num_nodes(); ++n)
        row.row(n) =
            te.position.row(n) + input.wake.shed_fraction * te.velocity.row(n).norm() * dt * te.bisector.row(n);
      w.rows.push_back(row);
      for (int r = 1; r < input.time.start_rows; ++r) {
        for (int n = 0; n < w.num_nodes(); ++n) row.row(n) += te.velocity.row(n).norm() * dt * downstream.row(n);
        w.rows.push_back(row);
      }
      for (int n = 0; n < w.num_nodes(); ++n)
        row.row(n) =
            te.position.row(n) + std::max(length, (row.row(n) - te.position.row(n)).norm() * 2.0) * downstream.row(n);
      w.rows.push_back(row);
    } else {
      Eigen::MatrixX3d row(w.num_nodes(), 3);
      for (int n = 0; n < w.num_nodes(); ++n) row.row(n) = te.position.row(n) + length * downstream.row(n);
      w.rows.push_back(row);
    }
    w.mu.assign(w.rows.size() - 1, Eigen::VectorXd::Zero(w.num_segments()));
    orient_segments(w, bodies);
  }
}

long long WakeSet::coarsen(int k, double dt, const BodySet& bodies, const WakeOptions& options,
                           const kernels::KernelOptions& kernel) {
  long long skipped = 0;
  const int n = bodies.panels.size();
  drop_rate = Eigen::VectorXd::Zero(n);
  const int merge = options.merge_after;
  const int keep = options.max_rows;
  // Panels whose potential leaves the flow this step (+mu) and panels that enter it (-mu).
  std::vector<Eigen::Vector3d> dv;
  std::vector<Eigen::Vector4i> df;
  std::vector<double> dmu;
  std::vector<int> seg, group;
  auto record = [&](const WakeSheet& w, int first, int last, double sign) {
    seg.clear();
    const std::size_t mu0 = dmu.size();
    append_wake_panels(w, first, last, dv, df, dmu, &seg);
    for (std::size_t j = mu0; j < dmu.size(); ++j) dmu[j] *= sign;
    for (int s : seg) group.push_back(w.component[static_cast<std::size_t>(s)]);
  };
  // Merging on even steps only: the rows at ages merge and merge + 1 are then always rows as
  // shed (the pair merged two steps earlier is at merge + 2 by now), with no per-row state, so a
  // resumed run merges the same rows. It starts at step 2 merge: the rows of the start (an
  // impulsive start's starting vortex and the fast-changing rows after it) are older than merge
  // by then and stay as shed; merging them made a one-step pulse in the loads of a body near them.
  if (merge > 0 && dt > 0.0 && k % 2 == 0 && k >= 2 * merge) {
    // A pair is left as shed while any of its points is within kMergeClearance panel sizes of a
    // body: a merged ring's straight edges there change the wake's influence on that body's
    // panels by a step (a pulse in its loads); far from bodies the change is small.
    constexpr double kMergeClearance = 3.0;
    // Per body, once per call: its world-to-body pose and the box margin (its largest panel).
    std::vector<Pose> to_body(bodies.bodies.size());
    std::vector<double> margin(bodies.bodies.size(), 0.0);
    for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
      const BodyRuntime& rt = bodies.bodies[b];
      to_body[b] = bodies.states[b].pose.inverse();
      const int nf = static_cast<int>(rt.mesh.faces.rows());
      if (nf > 0) margin[b] = kMergeClearance * std::sqrt(bodies.panels.area.segment(rt.offset, nf).maxCoeff());
    }
    auto near_a_body = [&](const Eigen::Vector3d& x) {
      for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
        const BodyRuntime& rt = bodies.bodies[b];
        if (!rt.locator || rt.locator->empty()) continue;
        const Eigen::Vector3d p = to_body[b].apply(x);
        if ((p.array() < rt.box_lo.array() - margin[b]).any() || (p.array() > rt.box_hi.array() + margin[b]).any())
          continue;
        const surface::SurfaceLocator::Nearest near = rt.locator->nearest(p);
        if (near.distance < kMergeClearance * std::sqrt(bodies.panels.area(rt.offset + near.face))) return true;
      }
      return false;
    };
    long long kept = 0;
    for (std::size_t s = 0; s < sheets.size(); ++s) {
      WakeSheet& w = sheets[s];
      if (w.num_panel_rows() < merge + 2) continue;
      bool clear = true;
      for (int r = merge; r <= merge + 2 && clear; ++r)
        for (Eigen::Index q = 0; q < w.rows[static_cast<std::size_t>(r)].rows() && clear; ++q)
          clear = !near_a_body(w.rows[static_cast<std::size_t>(r)].row(q).transpose());
      if (!clear) {
        ++kept;
        continue;
      }
      record(w, merge, merge + 2, 1.0);
      const auto r = static_cast<std::size_t>(merge);
      const Eigen::MatrixX3d& a = w.rows[r];
      const Eigen::MatrixX3d& mid = w.rows[r + 1];
      const Eigen::MatrixX3d& b = w.rows[r + 2];
      Eigen::VectorXd merged(w.num_segments());
      for (int g = 0; g < w.num_segments(); ++g) {
        const auto [n0, n1] = w.segment_nodes[static_cast<std::size_t>(g)];
        // Quad areas from the diagonals; the area-weighted strength keeps the doublet moment.
        const double a0 = 0.5 * (mid.row(n1) - a.row(n0)).cross(mid.row(n0) - a.row(n1)).norm();
        const double a1 = 0.5 * (b.row(n1) - mid.row(n0)).cross(b.row(n0) - mid.row(n1)).norm();
        const double mu0 = w.mu[r](g);
        const double mu1 = w.mu[r + 1](g);
        merged(g) = a0 + a1 > 0.0 ? (a0 * mu0 + a1 * mu1) / (a0 + a1) : 0.5 * (mu0 + mu1);
      }
      w.rows.erase(w.rows.begin() + static_cast<std::ptrdiff_t>(r + 1));
      w.mu.erase(w.mu.begin() + static_cast<std::ptrdiff_t>(r + 1));
      w.mu[r] = merged;
      // Last step's velocities of node row r + 1 (block r + 1 - 2: a row was shed since) go too,
      // so the moving rows' corner velocities stay aligned (frozen_wake_on_body).
      Eigen::MatrixX3d& u = velocity[s];
      const Eigen::Index nodes = w.num_nodes();
      const Eigen::Index drop = (static_cast<Eigen::Index>(merge) - 1) * nodes;
      if (drop + nodes <= u.rows()) {
        Eigen::MatrixX3d shorter(u.rows() - nodes, 3);
        shorter << u.topRows(drop), u.bottomRows(u.rows() - drop - nodes);
        u = std::move(shorter);
      }
      record(w, merge, merge + 1, -1.0);
    }
    skipped = kept;
  }
  if (keep > 0) {
    for (WakeSheet& w : sheets) {
      if (w.num_panel_rows() <= keep) continue;
      record(w, keep, w.num_panel_rows(), 1.0);
      w.rows.resize(static_cast<std::size_t>(keep) + 1);
      w.mu.resize(static_cast<std::size_t>(keep));
    }
  }
  if (df.empty() || dt <= 0.0) return skipped;
  // Where mu carried the changed rows' potential (their own component; every body in the
  // potential form), mu now jumps by minus the change: put it back into dPhi/dt.
  const bool all = options.body_influence == WakeOptions::BodyInfluence::Potential;
  // Rows older than own_potential_rows act in velocity form on their own component too: their
  // potential is in no mu, and changing them leaves no jump (merge_after > own_potential_rows).
  const int own = options.own_potential_rows;
  if (!all && own > 0 && (keep == 0 || keep >= own)) return skipped;
  Eigen::MatrixXd c;
  kernels::potential_influence(panel_set_of(dv, df), bodies.panels.centroid, false, kernel, c, nullptr);
  for (int i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < c.cols(); ++j)
      if (all || group[static_cast<std::size_t>(j)] == bodies.panel_group(i))
        drop_rate(i) += c(i, j) * dmu[static_cast<std::size_t>(j)] / dt;
  return skipped;
}

long long WakeSet::keep_outside(const BodySet& bodies) {
  // A wake point that the explicit Euler step carried into a body (a rotor wake reaching the
  // fuselage, a sheet meeting a wing) is put back just outside: on the nearest surface point,
  // lifted along its outward normal by kKeepOutFraction of that panel's size (docs/theory.md,
  // "Wakes near bodies"). Free rows only; row 0 is the trailing edge itself.
  constexpr double kKeepOutFraction = 0.25;
  long long moved = 0;
  for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
    const BodyRuntime& rt = bodies.bodies[b];
    if (!rt.locator || rt.locator->empty()) continue;
    const Pose& pose = bodies.states[b].pose;
    const Pose inv = pose.inverse();
    for (WakeSheet& w : sheets) {
      for (std::size_t r = 1; r < w.rows.size(); ++r) {
        Eigen::MatrixX3d& row = w.rows[r];
        // Serial: a bounding-box test rejects almost every point, and per-row parallel
        // regions would cost more than the queries.
        for (Eigen::Index k = 0; k < row.rows(); ++k) {
          const Eigen::Vector3d p = inv.apply(row.row(k).transpose());
          if ((p.array() < rt.box_lo.array()).any() || (p.array() > rt.box_hi.array()).any()) continue;
          if (!rt.locator->inside(p)) continue;
          const surface::SurfaceLocator::Nearest near = rt.locator->nearest(p);
          const int f = near.face;
          const double size = std::sqrt(bodies.panels.area(rt.offset + f));
          row.row(k) = pose.apply(near.point + kKeepOutFraction * size * near.normal).transpose();
          ++moved;
        }
      }
    }
  }
  return moved;
}

void WakeSet::restore(const snapshot::Snapshot& last, int body_panels) {
  auto bad = [&](const std::string& what) {
    throw InputError(InputProblem{"", 0, 0, "resume", "snapshot of step " + std::to_string(last.step) + " " + what});
  };
  if (last.num_faces() < body_panels) bad("has fewer panels than the case's bodies");
  for (int i = 0; i < body_panels; ++i)
    if (last.kind(i) != static_cast<int>(snapshot::PanelKind::Body)) bad("does not start with the case's body panels");
  // Wake panels follow, sheet by sheet, row by row, segment by segment (append_wake_panels).
  int f = body_panels;
  for (WakeSheet& w : sheets) {
    int count = 0;
    while (f + count < last.num_faces() && last.body_id(f + count) == w.body) ++count;
    if (count % w.num_segments() != 0) bad("has a wake that does not match the trailing edges");
    const int rows = count / w.num_segments();
    w.rows.clear();
    w.mu.clear();
    if (rows == 0) continue;
    const int nodes = w.num_nodes();
    const int a0 = w.segment_nodes[0][0];
    const int base = last.faces(f, 0) - a0;
    for (int r = 0; r <= rows; ++r) {
      Eigen::MatrixX3d row(nodes, 3);
      for (int k = 0; k < nodes; ++k) row.row(k) = last.vertices.row(base + r * nodes + k);
      w.rows.push_back(row);
    }
    for (int s = 0; s < w.num_segments(); ++s)
      w.flip[static_cast<std::size_t>(s)] =
          last.faces(f + s, 1) == base + nodes + w.segment_nodes[static_cast<std::size_t>(s)][0];
    for (int r = 0; r < rows; ++r) {
      Eigen::VectorXd m(w.num_segments());
      for (int s = 0; s < w.num_segments(); ++s) m(s) = last.mu(f + r * w.num_segments() + s);
      w.mu.push_back(m);
    }
    f += count;
  }
  if (f != last.num_faces()) bad("has wake panels of bodies that shed none");
  if (f != last.num_faces()) bad("has wake panels of bodies that shed none");
}

}  // namespace upanel::solver
