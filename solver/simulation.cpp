// Time stepping of the source-doublet panel method in the inertial frame of the still fluid
// (paper, "Brief Description of the Fluid Dynamic Model", eqs. 1-17).
#include "solver/simulation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <unsupported/Eigen/IterativeSolvers>

#include "solver/body_build.hpp"
#include "solver/common/errors.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/kernels/treecode.hpp"
#include "solver/loads.hpp"
#include "solver/snapshot/diagnostics.hpp"
#include "solver/surface/surface.hpp"
#include "solver/surface_velocity.hpp"
#include "solver/wake.hpp"

namespace upanel::solver {

namespace {

namespace diagnostics = snapshot::diagnostics;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Old wake rows are summed into the right-hand side in blocks of this many panels, so the
/// influence matrix of a long wake is never held whole (N x 2048 doubles at a time).
constexpr int kWakeBlock = 2048;
/// wake.summation: auto uses the treecode for a sum over at least this many source panels; below
/// it the direct loops are as fast (bench/RESULTS.md, "Wake treecode" and "Unsteady solver").
constexpr int kTreecodeMinPanels = 500;
/// ... and only when the treecode's core guard (no expansion within core_guard x the smooth vortex
/// core of any panel) is smaller than this fraction of the sources' extent: with a core as large
/// as the rotor case's (0.2 chords, guard 0.87 m on a 1.8 m disk) almost every pair is near and
/// the tree only adds its overhead (rotor case, 96 steps: rollup 27 s vs 16 s direct).
constexpr double kTreecodeMaxGuardFraction = 0.2;

/// A wake point moving faster than this multiple of the largest kinematic speed in the run
/// means the rollup has become unstable (a vortex core too small for the time step, or a
/// wake point through a panel): the run stops with a numerical-failure status.
constexpr double kRunawayFactor = 50.0;

/// A dense LU solve leaves a relative residual of ~1e-15 on a well-posed system; above this
/// the system is (nearly) singular, e.g. overlapping or inside-out panels, and the run stops.
constexpr double kMaxRelativeResidual = 1e-8;

/// A PanelSet of panels given as point and corner lists (as append_wake_panels builds them).
kernels::PanelSet panel_set_of(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Eigen::Vector4i>& corners) {
  Eigen::MatrixX3d verts(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) verts.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Eigen::MatrixX4i faces(static_cast<Eigen::Index>(corners.size()), 4);
  for (std::size_t i = 0; i < corners.size(); ++i) faces.row(static_cast<Eigen::Index>(i)) = corners[i].transpose();
  return kernels::make_panel_set(verts, faces);
}

/// One spanwise strip of a wing, for section loads.
struct Strip {
  std::vector<int> panels;  ///< local panel indices
  int segment = -1;         ///< its trailing-edge segment
};

struct BodyRuntime {
  BodySpec spec;
  geometry::PanelMesh mesh;  ///< body frame
  SurfaceStencil stencil;
  int offset = 0;            ///< first panel in the global list
  int vertex_offset = 0;     ///< first vertex in the global list
  int component_offset = 0;  ///< first component in the global component list
  std::vector<Strip> strips;
  std::shared_ptr<const surface::SurfaceLocator> locator;  ///< AABB tree of the surface, body frame
  Eigen::Vector3d box_lo, box_hi;                          ///< bounding box of the surface, body frame [m]
};

}  // namespace

struct Simulation::State {
  std::vector<BodyRuntime> bodies;
  std::unique_ptr<KinematicTree> tree;
  std::vector<WakeSheet> wakes;
  std::vector<int> probe_panel;  ///< global panel index per probe
  int total_vertices = 0;

  // Geometry and solution of the current step.
  std::vector<FrameState> states;
  Eigen::MatrixX3d vertices;
  Eigen::MatrixX4i faces;
  kernels::PanelSet panels;
  Eigen::MatrixX3d kinematic;  ///< W: kinematic velocity relative to the undisturbed fluid, per panel
  Eigen::VectorXd sigma, mu, mu_prev;
  bool have_prev = false;

  // Reuse of the body influence and the factorisation while the configuration is rigid.
  std::vector<double> body_key, fold_key;
  Eigen::MatrixXd c_body, b_body;
  Eigen::MatrixXd a;  ///< the factorised system matrix (kept for the residual check)
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  bool have_body = false, have_lu = false;
  bool lu_current = false;  ///< lu factorises a itself (else only the body blocks are current)
  /// LU factors of each body's own block of a (its panels, its Kutta-folded rows) at the last
  /// factorisation: the GMRES preconditioner while the bodies move relative to each other.
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> block_lu;
  int factorisations = 0;

  // Velocity of every free wake point (rows >= 1) at the end of the last step, per sheet.
  std::vector<Eigen::MatrixX3d> wake_velocity;
  // Wake rows with frozen strengths acting on the body in velocity form (solve()): their
  // velocity at each collocation point (#N×3) and the rate of change of their potential there
  // following the panel (#N), for the surface velocity and the unsteady Bernoulli equation.
  /// Global component id of every body panel (#N), fixed for the run: which wake panels act
  /// on a panel in potential form (its own component) and which in velocity form.
  Eigen::VectorXi panel_group;
  Eigen::MatrixX3d frozen_velocity;
  Eigen::VectorXd frozen_rate;
  /// Potential rate [m^2/s^2] that puts back the potential of rows dropped by wake.max_rows or
  /// merged by wake.merge_after this step where it was carried by mu (neither is a physical
  /// change of the flow).
  Eigen::VectorXd drop_rate;
  /// Rows folded into the system at the previous step (INT_MAX after a steady solve): rows that
  /// were folded then and are frozen now enter the potential rate as new rings.
  int prev_fold_rows = std::numeric_limits<int>::max();

