// sections.csv, steps.csv, chordwise.csv, cuts.csv and probes.csv: their columns written once, for the
// writer and the reader.
#include "solver/snapshot/tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"

namespace upanel::snapshot {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The rows of a side table, each made by parse(csv, row, at) from the columns `wanted` located
/// by name in `at` (-1 for a column optional(k) lets be missing; any other missing column is
/// an error at the header). The tables are appended step by step, like loads.csv, so a last
/// row cut short by a kill is dropped; CSV errors become IoErrors "PATH:LINE:COLUMN: ...".
template <class Row, class Optional, class Parse>
std::vector<Row> read_table(const std::string& path, const std::vector<std::string>& wanted, Optional optional,
                            Parse parse) {
  CsvTable csv;
  try {
    csv = read_csv(path);
  } catch (const CsvError& e) {
    throw IoError(e.what());
  }
  if (csv.header_line == 0) throw IoError(path + ": empty file, expected a header");
  std::vector<int> at;
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const int c = csv.column(wanted[k]);
    if (c < 0 && !optional(k))
      throw IoError(path + ":" + std::to_string(csv.header_line) + ": no column \"" + wanted[k] + "\" in the header");
    at.push_back(c);
  }
  std::vector<Row> rows;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const CsvRow& f = csv.rows[i];
    if (f.cells.size() != csv.header.size()) {
      if (i + 1 == csv.rows.size()) break;
      throw IoError(path + ":" + std::to_string(f.line) + ": " + std::to_string(f.cells.size()) + " values, expected " +
                    std::to_string(csv.header.size()) + " (as in the header)");
    }
    try {
      rows.push_back(parse(csv, f, at));
    } catch (const CsvError& e) {
      throw IoError(e.what());
    }
  }
  return rows;
}

/// No column of the table may be missing.
constexpr auto kAllRequired = [](std::size_t) { return false; };
}  // namespace

const std::vector<std::string>& section_columns() {
  static const std::vector<std::string> columns{"step", "time", "body",  "component", "strip", "span",
                                                "eta",  "y",    "chord", "Cl",        "Cd",    "Cm"};
  return columns;
}

void append_sections(RunDirectoryWriter& writer, const std::vector<SectionRow>& rows) {
  if (rows.empty()) return;
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows.size());
  for (const SectionRow& s : rows)
    cells.push_back({std::to_string(s.step), format_exact(s.time), s.body, s.component, std::to_string(s.strip),
                     format_exact(s.span), format_exact(s.eta), format_exact(s.y), format_exact(s.chord),
                     format_exact(s.cl), format_exact(s.cd), format_exact(s.cm)});
  writer.append_table(kSectionsFile, section_columns(), cells);
}

std::vector<SectionRow> read_sections(const std::string& path) {
  const std::vector<std::string>& wanted = section_columns();
  // Columns a table from before component, span and eta were added lacks.
  const auto optional = [&](std::size_t k) {
    return wanted[k] == "component" || wanted[k] == "span" || wanted[k] == "eta";
  };
  return read_table<SectionRow>(path, wanted, optional,
                                [&](const CsvTable& csv, const CsvRow& f, const std::vector<int>& at) {
                                  const auto text = [&](std::size_t k) {
                                    return at[k] < 0 ? std::string() : f.cells[static_cast<std::size_t>(at[k])];
                                  };
                                  std::vector<double> v(wanted.size(), kNaN);
                                  for (std::size_t k = 0; k < wanted.size(); ++k)
                                    if (wanted[k] != "body" && wanted[k] != "component" && at[k] >= 0)
                                      v[k] = csv.number(f, at[k]);
                                  SectionRow r;
                                  r.step = static_cast<int>(v[0]);
                                  r.time = v[1];
                                  r.body = text(2);
                                  r.component = text(3);
                                  r.strip = static_cast<int>(v[4]);
                                  r.y = v[7];
                                  r.span = at[5] >= 0 ? v[5] : r.y;
                                  r.eta = at[6] >= 0 ? v[6] : 0.0;
                                  r.chord = v[8];
                                  r.cl = v[9];
                                  r.cd = v[10];
                                  r.cm = v[11];
                                  return r;
                                });
}

