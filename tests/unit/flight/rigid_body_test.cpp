// Unit tests of the flight module (solver/flight/rigid_body): the RK4 integration of the
// Newton-Euler equations against closed forms, conserved quantities and the observed order, and
// the mass-property checks. Each test prints what it measured ([measured] lines).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "solver/flight/rigid_body.hpp"

namespace upanel {
namespace {

using flight::DegreesOfFreedom;
using flight::Loads;
using flight::MassProperties;
using flight::RigidBody;
using flight::RigidBodyState;

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Round-off of one RK4 step on numbers of size S: the update x + dt/6 (k1 + 2 k2 + 2 k3 + k4)
/// rounds a handful of times, each within half an ulp of S; 4 eps S per step bounds it, and
/// steps accumulate at worst linearly.
constexpr double kRoundOffPerStep = 4.0 * kEps;

/// The observed order of a fourth-order method from errors at dt and dt/2 is 4 plus the share of
/// the next term (dt^5). At the finest pair of steps here (omega dt = 0.02 -> 0.01) that share
/// is a few tenths at most; at coarser steps it is more, mostly in the energy near a stable
/// axis, where the motion is almost a linear oscillation and RK4's dt^4 error is in its phase,
/// which leaves the energy alone, while its amplitude error is dt^5. So the finest pair is held
/// to [3.5, 4.5] and the coarser one is printed.
constexpr double kOrderLow = 3.5;
constexpr double kOrderHigh = 4.5;

MassProperties principal_body(double ixx, double iyy, double izz, double mass = 1.0) {
  MassProperties m;
  m.mass = mass;
  m.inertia = Eigen::Vector3d(ixx, iyy, izz).asDiagonal();
  return m;
}

Loads no_loads(double, const RigidBodyState&) { return {}; }

// ---------------------------------------------------------------------------------------------
// Ballistic flight: x(t) = x0 + v0 t + g t^2 / 2. The right-hand side of v is constant and of x
// linear in t, so every RK4 stage is exact and the only error is round-off.

TEST(FlightBallistic, FollowsTheParabolaToRoundOff) {
  const Eigen::Vector3d g(0.0, 0.0, -flight::kStandardGravity);
  const RigidBody body(principal_body(1.0, 2.0, 3.0, 2.5), DegreesOfFreedom::all(), g);
  RigidBodyState s0;
  s0.position = {1.0, -2.0, 3.0};
  s0.velocity = {-20.0, 3.0, 25.0};
  s0.rates = {0.3, -0.2, 0.5};  // a tumble, which must not reach the translation
  const double dt = 0.01;
  const int steps = 600;
  const double t = steps * dt;
  const RigidBodyState s = body.integrate(0.0, dt, steps, s0, no_loads);

  const Eigen::Vector3d x_exact = s0.position + s0.velocity * t + 0.5 * g * t * t;
  const Eigen::Vector3d v_exact = s0.velocity + g * t;
  const double x_error = (s.position - x_exact).norm();
  const double v_error = (s.velocity - v_exact).norm();
  // Positions up to |x| ~ 120 m over 600 steps (and velocities ~ 40 m/s).
  const double x_scale = std::max(s0.position.norm(), x_exact.norm());
  const double v_scale = std::max(s0.velocity.norm(), v_exact.norm());
  const double x_tolerance = kRoundOffPerStep * steps * x_scale;
  const double v_tolerance = kRoundOffPerStep * steps * v_scale;
  std::printf(
      "[measured] ballistic, %d RK4 steps of %g s: |x - parabola| = %.2e m (tolerance %.1e), |v - exact| = %.2e m/s "
      "(tolerance %.1e)\n",
      steps, dt, x_error, x_tolerance, v_error, v_tolerance);
  EXPECT_LE(x_error, x_tolerance);
  EXPECT_LE(v_error, v_tolerance);
  EXPECT_NEAR(s.attitude.norm(), 1.0, 4 * kEps);
}

// ---------------------------------------------------------------------------------------------
// Torque-free asymmetric body: kinetic energy and the world-axis angular momentum are constants
// of the exact motion, so their drift is the integrator's error, and it must fall as dt^4.

/// Largest relative departures from the starting values over a run.
struct Drift {
  double energy = 0.0;     ///< max |T - T(0)| / T(0)
  double momentum = 0.0;   ///< max |H_world - H_world(0)| / |H_world(0)|, the vector: attitude included
  double magnitude = 0.0;  ///< max ||H_world| - |H_world(0)|| / |H_world(0)|
};

Drift torque_free_drift(const MassProperties& m, const Eigen::Vector3d& w0, double t_end, double dt) {
  const RigidBody body(m);
  RigidBodyState s0;
  s0.rates = w0;
  const int steps = static_cast<int>(std::lround(t_end / dt));
  const double e0 = flight::kinetic_energy(m, s0);
  const Eigen::Vector3d h0 = flight::angular_momentum_world(m, s0);
  Drift d;
  // The largest departure over the run, not the one at the end, which can pass through zero.
  (void)body.integrate(0.0, dt, steps, s0, no_loads, [&](double, const RigidBodyState& s) {
    const Eigen::Vector3d h = flight::angular_momentum_world(m, s);
    d.energy = std::max(d.energy, std::abs(flight::kinetic_energy(m, s) - e0) / e0);
    d.momentum = std::max(d.momentum, (h - h0).norm() / h0.norm());
    d.magnitude = std::max(d.magnitude, std::abs(h.norm() - h0.norm()) / h0.norm());
  });
  return d;
}

struct TorqueFreeCase {
  const char* name;
  MassProperties mass;
  Eigen::Vector3d rates;
};

/// What the finest step must reach: RK4's relative error after a time T at angular frequency
/// omega is about omega T (omega dt)^4 / 120 (R(z) / e^z = 1 - z^5 / 120 per step, T / dt steps):
/// 20 x 1e-8 / 120 = 1.7e-9 at omega = 2 rad/s, dt = 0.005, T = 10 s. The Euler equations couple
/// the rates through (I_j - I_k) / I_i, at most 1 here, so they do not raise that estimate.
constexpr double kConservationTolerance = 1.7e-9;

TEST(FlightTorqueFree, ConservesEnergyAndMomentumToFourthOrder) {
  // A general tensor: principal moments 1, 2, 3 in axes turned off the body axes, so the
  // products of inertia are not zero and the full 3x3 Euler equations are exercised.
  MassProperties tilted = principal_body(1.0, 2.0, 3.0);
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  tilted.inertia = turn * tilted.inertia * turn.transpose();
  const std::vector<TorqueFreeCase> cases = {
      {"near minor axis (I = 1)", principal_body(1.0, 2.0, 3.0), {2.0, 0.3, 0.2}},
      {"near major axis (I = 3)", principal_body(1.0, 2.0, 3.0), {0.2, 0.3, 2.0}},
      {"products of inertia", tilted, turn * Eigen::Vector3d(0.4, 0.3, 2.0)},
  };
  const double t_end = 10.0;
  const std::vector<double> dts = {0.02, 0.01, 0.005};
  for (const TorqueFreeCase& c : cases) {
    std::vector<Drift> drift;
    for (double dt : dts) drift.push_back(torque_free_drift(c.mass, c.rates, t_end, dt));
    for (std::size_t k = 0; k + 1 < dts.size(); ++k) {
      const Drift& a = drift[k];
      const Drift& b = drift[k + 1];
      const double order_energy = std::log2(a.energy / b.energy);
      const double order_momentum = std::log2(a.momentum / b.momentum);
      const double order_magnitude = std::log2(a.magnitude / b.magnitude);
      std::printf(
          "[measured] torque-free %-24s dt %.3f -> %.3f: energy %.2e -> %.2e (order %.2f), "
          "|H - H0|/|H0| %.2e -> %.2e (order %.2f), ||H| - |H0||/|H0| %.2e -> %.2e (order %.2f)\n",
          c.name, dts[k], dts[k + 1], a.energy, b.energy, order_energy, a.momentum, b.momentum, order_momentum,
          a.magnitude, b.magnitude, order_magnitude);
      if (k + 2 != dts.size()) continue;  // the finest pair only, see kOrderLow
      for (const double order : {order_energy, order_momentum, order_magnitude}) {
        EXPECT_GE(order, kOrderLow) << c.name;
        EXPECT_LE(order, kOrderHigh) << c.name;
      }
      EXPECT_LE(b.energy, kConservationTolerance) << c.name;
      EXPECT_LE(b.momentum, kConservationTolerance) << c.name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The tennis-racket (Dzhanibekov) theorem: spin about the intermediate principal axis is
// unstable, about the major and minor axes stable. Linearised about w = (0, W, 0) with
// I = diag(1, 2, 3), w_x'' = W^2 (I2 - I1)(I3 - I2) / (I1 I3) w_x: growth at W / sqrt(3).

/// The early growth rate is read off the perturbation between 2 s and 5 s: the decaying mode
/// (e^{-lambda t}) is down to about e^{-2 lambda 2 s} = 1 % of the growing one at 2 s, which
/// shifts a rate read over 3 s by a few tenths of a per cent; the perturbation is still below
/// 3 % of the spin at 5 s, so the nonlinear terms change the rate by less than 0.1 %. 2 % covers
/// both.
constexpr double kGrowthRateTolerance = 0.02;

/// A stable spin keeps its perturbation on a small ellipse: with I = 1, 2, 3 its axes differ by
/// the square root of a ratio of inertia differences (at most sqrt(3) here) times the starting
/// size, so 10 times the start is bounded with room; unstable growth is 10^4 times.
constexpr double kBoundedFactor = 10.0;

TEST(FlightTorqueFree, IntermediateAxisSpinFlipsMajorAndMinorStayBounded) {
  const MassProperties m = principal_body(1.0, 2.0, 3.0);
  const RigidBody body(m);
  const double spin = 2.0, perturbation = 1e-4, dt = 0.005;
  const int steps = 6000;  // 30 s, about 10 e-foldings of the unstable mode
  const double lambda = spin * std::sqrt((2.0 - 1.0) * (3.0 - 2.0) / (1.0 * 3.0));

  for (int axis = 0; axis < 3; ++axis) {
    RigidBodyState s0;
    s0.rates = Eigen::Vector3d::Constant(perturbation);
    s0.rates(axis) = spin;
    double largest_off_axis = 0.0, smallest_spin = spin, off_at_2 = 0.0, off_at_5 = 0.0;
    (void)body.integrate(0.0, dt, steps, s0, no_loads, [&](double t, const RigidBodyState& s) {
      Eigen::Vector3d off = s.rates;
      off(axis) = 0.0;
      largest_off_axis = std::max(largest_off_axis, off.norm());
      smallest_spin = std::min(smallest_spin, s.rates(axis));
      if (std::abs(t - 2.0) < 0.5 * dt) off_at_2 = off.norm();
      if (std::abs(t - 5.0) < 0.5 * dt) off_at_5 = off.norm();
    });
    const double start = std::sqrt(2.0) * perturbation;
    std::printf(
        "[measured] spin about axis %d (I = %g): largest off-axis rate %.2e rad/s (%.3g x start), "
        "smallest spin component %.4f rad/s\n",
        axis, m.inertia(axis, axis), largest_off_axis, largest_off_axis / start, smallest_spin);
    if (axis == 1) {
      const double growth = std::log(off_at_5 / off_at_2) / 3.0;
      std::printf(
          "[measured] intermediate axis: growth rate %.5f 1/s, linear theory W/sqrt(3) = %.5f 1/s, "
          "relative error %.2e (tolerance %.0e)\n",
          growth, lambda, std::abs(growth / lambda - 1.0), kGrowthRateTolerance);
      EXPECT_NEAR(growth / lambda, 1.0, kGrowthRateTolerance);
      // The flip: the spin component reverses (to about -W, not just a wobble through zero).
      EXPECT_LT(smallest_spin, -0.9 * spin);
    } else {
      EXPECT_LT(largest_off_axis, kBoundedFactor * start);
      EXPECT_GT(smallest_spin, 0.99 * spin);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Roll subsidence: only roll free, L = L_p p, so I_xx dp/dt = L_p p and p = p0 exp(L_p t / I_xx).
// The body has a product of inertia I_xz (as aircraft do), a forward speed, gravity and pitch and
// yaw moments, none of which may reach the constrained degrees of freedom.

TEST(FlightRollSubsidence, FollowsTheExponentialWithOnlyRollFree) {
  MassProperties m = principal_body(2.0, 5.0, 6.0, 40.0);
  m.inertia(0, 2) = m.inertia(2, 0) = -0.4;
  const double l_p = -3.0;  // N m s
  const double lambda = l_p / m.inertia(0, 0);
  const RigidBody body(m, DegreesOfFreedom::roll_only(), Eigen::Vector3d(0.0, 0.0, -flight::kStandardGravity));
  RigidBodyState s0;
  s0.velocity = {-30.0, 0.0, 0.0};  // forward flight (x aft)
  s0.rates = {1.5, 0.0, 0.0};
  const auto loads = [&](double, const RigidBodyState& s) {
    Loads l;
    l.force = {5.0, -2.0, 100.0};
    l.moment = {l_p * s.rates.x(), 7.0, -4.0};
    return l;
  };
  const double dt = 0.02;
  const int steps = 150;  // 3 s: 4.5 time constants I_xx / |L_p|
  const double t = steps * dt;
  double worst = 0.0;
  const RigidBodyState s = body.integrate(0.0, dt, steps, s0, loads, [&](double ti, const RigidBodyState& si) {
    worst = std::max(worst, std::abs(si.rates.x() / (s0.rates.x() * std::exp(lambda * ti)) - 1.0));
  });
  // RK4 multiplies p by R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 per step, z = lambda dt, against
  // e^z; R(z) / e^z = 1 - z^5/120 + O(z^6), so after n steps p is off by a relative n z^5 / 120 =
  // lambda t z^4 / 120, largest at the end; twice that allows for the O(z^6) terms (z = -0.03).
  const double z = lambda * dt;
  const double tolerance = 2.0 * std::abs(lambda * t * std::pow(z, 4) / 120.0);
  const double rk4_factor = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
  const double predicted = std::abs(std::pow(rk4_factor / std::exp(z), steps) - 1.0);
  std::printf(
      "[measured] roll subsidence, L_p/I_xx = %g 1/s, %d steps of %g s: largest |p/p_exact - 1| %.3e "
      "(RK4's (R(z)/e^z)^n - 1 = %.3e; tolerance 2 |lambda t (lambda dt)^4 / 120| = %.2e)\n",
      lambda, steps, dt, worst, predicted, tolerance);
  EXPECT_LE(worst, tolerance);
  // The constrained degrees of freedom keep their starting rates exactly.
  EXPECT_EQ(s.velocity, s0.velocity);
  EXPECT_EQ(s.rates.y(), 0.0);
  EXPECT_EQ(s.rates.z(), 0.0);
  // The position follows the constant velocity, the attitude a pure roll.
  const double x_scale = s0.velocity.norm() * t;  // the distance flown, 90 m
  EXPECT_NEAR((s.position - s0.velocity * t).norm(), 0.0, kRoundOffPerStep * steps * x_scale);
  const Eigen::Vector3d angles = flight::euler_angles_rad(s.attitude);
  const double roll_exact = s0.rates.x() * std::expm1(lambda * t) / lambda;
  const double roll_error = std::abs(angles.x() - roll_exact);
  std::printf(
      "[measured] roll angle %.10f rad, exact p0 (e^{lambda t} - 1) / lambda = %.10f rad, error %.2e rad "
      "(tolerance %.2e rad)\n",
      angles.x(), roll_exact, roll_error, tolerance * std::abs(roll_exact));
  EXPECT_LE(roll_error, tolerance * std::abs(roll_exact));
  EXPECT_NEAR(angles.y(), 0.0, 1e-15);
  EXPECT_NEAR(angles.z(), 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Conventions: the quaternion turns body into world vectors, rates are in body axes, Euler
// angles are ZYX, the load factor is the body-axis force over the weight.

/// Round-off of a handful of trigonometric and quaternion operations on O(1) numbers.
constexpr double kAngleRoundOff = 1e-13;

TEST(FlightConventions, EulerAnglesInvertTheZyxRotation) {
  const std::vector<Eigen::Vector3d> angles = {
      {0.3, -0.2, 1.1}, {-2.5, 1.2, -3.0}, {0.0, 0.0, 0.0}, {3.0, -1.5, 0.1}, {0.1, 0.7, 2.9}};
  double worst = 0.0;
  for (const Eigen::Vector3d& a : angles) {
    const Eigen::Quaterniond q = Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX());
    worst = std::max(worst, (flight::euler_angles_rad(q) - a).cwiseAbs().maxCoeff());
  }
  std::printf("[measured] Euler angles of Rz Ry Rx: largest error %.1e rad\n", worst);
  EXPECT_LE(worst, kAngleRoundOff);
  // Gimbal lock: pitch +90 deg, roll and yaw merge into yaw - roll.
  const Eigen::Quaterniond locked = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d l = flight::euler_angles_rad(locked);
  EXPECT_EQ(l.x(), 0.0);
  EXPECT_NEAR(l.y(), std::numbers::pi / 2, 1e-7);  // asin near 1 loses half the digits
  EXPECT_NEAR(l.z(), 0.3, kAngleRoundOff);
}

TEST(FlightConventions, BodyRatesTurnTheBodyAboutItsOwnAxes) {
  // Yawed 90 deg first, then rolling at 1 rad/s about the body x axis (world y after the yaw):
  // the attitude after t is Rz(90 deg) Rx(t), not Rx(t) Rz(90 deg).
  const RigidBody body(principal_body(2.0, 2.0, 2.0));  // spherical: constant rates, no coupling
  RigidBodyState s0;
  s0.attitude = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ());
  s0.rates = {1.0, 0.0, 0.0};
  const double dt = 0.01;
  const int steps = 100;
  const RigidBodyState s = body.integrate(0.0, dt, steps, s0, no_loads);
  const Eigen::Quaterniond exact = s0.attitude * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX());
  const double error = s.attitude.angularDistance(exact);
  // The quaternion ODE at constant w is linear with eigenvalues +-i |w| / 2; RK4's phase error is
  // z^5 / 120 per step, z = |w| dt / 2 = 0.005: 2.6e-12 in the half-angle after 100 steps, 5.2e-12
  // in the angle; 1e-11 is twice that.
  std::printf("[measured] constant body roll rate after a yaw: attitude error %.2e rad\n", error);
  EXPECT_LE(error, 1e-11);
  const Eigen::Vector3d angles = flight::euler_angles_rad(s.attitude);
  EXPECT_NEAR(angles.x(), 1.0, 1e-11);
  EXPECT_NEAR(angles.z(), std::numbers::pi / 2, 1e-11);
}

TEST(FlightConventions, LoadFactorIsBodyForceOverWeight) {
  const MassProperties m = principal_body(1.0, 2.0, 3.0, 1200.0);
  const double weight = m.mass * flight::kStandardGravity;
  RigidBodyState level;
  EXPECT_NEAR(flight::load_factor(m, level, {0.0, 0.0, weight}).z(), 1.0, kAngleRoundOff);
  // A level coordinated turn at 60 deg bank: lift along the body z axis, of 1 / cos(60 deg)
  // weights, so its vertical part carries the weight; n_z = 2.
  RigidBodyState banked;
  banked.attitude = Eigen::AngleAxisd(std::numbers::pi / 3, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d lift_world = banked.attitude * Eigen::Vector3d(0.0, 0.0, 2.0 * weight);
  EXPECT_NEAR(lift_world.z(), weight, 1e-9 * weight);
  const Eigen::Vector3d n = flight::load_factor(m, banked, lift_world);
  std::printf("[measured] 60 deg banked turn: load factor (%.15f, %.15f, %.15f)\n", n.x(), n.y(), n.z());
  EXPECT_NEAR(n.z(), 2.0, kAngleRoundOff);
  EXPECT_NEAR(n.x(), 0.0, kAngleRoundOff);
  EXPECT_NEAR(n.y(), 0.0, kAngleRoundOff);
}

// ---------------------------------------------------------------------------------------------
// Mass properties: each bad value gets the sentence that names it and what was expected.

TEST(FlightMassProperties, BadValuesGetTheDocumentedMessages) {
  EXPECT_EQ(flight::check_mass_properties(principal_body(1.0, 2.0, 3.0)), "");
  // A flat plate is the triangle inequality's equality: real, and accepted.
  EXPECT_EQ(flight::check_mass_properties(principal_body(0.1, 0.2, 0.1 + 0.2)), "");

  EXPECT_EQ(flight::check_mass_properties(principal_body(1.0, 2.0, 3.0, -2.0)),
            "mass is -2 kg; expected a finite mass > 0");
  EXPECT_EQ(flight::check_mass_properties(principal_body(1.0, 2.0, 3.0, std::nan(""))),
            "mass is nan kg; expected a finite mass > 0");

  MassProperties asymmetric = principal_body(1.0, 2.0, 3.0);
  asymmetric.inertia(0, 2) = -0.3;
  asymmetric.inertia(2, 0) = 0.3;
  EXPECT_EQ(flight::check_mass_properties(asymmetric),
            "inertia is not symmetric: I_xz = -0.3 kg m^2 but I_zx = 0.3 kg m^2; expected a symmetric tensor "
            "(each product of inertia appears twice, equal)");

  MassProperties indefinite = principal_body(1.0, 2.0, 3.0);
  indefinite.inertia(0, 1) = indefinite.inertia(1, 0) = 2.0;  // eigenvalues 1.5 -+ sqrt(4.25), 3
  const std::string indefinite_message = flight::check_mass_properties(indefinite);
  EXPECT_EQ(indefinite_message,
            "inertia is not positive definite: principal moments -0.561553, 3, 3.56155 kg m^2; expected all three > 0 "
            "(a zero moment is all the mass on one line, a negative one no mass at all)");
  EXPECT_EQ(flight::check_mass_properties(principal_body(0.0, 2.0, 3.0)),
            "inertia is not positive definite: principal moments 0, 2, 3 kg m^2; expected all three > 0 "
            "(a zero moment is all the mass on one line, a negative one no mass at all)");

  EXPECT_EQ(flight::check_mass_properties(principal_body(1.0, 2.0, 5.0)),
            "inertia violates the triangle inequality: the largest principal moment 5 kg m^2 exceeds the sum of the "
            "other two, 1 + 2 = 3 kg m^2; expected each principal moment <= the sum of the other two (principal "
            "moments 1, 2, 5 kg m^2)");

  MassProperties infinite = principal_body(1.0, 2.0, 3.0);
  infinite.inertia(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(flight::check_mass_properties(infinite), "inertia I_yy is inf; expected a finite number");

  // The body refuses them with the same sentence.
  try {
    const RigidBody body(principal_body(1.0, 2.0, 5.0));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle inequality"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace upanel
