// Rigid-body flight dynamics: mass-property checks, the Newton-Euler right-hand side and RK4.
#include "solver/flight/rigid_body.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/errors.hpp"
#include "common/text.hpp"
#include "solver/geometry/attitude.hpp"

namespace upanel::flight {

namespace {

/// Relative asymmetry of an inertia tensor that is still round-off: a tensor computed as a sum
/// of many element contributions, or rotated into body axes, is symmetric to a few ulp of its
/// largest entry, far below 10^-12; a typed-in wrong product of inertia is far above it.
constexpr double kSymmetryTolerance = 1e-12;

/// Slack of the triangle inequality, relative to the largest principal moment: a flat plate
/// (I_3 = I_1 + I_2 exactly) computed in floating point may exceed the bound by round-off.
constexpr double kTriangleTolerance = 1e-12;

/// How far from 1 the norm of an attitude quaternion may be on entry to a step: quaternions
/// built from angles or carried from the previous step are unit to ~10^-15; a drift beyond
/// 10^-6 means the caller changed it by hand.
constexpr double kUnitQuaternionTolerance = 1e-6;

std::string kg_m2(double v) { return format_sig(v, 6) + " kg m^2"; }

std::string index_name(int i, int j) {
  static constexpr const char* kAxis[] = {"x", "y", "z"};
  return std::string("I_") + kAxis[i] + kAxis[j];
}

// The 13 unknowns, packed: position 0..2, quaternion (w, x, y, z) 3..6, velocity 7..9, rates 10..12.
constexpr int kPos = 0, kQuat = 3, kVel = 7, kRate = 10;

Eigen::Matrix<double, 13, 1> pack(const RigidBodyState& s) {
  Eigen::Matrix<double, 13, 1> y;
  y.segment<3>(kPos) = s.position;
  y(kQuat) = s.attitude.w();
  y.segment<3>(kQuat + 1) = s.attitude.vec();
  y.segment<3>(kVel) = s.velocity;
  y.segment<3>(kRate) = s.rates;
  return y;
}

RigidBodyState unpack(const Eigen::Matrix<double, 13, 1>& y) {
  RigidBodyState s;
  s.position = y.segment<3>(kPos);
  s.attitude = Eigen::Quaterniond(y(kQuat), y(kQuat + 1), y(kQuat + 2), y(kQuat + 3)).normalized();
  s.velocity = y.segment<3>(kVel);
  s.rates = y.segment<3>(kRate);
  return s;
}

}  // namespace

std::string check_mass_properties(const MassProperties& m) {
  if (!std::isfinite(m.mass) || m.mass <= 0.0)
    return "mass is " + format_number(m.mass) + " kg; expected a finite mass > 0";
  const Eigen::Matrix3d& inertia = m.inertia;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(inertia(i, j)))
        return "inertia " + index_name(i, j) + " is " + format_number(inertia(i, j)) + "; expected a finite number";

