// Steady source-doublet solve in the inertial frame of the still fluid (paper eqs. 10-17).
#include "solver/simulation.hpp"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>

#include "solver/errors.hpp"
#include "solver/geometry/build.hpp"
#include "solver/influence.hpp"
#include "solver/loads.hpp"
#include "solver/panels.hpp"

namespace upanel {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

Simulation::Simulation(CaseSpec spec) : spec_(std::move(spec)) {
  if (spec_.bodies.empty()) throw InputError(InputProblem{spec_.source_file, 0, 0, "bodies", "no bodies defined"});
  std::vector<InputProblem> problems;
  for (const BodySpec& b : spec_.bodies) {
    BodyRuntime rt;
    rt.spec = b;
    try {
      rt.mesh = build_body_mesh(b);
    } catch (const InputError& e) {
      for (const InputProblem& p : e.problems()) problems.push_back(p);
      continue;
    }
    rt.stencil = make_surface_stencil(rt.mesh);
    rt.offset = total_panels_;
    total_panels_ += rt.mesh.num_faces();
    BodyInfo info;
    info.name = b.name;
    info.panels = rt.mesh.num_faces();
    info.trailing_edge_segments = static_cast<int>(rt.mesh.trailing_edges.size());
    info.components = rt.mesh.component_names;
    info.component_panels.assign(info.components.size(), 0);
    for (Eigen::Index f = 0; f < rt.mesh.component.size(); ++f) ++info.component_panels[rt.mesh.component(f)];
    info.reference = b.reference;
    const MeshCheckReport report = check_mesh(rt.mesh);
    info.surface_area = report.area;
    info.volume = report.volume;
    info_.push_back(info);
    bodies_.push_back(std::move(rt));
  }
  if (!problems.empty()) throw InputError(problems);
  for (const BodyRuntime& rt : bodies_) {
    for (const std::string& c : load_coefficient_names()) load_names_.push_back(rt.spec.name + "." + c);
    if (rt.mesh.component_names.size() > 1)
      for (const std::string& comp : rt.mesh.component_names)
        for (const std::string& c : load_coefficient_names()) load_names_.push_back(rt.spec.name + "." + comp + "." + c);
  }
}

RunSummary Simulation::run(const std::vector<StepObserver*>& observers) {
  const Clock::time_point t_start = Clock::now();
  RunSummary summary;
  for (StepObserver* o : observers) o->on_start(load_names_, 1);

  const double t = 0.0;
  const int n = total_panels_;
  KernelOptions kernel;
  kernel.far_field_ratio = spec_.solver.far_field_ratio;

  // Body panels in the world frame, all bodies in one list.
  Clock::time_point t0 = Clock::now();
  std::vector<FrameState> states;
  std::vector<int> vertex_offset;
  int total_vertices = 0;
  for (const BodyRuntime& rt : bodies_) {
    states.push_back(body_state(rt.spec.placement, rt.spec.motion, t));
    vertex_offset.push_back(total_vertices);
    total_vertices += rt.mesh.num_vertices();
  }
  Eigen::MatrixX3d vertices(total_vertices, 3);
  Eigen::MatrixX4i faces(n, 4);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyRuntime& rt = bodies_[b];
    for (int v = 0; v < rt.mesh.num_vertices(); ++v)
      vertices.row(vertex_offset[b] + v) = states[b].pose.apply(rt.mesh.vertices.row(v).transpose()).transpose();
    for (int f = 0; f < rt.mesh.num_faces(); ++f)
      for (int c = 0; c < 4; ++c) {
        const int idx = rt.mesh.faces(f, c);
        faces(rt.offset + f, c) = idx < 0 ? -1 : idx + vertex_offset[b];
      }
  }
  const PanelSet panels = make_panel_set(vertices, faces);

