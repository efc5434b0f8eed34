// Geometry sections of a case file: placements, reference keys, wings, bodies of revolution,
// remeshing, mesh files and rotors (docs/case-format.md, "bodies").
#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include "common/file_io.hpp"
#include "common/limits.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_input.hpp"
#include "solver/geometry/attitude.hpp"

namespace upanel::case_file {
namespace {

namespace fs = std::filesystem;

/// Station chords given with `planform: elliptic` must match the ellipse to this fraction of
/// the root chord: round-off of a printed value passes, a different number does not.
constexpr double kEllipticChordTolerance = 1e-9;

// ---- airfoils

/// A reference is meant as a NACA designation when it starts with "naca" or is all digits.
bool looks_like_naca(const std::string& ref) {
  const std::string l = lower(trim(ref));
  if (l.rfind("naca", 0) == 0) return true;
  return !l.empty() &&
         std::all_of(l.begin(), l.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

/// The digits of a valid NACA 4-digit (MPTT) or 5-digit (LPQTT) designation, or the reason it
/// is not one. Accepted: 4-digit with TT >= 01 and P > 0 when M > 0; 5-digit with L >= 1,
/// P in 1..5, Q in {0, 1} (reflex only for P >= 2, as tabulated by Abbott & von Doenhoff), TT >= 01.
std::pair<std::string, std::string> naca_digits(const std::string& ref) {
  std::string s = lower(trim(ref));
  if (s.rfind("naca", 0) == 0) s = s.substr(4);
  while (!s.empty() && (s[0] == ' ' || s[0] == '-' || s[0] == '_')) s.erase(0, 1);
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return {"", "not 4 or 5 digits"};
  auto digit = [&](std::size_t i) { return s[i] - '0'; };
  if (s.size() == 4) {
    if (s.substr(2) == "00") return {"", "thickness digits are 00"};
    if (digit(0) > 0 && digit(1) == 0) return {"", "camber without a camber position (second digit 0)"};
    return {s, ""};
  }
  if (s.size() == 5) {
    if (digit(0) == 0) return {"", "design lift digit is 0"};
    if (digit(1) < 1 || digit(1) > 5) return {"", "camber position digit must be 1 to 5"};
    if (digit(2) > 1) return {"", "third digit must be 0 (normal) or 1 (reflex)"};
    if (digit(2) == 1 && digit(1) < 2) return {"", "reflex camber needs a camber position digit of 2 to 5"};
    if (s.substr(3) == "00") return {"", "thickness digits are 00"};
    return {s, ""};
  }
  return {"", "not 4 or 5 digits"};
}

/// Validates an airfoil reference: returns the NACA digits ("0012") or the absolute path of an
/// existing file (relative paths are resolved against the case file's directory).
std::optional<std::string> read_airfoil(Diagnostics& d, const Item& it, const fs::path& base_dir) {
  const std::optional<std::string> ref = read_string(d, it, "a NACA designation or an airfoil file path");
  if (!ref) return std::nullopt;
  if (looks_like_naca(*ref)) {
    const auto [digits, reason] = naca_digits(*ref);
    if (digits.empty()) {
      d.report(it.mark, it.field,
               "got '" + shorten(*ref) + "', expected a NACA 4-digit ('2412') or 5-digit ('23012') designation (" +
                   reason + ")");
      return std::nullopt;
    }
    return digits;
  }
  fs::path p(*ref);
  if (p.is_relative()) p = base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (const std::string why = input_file_problem(p.string()); !why.empty()) {
    d.report(
        it.mark, it.field,
        "airfoil file '" + p.string() + "' " + (why == "no such file" ? "not found" : why) + " (got '" + shorten(*ref) +
            "'; expected a NACA designation like '0012' or an airfoil file, relative to the case file's directory)");
    return std::nullopt;
  }
  return p.string();
}

/// `key` of `m` as an airfoil (echoed as the digits or the absolute path); `fallback` when absent.
std::string airfoil_or(MapView& m, const std::string& key, const std::string& fallback, const fs::path& base_dir) {
  std::string v = fallback;
  if (const std::optional<Item> a = m.get(key)) v = read_airfoil(m.diagnostics(), *a, base_dir).value_or(fallback);
  m.echo(key, echo_text(v));
  return v;
}

// ---- wings

const std::vector<std::string> kWingKeys = {"type",
                                            "airfoil",
                                            "chordwise_panels",
                                            "chordwise_spacing",
                                            "spanwise_panels",
                                            "spanwise_spacing",
                                            "mirror",
                                            "close_tips",
                                            "planform",
                                            "span",
                                            "chord",
                                            "tip_chord",
                                            "sweep_deg",
                                            "dihedral_deg",
                                            "twist_root_deg",
                                            "twist_tip_deg",
                                            "stations"};
const std::vector<std::string> kPlanformKeys = {"span",         "chord",          "tip_chord",    "sweep_deg",
                                                "dihedral_deg", "twist_root_deg", "twist_tip_deg"};
const std::vector<std::string> kStationKeys = {"y", "chord", "twist_deg", "x_le", "z_le", "airfoil"};

double elliptic_chord(double c_root, double y, double y_tip) {
  const double t = y / y_tip;
  return c_root * std::sqrt(std::max(0.0, 1.0 - t * t));
}

/// Reports `key` when the panels it asks for (`panels`, from the counts read) exceed
/// max_panels(): a mesh is allocated when it is generated, before any estimate of the run.
void check_panel_count(MapView& g, const std::string& key, double panels) {
  if (panels <= static_cast<double>(max_panels())) return;
  g.diagnostics().report(g.get(key) ? g.get(key)->mark : g.self().mark, g.path(key),
                         "these panel counts make about " + format_sig(panels, 3) + " panels, above the limit of " +
                             std::to_string(max_panels()) +
                             "; expected fewer (raise the limit with the environment variable UPANEL_MAX_PANELS)");
}

bool read_wing(MapView& g, const fs::path& base_dir, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  geometry::WingSpec& w = out.spec.wing;
  w = geometry::WingSpec{};
  w.name = out.spec.name;

  const std::string default_airfoil = airfoil_or(g, "airfoil", geometry::WingStation{}.airfoil, base_dir);
  w.mirror = g.bool_or("mirror", w.mirror);
  w.close_tips = g.bool_or("close_tips", w.close_tips);
  w.chordwise_panels = g.int_or("chordwise_panels", w.chordwise_panels, 2);
  w.chordwise_spacing = g.choice_or("chordwise_spacing", kSpacings, w.chordwise_spacing);
  w.spanwise_panels = g.int_or("spanwise_panels", w.spanwise_panels, 1);
  w.spanwise_spacing = g.choice_or("spanwise_spacing", kSpacings, w.spanwise_spacing);
  check_panel_count(g, "spanwise_panels",
                    2.0 * w.chordwise_panels * static_cast<double>(w.spanwise_panels) * (w.mirror ? 2.0 : 1.0));
  w.planform = g.choice_or("planform", kPlanforms, geometry::Planform::Stations);
  const bool elliptic = w.planform == geometry::Planform::Elliptic;

  if (const std::optional<Item> st = g.get("stations")) {
    for (const std::string& k : kPlanformKeys)
      if (g.has(k)) {
        g.consume(k);
        d.report(
            g.get(k)->mark, g.path(k),
            "'" + k +
                "' cannot be combined with 'stations' (give the planform either by span and chord or by stations)");
      }
    YAML::Node list = g.echo_child("stations");
    if (!st->node.IsSequence() || st->node.size() < 2) {
      d.report(st->mark, st->field,
               "got " + describe(st->node) + ", expected a list of at least 2 stations (root to tip)");
      return false;
    }
    std::vector<std::optional<Item>> given_chords;  // elliptic: checked against the ellipse below
    for (std::size_t i = 0; i < st->node.size(); ++i) {
      const Item si = element(*st, st->node[i], i);
      YAML::Node station(YAML::NodeType::Map);
      MapView s(d, si, station);
      s.flow();
      s.check_keys(kStationKeys);
      geometry::WingStation ws;
      ws.y = s.required_number("y", kCoordinate).value_or(static_cast<double>(i));
      const bool last = i + 1 == st->node.size();
      const Limits chord_limits{0.0, kMaxLength, !last, false, "m", kLengthWhy};  // only the tip may be pointed
      if (elliptic && i > 0) {
        ws.chord = s.number("chord", chord_limits).value_or(-1.0);  // -1: from the ellipse below
        given_chords.resize(i + 1);
        given_chords[i] = s.get("chord");
      } else {
        ws.chord = s.valid() ? s.required_number("chord", chord_limits).value_or(1.0) : 1.0;
      }
      ws.twist_deg = s.number_or("twist_deg", 0.0, kHalfTurn);
      ws.x_le = s.number_or("x_le", 0.0, kCoordinate);
      ws.z_le = s.number_or("z_le", 0.0, kCoordinate);
      ws.airfoil = airfoil_or(s, "airfoil", default_airfoil, base_dir);
      if (i > 0 && s.has("y") && ws.y <= w.stations.back().y)
        d.report(s.get("y")->mark, join_key(si.field, "y"),
                 "got " + format_number(ws.y) + ", expected > " + format_number(w.stations.back().y) +
                     " (the previous station's y; stations go from root to tip)");
      if (i == 0 && (w.mirror || elliptic) && s.has("y") && ws.y != 0.0)
        d.report(s.get("y")->mark, join_key(si.field, "y"),
                 "got " + format_number(ws.y) + ", expected 0 (the root station of a " +
                     (elliptic ? "elliptic" : "mirrored") + " wing lies on the symmetry plane y = 0)");
      w.stations.push_back(ws);
      list.push_back(station);
    }
    if (elliptic && d.count() == before) {
      const double c_root = w.stations.front().chord, y_tip = w.stations.back().y;
      for (std::size_t i = 1; i < w.stations.size(); ++i) {
        geometry::WingStation& ws = w.stations[i];
        const double c = elliptic_chord(c_root, ws.y, y_tip);
        if (ws.chord >= 0.0 && std::abs(ws.chord - c) > kEllipticChordTolerance * c_root) {
          const Item& given = *given_chords[i];
          d.report(given.mark, given.field,
                   "got " + format_number(ws.chord) + ", expected " + format_number(c) +
                       " (with planform: elliptic the chord follows the ellipse; omit it)");
        }
        ws.chord = c;
      }
    }
  } else {
    const std::optional<double> span =
        g.require("span", " (or give 'stations')") ? g.number("span", kLength) : std::nullopt;
    const std::optional<double> chord =
        g.require("chord", " (the root chord)") ? g.number("chord", kLength) : std::nullopt;
    double tip_chord = chord.value_or(1.0);
    if (elliptic) {
      if (g.has("tip_chord")) {
        g.consume("tip_chord");
        d.report(g.get("tip_chord")->mark, g.path("tip_chord"),
                 "not used with planform: elliptic (the chord follows the ellipse to 0 at the tip)");
      }
      tip_chord = 0.0;
    } else {
      tip_chord = g.number_or("tip_chord", tip_chord, {0.0, kMaxLength, false, false, "m", kLengthWhy});
    }
    const double sweep = g.number_or("sweep_deg", 0.0, kHalfTurn);
    const double dihedral = g.number_or("dihedral_deg", 0.0, kHalfTurn);
    const double y_tip = span.value_or(2.0) * (w.mirror ? 0.5 : 1.0);
    geometry::WingStation root, tip;
    root.airfoil = tip.airfoil = default_airfoil;
    root.chord = chord.value_or(1.0);
    root.twist_deg = g.number_or("twist_root_deg", 0.0, kHalfTurn);
    tip.y = y_tip;
    tip.chord = tip_chord;
    tip.twist_deg = g.number_or("twist_tip_deg", 0.0, kHalfTurn);
    tip.x_le = y_tip * std::tan(sweep * kDeg);
    tip.z_le = y_tip * std::tan(dihedral * kDeg);
    w.stations = {root, tip};
  }
  const bool pointed = elliptic || w.stations.back().chord == 0.0;
  if (w.mirror && pointed && w.spanwise_panels < 2)
    d.report(g.get("spanwise_panels") ? g.get("spanwise_panels")->mark : g.self().mark, g.path("spanwise_panels"),
             "got " + std::to_string(w.spanwise_panels) +
                 ", expected an integer >= 2 (a mirrored wing with pointed tips needs a panel on each side)");
  return d.count() == before;
}

// ---- bodies of revolution

const std::vector<std::string> kRevolutionPanelKeys = {"axial_panels", "axial_spacing", "azimuthal_panels"};

std::vector<std::string> revolution_keys(GeometryType type) {
  std::vector<std::string> keys = {"type"};
  if (type == GeometryType::Sphere) keys.insert(keys.end(), {"radius", "centered"});
  if (type == GeometryType::Ellipsoid) keys.insert(keys.end(), {"a", "b", "centered"});
  if (type == GeometryType::Fuselage)
    keys.insert(keys.end(), {"length", "max_radius", "nose_fraction", "tail_fraction"});
  if (type == GeometryType::Revolution) keys.insert(keys.end(), {"profile"});
  keys.insert(keys.end(), kRevolutionPanelKeys.begin(), kRevolutionPanelKeys.end());
  keys.push_back("remesh");
  return keys;
}

// ---- remeshing and mesh files

const std::vector<std::string> kRemeshKeys = {"target_panels", "edge", "feature_angle_deg", "refine"};

/// A `remesh:` map into options; false (reported) when something is wrong.
bool read_remesh(Diagnostics& d, const Item& it, surface::RemeshOptions& o, YAML::Node echo) {
  const std::size_t before = d.count();
  MapView m(d, it, echo);
  m.check_keys(kRemeshKeys);
  if (!m.valid()) return false;
  o = surface::RemeshOptions{};
  const std::optional<Item> panels = m.get("target_panels");
  const std::optional<Item> edge = m.get("edge");
  if (panels && edge) {
    m.consume("target_panels");
    m.consume("edge");
    d.report(edge->mark, edge->field, "give either 'target_panels' or 'edge' (the target edge length), not both");
  } else if (panels) {
    o.target_panels = m.required_int("target_panels", 4).value_or(0);
  } else if (edge) {
    o.target_edge = m.number("edge", kLength).value_or(0.0);
  } else {
    d.report(it.mark, it.field, "missing required key 'target_panels' or 'edge' (how fine the remeshed surface is)");
  }
  o.feature_angle_deg = m.number_or("feature_angle_deg", o.feature_angle_deg, {0.0, 180.0, true, true, "deg"});
  YAML::Node refine_echo = echo_empty_list();
  if (const std::optional<Item> r = m.get("refine")) {
    if (!r->node.IsSequence()) {
      d.report(r->mark, r->field,
               "got " + describe(r->node) + ", expected a list of {box: [x0, y0, z0, x1, y1, z1], factor}");
    } else {
      for (std::size_t i = 0; i < r->node.size(); ++i) {
        const Item ri = element(*r, r->node[i], i);
        YAML::Node box_echo(YAML::NodeType::Map);
        MapView rm(d, ri, box_echo);
        rm.flow();
        rm.check_keys({"box", "factor"});
        if (!rm.valid()) continue;
        surface::RefineBox box;
        if (const std::optional<Item> b = rm.require("box")) {
          rm.consume("box");
          if (!b->node.IsSequence() || b->node.size() != 6) {
            d.report(b->mark, b->field,
                     "got " + describe(b->node) + ", expected 6 numbers [x0, y0, z0, x1, y1, z1] [m]");
          } else {
            YAML::Node corners = echo_empty_list();
            for (std::size_t k = 0; k < 6; ++k) {
              const double v = read_number(d, element(*b, b->node[k], k), kCoordinate).value_or(0.0);
              (k < 3 ? box.lo : box.hi)(static_cast<Eigen::Index>(k % 3)) = v;
              corners.push_back(format_number(v));
            }
            rm.echo("box", corners);
            for (Eigen::Index k = 0; k < 3; ++k)
              if (box.hi(k) < box.lo(k)) {
                d.report(b->mark, b->field,
                         "got " + describe(b->node) + ", expected the min corner first: x1 >= x0, y1 >= y0, z1 >= z0");
                break;
              }
          }
        }
        box.factor = rm.required_number("factor", {0.0, 1e3, true, false, "", "a refinement beyond 1000x is a mistake"})
                         .value_or(1.0);
        o.refine.push_back(box);
        refine_echo.push_back(box_echo);
      }
    }
  }
  m.echo("refine", refine_echo);
  return d.count() == before;
}

const std::vector<std::string> kMeshKeys = {"type", "file", "scale", "remesh"};

/// Mesh-file bodies: the file must exist here; it is imported when the body is built, and a bad
/// file is then reported at its `file` key (ComponentSpec::mesh_file_at).
bool read_mesh(MapView& g, const fs::path& base_dir, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  ComponentSpec& c = out.spec;
  const std::optional<Item> f = g.require("file", " (the surface file: .stl, .obj, .off or .ply)");
  if (f) {
    g.consume("file");
    if (const std::optional<std::string> file = read_string(d, *f, "a file path")) {
      fs::path path(*file);
      if (path.is_relative()) path = base_dir / path;
      path = path.lexically_normal();
      c.mesh_file = path.string();
      c.mesh_file_at = d.locate(f->mark, f->field);
      g.echo("file", echo_text(c.mesh_file));
      std::error_code ec;
      if (const std::string why = input_file_problem(path.string()); !why.empty())
        d.report(f->mark, f->field,
                 "mesh file '" + path.string() + "' " + (why == "no such file" ? "not found" : why) + " (got '" +
                     shorten(*file) +
                     "'; expected a .stl, .obj, .off or .ply file, relative to the case file's directory)");
    }
  }
  c.mesh_scale = g.number_or("scale", 1.0, {0.0, 1e6, true, false, "", "a factor to metres beyond 1e6 is a mistake"});
  if (const std::optional<Item> r = g.get("remesh")) {
    c.remesh = read_remesh(d, *r, c.remesh_options, g.echo_child("remesh"));
    c.remesh_at = d.locate(r->mark, r->field);
  }
  return d.count() == before;
}

std::optional<Eigen::MatrixX2d> read_profile(Diagnostics& d, const Item& it, YAML::Node echo) {
  if (!it.node.IsSequence() || it.node.size() < 3) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a list of at least 3 [x, r] points [m]");
    return std::nullopt;
  }
  const std::size_t n = it.node.size();
  Eigen::MatrixX2d p(static_cast<Eigen::Index>(n), 2);
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Item row = element(it, it.node[i], i);
    if (!row.node.IsSequence() || row.node.size() != 2) {
      d.report(row.mark, row.field, "got " + describe(row.node) + ", expected a point [x, r] [m]");
      ok = false;
      continue;
    }
    const std::optional<double> x = read_number(d, element(row, row.node[0], 0), kCoordinate);
    const std::optional<double> r =
        read_number(d, element(row, row.node[1], 1), {0.0, kMaxLength, false, false, "m", kLengthWhy});
    if (!x || !r) {
      ok = false;
      continue;
    }
    const auto ii = static_cast<Eigen::Index>(i);
    p(ii, 0) = *x;
    p(ii, 1) = *r;
    if (i > 0 && *x <= p(ii - 1, 0)) {
      d.report(row.mark, row.field,
               "got x = " + format_number(*x) + ", expected > " + format_number(p(ii - 1, 0)) +
                   " (x increases from nose to tail)");
      ok = false;
    }
    const bool end = i == 0 || i + 1 == n;
    if (end && *r != 0.0) {
      d.report(row.mark, row.field,
               "got r = " + format_number(*r) + ", expected 0 (the profile is closed at nose and tail)");
      ok = false;
    } else if (!end && *r <= 0.0) {
      d.report(row.mark, row.field, "got r = 0, expected > 0 between nose and tail");
      ok = false;
    }
    YAML::Node point = echo_empty_list();
    point.push_back(format_number(*x));
    point.push_back(format_number(*r));
    echo.push_back(point);
  }
  if (!ok) return std::nullopt;
  return p;
}

bool read_revolution(MapView& g, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  geometry::RevolutionSpec& r = out.spec.revolution;
  r = geometry::RevolutionSpec{};
  r.name = out.spec.name;
  const GeometryType type = out.type;
  if (type == GeometryType::Sphere) {
    out.radius = g.required_number("radius", kLength).value_or(1.0);
    out.centered = g.bool_or("centered", true);
  } else if (type == GeometryType::Ellipsoid) {
    out.a = g.required_number("a", kLength).value_or(1.0);
    out.b = g.required_number("b", kLength).value_or(1.0);
    out.centered = g.bool_or("centered", true);
  } else if (type == GeometryType::Fuselage) {
    const Limits fraction{0.0, 1.0, true, true, ""};
    out.length = g.required_number("length", kLength).value_or(1.0);
    out.max_radius = g.required_number("max_radius", kLength).value_or(0.1);
    const std::optional<double> nose = g.required_number("nose_fraction", fraction);
    const std::optional<double> tail = g.required_number("tail_fraction", fraction);
    out.nose_fraction = nose.value_or(0.2);
    out.tail_fraction = tail.value_or(0.2);
    if (nose && tail && *nose + *tail > 1.0)
      d.report(g.get("tail_fraction")->mark, g.path("tail_fraction"),
               "got " + format_number(*tail) + ", expected nose_fraction + tail_fraction <= 1 (nose_fraction is " +
                   format_number(*nose) + ")");
  } else if (type == GeometryType::Revolution) {
    if (const std::optional<Item> p = g.require("profile"))
      if (std::optional<Eigen::MatrixX2d> prof = read_profile(d, *p, g.echo_child("profile"))) r.profile = *prof;
  }
  r.axial_panels = g.int_or("axial_panels", r.axial_panels, 2);
  r.axial_spacing = g.choice_or("axial_spacing", kSpacings, r.axial_spacing);
  r.azimuthal_panels = g.int_or("azimuthal_panels", r.azimuthal_panels, 3);
  check_panel_count(g, "azimuthal_panels", static_cast<double>(r.axial_panels) * r.azimuthal_panels);
  if (const std::optional<Item> rm = g.get("remesh")) {
    out.spec.remesh = read_remesh(d, *rm, out.spec.remesh_options, g.echo_child("remesh"));
    out.spec.remesh_at = d.locate(rm->mark, rm->field);
  }
  if (d.count() != before) return false;
  try {
    if (type == GeometryType::Sphere) r.profile = geometry::sphere_profile(out.radius);
    if (type == GeometryType::Ellipsoid) r.profile = geometry::ellipsoid_profile(out.a, out.b);
    if (type == GeometryType::Fuselage)
      r.profile = geometry::fuselage_profile(out.length, out.max_radius, out.nose_fraction, out.tail_fraction);
  } catch (const InputError& e) {
    // The generators check their own arguments; after the checks above this is a safety net.
    for (const InputProblem& p : e.problems()) d.report(g.self().mark, g.path(p.field), p.message);
    return false;
  }
  return true;
}

// ---- rotors

const std::vector<std::string> kRotorKeys = {"type",
                                             "blades",
                                             "radius",
                                             "root_cutout",
                                             "chord",
                                             "twist_deg",
                                             "collective_deg",
                                             "azimuth_deg",
                                             "airfoil",
                                             "direction",
                                             "chordwise_panels",
                                             "chordwise_spacing",
                                             "spanwise_panels",
                                             "spanwise_spacing"};

/// `chord:` of a rotor: a number (constant chord) or a list of [r/R, chord] points.
std::optional<std::vector<geometry::RotorChordStation>> read_rotor_chord(Diagnostics& d, const Item& it,
                                                                         double root_cutout, YAML::Node& echo) {
  if (it.node.IsScalar()) {
    const std::optional<double> c = read_number(d, it, kLength);
    if (!c) return std::nullopt;
    echo = echo_number(*c);
    return std::vector<geometry::RotorChordStation>{{0.0, *c}};
  }
  if (!it.node.IsSequence() || it.node.size() < 2) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a chord [m] or a list of at least 2 [r/R, chord] points");
    return std::nullopt;
  }
  std::vector<geometry::RotorChordStation> out;
  bool ok = true;
  echo = YAML::Node(YAML::NodeType::Sequence);
  const std::size_t n = it.node.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Item row = element(it, it.node[i], i);
    if (!row.node.IsSequence() || row.node.size() != 2) {
      d.report(row.mark, row.field, "got " + describe(row.node) + ", expected a point [r/R, chord] ([-], [m])");
      ok = false;
      continue;
    }
    const Item r_item = element(row, row.node[0], 0);
    const std::optional<double> r = read_number(d, r_item, {0.0, 1.0, false, false, ""});
    const std::optional<double> c = read_number(d, element(row, row.node[1], 1), kLength);
    if (!r || !c) {
      ok = false;
      continue;
    }
    if (!out.empty() && *r <= out.back().r_over_r) {
      d.report(r_item.mark, r_item.field,
               "got r/R = " + format_number(*r) + ", expected > " + format_number(out.back().r_over_r) +
                   " (the points go from root to tip)");
      ok = false;
    }
    if (i == 0 && *r > root_cutout)
      d.report(r_item.mark, r_item.field,
               "got r/R = " + format_number(*r) + ", expected <= root_cutout = " + format_number(root_cutout) +
                   " (the chord law must cover the whole blade)");
    if (i + 1 == n && *r != 1.0)
      d.report(r_item.mark, r_item.field,
               "got r/R = " + format_number(*r) + ", expected 1 (the chord law must reach the tip)");
    out.push_back({*r, *c});
    YAML::Node point = echo_empty_list();
    point.push_back(format_number(*r));
    point.push_back(format_number(*c));
    echo.push_back(point);
  }
  if (!ok) return std::nullopt;
  return out;
}

