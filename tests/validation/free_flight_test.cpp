// Free flight through the whole solver: bodies moved by their own loads (motion.free).
//  - No fluid load (density 0): a tumbling free wing's centre of gravity follows the exact
//    parabola, and its kinetic energy and angular momentum stay those of torque-free motion.
//  - Short period (cases/07_short_period): a wing + tail free in heave and pitch oscillates with
//    the frequency and damping its own steady derivatives predict.
//  - Trim: the flyby's small airplane released at its steady trim holds its lift and path.
//  - A sphere pushed by a constant force accelerates as T / (m + rho V / 2).
//  - Roll subsidence (cases/06_roll_subsidence): a wing free only in roll, released rolling,
//    decays as exp(-t / tau) with tau = I_xx / (-L_p), L_p the code's own roll damping from the
//    same wing rolling steadily at the release rate (roll_damping_test validates that against
//    lifting-line theory).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "solver/case_file/case_parser.hpp"
#include "solver/flight/rigid_body.hpp"
#include "solver/free_flight.hpp"
#include "solver/simulation.hpp"
#include "solver/trim.hpp"
#include "support/capture.hpp"

namespace upanel {
namespace {

constexpr double kPi = std::numbers::pi;

/// Keeps every step's flight rows.
struct FlightCapture : testing::Capture {
  std::vector<snapshot::FlightRow> rows;
  void on_step(const solver::StepResult& r) override {
    Capture::on_step(r);
    rows.insert(rows.end(), r.flight.begin(), r.flight.end());
  }
};

/// Relative error of tau against the prediction: the quasi-steady damping I dp/dt = L_p p
/// leaves out the wake's memory of the faster roll before and the apparent roll inertia of the
/// air (pi rho (c/2)^2 b^3 / 12 = 1.7 kg m^2 here, 2 % of I_xx); 5 % is the issue's bound.
/// Measured 2026-12-25: 0.81 %.
constexpr double kTauRelTol = 0.05;
/// The fit starts after the first 0.5 s (8 chords of travel), when the wake shed at the release
/// has moved away.
constexpr double kFitStart = 0.5;

TEST(FreeFlightRoll, SubsidenceTimeFromTheCodesOwnRollDamping) {
  const std::filesystem::path file =
      std::filesystem::path(UPANEL_SOURCE_DIR) / "cases" / "06_roll_subsidence" / "case.yaml";
  const case_file::CaseFile free_case = case_file::load_case(file.string());
  const solver::BodySpec& wing = free_case.input.bodies.front();
  const double p0 = wing.free.rates.x();
  const double ixx = wing.free.inertia(0, 0);

  // L_p: the same wing and time step, rolling steadily at p0 about the same axis (prescribed).
  solver::SimulationInput steady_roll = free_case.input;
  solver::BodySpec& rolling = steady_roll.bodies.front();
  rolling.free.enabled = false;
  rolling.motion.rotation_rate_deg_s = p0 * 180.0 / kPi;
  rolling.motion.rotation_axis = Eigen::Vector3d::UnitX();
  rolling.motion.rotation_point = wing.free.cg;
  steady_roll.time.steps = 60;
  double l_p = 0.0;
  {
    solver::Simulation sim(steady_roll);
    testing::Capture cap;
    const snapshot::RunSummary s = sim.run({&cap});
    ASSERT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
    const solver::ReferenceValues& ref = rolling.reference;
    const double q = 0.5 * ref.density * wing.motion.velocity.squaredNorm();
    // Croll = -M_x / (q S b/2), positive right wing down.
    const double moment = -cap.load("wing.Croll") * q * ref.area * ref.span / 2.0;
    l_p = moment / p0;
  }
  ASSERT_LT(l_p, 0.0) << "a roll must be damped";
  const double tau_predicted = ixx / -l_p;

  // Least-squares slope of ln p against t, and how far the held degrees of freedom moved.
  struct Fit {
    double tau = 0.0, held = 0.0;
    int n = 0;
  };
  const auto fit = [&](const std::vector<snapshot::FlightRow>& rows) {
    double st = 0.0, sl = 0.0, stt = 0.0, stl = 0.0;
    Fit f;
    for (const snapshot::FlightRow& r : rows) {
      f.held =
          std::max({f.held, std::abs(r.rates.y()), std::abs(r.rates.z()), (r.velocity - wing.motion.velocity).norm()});
      if (r.time < kFitStart) continue;
      EXPECT_GT(r.rates.x(), 0.0);
      const double l = std::log(r.rates.x());
      st += r.time;
      sl += l;
      stt += r.time * r.time;
      stl += r.time * l;
      ++f.n;
    }
    f.tau = -(f.n * stt - st * st) / (f.n * stl - st * sl);
    return f;
  };
  solver::Simulation sim(free_case.input);
  FlightCapture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  ASSERT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
  const Fit f = fit(cap.rows);
  ASSERT_GT(f.n, 50);
  const double tau = f.tau, held = f.held;
  const int n = f.n;
  const double err = std::abs(tau - tau_predicted) / tau_predicted;
  std::printf(
      "[measured] roll subsidence: L_p = %.3f N m s (steady roll at %.2f deg/s), I_xx = %g kg m^2, tau predicted "
      "%.4f s, measured %.4f s (fit of ln p over t >= %g s, %d steps), error %.2f %% (tolerance %.0f %%); held "
      "rates and velocity moved by at most %.1e\n",
      l_p, p0 * 180.0 / kPi, ixx, tau_predicted, tau, kFitStart, n, 100.0 * err, 100.0 * kTauRelTol, held);
  EXPECT_LE(err, kTauRelTol);
  // The explicit coupling's own error at lambda dt = -0.02 is what the corrector's change
  // estimates; sub-iterated to 1e-9, tau moves by less than the fit's resolution.
  double explicit_change = 0.0;
  for (const snapshot::FlightRow& r : cap.rows) explicit_change = std::max(explicit_change, r.change);
  solver::SimulationInput iterated = free_case.input;
  iterated.time.coupling.iterations = 5;
  iterated.time.coupling.tolerance = 1e-9;
  solver::Simulation sim_iterated(iterated);
  FlightCapture cap_iterated;
  const snapshot::RunSummary si = sim_iterated.run({&cap_iterated});
  ASSERT_EQ(si.status, snapshot::RunStatus::Completed) << si.message;
  const Fit fi = fit(cap_iterated.rows);
  int most = 0;
  for (const snapshot::FlightRow& r : cap_iterated.rows) most = std::max(most, r.solves);
  std::printf(
      "[measured] the explicit coupling's largest corrector change %.1e; sub-iterated to 1e-9: tau %.4f s "
      "(%.2e from the explicit), %g solves for %zu steps, at most %d in one, final change at most %.1e\n",
      explicit_change, fi.tau, std::abs(fi.tau - tau) / tau, si.diagnostics.at("flight.coupling_solves"),
      cap_iterated.rows.size(), most, si.diagnostics.at("flight.coupling_max_change"));
  EXPECT_LE(std::abs(fi.tau - tau) / tau, 1e-3);
  EXPECT_LE(si.diagnostics.at("flight.coupling_max_change"), 1e-9);
  EXPECT_EQ(si.diagnostics.at("flight.coupling_unconverged_steps"), 0.0);
  EXPECT_LE(explicit_change, 1e-3);
  EXPECT_EQ(held, 0.0) << "the degrees of freedom held must keep their rates exactly";
}

/// Position error allowed against the parabola: RK4 integrates a quadratic exactly, so what is
/// left is round-off, a few ulp of |x| per step.
constexpr double kParabolaTol = 1e-10;  // m, over 60 steps of ~50 m
/// Kinetic energy and |H| of the torque-free tumble over 60 steps at |w| dt = 0.02: RK4's
/// drift, about |w| T (|w| dt)^4 / 120 ~ 1e-8 relative.
constexpr double kTorqueFreeRelTol = 1e-7;

TEST(FreeFlightBallistic, NoFluidLoadFollowsTheParabola) {
  // A wing thrown up and forward, tumbling about all three axes, in a fluid of density 0.
  const std::string text = R"(
name: ballistic
reference: {density: 0}
bodies:
  - name: wing
    placement: {position: [0, 0, 10], attitude_deg: [10, 20, 30]}
    motion:
      velocity: [-8, 1, 12]
      free:
        mass: 3
        cg: [0.2, 0.1, 0]
        inertia: {Ixx: 0.8, Iyy: 0.3, Izz: 1.0, Ixz: 0.05}
        rates_deg_s: [40, -60, 25]
    geometry: {type: wing, airfoil: "0012", span: 2, chord: 0.4, chordwise_panels: 4, spanwise_panels: 4}
  - name: pod                             # attached below the wing: moves with it
    parent: wing
    placement: {position: [0.1, 0.6, -0.3], attitude_deg: [0, 0, 15]}
    geometry: {type: sphere, radius: 0.05, axial_panels: 4, azimuthal_panels: 6}
time: {dt: 0.02, steps: 60, start: steady}
wake: {rollup: frozen}
output: {section_loads: false}
)";
  const case_file::CaseFile c = case_file::parse_case(text, "ballistic.yaml");
  solver::Simulation sim(c.input);
  FlightCapture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  ASSERT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
  ASSERT_EQ(cap.rows.size(), 61U);
  const snapshot::FlightRow& first = cap.rows.front();
  const flight::MassProperties m{3.0, c.input.bodies[0].free.inertia};
  const auto state = solver::flight_state;
  const double e0 = flight::kinetic_energy(m, state(first)) - 0.5 * m.mass * first.velocity.squaredNorm();
  const Eigen::Vector3d h0 = flight::angular_momentum_world(m, state(first));
  const Eigen::Vector3d g(0.0, 0.0, -9.80665);
  double worst_x = 0.0, worst_e = 0.0, worst_h = 0.0, worst_f = 0.0;
  for (const snapshot::FlightRow& r : cap.rows) {
    const double t = r.time;
    const Eigen::Vector3d exact = first.position + first.velocity * t + 0.5 * g * t * t;
    worst_x = std::max(worst_x, (r.position - exact).norm());
    const double e = flight::kinetic_energy(m, state(r)) - 0.5 * m.mass * r.velocity.squaredNorm();
    worst_e = std::max(worst_e, std::abs(e - e0) / e0);
    worst_h = std::max(worst_h, (flight::angular_momentum_world(m, state(r)) - h0).norm() / h0.norm());
    worst_f = std::max(worst_f, r.force.norm() + r.moment.norm());
  }
  // The panels are where the state puts the body: a vertex of the last snapshot against the
  // pose x_o = x_cg - R cg, R = R(q), of the last row.
  const snapshot::FlightRow& last = cap.rows.back();
  const Eigen::Matrix3d rot =
      Eigen::Quaterniond(last.attitude(0), last.attitude(1), last.attitude(2), last.attitude(3)).toRotationMatrix();
  const Eigen::Vector3d local = sim.body_meshes()[0].vertices.row(0).transpose();
  const Eigen::Vector3d placed = rot * (local - c.input.bodies[0].free.cg) + last.position;
  const double vertex_err = (cap.snapshot.vertices.row(0).transpose() - placed).norm();
  EXPECT_LE(vertex_err, kParabolaTol) << "the snapshot's panels are not where the flight state puts the body";
  // The child rides on the free body: its first vertex where the body's pose puts its placement.
  const geometry::PanelMesh& pod = sim.body_meshes()[1];
  const solver::Pose child = solver::pose_from_placement(c.input.bodies[1].placement);
  const Eigen::Vector3d pod_placed =
      rot * (child.apply(pod.vertices.row(0).transpose()) - c.input.bodies[0].free.cg) + last.position;
  const Eigen::Index pod_first = sim.body_meshes()[0].vertices.rows();
  const double child_err = (cap.snapshot.vertices.row(pod_first).transpose() - pod_placed).norm();
  EXPECT_LE(child_err, kParabolaTol) << "the child does not move with its free parent";
  std::printf(
      "[measured] ballistic, density 0, 60 steps: CG off the parabola by at most %.2e m (tolerance %.0e); "
      "rotational energy drift %.2e, |H| drift %.2e (tolerance %.0e); fluid loads %.1e; snapshot vertex off "
      "the pose by %.1e m, the child's by %.1e m\n",
      worst_x, kParabolaTol, worst_e, worst_h, kTorqueFreeRelTol, worst_f, vertex_err, child_err);
  EXPECT_LE(worst_x, kParabolaTol);
  EXPECT_LE(worst_e, kTorqueFreeRelTol);
  EXPECT_LE(worst_h, kTorqueFreeRelTol);
  EXPECT_EQ(worst_f, 0.0);
  // The coefficients are those of any density (Cp does not depend on it): finite.
  for (double v : cap.loads) EXPECT_TRUE(std::isfinite(v));
}

/// Short period against the quasi-steady prediction from the code's own derivatives: the
/// reduced frequency omega c / 2V = 0.03 keeps the wake's lag small, and the mass (400 kg,
/// 300 x the apparent heave mass) the apparent-mass terms. Measured 2026-12-25: within 1 %.
constexpr double kShortPeriodRelTol = 0.10;

TEST(FreeFlightPitch, ShortPeriodFromTheCodesOwnDerivatives) {
  const case_file::CaseFile c = case_file::load_case(
      (std::filesystem::path(UPANEL_SOURCE_DIR) / "cases" / "07_short_period" / "case.yaml").string());
  const solver::BodySpec& glider = c.input.bodies.front();
  const solver::ReferenceValues& ref = glider.reference;
  const double speed = glider.motion.velocity.norm();
  const double qs = 0.5 * ref.density * speed * speed * ref.area;  // N
  const double hat = ref.chord / (2.0 * speed);                    // q c / 2V per rad/s

  // CL_alpha, CM_alpha (about the CG): steady solves at 0 and 2 deg.
  auto steady = [&](double pitch_deg) {
    solver::SimulationInput in = c.input;
    in.time = solver::TimeSpec{};
    in.bodies.front().free.enabled = false;
    in.bodies.front().placement.attitude_deg.y() = pitch_deg;
    solver::Simulation sim(in);
    testing::Capture cap;
    EXPECT_EQ(sim.run({&cap}).status, snapshot::RunStatus::Completed);
    return std::pair(cap.load("glider.CL"), cap.load("glider.CM"));
  };
  const auto [cl0, cm0] = steady(0.0);
  const auto [cl2, cm2] = steady(2.0);
  const double alpha2 = 2.0 * kPi / 180.0;
  const double cl_alpha = (cl2 - cl0) / alpha2, cm_alpha = (cm2 - cm0) / alpha2;

  // CM_q: a steady pitch at 2 deg/s about the CG on the straight path; CM = a + b alpha over the
  // settled steps (alpha = q t), a - CM_0 = CM_q q c / 2V (pitching with alpha' = q: CM_q + CM_alpha').
  double cm_q = 0.0;
  {
    solver::SimulationInput in = c.input;
    solver::BodySpec& b = in.bodies.front();
    b.free.enabled = false;
    b.motion.rotation_rate_deg_s = 2.0;
    b.motion.rotation_axis = Eigen::Vector3d::UnitY();
    b.motion.rotation_point = b.free.cg;
    in.time.steps = 36;
    in.wake.max_rows = 0;
    solver::Simulation sim(in);
    testing::Capture cap;
    ASSERT_EQ(sim.run({&cap}).status, snapshot::RunStatus::Completed);
    const std::vector<double> cm = cap.series("glider.CM");
    const double rate = 2.0 * kPi / 180.0;
    const double a1 = rate * cap.times[12], a2 = rate * cap.times[36];
    const double slope = (cm[36] - cm[12]) / (a2 - a1);
    cm_q = (cm[12] - slope * a1 - cm0) / (rate * hat);
  }

  // Prediction: alpha' = Z_a alpha + q, q' = M_a alpha + M_q q (forward speed held).
  const solver::FreeFlightSpec& f = glider.free;
  const double z_a = -qs * cl_alpha / (f.mass * speed);
  const double m_a = qs * ref.chord * cm_alpha / f.inertia(1, 1);
  const double m_q = qs * ref.chord * cm_q * hat / f.inertia(1, 1);
  const double sigma_pred = 0.5 * (z_a + m_q);
  const double omega_pred = std::sqrt((z_a * m_q - m_a) - sigma_pred * sigma_pred);

  solver::Simulation sim(c.input);
  FlightCapture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  ASSERT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
  // One damped mode: q_k+1 = a1 q_k + a2 q_k-1 by least squares over t >= 0.5 s, whose roots are
  // exp((sigma +- i omega) dt) (Prony's method).
  std::vector<double> q;
  for (const snapshot::FlightRow& r : cap.rows)
    if (r.time >= 0.5) q.push_back(r.rates.y());
  Eigen::MatrixXd a(static_cast<Eigen::Index>(q.size()) - 2, 2);
  Eigen::VectorXd rhs(a.rows());
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    a(k, 0) = q[static_cast<std::size_t>(k) + 1];
    a(k, 1) = q[static_cast<std::size_t>(k)];
    rhs(k) = q[static_cast<std::size_t>(k) + 2];
  }
  const Eigen::Vector2d coef = a.colPivHouseholderQr().solve(rhs);
  const double dt = c.input.time.dt;
  const double r2 = -coef(1);  // |z|^2
  ASSERT_GT(r2, 0.0);
  const double sigma = std::log(r2) / (2.0 * dt);
  const double cosine = coef(0) / (2.0 * std::sqrt(r2));
  ASSERT_LT(std::abs(cosine), 1.0) << "q(t) is not a damped oscillation";
  const double omega = std::acos(cosine) / dt;
  const double err_omega = std::abs(omega - omega_pred) / omega_pred;
  const double err_sigma = std::abs(sigma - sigma_pred) / std::abs(sigma_pred);
  std::printf(
      "[measured] short period: CL_a %.3f, CM_a %.3f, CM_q %.2f /rad (steady solves, steady pitch); predicted "
      "omega_d %.4f rad/s, sigma %.4f /s (zeta %.3f); measured omega_d %.4f, sigma %.4f: errors %.2f %%, %.2f %% "
      "(tolerance %.0f %%)\n",
      cl_alpha, cm_alpha, cm_q, omega_pred, sigma_pred, -sigma_pred / std::hypot(sigma_pred, omega_pred), omega, sigma,
      100.0 * err_omega, 100.0 * err_sigma, 100.0 * kShortPeriodRelTol);
  EXPECT_LE(err_omega, kShortPeriodRelTol);
  EXPECT_LE(err_sigma, kShortPeriodRelTol);
}

