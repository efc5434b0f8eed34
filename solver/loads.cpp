// Pressure integration, wind axes, coefficient normalisation and Trefftz-plane induced drag.
#include "solver/loads.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <numbers>

namespace upanel::solver {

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

namespace {

/// A straight piece of the Trefftz-plane trace carrying a linear circulation Gamma (from g0 at
/// p0 to g1 at p1) and so a constant trailing-vortex sheet of strength -dGamma/ds.
struct SheetPiece {
  Eigen::Vector2d p0, p1, t, n;  // ends, unit tangent, n = t rotated +90 deg
  double length = 0.0;
  double g0 = 0.0, g1 = 0.0;
  double gamma = 0.0;  // counter-clockwise vorticity per unit length [m/s]
};

/// Velocity at p of a constant-strength 2-D vortex sheet on a straight piece:
///   v = gamma/(2 pi) [ (theta1 - theta2) t + ln(r1/r2) n ]
/// (Katz & Plotkin §11.2.2, constant-strength vortex element, in local coordinates).
Eigen::Vector2d sheet_velocity(const SheetPiece& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - s.p0;
  const double x = d.dot(s.t), y = d.dot(s.n);
  const double r1 = std::hypot(x, y), r2 = std::hypot(x - s.length, y);
  if (r1 < 1e-14 * s.length || r2 < 1e-14 * s.length) return Eigen::Vector2d::Zero();
  const double th1 = std::atan2(y, x), th2 = std::atan2(y, x - s.length);
  return s.gamma / (2.0 * std::numbers::pi) * ((th1 - th2) * s.t + std::log(r1 / r2) * s.n);
}

}  // namespace

double trefftz_induced_drag(const std::vector<WakeTrace>& traces, const Eigen::Vector3d& drag_direction,
                            double density) {
  if (traces.empty()) return 0.0;
  // Orthonormal basis (e1, e2) of the Trefftz plane; the far wake is the trailing-edge trace
  // projected along the wind.
  const Eigen::Vector3d d = drag_direction.normalized();
  const Eigen::Vector3d e1 = d.unitOrthogonal();
  const Eigen::Vector3d e2 = d.cross(e1);
  auto to2 = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.dot(e1), p.dot(e2)); };
  auto perp = [](const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()); };

  // Strips as 2-D segments with a circulation signed for the orientation n = perp(t).
  struct Strip {
    Eigen::Vector2d a, b;
    double gamma;  // potential jump towards perp(b - a)
  };
  std::vector<Strip> strips;
  for (const WakeTrace& t : traces) {
    const Eigen::Vector2d a = to2(t.a), b = to2(t.b);
    const Eigen::Vector2d nu = to2(t.normal);
    if ((b - a).norm() <= 0.0 || nu.norm() < 1e-12) continue;  // edge-on to the wind: no trace
    const double side = perp(b - a).dot(nu) >= 0.0 ? 1.0 : -1.0;
    strips.push_back({a, b, side * t.mu});
  }
  if (strips.empty()) return 0.0;

  // Piecewise-constant strengths make the cross-flow energy infinite at strip ends; midpoint
  // collocation regularises that but converges only as O(1/N). Instead Gamma is interpolated
  // linearly between strip midpoints and falls to zero at the free ends of each chain of
  // adjoining strips, giving a piecewise-constant trailing sheet whose energy
  //   D_i = -(rho/2) * integral Gamma (v . n) ds
  // converges quickly (0.25 % at 40 cosine-spaced strips on an elliptic load).
  const double scale = [&] {
    double m = 0.0;
    for (const Strip& s : strips) m = std::max(m, (s.b - s.a).norm());
    return m;
  }();
  std::vector<SheetPiece> pieces;
  auto add_piece = [&](const Eigen::Vector2d& p0, double g0, const Eigen::Vector2d& p1, double g1, double slope) {
    SheetPiece s;
    s.p0 = p0;
    s.p1 = p1;
    s.length = (p1 - p0).norm();
    if (s.length <= 1e-14 * scale) return;
    s.t = (p1 - p0) / s.length;
    s.n = perp(s.t);
    s.g0 = g0;
    s.g1 = g1;
    s.gamma = -slope;
    pieces.push_back(s);
  };
  // Chains of adjoining strips, each oriented head to tail (order and direction of the input
  // traces do not matter; flipping a strip flips the sign of its oriented circulation).
  const double join_tolerance = 1e-9 * scale;
  std::vector<char> used(strips.size(), 0);
  auto flipped = [](const Strip& st) { return Strip{st.b, st.a, -st.gamma}; };
  for (std::size_t first = 0; first < strips.size(); ++first) {
    if (used[first]) continue;
    used[first] = 1;
    std::deque<Strip> chain{strips[first]};
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t j = 0; j < strips.size(); ++j) {
        if (used[j]) continue;
        const Strip& c = strips[j];
        if ((c.a - chain.back().b).norm() <= join_tolerance)
          chain.push_back(c);
        else if ((c.b - chain.back().b).norm() <= join_tolerance)
          chain.push_back(flipped(c));
        else if ((c.b - chain.front().a).norm() <= join_tolerance)
          chain.push_front(c);
        else if ((c.a - chain.front().a).norm() <= join_tolerance)
          chain.push_front(flipped(c));
        else
          continue;
        used[j] = 1;
        grew = true;
      }
    }
    // Knots: chain start (0), each strip midpoint (its Gamma), chain end (0), with the corner
    // points between strips inserted so every piece is straight.
    std::vector<Eigen::Vector2d> pts{chain.front().a};
    std::vector<double> g{0.0};
    std::vector<char> is_knot{1};
    for (const Strip& st : chain) {
      pts.push_back(0.5 * (st.a + st.b));
      g.push_back(st.gamma);
      is_knot.push_back(1);
      pts.push_back(st.b);
      g.push_back(0.0);  // interpolated below
      is_knot.push_back(0);
    }
    is_knot.back() = 1;
    // Linear interpolation in arc length between knots.
    std::vector<double> arc(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + (pts[i] - pts[i - 1]).norm();
    std::size_t prev = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      if (!is_knot[i]) continue;
      const double slope = arc[i] > arc[prev] ? (g[i] - g[prev]) / (arc[i] - arc[prev]) : 0.0;
      for (std::size_t m = prev + 1; m < i; ++m) g[m] = g[prev] + slope * (arc[m] - arc[prev]);
      for (std::size_t m = prev; m < i; ++m) add_piece(pts[m], g[m], pts[m + 1], g[m + 1], slope);
      prev = i;
    }
  }

  // Gauss-Legendre (8 points) on every piece; the logarithmic singularities of the sheets at
  // piece ends are integrable and their quadrature error is part of the 0.25 % above.
  static constexpr double kX[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                                   0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static constexpr double kW[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                   0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double drag = 0.0;
  for (const SheetPiece& target : pieces) {
    for (int q = 0; q < 8; ++q) {
      const double u = 0.5 * (1.0 + kX[q]);
      const Eigen::Vector2d p = target.p0 + u * (target.p1 - target.p0);
      const double gp = target.g0 + u * (target.g1 - target.g0);
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      for (const SheetPiece& src : pieces) v += sheet_velocity(src, p);
      drag += -0.5 * density * gp * v.dot(target.n) * 0.5 * target.length * kW[q];
    }
  }
  return drag;
}

}  // namespace upanel::solver
