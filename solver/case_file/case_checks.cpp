// Checks of a case file across keys and bodies (parents, motion, rotors, probes) and the
// reference values of every body: given at body level, else at case level, else derived.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/text.hpp"
#include "solver/case_file/case_input.hpp"
#include "solver/geometry/attitude.hpp"
#include "solver/geometry/reference.hpp"

namespace upanel::case_file {
namespace {

/// A body whose velocity relative to the fluid is below this fraction of the speeds that make it
/// up (parents' velocities, freestream) stands still: the rest is round-off of rotated frames.
constexpr double kStillTolerance = 1e-12;

/// True when the motion turns or shakes the body frame (beyond the constant velocity).
bool spins_or_oscillates(const MotionSpec& m) { return m.rotation_rate_deg_s != 0.0 || oscillates(m.oscillations); }

/// The index of the body called `name`, or -1.
int body_index(const std::vector<BodyInput>& bodies, const std::string& name) {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].spec.name == name) return static_cast<int>(i);
  return -1;
}

/// "got 'x', expected the name of a body: a, b (did you mean 'b'?)"
std::string unknown_body_message(const std::vector<BodyInput>& bodies, const std::string& name, int exclude = -1) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (static_cast<int>(i) != exclude && !bodies[i].spec.name.empty()) names.push_back(bodies[i].spec.name);
  std::string msg = "got '" + name + "', expected the name of " + (exclude >= 0 ? "another" : "a") + " body" +
                    (names.empty() ? std::string(" (there is none)") : ": " + quote_list(names));
  const std::string guess = closest(name, names);
  if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
  return msg;
}

/// `downwash.rotor` of body i: a spinning child of body i with a rotor geometry; its hub, shaft
/// axis (in body i's frame, through the rotor's placement), radius and tip speed fill the disk.
void resolve_downwash(Diagnostics& d, std::vector<BodyInput>& bodies, std::size_t i) {
  BodyInput& body = bodies[i];
  DownwashSpec& w = body.spec.downwash;
  if (!body.downwash_rotor || w.rotor.empty()) return;
  const Item& at = *body.downwash_rotor;
  const int j = body_index(bodies, w.rotor);
  if (j < 0 || j == static_cast<int>(i)) {
    d.report(at.mark, at.field, unknown_body_message(bodies, w.rotor, static_cast<int>(i)));
    w.enabled = false;
    return;
  }
  const BodyInput& r = bodies[static_cast<std::size_t>(j)];
  const ComponentInput* rotor = nullptr;
  for (const ComponentInput& c : r.components)
    if (c.is_rotor()) rotor = &c;
  const MotionSpec& m = r.spec.motion;
  if (rotor == nullptr || m.rotation_rate_deg_s == 0.0 || r.spec.parent != body.spec.name) {
    d.report(at.mark, at.field,
             "got '" + w.rotor + "', expected a body with a 'type: rotor' geometry, a rotation, and 'parent: " +
                 body.spec.name + "' (the disk is placed in this body's frame)");
    w.enabled = false;
    return;
  }
  const Eigen::Matrix3d rot = geometry::rotation_from_euler_deg(r.spec.placement.attitude_deg);
  w.hub = r.spec.placement.position + rot * m.rotation_point;
  w.axis = (rot * m.rotation_axis).normalized();
  w.radius = rotor->rotor.radius;
  w.tip_speed = std::abs(m.rotation_rate_deg_s) * kDeg * w.radius;
}

