// Motion sections of a case file: velocity, paths (inline or a CSV table), rotation,
// oscillations, trim and rotor downwash (docs/case-format.md, "motion").
#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <system_error>

#include "common/csv.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_input.hpp"
#include "solver/flight/rigid_body.hpp"

namespace upanel::case_file {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kMotionKeys = {"velocity", "path", "path_file", "rotation", "oscillations", "free"};
const std::vector<std::string> kFreeKeys = {"mass", "cg",      "inertia", "rates_deg_s",
                                            "dof",  "gravity", "thrust",  "apparent_mass"};
const std::vector<std::string> kInertiaKeys = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
/// Degrees of freedom by name: translations along world axes, rotations about body axes.
const std::vector<std::string> kDofNames = {"x", "y", "z", "roll", "pitch", "yaw"};
const std::vector<std::string> kWaypointKeys = {"time", "position", "attitude_deg"};
const std::vector<std::string> kRotationKeys = {"rate_deg_s", "rpm", "axis", "point"};
const std::vector<std::string> kHeaveKeys = {"kind", "direction", "amplitude", "frequency_hz", "phase_deg"};
const std::vector<std::string> kPitchKeys = {"kind", "axis", "point", "amplitude_deg", "frequency_hz", "phase_deg"};
/// Columns of a path table: the first four are required, the angles optional (0 when absent).
const std::vector<std::string> kPathColumns = {"time", "x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg"};
constexpr std::size_t kRequiredPathColumns = 4;
/// Problems shown per path table; a file with more gets one line counting the rest.
constexpr int kMaxTableProblems = 10;
/// A direction whose length differs from 1 by less than this is kept as written (so the
/// normalised value printed in the resolved case reads back bit for bit); others are scaled.
constexpr double kUnitLengthTolerance = 1e-14;

constexpr Limits kVelocity = kVelocityComponent;
constexpr Limits kTime{-kMaxTime, kMaxTime, false, false, "s", kTimeWhy};

/// A direction: a non-zero vector, scaled to unit length; echoed as the unit vector.
std::optional<Eigen::Vector3d> read_direction(MapView& m, const std::string& key) {
  const std::optional<Item> it = m.get(key);
  if (!it) return std::nullopt;
  m.consume(key);
  Diagnostics& d = m.diagnostics();
  std::optional<Eigen::Vector3d> v = read_vec3(d, *it, kAnyNumber);
  if (!v) return std::nullopt;
  const double n = v->stableNorm();
  if (n == 0.0 || !std::isfinite(n)) {
    d.report(it->mark, it->field,
             "got " + describe(it->node) + ", expected a non-zero direction (it is scaled to unit length)");
    return std::nullopt;
  }
  if (std::abs(n - 1.0) > kUnitLengthTolerance) *v /= n;
  m.echo(key, echo_vec3(*v));
  return v;
}

std::optional<std::vector<PathPoint>> read_waypoints(Diagnostics& d, const Item& it, YAML::Node echo) {
  if (!it.node.IsSequence() || it.node.size() < 2) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a list of at least 2 waypoints {time, position, attitude_deg}");
    return std::nullopt;
  }
  const std::size_t before = d.count();
  std::vector<PathPoint> path;
  std::optional<double> previous;  // time of the last waypoint that had a valid one
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item wi = element(it, it.node[i], i);
    YAML::Node point(YAML::NodeType::Map);
    MapView w(d, wi, point);
    w.flow();
    w.check_keys(kWaypointKeys);
    if (!w.valid()) continue;
    PathPoint p;
    const std::optional<double> t = w.required_number("time", kTime);
    if (w.require("position")) p.position = w.vec3("position", kCoordinate).value_or(p.position);
    p.attitude_deg = w.vec3_or("attitude_deg", p.attitude_deg, kAngle);
    if (t && previous && *t <= *previous)
      d.report(w.get("time")->mark, w.path("time"),
               "got " + format_number(*t) + ", expected > " + format_number(*previous) +
                   " (the previous waypoint's time; time is strictly increasing along a path)");
    if (t) previous = t;
    p.time = t.value_or(0.0);
    path.push_back(p);
    echo.push_back(point);
  }
  if (d.count() != before) return std::nullopt;
  return path;
}

/// A path-table cell as a number: nullopt when it is not one; infinity when it is one too
/// large for a double (reported by the caller as not finite).
std::optional<double> table_number(const std::string& cell) {
  double v = 0.0;
  if (parse_number(cell, v)) return v;
  std::string_view t(cell);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (!t.empty() && ec == std::errc::result_out_of_range && ptr == t.data() + t.size()) return kInf;
  return std::nullopt;
}

