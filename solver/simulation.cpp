// Time stepping of the source-doublet panel method in the inertial frame of the still fluid
// (paper, "Brief Description of the Fluid Dynamic Model", eqs. 1-17). The pieces each own their
// state: BodySet (bodies and their placement), WakeSet (the wakes), BodySystem (the linear
// system), WakeSums (the many-panel sums); step() calls them in the paper's order.
#include "solver/simulation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "common/errors.hpp"
#include "common/text.hpp"
#include "solver/body_set.hpp"
#include "solver/free_flight.hpp"
#include "solver/geometry/plane_cut.hpp"
#include "solver/linear_system.hpp"
#include "solver/loads.hpp"
#include "solver/overlap.hpp"
#include "solver/snapshot/diagnostics.hpp"
#include "solver/wake.hpp"
#include "solver/wake_influence.hpp"

namespace upanel::solver {

namespace {

namespace diagnostics = snapshot::diagnostics;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The kernels of the bodies and of the wakes: the far-field switch, and the wakes' vortex core
/// (0 in the input: 0.001 x the first body's reference chord, the paper's value).
struct Kernels {
  kernels::KernelOptions body, wake;
  double core = 0.0;  ///< [m]
};

Kernels kernels_of(const SimulationInput& spec) {
  Kernels k;
  k.body.far_field_ratio = spec.solver.far_field_ratio;
  k.wake.far_field_ratio = spec.solver.far_field_ratio;
  k.core = spec.wake.core_radius > 0.0 ? spec.wake.core_radius : 1e-3 * spec.bodies.front().reference.chord;
  if (spec.wake.core == WakeOptions::Core::Smooth) {
    k.wake.core_radius = k.core;
  } else {
    k.wake.cutoff = k.core;
  }
  return k;
}

/// Whether every body's sigma stays its rigid motion's normal velocity plus its transpiration
/// (BodySystem's rigid sources): no rotor-downwash onset, and no frozen wake folded into sigma,
/// which the velocity form does on every component but the one that shed the rows.
bool sources_stay_rigid(const SimulationInput& spec, const BodySet& bodies) {
  for (const BodySpec& b : spec.bodies)
    if (b.downwash.enabled) return false;
  if (spec.wake.body_influence == WakeOptions::BodyInfluence::Potential) return true;
  std::size_t components = 0;
  for (const BodyRuntime& rt : bodies.bodies) components += rt.mesh.component_names.size();
  return components == 1 && spec.wake.own_potential_rows == 0;
}

/// Whether the bodies move relative to each other: free bodies do; prescribed ones when their
/// relative poses differ between the start and halfway through the run.
bool bodies_move_relative(const SimulationInput& spec, const KinematicTree& tree, std::size_t num_bodies,
                          bool free_bodies) {
  if (!spec.time.unsteady || num_bodies < 2) return false;
  if (free_bodies) return true;
  const std::vector<FrameState> a = tree.states(0.0), b = tree.states(0.5 * spec.time.steps * spec.time.dt);
  const Pose a0 = a[0].pose.inverse(), b0 = b[0].pose.inverse();
  for (std::size_t i = 1; i < a.size(); ++i) {
    const Pose ra = a0.compose(a[i].pose), rb = b0.compose(b[i].pose);
    const double scale = 1.0 + ra.translation.norm();
    if ((ra.rotation - rb.rotation).norm() > 1e-9 || (ra.translation - rb.translation).norm() > 1e-9 * scale)
      return true;
  }
  return false;
}

}  // namespace

struct Simulation::State {
  BodySet bodies;
  std::unique_ptr<KinematicTree> tree;
  WakeSet wakes;
  std::vector<int> probe_panel;                       ///< global panel index per probe
  std::vector<std::vector<geometry::CutPoint>> cuts;  ///< per input.cuts entry: the panels it crosses
  Kernels kernels;
  std::unique_ptr<BodySystem> system;

  // The solution of the current step and of the one before.
  Eigen::VectorXd mu, mu_prev;
  bool have_prev = false;
  FrozenWake frozen;  ///< the frozen wake rows on the bodies (velocity form) this step

  std::unique_ptr<FreeFlight> flight;  ///< the free bodies (none: every motion prescribed)

