// Rigid poses, Euler-angle rotations and the prescribed motion of body frames.
#include "solver/kinematics.hpp"

#include <numbers>

namespace upanel {

Pose Pose::compose(const Pose& child) const {
  Pose p;
  p.rotation = rotation * child.rotation;
  p.translation = rotation * child.translation + translation;
  return p;
}

Pose Pose::inverse() const {
  Pose p;
  p.rotation = rotation.transpose();
  p.translation = -(p.rotation * translation);
  return p;
}

Eigen::Matrix3d rotation_from_euler_deg(const Eigen::Vector3d& roll_pitch_yaw_deg) {
  const double k = std::numbers::pi / 180.0;
  const Eigen::AngleAxisd rx(roll_pitch_yaw_deg.x() * k, Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd ry(roll_pitch_yaw_deg.y() * k, Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd rz(roll_pitch_yaw_deg.z() * k, Eigen::Vector3d::UnitZ());
  const Eigen::Matrix3d r = (rz * ry * rx).toRotationMatrix();
  return r;
}

Pose pose_from_placement(const Placement& placement) {
  Pose p;
  p.rotation = rotation_from_euler_deg(placement.attitude_deg);
  p.translation = placement.position;
  return p;
}

FrameState body_state(const Placement& placement, const MotionSpec& motion, double t) {
  FrameState s;
  s.pose = pose_from_placement(placement);
  s.pose.translation += motion.velocity * t;
  s.velocity = motion.velocity;
  return s;
}

}  // namespace upanel
