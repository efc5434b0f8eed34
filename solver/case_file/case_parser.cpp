// Case files: YAML text (plus --set overrides) -> validated CaseFile and its resolved YAML echo.
//
// The schema is documented key by key in docs/case-format.md; keep the two in step. Reading
// never stops at the first problem: every reader reports into Diagnostics and carries on with
// a default, and parse_case throws one InputError with everything found. Every reader also
// writes what it read into the echo (yaml_reader.hpp, MapView), which is the resolved case.
// This file reads the top-level schema; the sections are in read_geometry.cpp,
// read_motion.cpp, case_checks.cpp and overrides.cpp.
#include "solver/case_file/case_parser.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <system_error>
#include <tuple>
#include <utility>

#include "common/csv.hpp"
#include "common/curve_names.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_input.hpp"

namespace upanel::case_file {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kTopKeys = {"name",   "description", "freestream", "reference", "bodies",
                                           "solver", "time",        "wake",       "output",    "validation"};
const std::vector<std::string> kBodyKeys = {"name",     "parent",     "placement",     "motion", "reference",
                                            "geometry", "components", "transpiration", "trim",   "downwash"};

/// `end_time` must be a whole number of steps to this fraction of end_time (round-off of a
/// decimal dt such as 0.1 passes, half a step does not).
constexpr double kWholeStepsTolerance = 1e-9;

/// An item for a section that is absent: read as an empty map, so its defaults are echoed.
Item absent(const Item& parent, const std::string& key) {
  return Item{YAML::Node(YAML::NodeType::Undefined), parent.mark, join_key(parent.field, key)};
}

Eigen::Vector3d read_freestream(Diagnostics& d, const Item& it, YAML::Node echo) {
  if (it.node.IsMap()) {
    MapView m(d, it, echo);
    m.flow();
    m.check_keys({"speed", "alpha_deg", "beta_deg"});
    const double speed = m.required_number("speed", kSpeed).value_or(0.0);
    const double a = m.number_or("alpha_deg", 0.0, {-180.0, 180.0, false, false, "deg"}) * kDeg;
    const double b = m.number_or("beta_deg", 0.0, {-90.0, 90.0, false, false, "deg"}) * kDeg;
    return speed * Eigen::Vector3d(std::cos(a) * std::cos(b), -std::sin(b), std::sin(a) * std::cos(b));
  }
  if (it.node.IsSequence()) {
    const Eigen::Vector3d v = read_vec3(d, it, kVelocityComponent).value_or(Eigen::Vector3d::Zero());
    echo = echo_vec3(v);
    return v;
  }
  d.report(it.mark, it.field,
           "got " + describe(it.node) + ", expected a velocity [vx, vy, vz] [m/s] or {speed, alpha_deg, beta_deg}");
  return Eigen::Vector3d::Zero();
}

void read_components(Diagnostics& d, const Item& list, const fs::path& base_dir, BodyInput& body, YAML::Node echo) {
  if (!list.node.IsSequence() || list.node.size() == 0) {
    d.report(list.mark, list.field, "got " + describe(list.node) + ", expected a list of at least 1 component");
    return;
  }
  NameRegistry names("component", "body '" + body.spec.name + "'");
  for (std::size_t i = 0; i < list.node.size(); ++i) {
    const Item ci = element(list, list.node[i], i);
    YAML::Node component(YAML::NodeType::Map);
    MapView cm(d, ci, component);
    cm.check_keys({"name", "placement", "geometry"});
    if (!cm.valid()) continue;
    ComponentInput c;
    if (const std::optional<std::string> name = cm.name("name", true)) {
      names.add(d, *name, *cm.get("name"));
      c.spec.name = *name;
    }
    c.user_placement = read_placement(d, cm.get("placement"), cm.echo_child("placement"));
    if (const std::optional<Item> g = cm.require("geometry"))
      read_geometry(d, *g, base_dir, c, cm.echo_child("geometry"));
    body.components.push_back(std::move(c));
    echo.push_back(component);
  }
}

BodyInput read_body(Diagnostics& d, const Item& it, const fs::path& base_dir, YAML::Node echo) {
  BodyInput body;
  body.mark = body.name_mark = it.mark;
  body.echo = echo;
  MapView m(d, it, echo);
  m.check_keys(kBodyKeys);
  if (!m.valid()) return body;
  if (const std::optional<std::string> name = m.name("name", true)) {
    body.spec.name = *name;
    body.name_mark = m.get("name")->mark;
  } else if (const std::optional<Item> n = m.get("name")) {
    body.name_mark = n->mark;
  }
  if ((body.parent = m.get("parent"))) body.spec.parent = m.name("parent", false).value_or("");
  body.placement = m.get("placement");
  body.spec.placement = read_placement(d, body.placement, m.echo_child("placement"));
  if (const std::optional<Item> mo = m.get("motion")) read_motion(d, *mo, base_dir, body, m.echo_child("motion"));
  if (body.has_path) {
    // A path replaces placement and velocity: the initial pose is the path's at t = 0.
    if (body.placement)
      d.report(body.placement->mark, body.placement->field,
               "a path replaces placement and velocity: the body's initial position and attitude are the path's at "
               "t = 0; remove 'placement' (or the path)");
    echo.remove("placement");
    if (!body.spec.motion.path.empty()) body.spec.placement = path_pose(body.spec.motion.path, 0.0);
  }
  body.spec.transpiration = m.number_or("transpiration", 0.0, kVelocityComponent);
  if ((body.trim = m.get("trim"))) read_trim(d, body, m.echo_child("trim"));
  if ((body.downwash = m.get("downwash"))) read_downwash(d, body, m.echo_child("downwash"));
  // The body's reference keys as given; the values it runs with are echoed by resolve_reference.
  YAML::Node scratch(YAML::NodeType::Map);
  body.reference = read_reference(d, m.get("reference"), scratch);
  m.consume("reference");

  const std::optional<Item> geometry = m.get("geometry");
  const std::optional<Item> components = m.get("components");
  if (geometry && components) {
    m.consume("geometry");
    m.consume("components");
    d.report(components->mark, components->field,
             "give either 'geometry' (one component named after the body) or 'components', not both");
  } else if (geometry) {
    ComponentInput c;
    c.spec.name = body.spec.name;
    read_geometry(d, *geometry, base_dir, c, m.echo_child("geometry"));
    body.components.push_back(std::move(c));
  } else if (components) {
    read_components(d, *components, base_dir, body, m.echo_child("components"));
  } else {
    d.report(m.self().mark, m.self().field,
             "missing required key 'geometry' (or 'components', a list of named geometries)");
  }
  check_rotor_components(d, body, geometry ? *geometry : components ? *components : m.self());
  return body;
}

/// Returns where `coupling` is, when given (it needs a free body).
std::optional<Item> read_time(Diagnostics& d, const Item& it, TimeSpec& t, YAML::Node echo) {
  t.unsteady = true;
  MapView m(d, it, echo);
  m.check_keys({"dt", "steps", "end_time", "start", "start_rows", "coupling"});
  if (!m.valid()) return std::nullopt;
  const std::optional<double> dt = m.required_number("dt", {0.0, kMaxTime, true, false, "s", kTimeWhy});
  t.dt = dt.value_or(0.0);
  const std::optional<Item> steps = m.get("steps");
  const std::optional<Item> end = m.get("end_time");
  if (steps && end) {
    m.consume("steps");
    m.consume("end_time");
    d.report(end->mark, end->field, "give either 'steps' or 'end_time' (= steps x dt), not both");
  } else if (steps) {
    t.steps = m.int_or("steps", 0, 1);
  } else if (end) {
    const std::optional<double> e = m.number("end_time", {0.0, kMaxTime, true, false, "s", kTimeWhy});
    if (e && dt) {
      const double n = std::round(*e / *dt);
      if (n < 1.0 || std::abs(n * *dt - *e) > kWholeStepsTolerance * *e) {
        d.report(end->mark, end->field,
                 "got " + end->node.Scalar() + ", expected a whole number of time steps of dt = " + format_number(*dt) +
                     " s (it is " + format_sig(*e / *dt) + " steps), or give 'steps'");
      } else if (n > std::numeric_limits<int>::max()) {
        d.report(end->mark, end->field,
                 "got " + end->node.Scalar() + ", which is more than 2^31 - 1 steps of dt = " + format_number(*dt));
      } else {
        t.steps = static_cast<int>(n);
      }
    }
  } else {
    d.report(it.mark, it.field, "missing required key 'steps' (or 'end_time')");
  }
  t.start = m.choice_or("start", kTimeStarts, t.start);
  t.start_rows = m.int_or("start_rows", t.start_rows, 1);
  if (const std::optional<Item> coupling = m.get("coupling")) {
    m.consume("coupling");
    MapView cm(d, *coupling, m.echo_child("coupling"));
    cm.flow();
    cm.check_keys({"iterations", "tolerance"});
    if (cm.valid()) {
      // Each iteration is one more solve of the step: beyond a few, a step that has not
      // converged needs a smaller dt, not more passes.
      constexpr int kMaxCouplingIterations = 100;
      t.coupling.iterations = cm.int_or("iterations", t.coupling.iterations, 0);
      if (const std::optional<Item> n = cm.get("iterations"); n && t.coupling.iterations > kMaxCouplingIterations) {
        d.report(n->mark, n->field,
                 "got " + n->node.Scalar() + ", expected at most " + std::to_string(kMaxCouplingIterations) +
                     " (each is one more solve of the step; a step that does not converge in a few needs a "
                     "smaller dt)");
        t.coupling.iterations = 0;
      }
      t.coupling.tolerance = cm.number_or(
          "tolerance", t.coupling.tolerance,
          {0.0, 1.0, true, true, "", "the change is relative to the airspeed: 1 or more would accept any first guess"});
    }
    return coupling;
  }
  return std::nullopt;
}

void read_solver(Diagnostics& d, const Item& it, SolverOptions& s, YAML::Node echo) {
  MapView m(d, it, echo);
  m.check_keys({"far_field_ratio", "steady_wake_length", "linear_solver"});
  s.far_field_ratio = m.number_or("far_field_ratio", s.far_field_ratio,
                                  {1.0, 1e6, false, false, "", "beyond 1e6 every panel pair is exact already"});
  s.steady_wake_length =
      m.number_or("steady_wake_length", s.steady_wake_length,
                  {0.0, 1e4, true, false, "reference spans",
                   "beyond 10 000 spans the wake's far end changes no load (its influence falls as 1/distance^2)"});
  s.linear_solver = m.choice_or("linear_solver", kLinearSolvers, s.linear_solver);
}

void read_wake(Diagnostics& d, const Item& it, WakeOptions& w, YAML::Node echo) {
  MapView m(d, it, echo);
  m.check_keys({"rollup", "shed_fraction", "core", "core_radius", "body_influence", "near_core_factor", "max_rows",
                "summation", "treecode_theta", "own_potential_rows", "merge_after"});
  w.rollup = m.choice_or("rollup", kRollups, w.rollup);
  w.shed_fraction = m.number_or("shed_fraction", w.shed_fraction, {0.0, 1.0, true, false, ""});
  w.core = m.choice_or("core", kCores, w.core);
  w.core_radius = m.number_or("core_radius", w.core_radius, {0.0, kMaxLength, false, false, "m", kLengthWhy});
  w.body_influence = m.choice_or("body_influence", kBodyInfluences, w.body_influence);
  w.near_core_factor = m.number_or("near_core_factor", w.near_core_factor, {0.0, 2.0, false, false, ""});
  w.max_rows = m.int_or("max_rows", w.max_rows, 0);
  w.summation = m.choice_or("summation", kSummations, w.summation);
  w.treecode_theta = m.number_or("treecode_theta", w.treecode_theta, {0.1, 0.6, false, false, ""});
  if (const std::optional<Item> o = m.get("own_potential_rows")) {
    const int v = m.int_or("own_potential_rows", 0, 0);
    if (v != 0 && v < 4)
      d.report(o->mark, o->field, "got " + std::to_string(v) + ", expected 0 (off) or an integer >= 4");
    else
      w.own_potential_rows = v;
  }
  m.echo("own_potential_rows", echo_int(w.own_potential_rows));
  if (const std::optional<Item> o = m.get("merge_after")) {
    const int v = m.int_or("merge_after", 0, 0);
    if (v == 1) {
      d.report(o->mark, o->field, "got 1, expected 0 (off) or an integer >= 2 (the newest rows stay as shed)");
    } else if (v != 0 && w.own_potential_rows > 0 && v <= w.own_potential_rows) {
      d.report(o->mark, o->field,
               "got " + std::to_string(v) + ", expected 0 or more than wake.own_potential_rows (" +
                   std::to_string(w.own_potential_rows) + "): rows are merged only after they act in velocity form");
    } else {
      w.merge_after = v;
    }
  }
  m.echo("merge_after", echo_int(w.merge_after));
}

/// A camera or field word of the renderer: recorded with where it was, checked by the app.
std::string render_word(MapView& m, const std::string& key, const std::string& fallback, const char* what,
                        InputProblem& at, bool echo_default = true) {
  const std::optional<Item> it = m.get(key);
  std::string v = fallback;
  if (it) {
    v = m.text(key, what).value_or(fallback);
    at = m.diagnostics().locate(it->mark, it->field);
  }
  if (it || echo_default) m.echo(key, YAML::Node(v));
  return v;
}

void read_render(Diagnostics& d, const Item& it, RenderRequest& rr, YAML::Node echo) {
  MapView rm(d, it, echo);
  rm.check_keys({"camera", "views", "field", "size", "every", "video", "fps", "wake_extent"});
  if (!rm.valid()) return;
  rr.enabled = true;
  const std::optional<Item> c = rm.get("camera");
  const std::optional<Item> vs = rm.get("views");
  rr.camera = render_word(rm, "camera", rr.camera, "a camera name", rr.camera_at, !vs);
  if (vs) {
    if (c) d.report(c->mark, c->field, "give either camera (one view) or views (several), not both");
    YAML::Node list = rm.echo_child("views");
    if (!vs->node.IsSequence() || vs->node.size() == 0) {
      d.report(vs->mark, vs->field,
               "got " + describe(vs->node) + ", expected a non-empty list of views {camera, name, field}");
    } else {
      NameRegistry names("view");
      for (std::size_t i = 0; i < vs->node.size(); ++i) {
        const Item vi = element(*vs, vs->node[i], i);
        YAML::Node entry(YAML::NodeType::Map);
        MapView vm(d, vi, entry);
        vm.flow();
        vm.check_keys({"camera", "name", "field"});
        if (!vm.valid()) continue;
        RenderViewSpec view;
        if (vm.require("camera")) view.camera = render_word(vm, "camera", view.camera, "a camera name", view.camera_at);
        view.field = render_word(vm, "field", "", "a field name", view.field_at, false);
        view.name = view.camera;
        const std::optional<Item> vn = vm.get("name");
        if (vn) view.name = vm.name("name", false).value_or(view.name);
        vm.echo("name", YAML::Node(view.name));
        names.add(d, view.name, vn ? *vn : vi);
        rr.views.push_back(std::move(view));
        list.push_back(entry);
      }
    }
  }
  rr.field = render_word(rm, "field", rr.field, "a field name", rr.field_at);
  if (const std::optional<Item> sz = rm.get("size")) {
    if (sz->node.IsSequence() && sz->node.size() == 2) {
      const std::optional<int> w = read_int(d, element(*sz, sz->node[0], 0), 16);
      const std::optional<int> h = read_int(d, element(*sz, sz->node[1], 1), 16);
      if (w && h) {
        rr.width = *w;
        rr.height = *h;
      }
    } else {
      d.report(sz->mark, sz->field, "got " + describe(sz->node) + ", expected [width, height] in pixels");
    }
  }
  YAML::Node size = echo_empty_list();
  size.push_back(std::to_string(rr.width));
  size.push_back(std::to_string(rr.height));
  rm.echo("size", size);
  rr.every = rm.int_or("every", rr.every, 1);
  rr.video = rm.bool_or("video", rr.video);
  rr.fps = rm.number_or("fps", rr.fps, {0.0, 240.0, false, false, "1/s"});  // 0: automatic
  rr.wake_extent = rm.number("wake_extent", {-kInf, kInf, true, true, "body sizes"});
}

void read_probes(Diagnostics& d, const Item& it, CaseInput& in, YAML::Node& echo) {
  echo = echo_empty_list();
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a list of probes {name, body, point}");
    return;
  }
  NameRegistry names("probe");
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item pi = element(it, it.node[i], i);
    YAML::Node entry(YAML::NodeType::Map);
    MapView pm(d, pi, entry);
    pm.flow();
    pm.check_keys({"name", "body", "point"});
    if (!pm.valid()) continue;
    ProbeSpec p;
    if (const std::optional<std::string> name = pm.name("name", true)) {
      names.add(d, *name, *pm.get("name"));
      p.name = *name;
    }
    const std::optional<Item> body = pm.get("body");
    p.body = pm.name("body", true).value_or("");
    in.probe_bodies.push_back(p.body.empty() ? std::nullopt : body);
    if (pm.require("point")) p.point = pm.vec3("point", kCoordinate).value_or(p.point);
    in.spec.input.probes.push_back(p);
    echo.push_back(entry);
  }
}