  std::unique_ptr<snapshot::Snapshot> resume;      ///< a snapshot to continue from (restore())
  std::vector<snapshot::FlightRow> resume_flight;  ///< its flight.csv rows
};

Simulation::Simulation(SimulationInput spec) : spec_(std::move(spec)), state_(std::make_unique<State>()) {
  if (spec_.bodies.empty()) throw InputError(InputProblem{spec_.source_file, 0, 0, "bodies", "no bodies defined"});
  State& st = *state_;
  st.tree = std::make_unique<KinematicTree>(spec_.bodies);
  st.flight = std::make_unique<FreeFlight>(spec_.bodies, spec_.time.unsteady ? spec_.time.dt : 0.0, spec_.freestream);
  st.flight->place(*st.tree);
  for (std::size_t b = 0; b < spec_.bodies.size(); ++b)
    if (spec_.bodies[b].free.enabled && (!spec_.time.unsteady || !spec_.bodies[b].parent.empty()))
      throw InputError(InputProblem{spec_.source_file, 0, 0, "bodies[" + std::to_string(b) + "].motion.free",
                                    spec_.time.unsteady
                                        ? "a body with a parent cannot be free, expected a top-level body"
                                        : "free flight needs an unsteady run (a 'time' map)"});
  std::vector<InputProblem> problems;
  st.bodies = BodySet::build(spec_.bodies, problems);
  if (!problems.empty()) throw InputError(problems);
  total_panels_ = st.bodies.total_panels;
  for (const BodyRuntime& rt : st.bodies.bodies) {
    BodyInfo info;
    info.name = rt.spec.name;
    info.panels = rt.mesh.num_faces();
    info.trailing_edge_segments = static_cast<int>(rt.mesh.trailing_edges.size());
    info.components = rt.mesh.component_names;
    info.component_panels.assign(info.components.size(), 0);
    for (Eigen::Index f = 0; f < rt.mesh.component.size(); ++f) ++info.component_panels[rt.mesh.component(f)];
    info.reference = rt.spec.reference;
    const geometry::MeshCheckReport report = geometry::check_mesh(rt.mesh);
    info.surface_area = report.area;
    info.volume = report.volume;
    info_.push_back(info);
    meshes_.push_back(rt.mesh);
  }
  st.kernels = kernels_of(spec_);
  const BodySystem::Sources sources =
      sources_stay_rigid(spec_, st.bodies) ? BodySystem::Sources::RigidBasis
      : bodies_move_relative(spec_, *st.tree, st.bodies.bodies.size(), !st.flight->empty())
          ? BodySystem::Sources::Streamed
          : BodySystem::Sources::Matrix;
  st.system = std::make_unique<BodySystem>(spec_.solver, st.kernels.body, st.kernels.wake, sources);
  if (!st.flight->empty()) {
    BodySet placed = st.bodies;
    placed.place(0.0, *st.tree, spec_.freestream);
    for (int b : st.flight->bodies()) {
      const BodySpec& body = spec_.bodies[static_cast<std::size_t>(b)];
      if (!body.free.apparent_mass) continue;
      st.flight->set_apparent_mass(b, solver::apparent_mass(placed, st.tree->parents(), b, body.free.cg,
                                                            body.reference.density, st.kernels.body));
    }
  }

  for (std::size_t b = 0; b < st.bodies.bodies.size(); ++b) {
    const BodyRuntime& rt = st.bodies.bodies[b];
    if (!rt.mesh.trailing_edges.empty())
      st.wakes.sheets.push_back(make_wake_topology(rt.mesh, static_cast<int>(b), rt.offset, rt.component_offset));
    for (const std::string& c : load_coefficient_names()) load_names_.push_back(rt.spec.name + "." + c);
    if (rt.spec.motion.rotation_rate_deg_s != 0.0) {
      load_names_.push_back(rt.spec.name + ".CT");
      load_names_.push_back(rt.spec.name + ".CQ");
    }
    if (rt.mesh.component_names.size() > 1)
      for (const std::string& comp : rt.mesh.component_names)
        for (const std::string& c : load_coefficient_names())
          load_names_.push_back(rt.spec.name + "." + comp + "." + c);
  }

  // Time step against the panel size: each step sheds a wake row as long as the trailing
  // edge's travel. Much more than a chord and the wake (and the Kutta condition's newest row)
  // is too coarse to resolve the shed vorticity; far below the trailing-edge panels' length
  // and the rows are shorter than the panels they leave, at great cost (paper, Fig. 2:
  // U dt / c ~ 0.2 suffices).
  if (spec_.time.unsteady) {
    constexpr double kMaxTravelPerChord = 1.0;
    constexpr double kMinTravelPerChord = 0.01;
    const std::vector<FrameState> s0 = st.tree->states(0.0);
    for (std::size_t b = 0; b < st.bodies.bodies.size(); ++b) {
      const BodyRuntime& rt = st.bodies.bodies[b];
      if (rt.mesh.trailing_edges.empty()) continue;
      double speed = 0.0;
      for (const geometry::TrailingEdgeSegment& te : rt.mesh.trailing_edges) {
        const Eigen::Vector3d p = s0[b].pose.apply(rt.mesh.vertices.row(te.v0).transpose());
        speed = std::max(speed, (s0[b].point_velocity(p) - spec_.freestream).norm());
      }
      const double ratio = speed * spec_.time.dt / rt.spec.reference.chord;
      char buf[320];
      if (ratio > kMaxTravelPerChord || (ratio > 0.0 && ratio < kMinTravelPerChord)) {
        std::snprintf(buf, sizeof buf,
                      "body '%s': time.dt = %g s moves its trailing edge %.3g reference chords per step (%s); "
                      "U dt / c of about 0.2 is enough (paper, Fig. 2)",
                      rt.spec.name.c_str(), spec_.time.dt, ratio,
                      ratio > kMaxTravelPerChord ? "wake rows longer than a chord resolve the shed vorticity poorly"
                                                 : "rows much shorter than the panels cost many steps for no accuracy");
        warnings_.push_back(buf);
      }
    }
  }

  // Chordwise resolution: lift converges from above and slowly at first. The default wing
  // (02_wing_steady: NACA 0012, AR 6, 5 deg) against 32 panels per surface: 2 gives +1128 %,
  // 4 +134 %, 8 +12 %, 12 +2.2 %, 16 +0.5 % (docs/case-format.md, "Ranges").
  constexpr int kMinChordwisePanels = 10;
  for (const BodySpec& body : spec_.bodies)
    for (const ComponentSpec& c : body.components)
      if (c.kind == ComponentSpec::Kind::Wing && c.wing.chordwise_panels < kMinChordwisePanels) {
        warnings_.push_back("body '" + body.name + "', component '" + c.name + "': chordwise_panels " +
                            std::to_string(c.wing.chordwise_panels) +
                            " per surface is too coarse for loads (on a NACA 0012 wing of aspect ratio 6, 8 "
                            "panels give a lift 12 % high and 4 give 134 %; 12 are within about 2 %)");
        break;
      }

  // Probes: the panel whose centroid (body frame) is nearest the probe point.
  for (std::size_t p = 0; p < spec_.probes.size(); ++p) {
    const ProbeSpec& probe = spec_.probes[p];
    int body = -1;
    for (std::size_t b = 0; b < st.bodies.bodies.size(); ++b)
      if (st.bodies.bodies[b].spec.name == probe.body) body = static_cast<int>(b);
    if (body < 0)
      throw InputError(InputProblem{spec_.source_file, 0, 0, "output.probes[" + std::to_string(p) + "].body",
                                    "got '" + probe.body + "', expected the name of a body"});
    const geometry::PanelMesh& m = st.bodies.bodies[static_cast<std::size_t>(body)].mesh;
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_centre = Eigen::Vector3d::Zero();
    for (int f = 0; f < m.num_faces(); ++f) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      int nc = 0;
      for (int k = 0; k < 4; ++k)
        if (m.faces(f, k) >= 0) {
          c += m.vertices.row(m.faces(f, k)).transpose();
          ++nc;
        }
      c /= nc;
      const double d = (c - probe.point).norm();
      if (d < best_d) {
        best_d = d;
        best = f;
        best_centre = c;
      }
    }
    st.probe_panel.push_back(st.bodies.bodies[static_cast<std::size_t>(body)].offset + best);
    ProbePlacement placed;
    placed.body = body;
    placed.panel = best;
    placed.distance = best_d;
    placed.centre = best_centre;
    probes_.push_back(placed);
  }

