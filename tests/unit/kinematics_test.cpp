// Poses, Euler angles and point velocities.
#include <gtest/gtest.h>

#include <numbers>

#include "solver/kinematics.hpp"

namespace upanel {
namespace {

constexpr double kRoundOff = 1e-12;  // exact operations on unit-size numbers

TEST(Kinematics, PositivePitchRaisesTheNose) {
  // Body axes x aft, z up: the nose is at -x; +5 deg pitch must move it up.
  const Eigen::Matrix3d r = rotation_from_euler_deg(Eigen::Vector3d(0.0, 5.0, 0.0));
  const Eigen::Vector3d nose = r * Eigen::Vector3d(-1.0, 0.0, 0.0);
  EXPECT_GT(nose.z(), 0.0);
  EXPECT_NEAR(nose.z(), std::sin(5.0 * std::numbers::pi / 180.0), kRoundOff);
}

TEST(Kinematics, EulerOrderIsYawPitchRoll) {
  const Eigen::Vector3d angles(10.0, 20.0, 30.0);
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(30 * k, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(20 * k, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(10 * k, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LE((rotation_from_euler_deg(angles) - expected).norm(), kRoundOff);
}

TEST(Kinematics, ComposeAndInverse) {
  Pose a, b;
  a.rotation = rotation_from_euler_deg(Eigen::Vector3d(3, -7, 40));
  a.translation = Eigen::Vector3d(1, 2, 3);
  b.rotation = rotation_from_euler_deg(Eigen::Vector3d(-20, 5, 11));
  b.translation = Eigen::Vector3d(-4, 0.5, 2);
  const Eigen::Vector3d p(0.3, -0.2, 0.9);
  EXPECT_LE((a.compose(b).apply(p) - a.apply(b.apply(p))).norm(), kRoundOff);
  EXPECT_LE((a.inverse().apply(a.apply(p)) - p).norm(), kRoundOff);
}

TEST(Kinematics, ConstantVelocityMotion) {
  Placement pl;
  pl.position = Eigen::Vector3d(1, 2, 3);
  MotionSpec m;
  m.velocity = Eigen::Vector3d(-10, 0, 1);
  const FrameState s = body_state(pl, m, 2.0);
  EXPECT_LE((s.pose.translation - Eigen::Vector3d(-19, 2, 5)).norm(), kRoundOff);
  EXPECT_LE((s.point_velocity(Eigen::Vector3d(5, 5, 5)) - m.velocity).norm(), kRoundOff);
}

}  // namespace
}  // namespace upanel