/// Reads a path table (see docs/case-format.md, "path files"). Problems are reported in the
/// table's own file:line:column, with `field` (the path_file key) as the field.
std::optional<std::vector<PathPoint>> read_path_table(Diagnostics& d, const std::string& file, const std::string& field,
                                                      std::string text) {
  int shown = 0, hidden = 0, first_hidden_line = 0;
  auto problem = [&](int line, int column, std::string message) {
    if (shown < kMaxTableProblems) {
      d.report_in(file, line, column, field, std::move(message));
      ++shown;
    } else if (hidden++ == 0) {
      first_hidden_line = line;
    }
  };
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.replace(0, 3, "   ");  // UTF-8 byte order mark, columns kept
  CsvTable table;
  try {
    table = parse_csv(text, file);
  } catch (const CsvError& e) {
    for (const InputProblem& p : e.problems()) problem(p.line, p.column, p.message);
    return std::nullopt;
  }
  if (table.header_line == 0) {
    problem(0, 0, "the file has no header and no rows; expected a header line time,x,y,z and at least 2 rows");
    return std::nullopt;
  }
  bool bad = false;
  if (table_number(table.header.front())) {
    std::size_t start = 0;
    for (int l = 1; l < table.header_line; ++l) start = text.find('\n', start) + 1;
    const std::string line = text.substr(start, text.find('\n', start) - start);
    problem(table.header_line, table.header_columns.front(),
            "got '" + shorten(trim(line)) +
                "' as the first line, expected a header line: time,x,y,z (optionally "
                "followed by roll_deg,pitch_deg,yaw_deg)");
    return std::nullopt;
  }
  std::vector<int> index(kPathColumns.size(), -1);  // column of each name in the table, -1 = absent
  for (std::size_t j = 0; j < table.header.size(); ++j) {
    const std::string& name = table.header[j];
    const int column = table.header_columns[j];
    const auto known = std::find(kPathColumns.begin(), kPathColumns.end(), name);
    if (known == kPathColumns.end()) {
      std::string msg = name.empty() ? std::string("empty column name") : "unknown column '" + shorten(name) + "'";
      const std::string guess = name.empty() ? "" : closest(name, kPathColumns);
      msg += guess.empty() ? "; valid columns: " + quote_list(kPathColumns) : ", did you mean '" + guess + "'?";
      problem(table.header_line, column, msg);
      bad = true;
      continue;
    }
    int& slot = index[static_cast<std::size_t>(known - kPathColumns.begin())];
    if (slot >= 0) {
      problem(table.header_line, column, "duplicate column '" + name + "'");
      bad = true;
      continue;
    }
    slot = static_cast<int>(j);
  }
  for (std::size_t k = 0; k < kRequiredPathColumns; ++k)
    if (index[k] < 0 && !bad) {
      problem(table.header_line, 1, "missing column '" + kPathColumns[k] + "' (the header needs time, x, y, z)");
      bad = true;
    }
  if (bad) return std::nullopt;  // the rows cannot be read without their columns

  std::vector<PathPoint> rows;
  std::optional<double> previous;
  int previous_line = 0;
  for (const CsvRow& row : table.rows) {
    if (row.cells.size() != table.header.size()) {
      problem(row.line, 1,
              "got " + std::to_string(row.cells.size()) + " values, expected " + std::to_string(table.header.size()) +
                  " (one per header column: " + quote_list(table.header) + ")");
      bad = true;
      continue;
    }
    double values[7] = {0, 0, 0, 0, 0, 0, 0};
    bool row_ok = true;
    for (std::size_t k = 0; k < kPathColumns.size(); ++k) {
      if (index[k] < 0) continue;
      const auto c = static_cast<std::size_t>(index[k]);
      const std::string& cell = row.cells[c];
      const std::optional<double> v = table_number(cell);
      if (!v) {
        problem(row.line, row.columns[c],
                (cell.empty() ? std::string("got an empty value") : "got '" + shorten(cell) + "'") + " in column '" +
                    kPathColumns[k] + "', expected a number");
        row_ok = false;
      } else if (!std::isfinite(*v)) {
        problem(row.line, row.columns[c],
                "got '" + shorten(cell) + "' in column '" + kPathColumns[k] + "', expected a finite number");
        row_ok = false;
      } else {
        values[k] = *v;
      }
    }
    if (!row_ok) {
      bad = true;
      continue;
    }
    if (previous && values[0] <= *previous) {
      problem(row.line, row.columns[static_cast<std::size_t>(index[0])],
              "got time " + format_number(values[0]) + ", expected > " + format_number(*previous) +
                  " (the time of the row at line " + std::to_string(previous_line) + "; time is strictly increasing)");
      bad = true;
    }
    previous = values[0];
    previous_line = row.line;
    PathPoint p;
    p.time = values[0];
    p.position = Eigen::Vector3d(values[1], values[2], values[3]);
    p.attitude_deg = Eigen::Vector3d(values[4], values[5], values[6]);
    rows.push_back(p);
  }
  if (!bad && rows.size() < 2) {
    problem(table.header_line, 1,
            "got " + std::to_string(rows.size()) + " data row" + (rows.size() == 1 ? "" : "s") +
                ", expected at least 2 (a path needs a start and an end)");
    bad = true;
  }
  if (hidden > 0)
    d.report_in(file, first_hidden_line, 0, field,
                std::to_string(hidden) + " more problem" + (hidden == 1 ? "" : "s") + " in this file not shown");
  if (bad) return std::nullopt;
  return rows;
}