const std::vector<std::string>& step_phases() {
  static const std::vector<std::string> phases{"geometry", "assembly", "factorisation", "wake_influence",
                                               "solve",    "rollup",   "pressure",      "snapshot"};
  return phases;
}

namespace {
std::vector<std::string> step_columns() {
  std::vector<std::string> c{"step", "time", "wake_panels", "solver", "iterations", "residual", "seconds"};
  for (const std::string& p : step_phases()) c.push_back("seconds." + p);
  return c;
}
}  // namespace

void append_step(RunDirectoryWriter& writer, const StepRow& r) {
  std::vector<std::string> cells{
      std::to_string(r.step),       format_exact(r.time),     std::to_string(r.wake_panels), r.solver,
      std::to_string(r.iterations), format_exact(r.residual), format_exact(r.seconds)};
  for (std::size_t i = 0; i < step_phases().size(); ++i)
    cells.push_back(format_exact(i < r.phase_seconds.size() ? r.phase_seconds[i] : 0.0));
  writer.append_table(kStepsFile, step_columns(), {cells});
}

std::vector<StepRow> read_steps(const std::string& path) {
  const std::vector<std::string> wanted = step_columns();
  constexpr std::size_t kFixed = 7;  // the columns before the phases, all required
  const auto optional = [](std::size_t k) { return k >= kFixed; };
  return read_table<StepRow>(path, wanted, optional,
                             [&](const CsvTable& csv, const CsvRow& f, const std::vector<int>& at) {
                               StepRow r;
                               r.step = static_cast<int>(csv.number(f, at[0]));
                               r.time = csv.number(f, at[1]);
                               r.wake_panels = static_cast<int>(csv.number(f, at[2]));
                               r.solver = f.cells[static_cast<std::size_t>(at[3])];
                               r.iterations = static_cast<int>(csv.number(f, at[4]));
                               r.residual = csv.number(f, at[5]);
                               r.seconds = csv.number(f, at[6]);
                               for (std::size_t k = kFixed; k < wanted.size(); ++k)
                                 r.phase_seconds.push_back(at[k] < 0 ? 0.0 : csv.number(f, at[k]));
                               return r;
                             });
}

namespace {
const std::vector<std::string>& chordwise_columns() {
  static const std::vector<std::string> c{"step",    "time", "body", "component", "strip",
                                          "station", "eta",  "side", "x_c",       "Cp"};
  return c;
}
}  // namespace

void append_chordwise(RunDirectoryWriter& writer, const std::vector<ChordwiseRow>& rows) {
  if (rows.empty()) return;
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows.size());
  for (const ChordwiseRow& r : rows)
    cells.push_back({std::to_string(r.step), format_exact(r.time), r.body, r.component, std::to_string(r.strip),
                     format_exact(r.station), format_exact(r.eta), r.side, format_exact(r.x_c), format_exact(r.cp)});
  writer.append_table(kChordwiseFile, chordwise_columns(), cells);
}

std::vector<ChordwiseRow> read_chordwise(const std::string& path) {
  return read_table<ChordwiseRow>(
      path, chordwise_columns(), kAllRequired, [&](const CsvTable& csv, const CsvRow& f, const std::vector<int>& at) {
        const auto text = [&](std::size_t k) { return f.cells[static_cast<std::size_t>(at[k])]; };
        ChordwiseRow r;
        r.step = static_cast<int>(csv.number(f, at[0]));
        r.time = csv.number(f, at[1]);
        r.body = text(2);
        r.component = text(3);
        r.strip = static_cast<int>(csv.number(f, at[4]));
        r.station = csv.number(f, at[5]);
        r.eta = csv.number(f, at[6]);
        r.side = text(7);
        r.x_c = csv.number(f, at[8]);
        r.cp = csv.number(f, at[9]);
        if (r.side != "upper" && r.side != "lower")
          throw IoError(path + ":" + std::to_string(f.line) + ": column 'side': '" + r.side +
                        "', expected \"upper\" or \"lower\"");
        return r;
      });
}