  // Kinematic velocity of each collocation point relative to the undisturbed fluid
  // (paper eq. 3 with the fluid frame shifted by the freestream), source strengths (eq. 12).
  Eigen::MatrixX3d kinematic(n, 3);
  Eigen::VectorXd sigma(n);
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    for (int f = 0; f < bodies_[b].mesh.num_faces(); ++f) {
      const int i = bodies_[b].offset + f;
      const Eigen::Vector3d w = states[b].point_velocity(panels.centroid.row(i).transpose()) - spec_.freestream;
      kinematic.row(i) = w.transpose();
      sigma(i) = w.dot(panels.normal.row(i).transpose());
    }

  // Fixed flat steady wake: one long strip per trailing-edge segment along the relative wind.
  struct WakeStrip {
    int upper, lower;           // global panel indices
    Eigen::Vector3d te0, te1;   // trailing-edge end points [m], world frame
  };
  std::vector<WakeStrip> strips;
  std::vector<int> wake_body;
  Eigen::MatrixX3d wake_vertices(0, 3);
  Eigen::MatrixX4i wake_faces(0, 4);
  {
    std::vector<Eigen::Vector3d> wv;
    std::vector<Eigen::Vector4i> wf;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      const BodyRuntime& rt = bodies_[b];
      if (rt.mesh.trailing_edges.empty()) continue;
      const Eigen::Vector3d w = states[b].velocity - spec_.freestream;
      const Eigen::Vector3d downstream = w.norm() > 0 ? Eigen::Vector3d(-w.normalized()) : Eigen::Vector3d(states[b].pose.rotation.col(0));
      const double length = spec_.solver.steady_wake_length * rt.spec.reference.span;
      for (const TrailingEdgeSegment& te : rt.mesh.trailing_edges) {
        const Eigen::Vector3d pa = vertices.row(vertex_offset[b] + te.v0).transpose();
        const Eigen::Vector3d pb = vertices.row(vertex_offset[b] + te.v1).transpose();
        const int i0 = static_cast<int>(wv.size());
        wv.push_back(pa);
        wv.push_back(pb);
        wv.push_back(pb + length * downstream);
        wv.push_back(pa + length * downstream);
        // Orient so the strip's normal points to the upper side: the potential jump across it
        // is then mu_upper - mu_lower (Kutta condition, paper eq. 7 and after).
        const int up = rt.offset + te.upper_panel, lo = rt.offset + te.lower_panel;
        const Eigen::Vector3d side = panels.normal.row(up).transpose() - panels.normal.row(lo).transpose();
        const Eigen::Vector3d nq = (wv[i0 + 2] - wv[i0]).cross(wv[i0 + 3] - wv[i0 + 1]);
        if (nq.dot(side) >= 0.0)
          wf.emplace_back(i0, i0 + 1, i0 + 2, i0 + 3);
        else
          wf.emplace_back(i0, i0 + 3, i0 + 2, i0 + 1);
        strips.push_back({up, lo, pa, pb});
        wake_body.push_back(static_cast<int>(b));
      }
    }
    wake_vertices.resize(static_cast<Eigen::Index>(wv.size()), 3);
    for (std::size_t k = 0; k < wv.size(); ++k) wake_vertices.row(static_cast<Eigen::Index>(k)) = wv[k].transpose();
    wake_faces.resize(static_cast<Eigen::Index>(wf.size()), 4);
    for (std::size_t k = 0; k < wf.size(); ++k) wake_faces.row(static_cast<Eigen::Index>(k)) = wf[k].transpose();
  }
  const int nw = static_cast<int>(strips.size());
  summary.phase_seconds["geometry"] = seconds_since(t0);

  // Influence matrices (eq. 13): body doublets and sources at body collocation points, plus
  // wake doublets folded into the trailing-edge columns through the Kutta condition.
  t0 = Clock::now();
  Eigen::MatrixXd a;
  Eigen::MatrixXd bsrc;
  potential_influence(panels, panels.centroid, true, kernel, a, &bsrc);
  PanelSet wake_panels;
  if (nw > 0) {
    wake_panels = make_panel_set(wake_vertices, wake_faces);
    Eigen::MatrixXd cw;
    potential_influence(wake_panels, panels.centroid, false, kernel, cw, nullptr);
    for (int w = 0; w < nw; ++w) {
      a.col(strips[static_cast<std::size_t>(w)].upper) += cw.col(w);
      a.col(strips[static_cast<std::size_t>(w)].lower) -= cw.col(w);
    }
  }
  const Eigen::VectorXd rhs = -(bsrc * sigma);
  summary.phase_seconds["assembly"] = seconds_since(t0);

  t0 = Clock::now();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(a);
  const Eigen::VectorXd mu = lu.solve(rhs);
  const double residual = (a * mu - rhs).norm() / std::max(rhs.norm(), 1e-300);
  summary.phase_seconds["solve"] = seconds_since(t0);
  summary.diagnostics["solve.relative_residual"] = residual;
  if (!mu.allFinite()) {
    summary.status = RunStatus::NumericalFailure;
    summary.message = "step 0: non-finite doublet strengths from the linear solve";
  }
  Eigen::VectorXd mu_wake(nw);
  for (int w = 0; w < nw; ++w)
    mu_wake(w) = mu(strips[static_cast<std::size_t>(w)].upper) - mu(strips[static_cast<std::size_t>(w)].lower);

  // Surface velocity: tangential part from the doublet gradient, normal part from the source
  // (Katz & Plotkin §12.2); Cp from unsteady Bernoulli (paper eq. 15) in the steady limit.
  t0 = Clock::now();
  Eigen::MatrixX3d relative(n, 3);
  Eigen::VectorXd cp(n), q_ref(n);
  std::vector<double> loads;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyRuntime& rt = bodies_[b];
    const int nb = rt.mesh.num_faces();
    const Eigen::VectorXd mu_b = mu.segment(rt.offset, nb);
    const Eigen::MatrixX3d grad = surface_gradient(rt.stencil, panels, rt.offset, mu_b);
    const Eigen::Vector3d w_body = states[b].velocity - spec_.freestream;
    const double v_ref = rt.spec.reference.velocity > 0.0 ? rt.spec.reference.velocity : w_body.norm();
    const double q = 0.5 * rt.spec.reference.density * v_ref * v_ref;
    for (int f = 0; f < nb; ++f) {
      const int i = rt.offset + f;
      const Eigen::Vector3d w = kinematic.row(i).transpose();
      const Eigen::Vector3d v = grad.row(f).transpose() + sigma(i) * panels.normal.row(i).transpose();
      const Eigen::Vector3d rel = v - w;
      relative.row(i) = rel.transpose();
      // General form with any v_ref: Cp = (|W|^2 - |v - W|^2) / v_ref^2 (paper eq. 15 with
      // dPhi/dt = 0 in the body frame; W = kinematic velocity relative to the fluid).
      cp(i) = v_ref > 0.0 ? (w.squaredNorm() - rel.squaredNorm()) / (v_ref * v_ref) : 0.0;
      q_ref(i) = q;
    }
    const Eigen::Vector3d mp = states[b].pose.apply(rt.spec.reference.moment_point);
    const WindAxes axes = wind_axes(states[b].pose.rotation, -w_body);
    auto coefficients_of = [&](int component) {
      std::vector<int> sel;
      for (int f = 0; f < nb; ++f)
        if (component < 0 || rt.mesh.component(f) == component) sel.push_back(rt.offset + f);
      const Eigen::Index k = static_cast<Eigen::Index>(sel.size());
      Eigen::VectorXd cps(k), qs(k), as(k);
      Eigen::MatrixX3d ns(k, 3), cs(k, 3);
      for (Eigen::Index j = 0; j < k; ++j) {
        const int i = sel[static_cast<std::size_t>(j)];
        cps(j) = cp(i);
        qs(j) = q_ref(i);
        as(j) = panels.area(i);
        ns.row(j) = panels.normal.row(i);
        cs.row(j) = panels.centroid.row(i);
      }
      const Resultant r = integrate_pressure(cps, qs, as, ns, cs, mp);
      return load_coefficients(r, states[b].pose.rotation, axes, q, rt.spec.reference);
    };
    const std::vector<double> total = coefficients_of(-1);
    loads.insert(loads.end(), total.begin(), total.end());
    if (rt.mesh.component_names.size() > 1)
      for (int c = 0; c < static_cast<int>(rt.mesh.component_names.size()); ++c) {
        const std::vector<double> part = coefficients_of(c);
        loads.insert(loads.end(), part.begin(), part.end());
      }
    // Trefftz-plane induced drag of this body's wake, an independent check of CD.
    std::vector<WakeTrace> traces;
    for (int w = 0; w < nw; ++w) {
      if (wake_body[static_cast<std::size_t>(w)] != static_cast<int>(b)) continue;
      WakeTrace tr;
      tr.a = strips[static_cast<std::size_t>(w)].te0;
      tr.b = strips[static_cast<std::size_t>(w)].te1;
      tr.normal = wake_panels.normal.row(w).transpose();
      tr.mu = mu_wake(w);
      traces.push_back(tr);
    }
    if (!traces.empty()) {
      const double di = trefftz_induced_drag(traces, axes.drag, rt.spec.reference.density);
      summary.diagnostics[rt.spec.name + ".CDi_trefftz"] = di / (q * rt.spec.reference.area);
    }
  }
  summary.phase_seconds["loads"] = seconds_since(t0);

  // Snapshot: body panels then wake panels, one vertex list.
  Snapshot snap;
  snap.step = 0;
  snap.time = t;
  snap.vertices.resize(total_vertices + wake_vertices.rows(), 3);
  snap.vertices.topRows(total_vertices) = vertices;
  snap.vertices.bottomRows(wake_vertices.rows()) = wake_vertices;
  snap.faces.resize(n + nw, 4);
  snap.faces.topRows(n) = faces;
  for (int w = 0; w < nw; ++w)
    for (int c = 0; c < 4; ++c) snap.faces(n + w, c) = wake_faces(w, c) + total_vertices;
  snap.kind.resize(n + nw);
  snap.body_id.resize(n + nw);
  snap.component_id.resize(n + nw);
  snap.mu.resize(n + nw);
  snap.sigma = Eigen::VectorXd::Zero(n + nw);
  snap.cp = Eigen::VectorXd::Zero(n + nw);
  snap.velocity = Eigen::MatrixX3d::Zero(n + nw, 3);
  int component_base = 0;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyRuntime& rt = bodies_[b];
    snap.body_names.push_back(rt.spec.name);
    for (const std::string& c : rt.mesh.component_names) snap.component_names.push_back(rt.spec.name + "." + c);
    for (int f = 0; f < rt.mesh.num_faces(); ++f) {
      const int i = rt.offset + f;
      snap.kind(i) = static_cast<int>(PanelKind::Body);
      snap.body_id(i) = static_cast<int>(b);
      snap.component_id(i) = component_base + rt.mesh.component(f);
    }
    component_base += static_cast<int>(rt.mesh.component_names.size());
  }
  snap.mu.head(n) = mu;
  snap.sigma.head(n) = sigma;
  snap.cp.head(n) = cp;
  snap.velocity.topRows(n) = relative;
  for (int w = 0; w < nw; ++w) {
    snap.kind(n + w) = static_cast<int>(PanelKind::Wake);
    snap.body_id(n + w) = wake_body[static_cast<std::size_t>(w)];
    snap.component_id(n + w) = snap.component_id(strips[static_cast<std::size_t>(w)].upper);
    snap.mu(n + w) = mu_wake(w);
  }

  t0 = Clock::now();
  for (StepObserver* o : observers) o->on_step(snap, loads);
  summary.phase_seconds["output"] = seconds_since(t0);

  summary.steps_completed = 1;
  summary.body_panels = n;
  summary.wake_panels = nw;
  summary.wall_seconds = seconds_since(t_start);
  return summary;
}

}  // namespace upanel