/// A list of numbers within `limits`, ascending when `ascending`; problems at each element.
std::vector<double> read_number_list(Diagnostics& d, const Item& it, const Limits& limits, bool ascending,
                                     YAML::Node& echo) {
  std::vector<double> out;
  echo = echo_empty_list();
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a list of numbers, e.g. [0, 0.5, 0.75]");
    return out;
  }
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item e = element(it, it.node[i], i);
    const std::optional<double> v = read_number(d, e, limits);
    if (!v) continue;
    if (ascending && !out.empty() && *v <= out.back()) {
      d.report(e.mark, e.field,
               "got " + format_number(*v) + ", expected > " + format_number(out.back()) + " (the list ascends)");
      continue;
    }
    out.push_back(*v);
    echo.push_back(format_number(*v));
  }
  return out;
}

YAML::Node echo_numbers(const std::vector<double>& values) {
  YAML::Node n = echo_empty_list();
  for (double v : values) n.push_back(format_number(v));
  return n;
}

void read_chordwise(Diagnostics& d, const Item& it, solver::SimulationInput::Chordwise& out, YAML::Node echo) {
  MapView m(d, it, echo);
  m.check_keys({"stations", "times"});
  if (!m.valid()) return;
  YAML::Node list;
  if (const std::optional<Item> s = m.get("stations"))
    out.stations = read_number_list(d, *s, {0.0, 1.0, false, false, "", "|eta|: 0 root, 1 tip"}, true, list);
  m.echo("stations", echo_numbers(out.stations));
  if (const std::optional<Item> t = m.get("times"))
    out.times = read_number_list(d, *t, {0.0, kInf, false, false, "s"}, true, list);
  m.echo("times", echo_numbers(out.times));
}

