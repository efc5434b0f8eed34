// The resolved contents of a case file: plain data, every default filled in.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "solver/geometry/revolution.hpp"
#include "solver/geometry/wing.hpp"

namespace upanel {

/// Reference quantities for coefficients. Defaults are filled by the parser (see
/// docs/case-format.md): velocity 0 means "the body's kinematic speed relative to the fluid".
struct ReferenceValues {
  double area = 1.0;                          ///< S [m^2]
  double chord = 1.0;                         ///< c [m] (pitching moment)
  double span = 1.0;                          ///< b [m] (rolling and yawing moments)
  Eigen::Vector3d moment_point{0.0, 0.0, 0.0};  ///< [m], body frame
  double velocity = 0.0;                      ///< V_ref [m/s]; 0 = kinematic speed of the body
  double density = 1.225;                     ///< rho [kg/m^3]
};

/// Position and attitude of a frame relative to its parent. Attitude angles are
/// (roll phi, pitch theta, yaw psi) in degrees; R = Rz(psi) * Ry(theta) * Rx(phi) maps child
/// to parent coordinates. Body axes: x aft, y starboard, z up, so positive pitch is nose up.
struct Placement {
  Eigen::Vector3d position{0.0, 0.0, 0.0};      ///< [m]
  Eigen::Vector3d attitude_deg{0.0, 0.0, 0.0};  ///< [deg] roll, pitch, yaw
};

/// Prescribed motion of a body frame in the inertial (still-fluid) frame.
struct MotionSpec {
  Eigen::Vector3d velocity{0.0, 0.0, 0.0};  ///< translation velocity V0 [m/s], world frame
};

/// One geometric component of a body (e.g. wing, tail, fuselage).
struct ComponentSpec {
  enum class Kind { Wing, Revolution };
  std::string name;
  Kind kind = Kind::Wing;
  WingSpec wing;              ///< used when kind == Wing
  RevolutionSpec revolution;  ///< used when kind == Revolution (sphere, ellipsoid, fuselage, profile)
  Placement placement;        ///< relative to the body frame
};

/// A rigid body: components moving together, one frame, one prescribed motion.
struct BodySpec {
  std::string name;
  std::vector<ComponentSpec> components;  ///< >= 1
  Placement placement;                    ///< initial placement in the world frame
  MotionSpec motion;
  ReferenceValues reference;              ///< case reference unless overridden per body
};

/// Numerical options of the solver (documented with defaults in docs/case-format.md).
struct SolverOptions {
  /// Distance / panel radius beyond which point-singularity expansions replace the exact panel
  /// integrals. See solver/influence.hpp for the accuracy this gives.
  double far_field_ratio = 10.0;
  /// Length of the fixed flat wake of a steady solve, in reference spans of its body.
  double steady_wake_length = 50.0;
};

/// What the run writes.
struct OutputOptions {
  std::string directory;  ///< run directory; "" = runs/<case name> under the working directory
};

struct CaseSpec {
  std::string name;           ///< identifier: [A-Za-z0-9_-]+
  std::string description;
  std::string source_file;    ///< path of the case file as given ("" when parsed from a string)
  /// Velocity of the undisturbed fluid in the world frame [m/s]. The solver works in the
  /// frame where this fluid is at rest; a body fixed in a stream U is the same flow as a body
  /// moving at -U.
  Eigen::Vector3d freestream{0.0, 0.0, 0.0};
  ReferenceValues reference;  ///< case-level defaults
  std::vector<BodySpec> bodies;
  SolverOptions solver;
  OutputOptions output;
  std::string resolved_yaml;  ///< the case with every default filled in, as YAML text
};

}  // namespace upanel
