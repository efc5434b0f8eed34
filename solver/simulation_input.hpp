// What the solver is given: bodies, their motion and reference values, the freestream and the
// numerical options, every default filled in. Plain data; the case module builds it from a case
// file, tests build it in code (tests/support/test_cases.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "solver/geometry/mesh.hpp"
#include "solver/geometry/revolution.hpp"
#include "solver/geometry/wing.hpp"
#include "solver/surface/surface.hpp"

namespace upanel::solver {

/// Reference quantities for coefficients. Defaults are filled by the parser (see
/// docs/case-format.md): velocity 0 means "the body's kinematic speed relative to the fluid".
struct ReferenceValues {
  double area = 1.0;                            ///< S [m^2]
  double chord = 1.0;                           ///< c [m] (pitching moment)
  double span = 1.0;                            ///< b [m] (rolling and yawing moments)
  Eigen::Vector3d moment_point{0.0, 0.0, 0.0};  ///< [m], body frame
  double velocity = 0.0;                        ///< V_ref [m/s]; 0 = kinematic speed of the body
  /// How v_ref in Bernoulli (paper eq. 15-17) is chosen for each panel:
  ///   Body  - one value per body: `velocity` if > 0, else the speed of the body origin
  ///           relative to the fluid (forward-flight speed);
  ///   Local - each panel's own kinematic speed |V0 + Omega x r - U_inf| (paper eq. 16; the
  ///           local section speed of a rotor blade).
  /// Forces do not depend on the choice (dF = -Cp q_ref dA n); Cp does.
  enum class VrefMode { Body, Local };
  VrefMode velocity_mode = VrefMode::Body;
  double density = 1.225;  ///< rho [kg/m^3]
};

/// Position and attitude of a frame relative to its parent. Attitude angles are
/// (roll phi, pitch theta, yaw psi) in degrees; R = Rz(psi) * Ry(theta) * Rx(phi) maps child
/// to parent coordinates. Body axes: x aft, y starboard, z up, so positive pitch is nose up.
struct Placement {
  Eigen::Vector3d position{0.0, 0.0, 0.0};      ///< [m]
  Eigen::Vector3d attitude_deg{0.0, 0.0, 0.0};  ///< [deg] roll, pitch, yaw
};

/// A sinusoidal motion component: x(t) = amplitude * sin(2 pi f t + phase).
struct Oscillation {
  enum class Kind {
    Heave,  ///< translation along `direction` (parent frame), amplitude [m] (heave, plunge, surge)
    Pitch,  ///< rotation about `direction` (body frame) through `point`, amplitude [deg]
  };
  Kind kind = Kind::Heave;
  Eigen::Vector3d direction{0.0, 0.0, 1.0};  ///< unit vector: heave direction or rotation axis
  Eigen::Vector3d point{0.0, 0.0, 0.0};      ///< [m] body frame, on the rotation axis (Pitch only)
  double amplitude = 0.0;                    ///< [m] (Heave) or [deg] (Pitch)
  double frequency_hz = 0.0;                 ///< f [Hz], > 0
  double phase_deg = 0.0;                    ///< [deg]
};

/// One row of a prescribed path: where the frame is at `time` (relative to its parent).
struct PathPoint {
  double time = 0.0;                            ///< [s], strictly increasing along the path
  Eigen::Vector3d position{0.0, 0.0, 0.0};      ///< [m] origin in the parent frame
  Eigen::Vector3d attitude_deg{0.0, 0.0, 0.0};  ///< [deg] roll, pitch, yaw (see Placement)
};

/// Prescribed motion of a body frame relative to its parent (the still fluid for top-level
/// bodies). The frame's pose at time t is
///   Path(t) o Heave(t) o Pitch(t) o Spin(t)
/// where Path(t) is the placement moved at constant `velocity`, or interpolated from `path`
/// when that is given; Heave offsets it; Pitch and Spin rotate the body about axes through
/// points fixed in its own (initial) frame. Paper eq. 3: V = V0 + Omega x r.
struct MotionSpec {
  Eigen::Vector3d velocity{0.0, 0.0, 0.0};  ///< translation velocity V0 [m/s], parent frame
  /// Piecewise-linear waypoints / tabulated history (>= 2 rows, time strictly increasing);
  /// replaces placement + velocity when not empty. Outside the table the end rows are held.
  std::vector<PathPoint> path;
  std::string path_file;                          ///< CSV the path came from ("" = inline waypoints)
  double rotation_rate_deg_s = 0.0;               ///< spin rate [deg/s], right-handed about the axis
  Eigen::Vector3d rotation_axis{0.0, 0.0, 1.0};   ///< unit spin axis, body frame
  Eigen::Vector3d rotation_point{0.0, 0.0, 0.0};  ///< [m] point on the spin axis, body frame
  std::vector<Oscillation> oscillations;
};

/// One geometric component of a body (e.g. wing, tail, fuselage). A case file's `type: rotor`
/// becomes one Wing component per blade (blade1..N, see solver/geometry/rotor.hpp).
struct ComponentSpec {
  enum class Kind { Wing, Revolution, Mesh };
  std::string name;
  Kind kind = Kind::Wing;
  geometry::WingSpec wing;              ///< used when kind == Wing
  geometry::RevolutionSpec revolution;  ///< used when kind == Revolution (sphere, ellipsoid, fuselage, profile)
  /// kind == Mesh: absolute path of the surface file (STL, OBJ, OFF, PLY), imported with
  /// surface::import_surface when the body is built, scaled by mesh_scale to metres.
  std::string mesh_file;
  double mesh_scale = 1.0;  ///< kind == Mesh: factor applied to the file's coordinates [-]
  /// kind == Mesh: where `mesh_file` was given (message empty), so a file that cannot be
  /// imported is reported at its key in the case file.
  InputProblem mesh_file_at;
  /// Revolution and Mesh: pass the surface through remesh_surface (CGAL isotropic remeshing)
  /// with remesh_options when the body mesh is built.
  bool remesh = false;
  surface::RemeshOptions remesh_options;
  /// Where `remesh` was given (message empty), so a refused remeshing is reported at its key.
  InputProblem remesh_at;
  Placement placement;  ///< relative to the body frame
};

/// Trim to a target lift coefficient: the body's pitch attitude (placement.attitude_deg.y(),
/// nose up positive) is chosen so that a steady solve of the body alone in the case's
/// freestream gives CL = target_cl (solver/trim.hpp). Only for top-level bodies in straight
/// flight (placement and constant velocity: no parent, path, rotation or oscillation).
struct TrimSpec {
  bool enabled = false;     ///< trim this body before the run
  double target_cl = 0.0;   ///< CL wanted [-], finite
  double tolerance = 1e-4;  ///< |CL - target_cl| accepted [-], > 0 (1e-4: well below panel-count effects)
  int max_solves = 10;      ///< steady solves allowed, >= 2 (secant iteration; typically 3-4)
};

/// Rotor-disk downwash on a body under a rotor (the paper's Fig. 10 correction for the fully
/// developed wake, "approximated by a method similar to rotor disk theory"): a uniform
/// momentum-theory induced velocity v_i along -axis is added to the onset flow of the panels whose
/// centroid lies in the cylinder of radius `radius` about the shaft, below the disk (on the -axis
/// side of the hub). It enters the source strengths as the onset flow does: sigma -= n . v_down
/// (solver/simulation.cpp, add_rotor_downwash). Forward-flight momentum theory (Glauert; Leishman,
/// Principles of Helicopter Aerodynamics, 2nd ed., §2.14): lambda_i = CT / (2 sqrt(mu^2 +
/// (lambda_c + lambda_i)^2)), v_i = factor lambda_i Omega R; in hover v_i = sqrt(T / (2 rho A)).
struct DownwashSpec {
  bool enabled = false;
  std::string rotor;                    ///< the rotor body it was resolved from ("" = disk given explicitly)
  double thrust_coefficient = 0.0;      ///< CT = T / (rho pi Omega^2 R^4) [-], thrust along +axis
  Eigen::Vector3d hub{0.0, 0.0, 0.0};   ///< [m] disk centre, this body's frame
  Eigen::Vector3d axis{0.0, 0.0, 1.0};  ///< unit shaft axis (thrust direction), this body's frame
  double radius = 0.0;                  ///< R [m], > 0
  double tip_speed = 0.0;               ///< Omega R [m/s], > 0
  /// Multiple of the disk-plane inflow [-], > 0: 1 at the disk (momentum theory), 2 in the
  /// fully contracted far wake.
  double factor = 1.0;
};

/// Free flight: the body's own loads move it (solver/flight/rigid_body.hpp, docs/flight.md).
/// Only a top-level body with no prescribed motion of its own can be free; its placement and
/// MotionSpec::velocity are the initial pose and the initial velocity of the body origin, and
/// its children (a rotor on a fuselage) move with it as prescribed relative to it.
struct FreeFlightSpec {
  bool enabled = false;
  double mass = 0.0;                  ///< [kg], > 0
  Eigen::Vector3d cg{0.0, 0.0, 0.0};  ///< centre of gravity [m], body frame
  /// Inertia tensor about the CG, body axes [kg m^2]: diagonal I_xx = integral (y^2 + z^2) dm,
  /// off-diagonal the products of inertia with their minus sign (-integral x y dm), H = I w.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rates{0.0, 0.0, 0.0};               ///< initial body rates p, q, r [rad/s], body axes
  std::array<bool, 3> translation{true, true, true};  ///< free along world x, y, z
  std::array<bool, 3> rotation{true, true, true};     ///< free about body x, y, z (roll, pitch, yaw)
  double gravity = 9.80665;                           ///< [m/s^2] along world -z; 0 = none
  Eigen::Vector3d thrust_force{0.0, 0.0, 0.0};        ///< constant force [N], body axes
  Eigen::Vector3d thrust_moment{0.0, 0.0, 0.0};       ///< constant moment about the CG [N m], body axes
  /// Correct the coupling for the apparent mass of the air (solver/free_flight.hpp); off only to
  /// compare with the plain explicit coupling.
  bool apparent_mass = true;
};

/// A rigid body: components moving together, one frame, one prescribed motion.
struct BodySpec {
  std::string name;
  std::string parent;                     ///< name of the body this one moves relative to; "" = world
  std::vector<ComponentSpec> components;  ///< >= 1
  Placement placement;                    ///< initial placement in the parent frame (world if no parent)
  MotionSpec motion;
  ReferenceValues reference;  ///< case reference unless overridden per body
  /// Reference values the case neither gave nor could derive from the specification: those of a
  /// body whose first component is a mesh file, derived from its surface when the body is built
  /// (geometry/reference.hpp, mesh_stats; the file is read then, not when the case is parsed).
  struct FromSurface {
    bool area = false, chord = false, span = false, moment_point = false;
    [[nodiscard]] bool any() const { return area || chord || span || moment_point; }
  } reference_from_surface;
  /// Uniform transpiration velocity V_norm [m/s] through the surface, positive out of the
  /// body into the fluid (paper eq. 12: sigma = W.n + V_norm; jets, boundary-layer
  /// displacement). 0 = solid wall.
  double transpiration = 0.0;
  TrimSpec trim;          ///< pitch trim to a target CL (disabled by default)
  FreeFlightSpec free;    ///< free flight (disabled by default: the motion is prescribed)
  DownwashSpec downwash;  ///< rotor-disk inflow on this body (disabled by default)
};

/// Numerical options of the solver (documented with defaults in docs/case-format.md).
struct SolverOptions {
  /// Distance / panel radius beyond which point-singularity expansions replace the exact panel
  /// integrals. See solver/kernels/influence.hpp for the accuracy this gives.
  double far_field_ratio = 20.0;
  /// Length of the fixed flat wake of a steady solve, in reference spans of its body.
  double steady_wake_length = 50.0;
  /// Linear solve of the doublet strengths. Auto: dense LU while the system matrix stays the
  /// same (a rigid configuration factorises once); when it changes (bodies moving relative to
  /// each other, a changing Kutta row), GMRES preconditioned by the LU factors of each body's
  /// own block, warm-started from the last step, refactorised only when GMRES slows down.
  /// Dense: a new LU whenever the matrix changes (the reference the tests compare with).
  /// Rebuild: every influence matrix rebuilt and a new dense LU every step, rigid or not: the
  /// plain direct method, kept as the baseline of bench/RESULTS.md (slow; same answers).
  enum class Linear { Auto, Dense, Rebuild };
  Linear linear_solver = Linear::Auto;
};

/// Time stepping (paper, "The time-dependent numerical solution ... proceeds as follows").
struct TimeSpec {
  bool unsteady = false;  ///< false: one steady solve with a fixed flat wake
  double dt = 0.0;        ///< time step [s], > 0 when unsteady
  int steps = 0;          ///< number of time steps, >= 1 when unsteady
  /// Impulsive: bodies start from rest in still fluid, the first wake row is shed in step 1.
  /// Steady: step 0 is the converged steady solution with a straight wake of `start_rows`
  /// rows, each one step's travel long, which then moves freely (the paper's flyby start).
  enum class Start { Impulsive, Steady };
  Start start = Start::Impulsive;
  int start_rows = 20;  ///< wake rows of the steady start (the last one extends to steady_wake_length)
  /// Sub-iteration of the free-flight coupling (solver/free_flight.hpp): each step is solved
  /// again where the corrector puts the free bodies, at most `iterations` times, until the
  /// corrector's change falls to `tolerance`. 0: the explicit coupling, one solve per step.
  struct Coupling {
    int iterations = 0;
    double tolerance = 1e-6;
  } coupling;
};

/// Free-wake options (paper eqs. 8, 14 and the vortex core).
struct WakeOptions {
  /// Free: wake points move with the local velocity of all bodies and wakes (force-free
  /// rollup, explicit Euler, eq. 14). Frozen: they move with the undisturbed fluid only.
  enum class Rollup { Free, Frozen };
  Rollup rollup = Rollup::Free;
  /// Length of the newest wake row as a fraction of the trailing edge's travel in one step,
  /// laid along the trailing-edge bisector (paper: 0.25, after Katz & Plotkin).
  double shed_fraction = 0.25;
  /// Cutoff: a vortex segment induces nothing within core_radius (paper). Smooth: a
  /// Rosenhead-Moore regularised core of radius core_radius.
  enum class Core { Cutoff, Smooth };
  Core core = Core::Cutoff;
  /// Vortex-core radius [m]; 0 = 0.001 x the reference chord of the first body (paper).
  double core_radius = 0.0;
  /// How wake rows with frozen strengths act on the bodies (docs/theory.md, "Wakes near
  /// bodies"). Velocity: their induced velocity is part of the onset flow (in the sources and
  /// the surface velocity, with their potential's rate in Bernoulli), which stays bounded when a
  /// sheet sweeps over or through a body. Potential: the paper's C_l mu_l on the right-hand side,
  /// whose mu-jump across the sheet makes the body solution jump when a sheet crosses it.
  enum class BodyInfluence { Velocity, Potential };
  BodyInfluence body_influence = BodyInfluence::Velocity;
  /// Near-panel core, velocity form: a wake vortex line acting on a collocation point is
  /// regularised with the core radius near_core_factor * sqrt(panel area) (or core_radius if
  /// larger), so one point that stands for its whole panel never sees an unbounded velocity.
  /// Range [0, 2]; default 1: a vortex line then induces at most what it induces one panel size
  /// away (measured on the vortex-crossing test: docs/theory.md).
  double near_core_factor = 1.0;
  /// Far-wake truncation for long runs: keep at most this many panel rows per sheet, dropping
  /// the oldest (0 = keep all). Bounds memory and the per-step cost; the effect on the loads of a
  /// given value is measured in bench/RESULTS.md ("Far-wake truncation and merging").
  int max_rows = 0;
  /// Far-wake coarsening: panel rows older than merge_after are merged in pairs (from step
  /// 2 merge_after on, every second step the rows at ages merge_after and merge_after + 1 become
  /// one row, strength the area-weighted mean, so the doublet moment is kept; not next to a
  /// body), halving the panels of the far wake (0 = off; else >= 2, and > own_potential_rows when
  /// that is set). Its potential jump is taken out of Bernoulli's dPhi/dt as for max_rows; effect
  /// on the loads: bench/RESULTS.md.
  int merge_after = 0;
  /// A sheet acts on its own component in the paper's potential form for its newest
  /// own_potential_rows rows and in velocity form beyond (0: every row in potential form). A wing's
  /// own wake never comes back to it; a rotor blade meets its own wake (and starting vortex) after
  /// a revolution, and in potential form that crossing makes the blade's solution jump. Range 0 or
  /// >= 4 (rows: a quarter revolution's steps is a good value for rotors).
  int own_potential_rows = 0;
  /// Summation of the many-panel sums (wake rollup: bodies and wakes on the wake points; a
  /// component's own wake potential on its collocation points). Direct: every pair. Treecode:
  /// Barnes-Hut multipole sums (solver/kernels/treecode.hpp; relative error ~1e-5 at the default
  /// theta). Auto: the treecode for a sum over at least kTreecodeMinPanels (simulation.cpp)
  /// source panels, where it is faster than the direct loops (bench/RESULTS.md).
  enum class Summation { Auto, Direct, Treecode };
  Summation summation = Summation::Auto;
  /// Opening ratio of the treecode, [0.1, 0.6]: smaller is more accurate and slower.
  double treecode_theta = 0.35;
};

/// A named surface point whose Cp history is recorded (like the paper's transducers).
struct ProbeSpec {
  std::string name;
  std::string body;
  Eigen::Vector3d point{0.0, 0.0, 0.0};  ///< [m] body frame; the nearest panel centroid is used
};

/// A plane cut of a body's surface whose Cp is written to cuts.csv (a surface line, like a row
/// of pressure taps along a fuselage's top): every panel the plane crosses, ordered along it.
struct CutSpec {
  std::string name;
  std::string body;
  Eigen::Vector3d point{0.0, 0.0, 0.0};   ///< [m] body frame: a point of the plane, the origin of s
  Eigen::Vector3d normal{0.0, 1.0, 0.0};  ///< body frame, the plane's normal (any length)
  /// Body frame: only panels whose outward normal points this way (n . side > 0) are kept, as
  /// the upper half of a centreline cut; zero keeps the whole cut (a closed loop).
  Eigen::Vector3d side{0.0, 0.0, 0.0};
  /// Body frame: the direction of s, the coordinate along the cut (projected onto the plane).
  Eigen::Vector3d along{1.0, 0.0, 0.0};
  std::vector<double> times;  ///< [s] the steps nearest these; none: the last step
};

/// Everything a Simulation (and trim) takes: nothing of what the run writes, renders or
/// compares with (the case file's output and validation stay with the app).
struct SimulationInput {
  std::string source_file;  ///< case file the input came from, for messages ("" when built in code)
  /// Velocity of the undisturbed fluid in the world frame [m/s]. The solver works in the
  /// frame where this fluid is at rest; a body fixed in a stream U is the same flow as a body
  /// moving at -U.
  Eigen::Vector3d freestream{0.0, 0.0, 0.0};
  std::vector<BodySpec> bodies;
  SolverOptions solver;
  TimeSpec time;
  WakeOptions wake;
  std::vector<ProbeSpec> probes;  ///< surface points whose Cp every step reports
  bool section_loads = true;      ///< report Cl, Cd, Cm per spanwise strip of the wings
  /// Chordwise Cp (chordwise.csv): of the strip nearest each station |eta| (0 root, 1 tip) of
  /// every component with strips, at the steps nearest these times (none: the last step).
  struct Chordwise {
    std::vector<double> stations{0.0, 0.5, 0.75};
    std::vector<double> times;  ///< [s]
  } chordwise;
  std::vector<CutSpec> cuts;  ///< plane cuts whose Cp is written at their times
};

}  // namespace upanel::solver