void read_cuts(Diagnostics& d, const Item& it, CaseInput& in, YAML::Node& echo) {
  echo = echo_empty_list();
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a list of cuts {name, body, normal, ...}");
    return;
  }
  NameRegistry names("cut");
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item ci = element(it, it.node[i], i);
    YAML::Node entry(YAML::NodeType::Map);
    MapView m(d, ci, entry);
    m.flow();
    m.check_keys({"name", "body", "point", "normal", "side", "along", "times"});
    if (!m.valid()) continue;
    solver::CutSpec c;
    if (const std::optional<std::string> name = m.name("name", true)) {
      names.add(d, *name, *m.get("name"));
      c.name = *name;
    }
    const std::optional<Item> body = m.get("body");
    c.body = m.name("body", true).value_or("");
    in.cut_bodies.push_back(c.body.empty() ? std::nullopt : body);
    c.point = m.vec3_or("point", c.point, kCoordinate);
    const auto direction = [&](const char* key, const Eigen::Vector3d& fallback, bool zero_allowed,
                               const char* what) -> Eigen::Vector3d {
      const std::optional<Item> at = m.get(key);
      const Eigen::Vector3d v = m.vec3_or(key, fallback, kAnyNumber);
      if (at && !zero_allowed && v.squaredNorm() == 0.0 && !d.failed(at->field))
        d.report(at->mark, at->field, "got [0, 0, 0], expected a non-zero vector (" + std::string(what) + ")");
      return v;
    };
    c.normal = direction("normal", c.normal, false, "the plane's normal, body frame");
    c.side = direction("side", c.side, true, "");
    c.along = direction("along", c.along, false, "the direction of s along the cut, body frame");
    if (c.normal.squaredNorm() > 0.0 && c.along.squaredNorm() > 0.0 &&
        c.along.normalized().cross(c.normal.normalized()).norm() < 1e-6) {
      const std::optional<Item> at = m.get("along");
      const Item& where = at ? *at : ci;
      d.report(where.mark, at ? at->field : join_key(ci.field, "along"),
               "got " + format_vector(c.along) + " along the normal " + format_vector(c.normal) +
                   ", expected a direction in the plane (s is measured along it; default [1, 0, 0])");
    }
    YAML::Node list;
    if (const std::optional<Item> t = m.get("times"))
      c.times = read_number_list(d, *t, {0.0, kInf, false, false, "s"}, true, list);
    m.echo("times", echo_numbers(c.times));
    in.spec.input.cuts.push_back(c);
    echo.push_back(entry);
  }
}