/// Reads a `type: rotor` map into out.rotor and generates the blades (placement applied later).
bool read_rotor(MapView& g, const fs::path& base_dir, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  geometry::RotorSpec& r = out.rotor;
  r = geometry::RotorSpec{};
  r.blades = g.required_int("blades", 1).value_or(r.blades);
  r.radius = g.required_number("radius", kLength).value_or(r.radius);
  r.root_cutout =
      g.required_number("root_cutout", {0.0, 1.0, true, true, "fraction of radius"}).value_or(r.root_cutout);
  if (const std::optional<Item> c = g.require("chord", " (a chord [m] or a list of [r/R, chord] points)")) {
    YAML::Node chord_echo;
    if (std::optional<std::vector<geometry::RotorChordStation>> chord =
            read_rotor_chord(d, *c, r.root_cutout, chord_echo))
      r.chord = *chord;
    g.echo("chord", chord_echo);
  }
  r.twist_deg = g.number_or("twist_deg", r.twist_deg, kAngle);
  r.collective_deg = g.required_number("collective_deg", kHalfTurn).value_or(r.collective_deg);
  r.azimuth_deg = g.number_or("azimuth_deg", r.azimuth_deg, kAngle);
  r.airfoil = airfoil_or(g, "airfoil", r.airfoil, base_dir);
  out.direction_item = g.get("direction");
  r.direction = g.choice_or("direction", kRotorDirections, r.direction, "a sense of rotation seen from above,");
  r.chordwise_panels = g.int_or("chordwise_panels", r.chordwise_panels, 2);
  r.chordwise_spacing = g.choice_or("chordwise_spacing", kSpacings, r.chordwise_spacing);
  r.spanwise_panels = g.int_or("spanwise_panels", r.spanwise_panels, 1);
  r.spanwise_spacing = g.choice_or("spanwise_spacing", kSpacings, r.spanwise_spacing);
  check_panel_count(g, "spanwise_panels", 2.0 * r.chordwise_panels * static_cast<double>(r.spanwise_panels) * r.blades);
  if (d.count() != before) return false;
  try {
    for (geometry::RotorBlade& b : geometry::make_rotor_blades(r)) {
      ComponentSpec c;
      c.name = b.name;
      c.kind = ComponentSpec::Kind::Wing;
      c.wing = std::move(b.wing);
      c.placement.attitude_deg = Eigen::Vector3d(0.0, 0.0, b.yaw_deg);  // hub placement composed in read_geometry
      out.blades.push_back(std::move(c));
    }
  } catch (const InputError& e) {
    // Checks that need several keys together (pitch range, blades overlapping at the hub): at
    // the key the problem names.
    for (const InputProblem& p : e.problems()) {
      const std::string key = p.field.substr(0, p.field.find_first_of(".["));
      const std::optional<Item> at = g.get(key);
      d.report(at ? at->mark : g.self().mark, g.path(p.field), p.message);
    }
    return false;
  }
  return true;
}

