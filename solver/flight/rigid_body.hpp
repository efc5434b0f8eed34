// Rigid-body flight dynamics: the six-degree-of-freedom Newton-Euler equations of one body and
// their time integration (docs/flight.md). Pure: the loads come from a callback, so the panel
// solver can drive it later (issue 22) and the tests drive it with closed-form loads.
//
// Frames. World: inertial, right-handed; position and velocity of the centre of gravity (CG) are
// in it. Body: fixed to the body, origin at the CG, right-handed; rates, moments and the inertia
// tensor are in it. The equations hold for any right-handed axes; the project's are x aft,
// y starboard, z up (docs/case-format.md), which fixes the sign of pitch and of the load factor.
//
// Equations (Newton in the inertial frame, Euler in the rotating body frame, about the CG):
//   dx/dt = v                              (world)
//   m dv/dt = F + m g                      (world; F aerodynamic + thrust, g the gravity vector)
//   I dw/dt + w x (I w) = M                (body; w the body rates, M the moment about the CG)
//   dq/dt = 1/2 q (x) (0, w)               (Hamilton product; q turns body into world vectors)
//
// Integrator: classical fourth-order Runge-Kutta on (x, q, v, w), 13 unknowns. Order 4: the
// global error after a fixed time falls as dt^4 for smooth loads (the tests measure it). The
// quaternion's unit norm is a property of the exact flow only, so it is restored after each
// step; that projection moves q by the step's own O(dt^5) error and keeps the order.
// Stability: RK4's region of absolute stability reaches -2.785 on the real axis and +-2.828 on
// the imaginary axis, so a damping mode of rate lambda (roll subsidence: lambda = L_p / I_xx)
// needs dt < 2.785 / |lambda|, and a rotation or oscillation at angular frequency omega needs
// dt < 2.828 / omega. Inside that region an oscillation loses a relative (omega dt)^6 / 144 of
// its amplitude per step: RK4 is not symplectic, so a conserved energy drifts (by O(dt^4) over a
// fixed time) instead of staying bounded. Accuracy asks for omega dt of 0.1 or less long before
// stability does.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <string>

namespace upanel::flight {

/// Standard acceleration of gravity [m/s^2] (the reference of the load factor).
inline constexpr double kStandardGravity = 9.80665;

/// Mass and inertia of a rigid body.
struct MassProperties {
  double mass = 0.0;  ///< [kg]
  /// Inertia tensor about the CG in body axes [kg m^2]: diagonal I_xx = integral of (y^2 + z^2)
  /// dm, off-diagonal I_xy = -integral of x y dm (the tensor, products of inertia with their minus
  /// sign), so that H = I w.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// "" when `m` describes a real body, otherwise one sentence naming the bad value and what was
/// expected: the mass finite and > 0; the inertia finite, symmetric to round-off (10^-12 of
/// its largest entry), positive definite, and each principal moment at most the sum of the
/// other two (true of every mass distribution: I_1 + I_2 - I_3 = 2 integral of z'^2 dm >= 0 in
/// principal axes).
[[nodiscard]] std::string check_mass_properties(const MassProperties& m);

/// The state of a rigid body.
struct RigidBodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< of the CG, world axes [m]
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body to world, unit
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            ///< of the CG, world axes [m/s]
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();               ///< angular velocity, body axes [rad/s]
};

/// Which degrees of freedom move under the loads. A constrained one keeps the rate it starts
/// with: a constrained translation its world velocity component, a constrained rotation its
/// body rate (a body free only in roll keeps its forward speed and its pitch and yaw rates). The
/// constraint supplies whatever force or moment that takes; the free ones obey the rows of the
/// equations of their own axes with the constrained accelerations zero.
struct DegreesOfFreedom {
  std::array<bool, 3> translation{true, true, true};  ///< along world x, y, z
  std::array<bool, 3> rotation{true, true, true};     ///< about body x, y, z (roll, pitch, yaw)