namespace {
const std::vector<std::string>& cut_columns() {
  static const std::vector<std::string> c{"step", "time", "cut", "body", "panel", "s", "x", "y", "z", "Cp"};
  return c;
}
}  // namespace

void append_cuts(RunDirectoryWriter& writer, const std::vector<CutRow>& rows) {
  if (rows.empty()) return;
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows.size());
  for (const CutRow& r : rows)
    cells.push_back({std::to_string(r.step), format_exact(r.time), r.cut, r.body, std::to_string(r.panel),
                     format_exact(r.s), format_exact(r.x), format_exact(r.y), format_exact(r.z), format_exact(r.cp)});
  writer.append_table(kCutsFile, cut_columns(), cells);
}

std::vector<CutRow> read_cuts(const std::string& path) {
  return read_table<CutRow>(path, cut_columns(), kAllRequired,
                            [&](const CsvTable& csv, const CsvRow& f, const std::vector<int>& at) {
                              CutRow r;
                              r.step = static_cast<int>(csv.number(f, at[0]));
                              r.time = csv.number(f, at[1]);
                              r.cut = f.cells[static_cast<std::size_t>(at[2])];
                              r.body = f.cells[static_cast<std::size_t>(at[3])];
                              r.panel = static_cast<int>(csv.number(f, at[4]));
                              r.s = csv.number(f, at[5]);
                              r.x = csv.number(f, at[6]);
                              r.y = csv.number(f, at[7]);
                              r.z = csv.number(f, at[8]);
                              r.cp = csv.number(f, at[9]);
                              return r;
                            });
}

namespace {
/// step, time, body, the state and load columns (common/curve_names), coupled, solves, change.
const std::vector<std::string>& flight_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> all{"step", "time", "body"};
    const std::vector<std::string>& values = flight_curve_columns();
    all.insert(all.end(), values.begin(), values.end());
    all.insert(all.end(), {"coupled", "solves", "change"});
    return all;
  }();
  return c;
}
/// The coupling's report (solves, change) may be missing: it is not needed to resume.
bool flight_optional(std::size_t k) { return k + 2 >= flight_columns().size(); }
}  // namespace

void append_flight(RunDirectoryWriter& writer, const std::vector<FlightRow>& rows) {
  if (rows.empty()) return;
  std::vector<std::vector<std::string>> cells;
  for (const FlightRow& r : rows) {
    std::vector<std::string> c{std::to_string(r.step), format_exact(r.time), r.body};
    for (const Eigen::Vector3d* v : {&r.position, &r.velocity})
      for (int k = 0; k < 3; ++k) c.push_back(format_exact((*v)(k)));
    for (int k = 0; k < 4; ++k) c.push_back(format_exact(r.attitude(k)));
    for (const Eigen::Vector3d* v : {&r.rates, &r.euler_deg, &r.load_factor, &r.force, &r.moment})
      for (int k = 0; k < 3; ++k) c.push_back(format_exact((*v)(k)));
    c.push_back(r.coupled ? "1" : "0");
    c.push_back(std::to_string(r.solves));
    c.push_back(format_exact(r.change));
    cells.push_back(std::move(c));
  }
  writer.append_table(kFlightFile, flight_columns(), cells);
}

std::vector<FlightRow> read_flight(const std::string& path) {
  return read_table<FlightRow>(path, flight_columns(), flight_optional,
                               [&](const CsvTable& csv, const CsvRow& f, const std::vector<int>& at) {
                                 FlightRow r;
                                 r.step = static_cast<int>(csv.number(f, at[0]));
                                 r.time = csv.number(f, at[1]);
                                 r.body = f.cells[static_cast<std::size_t>(at[2])];
                                 std::size_t k = 3;
                                 auto vec3 = [&](Eigen::Vector3d& v) {
                                   for (int i = 0; i < 3; ++i) v(i) = csv.number(f, at[k++]);
                                 };
                                 vec3(r.position);
                                 vec3(r.velocity);
                                 for (int i = 0; i < 4; ++i) r.attitude(i) = csv.number(f, at[k++]);
                                 vec3(r.rates);
                                 vec3(r.euler_deg);
                                 vec3(r.load_factor);
                                 vec3(r.force);
                                 vec3(r.moment);
                                 r.coupled = csv.number(f, at[k++]) != 0.0;
                                 if (at[k] >= 0) r.solves = static_cast<int>(csv.number(f, at[k]));
                                 ++k;
                                 if (at[k] >= 0) r.change = csv.number(f, at[k]);
                                 return r;
                               });
}

