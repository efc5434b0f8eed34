// The coupling of free flight to the time stepping (solver/free_flight.hpp), driven by
// closed-form loads in place of the panel solution: the order and the stability interval of the
// scheme it states, the moment carried to the centre of gravity, and a restore that repeats the
// next step bit for bit.
#include "solver/free_flight.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace upanel::solver {
namespace {

/// A body free only in roll, I_xx = 1 kg m^2, CG at its origin, no gravity.
BodySpec roll_body(double p0) {
  BodySpec b;
  b.name = "wing";
  b.free.enabled = true;
  b.free.mass = 1.0;
  b.free.inertia = Eigen::Vector3d(1.0, 1.0, 1.5).asDiagonal();
  b.free.rates = Eigen::Vector3d(p0, 0.0, 0.0);
  b.free.translation = {false, false, false};
  b.free.rotation = {true, false, false};
  b.free.gravity = 0.0;
  b.motion.velocity = Eigen::Vector3d(-10.0, 0.0, 0.0);
  return b;
}

/// The roll rate after `steps` steps of dt under the damping moment L = lambda I_xx p, recorded
/// at each step as the panel method would give it (a load of the state at t_k).
double roll_rate_after(double lambda, double dt, int steps) {
  const std::vector<BodySpec> bodies{roll_body(1.0)};
  FreeFlight flight(bodies, dt);
  KinematicTree tree(bodies);
  double p = 1.0;
  for (int k = 0; k < steps; ++k) {
    flight.place(tree);
    const std::vector<FrameState> states = tree.states(0.0);
    p = states[0].pose.rotation.col(0).dot(states[0].angular_velocity);
    Resultant r;
    r.moment = states[0].pose.rotation * Eigen::Vector3d(lambda * p, 0.0, 0.0);
    (void)flight.record(k, k * dt, {r}, states, tree.parents(), true);
    flight.advance(k * dt, dt);
  }
  flight.place(tree);
  const std::vector<FrameState> states = tree.states(0.0);
  return states[0].pose.rotation.col(0).dot(states[0].angular_velocity);
}

// The scheme is second order: the error in the roll rate after a fixed time against exp(lambda t)
// falls by 4 when dt halves.
TEST(FreeFlightCoupling, SecondOrderInTheStep) {
  constexpr double kLambda = -2.0;  // 1/s
  constexpr double kTime = 1.0;     // s
  constexpr double kOrderTol = 0.1;
  double previous = 0.0;
  for (int n : {20, 40, 80, 160}) {
    const double dt = kTime / n;
    const double err = std::abs(roll_rate_after(kLambda, dt, n) - std::exp(kLambda * kTime));
    if (previous > 0.0) {
      const double order = std::log2(previous / err);
      std::printf("[measured] dt %.5f s: error %.3e, observed order %.3f (expected 2 +- %.1f)\n", dt, err, order,
                  kOrderTol);
      EXPECT_NEAR(order, 2.0, kOrderTol);
    }
    previous = err;
  }
}

// Stated stability: the damping mode is stable while -1 < lambda dt < 0 (two-step Adams-Bashforth).
TEST(FreeFlightCoupling, StableInsideTheStatedInterval) {
  constexpr double kLambda = -10.0;
  const double inside = roll_rate_after(kLambda, 0.095, 400);   // lambda dt = -0.95
  const double outside = roll_rate_after(kLambda, 0.105, 400);  // lambda dt = -1.05
  std::printf("[measured] |p / p0| after 400 steps: %.3e at lambda dt = -0.95, %.3e at -1.05\n", std::abs(inside),
              std::abs(outside));
  EXPECT_LT(std::abs(inside), 1e-3);
  EXPECT_GT(std::abs(outside), 1e3);
}

/// What a sub-iterated coupling did (time.coupling, as Stepper::couple runs it).
struct Iterated {
  double p = 0.0;                      ///< roll rate at the end
  int solves = 0;                      ///< load evaluations ("solves") over the run
  double worst_final_change = 0.0;     ///< largest change a step ended with
  std::vector<double> second_changes;  ///< the corrector's changes at the second step, pass by pass
};

/// roll_rate_after with the corrector: each step's loads evaluated again where the corrector
/// puts the body, at most `iterations` times, until its change is below `tolerance`. The rate
/// is that of step `steps` as recorded, after its own correction.
Iterated roll_rate_iterated(double lambda, double dt, int steps, int iterations, double tolerance) {
  const std::vector<BodySpec> bodies{roll_body(1.0)};
  FreeFlight flight(bodies, dt);
  KinematicTree tree(bodies);
  Iterated out;
  std::vector<FrameState> states;
  Resultant r;
  const auto evaluate = [&] {
    flight.place(tree);
    states = tree.states(0.0);
    const double p = states[0].pose.rotation.col(0).dot(states[0].angular_velocity);
    r = Resultant{};
    r.moment = states[0].pose.rotation * Eigen::Vector3d(lambda * p, 0.0, 0.0);
    ++out.solves;
  };
  for (int k = 0; k <= steps; ++k) {
    evaluate();
    int solves = 1;
    if (flight.can_correct()) {
      double change = flight.correct({r}, states, tree.parents());
      if (k == 1) out.second_changes.push_back(change);
      while (change > tolerance && solves <= iterations) {
        flight.accept_correction();
        evaluate();
        ++solves;
        change = flight.correct({r}, states, tree.parents());
        if (k == 1) out.second_changes.push_back(change);
      }
      out.worst_final_change = std::max(out.worst_final_change, change);
    }
    const std::vector<snapshot::FlightRow> rows = flight.record(k, k * dt, {r}, states, tree.parents(), true, solves);
    EXPECT_EQ(rows[0].solves, solves);
    out.p = rows[0].rates.x();
    flight.advance(k * dt, dt);
  }
  return out;
}

// Sub-iterated to convergence, the coupling is the trapezoidal rule on the aerodynamic part:
// second order, with its global error p0 e^(lambda t) (lambda dt)^2 lambda t / 12 (half the
// explicit coupling's here, whose first step is an Euler step), and each pass shrinks the
// change by |lambda dt / 2|, the fixed point's contraction.
TEST(FreeFlightCoupling, SubIterationConvergesToTheTrapezoidalRule) {
  constexpr double kLambda = -2.0;  // 1/s
  constexpr double kTime = 1.0;     // s
  constexpr double kOrderTol = 0.1;
  constexpr double kTolerance = 1e-14;
  double previous = 0.0;
  for (int n : {20, 40, 80, 160}) {
    const double dt = kTime / n;
    const Iterated it = roll_rate_iterated(kLambda, dt, n, 50, kTolerance);
    const double exact = std::exp(kLambda * kTime);
    const double err = std::abs(it.p - exact);
    const double explicit_err = std::abs(roll_rate_after(kLambda, dt, n) - exact);
    // The trapezoidal rule's global error: p0 e^(lambda t) (lambda dt)^2 lambda t / 12.
    const double predicted = std::abs(exact * std::pow(kLambda * dt, 2) * kLambda * kTime / 12.0);
    std::printf(
        "[measured] dt %.5f s: sub-iterated error %.3e (trapezoidal rule %.3e), explicit %.3e (ratio %.2f), "
        "%.2f solves per step, final change at most %.1e\n",
        dt, err, predicted, explicit_err, explicit_err / err, static_cast<double>(it.solves) / n,
        it.worst_final_change);
    EXPECT_NEAR(err / predicted, 1.0, 0.01);
    EXPECT_GT(explicit_err / err, 1.5);
    EXPECT_LE(it.worst_final_change, kTolerance);
    if (previous > 0.0) {
      const double order = std::log2(previous / err);
      std::printf("[measured] observed order %.3f (expected 2 +- %.1f)\n", order, kOrderTol);
      EXPECT_NEAR(order, 2.0, kOrderTol);
    }
    previous = err;
    if (n == 20) {
      const double contraction = std::abs(kLambda * dt / 2.0);
      for (std::size_t i = 1; i + 1 < it.second_changes.size(); ++i) {
        const double ratio = it.second_changes[i] / it.second_changes[i - 1];
        if (it.second_changes[i] < 1e-13) break;
        std::printf("[measured] pass %zu: change %.3e, ratio %.6f (|lambda dt / 2| = %.6f)\n", i, it.second_changes[i],
                    ratio, contraction);
        EXPECT_NEAR(ratio, contraction, 1e-3 * contraction);
      }
    }
  }
}

// Beyond the explicit interval (lambda dt < -1): one corrector pass (AB2-AM2, PECE) is stable
// to lambda dt = -2, and passes to convergence (the trapezoidal rule) are stable for every
// lambda dt < 0 where the fixed point converges (|lambda dt / 2| < 1).
TEST(FreeFlightCoupling, SubIterationStableBeyondTheExplicitInterval) {
  constexpr double kLambda = -10.0;
  // 100 steps: the unstable ones grow by 1.69 (explicit) and 1.28 (one pass) per step.
  const double explicit_p = roll_rate_after(kLambda, 0.15, 100);                  // lambda dt = -1.5
  const Iterated pece = roll_rate_iterated(kLambda, 0.15, 100, 1, 1e-300);        // one pass
  const Iterated pece_out = roll_rate_iterated(kLambda, 0.205, 100, 1, 1e-300);   // -2.05
  const Iterated converged = roll_rate_iterated(kLambda, 0.18, 100, 400, 1e-10);  // -1.8
  std::printf(
      "[measured] |p / p0| after 100 steps at lambda dt = -1.5: explicit %.3e, one pass %.3e; one pass at -2.05: "
      "%.3e; converged at -1.8: %.3e (%.1f solves per step)\n",
      std::abs(explicit_p), std::abs(pece.p), std::abs(pece_out.p), std::abs(converged.p), converged.solves / 100.0);
  EXPECT_GT(std::abs(explicit_p), 1e3);
  EXPECT_LT(std::abs(pece.p), 1e-3);
  EXPECT_EQ(pece.solves, 2 * 100 + 1);  // steps 0..100, every one but the first solved twice
  EXPECT_GT(std::abs(pece_out.p), 1e3);
  EXPECT_LT(std::abs(converged.p), 1e-3);
  EXPECT_LE(converged.worst_final_change, 1e-10);
}

// The loads on the body and on a child attached to it are summed and carried to the CG,
// M_cg = M_o + (x_o - x_cg) x F, with the load factor from their sum.
TEST(FreeFlightCoupling, MomentAboutTheCentreOfGravity) {
  BodySpec body = roll_body(0.0);
  body.free.cg = Eigen::Vector3d(0.5, 0.0, 0.0);
  BodySpec child;
  child.name = "tip";
  child.parent = "wing";
  child.placement.position = Eigen::Vector3d(0.5, 2.0, 0.0);
  const std::vector<BodySpec> bodies{body, child};
  FreeFlight flight(bodies, 0.01);
  KinematicTree tree(bodies);
  flight.place(tree);
  const std::vector<FrameState> states = tree.states(0.0);
  Resultant on_body, on_child;
  on_body.force = Eigen::Vector3d(0.0, 0.0, 3.0);  // at the origin, 0.5 m ahead of the CG
  on_child.force = Eigen::Vector3d(0.0, 0.0, 1.0);
  const std::vector<snapshot::FlightRow> rows =
      flight.record(0, 0.0, {on_body, on_child}, states, tree.parents(), true);
  ASSERT_EQ(rows.size(), 1U);
  // r x F: body (-0.5, 0, 0) x (0, 0, 3) = (0, 1.5, 0); child (0, 2, 0) x (0, 0, 1) = (2, 0, 0).
  const Eigen::Vector3d expected(2.0, 1.5, 0.0);
  std::printf("[measured] moment about the CG (%g, %g, %g) N m, expected (2, 1.5, 0)\n", rows[0].moment.x(),
              rows[0].moment.y(), rows[0].moment.z());
  EXPECT_LE((rows[0].moment - expected).norm(), 1e-14);
  EXPECT_LE((rows[0].force - Eigen::Vector3d(0.0, 0.0, 4.0)).norm(), 1e-14);
  EXPECT_NEAR(rows[0].load_factor.z(), 4.0 / 9.80665, 1e-14);
}

// A flight restored from its rows (as flight.csv holds them) takes the next step bit for bit.
TEST(FreeFlightCoupling, RestoreRepeatsTheNextStep) {
  BodySpec b = roll_body(0.3);
  b.free.translation = {true, true, true};
  b.free.rotation = {true, true, true};
  b.free.gravity = 9.80665;
  b.free.inertia << 2.0, 0.0, -0.2, 0.0, 3.0, 0.0, -0.2, 0.0, 4.0;
  b.free.rates = Eigen::Vector3d(0.3, -0.1, 0.2);
  const std::vector<BodySpec> bodies{b};
  FreeFlight a(bodies, 0.01);
  KinematicTree tree(bodies);
  std::vector<snapshot::FlightRow> rows;
  const double dt = 0.01;
  for (int k = 0; k < 5; ++k) {
    a.place(tree);
    const std::vector<FrameState> s = tree.states(0.0);
    Resultant r;
    r.force = Eigen::Vector3d(0.1 * k, -0.2, 9.0 + std::sin(k));
    r.moment = Eigen::Vector3d(0.05, -0.03 * k, 0.01);
    for (snapshot::FlightRow& row : a.record(k, k * dt, {r}, s, tree.parents(), k > 0)) rows.push_back(row);
    if (k < 4) a.advance(k * dt, dt);
  }
  FreeFlight restored(bodies, 0.01);
  restored.restore(rows, 4, "flight.csv");
  a.advance(4 * dt, dt);
  restored.advance(4 * dt, dt);
  KinematicTree ta(bodies), tb(bodies);
  a.place(ta);
  restored.place(tb);
  const FrameState sa = ta.states(0.0)[0], sb = tb.states(0.0)[0];
  EXPECT_EQ(sa.pose.translation, sb.pose.translation);
  EXPECT_EQ(sa.pose.rotation, sb.pose.rotation);
  EXPECT_EQ(sa.velocity, sb.velocity);
  EXPECT_EQ(sa.angular_velocity, sb.angular_velocity);
  EXPECT_TRUE(restored.place_at_step(2, tb));
  EXPECT_FALSE(restored.place_at_step(7, tb));
}

}  // namespace
}  // namespace upanel::solver