  // Cuts: the body-frame mesh is the body's for the whole run, so the panels are found once.
  for (std::size_t c = 0; c < spec_.cuts.size(); ++c) {
    const CutSpec& cut = spec_.cuts[c];
    const std::string at = "output.cuts[" + std::to_string(c) + "]";
    const auto body = std::find_if(st.bodies.bodies.begin(), st.bodies.bodies.end(),
                                   [&](const BodyRuntime& b) { return b.spec.name == cut.body; });
    if (body == st.bodies.bodies.end())
      throw InputError(
          InputProblem{spec_.source_file, 0, 0, at + ".body", "got '" + cut.body + "', expected the name of a body"});
    std::vector<geometry::CutPoint> points =
        geometry::plane_cut(body->mesh, cut.point, cut.normal, cut.side, cut.along);
    if (points.empty())
      throw InputError(
          InputProblem{spec_.source_file, 0, 0, at,
                       "the plane through (" + format_number(cut.point.x()) + ", " + format_number(cut.point.y()) +
                           ", " + format_number(cut.point.z()) + ") m misses body '" + cut.body + "'" +
                           (cut.side.squaredNorm() > 0.0 ? " on the side asked for" : "") +
                           ", expected a plane that crosses its surface (body frame: the box " +
                           format_number(body->box_lo.x()) + ".." + format_number(body->box_hi.x()) + " x " +
                           format_number(body->box_lo.y()) + ".." + format_number(body->box_hi.y()) + " x " +
                           format_number(body->box_lo.z()) + ".." + format_number(body->box_hi.z()) + " m)"});
    st.cuts.push_back(std::move(points));
  }
}

double Simulation::core_radius() const { return state_->kernels.core; }