std::optional<double> flight_value(const FlightRow& row, const std::string& column) {
  const std::vector<std::string>& names = flight_curve_columns();
  const auto it = std::find(names.begin(), names.end(), column);
  if (it == names.end()) return std::nullopt;
  const auto k = static_cast<int>(it - names.begin());  // the order of flight_columns() after "body"
  if (k < 3) return row.position(k);
  if (k < 6) return row.velocity(k - 3);
  if (k < 10) return row.attitude(k - 6);
  if (k < 13) return row.rates(k - 10);
  if (k < 16) return row.euler_deg(k - 13);
  if (k < 19) return row.load_factor(k - 16);
  if (k < 22) return row.force(k - 19);
  return row.moment(k - 22);
}

std::optional<MeasuredCurve> measured_curve(const std::string& against, const LoadsTable& loads,
                                            const LoadsTable* probes, const std::vector<CutRow>& cuts,
                                            const std::vector<ChordwiseRow>& chordwise,
                                            const std::vector<FlightRow>& flight) {
  MeasuredCurve m;
  const auto column = [&](const LoadsTable& t) -> bool {
    for (std::size_t i = 0; i < t.names.size(); ++i)
      if (t.names[i] == against) {
        m.x = t.time;
        for (const std::vector<double>& row : t.rows) m.y.push_back(row[i]);
        m.x_name = "time";
        return true;
      }
    return false;
  };
  if (column(loads) || (probes != nullptr && column(*probes))) return m;
  if (against.rfind("cut:", 0) == 0) {
    const std::string name = against.substr(4);
    int last = -1;
    for (const CutRow& r : cuts)
      if (r.cut == name) last = std::max(last, r.step);
    for (const CutRow& r : cuts)
      if (r.cut == name && r.step == last) {
        m.x.push_back(r.s);
        m.y.push_back(r.cp);
      }
    m.x_name = "s";
    return m.x.empty() ? std::nullopt : std::optional(m);
  }
  if (const std::optional<ChordwiseName> name = parse_chordwise_name(against)) {
    int last = -1;
    for (const ChordwiseRow& r : chordwise)
      if (name->matches(r.body, r.component, r.station) && r.side == name->side) last = std::max(last, r.step);
    std::vector<std::pair<double, double>> points;
    for (const ChordwiseRow& r : chordwise)
      if (name->matches(r.body, r.component, r.station) && r.side == name->side && r.step == last)
        points.emplace_back(r.x_c, r.cp);
    std::sort(points.begin(), points.end());
    for (const auto& [x, y] : points) {
      m.x.push_back(x);
      m.y.push_back(y);
    }
    m.x_name = "x_c";
    return m.x.empty() ? std::nullopt : std::optional(m);
  }
  if (const std::optional<FlightName> name = parse_flight_name(against)) {
    for (const FlightRow& r : flight)
      if (r.body == name->body)
        if (const std::optional<double> v = flight_value(r, name->column)) {
          m.x.push_back(r.time);
          m.y.push_back(*v);
        }
    m.x_name = "time";
    return m.x.empty() ? std::nullopt : std::optional(m);
  }
  return std::nullopt;
}

void append_probes(RunDirectoryWriter& writer, double time, const std::vector<std::string>& names,
                   const std::vector<double>& cp) {
  if (cp.empty()) return;
  std::vector<std::string> header{"time"}, row{format_exact(time)};
  for (std::size_t p = 0; p < cp.size(); ++p) {
    header.push_back(names[p] + ".Cp");
    row.push_back(format_exact(cp[p]));
  }
  writer.append_table(kProbesFile, header, {row});
}

LoadsTable read_probes(const std::string& path) { return read_loads_csv(path); }

}  // namespace upanel::snapshot