/// Trim: the steady solver's trim holds in the unsteady run to its own accuracy. At the trimmed
/// attitude the unsteady solution (rolled-up wake) gives about 0.8 % less lift than the steady
/// one (flat wake), so the released glider sinks slowly into a phugoid: over 20 chords
/// (measured 2026-12-25) CL stays within 0.8 % of W / (q S) and the flight path within 0.4 deg.
constexpr double kTrimClRelTol = 0.03;
constexpr double kTrimPathTolDeg = 1.0;

TEST(FreeFlightTrim, GliderReleasedAtItsTrimHoldsItsLiftAndPath) {
  // The flyby's small airplane as free_flight.yaml makes it (mass from CL 0.38, CG where CM
  // vanishes, thrust = drag), alone, trimmed by the steady solver.
  case_file::CaseFile c = case_file::load_case(
      (std::filesystem::path(UPANEL_SOURCE_DIR) / "cases" / "04_flyby" / "free_flight.yaml").string());
  c.input.bodies.resize(1);
  const solver::TrimOutcome trimmed = solver::trim_case(c.input);
  ASSERT_TRUE(trimmed.converged());
  solver::SimulationInput in = trimmed.input;
  const double chord = in.bodies[0].reference.chord;
  const double speed = in.bodies[0].motion.velocity.norm();
  in.time.steps = static_cast<int>(std::lround(20.0 * chord / speed / in.time.dt));  // 20 chords
  solver::Simulation sim(in);
  FlightCapture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  ASSERT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
  const solver::FreeFlightSpec& f = in.bodies[0].free;
  const solver::ReferenceValues& ref = in.bodies[0].reference;
  const std::vector<double> cl = cap.series("small.CL");
  double worst_cl = 0.0, worst_path = 0.0;
  for (std::size_t k = 0; k < cap.rows.size(); ++k) {
    const snapshot::FlightRow& r = cap.rows[k];
    const double q = 0.5 * ref.density * r.velocity.squaredNorm();
    const double cl_weight = f.mass * f.gravity / (q * ref.area);
    worst_cl = std::max(worst_cl, std::abs(cl[k] - cl_weight) / cl_weight);
    worst_path = std::max(worst_path, std::abs(std::atan2(r.velocity.z(), -r.velocity.x())) * 180.0 / kPi);
  }
  std::printf(
      "[measured] glider released at its trim (pitch %.3f deg), %zu steps = 20 chords: CL within %.2f %% of W / (q S) "
      "(tolerance %.0f %%), flight path within %.3f deg (tolerance %.1f deg); altitude change %.4f m\n",
      in.bodies[0].placement.attitude_deg.y(), cap.rows.size() - 1, 100.0 * worst_cl, 100.0 * kTrimClRelTol, worst_path,
      kTrimPathTolDeg, cap.rows.back().position.z() - cap.rows.front().position.z());
  EXPECT_LE(worst_cl, kTrimClRelTol);
  EXPECT_LE(worst_path, kTrimPathTolDeg);
}

