// Attitude angles of frames and their rotation matrices.
#include "solver/geometry/attitude.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace upanel::geometry {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

Eigen::Matrix3d rotation_from_euler_deg(const Eigen::Vector3d& roll_pitch_yaw_deg) {
  const Eigen::AngleAxisd rx(roll_pitch_yaw_deg.x() * kDeg, Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd ry(roll_pitch_yaw_deg.y() * kDeg, Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd rz(roll_pitch_yaw_deg.z() * kDeg, Eigen::Vector3d::UnitZ());
  const Eigen::Matrix3d r = (rz * ry * rx).toRotationMatrix();
  return r;
}

Eigen::Vector3d attitude_from_rotation(const Eigen::Matrix3d& r) {
  // R = Rz(psi) Ry(theta) Rx(phi): R(2,0) = -sin(theta), R(2,1) = cos(theta) sin(phi),
  // R(2,2) = cos(theta) cos(phi), R(1,0) = sin(psi) cos(theta), R(0,0) = cos(psi) cos(theta).
  const double s = std::clamp(-r(2, 0), -1.0, 1.0);
  const double theta = std::asin(s);
  double phi = 0.0, psi = 0.0;
  if (std::abs(s) < 1.0 - 1e-12) {
    phi = std::atan2(r(2, 1), r(2, 2));
    psi = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only phi - psi (or phi + psi) is defined; put it all in psi.
    psi = std::atan2(-r(0, 1), r(1, 1));
  }
  auto clean = [](double deg) { return std::abs(deg) < 1e-12 ? 0.0 : deg; };
  return {clean(phi / kDeg), clean(theta / kDeg), clean(psi / kDeg)};
}

}  // namespace upanel::geometry