/// Reads `path_file`: the absolute path goes to `resolved` (and the echo), the rows are returned.
std::optional<std::vector<PathPoint>> read_path_file(MapView& m, const fs::path& base_dir, std::string& resolved) {
  Diagnostics& d = m.diagnostics();
  const Item it = *m.get("path_file");
  m.consume("path_file");
  const std::optional<std::string> ref = read_string(d, it, "the path of a CSV file");
  if (!ref) return std::nullopt;
  fs::path p(*ref);
  if (p.is_relative()) p = base_dir / p;
  p = p.lexically_normal();
  resolved = p.string();
  m.echo("path_file", echo_text(resolved));
  std::error_code ec;
  std::string text;
  std::string why = ref->empty() ? "not found" : input_file_problem(resolved);
  if (why.empty()) {
    try {
      text = read_file(resolved);
    } catch (const IoError&) {
      why = "is not a readable file";
    }
  }
  if (!why.empty()) {
    if (why == "no such file") why = "not found";
    d.report(it.mark, it.field,
             "path file '" + p.string() + "' " + why + " (got '" + shorten(*ref) +
                 "'; expected a CSV file, relative to the case file's directory)");
    return std::nullopt;
  }
  return read_path_table(d, resolved, it.field, std::move(text));
}

void read_rotation(Diagnostics& d, const Item& it, MotionSpec& motion, YAML::Node echo) {
  MapView r(d, it, echo);
  r.flow();
  r.check_keys(kRotationKeys);
  if (!r.valid()) return;
  const std::optional<Item> rate = r.get("rate_deg_s");
  const std::optional<Item> rpm = r.get("rpm");
  if (rate && rpm) {
    r.consume("rate_deg_s");
    r.consume("rpm");
    d.report(rpm->mark, rpm->field, "give either 'rate_deg_s' or 'rpm' (1 rpm = 6 deg/s), not both");
  } else if (rate) {
    motion.rotation_rate_deg_s = r.number("rate_deg_s", {-kInf, kInf, false, false, "deg/s"}).value_or(0.0);
  } else if (rpm) {
    motion.rotation_rate_deg_s = 6.0 * r.number("rpm", {-kInf, kInf, false, false, "rev/min"}).value_or(0.0);
  } else {
    d.report(it.mark, it.field, "missing required key 'rate_deg_s' or 'rpm' (the spin rate)");
  }
  motion.rotation_axis = read_direction(r, "axis").value_or(motion.rotation_axis);
  r.echo("axis", echo_vec3(motion.rotation_axis));
  motion.rotation_point = r.vec3_or("point", motion.rotation_point, kCoordinate);
}