  // A snapshot to continue from (restore()).
  std::unique_ptr<snapshot::Snapshot> resume;
};

Simulation::Simulation(SimulationInput spec) : spec_(std::move(spec)), state_(std::make_unique<State>()) {
  if (spec_.bodies.empty()) throw InputError(InputProblem{spec_.source_file, 0, 0, "bodies", "no bodies defined"});
  State& st = *state_;
  st.tree = std::make_unique<KinematicTree>(spec_.bodies);
  std::vector<InputProblem> problems;
  int component_offset = 0;
  // The bodies are built here (a mesh body reads its file now); what a body was left to derive
  // from its surface is written back into spec_, so everything downstream sees one value.
  for (BodySpec& b : spec_.bodies) {
    BodyRuntime rt;
    try {
      BuiltBody built = build_body(b);
      rt.mesh = std::move(built.mesh);
      b.reference = built.reference;
      b.reference_from_surface = BodySpec::FromSurface{};
      rt.spec = b;
    } catch (const InputError& e) {
      for (const InputProblem& p : e.problems()) problems.push_back(p);
      continue;
    }
    rt.stencil = make_surface_stencil(rt.mesh);
    {
      auto locator = std::make_shared<surface::SurfaceLocator>();
      locator->build(rt.mesh.vertices, rt.mesh.faces);
      rt.locator = std::move(locator);
      rt.box_lo = rt.mesh.vertices.colwise().minCoeff().transpose();
      rt.box_hi = rt.mesh.vertices.colwise().maxCoeff().transpose();
    }
    rt.offset = total_panels_;
    rt.vertex_offset = st.total_vertices;
    rt.component_offset = component_offset;
    total_panels_ += rt.mesh.num_faces();
    st.total_vertices += rt.mesh.num_vertices();
    component_offset += static_cast<int>(rt.mesh.component_names.size());
    // Strips for section loads, each tied to the trailing-edge segment of its upper TE panel.
    int max_strip = -1;
    for (Eigen::Index f = 0; f < rt.mesh.strip.size(); ++f) max_strip = std::max(max_strip, rt.mesh.strip(f));
    rt.strips.resize(static_cast<std::size_t>(max_strip + 1));
    for (Eigen::Index f = 0; f < rt.mesh.strip.size(); ++f)
      if (rt.mesh.strip(f) >= 0)
        rt.strips[static_cast<std::size_t>(rt.mesh.strip(f))].panels.push_back(static_cast<int>(f));
    for (std::size_t s = 0; s < rt.mesh.trailing_edges.size(); ++s) {
      const int strip = rt.mesh.strip(rt.mesh.trailing_edges[s].upper_panel);
      if (strip >= 0) rt.strips[static_cast<std::size_t>(strip)].segment = static_cast<int>(s);
    }
    BodyInfo info;
    info.name = b.name;
    info.panels = rt.mesh.num_faces();
    info.trailing_edge_segments = static_cast<int>(rt.mesh.trailing_edges.size());
    info.components = rt.mesh.component_names;
    info.component_panels.assign(info.components.size(), 0);
    for (Eigen::Index f = 0; f < rt.mesh.component.size(); ++f) ++info.component_panels[rt.mesh.component(f)];
    info.reference = b.reference;
    const geometry::MeshCheckReport report = geometry::check_mesh(rt.mesh);
    info.surface_area = report.area;
    info.volume = report.volume;
    info_.push_back(info);
    meshes_.push_back(rt.mesh);
    st.bodies.push_back(std::move(rt));
  }
  if (!problems.empty()) throw InputError(problems);
  st.panel_group.resize(total_panels_);
  for (const BodyRuntime& rt : st.bodies)
    for (int f = 0; f < rt.mesh.num_faces(); ++f)
      st.panel_group(rt.offset + f) = rt.component_offset + rt.mesh.component(f);

  for (std::size_t b = 0; b < st.bodies.size(); ++b) {
    const BodyRuntime& rt = st.bodies[b];
    if (!rt.mesh.trailing_edges.empty())
      st.wakes.push_back(make_wake_topology(rt.mesh, static_cast<int>(b), rt.offset, rt.component_offset));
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
    for (std::size_t b = 0; b < st.bodies.size(); ++b) {
      const BodyRuntime& rt = st.bodies[b];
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

  // Probes: the panel whose centroid (body frame) is nearest the probe point.
  for (std::size_t p = 0; p < spec_.probes.size(); ++p) {
    const ProbeSpec& probe = spec_.probes[p];
    int body = -1;
    for (std::size_t b = 0; b < st.bodies.size(); ++b)
      if (st.bodies[b].spec.name == probe.body) body = static_cast<int>(b);
    if (body < 0)
      throw InputError(InputProblem{spec_.source_file, 0, 0, "output.probes[" + std::to_string(p) + "].body",
                                    "got '" + probe.body + "', expected the name of a body"});
    const geometry::PanelMesh& m = st.bodies[static_cast<std::size_t>(body)].mesh;
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int f = 0; f < m.num_faces(); ++f) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      int nc = 0;
      for (int k = 0; k < 4; ++k)
        if (m.faces(f, k) >= 0) {
          c += m.vertices.row(m.faces(f, k)).transpose();
          ++nc;
        }
      const double d = (c / nc - probe.point).norm();
      if (d < best_d) {
        best_d = d;
        best = f;
      }
    }
    st.probe_panel.push_back(st.bodies[static_cast<std::size_t>(body)].offset + best);
  }
}

Simulation::~Simulation() = default;

int Simulation::total_steps() const {
  if (!spec_.time.unsteady) return 1;
  return spec_.time.steps + (spec_.time.start == TimeSpec::Start::Steady ? 1 : 0);
}

namespace {

/// Block-Jacobi preconditioner for Eigen's GMRES: the LU factors of each body's own block of
/// the system matrix (bodies far apart couple weakly, so GMRES converges in a few iterations).
class BodyBlockPreconditioner {
 public:
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
  void set(const std::vector<int>* offsets, const std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>>* blocks) {
    offsets_ = offsets;
    blocks_ = blocks;
  }
  template <typename M>
  BodyBlockPreconditioner& analyzePattern(const M&) {
    return *this;
  }
  template <typename M>
  BodyBlockPreconditioner& factorize(const M&) {
    return *this;
  }
  template <typename M>
  BodyBlockPreconditioner& compute(const M&) {
    return *this;
  }
  template <typename Rhs>
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::MatrixBase<Rhs>& b) const {
    Eigen::VectorXd x(b.size());
    for (std::size_t k = 0; k < blocks_->size(); ++k) {
      const Eigen::Index o = (*offsets_)[k];
      const Eigen::Index n = (*offsets_)[k + 1] - o;
      x.segment(o, n) = (*blocks_)[k].solve(b.segment(o, n));
    }
    return x;
  }
  [[nodiscard]] Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  const std::vector<int>* offsets_ = nullptr;
  const std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>>* blocks_ = nullptr;
};

/// GMRES stops at this relative (preconditioned) residual: far below the discretisation error
/// and below the true-residual check kMaxRelativeResidual, so results match the dense LU.
constexpr double kGmresTolerance = 1e-12;
/// More iterations than this and the body blocks are refactorised from the current matrix.
constexpr int kGmresRefreshIterations = 30;

/// The pieces of one step's work that do not depend on the State layout.
class Stepper {
 public:
  Stepper(const SimulationInput& spec, Simulation::State& st, snapshot::RunSummary& summary);
  StepResult step(int k);
  void restore(const snapshot::Snapshot& last);
  [[nodiscard]] bool failed() const { return failed_; }

 private:
  void place_bodies(double t);
  void shed_new_row(double dt);
  void build_steady_wake(bool unsteady_start);
  void solve(int fold_rows);
  void pressures_and_loads(StepResult& out, double dt);
  void wake_velocities();
  [[nodiscard]] Eigen::VectorXd frozen_wake_on_body(int fold_rows, double dt);
  void keep_wake_outside_bodies();
  void coarsen_wakes(int k, double dt);
  void factorise_blocks();
  [[nodiscard]] Eigen::VectorXd iterative_solve(const Eigen::VectorXd& rhs);
  snapshot::Snapshot snapshot(int k, double t) const;
  void fail(const std::string& message);
  /// The treecode options for a sum over `sources` (counted in the wake.treecode_sums diagnostic),
  /// or nothing when wake.summation makes it a direct sum.
  [[nodiscard]] std::optional<kernels::TreecodeOptions> treecode_for(const kernels::PanelSet& sources) const;
  /// Velocity at points of panels (sigma may be empty), wake kernel: treecode or direct.
  [[nodiscard]] Eigen::MatrixX3d summed_velocity(const kernels::PanelSet& panels, const Eigen::VectorXd& mu,
                                                 const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points) const;
  /// Potential C mu at points of doublet panels (wake kernel): treecode, or direct in blocks of
  /// kWakeBlock panels (never the whole matrix).
  [[nodiscard]] Eigen::VectorXd summed_potential(const std::vector<Eigen::Vector3d>& vertices,
                                                 const std::vector<Eigen::Vector4i>& faces,
                                                 const std::vector<double>& mu, const Eigen::MatrixX3d& points) const;

