// Poses, Euler angles and point velocities.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "common/errors.hpp"
#include "solver/geometry/attitude.hpp"
#include "solver/kinematics.hpp"

namespace upanel {
namespace {

constexpr double kRoundOff = 1e-12;  // exact operations on unit-size numbers

TEST(Kinematics, PositivePitchRaisesTheNose) {
  // Body axes x aft, z up: the nose is at -x; +5 deg pitch must move it up.
  const Eigen::Matrix3d r = geometry::rotation_from_euler_deg(Eigen::Vector3d(0.0, 5.0, 0.0));
  const Eigen::Vector3d nose = r * Eigen::Vector3d(-1.0, 0.0, 0.0);
  EXPECT_GT(nose.z(), 0.0);
  EXPECT_NEAR(nose.z(), std::sin(5.0 * std::numbers::pi / 180.0), kRoundOff);
}

TEST(Kinematics, EulerOrderIsYawPitchRoll) {
  const Eigen::Vector3d angles(10.0, 20.0, 30.0);
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(30 * k, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(20 * k, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(10 * k, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_LE((geometry::rotation_from_euler_deg(angles) - expected).norm(), kRoundOff);
}

TEST(Kinematics, ComposeAndInverse) {
  solver::Pose a, b;
  a.rotation = geometry::rotation_from_euler_deg(Eigen::Vector3d(3, -7, 40));
  a.translation = Eigen::Vector3d(1, 2, 3);
  b.rotation = geometry::rotation_from_euler_deg(Eigen::Vector3d(-20, 5, 11));
  b.translation = Eigen::Vector3d(-4, 0.5, 2);
  const Eigen::Vector3d p(0.3, -0.2, 0.9);
  EXPECT_LE((a.compose(b).apply(p) - a.apply(b.apply(p))).norm(), kRoundOff);
  EXPECT_LE((a.inverse().apply(a.apply(p)) - p).norm(), kRoundOff);
}

TEST(Kinematics, ConstantVelocityMotion) {
  solver::Placement pl;
  pl.position = Eigen::Vector3d(1, 2, 3);
  solver::MotionSpec m;
  m.velocity = Eigen::Vector3d(-10, 0, 1);
  const solver::FrameState s = solver::relative_state(pl, m, 2.0);
  EXPECT_LE((s.pose.translation - Eigen::Vector3d(-19, 2, 5)).norm(), kRoundOff);
  EXPECT_LE((s.point_velocity(Eigen::Vector3d(5, 5, 5)) - m.velocity).norm(), kRoundOff);
}

/// Central differences of positions and attitudes of a tree of moving frames must equal the
/// analytic point velocities and angular velocities (paper eq. 3: V = V0 + Omega x r).
TEST(Kinematics, TreeVelocitiesMatchFiniteDifferences) {
  // h = 1e-5 s: the central-difference error ~ h^2 |d3x/dt3| ~ 1e-10 * 1e3 for these rates.
  constexpr double kTolerance = 1e-6;
  std::vector<solver::BodySpec> bodies(3);
  bodies[0].name = "fuselage";
  bodies[0].placement.position = Eigen::Vector3d(3, -1, 2);
  bodies[0].placement.attitude_deg = Eigen::Vector3d(2, -12, 30);
  bodies[0].motion.velocity = Eigen::Vector3d(-20, 1, 0.5);
  solver::Oscillation heave;
  heave.kind = solver::Oscillation::Kind::Heave;
  heave.direction = Eigen::Vector3d(0, 0, 1);
  heave.amplitude = 0.3;
  heave.frequency_hz = 1.5;
  heave.phase_deg = 20;
  bodies[0].motion.oscillations.push_back(heave);
  bodies[1].name = "rotor";
  bodies[1].parent = "fuselage";
  bodies[1].placement.position = Eigen::Vector3d(1, 0, 1.2);
  bodies[1].placement.attitude_deg = Eigen::Vector3d(0, 5, 0);
  bodies[1].motion.rotation_rate_deg_s = 720;
  bodies[1].motion.rotation_axis = Eigen::Vector3d(0, 0, 1);
  bodies[1].motion.rotation_point = Eigen::Vector3d(0.1, 0, 0);
  bodies[2].name = "blade_flap";
  bodies[2].parent = "rotor";
  solver::Oscillation pitch;
  pitch.kind = solver::Oscillation::Kind::Pitch;
  pitch.direction = Eigen::Vector3d(0, 1, 0);
  pitch.point = Eigen::Vector3d(0.25, 2, 0);
  pitch.amplitude = 8;
  pitch.frequency_hz = 2;
  bodies[2].motion.oscillations.push_back(pitch);
  bodies[2].motion.path = {{0.0, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0)},
                           {1.0, Eigen::Vector3d(0.5, 0.2, 0), Eigen::Vector3d(3, 6, -9)}};
  const solver::KinematicTree tree(bodies);
  const double t = 0.37, h = 1e-5;
  const std::vector<solver::FrameState> s0 = tree.states(t), sm = tree.states(t - h), sp = tree.states(t + h);
  const Eigen::Vector3d x_body(0.4, 2.5, -0.1);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Eigen::Vector3d fd = (sp[b].pose.apply(x_body) - sm[b].pose.apply(x_body)) / (2 * h);
    const Eigen::Vector3d v = s0[b].point_velocity(s0[b].pose.apply(x_body));
    const Eigen::AngleAxisd dr(sp[b].pose.rotation * sm[b].pose.rotation.transpose());
    const Eigen::Vector3d w_fd = dr.angle() * dr.axis() / (2 * h);
    std::printf("%-10s |V - V_fd| = %.2e, |Omega - Omega_fd| = %.2e (tolerance %.0e)\n", bodies[b].name.c_str(),
                (v - fd).norm(), (s0[b].angular_velocity - w_fd).norm(), kTolerance);
    EXPECT_LE((v - fd).norm(), kTolerance * std::max(1.0, fd.norm())) << bodies[b].name;
    EXPECT_LE((s0[b].angular_velocity - w_fd).norm(), kTolerance * std::max(1.0, w_fd.norm())) << bodies[b].name;
  }
}

TEST(Kinematics, SpinAboutOffsetPointKeepsThatPointFixed) {
  solver::Placement pl;
  solver::MotionSpec m;
  m.rotation_rate_deg_s = 90;
  m.rotation_axis = Eigen::Vector3d(0, 0, 1);
  m.rotation_point = Eigen::Vector3d(1, 0, 0);
  const solver::FrameState s = solver::relative_state(pl, m, 1.0);  // a quarter turn
  EXPECT_LE((s.pose.apply(Eigen::Vector3d(1, 0, 0)) - Eigen::Vector3d(1, 0, 0)).norm(), kRoundOff);
  EXPECT_LE((s.pose.apply(Eigen::Vector3d(2, 0, 0)) - Eigen::Vector3d(1, 1, 0)).norm(), kRoundOff);
  EXPECT_LE(s.point_velocity(s.pose.apply(Eigen::Vector3d(1, 0, 0))).norm(), kRoundOff);
}

TEST(Kinematics, PathHoldsEndRowsAndInterpolates) {
  solver::MotionSpec m;
  m.path = {{1.0, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Zero()},
            {3.0, Eigen::Vector3d(4, 0, 0), Eigen::Vector3d::Zero()}};
  const solver::Placement pl;
  EXPECT_LE((solver::relative_state(pl, m, 0.0).pose.translation).norm(), kRoundOff);
  EXPECT_LE((solver::relative_state(pl, m, 2.0).pose.translation - Eigen::Vector3d(2, 0, 0)).norm(), kRoundOff);
  EXPECT_LE((solver::relative_state(pl, m, 2.0).velocity - Eigen::Vector3d(2, 0, 0)).norm(), kRoundOff);
  EXPECT_LE((solver::relative_state(pl, m, 9.0).pose.translation - Eigen::Vector3d(4, 0, 0)).norm(), kRoundOff);
  EXPECT_LE(solver::relative_state(pl, m, 9.0).velocity.norm(), kRoundOff);
}

TEST(Kinematics, CyclesAndUnknownParentsAreInputErrors) {
  std::vector<solver::BodySpec> bodies(2);
  bodies[0].name = "a";
  bodies[0].parent = "b";
  bodies[1].name = "b";
  bodies[1].parent = "a";
  EXPECT_THROW(solver::KinematicTree{bodies}, InputError);
  bodies[1].parent = "nobody";
  EXPECT_THROW(solver::KinematicTree{bodies}, InputError);
}

}  // namespace
}  // namespace upanel