std::string geometry_type_list() { return quote_list(word_list(kGeometryTypes)); }

}  // namespace

Placement read_placement(Diagnostics& d, const std::optional<Item>& it, YAML::Node echo) {
  Placement p;
  if (!it) {
    echo["position"] = echo_vec3(p.position);
    echo["attitude_deg"] = echo_vec3(p.attitude_deg);
    return p;
  }
  MapView m(d, *it, echo);
  m.check_keys({"position", "attitude_deg"});
  p.position = m.vec3_or("position", p.position, kCoordinate);
  p.attitude_deg = m.vec3_or("attitude_deg", p.attitude_deg, kAngle);
  return p;
}

ReferenceInput read_reference(Diagnostics& d, const std::optional<Item>& it, YAML::Node echo) {
  ReferenceInput r;
  if (!it) return r;
  MapView m(d, *it, echo);
  m.check_keys({"area", "chord", "span", "moment_point", "velocity", "velocity_mode", "density"});
  r.area = m.number("area", {0.0, kInf, true, false, "m^2"});
  r.chord = m.number("chord", kLength);
  r.span = m.number("span", kLength);
  r.moment_point = m.vec3("moment_point", kCoordinate);
  r.velocity = m.number("velocity", kSpeed);
  r.velocity_mode = m.choice("velocity_mode", kVelocityModes);
  r.density = m.number("density", {0.0, kInf, false, false, "kg/m^3"});
  return r;
}