/// A sphere pushed by a constant force in still fluid: potential flow has no drag
/// (d'Alembert), only the fluid's reaction to the acceleration, so a = T / (m + rho V / 2)
/// exactly. The panel sphere's apparent mass is within a discretisation error of rho V / 2
/// (measured 2026-12-24: see the printed figures); 2 % bounds it at 24 x 48 panels.
constexpr double kSphereAccelRelTol = 0.02;

/// Acceleration of the thrust-driven sphere over its last steps, and how the run ended.
struct SphereRun {
  double acceleration = 0.0;
  snapshot::RunSummary summary;
  solver::FreeFlightSpec spec;
  std::pair<Eigen::Matrix3d, Eigen::Matrix3d> apparent;  ///< what the coupling corrects for
  std::vector<snapshot::FlightRow> rows;
};

/// `coupling`: time.coupling's iterations (0: the explicit coupling).
SphereRun push_sphere(double mass, bool apparent_mass, int coupling = 0) {
  const std::string text = R"(
name: pushed_sphere
reference: {density: 1.225, velocity: 1}
bodies:
  - name: ball
    motion:
      free:
        mass: )" + std::to_string(mass) +
                           R"(
        cg: [0, 0, 0]
        inertia: {Ixx: 1, Iyy: 1, Izz: 1}
        gravity: 0
        thrust: {force: [-1, 0, 0]}
        apparent_mass: )" + (apparent_mass ? "true" : "false") +
                           R"(
    geometry: {type: sphere, radius: 0.5, axial_panels: 24, azimuthal_panels: 48}
