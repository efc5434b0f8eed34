// The coupling of free flight to the time stepping (solver/free_flight.hpp), driven by
// closed-form loads in place of the panel solution: the order and the stability interval of the
// scheme it states, the moment carried to the centre of gravity, and a restore that repeats the
// next step bit for bit.
#include "solver/free_flight.hpp"

#include <gtest/gtest.h>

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