/// Resolves `parent` names to indices; returns for each body its parent index (-1 = world) and
/// whether its chain of parents is sound (every parent exists, no cycle). Problems are reported.
std::vector<int> resolve_parents(Diagnostics& d, const std::vector<BodyInput>& bodies, std::vector<bool>& sound) {
  const std::size_t n = bodies.size();
  std::vector<int> parent(n, -1);
  sound.assign(n, true);
  for (std::size_t i = 0; i < n; ++i) {
    const BodyInput& b = bodies[i];
    if (!b.parent) continue;
    if (b.spec.parent.empty()) {  // not a valid name: already reported
      sound[i] = false;
      continue;
    }
    const int j = body_index(bodies, b.spec.parent);
    if (j == static_cast<int>(i)) {
      d.report(b.parent->mark, b.parent->field,
               "got '" + b.spec.parent + "', the body itself; a body cannot be its own parent");
      sound[i] = false;
    } else if (j < 0) {
      d.report(b.parent->mark, b.parent->field, unknown_body_message(bodies, b.spec.parent, static_cast<int>(i)));
      sound[i] = false;
    } else {
      parent[i] = j;
    }
  }
  // Each body has at most one parent, so following parents from any body ends at the world,
  // at a broken link, or in a cycle. 0 = not visited, 1 = on the current walk, 2 = done.
  std::vector<int> state(n, 0);
  std::vector<bool> in_cycle(n, false);
  for (std::size_t start = 0; start < n; ++start) {
    std::vector<int> walk;
    int k = static_cast<int>(start);
    while (k >= 0 && state[static_cast<std::size_t>(k)] == 0) {
      state[static_cast<std::size_t>(k)] = 1;
      walk.push_back(k);
      k = parent[static_cast<std::size_t>(k)];
    }
    if (k >= 0 && state[static_cast<std::size_t>(k)] == 1) {
      // A new cycle: from k along the walk back to k. Report it once, at the first of its bodies in the file.
      const std::vector<int> cycle(std::find(walk.begin(), walk.end(), k), walk.end());
      const int first = *std::min_element(cycle.begin(), cycle.end());
      std::string names = bodies[static_cast<std::size_t>(first)].spec.name;
      int c = first;
      do {
        c = parent[static_cast<std::size_t>(c)];
        names += " -> " + bodies[static_cast<std::size_t>(c)].spec.name;
      } while (c != first);
      const BodyInput& f = bodies[static_cast<std::size_t>(first)];
      d.report(f.parent->mark, f.parent->field,
               "the parents form a cycle: " + names +
                   " (each body moves relative to its parent, so one of them must have no parent)");
      for (int b : cycle) in_cycle[static_cast<std::size_t>(b)] = true;
    }
    for (int w : walk) state[static_cast<std::size_t>(w)] = 2;
  }
  // Sound: every body on the chain up to the world has a valid link and none is in a cycle.
  std::vector<bool> link = sound;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t steps = 0;
    for (int k = static_cast<int>(i); k >= 0 && sound[i]; k = parent[static_cast<std::size_t>(k)])
      if (!link[static_cast<std::size_t>(k)] || in_cycle[static_cast<std::size_t>(k)] || ++steps > n) sound[i] = false;
  }
  return parent;
}

/// How a body frame moves relative to the fluid at t = 0, through its chain of parents.
struct ChainMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< body -> world at t = 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world velocity of the origin from the constant velocities
  double speeds = 0.0;  ///< sum of the speeds added into `velocity` (the scale of its round-off)
  bool path = false;    ///< it or a parent follows a path
  bool spins = false;   ///< it or a parent rotates or oscillates
  bool done = false;
};

void chain_motion(const std::vector<BodyInput>& bodies, const std::vector<int>& parent, std::vector<ChainMotion>& chain,
                  std::size_t i) {
  if (chain[i].done) return;
  ChainMotion c;
  const BodySpec& b = bodies[i].spec;
  if (parent[i] >= 0) {
    const auto p = static_cast<std::size_t>(parent[i]);
    chain_motion(bodies, parent, chain, p);
    c = chain[p];
  }
  c.velocity += c.rotation * b.motion.velocity;
  c.speeds += b.motion.velocity.norm();
  c.rotation = c.rotation * geometry::rotation_from_euler_deg(b.placement.attitude_deg);
  c.path = c.path || bodies[i].has_path;  // an unreadable path is reported already: do not add a second problem
  c.spins = c.spins || spins_or_oscillates(b.motion);
  c.done = true;
  chain[i] = c;
}

/// The default reference velocity (0) must be defined: checks body i, whose chain is sound.
void check_reference_velocity(Diagnostics& d, const BodyInput& body, std::size_t i, const ChainMotion& c,
                              const Eigen::Vector3d& freestream) {
  const ReferenceValues& r = body.spec.reference;
  if (r.velocity != 0.0) return;
  // Velocities that cancel through rotated parent frames leave round-off: that is standing still.
  const double scale = c.speeds + freestream.norm();
  const bool translates = c.path || (c.velocity - freestream).norm() > kStillTolerance * scale;
  if (translates) return;
  if (!c.spins) {
    d.report(
        body.mark, join_index("bodies", i),
        "the body does not move relative to the fluid (its velocity, with its parents', equals the freestream, and "
        "nothing rotates, oscillates or follows a path), so the default reference velocity (its kinematic speed) "
        "is 0: give a freestream, a motion or reference.velocity");
  } else if (r.velocity_mode == ReferenceValues::VrefMode::Body) {
    d.report(
        body.mark, join_index("bodies", i),
        "the body only rotates or oscillates (motion.rotation or motion.oscillations, of it or a parent): its origin "
        "does not translate relative to the fluid, so the default reference velocity (the speed of the body "
        "origin, velocity_mode: body) is 0 or passes through 0: give reference.velocity (e.g. the blade tip "
        "speed) or reference.velocity_mode: local");
  }
}

