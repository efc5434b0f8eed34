// Attitude angles of frames: roll, pitch, yaw [deg] and the rotation they stand for.
#pragma once

#include <Eigen/Core>

namespace upanel::geometry {

/// Rotation matrix (child to parent) of roll phi, pitch theta, yaw psi [deg]:
/// R = Rz(psi) Ry(theta) Rx(phi) (docs/case-format.md conventions; body axes x aft, y starboard,
/// z up, so positive pitch is nose up).
[[nodiscard]] Eigen::Matrix3d rotation_from_euler_deg(const Eigen::Vector3d& roll_pitch_yaw_deg);

/// [roll, pitch, yaw] [deg] of a rotation matrix (child to parent), inverse of
/// rotation_from_euler_deg; pitch in [-90, 90].
[[nodiscard]] Eigen::Vector3d attitude_from_rotation(const Eigen::Matrix3d& rotation);

}  // namespace upanel::geometry
