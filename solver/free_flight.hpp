// Free flight: bodies whose own loads move them (motion.free), coupled to the time stepping of
// the panel method (docs/flight.md, "Coupling").
//
// Scheme. The panel solution of step k gives the aerodynamic force and moment at t_k. The body
// then moves from t_k to t_k+1 by one classical RK4 step of the rigid-body equations
// (solver/flight/rigid_body.hpp) in which gravity and the body-axis thrust are evaluated exactly
// at every stage and the aerodynamic loads are extrapolated linearly in time from steps k-1 and
// k (A(t) = A_k + (t - t_k) (A_k - A_k-1) / dt). For loads that follow the state (a damping
// moment L = L_p p), this is the two-step Adams-Bashforth method: second order in dt, and
// stable for the damping rate lambda = L_p / I_xx while -1 < lambda dt < 0 (a real-axis
// interval of AB2). By default the loads are not solved again within a step, so the cost of a
// free body is that of the same body on a prescribed path.
//
// Sub-iteration (time.coupling). With the loads of step k+1 known, the corrector moves the body
// again from t_k with the loads interpolated linearly between steps k and k+1 (the trapezoidal
// rule, AM2, on the aerodynamic part); the step is solved again where the corrector put the
// body, until the corrected state stops changing. One pass is the AB2-AM2 predictor-corrector
// (PECE); passes to convergence give the implicit trapezoidal rule, stable for every
// lambda dt < 0. The change of the corrected state against the solved one is reported per step
// whether or not the step is solved again: it estimates the explicit coupling's error.
//
// Apparent mass. The pressures of step k carry the fluid's reaction to the acceleration of the
// step before (dmu/dt), -A a, with A the apparent-mass matrix; explicitly coupled, a body whose
// apparent mass exceeds about half its own (a light wing in roll) diverges. So A (its
// translation and rotation blocks, from the panel method's own non-lifting flow of unit rigid
// motions) is added to the body's mass and inertia, and A times the acceleration the pressures
// saw, (v_k - v_k-1) / dt, to the loads: the reaction then cancels to first order in dt.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/flight/rigid_body.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/kinematics.hpp"
#include "solver/loads.hpp"
#include "solver/simulation_input.hpp"
#include "solver/snapshot/tables.hpp"

namespace upanel::solver {

class FreeFlight {
 public:
  /// The free bodies of `bodies` (BodySpec::free) in their state at t = 0: the pose of their
  /// placement, the velocity of their origin from motion.velocity, the body rates of motion.free.
  /// `dt` is the run's time step [s] (the acceleration the pressures of a step saw is the change
  /// of velocity over the step before).
  /// `freestream` [m/s] gives the airspeed the corrector's change is measured against.
  FreeFlight(const std::vector<BodySpec>& bodies, double dt,
             const Eigen::Vector3d& freestream = Eigen::Vector3d::Zero());

  [[nodiscard]] bool empty() const { return free_.empty(); }
  /// Indices (in the case's bodies) of the free bodies.
  [[nodiscard]] std::vector<int> bodies() const;
  /// Sets the apparent mass of free body `index` (apparent_mass()).
  void set_apparent_mass(int index, const flight::ApparentMass& apparent);
  /// The apparent mass free body `index` moves with (zero for a body that is not free).
  [[nodiscard]] flight::ApparentMass apparent_mass(int index) const;
  /// Each free body's current state into the tree (KinematicTree::set_free_state).
  void place(KinematicTree& tree) const;
  /// Moves the free bodies from t = 0 to `t` at their constant initial velocity and rates: the
  /// interval before the first solved step of an impulsive start, when no loads are known.
  void coast(double t);
  /// The rows of step k at time t (state and aerodynamic loads), from the resultants of
  /// compute_loads (one per body, about each body origin, world frame); the loads on a free body
  /// are those on it and on every body attached below it. `coupled`: these loads drive the
  /// motion of the next step (false on the first step of an impulsive start). `solves`: how
  /// many times the step was solved (1 without sub-iteration); each row also carries the
  /// body's last corrector change (correct()), 0 when there was none.
  [[nodiscard]] std::vector<snapshot::FlightRow> record(int k, double t, const std::vector<Resultant>& resultants,
                                                        const std::vector<FrameState>& states,
                                                        const std::vector<int>& parents, bool coupled, int solves = 1);
  /// Every free body from t to t + dt under the loads of the last record() (see the scheme
  /// above), gravity and thrust.
  void advance(double t, double dt);
  /// Whether the last advance() started from coupled loads, so that the corrector has the loads
  /// at both ends of the interval.
  [[nodiscard]] bool can_correct() const;
  /// The corrector (see the scheme above): each free body moved again over the interval of the
  /// last advance(), with the aerodynamic loads linear between those it started from and
  /// `resultants` (the step solved at the current state; as for record()). Keeps the corrected
  /// states for accept_correction() and returns the largest change against the current states,
  /// without dimension: max(|dv| / V, |dw| l / V), dv and dw the changes of the CG velocity and
  /// of the body rates, V the body's airspeed (or its reference.velocity when larger), l half
  /// the larger of its reference chord and span; with V = 0 the change in m/s.
  double correct(const std::vector<Resultant>& resultants, const std::vector<FrameState>& states,
                 const std::vector<int>& parents);
  /// The states of the last correct() become the current ones (place() them to solve again).
  void accept_correction();
  /// "" while every free body's state is finite and physical; else what went wrong, naming the
  /// body and the value (the coupling diverged: the run ends with a numerical failure).
  [[nodiscard]] std::string diverged() const;
  /// The state at the end of step `last` of an interrupted run, from its flight.csv rows
  /// (steps up to `last`, in order): the next advance() repeats the uninterrupted run's.
  /// Throws InputError when the rows do not hold every free body at `last`.
  void restore(const std::vector<snapshot::FlightRow>& rows, int last, const std::string& file);
  /// The state of step k of the restored rows into the tree (a resumed run replays the
  /// placements the body system was built at). False when the rows do not have step k.
  bool place_at_step(int k, KinematicTree& tree) const;