std::vector<Oscillation> read_oscillations(Diagnostics& d, const Item& it, YAML::Node echo) {
  std::vector<Oscillation> out;
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a list of oscillations {kind: heave or pitch, ...}");
    return out;
  }
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item oi = element(it, it.node[i], i);
    YAML::Node entry(YAML::NodeType::Map);
    MapView m(d, oi, entry);
    m.flow();
    if (!m.valid()) continue;
    if (!m.require("kind", " (one of: " + quote_list(word_list(kOscillationKinds)) + ")")) continue;
    const std::optional<Oscillation::Kind> kind = m.choice("kind", kOscillationKinds, "an oscillation kind,");
    if (!kind) continue;  // the other keys depend on the kind
    Oscillation o;
    o.kind = *kind;
    if (*kind == Oscillation::Kind::Heave) {
      m.check_keys(kHeaveKeys, "for kind 'heave'");
      o.direction = read_direction(m, "direction").value_or(o.direction);
      m.echo("direction", echo_vec3(o.direction));
      o.amplitude = m.required_number("amplitude", {0.0, kMaxLength, false, false, "m", kLengthWhy}).value_or(0.0);
    } else {
      m.check_keys(kPitchKeys, "for kind 'pitch'");
      o.direction = Eigen::Vector3d::UnitY();  // body y: spanwise, positive = nose up
      o.direction = read_direction(m, "axis").value_or(o.direction);
      m.echo("axis", echo_vec3(o.direction));
      o.point = m.vec3_or("point", o.point, kCoordinate);
      o.amplitude = m.required_number("amplitude_deg", {0.0, 180.0, false, false, "deg"}).value_or(0.0);
    }
    o.frequency_hz = m.required_number("frequency_hz", {0.0, 1e6, true, false, "Hz", "beyond 1 MHz is a unit mistake"})
                         .value_or(1.0);
    o.phase_deg = m.number_or("phase_deg", 0.0, kAngle);
    out.push_back(o);
    echo.push_back(entry);
  }
  return out;
}

/// `motion.free`: mass properties, initial rates, degrees of freedom, gravity and thrust.
void read_free(Diagnostics& d, const Item& it, solver::FreeFlightSpec& f, YAML::Node echo) {
  MapView m(d, it, echo);
  m.check_keys(kFreeKeys);
  if (!m.valid()) return;
  constexpr Limits kMass{0.0, 1e9, true, false, "kg", "masses are kg: beyond 1e9 kg is a unit mistake"};
  constexpr Limits kInertia{-1e15, 1e15,     false,
                            false, "kg m^2", "moments of inertia are kg m^2: beyond 1e15 is a unit mistake"};
  const std::optional<double> mass = m.required_number("mass", kMass);
  const std::optional<Eigen::Vector3d> cg = m.vec3("cg", kCoordinate);
  if (!m.has("cg")) d.report(it.mark, it.field, "missing required key 'cg' (the centre of gravity [m], body frame)");
  const std::optional<Item> inertia =
      m.require("inertia", " (the inertia tensor about the CG: {Ixx, Iyy, Izz, Ixy, Ixz, Iyz} in kg m^2)");
  bool inertia_ok = false;
  if (inertia) {
    m.consume("inertia");
    MapView im(d, *inertia, m.echo_child("inertia"));
    im.flow();
    im.check_keys(kInertiaKeys);
    if (im.valid()) {
      const std::optional<double> ixx = im.required_number("Ixx", kInertia);
      const std::optional<double> iyy = im.required_number("Iyy", kInertia);
      const std::optional<double> izz = im.required_number("Izz", kInertia);
      const double ixy = im.number_or("Ixy", 0.0, kInertia);
      const double ixz = im.number_or("Ixz", 0.0, kInertia);
      const double iyz = im.number_or("Iyz", 0.0, kInertia);
      if (ixx && iyy && izz) {
        // Products of inertia as the integrals (Ixz = integral x z dm, Etkin's convention); the
        // tensor carries them with a minus sign.
        f.inertia << *ixx, -ixy, -ixz, -ixy, *iyy, -iyz, -ixz, -iyz, *izz;
        inertia_ok = true;
      }
    }
  }
  f.rates = m.vec3_or("rates_deg_s", Eigen::Vector3d::Zero(), kAngle) * (std::numbers::pi / 180.0);
  if (const std::optional<Item> dof = m.get("dof")) {
    m.consume("dof");
    const auto bad = [&](const std::string& got) {
      d.report(dof->mark, dof->field,
               "got " + got + ", expected 'all' or a list of the free degrees of freedom from: " +
                   quote_list(kDofNames) + " (x, y, z along world axes; roll, pitch, yaw about body axes)");
    };
    if (dof->node.IsScalar() && dof->node.Scalar() == "all") {
      m.echo("dof", YAML::Node(std::string("all")));
    } else if (!dof->node.IsSequence() || dof->node.size() == 0) {
      bad(describe(dof->node));
    } else {
      f.translation = {false, false, false};
      f.rotation = {false, false, false};
      YAML::Node list = echo_empty_list();
      for (std::size_t i = 0; i < dof->node.size(); ++i) {
        const YAML::Node e = dof->node[i];
        const auto at = std::find(kDofNames.begin(), kDofNames.end(), e.IsScalar() ? e.Scalar() : std::string());
        if (at == kDofNames.end()) {
          bad(describe(e) + " in the list");
          continue;
        }
        const auto k = static_cast<std::size_t>(at - kDofNames.begin());
        (k < 3 ? f.translation[k] : f.rotation[k - 3]) = true;
        list.push_back(*at);
      }
      m.echo("dof", list);
    }
  } else {
    m.echo("dof", YAML::Node(std::string("all")));
  }
  f.gravity =
      m.number_or("gravity", flight::kStandardGravity,
                  {0.0, 1e3, false, false, "m/s^2", "gravity is m/s^2 along world -z: beyond 1000 is a unit mistake"});
  if (const std::optional<Item> thrust = m.get("thrust")) {
    m.consume("thrust");
    MapView tm(d, *thrust, m.echo_child("thrust"));
    tm.flow();
    tm.check_keys({"force", "moment"});
    if (tm.valid()) {
      constexpr Limits kForce{-1e12, 1e12, false, false, "N", "forces are N: beyond 1e12 is a unit mistake"};
      f.thrust_force = tm.vec3_or("force", Eigen::Vector3d::Zero(), kForce);
      f.thrust_moment = tm.vec3_or("moment", Eigen::Vector3d::Zero(), {-1e15, 1e15, false, false, "N m", ""});
    }
  }
  f.apparent_mass = m.bool_or("apparent_mass", true);
  if (!mass || !cg || !inertia_ok) return;
  f.mass = *mass;
  f.cg = *cg;
  const std::string why = flight::check_mass_properties(flight::MassProperties{f.mass, f.inertia});
  if (!why.empty()) {
    d.report(inertia->mark, inertia->field, why);
    return;
  }
  f.enabled = true;
}

}  // namespace