  const double scale = inertia.cwiseAbs().maxCoeff();
  double worst = 0.0;
  int wi = 0, wj = 1;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(inertia(i, j) - inertia(j, i)) > worst) {
        worst = std::abs(inertia(i, j) - inertia(j, i));
        wi = i;
        wj = j;
      }
  if (worst > kSymmetryTolerance * scale)
    return "inertia is not symmetric: " + index_name(wi, wj) + " = " + kg_m2(inertia(wi, wj)) + " but " +
           index_name(wj, wi) + " = " + kg_m2(inertia(wj, wi)) +
           "; expected a symmetric tensor (each product of inertia appears twice, equal)";

  // The symmetric part only: the asymmetry above is round-off and must not reach the eigenvalues.
  const Eigen::Matrix3d sym = 0.5 * (inertia + inertia.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(sym, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d moments = eigen.eigenvalues();  // ascending
  const std::string listed = format_sig(moments(0), 6) + ", " + format_sig(moments(1), 6) + ", " + kg_m2(moments(2));
  // The Cholesky factorisation succeeds exactly when the tensor is numerically positive
  // definite; the eigenvalues say by how much it fails.
  const Eigen::LLT<Eigen::Matrix3d> llt(sym);
  if (llt.info() != Eigen::Success || moments(0) <= 0.0)
    return "inertia is not positive definite: principal moments " + listed +
           "; expected all three > 0 (a zero moment is all the mass on one line, a negative one no mass at all)";
  if (moments(2) > moments(0) + moments(1) + kTriangleTolerance * moments(2))
    return "inertia violates the triangle inequality: the largest principal moment " + kg_m2(moments(2)) +
           " exceeds the sum of the other two, " + format_sig(moments(0), 6) + " + " + format_sig(moments(1), 6) +
           " = " + kg_m2(moments(0) + moments(1)) + "; expected each principal moment <= the sum of the other two" +
           " (principal moments " + listed + ")";
  return "";
}

namespace {

/// The inverse of `m` restricted to the rows and columns `free` marks (zero elsewhere): the
/// free rows of m a = f with the constrained a = 0. A principal submatrix of a symmetric
/// positive definite matrix is itself positive definite, so invertible.
Eigen::Matrix3d free_inverse(const Eigen::Matrix3d& m, const std::array<bool, 3>& free) {
  int axes[3] = {0, 0, 0};
  int n = 0;
  for (int i = 0; i < 3; ++i)
    if (free[static_cast<std::size_t>(i)]) axes[n++] = i;
  Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
  if (n == 0) return out;
  Eigen::MatrixXd sub(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) sub(a, b) = 0.5 * (m(axes[a], axes[b]) + m(axes[b], axes[a]));
  const Eigen::MatrixXd inv = sub.llt().solve(Eigen::MatrixXd::Identity(n, n));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) out(axes[a], axes[b]) = inv(a, b);
  return out;
}

}  // namespace

RigidBody::RigidBody(const MassProperties& mass, const DegreesOfFreedom& dof, const Eigen::Vector3d& gravity,
                     const ApparentMass& apparent)
    : mass_(mass), dof_(dof), gravity_(gravity), apparent_(apparent), free_inertia_inverse_(Eigen::Matrix3d::Zero()) {
  if (const std::string problem = check_mass_properties(mass); !problem.empty()) throw InputError(problem);
  if (!gravity.allFinite()) throw InputError("gravity is " + format_vector(gravity) + "; expected finite components");
  if (!apparent.translation.allFinite() || !apparent.rotation.allFinite())
    throw InternalError("apparent mass with non-finite entries");
  // The free rows of I dw/dt = M - w x (I w) with the constrained dw/dt = 0: I_ff dw_f/dt =
  // (M - w x I w)_f.
  free_inertia_inverse_ = free_inverse(mass_.inertia + apparent.rotation, dof_.rotation);
}

RigidBody::Vector13d RigidBody::derivative(const Vector13d& y, const Loads& loads) const {
  const Eigen::Vector3d w = y.segment<3>(kRate);
  Vector13d dy;
  dy.segment<3>(kPos) = y.segment<3>(kVel);

  // dq/dt = 1/2 q (x) (0, w): with q = (s, u), q (x) (0, w) = (-u . w, s w + u x w). Taken on the
  // stage's q as it is (not normalised) so the right-hand side stays smooth (linear) in q.
  const double s = y(kQuat);
  const Eigen::Vector3d u = y.segment<3>(kQuat + 1);
  dy(kQuat) = -0.5 * u.dot(w);
  dy.segment<3>(kQuat + 1) = 0.5 * (s * w + u.cross(w));

  Eigen::Vector3d accel = loads.force / mass_.mass + gravity_;
  if (!apparent_.translation.isZero(0.0)) {
    // (m 1 + R A Rt) dv/dt = F + m g over the free translations, R the stage's attitude.
    const Eigen::Matrix3d r =
        Eigen::Quaterniond(y(kQuat), y(kQuat + 1), y(kQuat + 2), y(kQuat + 3)).normalized().toRotationMatrix();
    const Eigen::Matrix3d m = mass_.mass * Eigen::Matrix3d::Identity() + r * apparent_.translation * r.transpose();
    accel = free_inverse(m, dof_.translation) * (loads.force + mass_.mass * gravity_);
  }
  for (int i = 0; i < 3; ++i) dy(kVel + i) = dof_.translation[static_cast<std::size_t>(i)] ? accel(i) : 0.0;

  const Eigen::Vector3d h = mass_.inertia * w;
  dy.segment<3>(kRate) = free_inertia_inverse_ * (loads.moment - w.cross(h));
  return dy;
}