void read_output(Diagnostics& d, const Item& it, CaseInput& in, YAML::Node echo) {
  OutputOptions& out = in.spec.output;
  MapView m(d, it, echo);
  m.check_keys({"directory", "snapshot_every", "section_loads", "chordwise", "cuts", "probes", "render", "report"});
  out.directory = m.text_or("directory", out.directory, "a directory path");
  out.snapshot_every = m.int_or("snapshot_every", out.snapshot_every, 1);
  in.spec.input.section_loads = m.bool_or("section_loads", in.spec.input.section_loads);
  if (const std::optional<Item> c = m.get("chordwise")) {
    read_chordwise(d, *c, in.spec.input.chordwise, m.echo_child("chordwise"));
  } else {
    YAML::Node e = m.echo_child("chordwise");
    e["stations"] = echo_numbers(in.spec.input.chordwise.stations);
    e["times"] = echo_numbers(in.spec.input.chordwise.times);
  }
  out.report = m.bool_or("report", out.report);
  if (const std::optional<Item> r = m.get("render"); r && !r->node.IsScalar()) {
    read_render(d, *r, out.render, m.echo_child("render"));
  } else {
    out.render.enabled = r ? read_bool(d, *r).value_or(false) : false;
    m.echo("render", echo_bool(out.render.enabled));
  }
  YAML::Node probes = echo_empty_list();
  if (const std::optional<Item> p = m.get("probes")) read_probes(d, *p, in, probes);
  m.echo("probes", probes);
  YAML::Node cuts = echo_empty_list();
  if (const std::optional<Item> c = m.get("cuts")) read_cuts(d, *c, in, cuts);
  m.echo("cuts", cuts);
}