RunShape Simulation::run_shape(int snapshot_every, bool steady_normalisation) const {
  const State& st = *state_;
  RunShape s;
  for (const BodyRuntime& rt : st.bodies.bodies) {
    s.body_panels.push_back(rt.mesh.num_faces());
    s.trailing_edge_segments += static_cast<int>(rt.mesh.trailing_edges.size());
  }
  s.unsteady = spec_.time.unsteady;
  s.steps = spec_.time.unsteady ? spec_.time.steps : 0;
  s.start_rows = spec_.time.unsteady && spec_.time.start == TimeSpec::Start::Steady ? spec_.time.start_rows : 0;
  s.max_rows = spec_.wake.max_rows;
  s.merge_after = spec_.wake.merge_after;
  s.free_rollup = spec_.wake.rollup == WakeOptions::Rollup::Free;
  s.snapshot_every = snapshot_every;
  s.steady_normalisation = steady_normalisation;
  s.rigid_sources = sources_stay_rigid(spec_, st.bodies);
  s.relative_motion = bodies_move_relative(spec_, *st.tree, st.bodies.bodies.size(), !st.flight->empty());
  // The timed samples: the assembly's kernels on up to 96 collocation points, of all panels
  // (the one-time assembly) and, where bodies move relative to each other, of each body on
  // another's points (the blocks assembled again every step; far apart they cost less).
  BodySet placed = st.bodies;
  placed.place(0.0, *st.tree, spec_.freestream);
  auto seconds_per_pair = [&](const kernels::PanelSet& panels, const Eigen::MatrixX3d& points) {
    Eigen::MatrixXd c, b;
    const auto t0 = std::chrono::steady_clock::now();
    kernels::potential_influence(panels, points, false, st.kernels.body, c, &b);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return seconds / (static_cast<double>(points.rows()) * panels.size());
  };
  constexpr Eigen::Index kSamplePoints = 96;
  const Eigen::Index n = placed.panels.size();
  s.seconds_per_pair = seconds_per_pair(placed.panels, placed.panels.centroid.topRows(std::min(kSamplePoints, n)));
  if (s.relative_motion) {
    for (const BodyRuntime& to : placed.bodies)
      for (const BodyRuntime& from : placed.bodies) {
        if (&to == &from) continue;
        const int nf = from.mesh.num_faces(), nt = to.mesh.num_faces();
        const kernels::PanelSet panels =
            kernels::make_panel_set(placed.vertices, placed.faces.middleRows(from.offset, nf));
        const Eigen::MatrixX3d points =
            placed.panels.centroid.middleRows(to.offset, std::min<Eigen::Index>(kSamplePoints, nt));
        s.between_bodies_seconds += seconds_per_pair(panels, points) * nf * nt;
      }
  }
  return s;
}

Simulation::~Simulation() = default;

int Simulation::total_steps() const {
  if (!spec_.time.unsteady) return 1;
  return spec_.time.steps + (spec_.time.start == TimeSpec::Start::Steady ? 1 : 0);
}

namespace {

/// One run's stepping over the state.
class Stepper {
 public:
  Stepper(const SimulationInput& spec, Simulation::State& st, snapshot::RunSummary& summary)
      : spec_(spec),
        st_(st),
        summary_(summary),
        sums_(spec.wake, st.kernels.wake, summary.diagnostics),
        overlap_(st.bodies, st.tree->parents()) {
    summary_.diagnostics[std::string(diagnostics::kCoreRadius)] = st.kernels.core;
    st_.bodies.speed_scale = 0.0;
  }
  StepResult step(int k);
  void restore(const snapshot::Snapshot& last, const std::vector<snapshot::FlightRow>& flight);
  [[nodiscard]] bool failed() const { return failed_; }
  /// The linear solve of the last step.
  [[nodiscard]] const LinearSolveSummary& last_solve() const { return last_solve_; }
  /// Whether step k is one of `times` (the step nearest each): a steady solve's one step, and
  /// with no times the last step.
  [[nodiscard]] bool output_step(const std::vector<double>& times, int k) const {
    if (!spec_.time.unsteady) return true;
    if (times.empty()) return k == spec_.time.steps;
    for (double t : times)
      if (std::clamp(static_cast<int>(std::lround(t / spec_.time.dt)), 0, spec_.time.steps) == k) return true;
    return false;
  }
  [[nodiscard]] bool chordwise_step(int k) const {
    return !spec_.chordwise.stations.empty() && output_step(spec_.chordwise.times, k);
  }

 private:
  void solve(int fold_rows, int k);
  /// Steps 1-4 of step k from the placement on (the wake has moved): the bodies placed, the new
  /// wake row, the solve and the loads. False when the bodies overlap (the step is not
  /// reported); a numerical failure leaves failed() set.
  bool solve_placed(int k, StepLoads& loads);
  /// The state a step starts its solve from (after the wake's convection).
  struct Unsolved {
    WakeSet wakes;
    Eigen::VectorXd mu;
    double speed_scale = 0.0;
    std::map<std::string, double> diagnostics;
    int factorisations = 0;
  };
  /// The free-flight corrector on step k solved into `loads` (solver/free_flight.hpp): with
  /// `before`, the step is solved again from it where the corrector puts the free bodies while
  /// time.coupling asks for it. `solves`: how many times the step was solved. False as
  /// solve_placed().
  bool couple(int k, const Unsolved* before, StepLoads& loads, int& solves);
  /// The bodies placed at step k and the wake rows folded into the system then: the newest
  /// rows depend on the placement alone (shed, or the steady start's wake at step 0).
  [[nodiscard]] BodySystem::Placement placement_at(int k) const;
  void rollup();
  [[nodiscard]] snapshot::Snapshot make_snapshot(int k, double t) const;
  void fail(const std::string& message, snapshot::RunStatus status = snapshot::RunStatus::NumericalFailure);

