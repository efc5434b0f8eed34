// Rotor-disk downwash (rotor_downwash.hpp).
#include "solver/rotor_downwash.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace upanel::solver {

Eigen::Vector3d momentum_downwash(const DownwashSpec& dw, const FrameState& fs, const Eigen::Vector3d& freestream) {
  const Eigen::Vector3d hub = fs.pose.apply(dw.hub);
  const Eigen::Vector3d axis = fs.pose.rotation * dw.axis;
  const Eigen::Vector3d air = freestream - fs.point_velocity(hub);  // air relative to the hub
  const double ct = std::abs(dw.thrust_coefficient);
  const double mu = (air - air.dot(axis) * axis).norm() / dw.tip_speed;
  const double lambda_c = -air.dot(axis) / dw.tip_speed;
  // Newton on f(l) = l - CT / (2 sqrt(mu^2 + (lambda_c + l)^2)) from the hover value: f is
  // increasing for l > -lambda_c, so the iteration converges monotonically for climb and descent
  // outside the vortex-ring state (documented limit: lambda_c + lambda_i > 0).
  double li = std::sqrt(0.5 * ct);
  for (int it = 0; it < 50 && ct > 0.0; ++it) {
    const double s2 = mu * mu + (lambda_c + li) * (lambda_c + li);
    const double s = std::sqrt(std::max(s2, 1e-300));
    const double f = li - ct / (2.0 * s);
    const double df = 1.0 + ct * (lambda_c + li) / (2.0 * s2 * s);
    const double next = std::max(li - f / df, 0.0);
    if (std::abs(next - li) <= 1e-14 * std::max(1.0, li)) {
      li = next;
      break;
    }
    li = next;
  }
  const double sense = dw.thrust_coefficient >= 0.0 ? 1.0 : -1.0;
  return -sense * dw.factor * li * dw.tip_speed * axis;
}

void add_rotor_downwash(const DownwashSpec& dw, const FrameState& fs, const Eigen::Vector3d& freestream,
                        const kernels::PanelSet& panels, int offset, int count, Eigen::MatrixX3d& kinematic,
                        Eigen::VectorXd& sigma) {
  if (!dw.enabled || dw.radius <= 0.0 || dw.tip_speed <= 0.0) return;
  const Eigen::Vector3d v_down = momentum_downwash(dw, fs, freestream);
  const Eigen::Vector3d hub = fs.pose.apply(dw.hub);
  const Eigen::Vector3d axis = fs.pose.rotation * dw.axis;
  for (int f = 0; f < count; ++f) {
    const int i = offset + f;
    const Eigen::Vector3d d = panels.centroid.row(i).transpose() - hub;
    const double below = -d.dot(axis);
    if (below <= 0.0 || (d + below * axis).norm() > dw.radius) continue;
    kinematic.row(i) -= v_down.transpose();
    sigma(i) -= v_down.dot(panels.normal.row(i).transpose());
  }
}

}  // namespace upanel::solver
