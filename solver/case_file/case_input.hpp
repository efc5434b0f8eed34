// The case as read, with what the checks across sections need beyond CaseFile (where each key
// is, what was given against what was defaulted), and the section readers of the case module.
// Internal to upanel::case_file: case_parser.cpp reads the top-level schema and calls these.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "solver/case_file/case_file.hpp"
#include "solver/case_file/yaml_reader.hpp"
#include "solver/geometry/rotor.hpp"

namespace upanel::case_file {

using solver::BodySpec;
using solver::ComponentSpec;
using solver::DownwashSpec;
using solver::MotionSpec;
using solver::Oscillation;
using solver::PathPoint;
using solver::Placement;
using solver::ProbeSpec;
using solver::ReferenceValues;
using solver::SolverOptions;
using solver::TimeSpec;
using solver::TrimSpec;
using solver::WakeOptions;

/// Reference keys as given (body or case level); unset = not given.
struct ReferenceInput {
  std::optional<double> area, chord, span, velocity, density;
  std::optional<Eigen::Vector3d> moment_point;
  std::optional<ReferenceValues::VrefMode> velocity_mode;
};

struct ComponentInput {
  ComponentSpec spec;
  GeometryType type = GeometryType::Wing;
  Placement user_placement;  ///< as written (spec.placement has the centring shift applied)
  bool centered = false;     ///< sphere/ellipsoid: origin at the centre
  bool valid = false;        ///< geometry read without problems
  double radius = 0, a = 0, b = 0, length = 0, max_radius = 0, nose_fraction = 0, tail_fraction = 0;
  // type: rotor. The component stands for its blades: `blades` are what the body gets (named
  // blade1..N, placed at the hub placement turned by each blade's azimuth).
  geometry::RotorSpec rotor;
  std::vector<ComponentSpec> blades;
  std::optional<Item> direction_item;  ///< where `direction` is (or the geometry map), for motion checks
  [[nodiscard]] bool is_rotor() const { return type == GeometryType::Rotor; }
};

struct BodyInput {
  BodySpec spec;
  YAML::Mark mark;       ///< of the body's map
  YAML::Mark name_mark;  ///< of its name value
  YAML::Node echo;       ///< the body's map in the resolved echo
  ReferenceInput reference;
  std::vector<ComponentInput> components;
  // Where the keys checked against other bodies and the time block are (when given).
  std::optional<Item> parent, placement, path, rotation, oscillations, trim, free;
  std::optional<Item> downwash, downwash_rotor;  ///< `downwash` and its `rotor` (resolved against the bodies)
  bool has_path = false;                         ///< 'path' or 'path_file' given (even if it had problems)
};

struct CaseInput {
  CaseFile spec;
  ReferenceInput reference;  ///< case-level keys as given
  std::vector<BodyInput> bodies;
  std::vector<std::optional<Item>> probe_bodies;  ///< output.probes[i].body, checked against the bodies
  std::vector<std::optional<Item>> cut_bodies;    ///< output.cuts[i].body, likewise
};

// ---- read_geometry.cpp

/// `placement: {position, attitude_deg}` (defaults when absent), echoed into `echo`.
[[nodiscard]] Placement read_placement(Diagnostics& d, const std::optional<Item>& it, YAML::Node echo);
/// `reference:` keys as given, echoed as given into `echo` (when defined).
[[nodiscard]] ReferenceInput read_reference(Diagnostics& d, const std::optional<Item>& it, YAML::Node echo);
/// Reads a `geometry:` map into `out` (name and user placement already set), echoed into `echo`.
void read_geometry(Diagnostics& d, const Item& it, const std::filesystem::path& base_dir, ComponentInput& out,
                   YAML::Node echo);

// ---- read_motion.cpp

/// `motion:` of a body, echoed into `echo`.
void read_motion(Diagnostics& d, const Item& it, const std::filesystem::path& base_dir, BodyInput& body,
                 YAML::Node echo);
/// `trim:` of a body whose parent and motion are read.
void read_trim(Diagnostics& d, BodyInput& body, YAML::Node echo);
/// `downwash:` of a body (the rotor name is resolved once every body is read: resolve_downwash).
void read_downwash(Diagnostics& d, BodyInput& body, YAML::Node echo);
/// Pose on a path at time t: the end rows are held, linear in position and angles between rows.
[[nodiscard]] Placement path_pose(const std::vector<PathPoint>& path, double t);
[[nodiscard]] bool oscillates(const std::vector<Oscillation>& oscillations);

// ---- case_checks.cpp: checks across keys and bodies, and the reference values

/// A body holds at most one rotor, and its blades (blade1..N) must not share a name with
/// another component (loads.csv has a column per component).
void check_rotor_components(Diagnostics& d, const BodyInput& body, const Item& where);
/// The reference values of body `body` (given at body level, else case level, else derived
/// from its geometry), and which of them wait for the surface of a mesh body.
void resolve_reference(BodyInput& body, const ReferenceInput& case_level);
/// Every check that needs several bodies or sections: parents (unknown, self, cycles), the
/// reference velocity of bodies that do not move, rotor spin against the blades, steady-case
/// motion, downwash rotors, probe bodies. Fills spec.input.bodies.
void check_case(Diagnostics& d, CaseInput& in);

// ---- overrides.cpp

/// Applies each --set override to the tree; problems with the override itself are reported,
/// and the fields that were set are registered so later problems under them are attributed to --set.
void apply_overrides(Diagnostics& d, YAML::Node& root, const std::vector<std::string>& overrides);

}  // namespace upanel::case_file