  const SimulationInput& spec_;
  Simulation::State& st_;
  snapshot::RunSummary& summary_;
  WakeSums sums_;
  OverlapWatch overlap_;
  LinearSolveSummary last_solve_;
  bool failed_ = false;
};

void Stepper::fail(const std::string& message, snapshot::RunStatus status) {
  if (failed_) return;
  failed_ = true;
  summary_.status = status;
  summary_.message = message;
}

void Stepper::solve(int fold_rows, int k) {
  BodySet& bodies = st_.bodies;

  // Older wake rows with frozen strengths (eq. 13: C_l mu_l) go to the right-hand side: in
  // velocity form (default) as part of the onset flow, in the paper's potential form as C_l mu_l.
  // The velocity form's sigma comes first: a system that streams B sigma forms it with A.
  Clock::time_point t0 = Clock::now();
  const int n = bodies.num_panels();
  const bool velocity_form = spec_.wake.body_influence == WakeOptions::BodyInfluence::Velocity;
  if (velocity_form) {
    st_.frozen = frozen_wake_on_body(st_.wakes, bodies, fold_rows, spec_.time.dt, sums_, spec_.wake);
  } else {
    st_.frozen = FrozenWake{Eigen::MatrixX3d::Zero(n, 3), Eigen::VectorXd::Zero(n), Eigen::VectorXd()};
  }
  summary_.phase_seconds["wake_influence"] += seconds_since(t0);
  st_.system->update(bodies, st_.wakes, fold_rows, k, summary_.phase_seconds);
  t0 = Clock::now();
  Eigen::VectorXd rhs = -st_.system->source_term(bodies);
  if (velocity_form) rhs += st_.frozen.own;
  if (!velocity_form) {
    const WakePanels older = st_.wakes.panels(fold_rows, std::numeric_limits<int>::max());
    rhs -= sums_.potential(older.vertices, older.faces, older.mu, bodies.panels.centroid);
  }
  summary_.phase_seconds["wake_influence"] += seconds_since(t0);

  t0 = Clock::now();
  const LinearSolveSummary s = st_.system->solve(bodies, rhs, st_.mu, st_.mu, summary_.phase_seconds);
  last_solve_ = s;
  if (s.iterative) {
    summary_.diagnostics[std::string(diagnostics::kGmresIterations)] += s.iterations;
    double& most = summary_.diagnostics[std::string(diagnostics::kGmresMaxIterations)];
    most = std::max(most, static_cast<double>(s.max_iterations));
  }
  double& worst = summary_.diagnostics[std::string(diagnostics::kResidual)];
  worst = std::max(worst, s.residual);
  summary_.phase_seconds["solve"] += seconds_since(t0);
  if (!(s.residual <= kMaxRelativeResidual)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "linear-solve relative residual %.3g exceeds %.0e (a singular system: overlapping "
                  "or inside-out panels?)",
                  s.residual, kMaxRelativeResidual);
    fail(buf);
    return;
  }
  if (!st_.mu.allFinite()) {
    fail("non-finite doublet strengths from the linear solve");
    return;
  }
  st_.wakes.apply_kutta(st_.mu, fold_rows);
}

void Stepper::rollup() {
  const Clock::time_point t0 = Clock::now();
  const std::string failure = solver::rollup(st_.wakes, st_.bodies, st_.mu, sums_, spec_);
  if (!failure.empty()) fail(failure);
  summary_.phase_seconds["rollup"] += seconds_since(t0);
}

snapshot::Snapshot Stepper::make_snapshot(int k, double t) const {
  const BodySet& bodies = st_.bodies;
  snapshot::Snapshot snap;
  snap.step = k;
  snap.time = t;
  const WakePanels wake = st_.wakes.panels(0, std::numeric_limits<int>::max());
  const int n = bodies.num_panels();
  const int nw = static_cast<int>(wake.faces.size());
  const Eigen::Index nv = bodies.vertices.rows();
  snap.vertices.resize(nv + static_cast<Eigen::Index>(wake.vertices.size()), 3);
  snap.vertices.topRows(nv) = bodies.vertices;
  for (std::size_t i = 0; i < wake.vertices.size(); ++i)
    snap.vertices.row(nv + static_cast<Eigen::Index>(i)) = wake.vertices[i].transpose();
  snap.faces.resize(n + nw, 4);
  snap.faces.topRows(n) = bodies.faces;
  for (int w = 0; w < nw; ++w)
    snap.faces.row(n + w) = (wake.faces[static_cast<std::size_t>(w)].array() + static_cast<int>(nv)).transpose();
  snap.kind.resize(n + nw);
  snap.body_id.resize(n + nw);
  snap.component_id.resize(n + nw);
  snap.mu.resize(n + nw);
  snap.sigma = Eigen::VectorXd::Zero(n + nw);
  snap.cp = Eigen::VectorXd::Zero(n + nw);
  snap.velocity = Eigen::MatrixX3d::Zero(n + nw, 3);
  for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
    const BodyRuntime& rt = bodies.bodies[b];
    snap.body_names.push_back(rt.spec.name);
    for (const std::string& c : rt.mesh.component_names) snap.component_names.push_back(rt.spec.name + "." + c);
    for (int f = 0; f < rt.mesh.num_faces(); ++f) {
      const int i = rt.offset + f;
      snap.kind(i) = static_cast<int>(snapshot::PanelKind::Body);
      snap.body_id(i) = static_cast<int>(b);
      snap.component_id(i) = rt.component_offset + rt.mesh.component(f);
    }
  }
  snap.mu.head(n) = st_.mu;
  snap.sigma.head(n) = bodies.sigma;
  snap.body_system = st_.system->steps();
  for (int w = 0; w < nw; ++w) {
    const auto i = static_cast<std::size_t>(w);
    const WakeSheet& sheet = st_.wakes.sheets[static_cast<std::size_t>(wake.sheet[i])];
    snap.kind(n + w) = static_cast<int>(snapshot::PanelKind::Wake);
    snap.body_id(n + w) = sheet.body;
    snap.component_id(n + w) = sheet.component[static_cast<std::size_t>(wake.segment[i])];
    snap.mu(n + w) = wake.mu[i];
  }
  return snap;
}