time: {dt: 0.02, steps: 40, start: steady)" +
                           (coupling > 0 ? ", coupling: {iterations: " + std::to_string(coupling) + ", tolerance: 1e-9}"
                                         : std::string()) +
                           R"(}
output: {section_loads: false}
)";
  const case_file::CaseFile c = case_file::parse_case(text, "pushed_sphere.yaml");
  solver::Simulation sim(c.input);
  FlightCapture cap;
  SphereRun out;
  out.apparent = sim.apparent_mass(0);
  out.summary = sim.run({&cap});
  out.spec = c.input.bodies[0].free;
  out.rows = cap.rows;
  if (cap.rows.size() > 20) {
    const snapshot::FlightRow& a = cap.rows[cap.rows.size() - 11];
    const snapshot::FlightRow& b = cap.rows.back();
    out.acceleration = -(b.velocity.x() - a.velocity.x()) / (b.time - a.time);
  }
  return out;
}

TEST(FreeFlightSphere, ThrustAcceleratesTheMassPlusHalfTheDisplacedFluid) {
  const double displaced = 4.0 / 3.0 * kPi * 0.125;  // m^3, radius 0.5 m
  const double apparent = 0.5 * 1.225 * displaced;   // kg
  // A heavy sphere (3 x its apparent mass) and a light one (a tenth of it).
  for (double mass : {3.0 * apparent, 0.1 * apparent}) {
    const SphereRun run = push_sphere(mass, true);
    ASSERT_EQ(run.summary.status, snapshot::RunStatus::Completed) << run.summary.message;
    // The correction's own estimate, from the non-lifting flow of unit motions: rho V / 2 on
    // the diagonal, nothing else (a sphere's rotation moves no fluid).
    const Eigen::Matrix3d& at = run.apparent.first;
    const double diag_err = (at.diagonal().array() / apparent - 1.0).abs().maxCoeff();
    const double off = (at - Eigen::Matrix3d(at.diagonal().asDiagonal())).cwiseAbs().maxCoeff() / apparent;
    const double rot = run.apparent.second.cwiseAbs().maxCoeff();
    std::printf(
        "[measured] sphere's computed apparent mass: diagonal within %.2f %% of rho V/2, off-diagonal %.1e of "
        "it, rotation %.1e kg m^2\n",
        100.0 * diag_err, off, rot);
    EXPECT_LE(diag_err, kSphereAccelRelTol);
    EXPECT_LE(off, 1e-3);
    EXPECT_LE(rot, 1e-3 * apparent * 0.25);
    const double exact = 1.0 / (mass + apparent);
    const double err = std::abs(run.acceleration - exact) / exact;
    std::printf(
        "[measured] sphere of %.4f kg (apparent mass rho V/2 = %.4f kg) pushed by 1 N: a = %.5f m/s^2 against "
        "T / (m + rho V/2) = %.5f, error %.2f %% (tolerance %.0f %%)\n",
        mass, apparent, run.acceleration, exact, 100.0 * err, 100.0 * kSphereAccelRelTol);
    EXPECT_LE(err, kSphereAccelRelTol);
  }
  // Without the apparent-mass correction the light sphere's explicit coupling diverges; the run
  // ends with a numerical failure that names the body, keeping the steps before.
  const SphereRun plain = push_sphere(0.1 * apparent, false);
  std::printf("[measured] light sphere without the correction: %s after %d steps: %s\n",
              snapshot::to_string(plain.summary.status).c_str(), plain.summary.steps_completed,
              plain.summary.message.c_str());
  EXPECT_EQ(plain.summary.status, snapshot::RunStatus::NumericalFailure);
  EXPECT_NE(plain.summary.message.find("free body 'ball': the flight state diverged"), std::string::npos);
  EXPECT_GT(plain.summary.steps_completed, 1);
}