 private:
  struct Body {
    int index = 0;  ///< in the case's bodies
    std::string name;
    flight::RigidBody dynamics;
    Eigen::Vector3d cg;                           ///< body frame [m]
    Eigen::Vector3d thrust_force, thrust_moment;  ///< body axes [N], [N m]
    flight::RigidBodyState state;
    flight::Loads aero, aero_prev;  ///< of the last two recorded steps, corrected for the apparent mass
    bool have_aero = false, have_prev = false;
    /// The velocity and rates of the last recorded step (the apparent-mass correction's).
    std::optional<flight::RigidBodyState> last;
    double length = 1.0;     ///< half the larger of reference chord and span [m] (the change's)
    double ref_speed = 0.0;  ///< reference.velocity [m/s]
    /// The interval of the last advance(): its start, and whether it started from coupled loads.
    flight::RigidBodyState start;
    double start_time = 0.0;
    bool advanced_coupled = false;
    flight::RigidBodyState candidate;  ///< of the last correct()
    double change = 0.0;               ///< of the last correct() since the last record()
  };
  /// The aerodynamic loads on body `b` (and on the bodies below it) in its current state: force
  /// world, moment about the CG, body axes.
  [[nodiscard]] flight::Loads raw_loads(const Body& b, const std::vector<Resultant>& resultants,
                                        const std::vector<FrameState>& states, const std::vector<int>& parents) const;
  /// Body `b` from `from` at t over dt under gravity, thrust and the aerodynamic loads
  /// base + (t' - t) / dt * slope.
  [[nodiscard]] flight::RigidBodyState moved(const Body& b, const flight::RigidBodyState& from, double t, double dt,
                                             const flight::Loads& base, const flight::Loads& slope) const;
  /// The aerodynamic loads of a step in state `now` (force world, moment body) plus the apparent
  /// mass times the acceleration since `before`, when there is a step before.
  [[nodiscard]] flight::Loads corrected(const Body& b, const flight::Loads& raw, const flight::RigidBodyState& now,
                                        const std::optional<flight::RigidBodyState>& before) const;
  /// The world frame state of a body's origin from its rigid-body state.
  [[nodiscard]] static FrameState frame_of(const Body& b, const flight::RigidBodyState& s);
  std::vector<Body> free_;
  double dt_ = 0.0;
  Eigen::Vector3d freestream_ = Eigen::Vector3d::Zero();
  std::vector<snapshot::FlightRow> history_;  ///< the restored rows
};

/// The rigid-body state a flight.csv row records (position, velocity, attitude, rates).
[[nodiscard]] flight::RigidBodyState flight_state(const snapshot::FlightRow& row);

/// The apparent mass of body `index` and of the bodies attached below it, about the CG `cg`
/// (body frame of `index`), body axes, with the bodies placed as in `placed`: the non-lifting
/// potential flow (no wake) of each unit rigid motion, mu_j from C mu = -B sigma_j, gives
/// A_ij = -rho sum over panels of mu_j n_i dA (n_i the normal for a translation, r x n for a
/// rotation): a sphere's is rho V / 2 in translation, a thin wing's strip by strip
/// rho pi (c/2)^2 in heave.
[[nodiscard]] flight::ApparentMass apparent_mass(const BodySet& placed, const std::vector<int>& parents, int index,
                                                 const Eigen::Vector3d& cg, double density,
                                                 const kernels::KernelOptions& kernel);

}  // namespace upanel::solver