/// A steady solve has one fixed placement and a constant velocity: other motions need 'time'.
/// Shaft directions closer than this (|sin| of the angle between them) are parallel, and a
/// rotation point closer than this fraction of the radius is on the shaft: round-off of angles
/// written in degrees passes, a real misalignment does not.
constexpr double kShaftAlignmentTolerance = 1e-9;

/// A spinning body with a rotor must spin about the rotor's shaft, through the hub, in the
/// sense the blades were built for (leading edges first).
void check_rotor_motion(Diagnostics& d, const BodyInput& body) {
  const MotionSpec& m = body.spec.motion;
  if (m.rotation_rate_deg_s == 0.0 || !body.rotation) return;
  for (const ComponentInput& c : body.components) {
    if (!c.is_rotor()) continue;
    const Eigen::Vector3d shaft =
        geometry::rotation_from_euler_deg(c.user_placement.attitude_deg) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d hub = c.user_placement.position;
    const Eigen::Vector3d axis = m.rotation_axis.normalized();
    const Item& at = *body.rotation;
    if (axis.cross(shaft).norm() > kShaftAlignmentTolerance) {
      d.report(at.mark, join_key(at.field, "axis"),
               "got " + format_vector(axis) + ", expected the shaft of rotor '" + c.spec.name + "', " +
                   format_vector(shaft) +
                   " in the body frame (the rotor's +z; a tilted rotor is tilted by its placement, and the body spins "
                   "about it)");
      continue;
    }
    if ((m.rotation_point - hub).cross(shaft).norm() > kShaftAlignmentTolerance * c.rotor.radius) {
      d.report(at.mark, join_key(at.field, "point"),
               "got " + format_vector(m.rotation_point) + ", expected a point on the shaft of rotor '" + c.spec.name +
                   "', e.g. its hub " + format_vector(hub) + " (body frame)");
      continue;
    }
    const bool ccw = m.rotation_rate_deg_s * axis.dot(shaft) > 0.0;
    const bool want_ccw = c.rotor.direction == geometry::RotorSpec::Direction::Ccw;
    if (ccw != want_ccw) {
      const Item& dir = c.direction_item ? *c.direction_item : at;
      const char* rate_key = at.node.IsMap() && at.node["rpm"] ? "rpm" : "rate_deg_s";
      d.report(dir.mark, c.direction_item ? dir.field : join_key(at.field, rate_key),
               std::string("rotor '") + c.spec.name + "' is built to turn " + (want_ccw ? "ccw" : "cw") +
                   " seen from above (direction: " + (want_ccw ? "ccw" : "cw") + "), but the body spins " +
                   (ccw ? "ccw" : "cw") + " about its shaft (rate " + format_number(m.rotation_rate_deg_s) +
                   " deg/s about " + format_vector(axis) +
                   "): the blades would move trailing edge first; expected direction: " + (ccw ? "ccw" : "cw") +
                   " or the opposite rate");
    }
  }
}

void check_steady_motion(Diagnostics& d, const BodyInput& body) {
  const MotionSpec& m = body.spec.motion;
  const std::string hint =
      " needs an unsteady run: add a 'time' map (dt and steps); a steady solve (no 'time') takes "
      "the placement and a constant velocity only";
  if (body.has_path && body.path) d.report(body.path->mark, body.path->field, "a path" + hint);
  if (body.rotation && m.rotation_rate_deg_s != 0.0)
    d.report(body.rotation->mark, body.rotation->field, "a rotation" + hint);
  if (body.oscillations && oscillates(m.oscillations))
    d.report(body.oscillations->mark, body.oscillations->field, "an oscillation" + hint);
  if (body.free) d.report(body.free->mark, body.free->field, "free flight" + hint);
}

ReferenceValues merge_reference(const ReferenceInput& body, const ReferenceInput& case_level,
                                const ReferenceValues& derived) {
  ReferenceValues r = derived;
  auto pick = [](const auto& b, const auto& c, const auto& fallback) { return b ? *b : c ? *c : fallback; };
  r.area = pick(body.area, case_level.area, derived.area);
  r.chord = pick(body.chord, case_level.chord, derived.chord);
  r.span = pick(body.span, case_level.span, derived.span);
  r.moment_point = pick(body.moment_point, case_level.moment_point, derived.moment_point);
  r.velocity = pick(body.velocity, case_level.velocity, derived.velocity);
  r.density = pick(body.density, case_level.density, derived.density);
  r.velocity_mode = pick(body.velocity_mode, case_level.velocity_mode, derived.velocity_mode);
  return r;
}