bool Stepper::solve_placed(int k, StepLoads& loads) {
  const bool unsteady = spec_.time.unsteady;
  const double dt = unsteady ? spec_.time.dt : 0.0;
  const double t = unsteady ? k * dt : 0.0;
  const bool steady_solution = !unsteady || k == 0;
  Clock::time_point t0 = Clock::now();
  st_.bodies.place(t, *st_.tree, spec_.freestream);
  // Bodies the prescribed motions drive into each other: the step would be solved for bodies
  // inside each other, which means nothing (and fails the linear solve or the rollup some steps
  // on), so the run ends here, before anything of this step is written.
  if (const std::optional<Overlap> o = overlap_.check(st_.bodies)) {
    std::vector<std::string> names;
    for (const BodyRuntime& rt : st_.bodies.bodies) names.push_back(rt.spec.name);
    fail(describe_overlap(*o, names, t, k), snapshot::RunStatus::Collision);
    summary_.phase_seconds["geometry"] += seconds_since(t0);
    return false;
  }
  if (!steady_solution)
    summary_.diagnostics[std::string(diagnostics::kPointsKeptOutside)] +=
        static_cast<double>(st_.wakes.keep_outside(st_.bodies));
  summary_.phase_seconds["geometry"] += seconds_since(t0);

  // 2. A new wake row at each trailing edge (or the steady wake), the far wake coarsened.
  int fold_rows = 1;
  if (steady_solution) {
    st_.wakes.build_steady(st_.bodies, spec_, unsteady);
    fold_rows = std::numeric_limits<int>::max();
  } else {
    st_.wakes.shed(st_.bodies, dt, spec_.wake.shed_fraction, spec_.freestream);
  }
  const long long skipped = st_.wakes.coarsen(k, dt, st_.bodies, spec_.wake, st_.kernels.wake);
  if (spec_.wake.merge_after > 0 && dt > 0.0 && k % 2 == 0 && k >= 2 * spec_.wake.merge_after)
    summary_.diagnostics[std::string(diagnostics::kMergesSkippedNearBodies)] += static_cast<double>(skipped);

  // 3. The doublet strengths (eq. 13) with the Kutta condition on the newest rows.
  solve(fold_rows, k);
  st_.wakes.prev_fold_rows = fold_rows;
  if (failed_) return true;

  // 4. Pressures and loads (eqs. 15-17).
  t0 = Clock::now();
  const LoadsInput in{st_.bodies,
                      st_.wakes.sheets,
                      st_.mu,
                      st_.have_prev ? &st_.mu_prev : nullptr,
                      st_.frozen.velocity,
                      st_.frozen.rate,
                      st_.wakes.drop_rate,
                      spec_.freestream,
                      steady_solution ? 0.0 : dt,
                      spec_.section_loads,
                      st_.probe_panel,
                      chordwise_step(k) ? &spec_.chordwise.stations : nullptr};
  loads = compute_loads(in, summary_.diagnostics);
  summary_.phase_seconds["pressure"] += seconds_since(t0);
  return true;
}

bool Stepper::couple(int k, const Unsolved* before, StepLoads& loads, int& solves) {
  solves = 1;
  FreeFlight& free = *st_.flight;
  if (failed_ || !free.can_correct()) return true;
  const TimeSpec::Coupling& c = spec_.time.coupling;
  double change = free.correct(loads.resultants, st_.bodies.states, st_.tree->parents());
  int factorisations = st_.system->factorisations();
  while (before != nullptr && change > c.tolerance && solves <= c.iterations) {
    factorisations = st_.system->factorisations();
    free.accept_correction();
    free.place(*st_.tree);
    st_.wakes = before->wakes;
    st_.mu = before->mu;
    st_.bodies.speed_scale = before->speed_scale;
    summary_.diagnostics = before->diagnostics;
    if (!solve_placed(k, loads)) return false;
    ++solves;
    if (failed_) return true;
    change = free.correct(loads.resultants, st_.bodies.states, st_.tree->parents());
  }
  // A preconditioner refactorised at a placement the step then left would be one no resume can
  // rebuild (flight.csv records the placement solved last): factorise it there.
  if (solves > 1 && factorisations > before->factorisations && st_.system->factorisations() == factorisations)
    st_.system->refactorise_preconditioner(st_.bodies);
  if (c.iterations > 0) {
    summary_.diagnostics[std::string(diagnostics::kCouplingSolves)] += solves;
    double& worst = summary_.diagnostics[std::string(diagnostics::kCouplingMaxChange)];
    worst = std::max(worst, change);
    summary_.diagnostics[std::string(diagnostics::kCouplingUnconverged)] += change > c.tolerance ? 1.0 : 0.0;
  }
  return true;
}

