// Rigid poses, Euler-angle rotations and the prescribed motion of body frames.
#include "solver/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/errors.hpp"
#include "solver/geometry/attitude.hpp"

namespace upanel::solver {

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

Pose pose_from_placement(const Placement& placement) {
  Pose p;
  p.rotation = geometry::rotation_from_euler_deg(placement.attitude_deg);
  p.translation = placement.position;
  return p;
}

Eigen::Vector3d euler_rates_to_angular_velocity(const Eigen::Vector3d& a, const Eigen::Vector3d& rates) {
  // R = Rz(psi) Ry(theta) Rx(phi): Omega = psi' z + theta' Rz y + phi' Rz Ry x.
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d w = rates.z() * Eigen::Vector3d::UnitZ() + rates.y() * (rz * Eigen::Vector3d::UnitY()) +
                            rates.x() * (rz * ry * Eigen::Vector3d::UnitX());
  return w;
}

FrameState compose(const FrameState& parent, const FrameState& child) {
  FrameState s;
  s.pose = parent.pose.compose(child.pose);
  const Eigen::Vector3d offset = parent.pose.rotation * child.pose.translation;
  s.angular_velocity = parent.angular_velocity + parent.pose.rotation * child.angular_velocity;
  s.velocity = parent.velocity + parent.angular_velocity.cross(offset) + parent.pose.rotation * child.velocity;
  return s;
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// A rotation by angle(t) about `axis` through `point`, as a frame relative to the previous one.
FrameState rotation_about_point(const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double angle, double rate) {
  FrameState e;
  const Eigen::Vector3d a = axis.normalized();
  e.pose.rotation = Eigen::AngleAxisd(angle, a).toRotationMatrix();
  e.pose.translation = point - e.pose.rotation * point;
  e.angular_velocity = rate * a;
  e.velocity = e.angular_velocity.cross(e.pose.translation - point);
  return e;
}

/// Path part: placement moved at constant velocity, or interpolated waypoints.
FrameState path_state(const Placement& placement, const MotionSpec& motion, double t) {
  FrameState s;
  if (motion.path.empty()) {
    s.pose = pose_from_placement(placement);
    s.pose.translation += motion.velocity * t;
    s.velocity = motion.velocity;
    return s;
  }
  const std::vector<PathPoint>& p = motion.path;
  if (p.size() == 1 || t <= p.front().time || t >= p.back().time) {
    // Outside the table the end rows are held (no motion).
    const PathPoint& end = (p.size() == 1 || t <= p.front().time) ? p.front() : p.back();
    Placement pl;
    pl.position = end.position;
    pl.attitude_deg = end.attitude_deg;
    s.pose = pose_from_placement(pl);
    return s;
  }
  // Segment [i, i+1] containing t (the later segment at a row's exact time).
  std::size_t i = 0;
  while (i + 2 < p.size() && t >= p[i + 1].time) ++i;
  const double span = p[i + 1].time - p[i].time;
  const double u = (t - p[i].time) / span;
  Placement pl;
  pl.position = (1.0 - u) * p[i].position + u * p[i + 1].position;
  pl.attitude_deg = (1.0 - u) * p[i].attitude_deg + u * p[i + 1].attitude_deg;
  s.pose = pose_from_placement(pl);
  s.velocity = (p[i + 1].position - p[i].position) / span;
  const Eigen::Vector3d rates = (p[i + 1].attitude_deg - p[i].attitude_deg) * kDeg / span;
  s.angular_velocity = euler_rates_to_angular_velocity(pl.attitude_deg * kDeg, rates);
  return s;
}

}  // namespace

FrameState relative_state(const Placement& placement, const MotionSpec& motion, double t) {
  FrameState s = path_state(placement, motion, t);
  // Heave oscillations: translations in the parent frame.
  for (const Oscillation& o : motion.oscillations) {
    if (o.kind != Oscillation::Kind::Heave) continue;
    const double w = 2.0 * std::numbers::pi * o.frequency_hz;
    const double phase = w * t + o.phase_deg * kDeg;
    const Eigen::Vector3d d = o.direction.normalized();
    s.pose.translation += o.amplitude * std::sin(phase) * d;
    s.velocity += o.amplitude * w * std::cos(phase) * d;
  }
  // Pitch oscillations, then the spin, about axes fixed in the body's own frame.
  for (const Oscillation& o : motion.oscillations) {
    if (o.kind != Oscillation::Kind::Pitch) continue;
    const double w = 2.0 * std::numbers::pi * o.frequency_hz;
    const double phase = w * t + o.phase_deg * kDeg;
    s = compose(s, rotation_about_point(o.direction, o.point, o.amplitude * kDeg * std::sin(phase),
                                        o.amplitude * kDeg * w * std::cos(phase)));
  }
  if (motion.rotation_rate_deg_s != 0.0) {
    const double rate = motion.rotation_rate_deg_s * kDeg;
    s = compose(s, rotation_about_point(motion.rotation_axis, motion.rotation_point, rate * t, rate));
  }
  return s;
}

bool is_ancestor(const std::vector<int>& parent, int a, int b) {
  for (int p = parent[static_cast<std::size_t>(b)]; p >= 0; p = parent[static_cast<std::size_t>(p)])
    if (p == a) return true;
  return false;
}

KinematicTree::KinematicTree(const std::vector<BodySpec>& bodies) {
  const int n = static_cast<int>(bodies.size());
  parent_.assign(static_cast<std::size_t>(n), -1);
  free_.resize(static_cast<std::size_t>(n));
  for (int b = 0; b < n; ++b) {
    placement_.push_back(bodies[static_cast<std::size_t>(b)].placement);
    motion_.push_back(bodies[static_cast<std::size_t>(b)].motion);
    const std::string& parent = bodies[static_cast<std::size_t>(b)].parent;
    if (parent.empty()) continue;
    for (int q = 0; q < n; ++q)
      if (bodies[static_cast<std::size_t>(q)].name == parent) parent_[static_cast<std::size_t>(b)] = q;
    if (parent_[static_cast<std::size_t>(b)] < 0 || parent_[static_cast<std::size_t>(b)] == b)
      throw InputError(InputProblem{"", 0, 0, "bodies[" + std::to_string(b) + "].parent",
                                    "got '" + parent + "', expected the name of another body"});
  }
  // Parents before children; a body whose chain does not reach the world is in a cycle.
  std::vector<int> depth(static_cast<std::size_t>(n), 0);
  for (int b = 0; b < n; ++b) {
    int d = 0;
    for (int q = parent_[static_cast<std::size_t>(b)]; q >= 0; q = parent_[static_cast<std::size_t>(q)])
      if (++d > n)
        throw InputError(
            InputProblem{"", 0, 0, "bodies[" + std::to_string(b) + "].parent",
                         "the parent chain of body '" + bodies[static_cast<std::size_t>(b)].name + "' is a cycle"});
    depth[static_cast<std::size_t>(b)] = d;
  }
  for (int b = 0; b < n; ++b) order_.push_back(b);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
    return depth[static_cast<std::size_t>(a)] < depth[static_cast<std::size_t>(b)];
  });
}

std::vector<FrameState> KinematicTree::states(double t) const {
  std::vector<FrameState> world(parent_.size());
  for (int b : order_) {
    if (const std::optional<FrameState>& f = free_[static_cast<std::size_t>(b)]) {
      world[static_cast<std::size_t>(b)] = *f;
      continue;
    }
    const FrameState rel =
        relative_state(placement_[static_cast<std::size_t>(b)], motion_[static_cast<std::size_t>(b)], t);
    const int p = parent_[static_cast<std::size_t>(b)];
    world[static_cast<std::size_t>(b)] = p < 0 ? rel : compose(world[static_cast<std::size_t>(p)], rel);
  }
  return world;
}

}  // namespace upanel::solver
