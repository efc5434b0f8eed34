// The pieces of a time step, reached directly: the wake set (shedding, convection, Kutta and
// Kelvin, merging), the body system (dense LU and GMRES), the wake sums, rotor downwash and the
// unsteady Bernoulli term of the loads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/linear_system.hpp"
#include "solver/loads.hpp"
#include "solver/rotor_downwash.hpp"
#include "solver/wake.hpp"
#include "solver/wake_influence.hpp"
#include "support/test_cases.hpp"

namespace upanel {
namespace {

/// Round-off of a few operations on values of order 1.
constexpr double kRoundOff = 1e-12;
/// A GMRES solve to kGmresTolerance against the dense LU of the same matrix.
constexpr double kGmresAgreement = 1e-9;

/// The bodies of `input` built and placed at time t.
solver::BodySet placed(solver::SimulationInput& input, double t) {
  std::vector<InputProblem> problems;
  solver::BodySet bodies = solver::BodySet::build(input.bodies, problems);
  EXPECT_TRUE(problems.empty());
  bodies.place(t, solver::KinematicTree(input.bodies), input.freestream);
  return bodies;
}

/// The wake sheets of `bodies` (topology only).
solver::WakeSet wakes_of(const solver::BodySet& bodies) {
  solver::WakeSet wakes;
  for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
    const solver::BodyRuntime& rt = bodies.bodies[b];
    if (!rt.mesh.trailing_edges.empty())
      wakes.sheets.push_back(solver::make_wake_topology(rt.mesh, static_cast<int>(b), rt.offset, rt.component_offset));
  }
  return wakes;
}

TEST(WakeSet, ShedsANewRowAlongTheBisectorAShedFractionOfTheTravel) {
  solver::SimulationInput in = testing::wing_case(4.0, 1.0, false, "0012", 0.0, 6, 4, geometry::Spacing::Cosine);
  const solver::BodySet bodies = placed(in, 0.0);
  solver::WakeSet wakes = wakes_of(bodies);
  ASSERT_EQ(wakes.sheets.size(), 1u);
  const double dt = 0.1, fraction = 0.25;
  wakes.shed(bodies, dt, fraction, in.freestream);
  const solver::WakeSheet& w = wakes.sheets[0];
  ASSERT_EQ(w.rows.size(), 2u);
  ASSERT_EQ(w.num_panel_rows(), 1);
  // The wing flies at 1 m/s along -x at zero incidence: the bisector of a symmetric section is
  // +x, so the new row is 0.25 * 0.1 m behind the trailing edge.
  const double expected = fraction * 1.0 * dt;
  double worst = 0.0;
  for (int n = 0; n < w.num_nodes(); ++n) {
    const Eigen::Vector3d d = (w.rows[1].row(n) - w.rows[0].row(n)).transpose();
    worst = std::max(worst, std::abs(d.norm() - expected) + std::abs(d.y()) + std::abs(d.z()));
  }
  std::printf("shed row: offset %.6f m expected, worst deviation %.2e (tolerance %.0e)\n", expected, worst, kRoundOff);
  EXPECT_LE(worst, kRoundOff);
  EXPECT_TRUE(w.mu[0].isZero(0.0));
  // A second row pushes the first downstream in the list: newest first.
  wakes.shed(bodies, dt, fraction, in.freestream);
  EXPECT_EQ(wakes.sheets[0].num_panel_rows(), 2);
}

TEST(WakeSet, ConvectionMovesFreePointsOnlyAndKuttaRowsSatisfyKelvin) {
  solver::SimulationInput in = testing::wing_case(4.0, 1.0, false, "0012", 5.0, 6, 4, geometry::Spacing::Cosine);
  const solver::BodySet bodies = placed(in, 0.0);
  solver::WakeSet wakes = wakes_of(bodies);
  wakes.shed(bodies, 0.1, 0.25, in.freestream);
  solver::WakeSheet& w = wakes.sheets[0];
  const Eigen::MatrixX3d row0 = w.rows[0], row1 = w.rows[1];
  wakes.velocity = {Eigen::MatrixX3d::Constant(w.num_nodes(), 3, 2.0)};
  wakes.convect(0.5);
  EXPECT_TRUE(w.rows[0] == row0) << "row 0 is the trailing edge: it moves with the body, not the fluid";
  EXPECT_LE((w.rows[1] - row1 - Eigen::MatrixX3d::Constant(w.num_nodes(), 3, 1.0)).norm(), kRoundOff);

  // Body strengths with a jump across the trailing edge; the Kutta condition makes the wake
  // carry it, so the shed circulation equals the bound one.
  Eigen::VectorXd mu = Eigen::VectorXd::LinSpaced(bodies.num_panels(), -1.0, 2.0);
  EXPECT_GT(wakes.kelvin_error(mu), 0.5) << "unshed bound circulation violates Kelvin";
  wakes.apply_kutta(mu, std::numeric_limits<int>::max());
  EXPECT_LE(wakes.kelvin_error(mu), kRoundOff);
  for (int s = 0; s < w.num_segments(); ++s)
    EXPECT_EQ(w.mu[0](s), mu(w.upper[static_cast<std::size_t>(s)]) - mu(w.lower[static_cast<std::size_t>(s)]));
}

TEST(WakeSet, MergingKeepsEachStripsDoubletMoment) {
  // A flat sheet far from any body, rows 1 m apart in x, merged pairwise after row 2.
  solver::SimulationInput in = testing::wing_case(4.0, 1.0, false, "0012", 0.0, 6, 4, geometry::Spacing::Cosine);
  const solver::BodySet bodies = placed(in, 0.0);
  solver::WakeSet wakes = wakes_of(bodies);
  solver::WakeSheet& w = wakes.sheets[0];
  const int rows = 6;
  for (int r = 0; r <= rows; ++r) {
    Eigen::MatrixX3d row(w.num_nodes(), 3);
    for (int n = 0; n < w.num_nodes(); ++n) row.row(n) = Eigen::RowVector3d(100.0 + r * (1.0 + 0.5 * r), n, 0.0);
    w.rows.push_back(row);
  }
  for (int r = 0; r < rows; ++r) w.mu.push_back(Eigen::VectorXd::Constant(w.num_segments(), 1.0 + r));
  wakes.velocity = {Eigen::MatrixX3d::Zero(rows * w.num_nodes(), 3)};
  auto moment = [&](int s) {
    double m = 0.0;
    for (int r = 0; r < w.num_panel_rows(); ++r) {
      const auto [a, b] = w.segment_nodes[static_cast<std::size_t>(s)];
      const double length =
          std::abs(w.rows[static_cast<std::size_t>(r + 1)](a, 0) - w.rows[static_cast<std::size_t>(r)](a, 0));
      const double width =
          std::abs(w.rows[static_cast<std::size_t>(r)](b, 1) - w.rows[static_cast<std::size_t>(r)](a, 1));
      m += w.mu[static_cast<std::size_t>(r)](s) * length * width;
    }
    return m;
  };
  const double before = moment(0);
  solver::WakeOptions options;
  options.merge_after = 2;
  const long long skipped = wakes.coarsen(4, 0.1, bodies, options, kernels::KernelOptions{});
  EXPECT_EQ(skipped, 0);
  ASSERT_EQ(w.num_panel_rows(), rows - 1) << "rows 2 and 3 became one";
  const double after = moment(0);
  std::printf("merge: doublet moment of a strip %.12f before, %.12f after\n", before, after);
  EXPECT_NEAR(after, before, kRoundOff * before);
  EXPECT_EQ(wakes.velocity[0].rows(), (rows - 1) * w.num_nodes()) << "velocities stay aligned with the points";
}

TEST(WakeSet, PanelsAreSheetBySheetRowByRowSegmentBySegment) {
  solver::SimulationInput in = testing::wing_case(4.0, 1.0, false, "0012", 0.0, 6, 4, geometry::Spacing::Cosine);
  const solver::BodySet bodies = placed(in, 0.0);
  solver::WakeSet wakes = wakes_of(bodies);
  for (int k = 0; k < 3; ++k) wakes.shed(bodies, 0.1, 0.25, in.freestream);
  const int segments = wakes.sheets[0].num_segments();
  const solver::WakePanels all = wakes.panels(0, std::numeric_limits<int>::max());
  ASSERT_EQ(all.faces.size(), static_cast<std::size_t>(3 * segments));
  const solver::WakePanels newest = wakes.panels(0, 1);
  ASSERT_EQ(newest.faces.size(), static_cast<std::size_t>(segments));
  for (int s = 0; s < segments; ++s) EXPECT_EQ(all.segment[static_cast<std::size_t>(segments + s)], s);
  EXPECT_TRUE(wakes.panels(5, 7).empty());
}

/// Two spheres, the second 2 m to the side and drifting away from the first.
solver::SimulationInput two_spheres_moving_apart() {
  solver::SimulationInput in = testing::sphere_case(0.5, 8, 12, Eigen::Vector3d(-1.0, 0.0, 0.0));
  in.bodies.push_back(in.bodies.front());
  in.bodies[1].name = "other";
  in.bodies[1].placement.position = Eigen::Vector3d(0.0, 2.0, 0.0);
  in.bodies[1].motion.velocity = Eigen::Vector3d(-1.0, 0.3, 0.0);
  return in;
}

TEST(BodySystem, DenseLuForARigidConfigurationGmresWhenBodiesMoveApart) {
  // Two spheres: the first solve factorises; moving the second changes A, which GMRES on the
  // old body blocks solves to the same answer as a dense LU of the new matrix.
  solver::SimulationInput in = two_spheres_moving_apart();
  solver::BodySet bodies = placed(in, 0.0);
  const solver::WakeSet no_wakes;
  solver::BodySystem system(in.solver, kernels::KernelOptions{}, kernels::KernelOptions{});
  std::map<std::string, double> phases;
  system.update(bodies, no_wakes, 1, 0, phases);
  Eigen::VectorXd rhs = -system.source_term(bodies);
  Eigen::VectorXd mu;
  const solver::LinearSolveSummary first = system.solve(bodies, rhs, mu, mu, phases);
  EXPECT_FALSE(first.iterative);
  EXPECT_LE(first.residual, kRoundOff);
  EXPECT_EQ(system.factorisations(), 1);

  bodies.place(0.5, solver::KinematicTree(in.bodies), in.freestream);
  system.update(bodies, no_wakes, 1, 1, phases);
  rhs = -system.source_term(bodies);
  const Eigen::VectorXd guess = mu;
  const solver::LinearSolveSummary moved = system.solve(bodies, rhs, guess, mu, phases);
  EXPECT_TRUE(moved.iterative);
  EXPECT_GT(moved.iterations, 0);
  EXPECT_LE(moved.residual, solver::kMaxRelativeResidual);
  // The dense answer of the same matrix.
  Eigen::MatrixXd c, b;
  kernels::potential_influence(bodies.panels, bodies.panels.centroid, true, kernels::KernelOptions{}, c, &b);
  const Eigen::VectorXd dense = c.partialPivLu().solve(-(b * bodies.sigma));
  const double diff = (mu - dense).norm() / dense.norm();
  std::printf("GMRES: %d iterations, residual %.2e, relative difference to the dense LU %.2e (tolerance %.0e)\n",
              moved.iterations, moved.residual, diff, kGmresAgreement);
  EXPECT_LE(diff, kGmresAgreement);
  EXPECT_EQ(system.factorisations(), 1) << "the blocks did not need refactorising";
}

TEST(BodySystem, RigidSourcesNeedBOnlyOnTheRigidBasis) {
  // A spinning, translating, transpiring wing: its sigma stays in the span of n, x x n and 1
  // (body frame), so the system keeps B Phi instead of B and gives B sigma from it, at the
  // first placement and at a later one (rotated and moved: the same configuration, the same B).
  solver::SimulationInput in = testing::wing_case(4.0, 1.0, false, "0012", 4.0, 6, 6, geometry::Spacing::Cosine);
  in.bodies[0].motion.rotation_rate_deg_s = 40.0;
  in.bodies[0].motion.rotation_axis = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
  in.bodies[0].motion.rotation_point = Eigen::Vector3d(0.25, 0.0, 0.0);
  in.bodies[0].transpiration = 0.05;
  const solver::SolverOptions options = in.solver;
  solver::BodySystem rigid(options, kernels::KernelOptions{}, kernels::KernelOptions{},
                           solver::BodySystem::Sources::RigidBasis);
  solver::BodySystem full(options, kernels::KernelOptions{}, kernels::KernelOptions{});
  std::map<std::string, double> phases;
  for (const double t : {0.0, 0.7}) {
    solver::BodySet bodies = placed(in, t);
    const solver::WakeSet wakes = wakes_of(bodies);
    rigid.update(bodies, wakes, 1, 0, phases);
    full.update(bodies, wakes, 1, 0, phases);
    EXPECT_FALSE(rigid.holds_source_matrix());
    EXPECT_TRUE(full.holds_source_matrix());
    const Eigen::VectorXd expected = full.source_term(bodies);
    const double diff = (rigid.source_term(bodies) - expected).norm() / expected.norm();
    std::printf("t = %.1f: B sigma from B Phi against B sigma: relative difference %.2e (tolerance %.0e)\n", t, diff,
                kRoundOff);
    EXPECT_LE(diff, kRoundOff);
  }
  // Between the two updates the key matched: the rigid system built B Phi once.
  EXPECT_EQ(rigid.factorisations(), 1);

  // A sigma outside the basis (an onset the caller did not announce) gets B back, and B sigma.
  solver::BodySet bodies = placed(in, 0.7);
  for (int i = 0; i < bodies.panels.size(); ++i) bodies.sigma(i) += 0.01 * std::sin(3.0 * i);
  const Eigen::VectorXd expected = full.source_term(bodies);
  const double diff = (rigid.source_term(bodies) - expected).norm() / expected.norm();
  std::printf("a non-rigid sigma: relative difference %.2e (tolerance %.0e)\n", diff, kRoundOff);
  EXPECT_LE(diff, kRoundOff);
  EXPECT_TRUE(rigid.holds_source_matrix());
}

TEST(BodySystem, StreamedSourcesSolveAsTheHeldMatrix) {
  // Two spheres moving apart: a system that forms only B sigma (with A, B never held) solves
  // both steps as the one holding B, also when sigma changes after update() (formed again).
  solver::SimulationInput in = two_spheres_moving_apart();
  const solver::WakeSet no_wakes;
  solver::BodySystem held(in.solver, kernels::KernelOptions{}, kernels::KernelOptions{});
  solver::BodySystem streamed(in.solver, kernels::KernelOptions{}, kernels::KernelOptions{},
                              solver::BodySystem::Sources::Streamed);
  std::map<std::string, double> phases;
  Eigen::VectorXd mu_held, mu_streamed;
  for (const int k : {0, 1}) {
    solver::BodySet bodies = placed(in, 0.5 * k);
    held.update(bodies, no_wakes, 1, k, phases);
    streamed.update(bodies, no_wakes, 1, k, phases);
    EXPECT_TRUE(held.holds_source_matrix());
    EXPECT_FALSE(streamed.holds_source_matrix());
    if (k == 1) bodies.sigma.array() += 0.02;  // as the velocity form's frozen wake would
    const Eigen::VectorXd rhs_held = -held.source_term(bodies);
    const Eigen::VectorXd rhs_streamed = -streamed.source_term(bodies);
    const double rhs_diff = (rhs_streamed - rhs_held).norm() / rhs_held.norm();
    (void)held.solve(bodies, rhs_held, mu_held, mu_held, phases);
    (void)streamed.solve(bodies, rhs_streamed, mu_streamed, mu_streamed, phases);
    const double diff = (mu_streamed - mu_held).norm() / mu_held.norm();
    std::printf("step %d: right-hand side %.2e, mu %.2e apart (tolerance %.0e / %.0e)\n", k, rhs_diff, diff, kRoundOff,
                kGmresAgreement);
    EXPECT_LE(rhs_diff, kRoundOff);
    EXPECT_LE(diff, kGmresAgreement);
  }
}

TEST(BodySystem, RestoredFromItsStepsSolvesBitForBitAsTheUninterruptedOne) {
  // Two wings passing each other: every step assembles A again (with the newest wake rows
  // folded in) and GMRES runs on the block factors of the first step. A system rebuilt from
  // steps() at step kRestoreAt must then solve the later steps exactly as the one that went
  // through every step (a GMRES refactorisation only moves the preconditioner's steps).
  solver::SimulationInput in = testing::wing_case(4.0, 1.0, false, "0012", 4.0, 6, 6, geometry::Spacing::Cosine);
  in.bodies.push_back(in.bodies.front());
  in.bodies[1].name = "other";
  in.bodies[1].placement.position = Eigen::Vector3d(0.0, 1.0, 0.6);
  in.bodies[1].motion.velocity = Eigen::Vector3d(-1.0, -0.5, 0.0);
  const double dt = 0.1;
  auto placement_at = [&](int k) {
    solver::BodySystem::Placement p{placed(in, k * dt), wakes_of(placed(in, k * dt)), 1};
    p.wakes.shed(p.bodies, dt, 0.25, in.freestream);
    return p;
  };
  std::map<std::string, double> phases;
  auto step = [&](solver::BodySystem& system, int k, const Eigen::VectorXd& guess) {
    const solver::BodySystem::Placement p = placement_at(k);
    system.update(p.bodies, p.wakes, p.fold_rows, k, phases);
    const Eigen::VectorXd rhs = -system.source_term(p.bodies);
    Eigen::VectorXd mu;
    const solver::LinearSolveSummary s = system.solve(p.bodies, rhs, guess, mu, phases);
    EXPECT_LE(s.residual, solver::kMaxRelativeResidual) << "step " << k;
    return mu;
  };
  constexpr int kRestoreAt = 3, kLast = 5;
  solver::BodySystem through(in.solver, kernels::KernelOptions{}, kernels::KernelOptions{});
  Eigen::VectorXd mu;
  for (int k = 0; k <= kRestoreAt; ++k) mu = step(through, k, mu);
  const snapshot::BodySystemSteps saved = through.steps();
  std::printf("steps at %d: C %d, A %d, preconditioner %d/%d, LU current %d, %d factorisations\n", kRestoreAt,
              saved.body_influence, saved.system, saved.preconditioner_body_influence, saved.preconditioner_system,
              saved.lu_current, saved.factorisations);
  EXPECT_EQ(saved.system, kRestoreAt);
  EXPECT_LT(saved.preconditioner_system, saved.system) << "the case no longer reuses older factors";

  solver::BodySystem resumed(in.solver, kernels::KernelOptions{}, kernels::KernelOptions{});
  resumed.restore(saved, placement_at);
  EXPECT_EQ(resumed.steps().preconditioner_system, saved.preconditioner_system);
  Eigen::VectorXd mu_through = mu, mu_resumed = mu;
  for (int k = kRestoreAt + 1; k <= kLast; ++k) {
    mu_through = step(through, k, mu_through);
    mu_resumed = step(resumed, k, mu_resumed);
    EXPECT_EQ((mu_through - mu_resumed).cwiseAbs().maxCoeff(), 0.0) << "step " << k;
  }
  EXPECT_EQ(resumed.factorisations(), through.factorisations());
}

TEST(RotorDownwash, HoverInflowIsMomentumTheoryAndOnlyUnderTheDisk) {
  solver::DownwashSpec dw;
  dw.enabled = true;
  dw.thrust_coefficient = 0.008;
  dw.radius = 1.0;
  dw.tip_speed = 200.0;
  dw.hub = Eigen::Vector3d(0.0, 0.0, 1.0);
  const solver::FrameState still;  // identity pose, at rest
  const Eigen::Vector3d v = solver::momentum_downwash(dw, still, Eigen::Vector3d::Zero());
  const double hover = std::sqrt(0.5 * dw.thrust_coefficient) * dw.tip_speed;
  std::printf("hover induced velocity %.6f m/s, momentum theory %.6f m/s\n", -v.z(), hover);
  EXPECT_NEAR(v.z(), -hover, kRoundOff * hover);
  EXPECT_NEAR(v.head<2>().norm(), 0.0, kRoundOff);
  // Forward flight at an advance ratio of 0.2 lowers it (Glauert): lambda_i < hover value.
  const Eigen::Vector3d forward = solver::momentum_downwash(dw, still, Eigen::Vector3d(40.0, 0.0, 0.0));
  EXPECT_LT(-forward.z(), hover);
  EXPECT_GT(-forward.z(), 0.0);
}

TEST(WakeSums, DirectBelowTheThresholdTreecodeAboveCountedInTheDiagnostics) {
  std::map<std::string, double> diagnostics;
  solver::WakeOptions options;
  kernels::KernelOptions kernel;
  kernel.cutoff = 1e-3;
  const solver::WakeSums sums(options, kernel, diagnostics);
  auto grid = [](int n) {
    Eigen::MatrixX3d v((n + 1) * 2, 3);
    Eigen::MatrixX4i f(n, 4);
    for (int i = 0; i <= n; ++i) {
      v.row(2 * i) = Eigen::RowVector3d(i, 0, 0);
      v.row(2 * i + 1) = Eigen::RowVector3d(i, 1, 0);
    }
    for (int i = 0; i < n; ++i) f.row(i) = Eigen::RowVector4i(2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
    return kernels::make_panel_set(v, f);
  };
  EXPECT_FALSE(sums.treecode_for(grid(solver::kTreecodeMinPanels - 1)).has_value());
  EXPECT_TRUE(sums.treecode_for(grid(solver::kTreecodeMinPanels)).has_value());
  EXPECT_EQ(diagnostics.at("wake.treecode_sums"), 1.0);
}

TEST(Loads, UnsteadyBernoulliTermIsMinusTwiceThePotentialRateOverVrefSquared) {
  // Zero perturbation velocity (mu constant over the body, no sources, no frozen wake) leaves
  // only the dPhi/dt term of eq. 15: Cp = -2 (dmu/dt) / v_ref^2, here v_ref = 1 m/s.
  solver::SimulationInput in = testing::sphere_case(0.5, 8, 12, Eigen::Vector3d(-1.0, 0.0, 0.0));
  solver::BodySet bodies = placed(in, 0.0);
  const int n = bodies.num_panels();
  bodies.sigma.setZero();
  const double dt = 0.1, rate = 0.3;
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(n, 2.0 + rate * dt), mu_prev = Eigen::VectorXd::Constant(n, 2.0);
  const Eigen::MatrixX3d frozen_velocity = Eigen::MatrixX3d::Zero(n, 3);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const std::vector<solver::WakeSheet> no_wakes;
  const std::vector<int> probes{0, n - 1};
  const solver::LoadsInput input{bodies, no_wakes,      mu, &mu_prev, frozen_velocity, zero,
                                 zero,   in.freestream, dt, false,    probes};
  std::map<std::string, double> diagnostics;
  const solver::StepLoads loads = solver::compute_loads(input, diagnostics);
  ASSERT_EQ(loads.cp.size(), n);
  const double worst = (loads.cp.array() + 2.0 * rate).abs().maxCoeff();
  std::printf("Bernoulli rate term: Cp %.6f expected %.6f, worst %.2e (tolerance %.0e)\n", loads.cp(0), -2.0 * rate,
              worst, kRoundOff);
  EXPECT_LE(worst, kRoundOff);
  EXPECT_EQ(loads.probes.size(), 2u);
  // A uniform pressure on a closed body: no net force (CL, CD, CY).
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(loads.loads[static_cast<std::size_t>(c)], 0.0, 1e-10);
}

}  // namespace
}  // namespace upanel