/// Columns x_column and y_column of v.reference into v.reference_x/_y; problems at the file's
/// line and column (the header line for a missing column of `entry`), or at `at` (the
/// reference key) when it cannot be read.
void read_reference_curve(Diagnostics& d, const Item& entry, const Item& at, ValidationSpec& v) {
  try {
    const CsvTable table = read_csv(v.reference);
    const int xi = table.column(v.x_column), yi = table.column(v.y_column);
    for (const auto& [index, name, key] :
         {std::tuple(xi, v.x_column, "x_column"), std::tuple(yi, v.y_column, "y_column")})
      if (index < 0)
        d.report_in(v.reference, table.header_line, 0, join_key(entry.field, key),
                    "got '" + name + "', expected a column of the header: " + quote_list(table.header));
    if (xi < 0 || yi < 0) return;
    for (const CsvRow& row : table.rows) {
      const double x = table.number(row, xi), y = table.number(row, yi);
      const InputProblem where = table.problem_at(row, std::isfinite(x) ? yi : xi, "");
      if (!std::isfinite(x) || !std::isfinite(y)) {
        d.report_in(where.file, where.line, where.column, at.field, "expected a finite number");
        return;
      }
      if (!v.reference_x.empty() && x <= v.reference_x.back()) {
        const InputProblem wx = table.problem_at(row, xi, "");
        d.report_in(wx.file, wx.line, wx.column, at.field,
                    "column '" + v.x_column + "': got " + format_number(x) + ", expected > " +
                        format_number(v.reference_x.back()) + " (x increases down the file)");
        return;
      }
      v.reference_x.push_back(x);
      v.reference_y.push_back(y);
    }
    if (v.reference_x.size() < 2)
      d.report_in(v.reference, 0, 0, at.field,
                  "got " + std::to_string(v.reference_x.size()) + " data row(s), expected at least 2");
  } catch (const CsvError& e) {
    for (InputProblem p : e.problems()) {
      p.field = at.field + (p.field.empty() ? "" : ": " + p.field);
      d.add(std::move(p));
    }
  } catch (const IoError& e) {
    d.report(at.mark, at.field, e.what());
  }
}