RigidBody::Vector13d RigidBody::derivative(double t, const Vector13d& y, const LoadsFunction& loads) const {
  // The loads see the stage's attitude normalised (a rotation); the kinematics use y as it is.
  return derivative(y, loads ? loads(t, unpack(y)) : Loads{});
}

StateRate RigidBody::rate(const RigidBodyState& state, const Loads& loads) const {
  const Vector13d dy = derivative(pack(state), loads);
  return {dy.segment<3>(kPos), dy.segment<4>(kQuat), dy.segment<3>(kVel), dy.segment<3>(kRate)};
}

RigidBodyState RigidBody::step(double t, double dt, const RigidBodyState& state, const LoadsFunction& loads) const {
  if (!std::isfinite(dt) || dt <= 0.0)
    throw InternalError("rigid-body step of " + format_number(dt) + " s; expected a finite step > 0");
  const double norm = state.attitude.norm();
  if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance))
    throw InternalError("rigid-body attitude quaternion of norm " + format_sig(norm, 12) +
                        "; expected a unit quaternion");
  const Vector13d y = pack(state);
  const Vector13d k1 = derivative(t, y, loads);
  const Vector13d k2 = derivative(t + 0.5 * dt, y + 0.5 * dt * k1, loads);
  const Vector13d k3 = derivative(t + 0.5 * dt, y + 0.5 * dt * k2, loads);
  const Vector13d k4 = derivative(t + dt, y + dt * k3, loads);
  const Vector13d next = y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  // unpack renormalises the quaternion (the projection back to rotations). Constrained
  // components have a derivative of exactly zero, so they come out bit-identical.
  return unpack(next);
}

RigidBodyState RigidBody::integrate(double t0, double dt, int steps, RigidBodyState state, const LoadsFunction& loads,
                                    const Observer& observer) const {
  if (steps < 0) throw InternalError("rigid-body integration of " + std::to_string(steps) + " steps; expected >= 0");
  if (observer) observer(t0, state);
  for (int k = 0; k < steps; ++k) {
    // Times from the step count, not by accumulation, so the last time is t0 + steps dt exactly.
    const double t = t0 + k * dt;
    state = step(t, dt, state, loads);
    if (observer) observer(t0 + (k + 1) * dt, state);
  }
  return state;
}

Eigen::Vector3d euler_angles_rad(const Eigen::Quaterniond& attitude) {
  // The case file's attitude_deg convention, so a pose reads back as it was given.
  return geometry::attitude_from_rotation(attitude.normalized().toRotationMatrix()) * (std::numbers::pi / 180.0);
}

double kinetic_energy(const MassProperties& m, const RigidBodyState& state) {
  return 0.5 * m.mass * state.velocity.squaredNorm() + 0.5 * state.rates.dot(m.inertia * state.rates);
}

Eigen::Vector3d angular_momentum_world(const MassProperties& m, const RigidBodyState& state) {
  return state.attitude.normalized() * (m.inertia * state.rates);
}

Eigen::Vector3d load_factor(const MassProperties& m, const RigidBodyState& state, const Eigen::Vector3d& force_world,
                            double g) {
  return state.attitude.normalized().conjugate() * force_world / (m.mass * g);
}

}  // namespace upanel::flight