StepResult Stepper::step(int k) {
  const bool unsteady = spec_.time.unsteady;
  const double dt = unsteady ? spec_.time.dt : 0.0;
  const double t = unsteady ? k * dt : 0.0;
  const bool steady_solution = !unsteady || k == 0;
  Clock::time_point t0 = Clock::now();

  // 1. The wake moves with last step's velocities (eq. 14), the bodies to their new placement.
  if (!steady_solution && k > 1 - (spec_.time.start == TimeSpec::Start::Steady ? 1 : 0)) st_.wakes.convect(dt);
  summary_.phase_seconds["geometry"] += seconds_since(t0);
  // What the solve changes that depends on where the bodies are, kept to solve the step again
  // where the free-flight corrector puts them.
  std::optional<Unsolved> unsolved;
  if (spec_.time.coupling.iterations > 0 && st_.flight->can_correct())
    unsolved = Unsolved{st_.wakes, st_.mu, st_.bodies.speed_scale, summary_.diagnostics, st_.system->factorisations()};
  StepLoads loads;
  if (!solve_placed(k, loads)) return {};
  int solves = 1;
  if (!st_.flight->empty() && !couple(k, unsolved ? &*unsolved : nullptr, loads, solves)) return {};

  StepResult out;
  if (!failed_) {
    out.loads = std::move(loads.loads);
    out.sections = std::move(loads.sections);
    out.probes = std::move(loads.probes);
    out.chordwise = std::move(loads.chordwise);
    for (snapshot::SectionRow& row : out.sections) {
      row.step = k;
      row.time = t;
    }
    for (snapshot::ChordwiseRow& row : out.chordwise) {
      row.step = k;
      row.time = t;
    }
    for (std::size_t c = 0; c < spec_.cuts.size(); ++c) {
      const CutSpec& cut = spec_.cuts[c];
      if (!output_step(cut.times, k)) continue;
      const auto body = std::find_if(st_.bodies.bodies.begin(), st_.bodies.bodies.end(),
                                     [&](const BodyRuntime& b) { return b.spec.name == cut.body; });
      for (const geometry::CutPoint& p : st_.cuts[c]) {
        snapshot::CutRow row;
        row.step = k;
        row.time = t;
        row.cut = cut.name;
        row.body = cut.body;
        row.panel = p.panel;
        row.s = p.s;
        row.x = p.midpoint.x();
        row.y = p.midpoint.y();
        row.z = p.midpoint.z();
        row.cp = loads.cp(body->offset + p.panel);
        out.cuts.push_back(std::move(row));
      }
    }
    double& kelvin = summary_.diagnostics[std::string(diagnostics::kKelvinError)];
    kelvin = std::max(kelvin, st_.wakes.kelvin_error(st_.mu));
    if (unsteady) rollup();
    if (!st_.flight->empty()) {
      // The first step of an impulsive start carries the impulse that sets the flow going
      // (dmu/dt = mu/dt from rest), not a load the body would feel in flight.
      const bool coupled = !(spec_.time.start == TimeSpec::Start::Impulsive && k == 1);
      out.flight = st_.flight->record(k, t, loads.resultants, st_.bodies.states, st_.tree->parents(), coupled, solves);
      st_.flight->advance(t, dt);
      st_.flight->place(*st_.tree);
      if (const std::string why = st_.flight->diverged(); !why.empty()) fail(why);
    }
  }
  t0 = Clock::now();
  out.snapshot = make_snapshot(k, t);
  if (loads.cp.size() > 0) {
    out.snapshot.cp.head(loads.cp.size()) = loads.cp;
    out.snapshot.velocity.topRows(loads.velocity.rows()) = loads.velocity;
  }
  st_.mu_prev = st_.mu;
  st_.have_prev = true;
  summary_.phase_seconds["snapshot"] += seconds_since(t0);
  return out;
}

BodySystem::Placement Stepper::placement_at(int k) const {
  const bool unsteady = spec_.time.unsteady;
  const double dt = unsteady ? spec_.time.dt : 0.0;
  BodySystem::Placement p{st_.bodies, WakeSet{}, 1};
  if (!st_.flight->empty() && !st_.flight->place_at_step(k, *st_.tree))
    throw InputError("cannot resume: flight.csv has no state of the free bodies at step " + std::to_string(k) +
                     ", where the body system was built (start the run again)");
  p.bodies.place(unsteady ? k * dt : 0.0, *st_.tree, spec_.freestream);
  for (const WakeSheet& sheet : st_.wakes.sheets) {
    WakeSheet w = sheet;
    w.rows.clear();
    w.mu.clear();
    p.wakes.sheets.push_back(std::move(w));
  }
  if (!unsteady || k == 0) {
    p.wakes.build_steady(p.bodies, spec_, unsteady);
    p.fold_rows = std::numeric_limits<int>::max();
  } else {
    p.wakes.shed(p.bodies, dt, spec_.wake.shed_fraction, spec_.freestream);
  }
  // The corner order chosen at the first row, not one chosen again from this placement.
  for (std::size_t s = 0; s < p.wakes.sheets.size(); ++s) p.wakes.sheets[s].flip = st_.wakes.sheets[s].flip;
  // Coarsening never reaches the newest rows, but truncates a steady start's wake.
  (void)p.wakes.coarsen(k, dt, p.bodies, spec_.wake, st_.kernels.wake);
  return p;
}