constexpr Words<ValidationSpec::Error, 2> kErrorKinds{
    {{"relative", ValidationSpec::Error::Relative}, {"absolute", ValidationSpec::Error::Absolute}}};

/// Problems of a validation `against` that names a cut, a chordwise curve or a free body's
/// flight.csv column the case does not write (a loads column is checked when the run's columns
/// are known). `free_bodies`: the bodies with `motion.free`.
void check_against(Diagnostics& d, const Item& at, const std::string& against, const solver::SimulationInput& input,
                   const std::vector<std::string>& free_bodies) {
  if (against.rfind("flight:", 0) == 0) {
    const std::string form = "expected flight:BODY.COLUMN";
    const std::string bodies =
        free_bodies.empty() ? " (the case has none)" : std::string(": ") + quote_list(free_bodies);
    const std::optional<FlightName> n = parse_flight_name(against);
    if (!n) {
      d.report(at.mark, at.field,
               "got '" + against + "', " + form + " with BODY a free body (motion.free)" + bodies +
                   " and COLUMN a column of flight.csv: " + quote_list(flight_curve_columns()));
    } else if (std::find(free_bodies.begin(), free_bodies.end(), n->body) == free_bodies.end()) {
      std::string msg = "got '" + against + "', " + form + " with BODY a free body (motion.free)" + bodies;
      const std::string guess = closest(n->body, free_bodies);
      if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
      d.report(at.mark, at.field, msg);
    } else if (const std::vector<std::string>& columns = flight_curve_columns();
               std::find(columns.begin(), columns.end(), n->column) == columns.end()) {
      std::string msg =
          "got '" + against + "', " + form + " with COLUMN a column of flight.csv: " + quote_list(columns);
      const std::string guess = closest(n->column, columns);
      if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
      d.report(at.mark, at.field, msg);
    }
  } else if (against.rfind("cut:", 0) == 0) {
    std::vector<std::string> names;
    for (const solver::CutSpec& c : input.cuts) names.push_back(c.name);
    if (std::find(names.begin(), names.end(), against.substr(4)) == names.end())
      d.report(at.mark, at.field,
               "got '" + against + "', expected cut:NAME with NAME one of output.cuts" +
                   (names.empty() ? " (the case has none)" : ": " + quote_list(names)));
  } else if (against.rfind("chordwise:", 0) == 0) {
    const std::optional<ChordwiseName> n = parse_chordwise_name(against);
    const bool listed = n && std::any_of(input.chordwise.stations.begin(), input.chordwise.stations.end(),
                                         [&](double s) { return std::abs(s - n->station) <= 1e-9; });
    if (!listed) {
      std::string stations;
      for (double s : input.chordwise.stations) stations += (stations.empty() ? "" : ", ") + format_number(s);
      d.report(at.mark, at.field,
               "got '" + against +
                   "', expected chordwise:BODY.COMPONENT@ETA:upper (or :lower) with ETA one of "
                   "output.chordwise.stations [" +
                   stations + "]");
    }
  }
}