/// The reference values a body's geometry gives (the first wing, else the rotor disk, else the
/// first component as a body of revolution); a mesh body's wait for its surface (its `from`).
ReferenceValues derive_reference(const BodyInput& body, bool& from_surface) {
  from_surface = false;
  ReferenceValues r;
  const std::vector<ComponentInput>& comps = body.components;
  const auto wing = std::find_if(comps.begin(), comps.end(),
                                 [](const ComponentInput& c) { return c.spec.kind == ComponentSpec::Kind::Wing; });
  if (wing != comps.end() && wing->is_rotor()) {
    // Rotor: the disk. span = 2R, because C_T and C_Q take R = span / 2 (simulation.cpp).
    const geometry::RotorSpec& rotor = wing->rotor;
    r.area = std::numbers::pi * rotor.radius * rotor.radius;
    r.span = 2.0 * rotor.radius;
    r.chord = geometry::rotor_blade_area(rotor) /
              (rotor.blades * rotor.radius * (1.0 - rotor.root_cutout));  // mean blade chord
    r.moment_point = wing->user_placement.position;                       // the hub
  } else if (wing != comps.end()) {
    const auto [area, span] = geometry::wing_area_span(wing->spec.wing);
    r.area = area;
    r.span = span;
    r.chord = area / span;
    const geometry::WingStation& root = wing->spec.wing.stations.front();
    const Eigen::Vector3d quarter_chord(root.x_le + 0.25 * root.chord, root.y, root.z_le);
    r.moment_point = geometry::rotation_from_euler_deg(wing->spec.placement.attitude_deg) * quarter_chord +
                     wing->spec.placement.position;
  } else if (comps.front().type == GeometryType::Mesh) {
    from_surface = true;  // the solver derives them from the surface it imports (geometry::mesh_stats)
  } else {
    const ComponentInput& c = comps.front();
    geometry::RevolutionStats s = geometry::profile_stats(c.spec.revolution.profile);
    // Analytic values where the shape has them, so they do not depend on the profile sampling.
    if (c.type == GeometryType::Sphere) s = {2.0 * c.radius, c.radius, c.radius};
    if (c.type == GeometryType::Ellipsoid) s = {2.0 * c.a, c.b, c.a};
    if (c.type == GeometryType::Fuselage) {
      s.length = c.length;
      s.max_radius = c.max_radius;
    }
    r.area = std::numbers::pi * s.max_radius * s.max_radius;
    r.chord = r.span = s.length;
    r.moment_point =
        geometry::rotation_from_euler_deg(c.spec.placement.attitude_deg) * Eigen::Vector3d(s.centroid_x, 0.0, 0.0) +
        c.spec.placement.position;
  }
  return r;
}

}  // namespace

void check_rotor_components(Diagnostics& d, const BodyInput& body, const Item& where) {
  const auto rotors = std::count_if(body.components.begin(), body.components.end(),
                                    [](const ComponentInput& c) { return c.is_rotor(); });
  if (rotors > 1) {
    d.report(where.mark, where.field,
             "body '" + body.spec.name + "' has " + std::to_string(rotors) +
                 " rotor components, expected at most 1 (each rotor spins on its own: give each its own body)");
    return;
  }
  for (const ComponentInput& r : body.components) {
    if (!r.is_rotor()) continue;
    for (const ComponentInput& c : body.components)
      for (const ComponentSpec& b : r.blades)
        if (!c.is_rotor() && c.spec.name == b.name)
          d.report(where.mark, where.field,
                   "component name '" + c.spec.name + "' is also the name of a blade of rotor '" + r.spec.name +
                       "' (blades are named blade1..blade" + std::to_string(r.rotor.blades) +
                       "); rename the component");
  }
}