void Stepper::restore(const snapshot::Snapshot& last, const std::vector<snapshot::FlightRow>& flight) {
  const int body_panels = st_.bodies.total_panels;
  st_.wakes.restore(last, body_panels);
  FreeFlight& free = *st_.flight;
  if (!free.empty()) free.restore(flight, last.step, snapshot::kFlightFile);
  // Every step's placement, as the run went through them: speed_scale (the rollup's runaway
  // limit) is the largest kinematic speed so far.
  const int first = spec_.time.start == TimeSpec::Start::Steady ? 0 : 1;
  for (int k = first; k < last.step; ++k) {
    (void)free.place_at_step(k, *st_.tree);
    st_.bodies.place(k * spec_.time.dt, *st_.tree, spec_.freestream);
  }
  (void)free.place_at_step(last.step, *st_.tree);
  st_.bodies.place(last.time, *st_.tree, spec_.freestream);
  st_.system->restore(last.body_system, [this](int k) { return placement_at(k); });
  // The sources as solved: place() gives the kinematic part only, and the solve added the
  // normal velocity of the other bodies' frozen wake rows, which the rollup's body velocities
  // carry.
  st_.bodies.sigma = last.sigma.head(body_panels);
  st_.mu = last.mu.head(body_panels);
  st_.mu_prev = st_.mu;
  st_.have_prev = true;
  st_.wakes.prev_fold_rows =
      last.step == 0 && spec_.time.start == TimeSpec::Start::Steady ? std::numeric_limits<int>::max() : 1;
  if (spec_.time.unsteady) rollup();
  if (!free.empty()) {
    free.advance(last.time, spec_.time.dt);
    free.place(*st_.tree);
  }
}

}  // namespace

void Simulation::restore(const snapshot::Snapshot& last, std::vector<snapshot::FlightRow> flight) {
  state_->resume = std::make_unique<snapshot::Snapshot>(last);
  state_->resume_flight = std::move(flight);
}

bool Simulation::has_free_bodies() const { return !state_->flight->empty(); }

std::pair<Eigen::Matrix3d, Eigen::Matrix3d> Simulation::apparent_mass(int b) const {
  const flight::ApparentMass a = state_->flight->apparent_mass(b);
  return {a.translation, a.rotation};
}

snapshot::RunSummary Simulation::run(const std::vector<StepObserver*>& observers) {
  const Clock::time_point t_start = Clock::now();
  snapshot::RunSummary summary;
  const int total = total_steps();
  for (StepObserver* o : observers) o->on_start(load_names_, total);
  Stepper stepper(spec_, *state_, summary);
  int first = !spec_.time.unsteady || spec_.time.start == TimeSpec::Start::Steady ? 0 : 1;
  if (state_->resume) {
    stepper.restore(*state_->resume, state_->resume_flight);
    // Steps already done before the interruption count as completed.
    summary.steps_completed = state_->resume->step + 1 - first;
    first = state_->resume->step + 1;
    state_->resume.reset();
  } else if (first > 0) {
    // The impulsive start: no loads are known before the first step.
    state_->flight->coast(first * spec_.time.dt);
    state_->flight->place(*state_->tree);
  }
  const int last = spec_.time.unsteady ? spec_.time.steps : 0;
  const std::string n = std::to_string(total_panels_);
  for (StepObserver* o : observers)
    o->on_phase(first == 0 && spec_.time.unsteady
                    ? "the steady start: assembling, factorising and solving (" + n + " panels)"
                    : "assembling and factorising the body system (" + n + " panels)");
  for (int k = first; k <= last; ++k) {
    std::map<std::string, double>& phase = summary.phase_seconds;
    const std::map<std::string, double> phase0 = phase;
    const double assembly0 = phase["assembly"], factorisation0 = phase["factorisation"];
    const double wake0 = phase["rollup"] + phase["wake_influence"];
    const Clock::time_point step0 = Clock::now();
    StepResult result = stepper.step(k);
    result.cost.seconds = seconds_since(step0);
    for (const auto& [name, seconds] : phase) {
      const auto before = phase0.find(name);
      result.cost.phase_seconds[name] = seconds - (before == phase0.end() ? 0.0 : before->second);
    }
    const LinearSolveSummary& solved = stepper.last_solve();
    result.cost.iterative = solved.iterative;
    result.cost.iterations = solved.iterations;
    result.cost.residual = solved.residual;
    result.cost.wake_panels = result.snapshot.num_faces() - total_panels_;
    result.one_time_seconds =
        phase["factorisation"] - factorisation0 + (k == first ? phase["assembly"] - assembly0 : 0.0);
    result.wake_seconds = phase["rollup"] + phase["wake_influence"] - wake0;
    // A collision's message names its step and time itself; the numerical ones get the step.
    const auto say_step = [&] {
      if (summary.status == snapshot::RunStatus::NumericalFailure)
        summary.message = "step " + std::to_string(k) + ": " + summary.message;
    };
    if (stepper.failed() && result.loads.empty()) {
      say_step();
      break;
    }
    const Clock::time_point t0 = Clock::now();
    for (StepObserver* o : observers) o->on_step(result);
    summary.phase_seconds["output"] += seconds_since(t0);
    ++summary.steps_completed;
    summary.wake_panels = result.snapshot.num_faces() - total_panels_;
    if (stepper.failed()) {
      say_step();
      break;
    }
  }
  summary.body_panels = total_panels_;
  summary.diagnostics[std::string(diagnostics::kFactorisations)] = state_->system->factorisations();
  summary.wall_seconds = seconds_since(t_start);
  return summary;
}

}  // namespace upanel::solver