  const SimulationInput& spec_;
  Simulation::State& st_;
  snapshot::RunSummary& summary_;
  kernels::KernelOptions body_kernel_, wake_kernel_;
  double speed_scale_ = 0.0;  ///< largest kinematic speed relative to the fluid seen so far [m/s]
  bool failed_ = false;
};

Stepper::Stepper(const SimulationInput& spec, Simulation::State& st, snapshot::RunSummary& summary)
    : spec_(spec), st_(st), summary_(summary) {
  body_kernel_.far_field_ratio = spec.solver.far_field_ratio;
  wake_kernel_.far_field_ratio = spec.solver.far_field_ratio;
  const double core = spec.wake.core_radius > 0.0 ? spec.wake.core_radius : 1e-3 * spec.bodies.front().reference.chord;
  if (spec.wake.core == WakeOptions::Core::Smooth) {
    wake_kernel_.core_radius = core;
  } else {
    wake_kernel_.cutoff = core;
  }
  summary_.diagnostics[std::string(diagnostics::kCoreRadius)] = core;
}

namespace {
/// Bounding-box diagonal of a point list [m].
double extent_of(const Eigen::MatrixX3d& p) {
  if (p.rows() == 0) return 0.0;
  return (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
}
}  // namespace

std::optional<kernels::TreecodeOptions> Stepper::treecode_for(const kernels::PanelSet& sources) const {
  bool use = false;
  switch (spec_.wake.summation) {
    case WakeOptions::Summation::Direct: use = false; break;
    case WakeOptions::Summation::Treecode: use = true; break;
    case WakeOptions::Summation::Auto: {
      const double guard = kernels::TreecodeOptions{}.core_guard * wake_kernel_.core_radius;
      use = sources.size() >= kTreecodeMinPanels && guard < kTreecodeMaxGuardFraction * extent_of(sources.centroid);
      break;
    }
  }
  if (!use) return std::nullopt;
  summary_.diagnostics[std::string(diagnostics::kTreecodeSums)] += 1.0;
  kernels::TreecodeOptions tree;
  tree.theta = spec_.wake.treecode_theta;
  return tree;
}

Eigen::MatrixX3d Stepper::summed_velocity(const kernels::PanelSet& panels, const Eigen::VectorXd& mu,
                                          const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points) const {
  if (const std::optional<kernels::TreecodeOptions> tree = treecode_for(panels))
    return kernels::treecode_velocity(panels, mu, sigma, points, wake_kernel_, *tree);
  return kernels::induced_velocity(panels, mu, sigma, points, wake_kernel_);
}

Eigen::VectorXd Stepper::summed_potential(const std::vector<Eigen::Vector3d>& vertices,
                                          const std::vector<Eigen::Vector4i>& faces, const std::vector<double>& mu,
                                          const Eigen::MatrixX3d& points) const {
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(points.rows());
  if (faces.empty() || points.rows() == 0) return phi;
  const Eigen::Map<const Eigen::VectorXd> m(mu.data(), static_cast<Eigen::Index>(mu.size()));
  // Below kTreecodeMinPanels only a forced treecode needs the whole set.
  if (faces.size() >= static_cast<std::size_t>(kTreecodeMinPanels) ||
      spec_.wake.summation == WakeOptions::Summation::Treecode) {
    const kernels::PanelSet set = panel_set_of(vertices, faces);
    if (const std::optional<kernels::TreecodeOptions> tree = treecode_for(set))
      return kernels::treecode_potential(set, m, points, wake_kernel_, *tree);
  }
  Eigen::MatrixXd c;
  for (std::size_t f0 = 0; f0 < faces.size(); f0 += kWakeBlock) {
    const std::size_t f1 = std::min(faces.size(), f0 + kWakeBlock);
    const std::vector<Eigen::Vector4i> block(faces.begin() + static_cast<std::ptrdiff_t>(f0),
                                             faces.begin() + static_cast<std::ptrdiff_t>(f1));
    kernels::potential_influence(panel_set_of(vertices, block), points, false, wake_kernel_, c, nullptr);
    phi += c * m.segment(static_cast<Eigen::Index>(f0), static_cast<Eigen::Index>(f1 - f0));
  }
  return phi;
}

void Stepper::fail(const std::string& message) {
  if (failed_) return;
  failed_ = true;
  summary_.status = snapshot::RunStatus::NumericalFailure;
  summary_.message = message;
}

/// Momentum-theory induced velocity of a rotor disk [m/s], world frame (DownwashSpec): v_i along
/// -axis for positive thrust. Forward flight (Glauert; Leishman, Principles of Helicopter
/// Aerodynamics, 2nd ed., eq. 2.123): lambda_i = CT / (2 sqrt(mu^2 + (lambda_c + lambda_i)^2)),
/// with mu the in-plane and lambda_c the axial (down through the disk) speed of the air relative
/// to the hub, both over Omega R; hover gives lambda_i = sqrt(CT / 2), i.e. v_i = sqrt(T/(2 rho A)).
Eigen::Vector3d momentum_downwash(const DownwashSpec& dw, const FrameState& fs, const Eigen::Vector3d& freestream) {
  const Eigen::Vector3d hub = fs.pose.apply(dw.hub);
  const Eigen::Vector3d axis = fs.pose.rotation * dw.axis;
  const Eigen::Vector3d air = freestream - fs.point_velocity(hub);  // air relative to the hub
  const double ct = std::abs(dw.thrust_coefficient);
  const double mu = (air - air.dot(axis) * axis).norm() / dw.tip_speed;
  const double lambda_c = -air.dot(axis) / dw.tip_speed;
  // Newton on f(l) = l - CT / (2 sqrt(mu^2 + (lambda_c + l)^2)) from the hover value: f is
  // increasing for l > -lambda_c, so the iteration converges monotonically for climb and descent
  // outside the vortex-ring state (documented limit: lambda_c + lambda_i > 0).
  double li = std::sqrt(0.5 * ct);
  for (int it = 0; it < 50 && ct > 0.0; ++it) {
    const double s2 = mu * mu + (lambda_c + li) * (lambda_c + li);
    const double s = std::sqrt(std::max(s2, 1e-300));
    const double f = li - ct / (2.0 * s);
    const double df = 1.0 + ct * (lambda_c + li) / (2.0 * s2 * s);
    const double next = std::max(li - f / df, 0.0);
    if (std::abs(next - li) <= 1e-14 * std::max(1.0, li)) {
      li = next;
      break;
    }
    li = next;
  }
  const double sense = dw.thrust_coefficient >= 0.0 ? 1.0 : -1.0;
  return -sense * dw.factor * li * dw.tip_speed * axis;
}

/// Rotor-disk downwash on body b (DownwashSpec): the panels whose centroid lies in the cylinder
/// of radius R about the shaft, on the -axis side of the hub, get v_down added to their onset
/// flow. It is stored in the kinematic velocity (W -> W - v_down, the surface moving through a
/// local stream of U + v_down at the ambient pressure), so the source strengths take
/// sigma -= n . v_down like the onset flow (eq. 12), the surface velocity includes v_down and
/// Bernoulli's total head is that of the local stream (docs/case-format.md, "downwash").
void add_rotor_downwash(const DownwashSpec& dw, const FrameState& fs, const Eigen::Vector3d& freestream,
                        const kernels::PanelSet& panels, int offset, int count, Eigen::MatrixX3d& kinematic,
                        Eigen::VectorXd& sigma) {
  if (!dw.enabled || dw.radius <= 0.0 || dw.tip_speed <= 0.0) return;
  const Eigen::Vector3d v_down = momentum_downwash(dw, fs, freestream);
  const Eigen::Vector3d hub = fs.pose.apply(dw.hub);
  const Eigen::Vector3d axis = fs.pose.rotation * dw.axis;
  for (int f = 0; f < count; ++f) {
    const int i = offset + f;
    const Eigen::Vector3d d = panels.centroid.row(i).transpose() - hub;
    const double below = -d.dot(axis);
    if (below <= 0.0 || (d + below * axis).norm() > dw.radius) continue;
    kinematic.row(i) -= v_down.transpose();
    sigma(i) -= v_down.dot(panels.normal.row(i).transpose());
  }
}

void Stepper::place_bodies(double t) {
  st_.states = st_.tree->states(t);
  int total_faces = 0;
  for (const BodyRuntime& rt : st_.bodies) total_faces += rt.mesh.num_faces();
  st_.vertices.resize(st_.total_vertices, 3);
  st_.faces.resize(total_faces, 4);
  for (std::size_t b = 0; b < st_.bodies.size(); ++b) {
    const BodyRuntime& rt = st_.bodies[b];
    const Pose& pose = st_.states[b].pose;
    for (int v = 0; v < rt.mesh.num_vertices(); ++v)
      st_.vertices.row(rt.vertex_offset + v) = pose.apply(rt.mesh.vertices.row(v).transpose()).transpose();
    for (int f = 0; f < rt.mesh.num_faces(); ++f)
      for (int c = 0; c < 4; ++c) {
        const int idx = rt.mesh.faces(f, c);
        st_.faces(rt.offset + f, c) = idx < 0 ? -1 : idx + rt.vertex_offset;
      }
  }
  st_.panels = kernels::make_panel_set(st_.vertices, st_.faces);
  // Kinematic velocity relative to the undisturbed fluid (paper eq. 3) and source strengths
  // (eq. 12): the normal velocity of the fluid at the surface, W.n, plus transpiration.
  st_.kinematic.resize(total_faces, 3);
  st_.sigma.resize(total_faces);
  for (std::size_t b = 0; b < st_.bodies.size(); ++b)
    for (int f = 0; f < st_.bodies[b].mesh.num_faces(); ++f) {
      const int i = st_.bodies[b].offset + f;
      const Eigen::Vector3d w = st_.states[b].point_velocity(st_.panels.centroid.row(i).transpose()) - spec_.freestream;
      st_.kinematic.row(i) = w.transpose();
      st_.sigma(i) = w.dot(st_.panels.normal.row(i).transpose()) + st_.bodies[b].spec.transpiration;
      speed_scale_ = std::max(speed_scale_, w.norm());
    }
  for (std::size_t b = 0; b < st_.bodies.size(); ++b)
    add_rotor_downwash(st_.bodies[b].spec.downwash, st_.states[b], spec_.freestream, st_.panels, st_.bodies[b].offset,
                       st_.bodies[b].mesh.num_faces(), st_.kinematic, st_.sigma);
}

/// Trailing-edge node positions, the bisector direction and the kinematic velocity of each
/// node, for one sheet, at the current body placement.
struct TrailingEdgeNow {
  Eigen::MatrixX3d position, bisector, velocity;
};

TrailingEdgeNow trailing_edge_now(const WakeSheet& w, const Simulation::State& st, const SimulationInput& spec) {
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
    te.velocity.row(n) = (fs.point_velocity(p) - spec.freestream).transpose();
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
void orient_segments(WakeSheet& w, const Simulation::State& st) {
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

void Stepper::shed_new_row(double dt) {
  for (WakeSheet& w : st_.wakes) {
    const TrailingEdgeNow te = trailing_edge_now(w, st_, spec_);
    Eigen::MatrixX3d fresh(w.num_nodes(), 3);
    for (int n = 0; n < w.num_nodes(); ++n) {
      const double travel = te.velocity.row(n).norm() * dt;
      fresh.row(n) = te.position.row(n) + spec_.wake.shed_fraction * travel * te.bisector.row(n);
    }
    const bool first = w.rows.empty();
    if (first) {
      w.rows = {te.position, fresh};
      w.mu = {Eigen::VectorXd::Zero(w.num_segments())};
      orient_segments(w, st_);
    } else {
      w.rows[0] = te.position;
      w.rows.insert(w.rows.begin() + 1, fresh);
      w.mu.insert(w.mu.begin(), Eigen::VectorXd::Zero(w.num_segments()));
    }
  }
}

void Stepper::build_steady_wake(bool unsteady_start) {
  for (WakeSheet& w : st_.wakes) {
    const TrailingEdgeNow te = trailing_edge_now(w, st_, spec_);
    const BodyRuntime& rt = st_.bodies[static_cast<std::size_t>(w.body)];
    const double length = spec_.solver.steady_wake_length * rt.spec.reference.span;
    w.rows.assign(1, te.position);
    // Straight along the relative wind at each node (the steady, force-free wake of a
    // translating body; Katz & Plotkin §12.3).
    Eigen::MatrixX3d downstream(w.num_nodes(), 3);
    for (int n = 0; n < w.num_nodes(); ++n) {
      const Eigen::Vector3d v = te.velocity.row(n).transpose();
      downstream.row(n) =
          v.norm() > 0.0
              ? Eigen::RowVector3d(-v.normalized().transpose())
              : Eigen::RowVector3d(st_.states[static_cast<std::size_t>(w.body)].pose.rotation.col(0).transpose());
    }
    if (unsteady_start) {
      // As if the body had flown steadily: a newest row along the bisector, then rows one
      // step's travel apart, then one long row to steady_wake_length (paper's flyby start).
      const double dt = spec_.time.dt;
      Eigen::MatrixX3d row(w.num_nodes(), 3);
      for (int n = 0; n < w.num_nodes(); ++n)
        row.row(n) =
            te.position.row(n) + spec_.wake.shed_fraction * te.velocity.row(n).norm() * dt * te.bisector.row(n);
      w.rows.push_back(row);
      for (int r = 1; r < spec_.time.start_rows; ++r) {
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
    orient_segments(w, st_);
  }
}

/// Relative-configuration key: body poses relative to body 0 and, when given, points in
/// body 0's frame. Equal keys mean equal influence matrices.
std::vector<double> configuration_key(const Simulation::State& st, const std::vector<Eigen::Vector3d>* points) {
  std::vector<double> key;
  const Pose inv0 = st.states.front().pose.inverse();
  for (const FrameState& s : st.states) {
    const Pose rel = inv0.compose(s.pose);
    for (int i = 0; i < 9; ++i) key.push_back(rel.rotation(i));
    for (int i = 0; i < 3; ++i) key.push_back(rel.translation(i));
  }
  if (points)
    for (const Eigen::Vector3d& p : *points) {
      const Eigen::Vector3d q = inv0.apply(p);
      key.insert(key.end(), {q.x(), q.y(), q.z()});
    }
  return key;
}

bool same_key(const std::vector<double>& a, const std::vector<double>& b, double tolerance) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > tolerance) return false;
  return true;
}

void Stepper::solve(int fold_rows) {
  Clock::time_point t0 = Clock::now();
  // Tolerance of the rigid-configuration test: round-off of coordinates far from the origin.
  double scale = 1.0;
  for (const BodyRuntime& rt : st_.bodies) scale = std::max(scale, rt.spec.reference.span);
  const double key_tolerance = 1e-11 * scale;

  // Body-on-body influence (eq. 13: C_k, B_k), unchanged while the bodies move rigidly together.
  const std::vector<double> body_key = configuration_key(st_, nullptr);
  const bool rebuild = spec_.solver.linear_solver == SolverOptions::Linear::Rebuild;
  if (rebuild || !st_.have_body || !same_key(body_key, st_.body_key, key_tolerance)) {
    kernels::potential_influence(st_.panels, st_.panels.centroid, true, body_kernel_, st_.c_body, &st_.b_body);
    st_.body_key = body_key;
    st_.have_body = true;
    st_.have_lu = false;
  }
  // Wake rows tied to the Kutta condition are folded into the trailing-edge columns.
  std::vector<Eigen::Vector3d> fv;
  std::vector<Eigen::Vector4i> ff;
  std::vector<double> fmu;
  std::vector<int> fseg, fsheet;
  for (std::size_t k = 0; k < st_.wakes.size(); ++k) {
    const std::size_t before = ff.size();
    append_wake_panels(st_.wakes[k], 0, std::min(fold_rows, st_.wakes[k].num_panel_rows()), fv, ff, fmu, &fseg);
    fsheet.insert(fsheet.end(), ff.size() - before, static_cast<int>(k));
  }
  const std::vector<double> fold_key = configuration_key(st_, &fv);
  if (!st_.have_lu || !same_key(fold_key, st_.fold_key, key_tolerance)) {
    Eigen::MatrixXd a = st_.c_body;
    if (!ff.empty()) {
      const kernels::PanelSet fold = panel_set_of(fv, ff);
      Eigen::MatrixXd cw;
      kernels::potential_influence(fold, st_.panels.centroid, false, wake_kernel_, cw, nullptr);
      for (std::size_t f = 0; f < ff.size(); ++f) {
        const WakeSheet& w = st_.wakes[static_cast<std::size_t>(fsheet[f])];
        a.col(w.upper[static_cast<std::size_t>(fseg[f])]) += cw.col(static_cast<Eigen::Index>(f));
        a.col(w.lower[static_cast<std::size_t>(fseg[f])]) -= cw.col(static_cast<Eigen::Index>(f));
      }
    }
    summary_.phase_seconds["assembly"] += seconds_since(t0);
    t0 = Clock::now();
    // The first factorisation (and every one with linear_solver: dense) is a dense LU; later
    // matrices are solved by GMRES on the old body blocks (see SolverOptions::Linear).
    const bool iterative = st_.factorisations > 0 && spec_.solver.linear_solver == SolverOptions::Linear::Auto;
    if (!iterative) {
      st_.lu.compute(a);
      ++st_.factorisations;
    }
    st_.lu_current = !iterative;
    st_.a = std::move(a);
    if (!iterative) factorise_blocks();
    st_.fold_key = fold_key;
    st_.have_lu = true;
    summary_.phase_seconds["factorisation"] += seconds_since(t0);
    t0 = Clock::now();
  }
  summary_.phase_seconds["assembly"] += seconds_since(t0);

  // Older wake rows with frozen strengths (eq. 13: C_l mu_l) go to the right-hand side: in
  // velocity form (default) as part of the onset flow, in the paper's potential form as C_l mu_l.
  t0 = Clock::now();
  st_.frozen_velocity = Eigen::MatrixX3d::Zero(st_.panels.size(), 3);
  st_.frozen_rate = Eigen::VectorXd::Zero(st_.panels.size());
  const bool velocity_form = spec_.wake.body_influence == WakeOptions::BodyInfluence::Velocity;
  const Eigen::VectorXd own = velocity_form ? frozen_wake_on_body(fold_rows, spec_.time.dt) : Eigen::VectorXd();
  Eigen::VectorXd rhs = -(st_.b_body * st_.sigma);
  if (velocity_form) rhs += own;
  if (!velocity_form) {
    std::vector<Eigen::Vector3d> bv;
    std::vector<Eigen::Vector4i> bf;
    std::vector<double> bmu;
    for (const WakeSheet& w : st_.wakes)
      if (fold_rows < w.num_panel_rows()) append_wake_panels(w, fold_rows, w.num_panel_rows(), bv, bf, bmu, nullptr);
    rhs -= summed_potential(bv, bf, bmu, st_.panels.centroid);
  }
  summary_.phase_seconds["wake_influence"] += seconds_since(t0);

  t0 = Clock::now();
  st_.mu = st_.lu_current ? Eigen::VectorXd(st_.lu.solve(rhs)) : iterative_solve(rhs);
  // Relative residual of the dense solve (round-off, ~1e-15; larger means an ill-posed system).
  const double residual = (st_.a * st_.mu - rhs).norm() / std::max(rhs.norm(), 1e-300);
  double& worst = summary_.diagnostics[std::string(diagnostics::kResidual)];
  worst = std::max(worst, residual);
  summary_.phase_seconds["solve"] += seconds_since(t0);
  if (!(residual <= kMaxRelativeResidual)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "linear-solve relative residual %.3g exceeds %.0e (a singular system: overlapping "
                  "or inside-out panels?)",
                  residual, kMaxRelativeResidual);
    fail(buf);
    return;
  }
  if (!st_.mu.allFinite()) {
    fail("non-finite doublet strengths from the linear solve");
    return;
  }
  // Kutta condition (paper, after eq. 13): the newest rows take mu_upper - mu_lower.
  for (WakeSheet& w : st_.wakes)
    for (int r = 0; r < std::min(fold_rows, w.num_panel_rows()); ++r)
      for (int s = 0; s < w.num_segments(); ++s)
        w.mu[static_cast<std::size_t>(r)](s) =
            st_.mu(w.upper[static_cast<std::size_t>(s)]) - st_.mu(w.lower[static_cast<std::size_t>(s)]);
}

void Stepper::pressures_and_loads(StepResult& out, double dt) {
  const Clock::time_point t0 = Clock::now();
  const int n = st_.panels.size();
  Eigen::MatrixX3d relative(n, 3);
  Eigen::VectorXd cp(n), q_ref(n);
  for (std::size_t b = 0; b < st_.bodies.size(); ++b) {
    const BodyRuntime& rt = st_.bodies[b];
    const FrameState& fs = st_.states[b];
    const int nb = rt.mesh.num_faces();
    const Eigen::MatrixX3d grad = surface_gradient(rt.stencil, st_.panels, rt.offset, st_.mu.segment(rt.offset, nb));
    const Eigen::Vector3d w_origin = fs.velocity - spec_.freestream;
    double max_local = 0.0;
    for (int f = 0; f < nb; ++f) max_local = std::max(max_local, st_.kinematic.row(rt.offset + f).norm());
    // Coefficient velocity: the given one, else the body's speed through the fluid, else
    // (a hovering rotor) its fastest panel.
    const double v_body = rt.spec.reference.velocity > 0.0                     ? rt.spec.reference.velocity
                          : w_origin.norm() > 1e-12 * std::max(1.0, max_local) ? w_origin.norm()
                                                                               : max_local;
    const double q_body = 0.5 * rt.spec.reference.density * v_body * v_body;
    for (int f = 0; f < nb; ++f) {
      const int i = rt.offset + f;
      const Eigen::Vector3d w = st_.kinematic.row(i).transpose();
      // Perturbation velocity: tangential from the doublet gradient, normal from the source
      // (Katz & Plotkin §12.2); relative to the moving surface it is v - W.
      // Frozen wake rows in velocity form add their induced velocity (the part of the onset flow
      // that mu does not carry); sigma already holds its normal component.
      const Eigen::Vector3d v = grad.row(f).transpose() + st_.sigma(i) * st_.panels.normal.row(i).transpose() +
                                st_.frozen_velocity.row(i).transpose();
      const Eigen::Vector3d rel = v - w;
      relative.row(i) = rel.transpose();
      double v_ref = v_body;
      if (rt.spec.reference.velocity_mode == ReferenceValues::VrefMode::Local && w.norm() > 0.0) v_ref = w.norm();
      // Unsteady Bernoulli (paper eq. 15) with dPhi/dt taken following the panel (body frame):
      //   Cp = (|W|^2 - |v - W|^2) / v_ref^2 - 2 (dmu/dt) / v_ref^2,
      // which is eq. 15 when v_ref is the local kinematic speed (eq. 16).
      // The perturbation potential on the surface is mu plus, in velocity form, the frozen rows'
      // potential, whose rate frozen_wake_on_body() computed.
      const double dmu_dt = (st_.have_prev && dt > 0.0 ? (st_.mu(i) - st_.mu_prev(i)) / dt
                             : dt > 0.0                ? st_.mu(i) / dt
                                                       : 0.0) +
                            (dt > 0.0 ? st_.frozen_rate(i) + st_.drop_rate(i) : 0.0);
      cp(i) = v_ref > 0.0 ? (w.squaredNorm() - rel.squaredNorm() - 2.0 * dmu_dt) / (v_ref * v_ref) : 0.0;
      q_ref(i) = 0.5 * rt.spec.reference.density * v_ref * v_ref;
    }
    const Eigen::Vector3d mp = fs.pose.apply(rt.spec.reference.moment_point);
    const WindAxes axes = w_origin.norm() > 0.0
                              ? wind_axes(fs.pose.rotation, -w_origin)
                              : WindAxes{fs.pose.rotation.col(0), fs.pose.rotation.col(1), fs.pose.rotation.col(2)};
    auto resultant_of = [&](const std::vector<int>& sel, const Eigen::Vector3d& about) {
      const Eigen::Index k = static_cast<Eigen::Index>(sel.size());
      Eigen::VectorXd cps(k), qs(k), as(k);
      Eigen::MatrixX3d ns(k, 3), cs(k, 3);
      for (Eigen::Index j = 0; j < k; ++j) {
        const int i = sel[static_cast<std::size_t>(j)];
        cps(j) = cp(i);
        qs(j) = q_ref(i);
        as(j) = st_.panels.area(i);
        ns.row(j) = st_.panels.normal.row(i);
        cs.row(j) = st_.panels.centroid.row(i);
      }
      return integrate_pressure(cps, qs, as, ns, cs, about);
    };
    auto select = [&](int component) {
      std::vector<int> sel;
      for (int f = 0; f < nb; ++f)
        if (component < 0 || rt.mesh.component(f) == component) sel.push_back(rt.offset + f);
      return sel;
    };
    const Resultant total = resultant_of(select(-1), mp);
    const std::vector<double> c = load_coefficients(total, fs.pose.rotation, axes, q_body, rt.spec.reference);
    out.loads.insert(out.loads.end(), c.begin(), c.end());
    if (rt.spec.motion.rotation_rate_deg_s != 0.0) {
      // Rotor coefficients (paper nomenclature): C_T = T / (rho pi Omega^2 R^4), C_Q likewise
      // with R^5, thrust along the spin axis, torque the moment opposing the spin about the hub.
      const double omega = std::abs(rt.spec.motion.rotation_rate_deg_s) * std::numbers::pi / 180.0;
      const double radius = 0.5 * rt.spec.reference.span;
      const Eigen::Vector3d axis = fs.pose.rotation * rt.spec.motion.rotation_axis.normalized();
      const Resultant hub = resultant_of(select(-1), fs.pose.apply(rt.spec.motion.rotation_point));
      const double sense = rt.spec.motion.rotation_rate_deg_s > 0.0 ? 1.0 : -1.0;
      const double rho = rt.spec.reference.density;
      const double denom = rho * std::numbers::pi * omega * omega * std::pow(radius, 4);
      out.loads.push_back(total.force.dot(axis) / denom);
      out.loads.push_back(-sense * hub.moment.dot(axis) / (denom * radius));
    }
    if (rt.mesh.component_names.size() > 1)
      for (int comp = 0; comp < static_cast<int>(rt.mesh.component_names.size()); ++comp) {
        const std::vector<double> part =
            load_coefficients(resultant_of(select(comp), mp), fs.pose.rotation, axes, q_body, rt.spec.reference);
        out.loads.insert(out.loads.end(), part.begin(), part.end());
      }

    // Section loads per spanwise strip.
    if (spec_.section_loads)
      for (std::size_t s = 0; s < rt.strips.size(); ++s) {
        const Strip& strip = rt.strips[s];
        if (strip.segment < 0 || strip.panels.empty()) continue;
        const geometry::TrailingEdgeSegment& te = rt.mesh.trailing_edges[static_cast<std::size_t>(strip.segment)];
        const Eigen::Vector3d te0 = rt.mesh.vertices.row(te.v0).transpose(),
                              te1 = rt.mesh.vertices.row(te.v1).transpose();
        const Eigen::Vector3d te_mid = 0.5 * (te0 + te1);
        const Eigen::Vector3d edge = te1 - te0;
        const double width = edge.norm();
        if (width <= 0.0) continue;
        const Eigen::Vector3d along = edge / width;
        // The leading edge is the strip's point farthest from the trailing edge in the plane
        // normal to it, so the chord is measured across the strip, not along a diagonal.
        Eigen::Vector3d to_le = Eigen::Vector3d::Zero();
        for (int f : strip.panels)
          for (int k = 0; k < 4; ++k) {
            const int v = rt.mesh.faces(f, k);
            if (v < 0) continue;
            Eigen::Vector3d d = rt.mesh.vertices.row(v).transpose() - te_mid;
            d -= d.dot(along) * along;
            if (d.norm() > to_le.norm()) to_le = d;
          }
        const Eigen::Vector3d le = te_mid + to_le;
        const Eigen::Vector3d chord_vec = -to_le;
        const double chord = chord_vec.norm();
        if (chord <= 0.0) continue;
        std::vector<int> sel;
        for (int f : strip.panels) sel.push_back(rt.offset + f);
        const Eigen::Vector3d quarter = fs.pose.apply(le + 0.25 * chord_vec);
        const Resultant r = resultant_of(sel, quarter);
        const double qc = q_body * chord * width;
        snapshot::SectionRow sl;
        sl.body = rt.spec.name;
        sl.strip = static_cast<int>(s);
        sl.y = te_mid.y();
        sl.chord = chord;
        sl.cl = r.force.dot(axes.lift) / qc;
        sl.cd = r.force.dot(axes.drag) / qc;
        sl.cm = r.moment.dot(fs.pose.rotation.col(1)) / (qc * chord);
        out.sections.push_back(sl);
      }

    // Trefftz-plane induced drag of the body's wake, as if it trailed straight behind the
    // trailing edge (exact for the steady solve; a quasi-steady estimate when unsteady).
    if (q_body > 0.0)
      for (const WakeSheet& w : st_.wakes) {
        if (w.body != static_cast<int>(b) || w.mu.empty()) continue;
        std::vector<WakeTrace> traces;
        for (int s = 0; s < w.num_segments(); ++s) {
          WakeTrace tr;
          tr.a = w.rows[0].row(w.segment_nodes[static_cast<std::size_t>(s)][0]).transpose();
          tr.b = w.rows[0].row(w.segment_nodes[static_cast<std::size_t>(s)][1]).transpose();
          const Eigen::Vector3d side = st_.panels.normal.row(w.upper[static_cast<std::size_t>(s)]).transpose() -
                                       st_.panels.normal.row(w.lower[static_cast<std::size_t>(s)]).transpose();
          tr.normal = side.normalized();
          tr.mu = w.mu[0](s);
          traces.push_back(tr);
        }
        summary_.diagnostics[diagnostics::trefftz_key(rt.spec.name)] =
            trefftz_induced_drag(traces, axes.drag, rt.spec.reference.density) / (q_body * rt.spec.reference.area);
      }
  }
  for (int p : st_.probe_panel) out.probes.push_back(cp(p));
  out.snapshot.cp = cp;
  out.snapshot.velocity = relative;
  summary_.phase_seconds["pressure"] += seconds_since(t0);
}

void Stepper::factorise_blocks() {
  st_.block_lu.clear();
  // One body: its block is the whole matrix, whose LU is already current.
  if (st_.bodies.size() == 1 && st_.lu_current) {
    st_.block_lu.push_back(st_.lu);
    return;
  }
  for (const BodyRuntime& rt : st_.bodies) {
    const int nb = rt.mesh.num_faces();
    st_.block_lu.emplace_back(st_.a.block(rt.offset, rt.offset, nb, nb));
  }
}

Eigen::VectorXd Stepper::iterative_solve(const Eigen::VectorXd& rhs) {
  std::vector<int> offsets;
  for (const BodyRuntime& rt : st_.bodies) offsets.push_back(rt.offset);
  offsets.push_back(st_.panels.size());
  const Eigen::VectorXd guess = st_.mu.size() == rhs.size() ? st_.mu : Eigen::VectorXd::Zero(rhs.size());
  Eigen::VectorXd x;
  for (int attempt = 0; attempt < 2; ++attempt) {
    Eigen::GMRES<Eigen::MatrixXd, BodyBlockPreconditioner> gmres;
    gmres.preconditioner().set(&offsets, &st_.block_lu);
    gmres.setTolerance(kGmresTolerance);
    gmres.set_restart(kGmresRefreshIterations * 2);
    gmres.setMaxIterations(kGmresRefreshIterations * 4);
    gmres.compute(st_.a);
    x = gmres.solveWithGuess(rhs, guess);
    const int iterations = static_cast<int>(gmres.iterations());
    summary_.diagnostics[std::string(diagnostics::kGmresIterations)] += iterations;
    double& most = summary_.diagnostics[std::string(diagnostics::kGmresMaxIterations)];
    most = std::max(most, static_cast<double>(iterations));
    if (gmres.info() == Eigen::Success && iterations <= kGmresRefreshIterations) break;
    // Slow or failed: the blocks have drifted from the matrix; refactorise and try again.
    const Clock::time_point t0 = Clock::now();
    factorise_blocks();
    ++st_.factorisations;
    summary_.phase_seconds["factorisation"] += seconds_since(t0);
    if (gmres.info() == Eigen::Success) break;
  }
  return x;
}

void Stepper::coarsen_wakes(int k, double dt) {
  const int n = st_.panels.size();
  st_.drop_rate = Eigen::VectorXd::Zero(n);
  const int merge = spec_.wake.merge_after;
  const int keep = spec_.wake.max_rows;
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
    std::vector<Pose> to_body(st_.bodies.size());
    std::vector<double> margin(st_.bodies.size(), 0.0);
    for (std::size_t b = 0; b < st_.bodies.size(); ++b) {
      const BodyRuntime& rt = st_.bodies[b];
      to_body[b] = st_.states[b].pose.inverse();
      const int nf = static_cast<int>(rt.mesh.faces.rows());
      if (nf > 0) margin[b] = kMergeClearance * std::sqrt(st_.panels.area.segment(rt.offset, nf).maxCoeff());
    }
    auto near_a_body = [&](const Eigen::Vector3d& x) {
      for (std::size_t b = 0; b < st_.bodies.size(); ++b) {
        const BodyRuntime& rt = st_.bodies[b];
        if (!rt.locator || rt.locator->empty()) continue;
        const Eigen::Vector3d p = to_body[b].apply(x);
        if ((p.array() < rt.box_lo.array() - margin[b]).any() || (p.array() > rt.box_hi.array() + margin[b]).any())
          continue;
        const surface::SurfaceLocator::Nearest near = rt.locator->nearest(p);
        if (near.distance < kMergeClearance * std::sqrt(st_.panels.area(rt.offset + near.face))) return true;
      }
      return false;
    };
    long long kept = 0;
    for (std::size_t s = 0; s < st_.wakes.size(); ++s) {
      WakeSheet& w = st_.wakes[s];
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
      Eigen::MatrixX3d& u = st_.wake_velocity[s];
      const Eigen::Index nodes = w.num_nodes();
      const Eigen::Index drop = (static_cast<Eigen::Index>(merge) - 1) * nodes;
      if (drop + nodes <= u.rows()) {
        Eigen::MatrixX3d shorter(u.rows() - nodes, 3);
        shorter << u.topRows(drop), u.bottomRows(u.rows() - drop - nodes);
        u = std::move(shorter);
      }
      record(w, merge, merge + 1, -1.0);
    }
    summary_.diagnostics[std::string(diagnostics::kMergesSkippedNearBodies)] += static_cast<double>(kept);
  }
  if (keep > 0) {
    for (WakeSheet& w : st_.wakes) {
      if (w.num_panel_rows() <= keep) continue;
      record(w, keep, w.num_panel_rows(), 1.0);
      w.rows.resize(static_cast<std::size_t>(keep) + 1);
      w.mu.resize(static_cast<std::size_t>(keep));
    }
  }
  if (df.empty() || dt <= 0.0) return;
  // Where mu carried the changed rows' potential (their own component; every body in the
  // potential form), mu now jumps by minus the change: put it back into dPhi/dt.
  const bool all = spec_.wake.body_influence == WakeOptions::BodyInfluence::Potential;
  // Rows older than own_potential_rows act in velocity form on their own component too: their
  // potential is in no mu, and changing them leaves no jump (merge_after > own_potential_rows).
  const int own = spec_.wake.own_potential_rows;
  if (!all && own > 0 && (keep == 0 || keep >= own)) return;
  Eigen::MatrixXd c;
  kernels::potential_influence(panel_set_of(dv, df), st_.panels.centroid, false, wake_kernel_, c, nullptr);
  for (int i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < c.cols(); ++j)
      if (all || group[static_cast<std::size_t>(j)] == st_.panel_group(i))
        st_.drop_rate(i) += c(i, j) * dmu[static_cast<std::size_t>(j)] / dt;
}

void Stepper::keep_wake_outside_bodies() {
  // A wake point that the explicit Euler step carried into a body (a rotor wake reaching the
  // fuselage, a sheet meeting a wing) is put back just outside: on the nearest surface point,
  // lifted along its outward normal by kKeepOutFraction of that panel's size (docs/theory.md,
  // "Wakes near bodies"). Free rows only; row 0 is the trailing edge itself.
  constexpr double kKeepOutFraction = 0.25;
  long long moved = 0;
  for (std::size_t b = 0; b < st_.bodies.size(); ++b) {
    const BodyRuntime& rt = st_.bodies[b];
    if (!rt.locator || rt.locator->empty()) continue;
    const Pose& pose = st_.states[b].pose;
    const Pose inv = pose.inverse();
    for (WakeSheet& w : st_.wakes) {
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
          const double size = std::sqrt(st_.panels.area(rt.offset + f));
          row.row(k) = pose.apply(near.point + kKeepOutFraction * size * near.normal).transpose();
          ++moved;
        }
      }
    }
  }
  summary_.diagnostics[std::string(diagnostics::kPointsKeptOutside)] += static_cast<double>(moved);
}