void resolve_reference(BodyInput& body, const ReferenceInput& case_level) {
  const bool complete = !body.components.empty() && std::all_of(body.components.begin(), body.components.end(),
                                                                [](const ComponentInput& c) { return c.valid; });
  bool from_surface = false;
  const ReferenceValues derived = complete ? derive_reference(body, from_surface) : ReferenceValues{};
  ReferenceValues& r = body.spec.reference;
  r = merge_reference(body.reference, case_level, derived);
  BodySpec::FromSurface& f = body.spec.reference_from_surface;
  f = BodySpec::FromSurface{};
  if (from_surface) {
    f.area = !body.reference.area && !case_level.area;
    f.chord = !body.reference.chord && !case_level.chord;
    f.span = !body.reference.span && !case_level.span;
    f.moment_point = !body.reference.moment_point && !case_level.moment_point;
  }
  // The echo holds every value the body runs with (those waiting for the surface are derived
  // again from it), so a re-read case does not depend on case-level keys or derivations.
  YAML::Node e(YAML::NodeType::Map);
  if (!f.area) e["area"] = echo_number(r.area);
  if (!f.chord) e["chord"] = echo_number(r.chord);
  if (!f.span) e["span"] = echo_number(r.span);
  if (!f.moment_point) e["moment_point"] = echo_vec3(r.moment_point);
  e["velocity"] = echo_number(r.velocity);
  e["velocity_mode"] = std::string(word_of(kVelocityModes, r.velocity_mode));
  e["density"] = echo_number(r.density);
  body.echo["reference"] = e;
}

/// A free body is top level and flies in a fluid of stated density: its loads are dimensional
/// (newtons on kilograms), so the 1.225 kg/m^3 default is not taken silently.
void check_free_body(Diagnostics& d, const BodyInput& body, const ReferenceInput& case_level) {
  if (!body.free) return;
  if (body.parent)
    d.report(body.free->mark, body.free->field,
             "a body with 'parent' cannot be free: its pose would be prescribed by the parent's; make it a top-level "
             "body (no 'parent'), and give its children this body as parent to make them move with it");
  if (!body.reference.density && !case_level.density)
    d.report(body.free->mark, body.free->field,
             "missing 'reference.density' (kg/m^3, at body or case level): a free body's loads are dimensional, so "
             "the fluid density must be stated (0 for no fluid loads)");
}

void check_case(Diagnostics& d, CaseInput& in) {
  CaseFile& spec = in.spec;
  d.begin_cross_checks();
  std::vector<bool> sound;
  const std::vector<int> parent = resolve_parents(d, in.bodies, sound);
  // A check across fields runs only when the fields it reads were read without a problem.
  auto chain_read = [&](std::size_t i) {
    for (int j = static_cast<int>(i); j >= 0; j = parent[static_cast<std::size_t>(j)])
      if (d.failed(join_index("bodies", static_cast<std::size_t>(j)))) return false;
    return !d.failed("freestream") && !d.failed("reference");
  };
  std::vector<ChainMotion> chain(in.bodies.size());
  for (std::size_t i = 0; i < in.bodies.size(); ++i) {
    BodyInput& body = in.bodies[i];
    const bool complete = !body.components.empty() && std::all_of(body.components.begin(), body.components.end(),
                                                                  [](const ComponentInput& c) { return c.valid; });
    resolve_reference(body, in.reference);
    for (const ComponentInput& c : body.components) {
      if (c.is_rotor())
        body.spec.components.insert(body.spec.components.end(), c.blades.begin(), c.blades.end());
      else
        body.spec.components.push_back(c.spec);
    }
    const std::string motion = join_key(join_index("bodies", i), "motion");
    if (complete && !d.failed(motion)) check_rotor_motion(d, body);
    if (!spec.input.time.unsteady && !d.failed("time") && !d.failed(motion)) check_steady_motion(d, body);
    check_free_body(d, body, in.reference);
    if (complete && sound[i] && chain_read(i)) {
      chain_motion(in.bodies, parent, chain, i);
      check_reference_velocity(d, body, i, chain[i], spec.input.freestream);
    }
  }
  for (std::size_t i = 0; i < in.bodies.size(); ++i) resolve_downwash(d, in.bodies, i);
  for (std::size_t i = 0; i < in.probe_bodies.size(); ++i) {
    const std::optional<Item>& pb = in.probe_bodies[i];
    if (pb && body_index(in.bodies, spec.input.probes[i].body) < 0)
      d.report(pb->mark, pb->field, unknown_body_message(in.bodies, spec.input.probes[i].body));
  }
  for (std::size_t i = 0; i < in.cut_bodies.size(); ++i) {
    const std::optional<Item>& cb = in.cut_bodies[i];
    if (cb && body_index(in.bodies, spec.input.cuts[i].body) < 0)
      d.report(cb->mark, cb->field, unknown_body_message(in.bodies, spec.input.cuts[i].body));
  }
  for (BodyInput& body : in.bodies) spec.input.bodies.push_back(body.spec);
}

}  // namespace upanel::case_file