Placement path_pose(const std::vector<PathPoint>& path, double t) {
  const PathPoint& first = path.front();
  const PathPoint& last = path.back();
  if (t <= first.time) return Placement{first.position, first.attitude_deg};
  if (t >= last.time) return Placement{last.position, last.attitude_deg};
  std::size_t i = 0;
  while (path[i + 1].time <= t) ++i;
  const PathPoint& a = path[i];
  const PathPoint& b = path[i + 1];
  const double s = (t - a.time) / (b.time - a.time);
  return Placement{a.position + s * (b.position - a.position), a.attitude_deg + s * (b.attitude_deg - a.attitude_deg)};
}

bool oscillates(const std::vector<Oscillation>& oscillations) {
  return std::any_of(oscillations.begin(), oscillations.end(), [](const Oscillation& o) { return o.amplitude != 0.0; });
}

void read_motion(Diagnostics& d, const Item& it, const fs::path& base_dir, BodyInput& body, YAML::Node echo) {
  MapView m(d, it, echo);
  m.check_keys(kMotionKeys);
  if (!m.valid()) return;
  MotionSpec& motion = body.spec.motion;
  const std::optional<Item> path = m.get("path");
  const std::optional<Item> file = m.get("path_file");
  if (path && file) {
    m.consume("path");
    m.consume("path_file");
    d.report(file->mark, file->field, "give either 'path' (inline waypoints) or 'path_file' (a CSV table), not both");
  } else if (path) {
    body.path = path;
    motion.path = read_waypoints(d, *path, m.echo_child("path")).value_or(std::vector<PathPoint>{});
  } else if (file) {
    body.path = file;
    motion.path = read_path_file(m, base_dir, motion.path_file).value_or(std::vector<PathPoint>{});
  }
  body.has_path = path || file;
  if (body.has_path) {
    // A path replaces placement and velocity: a zero velocity is accepted and not echoed.
    if (const std::optional<Item> v = m.get("velocity")) {
      m.consume("velocity");
      const std::optional<Eigen::Vector3d> given = read_vec3(d, *v, kVelocity);
      if (given && !given->isZero(0.0))
        d.report(v->mark, v->field,
                 "got " + describe(v->node) + ", expected no velocity with '" + (path ? "path" : "path_file") +
                     "': a path replaces placement and velocity (the body follows the path's positions and "
                     "attitudes)");
    }
  } else {
    motion.velocity = m.vec3_or("velocity", Eigen::Vector3d::Zero(), kVelocity);
  }
  if ((body.rotation = m.get("rotation"))) read_rotation(d, *body.rotation, motion, m.echo_child("rotation"));
  if ((body.oscillations = m.get("oscillations"))) {
    YAML::Node list = echo_empty_list();
    motion.oscillations = read_oscillations(d, *body.oscillations, list);
    m.echo("oscillations", list);
  }
  if ((body.free = m.get("free"))) {
    m.consume("free");
    read_free(d, *body.free, body.spec.free, m.echo_child("free"));
    const std::string why =
        ": a free body's motion comes from its loads (motion.free), so only its initial velocity may be given";
    if (body.has_path) {
      d.report(body.free->mark, body.free->field, "a body with a path cannot be free" + why);
      body.spec.free.enabled = false;
    } else if (body.rotation || body.oscillations) {
      d.report(body.free->mark, body.free->field,
               "a rotating or oscillating body cannot be free" + why +
                   " (give a spinning part its own body with this one as parent)");
      body.spec.free.enabled = false;
    }
  }
}

