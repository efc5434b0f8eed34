// Frames and prescribed motion in the inertial frame of the still fluid (paper eqs. 2-3).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "solver/simulation_input.hpp"

namespace upanel::solver {

/// A rigid placement: world = rotation * local + translation.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< [m]

  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& local) const { return rotation * local + translation; }
  /// The pose of `child` (given relative to this frame) in this frame's parent.
  [[nodiscard]] Pose compose(const Pose& child) const;
  [[nodiscard]] Pose inverse() const;
};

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

/// State of a frame relative to its parent at time t [s]: pose, velocity of its origin and
/// angular velocity, all in parent coordinates (see MotionSpec for the composition order).
[[nodiscard]] FrameState relative_state(const Placement& placement, const MotionSpec& motion, double t);

/// World state of a child frame from its parent's world state and its own state relative to
/// the parent: R = Rp Rc, x = Rp xc + xp, Omega = Omega_p + Rp omega_c,
/// V0 = Vp + Omega_p x (Rp xc) + Rp vc.
[[nodiscard]] FrameState compose(const FrameState& parent, const FrameState& child_relative);

/// Angular velocity [rad/s] in the parent frame of a frame whose Euler angles (roll, pitch,
/// yaw, R = Rz Ry Rx) change at the given rates [rad/s].
[[nodiscard]] Eigen::Vector3d euler_rates_to_angular_velocity(const Eigen::Vector3d& roll_pitch_yaw_rad,
                                                              const Eigen::Vector3d& rates_rad_s);

/// Whether body `a` is an ancestor of body `b` (its parent, the parent's parent, ...) in a tree
/// of parent indices (-1 for top-level bodies, KinematicTree::parents()).
[[nodiscard]] bool is_ancestor(const std::vector<int>& parent, int a, int b);

/// The kinematic tree of a case: every body's world state at any time, parents before
/// children. Throws InputError for an unknown parent or a cycle.
class KinematicTree {
 public:
  explicit KinematicTree(const std::vector<BodySpec>& bodies);
  /// World states of all bodies (in the order of the case) at time t [s].
  [[nodiscard]] std::vector<FrameState> states(double t) const;
  /// Index of each body's parent, -1 for top-level bodies.
  [[nodiscard]] const std::vector<int>& parents() const { return parent_; }
  /// Whether body b flies freely: its world state is set (set_free_state), not prescribed.
  [[nodiscard]] bool is_free(int b) const { return free_[static_cast<std::size_t>(b)].has_value(); }
  /// The world state of free body b from now on, whatever time states() is asked for; its
  /// children's prescribed motion is composed on it as on a prescribed parent's.
  void set_free_state(int b, const FrameState& world) { free_[static_cast<std::size_t>(b)] = world; }

 private:
  std::vector<Placement> placement_;
  std::vector<MotionSpec> motion_;
  std::vector<int> parent_;
  std::vector<int> order_;                       ///< parents before children
  std::vector<std::optional<FrameState>> free_;  ///< the set state of each free body
};

}  // namespace upanel::solver