/// Sub-iterated (time.coupling), the coupling converges to the trapezoidal rule, whose fixed
/// point takes the fluid's reaction at the step's own acceleration: a sphere as heavy as its
/// apparent mass (m = rho V / 2), which the plain explicit coupling cannot carry, then
/// accelerates at T / (m + rho V / 2) without the apparent-mass correction. Each pass shrinks
/// the change by about A / 2m = 1/2 here. With the correction on, the light sphere
/// (m = rho V / 20) converges in a few passes.
TEST(FreeFlightSphere, SubIterationCarriesTheFluidsReactionWithoutTheCorrection) {
  const double displaced = 4.0 / 3.0 * kPi * 0.125;
  const double apparent = 0.5 * 1.225 * displaced;
  constexpr double kTolerance = 1e-9;  // time.coupling.tolerance of push_sphere
  const SphereRun plain = push_sphere(apparent, false);
  std::printf("[measured] sphere of m = rho V / 2 without correction, explicit: %s after %d steps\n",
              snapshot::to_string(plain.summary.status).c_str(), plain.summary.steps_completed);
  EXPECT_EQ(plain.summary.status, snapshot::RunStatus::NumericalFailure);
  struct Variant {
    double mass;
    bool correction;
    double most_solves;  ///< the bound on a step's solves the contraction implies
  };
  for (const Variant& v : {Variant{apparent, false, 40.0}, Variant{0.1 * apparent, true, 6.0}}) {
    const SphereRun run = push_sphere(v.mass, v.correction, 60);
    ASSERT_EQ(run.summary.status, snapshot::RunStatus::Completed) << run.summary.message;
    const double exact = 1.0 / (v.mass + apparent);
    const double err = std::abs(run.acceleration - exact) / exact;
    int most = 0;
    double worst = 0.0, solves = 0.0;
    for (const snapshot::FlightRow& r : run.rows) {
      if (r.step == 0) continue;  // nothing to correct: no interval before it
      most = std::max(most, r.solves);
      worst = std::max(worst, r.change);
      solves += r.solves;
    }
    const auto& d = run.summary.diagnostics;
    std::printf(
        "[measured] sphere of %.4f kg, correction %s, sub-iterated: a = %.5f m/s^2 against T / (m + rho V/2) = "
        "%.5f, error %.2f %% (tolerance %.0f %%); %.1f solves per step, at most %d, final change at most %.1e "
        "(tolerance %.0e), %g steps not converged\n",
        v.mass, v.correction ? "on" : "off", run.acceleration, exact, 100.0 * err, 100.0 * kSphereAccelRelTol,
        solves / (static_cast<double>(run.rows.size()) - 1.0), most, worst, kTolerance,
        d.count("flight.coupling_unconverged_steps") ? d.at("flight.coupling_unconverged_steps") : 0.0);
    EXPECT_LE(err, kSphereAccelRelTol);
    EXPECT_LE(worst, kTolerance);
    EXPECT_LE(most, v.most_solves);
    EXPECT_EQ(d.at("flight.coupling_unconverged_steps"), 0.0);
    EXPECT_LE(d.at("flight.coupling_max_change"), kTolerance);
  }
}

}  // namespace
}  // namespace upanel