void read_validation(Diagnostics& d, const Item& it, const fs::path& base_dir, const solver::SimulationInput& input,
                     const std::vector<std::string>& free_bodies, std::vector<ValidationSpec>& out, YAML::Node echo) {
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a list of reference curves");
    return;
  }
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item vi = element(it, it.node[i], i);
    YAML::Node entry(YAML::NodeType::Map);
    MapView m(d, vi, entry);
    m.check_keys({"name", "reference", "x_column", "y_column", "against", "x_scale", "x_offset", "y_scale", "y_offset",
                  "normalise", "x_min", "x_max", "tolerance", "error", "x_label", "y_label", "reference_label",
                  "source"});
    if (!m.valid()) continue;
    ValidationSpec v;
    auto required = [&](const char* key, std::string& target) {
      if (m.require(key)) target = m.text(key).value_or(target);
    };
    required("name", v.name);
    if (const std::optional<Item> r = m.require("reference")) {
      m.consume("reference");
      if (const std::optional<std::string> ref = read_string(d, *r, "a CSV file path")) {
        fs::path p(*ref);
        if (p.is_relative()) p = base_dir / p;
        p = p.lexically_normal();
        std::error_code ec;
        if (std::string why = input_file_problem(p.string()); !why.empty())
          d.report(r->mark, r->field,
                   "reference file '" + p.string() + "' " + (why == "no such file" ? "not found" : why) +
                       " (relative to the case file's directory)");
        v.reference = p.string();
        m.echo("reference", echo_text(v.reference));
      }
    }
    required("x_column", v.x_column);
    required("y_column", v.y_column);
    required("against", v.against);
    if (const std::optional<Item> a = m.get("against"); a && !v.against.empty())
      check_against(d, *a, v.against, input, free_bodies);
    v.x_scale = m.number_or("x_scale", v.x_scale, kAnyNumber);
    v.x_offset = m.number_or("x_offset", v.x_offset, kAnyNumber);
    v.y_scale = m.number_or("y_scale", v.y_scale, kAnyNumber);
    v.y_offset = m.number_or("y_offset", v.y_offset, kAnyNumber);
    v.normalise_by_steady = m.choice_or("normalise", kNormalise, v.normalise_by_steady);
    if (const std::optional<Item> n = m.get("normalise"); n && v.normalise_by_steady && parse_flight_name(v.against))
      d.report(n->mark, n->field,
               "got 'steady' with against '" + v.against +
                   "': a steady solve has no free flight to divide by; scale the curve with y_scale instead");
    v.x_min = m.number("x_min", kAnyNumber).value_or(v.x_min);
    v.x_max = m.number("x_max", kAnyNumber).value_or(v.x_max);
    v.tolerance = m.number_or("tolerance", v.tolerance, {0.0, kInf, false, false, ""});
    v.error_kind = m.choice_or("error", kErrorKinds, v.error_kind);
    v.x_label = m.text_or("x_label", v.x_label);
    v.y_label = m.text_or("y_label", v.y_label);
    v.reference_label = m.text_or("reference_label", v.reference_label);
    v.source = m.text_or("source", v.source);
    std::error_code ec;
    if (const std::optional<Item> r = m.get("reference");
        r && !v.reference.empty() && !v.x_column.empty() && !v.y_column.empty() && fs::is_regular_file(v.reference, ec))
      read_reference_curve(d, vi, *r, v);
    out.push_back(v);
    echo.push_back(entry);
  }
}

void read_bodies(Diagnostics& d, const Item& b, const fs::path& base_dir, CaseInput& in, YAML::Node echo) {
  if (!b.node.IsSequence() || b.node.size() == 0) {
    d.report(b.mark, b.field, "got " + describe(b.node) + ", expected a list of at least 1 body");
    return;
  }
  NameRegistry names("body");
  for (std::size_t i = 0; i < b.node.size(); ++i) {
    const Item bi = element(b, b.node[i], i);
    YAML::Node entry(YAML::NodeType::Map);
    BodyInput body = read_body(d, bi, base_dir, entry);
    names.add(d, body.spec.name, Item{bi.node, body.name_mark, join_key(bi.field, "name")});
    in.bodies.push_back(std::move(body));
    echo.push_back(entry);
  }
}

CaseInput read_case(Diagnostics& d, const Item& root, const fs::path& base_dir, YAML::Node echo) {
  CaseInput in;
  if (!root.node.IsDefined() || root.node.IsNull()) {
    d.report(root.mark, "", "the case is empty; expected a map with at least 'name' and 'bodies'");
    return in;
  }
  MapView m(d, root, echo);
  m.check_keys(kTopKeys);
  if (!m.valid()) return in;
  CaseFile& spec = in.spec;
  spec.name = m.name("name", true).value_or("");
  spec.description = m.text_or("description", "");
  if (const std::optional<Item> fs_item = m.get("freestream")) {
    spec.input.freestream = read_freestream(d, *fs_item, m.echo_child("freestream"));
  } else {
    m.echo("freestream", echo_vec3(spec.input.freestream));
  }
  in.reference = read_reference(d, m.get("reference"), m.echo_child("reference"));
  if (const std::optional<Item> b = m.require("bodies")) read_bodies(d, *b, base_dir, in, m.echo_child("bodies"));
  const std::optional<Item> s = m.get("solver");
  read_solver(d, s ? *s : absent(root, "solver"), spec.input.solver, m.echo_child("solver"));
  if (const std::optional<Item> t = m.get("time")) {
    const std::optional<Item> coupling = read_time(d, *t, spec.input.time, m.echo_child("time"));
    const bool any_free = std::any_of(in.bodies.begin(), in.bodies.end(), [](const BodyInput& b) { return b.free; });
    if (coupling && !any_free)
      d.report(coupling->mark, coupling->field,
               "the sub-iteration of the free-flight coupling needs a free body (motion.free); no body of this case "
               "is free");
  }
  const std::optional<Item> w = m.get("wake");
  read_wake(d, w ? *w : absent(root, "wake"), spec.input.wake, m.echo_child("wake"));
  const std::optional<Item> o = m.get("output");
  read_output(d, o ? *o : absent(root, "output"), in, m.echo_child("output"));
  if (const std::optional<Item> v = m.get("validation")) {
    std::vector<std::string> free_bodies;
    for (const BodyInput& b : in.bodies)
      if (b.free && !b.spec.name.empty()) free_bodies.push_back(b.spec.name);
    read_validation(d, *v, base_dir, spec.input, free_bodies, spec.validation, m.echo_child("validation"));
  }
  check_case(d, in);
  return in;
}

