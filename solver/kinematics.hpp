// Frames and prescribed motion in the inertial frame of the still fluid (paper eqs. 2-3).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "solver/case_spec.hpp"

namespace upanel {

/// A rigid placement: world = rotation * local + translation.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< [m]

  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& local) const { return rotation * local + translation; }
  /// The pose of `child` (given relative to this frame) in this frame's parent.
  [[nodiscard]] Pose compose(const Pose& child) const;
  [[nodiscard]] Pose inverse() const;
};

/// Rotation from (roll, pitch, yaw) in degrees: R = Rz(yaw) Ry(pitch) Rx(roll), child -> parent.
[[nodiscard]] Eigen::Matrix3d rotation_from_euler_deg(const Eigen::Vector3d& roll_pitch_yaw_deg);

/// Pose of a placement spec.
[[nodiscard]] Pose pose_from_placement(const Placement& placement);

/// Rigid-body state of a frame at one instant, world frame: position and attitude, the
/// velocity of its origin V0 and its angular velocity Omega (paper eq. 3: V = V0 + Omega x r).
struct FrameState {
  Pose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< V0 [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< Omega [rad/s]

  /// Kinematic velocity [m/s] of the body point at world position `x` (paper eq. 3).
  [[nodiscard]] Eigen::Vector3d point_velocity(const Eigen::Vector3d& x) const {
    return velocity + angular_velocity.cross(x - pose.translation);
  }
};

/// State of a body with the given placement and motion at time t [s].
[[nodiscard]] FrameState body_state(const Placement& placement, const MotionSpec& motion, double t);

}  // namespace upanel
