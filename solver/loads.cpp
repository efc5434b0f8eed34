// Pressure integration, wind axes, coefficient normalisation and Trefftz-plane induced drag.
#include "solver/loads.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace upanel {

Resultant integrate_pressure(const Eigen::VectorXd& cp, const Eigen::VectorXd& q_ref, const Eigen::VectorXd& area,
                             const Eigen::MatrixX3d& normal, const Eigen::MatrixX3d& centroid,
                             const Eigen::Vector3d& moment_point) {
  Resultant r;
  for (Eigen::Index k = 0; k < cp.size(); ++k) {
    const Eigen::Vector3d df = -cp(k) * q_ref(k) * area(k) * normal.row(k).transpose();
    r.force += df;
    r.moment += (centroid.row(k).transpose() - moment_point).cross(df);
  }
  return r;
}

WindAxes wind_axes(const Eigen::Matrix3d& body_rotation, const Eigen::Vector3d& relative_wind) {
  WindAxes axes;
  const double speed = relative_wind.norm();
  axes.drag = speed > 0.0 ? Eigen::Vector3d(relative_wind / speed) : Eigen::Vector3d(body_rotation.col(0));
  const Eigen::Vector3d y_body = body_rotation.col(1);
  Eigen::Vector3d lift = axes.drag.cross(y_body);
  if (lift.norm() < 1e-12) lift = body_rotation.col(2);  // wind along the span: lift along body z
  axes.lift = lift.normalized();
  axes.side = axes.lift.cross(axes.drag);
  return axes;
}

std::vector<double> load_coefficients(const Resultant& r, const Eigen::Matrix3d& body_rotation, const WindAxes& axes,
                                      double q_ref, const ReferenceValues& ref) {
  const double qs = q_ref * ref.area;
  const Eigen::Vector3d f_body = body_rotation.transpose() * r.force;
  const Eigen::Vector3d m_body = body_rotation.transpose() * r.moment;
  return {r.force.dot(axes.lift) / qs,
          r.force.dot(axes.drag) / qs,
          r.force.dot(axes.side) / qs,
          -m_body.x() / (qs * 0.5 * ref.span),
          m_body.y() / (qs * ref.chord),
          -m_body.z() / (qs * ref.span),
          f_body.x() / qs,
          f_body.y() / qs,
          f_body.z() / qs};
}

double trefftz_induced_drag(const std::vector<WakeTrace>& traces, const Eigen::Vector3d& drag_direction,
                            double density) {
  if (traces.empty()) return 0.0;
  // Orthonormal basis (e1, e2) of the Trefftz plane.
  const Eigen::Vector3d d = drag_direction.normalized();
  Eigen::Vector3d e1 = d.unitOrthogonal();
  const Eigen::Vector3d e2 = d.cross(e1);
  auto to2 = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.dot(e1), p.dot(e2)); };
  auto perp = [](const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()); };

  struct Seg {
    Eigen::Vector2d a, b, nu;
    double mu, sign, length;
  };
  std::vector<Seg> segs;
  for (const WakeTrace& t : traces) {
    Seg s;
    s.a = to2(t.a);
    s.b = to2(t.b);
    s.length = (s.b - s.a).norm();
    if (s.length <= 0.0) continue;
    s.nu = to2(t.normal);
    if (s.nu.norm() < 1e-12) continue;  // strip seen edge-on along the wind: no cross-flow trace
    s.nu.normalize();
    const Eigen::Vector2d tan = (s.b - s.a) / s.length;
    // A constant 2-D doublet segment A->B with jump mu towards nu induces the velocity of point
    // vortices +mu at B and -mu at A when (tan, nu) is counter-clockwise.
    s.sign = (tan.x() * s.nu.y() - tan.y() * s.nu.x()) >= 0.0 ? 1.0 : -1.0;
    s.mu = t.mu;
    segs.push_back(s);
  }
  double drag = 0.0;
  for (const Seg& target : segs) {
    const Eigen::Vector2d p = 0.5 * (target.a + target.b);
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    for (const Seg& s : segs) {
      const Eigen::Vector2d rb = p - s.b;
      const Eigen::Vector2d ra = p - s.a;
      const double rb2 = rb.squaredNorm();
      const double ra2 = ra.squaredNorm();
      if (rb2 > 0.0) v += s.sign * s.mu / (2.0 * std::numbers::pi) * perp(rb) / rb2;
      if (ra2 > 0.0) v -= s.sign * s.mu / (2.0 * std::numbers::pi) * perp(ra) / ra2;
    }
    drag += -0.5 * density * target.mu * v.dot(target.nu) * target.length;
  }
  return drag;
}

}  // namespace upanel