Eigen::VectorXd Stepper::frozen_wake_on_body(int fold_rows, double dt) {
  const int n = st_.panels.size();
  // A sheet acts on the component that shed it in the paper's potential form (its own wake
  // never sweeps over it, and there the potential form is the more accurate one, next to the
  // vortex line at the first frozen row) and on every other component or body in velocity form
  // (docs/theory.md, "Wakes near bodies"). Groups: global component ids.
  const Eigen::VectorXi& point_group = st_.panel_group;
  // Collocation points: their velocity (world frame) and the near-panel core: a vortex line
  // closer than about a panel size to a collocation point is smoothed over that size, since
  // one point stands for the whole panel.
  // The panels' own velocity (not W + U: the rotor-downwash option folds an onset velocity into W).
  Eigen::MatrixX3d point_velocity(n, 3);
  for (std::size_t b = 0; b < st_.bodies.size(); ++b)
    for (int f = 0; f < st_.bodies[b].mesh.num_faces(); ++f) {
      const int i = st_.bodies[b].offset + f;
      point_velocity.row(i) = st_.states[b].point_velocity(st_.panels.centroid.row(i).transpose()).transpose();
    }
  Eigen::VectorXd core(n);
  for (int i = 0; i < n; ++i) core(i) = spec_.wake.near_core_factor * std::sqrt(st_.panels.area(i));

  std::vector<Eigen::Vector3d> nv, mv;  // newly frozen / moving rows: vertices
  std::vector<Eigen::Vector4i> nf, mf;
  std::vector<double> nmu, mmu;
  std::vector<int> nseg, mseg, ngroup, mgroup;
  std::vector<Eigen::Vector3d> mvel;        // velocity of each moving-row vertex
  std::vector<Eigen::Vector4i> aged_faces;  // moving-row panels (into mv) that reached own_potential_rows
  std::vector<double> aged_mu;
  std::vector<int> aged_owner;
  auto aged_group = [](int g) { return -2 - g; };
  for (std::size_t k = 0; k < st_.wakes.size(); ++k) {
    const WakeSheet& w = st_.wakes[k];
    const int rows = w.num_panel_rows();
    if (fold_rows >= rows) continue;
    // Rows frozen at the previous step as well have moved with last step's velocities; rows
    // folded then (index shifted by the row shed since) are new rings of the frozen part.
    const int first_moving = st_.prev_fold_rows >= rows ? rows : std::max(fold_rows, st_.prev_fold_rows + 1);
    nseg.clear();
    append_wake_panels(w, fold_rows, first_moving, nv, nf, nmu, &nseg);
    for (int s : nseg) ngroup.push_back(w.component[static_cast<std::size_t>(s)]);
    if (first_moving < rows) {
      mseg.clear();
      const std::size_t face0 = mf.size();
      append_wake_panels(w, first_moving, rows, mv, mf, mmu, &mseg);
      // Rows older than wake.own_potential_rows act on their own component in velocity form too
      // (an aged group matches no collocation point); the row that just reached that age leaves
      // the own component's mu, so its potential enters dPhi/dt there (aged_faces).
      const int aged_from = spec_.wake.own_potential_rows;
      for (std::size_t p = 0; p < mseg.size(); ++p) {
        const int g = w.component[static_cast<std::size_t>(mseg[p])];
        const int row = first_moving + static_cast<int>(p) / w.num_segments();
        if (aged_from > 0 && row >= aged_from) {
          mgroup.push_back(aged_group(g));
          if (row == aged_from) {
            aged_faces.push_back(mf[face0 + p]);
            aged_mu.push_back(mmu[face0 + p]);
            aged_owner.push_back(g);
          }
        } else {
          mgroup.push_back(g);
        }
      }
      const Eigen::MatrixX3d& u = st_.wake_velocity[k];
      for (int r = first_moving; r <= rows; ++r)
        for (int node = 0; node < w.num_nodes(); ++node) {
          const Eigen::Index at = static_cast<Eigen::Index>(r - 2) * w.num_nodes() + node;
          mvel.push_back(r >= 2 && at < u.rows() ? Eigen::Vector3d(u.row(at).transpose()) : Eigen::Vector3d::Zero());
        }
    }
  }
  const Eigen::MatrixX3d& points = st_.panels.centroid;
  Eigen::VectorXd own = Eigen::VectorXd::Zero(n);  // potential-form right-hand side, own component
  // Potential form on the own component: rhs -= C mu over the panels of that component, one sum
  // per component (treecode or direct, summed_potential): target(i) += sign * phi(i) / divide_by
  // on the component's points. With `rate`, the other components' points get +C mu (a newly
  // frozen row's potential leaving mu).
  auto own_potential = [&](const std::vector<Eigen::Vector3d>& verts, const std::vector<Eigen::Vector4i>& faces,
                           const std::vector<double>& mu, const std::vector<int>& group, Eigen::VectorXd& target,
                           double sign, double divide_by, Eigen::VectorXd* rate) {
    std::vector<int> groups = group;
    std::sort(groups.begin(), groups.end());
    groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
    for (const int g : groups) {
      if (g < 0 && !rate) continue;  // an aged group (own_potential_rows) acts in velocity form only
      std::vector<Eigen::Vector4i> gf;
      std::vector<double> gmu;
      for (std::size_t j = 0; j < faces.size(); ++j)
        if (group[j] == g) {
          gf.push_back(faces[j]);
          gmu.push_back(mu[j]);
        }
      std::vector<Eigen::Index> at;
      for (int i = 0; i < n; ++i)
        if (rate || point_group(i) == g) at.push_back(i);
      Eigen::MatrixX3d p(static_cast<Eigen::Index>(at.size()), 3);
      for (std::size_t k = 0; k < at.size(); ++k) p.row(static_cast<Eigen::Index>(k)) = points.row(at[k]);
      const Eigen::VectorXd phi = summed_potential(verts, gf, gmu, p);
      for (std::size_t k = 0; k < at.size(); ++k) {
        const Eigen::Index i = at[k];
        if (point_group(i) == g) {
          target(i) += sign * phi(static_cast<Eigen::Index>(k)) / divide_by;
        } else {
          (*rate)(i) += phi(static_cast<Eigen::Index>(k));
        }
      }
    }
  };
  // Velocity form acts only between different components: skip it when there are none.
  const bool one_point_group = n == 0 || (point_group.array() == point_group(0)).all();
  auto other_groups = [&](const std::vector<int>& group) {
    if (!one_point_group) return true;
    for (const int g : group)
      if (g != point_group(0)) return true;
    return false;
  };
  auto group_of = [](const std::vector<int>& g) {
    return Eigen::Map<const Eigen::VectorXi>(g.data(), static_cast<Eigen::Index>(g.size())).eval();
  };
  if (!nf.empty()) {
    if (other_groups(ngroup)) {
      const kernels::PanelSet fresh = panel_set_of(nv, nf);
      const Eigen::Map<const Eigen::VectorXd> mu(nmu.data(), static_cast<Eigen::Index>(nmu.size()));
      const kernels::WakeOnPoints on = kernels::wake_on_points(fresh, mu, nullptr, points, point_velocity, core,
                                                               wake_kernel_, group_of(ngroup), point_group);
      st_.frozen_velocity += on.velocity;
      // Their potential moves out of mu (other components): its jump enters dPhi/dt.
      Eigen::VectorXd jump = Eigen::VectorXd::Zero(n);
      own_potential(nv, nf, nmu, ngroup, own, -1.0, 1.0, &jump);
      if (dt > 0.0) st_.frozen_rate += jump / dt;
    } else {
      own_potential(nv, nf, nmu, ngroup, own, -1.0, 1.0, nullptr);
    }
  }
  if (!mf.empty()) {
    if (other_groups(mgroup)) {
      const kernels::PanelSet moving = panel_set_of(mv, mf);
      Eigen::MatrixXd corner_velocity(static_cast<Eigen::Index>(mf.size()), 12);
      for (std::size_t f = 0; f < mf.size(); ++f)
        for (int c = 0; c < 4; ++c)
          corner_velocity.block<1, 3>(static_cast<Eigen::Index>(f), 3 * c) =
              mvel[static_cast<std::size_t>(mf[f](c))].transpose();
      const Eigen::Map<const Eigen::VectorXd> mu(mmu.data(), static_cast<Eigen::Index>(mmu.size()));
      const kernels::WakeOnPoints on = kernels::wake_on_points(moving, mu, &corner_velocity, points, point_velocity,
                                                               core, wake_kernel_, group_of(mgroup), point_group);
      st_.frozen_velocity += on.velocity;
      st_.frozen_rate += on.potential_rate;
    }
    own_potential(mv, mf, mmu, mgroup, own, -1.0, 1.0, nullptr);
    // The aged row's potential on its own component moves out of mu: +phi / dt in dPhi/dt.
    if (!aged_faces.empty() && dt > 0.0)
      own_potential(mv, aged_faces, aged_mu, aged_owner, st_.frozen_rate, 1.0, dt, nullptr);
  }
  // The frozen rows of other components are part of the onset flow: the sources carry their
  // normal velocity.
  for (int i = 0; i < n; ++i) st_.sigma(i) -= st_.frozen_velocity.row(i).dot(st_.panels.normal.row(i));
  return own;
}