/// Counts the documents of a YAML stream, stopping at the first document whose root is null.
/// YAML::LoadAll of yaml-cpp 0.7 (Debian 12) loops for ever, allocating, on some malformed
/// streams (a lone ',': the parser reports a null document without consuming the token;
/// jbeder/yaml-cpp#1040, fixed upstream by #1319 with this same stop rule). Found by fuzzing
/// (fuzz/regressions/case_parser/).
class DocumentCounter : public YAML::EventHandler {
 public:
  std::size_t documents = 0;
  bool null_root = false;
  void OnDocumentStart(const YAML::Mark&) override {
    depth_ = 0;
    null_root = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { null_root = null_root || depth_ == 0; }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    ++depth_;
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    ++depth_;
  }
  void OnMapEnd() override { --depth_; }

 private:
  int depth_ = 0;
};

std::size_t count_yaml_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  std::size_t n = 0;
  while (parser.HandleNextDocument(counter)) {
    if (counter.null_root) break;
    ++n;
  }
  return n;
}

}  // namespace

CaseFile parse_case(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir,
                    const std::vector<std::string>& overrides) {
  Diagnostics d(source_name);
  YAML::Node root;
  try {
    // Not YAML::LoadAll: it can loop for ever (count_yaml_documents).
    const std::size_t docs = count_yaml_documents(yaml_text);
    if (docs > 1)
      d.report(YAML::Mark::null_mark(), "",
               "the file holds " + std::to_string(docs) + " YAML documents (separated by ---); expected one");
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    InputProblem p = malformed_yaml(e, source_name, yaml_text, "a case file");
    d.add(std::move(p));
    YAML::Node scratch;
    apply_overrides(d, scratch, overrides);  // so their syntax problems come in the same report
    throw InputError(d.take());
  }

  std::error_code ec;
  fs::path base = fs::absolute(fs::path(base_dir.empty() ? "." : base_dir), ec);
  if (ec) base = fs::path(base_dir);

  CaseInput in;
  YAML::Node echo(YAML::NodeType::Map);
  try {
    apply_overrides(d, root, overrides);
    in = read_case(d, Item{root, root.Mark().is_null() ? YAML::Mark() : root.Mark(), ""}, base, echo);
  } catch (const YAML::Exception& e) {
    // Readers avoid throwing conversions; this is a safety net that still names the place.
    d.report(e.mark, "", std::string("could not read the case: ") + e.msg);
  }
  if (!d.empty()) throw InputError(d.take());
  if (!d.unechoed().empty()) {
    std::string keys;
    for (const std::string& k : d.unechoed()) keys += (keys.empty() ? "" : ", ") + k;
    throw InternalError("the resolved case would leave out " + keys + ", which was read");
  }
  in.spec.resolved_yaml =
      "# upanel case with every default filled in (docs/case-format.md); it parses back to the same case.\n" +
      emit_echo(echo) + "\n";
  return in.spec;
}

CaseFile load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (const std::string why = input_file_problem(path); !why.empty())
    throw IoError("cannot read case file '" + path + "': " + why);
  std::string text;
  try {
    text = read_file(path);
  } catch (const IoError&) {
    throw IoError("cannot read case file '" + path + "': not a readable file");
  }
  const fs::path dir = fs::absolute(fs::path(path), ec).parent_path();
  CaseFile spec = parse_case(text, path, dir.string(), overrides);
  spec.source_file = spec.input.source_file = path;
  return spec;
}

CaseFile with_attitudes(const CaseFile& c, const std::vector<std::pair<int, Eigen::Vector3d>>& attitudes) {
  std::vector<std::string> overrides;
  for (const auto& [body, att] : attitudes)
    overrides.push_back("bodies." + std::to_string(body) + ".placement.attitude_deg=[" + format_number(att.x()) + "," +
                        format_number(att.y()) + "," + format_number(att.z()) + "]");
  // The resolved YAML is canonical (absolute paths, every body with a placement).
  const std::string source = c.source_file.empty() ? "resolved case" : c.source_file;
  CaseFile out = parse_case(c.resolved_yaml, source, ".", overrides);
  out.source_file = c.source_file;
  out.input.source_file = c.input.source_file;
  return out;
}

}  // namespace upanel::case_file