void read_trim(Diagnostics& d, BodyInput& body, YAML::Node echo) {
  const Item& it = *body.trim;
  MapView m(d, it, echo);
  m.flow();
  m.check_keys({"target_cl", "tolerance", "max_solves"});
  if (!m.valid()) return;
  TrimSpec& t = body.spec.trim;
  const std::optional<double> cl = m.required_number("target_cl", kAnyNumber);
  t.tolerance = m.number_or("tolerance", t.tolerance, {0.0, kInf, true, false, ""});
  t.max_solves = m.int_or("max_solves", t.max_solves, 2);
  if (!cl) return;
  t.target_cl = *cl;
  t.enabled = true;
  const std::string why =
      ": trim sets the pitch of the body's placement from a steady solve of the body alone, so it needs "
      "a top-level body in straight flight (placement and constant velocity)";
  if (body.parent) {
    d.report(it.mark, it.field, "a body with 'parent' cannot be trimmed" + why + "; trim the parent instead");
    t.enabled = false;
  } else if (body.has_path) {
    d.report(it.mark, it.field,
             "a body with a path cannot be trimmed" + why + "; give the pitch in the path's attitude_deg");
    t.enabled = false;
  } else if (body.spec.motion.rotation_rate_deg_s != 0.0 || oscillates(body.spec.motion.oscillations)) {
    d.report(it.mark, it.field, "a rotating or oscillating body cannot be trimmed" + why);
    t.enabled = false;
  }
}

void read_downwash(Diagnostics& d, BodyInput& body, YAML::Node echo) {
  const Item& it = *body.downwash;
  MapView m(d, it, echo);
  m.check_keys({"rotor", "thrust_coefficient", "factor", "hub", "axis", "radius", "tip_speed"});
  if (!m.valid()) return;
  DownwashSpec& w = body.spec.downwash;
  const std::optional<double> ct = m.required_number("thrust_coefficient", kAnyNumber);
  w.factor = m.number_or("factor", w.factor, {0.0, kInf, true, false, ""});
  if ((body.downwash_rotor = m.get("rotor"))) {
    w.rotor = m.name("rotor", false).value_or("");
    for (const char* k : {"hub", "axis", "radius", "tip_speed"})
      if (const std::optional<Item> extra = m.get(k)) {
        m.consume(k);
        d.report(extra->mark, extra->field,
                 std::string("'") + k +
                     "' is taken from the rotor body when 'rotor' is given; give either 'rotor' or the "
                     "disk (hub, axis, radius, tip_speed)");
      }
  } else {
    w.hub = m.vec3_or("hub", w.hub, kCoordinate);
    const std::optional<Item> a = m.get("axis");
    const Eigen::Vector3d axis = m.vec3_or("axis", w.axis, kCoordinate);
    if (axis.norm() <= 0.0) {
      if (a) d.report(a->mark, a->field, "got [0, 0, 0], expected a non-zero vector");
    } else {
      w.axis = axis.normalized();
      m.echo("axis", echo_vec3(w.axis));
    }
    const std::optional<double> radius = m.required_number("radius", kLength);
    const std::optional<double> tip = m.required_number("tip_speed", {0.0, kMaxSpeed, true, false, "m/s", kSpeedWhy});
    if (!radius || !tip) return;
    w.radius = *radius;
    w.tip_speed = *tip;
  }
  if (!ct) return;
  w.thrust_coefficient = *ct;
  w.enabled = true;
}

}  // namespace upanel::case_file