void Stepper::wake_velocities() {
  const Clock::time_point t0 = Clock::now();
  st_.wake_velocity.assign(st_.wakes.size(), Eigen::MatrixX3d());
  // All free points (rows >= 1) of all sheets in one list.
  std::vector<Eigen::Index> start(st_.wakes.size() + 1, 0);
  for (std::size_t k = 0; k < st_.wakes.size(); ++k) {
    const WakeSheet& w = st_.wakes[k];
    start[k + 1] = start[k] + (static_cast<Eigen::Index>(w.rows.size()) - 1) * w.num_nodes();
  }
  Eigen::MatrixX3d points(start.back(), 3);
  for (std::size_t k = 0; k < st_.wakes.size(); ++k) {
    const WakeSheet& w = st_.wakes[k];
    for (std::size_t r = 1; r < w.rows.size(); ++r)
      points.block(start[k] + static_cast<Eigen::Index>(r - 1) * w.num_nodes(), 0, w.num_nodes(), 3) = w.rows[r];
  }
  Eigen::MatrixX3d v(points.rows(), 3);
  v.rowwise() = spec_.freestream.transpose();
  if (spec_.wake.rollup == WakeOptions::Rollup::Free && points.rows() > 0) {
    // Force-free rollup (paper eqs. 8, 14): velocity induced by every body (sources and
    // doublets) and every wake (doublets with the vortex core) at each wake point.
    v += summed_velocity(st_.panels, st_.mu, st_.sigma, points);
    std::vector<Eigen::Vector3d> wv;
    std::vector<Eigen::Vector4i> wf;
    std::vector<double> wmu;
    for (const WakeSheet& w : st_.wakes) append_wake_panels(w, 0, w.num_panel_rows(), wv, wf, wmu, nullptr);
    if (!wf.empty()) {
      const kernels::PanelSet wake = panel_set_of(wv, wf);
      v += summed_velocity(wake, Eigen::Map<const Eigen::VectorXd>(wmu.data(), static_cast<Eigen::Index>(wmu.size())),
                           Eigen::VectorXd(), points);
    }
  }
  const double limit = kRunawayFactor * std::max(speed_scale_, spec_.freestream.norm());
  for (std::size_t k = 0; k < st_.wakes.size(); ++k) {
    st_.wake_velocity[k] = v.middleRows(start[k], start[k + 1] - start[k]);
    const Eigen::Index rows = st_.wake_velocity[k].rows();
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double speed = st_.wake_velocity[k].row(i).norm();
      if (!std::isfinite(speed) || (limit > 0.0 && speed > limit)) {
        const BodyRuntime& rt = st_.bodies[static_cast<std::size_t>(st_.wakes[k].body)];
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "wake of body '%s': speed %.3g m/s at a wake point exceeds %.0f x the largest "
                      "kinematic speed (%.3g m/s); the rollup is unstable (enlarge wake.core_radius or reduce time.dt)",
                      rt.spec.name.c_str(), speed, kRunawayFactor, speed_scale_);
        fail(buf);
        break;
      }
    }
  }
  summary_.phase_seconds["rollup"] += seconds_since(t0);
}