void read_geometry(Diagnostics& d, const Item& it, const fs::path& base_dir, ComponentInput& out, YAML::Node echo) {
  MapView g(d, it, echo);
  if (!g.valid()) return;
  if (it.node.IsNull() || !it.node.IsDefined()) {
    d.report(it.mark, it.field,
             "got an empty value, expected a geometry map with a 'type' (one of: " + geometry_type_list() + ")");
    return;
  }
  if (!g.require("type", " (one of: " + geometry_type_list() + ")")) return;
  const std::optional<GeometryType> type = g.choice("type", kGeometryTypes, "a geometry type,");
  if (!type) return;  // the other keys depend on the type: nothing more to check
  out.type = *type;
  switch (*type) {
    case GeometryType::Wing:
      g.check_keys(kWingKeys, "for type 'wing'");
      out.spec.kind = ComponentSpec::Kind::Wing;
      out.valid = read_wing(g, base_dir, out);
      break;
    case GeometryType::Mesh:
      g.check_keys(kMeshKeys, "for type 'mesh'");
      out.spec.kind = ComponentSpec::Kind::Mesh;
      out.valid = read_mesh(g, base_dir, out);
      break;
    case GeometryType::Rotor: {
      g.check_keys(kRotorKeys, "for type 'rotor'");
      out.spec.kind = ComponentSpec::Kind::Wing;
      out.valid = read_rotor(g, base_dir, out);
      // Each blade: the hub placement (the component's), then the blade's yaw about the shaft.
      const Eigen::Matrix3d hub = geometry::rotation_from_euler_deg(out.user_placement.attitude_deg);
      for (ComponentSpec& b : out.blades) {
        b.placement.attitude_deg =
            geometry::attitude_from_rotation(hub * geometry::rotation_from_euler_deg(b.placement.attitude_deg));
        b.placement.position = out.user_placement.position;
      }
      out.spec.placement = out.user_placement;
      return;
    }
    default:
      g.check_keys(revolution_keys(*type), "for type '" + std::string(word_of(kGeometryTypes, *type)) + "'");
      out.spec.kind = ComponentSpec::Kind::Revolution;
      out.valid = read_revolution(g, out);
      break;
  }
  out.spec.placement = out.user_placement;
  if (out.centered) {
    // The mesh has its nose at x = 0; move it so the centre sits at the given position.
    const double half_length = *type == GeometryType::Sphere ? out.radius : out.a;
    out.spec.placement.position -=
        geometry::rotation_from_euler_deg(out.user_placement.attitude_deg) * Eigen::Vector3d(half_length, 0.0, 0.0);
  }
}

}  // namespace upanel::case_file