  [[nodiscard]] static DegreesOfFreedom all() { return {}; }
  [[nodiscard]] static DegreesOfFreedom none() { return {{false, false, false}, {false, false, false}}; }
  /// Free only in roll (the body x axis): a roll-damping rig.
  [[nodiscard]] static DegreesOfFreedom roll_only() { return {{false, false, false}, {true, false, false}}; }
};

/// Loads on the body other than gravity (aerodynamic + thrust).
struct Loads {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< world axes [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  ///< about the CG, body axes [N m]
};

/// The loads at time t [s] on a body in `state`. Called four times per step (at t, twice at
/// t + dt/2, at t + dt) with intermediate states whose attitude is normalised. An empty
/// function stands for no loads (gravity alone).
using LoadsFunction = std::function<Loads(double t, const RigidBodyState& state)>;

/// Time derivatives of a state's parts.
struct StateRate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< dx/dt, world [m/s]
  Eigen::Vector4d attitude = Eigen::Vector4d::Zero();  ///< dq/dt as (w, x, y, z) [1/s]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< dv/dt, world [m/s^2]
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();     ///< dw/dt, body [rad/s^2]
};

/// The apparent (added) mass of the fluid a body accelerates, as a correction of the coupling
/// to a flow solver whose loads carry the fluid's reaction to the acceleration a step late
/// (solver/free_flight.hpp): the translation and rotation blocks of the 6 x 6 apparent-mass
/// matrix about the CG, body axes. The caller adds A times the acceleration its loads saw to
/// those loads; the body then moves with its mass plus A, which cancels the lagged reaction
/// (the explicit coupling of a light body diverges without it).
struct ApparentMass {
  Eigen::Matrix3d translation = Eigen::Matrix3d::Zero();  ///< [kg]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();     ///< [kg m^2]
};

/// One rigid body: its mass properties, free degrees of freedom and gravity, and the RK4 steps.
class RigidBody {
 public:
  /// `gravity` in world axes [m/s^2] (zero: no gravity). Throws InputError with
  /// check_mass_properties' message when `mass` is not a real body, or when `gravity` is not
  /// finite.
  explicit RigidBody(const MassProperties& mass, const DegreesOfFreedom& dof = DegreesOfFreedom::all(),
                     const Eigen::Vector3d& gravity = Eigen::Vector3d::Zero(), const ApparentMass& apparent = {});

  [[nodiscard]] const MassProperties& mass_properties() const { return mass_; }
  [[nodiscard]] const DegreesOfFreedom& degrees_of_freedom() const { return dof_; }
  [[nodiscard]] const Eigen::Vector3d& gravity() const { return gravity_; }
  [[nodiscard]] const ApparentMass& apparent_mass() const { return apparent_; }

  /// The right-hand side of the equations of motion for `state` under `loads`.
  [[nodiscard]] StateRate rate(const RigidBodyState& state, const Loads& loads) const;

  /// One classical RK4 step from (t, state) to t + dt, the attitude renormalised. Throws
  /// InternalError when dt is not finite and > 0 or the attitude is not a unit quaternion (to
  /// 10^-6): both are the caller's bugs.
  [[nodiscard]] RigidBodyState step(double t, double dt, const RigidBodyState& state, const LoadsFunction& loads) const;

  /// `steps` steps of dt from (t0, state); `observer`, when given, sees (t0, state) and the
  /// state after every step.
  using Observer = std::function<void(double t, const RigidBodyState& state)>;
  [[nodiscard]] RigidBodyState integrate(double t0, double dt, int steps, RigidBodyState state,
                                         const LoadsFunction& loads, const Observer& observer = {}) const;

 private:
  using Vector13d = Eigen::Matrix<double, 13, 1>;
  [[nodiscard]] Vector13d derivative(double t, const Vector13d& y, const LoadsFunction& loads) const;
  [[nodiscard]] Vector13d derivative(const Vector13d& y, const Loads& loads) const;

  MassProperties mass_;
  DegreesOfFreedom dof_;
  Eigen::Vector3d gravity_;
  ApparentMass apparent_;
  /// Maps the body-axis moment balance M - w x (I w) to dw/dt: the inverse of I (plus the
  /// apparent inertia) restricted to the free rotations, zero in the rows and columns of the
  /// constrained ones.
  Eigen::Matrix3d free_inertia_inverse_;
};

/// Roll phi, pitch theta, yaw psi [rad] of a body-to-world attitude in the aerospace ZYX
/// sequence: R = Rz(psi) Ry(theta) Rx(phi) (yaw, then pitch, then roll from world to body; the
/// convention of geometry::rotation_from_euler_deg, which is in degrees). phi and psi in
/// (-pi, pi], theta in [-pi/2, pi/2]; at theta = +-pi/2 (gimbal lock) only psi -+ phi is
/// defined and phi is returned as 0.
[[nodiscard]] Eigen::Vector3d euler_angles_rad(const Eigen::Quaterniond& attitude);

/// Kinetic energy [J]: 1/2 m |v|^2 + 1/2 w . (I w).
[[nodiscard]] double kinetic_energy(const MassProperties& m, const RigidBodyState& state);

/// Angular momentum about the CG in world axes [kg m^2/s]: R(q) I w. Constant without moments.
[[nodiscard]] Eigen::Vector3d angular_momentum_world(const MassProperties& m, const RigidBodyState& state);

/// Load factor in body axes: the non-gravitational force (aerodynamic + thrust, what an
/// accelerometer at the CG senses) over the weight, n = R(q)^T F / (m g). Its z component is
/// the normal load factor n_z; with the project's body z up it is +1 in steady level flight
/// (lift = weight) and 1 / cos(bank) in a level coordinated turn. In axes with z down (Stevens
/// & Lewis, Etkin) the same quantity is -F_z / (m g).
[[nodiscard]] Eigen::Vector3d load_factor(const MassProperties& m, const RigidBodyState& state,
                                          const Eigen::Vector3d& force_world, double g = kStandardGravity);

}  // namespace upanel::flight