snapshot::Snapshot Stepper::snapshot(int k, double t) const {
  snapshot::Snapshot snap;
  snap.step = k;
  snap.time = t;
  std::vector<Eigen::Vector3d> wv;
  std::vector<Eigen::Vector4i> wf;
  std::vector<double> wmu;
  std::vector<int> wbody, wcomp;
  for (const WakeSheet& w : st_.wakes) {
    std::vector<int> seg;
    append_wake_panels(w, 0, w.num_panel_rows(), wv, wf, wmu, &seg);
    for (int s : seg) {
      wbody.push_back(w.body);
      wcomp.push_back(w.component[static_cast<std::size_t>(s)]);
    }
  }
  const int n = st_.panels.size();
  const int nw = static_cast<int>(wf.size());
  const Eigen::Index nv = st_.vertices.rows();
  snap.vertices.resize(nv + static_cast<Eigen::Index>(wv.size()), 3);
  snap.vertices.topRows(nv) = st_.vertices;
  for (std::size_t i = 0; i < wv.size(); ++i) snap.vertices.row(nv + static_cast<Eigen::Index>(i)) = wv[i].transpose();
  snap.faces.resize(n + nw, 4);
  snap.faces.topRows(n) = st_.faces;
  for (int w = 0; w < nw; ++w)
    snap.faces.row(n + w) = (wf[static_cast<std::size_t>(w)].array() + static_cast<int>(nv)).transpose();
  snap.kind.resize(n + nw);
  snap.body_id.resize(n + nw);
  snap.component_id.resize(n + nw);
  snap.mu.resize(n + nw);
  snap.sigma = Eigen::VectorXd::Zero(n + nw);
  snap.cp = Eigen::VectorXd::Zero(n + nw);
  snap.velocity = Eigen::MatrixX3d::Zero(n + nw, 3);
  for (std::size_t b = 0; b < st_.bodies.size(); ++b) {
    const BodyRuntime& rt = st_.bodies[b];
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
  snap.sigma.head(n) = st_.sigma;
  for (int w = 0; w < nw; ++w) {
    snap.kind(n + w) = static_cast<int>(snapshot::PanelKind::Wake);
    snap.body_id(n + w) = wbody[static_cast<std::size_t>(w)];
    snap.component_id(n + w) = wcomp[static_cast<std::size_t>(w)];
    snap.mu(n + w) = wmu[static_cast<std::size_t>(w)];
  }
  return snap;
}

StepResult Stepper::step(int k) {
  const bool unsteady = spec_.time.unsteady;
  const double dt = unsteady ? spec_.time.dt : 0.0;
  const double t = unsteady ? k * dt : 0.0;
  const bool steady_solution = !unsteady || k == 0;
  Clock::time_point t0 = Clock::now();

  if (!steady_solution && k > 1 - (spec_.time.start == TimeSpec::Start::Steady ? 1 : 0)) {
    // Explicit Euler convection of the free wake points (eq. 14) with last step's velocities.
    for (std::size_t s = 0; s < st_.wakes.size(); ++s) {
      WakeSheet& w = st_.wakes[s];
      for (std::size_t r = 1; r < w.rows.size(); ++r)
        w.rows[r] +=
            dt * st_.wake_velocity[s].middleRows(static_cast<Eigen::Index>(r - 1) * w.num_nodes(), w.num_nodes());
    }
  }
  place_bodies(t);
  if (!steady_solution) keep_wake_outside_bodies();
  summary_.phase_seconds["geometry"] += seconds_since(t0);

  int fold_rows = 1;
  if (steady_solution) {
    build_steady_wake(unsteady);
    fold_rows = std::numeric_limits<int>::max();
  } else {
    shed_new_row(dt);
  }
  coarsen_wakes(k, dt);
  solve(fold_rows);
  st_.prev_fold_rows = fold_rows;

  StepResult out;
  if (!failed_) {
    pressures_and_loads(out, steady_solution ? 0.0 : dt);
    for (snapshot::SectionRow& row : out.sections) {
      row.step = k;
      row.time = t;
    }
    // Kelvin (eq. 9): the circulation shed into each wake strip (the sum of its spanwise
    // vortex lines, mu_0 - mu_1 + mu_1 - ... + mu_last) equals the bound circulation
    // mu_upper - mu_lower, so the total of body plus wake stays zero.
    double kelvin = 0.0;
    for (const WakeSheet& w : st_.wakes)
      for (int s = 0; s < w.num_segments(); ++s) {
        double shed = 0.0;
        for (int r = 0; r < w.num_panel_rows(); ++r) {
          const double next = r + 1 < w.num_panel_rows() ? w.mu[static_cast<std::size_t>(r + 1)](s) : 0.0;
          shed += w.mu[static_cast<std::size_t>(r)](s) - next;
        }
        const double bound =
            st_.mu(w.upper[static_cast<std::size_t>(s)]) - st_.mu(w.lower[static_cast<std::size_t>(s)]);
        kelvin = std::max(kelvin, std::abs(bound - shed) / std::max(1e-300, std::abs(bound) + std::abs(shed)));
      }
    summary_.diagnostics[std::string(diagnostics::kKelvinError)] =
        std::max(summary_.diagnostics[std::string(diagnostics::kKelvinError)], kelvin);
    if (unsteady) wake_velocities();
  }
  t0 = Clock::now();
  const snapshot::Snapshot snap = snapshot(k, t);
  out.snapshot.step = snap.step;
  Eigen::VectorXd cp = std::move(out.snapshot.cp);
  Eigen::MatrixX3d vel = std::move(out.snapshot.velocity);
  out.snapshot = snap;
  if (cp.size() > 0) {
    out.snapshot.cp.head(cp.size()) = cp;
    out.snapshot.velocity.topRows(vel.rows()) = vel;
  }
  st_.mu_prev = st_.mu;
  st_.have_prev = true;
  summary_.phase_seconds["snapshot"] += seconds_since(t0);
  return out;
}

void Stepper::restore(const snapshot::Snapshot& last) {
  auto bad = [&](const std::string& what) {
    throw InputError(InputProblem{"", 0, 0, "resume", "snapshot of step " + std::to_string(last.step) + " " + what});
  };
  int body_panels = 0;
  for (const BodyRuntime& rt : st_.bodies) body_panels += rt.mesh.num_faces();
  if (last.num_faces() < body_panels) bad("has fewer panels than the case's bodies");
  for (int i = 0; i < body_panels; ++i)
    if (last.kind(i) != static_cast<int>(snapshot::PanelKind::Body)) bad("does not start with the case's body panels");
  // Wake panels follow, sheet by sheet, row by row, segment by segment (append_wake_panels).
  int f = body_panels;
  for (WakeSheet& w : st_.wakes) {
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
  place_bodies(last.time);
  st_.mu = last.mu.head(body_panels);
  st_.mu_prev = st_.mu;
  st_.have_prev = true;
  st_.prev_fold_rows =
      last.step == 0 && spec_.time.start == TimeSpec::Start::Steady ? std::numeric_limits<int>::max() : 1;
  if (spec_.time.unsteady) wake_velocities();
}

}  // namespace

void Simulation::restore(const snapshot::Snapshot& last) {
  state_->resume = std::make_unique<snapshot::Snapshot>(last);
}

snapshot::RunSummary Simulation::run(const std::vector<StepObserver*>& observers) {
  const Clock::time_point t_start = Clock::now();
  snapshot::RunSummary summary;
  const int total = total_steps();
  for (StepObserver* o : observers) o->on_start(load_names_, total);
  Stepper stepper(spec_, *state_, summary);
  int first = !spec_.time.unsteady || spec_.time.start == TimeSpec::Start::Steady ? 0 : 1;
  if (state_->resume) {
    stepper.restore(*state_->resume);
    // Steps already done before the interruption count as completed.
    summary.steps_completed = state_->resume->step + 1 - first;
    first = state_->resume->step + 1;
    state_->resume.reset();
  }
  const int last = spec_.time.unsteady ? spec_.time.steps : 0;
  for (int k = first; k <= last; ++k) {
    StepResult result = stepper.step(k);
    if (stepper.failed() && result.loads.empty()) {
      summary.message = "step " + std::to_string(k) + ": " + summary.message;
      break;
    }
    const Clock::time_point t0 = Clock::now();
    for (StepObserver* o : observers) o->on_step(result);
    summary.phase_seconds["output"] += seconds_since(t0);
    ++summary.steps_completed;
    summary.wake_panels = result.snapshot.num_faces() - total_panels_;
    if (stepper.failed()) {
      summary.message = "step " + std::to_string(k) + ": " + summary.message;
      break;
    }
  }
  summary.body_panels = total_panels_;
  summary.diagnostics[std::string(diagnostics::kFactorisations)] = state_->factorisations;
  summary.wall_seconds = seconds_since(t_start);
  return summary;
}

}  // namespace upanel::solver
