// Run data -> ReportView: what a report shows, in which order, and every number as text (R5).
#include "report/build_view.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "common/csv.hpp"
#include "common/curve_names.hpp"
#include "common/file_io.hpp"
#include "report/encode.hpp"
#include "report/errors.hpp"
#include "report/format.hpp"
#include "report/plot_range.hpp"
#include "report/spectrum.hpp"
#include "solver/snapshot/diagnostics.hpp"

namespace upanel::report {
namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Time steps within this relative spread count as one uniform dt.
constexpr double kUniformDtTolerance = 1e-6;
/// A run whose first loads row is within this fraction of its duration started at t = 0.
constexpr double kStartFraction = 0.1;
/// A flight quantity whose every line stays within this fraction of max(1, |value|) of one
/// level (a held degree of freedom, exactly constant) is named instead of plotted.
constexpr double kFlightConstant = 1e-9;
/// A load factor below this throughout is zero: 1e-5 m/s^2, far below what a body feels (the
/// net lift of a symmetric wing rolling at zero incidence is ~1e-7 of its weight).
constexpr double kLoadFactorZero = 1e-6;
/// Draw markers on series with at most this many points (single points would be invisible).
constexpr std::size_t kMarkerPoints = 40;
/// Spanwise stations plotted per body in a single-run report (evenly spaced in steps, last included).
constexpr int kSectionTimes = 5;
/// Chordwise Cp plots a report shows at most (body x component x step); the rest stay in
/// chordwise.csv.
constexpr std::size_t kChordwisePlots = 12;
/// Harmonics of the rotation shown for probes (at least three blade-passing ones).
constexpr int kProbeHarmonics = 12;
/// Decimals of load coefficients in tables, as `upanel run` prints them.
constexpr int kCoefficientDecimals = 5;
/// Significant digits of general quantities (diagnostics, reference values).
constexpr int kDigits = 4;
/// Significant digits of a plot's hover read-outs: y values and x values (times to 6, as captions).
constexpr int kReadoutDigits = 4;
constexpr int kReadoutXDigits = 6;

// Okabe & Ito's colour-blind-safe palette (without yellow, unreadable on white).
const std::vector<std::string> kPalette{"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
const std::string kReferenceColour = "#222222";

std::string palette(std::size_t i) { return kPalette[i % kPalette.size()]; }

/// Blue ramp from light (early) to dark (late) for curves at successive times.
std::string time_ramp(std::size_t i, std::size_t n) {
  const double t = n <= 1 ? 1.0 : static_cast<double>(i) / static_cast<double>(n - 1);
  const double a[3] = {158, 202, 225}, b[3] = {8, 48, 107};
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "#";
  for (int k = 0; k < 3; ++k) {
    const int v = static_cast<int>(std::lround((1.0 - t) * a[k] + t * b[k]));
    s += kHex[v >> 4];
    s += kHex[v & 15];
  }
  return s;
}

struct CoefInfo {
  std::string name;
  std::string meaning;
};
// Order in tables and plots: wind-axis forces, moments, body-axis forces, rotor coefficients
// (solver/loads.hpp defines them).
const std::vector<CoefInfo> kCoefficients{
    {"CL", "lift coefficient"},        {"CD", "drag coefficient"},    {"CY", "side-force coefficient"},
    {"Croll", "rolling moment (b/2)"}, {"CM", "pitching moment (c)"}, {"Cn", "yawing moment (b)"},
    {"CFx", "body-axis force, x"},     {"CFy", "body-axis force, y"}, {"CFz", "body-axis force, z"},
    {"CT", "thrust coefficient"},      {"CQ", "torque coefficient"},
};

int coefficient_rank(const std::string& c) {
  for (std::size_t i = 0; i < kCoefficients.size(); ++i)
    if (kCoefficients[i].name == c) return static_cast<int>(i);
  return static_cast<int>(kCoefficients.size());
}

std::string coefficient_meaning(const std::string& c) {
  for (const CoefInfo& i : kCoefficients)
    if (i.name == c) return i.meaning;
  return "";
}

bool coefficient_less(const std::string& a, const std::string& b) {
  const int ra = coefficient_rank(a), rb = coefficient_rank(b);
  return ra != rb ? ra < rb : a < b;
}

/// One loads.csv column split into owner and coefficient.
struct LoadColumn {
  std::string body;
  std::string component;  ///< "" for the body total
  std::string coef;
  std::size_t index = 0;
};

std::vector<std::string> body_names(const RunData& r) {
  std::vector<std::string> names;
  for (const auto& body : r.run.info.bodies)
    for (const auto& [k, v] : body)
      if (k == "name") names.push_back(v);
  return names;
}

std::vector<LoadColumn> load_columns(const RunData& r) {
  const std::vector<std::string> bodies = body_names(r);
  std::vector<LoadColumn> out;
  for (std::size_t i = 0; i < r.run.loads.names.size(); ++i) {
    const std::string& name = r.run.loads.names[i];
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos) continue;
    LoadColumn c;
    c.coef = name.substr(dot + 1);
    c.index = i;
    const std::string owner = name.substr(0, dot);
    std::string body;
    for (const std::string& b : bodies)
      if ((owner == b || owner.rfind(b + ".", 0) == 0) && b.size() > body.size()) body = b;
    if (body.empty()) body = owner.substr(0, owner.find('.'));
    c.body = body;
    c.component = owner.size() > body.size() ? owner.substr(body.size() + 1) : "";
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<double> column_values(const snapshot::LoadsTable& t, std::size_t index) {
  std::vector<double> v;
  v.reserve(t.rows.size());
  for (const std::vector<double>& row : t.rows) v.push_back(index < row.size() ? row[index] : kNaN);
  return v;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v)
    if (std::isfinite(x)) m = std::max(m, std::abs(x));
  return m;
}

std::string body_value(const RunData& r, const std::string& body, const std::string& key) {
  for (const auto& b : r.run.info.bodies) {
    bool match = false;
    for (const auto& [k, v] : b) match = match || (k == "name" && v == body);
    if (!match) continue;
    for (const auto& [k, v] : b)
      if (k == key) return v;
  }
  return "";
}

double to_double(const std::string& text) {
  double v = kNaN;
  const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), v);
  return r.ec == std::errc() ? v : kNaN;
}

std::optional<double> diagnostic(const RunData& r, const std::string& key) {
  const auto it = r.run.summary.diagnostics.find(key);
  if (it == r.run.summary.diagnostics.end()) return std::nullopt;
  return it->second;
}

std::string status_text(snapshot::RunStatus s) {
  switch (s) {
    case snapshot::RunStatus::Completed: return "completed";
    case snapshot::RunStatus::NumericalFailure: return "numerical failure";
    case snapshot::RunStatus::Interrupted: return "interrupted";
    case snapshot::RunStatus::OutOfMemory: return "out of memory";
    case snapshot::RunStatus::Collision: return "collision";
  }
  return "unknown";
}

std::string status_css(snapshot::RunStatus s) {
  switch (s) {
    case snapshot::RunStatus::Completed: return "ok";
    case snapshot::RunStatus::NumericalFailure: return "fail";
    case snapshot::RunStatus::Interrupted: return "warn";
    case snapshot::RunStatus::OutOfMemory: return "fail";
    case snapshot::RunStatus::Collision: return "fail";
  }
  return "warn";
}

/// "2026-12-14T18:39:33Z" -> "2026-12-14 18:39:33 UTC"; other text unchanged.
std::string readable_utc(const std::string& iso) {
  if (iso.size() == 20 && iso[10] == 'T' && iso[19] == 'Z') return iso.substr(0, 10) + " " + iso.substr(11, 8) + " UTC";
  return iso.empty() ? "unknown" : iso;
}

std::string time_text(double t) { return format_significant(t, 6) + " s"; }

/// Time step of a run as text: "0.1 s", "0.05–0.1 s (variable)", "steady solve".
std::string dt_text(const RunData& r) {
  const std::vector<double>& t = r.run.loads.time;
  if (t.empty()) return "no steps written";
  if (t.size() < 2) return "steady solve (one step)";
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 1; i < t.size(); ++i) {
    lo = std::min(lo, t[i] - t[i - 1]);
    hi = std::max(hi, t[i] - t[i - 1]);
  }
  if (hi - lo <= kUniformDtTolerance * std::abs(hi)) return format_significant(0.5 * (lo + hi), 6) + " s";
  return format_significant(lo, 4) + "\u2013" + format_significant(hi, 4) + " s (variable)";
}

std::string last_step_text(const RunData& r) {
  const std::vector<double>& t = r.run.loads.time;
  if (t.empty()) return "no loads written";
  if (t.size() == 1) return "steady solve";
  return "t = " + time_text(t.back()) + " (step " + std::to_string(r.run.summary.steps_completed) + ", the last)";
}

Cell run_cell(const std::string& label, std::size_t run_index) {
  Cell c;
  c.text = label;
  c.swatch = palette(run_index);
  return c;
}

Cell text_cell(std::string text, std::string css = "") {
  Cell c;
  c.text = std::move(text);
  c.css = std::move(css);
  return c;
}
Cell num_cell(std::string text, std::string css = "") {
  Cell c = text_cell(std::move(text), std::move(css));
  c.numeric = true;
  return c;
}

std::string slug(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9'))
      out += ch;
    else if (ch >= 'A' && ch <= 'Z')
      out += static_cast<char>(ch - 'A' + 'a');
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "x" : out;
}

/// The path as one shell word (single-quoted when it holds anything but [A-Za-z0-9_./-]).
std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '/' || ch == '-';
  });
  if (plain) return s;
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string file_slug(const std::string& s) {
  std::string out;
  for (const char ch : s) out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-') ? ch : '_';
  return out;
}

/// One curve of a plot.
struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string colour;
  double width = 1.5;
  bool dashed = false;
  bool visible = true;
  /// Its column in the plot's CSV download: the name of the data, as in the run directory
  /// ("wing.CL", "upper.Cp"); empty: the label.
  std::string column;
};

/// Collects plot specs and downloads for data_json.
class PlotBook {
 public:
  /// Makes a plot of `series` against x (merged over all series, gaps left empty). `zero`: per
  /// series, "" or the text of a series zero to round-off (plot_range.hpp), drawn as zero with
  /// that text in its legend (the CSV download keeps the values).
  Plot add(const std::string& title, const std::string& x_label, const std::string& y_label,
           const std::vector<Series>& series, const std::string& file_stem, const std::string& group,
           std::optional<std::pair<double, double>> value_range = std::nullopt, const std::string& note = "",
           const std::vector<std::string>& zero = {}) {
    Plot p;
    p.id = "plot-" + std::to_string(++count_);
    p.title = title;
    p.note = note;
    p.file = file_slug(file_stem) + ".csv";

    std::vector<double> xs;
    for (const Series& s : series)
      for (const double x : s.x)
        if (std::isfinite(x)) xs.push_back(x);
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    std::vector<std::vector<double>> columns(series.size(), std::vector<double>(xs.size(), kNaN));
    std::vector<std::vector<bool>> present(series.size(), std::vector<bool>(xs.size(), false));
    std::vector<std::size_t> points_of(series.size(), 0);
    for (std::size_t k = 0; k < series.size(); ++k) {
      std::size_t points = 0;
      for (std::size_t i = 0; i < series[k].x.size() && i < series[k].y.size(); ++i) {
        if (!std::isfinite(series[k].x[i])) continue;
        const auto at = static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), series[k].x[i]) - xs.begin());
        columns[k][at] = series[k].y[i];
        present[k][at] = true;
        ++points;
      }
      points_of[k] = points;
    }
    std::string csv = csv_field(x_label);
    Json labels = Json::array({x_label});
    for (const Series& s : series) {
      csv += "," + csv_field(s.column.empty() ? s.label : s.column);
      labels.push_back(s.label);
    }
    csv += "\n";
    for (std::size_t i = 0; i < xs.size(); ++i) {
      csv += format_number(xs[i]);
      for (std::size_t k = 0; k < series.size(); ++k) csv += "," + (present[k][i] ? format_number(columns[k][i]) : "");
      csv += "\n";
    }
    Json spec;
    spec["csv"] = csv;
    spec["labels"] = labels;  // the legend's names (the CSV names the data)
    spec["x_label"] = x_label;
    spec["y_label"] = y_label;
    Json colours = Json::array(), visibility = Json::array(), widths = Json::array(), dashed = Json::array(),
         markers = Json::array(), zero_texts = Json::array();
    for (std::size_t k = 0; k < series.size(); ++k) {
      colours.push_back(series[k].colour);
      visibility.push_back(series[k].visible);
      widths.push_back(series[k].width);
      dashed.push_back(series[k].dashed);
      // Marker radius [px]: a lone point (a steady run among unsteady ones) must stand out.
      markers.push_back(points_of[k] <= 1 ? 4 : (points_of[k] <= kMarkerPoints ? 2 : 0));
      zero_texts.push_back(k < zero.size() ? zero[k] : "");
    }
    spec["colours"] = colours;
    spec["visibility"] = visibility;
    spec["widths"] = widths;
    spec["dashed"] = dashed;
    spec["markers"] = markers;
    spec["zero"] = zero_texts;
    spec["readout_digits"] = kReadoutDigits;
    spec["readout_x_digits"] = kReadoutXDigits;
    spec["range"] = value_range ? Json::array({value_range->first, value_range->second}) : Json(nullptr);
    spec["group"] = group;
    plots_[p.id] = std::move(spec);
    series_[p.id] = {series, zero};
    return p;
  }

  /// Leaves the start transient of plot `p` out of its default y range when it is a spike
  /// (range_after_start: leading points up to x_max), the page's "Show the start" button bringing
  /// it back; `x_name` and `x_unit` say where it ends ("t", " s"). Not for plots on a fixed axis.
  void exclude_start(Plot& p, double x_max, const std::string& x_name, const std::string& x_unit) {
    Json& spec = plots_[p.id];
    if (!spec["range"].is_null() || !std::isfinite(x_max)) return;
    const auto& [series, zero] = series_[p.id];
    std::vector<std::vector<double>> zeros;
    zeros.reserve(series.size());
    std::vector<CurveData> curves;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const Series& s = series[k];
      if (!s.visible) continue;
      const bool is_zero = k < zero.size() && !zero[k].empty();
      zeros.emplace_back(is_zero ? std::vector<double>(s.y.size(), 0.0) : std::vector<double>{});
      curves.push_back({&s.x, is_zero ? &zeros.back() : &s.y});
    }
    const std::optional<StartRange> range = range_after_start(curves, x_max, kRoundOffCoefficient);
    if (!range) return;
    std::size_t steps = 0;
    for (const CurveData& c : curves)
      steps = std::max<std::size_t>(
          steps, std::count_if(c.x->begin(), c.x->end(), [&](double x) { return x <= range->x_end; }));
    p.start_toggle = "Show the start";
    p.start_title = "The y axis leaves out the start: " + x_name + " \u2264 " + format_significant(range->x_end, 4) +
                    x_unit + (steps == 1 ? " (the first step)" : " (the first " + std::to_string(steps) + " steps)") +
                    ", where its spike reaches " + format_significant(range->extreme, 3) +
                    "; the x axis covers the whole run.";
    spec["start"] = {
        {"view", Json::array({range->lo, range->hi})}, {"show", p.start_toggle}, {"hide", "Hide the start"}};
  }

  /// Fixes the x axis of plot `id` to [lo, hi] (time histories start at t = 0).
  void set_x_range(const std::string& id, double lo, double hi) { plots_[id]["x_range"] = Json::array({lo, hi}); }

  /// Registers a table's CSV as a download; returns its id.
  std::string add_download(const std::string& file, const std::string& csv) {
    const std::string id = "download-" + std::to_string(++downloads_count_);
    downloads_[id] = {{"file", file}, {"csv", csv}};
    return id;
  }

  [[nodiscard]] std::string json() const {
    Json j;
    j["plots"] = plots_.empty() ? Json::object() : plots_;
    j["downloads"] = downloads_.empty() ? Json::object() : downloads_;
    return inline_json(j.dump());
  }

 private:
  int count_ = 0;
  int downloads_count_ = 0;
  Json plots_ = Json::object();
  Json downloads_ = Json::object();
  std::map<std::string, std::pair<std::vector<Series>, std::vector<std::string>>> series_;  // for exclude_start
};

/// CSV text of a table (header and cell texts; numeric cells hold their full-precision value
/// when `raw` gives one).
std::string table_csv(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string csv;
  for (std::size_t i = 0; i < header.size(); ++i) csv += (i ? "," : "") + csv_field(header[i]);
  csv += "\n";
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) csv += (i ? "," : "") + csv_field(row[i]);
    csv += "\n";
  }
  return csv;
}

class Builder {
 public:
  Builder(const std::vector<RunData>& runs, const BuildOptions& options, std::vector<std::string>& warnings)
      : runs_(runs), o_(options), warnings_(warnings) {}

  ReportView build() {
    v_.comparison = runs_.size() > 1;
    v_.generator = o_.generator;
    v_.generated = readable_utc(o_.generated_utc);
    v_.steady = std::all_of(runs_.begin(), runs_.end(), [](const RunData& r) { return r.run.loads.time.size() <= 1; });
    header();
    sweep();
    key_results();
    geometry();
    loads();
    flight();
    sections();
    chordwise();
    cuts();
    probes();
    validation();
    run_sections();
    view3d();
    diagnostics();
    v_.notes = warnings_;  // what the reader should know too (a reference column that is missing, ...)
    v_.data_json = book_.json();
    return std::move(v_);
  }

 private:
  bool single() const { return runs_.size() == 1; }
  void toc(const std::string& anchor, const std::string& title) { v_.toc.push_back({anchor, title}); }

  void header() {
    if (single()) {
      const RunData& r = runs_[0];
      v_.title = r.run.info.case_name.empty() ? fs::path(r.directory).filename().string() : r.run.info.case_name;
      v_.description = r.run.info.case_description;
      v_.status_text = status_text(r.run.summary.status);
      v_.status_css = status_css(r.run.summary.status);
      v_.status_message = r.run.summary.message;
      const snapshot::RunSummary& s = r.run.summary;
      v_.facts = {
          {"Run started", readable_utc(r.run.info.started_utc), ""},
          {"Report generated", v_.generated, ""},
          {"upanel", version_text(r), ""},
          {"Machine", r.run.info.machine + ", " + std::to_string(r.run.info.threads) + " thread(s)", ""},
          {"Wall time", format_duration(s.wall_seconds), ""},
          {"Time steps", steps_text(r), ""},
          {"Panels", std::to_string(s.body_panels) + " body, " + std::to_string(s.wake_panels) + " wake (last step)",
           ""},
          {"Case file", r.run.info.case_file, "mono"},
          {"Run directory", r.directory, "mono"},
      };
      if (s.status != snapshot::RunStatus::Completed && v_.status_message.empty())
        v_.status_message =
            s.status == snapshot::RunStatus::Interrupted
                ? "The run did not finish (killed, still running, or ended by an error); the report shows the " +
                      std::to_string(r.run.loads.time.size()) + " step(s) written."
                : "The run ended abnormally.";
      return;
    }
    std::vector<std::string> labels;
    for (const RunData& r : runs_) labels.push_back(r.label);
    std::string joined;
    for (std::size_t i = 0; i < labels.size(); ++i)
      joined += (i ? (i + 1 == labels.size() ? " and " : ", ") : "") + labels[i];
    v_.title = "Comparison of " + std::to_string(runs_.size()) + " runs";
    v_.description = joined;
    v_.facts = {{"Report generated", v_.generated, ""}};
    Table& t = v_.runs_overview;
    t.caption = "The runs compared; every plot below has one legend entry per run.";
    t.header.push_back(text_cell(""));
    for (std::size_t i = 0; i < runs_.size(); ++i) t.header.push_back(run_cell(runs_[i].label, i));
    const auto row = [&](const std::string& label, auto&& value, std::string css = "") {
      std::vector<Cell> cells{text_cell(label, "key")};
      for (const RunData& r : runs_) cells.push_back(text_cell(value(r), css));
      t.rows.push_back(std::move(cells));
    };
    row("Case", [](const RunData& r) { return r.run.info.case_name; });
    row("Description", [](const RunData& r) { return r.run.info.case_description; });
    {
      std::vector<Cell> cells{text_cell("Status", "key")};
      for (const RunData& r : runs_) {
        std::string text = status_text(r.run.summary.status);
        if (!r.run.summary.message.empty()) text += ": " + r.run.summary.message;
        cells.push_back(text_cell(text, "status-" + status_css(r.run.summary.status)));
      }
      t.rows.push_back(std::move(cells));
    }
    row("Run started", [](const RunData& r) { return readable_utc(r.run.info.started_utc); });
    row("upanel", [this](const RunData& r) { return version_text(r); });
    row("Machine",
        [](const RunData& r) { return r.run.info.machine + ", " + std::to_string(r.run.info.threads) + " thread(s)"; });
    row("Wall time", [](const RunData& r) { return format_duration(r.run.summary.wall_seconds); });
    row("Time steps", [this](const RunData& r) { return steps_text(r); });
    row("Body panels", [](const RunData& r) { return std::to_string(r.run.summary.body_panels); });
    row("Wake panels (last step)", [](const RunData& r) { return std::to_string(r.run.summary.wake_panels); });
    row(
        "Run directory", [](const RunData& r) { return r.directory; }, "mono");
    toc("runs", "Runs");
  }

  std::string version_text(const RunData& r) const {
    std::string v = r.run.info.upanel_version.empty() ? "unknown" : r.run.info.upanel_version;
    if (!r.run.info.git_revision.empty()) v += " (git " + r.run.info.git_revision + ")";
    return v;
  }

  std::string steps_text(const RunData& r) const {
    const std::vector<double>& t = r.run.loads.time;
    if (t.empty()) return "no steps written";
    if (t.size() == 1) return "steady solve (one step)";
    return std::to_string(r.run.summary.steps_completed) + " \u00d7 \u0394t = " + dt_text(r) +
           ", t = " + format_significant(t.front(), 6) + "\u2013" + time_text(t.back());
  }

  /// Body totals at the last step: the handful of numbers a reader looks for first.
  void key_results() {
    std::set<std::string, decltype(&coefficient_less)> coefs(&coefficient_less);
    bool trefftz = false, dimensional = false;
    for (const RunData& r : runs_) {
      for (const LoadColumn& c : load_columns(r))
        if (c.component.empty() &&
            (c.coef == "CL" || c.coef == "CD" || c.coef == "CM" || c.coef == "CT" || c.coef == "CQ"))
          coefs.insert(c.coef);
      for (const std::string& b : body_names(r)) {
        trefftz = trefftz || diagnostic(r, b + ".CDi_trefftz").has_value();
        dimensional = dimensional || dynamic_pressure(r, b) > 0.0;
      }
    }
    if (coefs.empty()) return;
    // The drag to quote leads: the Trefftz-plane induced drag, right after CL; the
    // pressure-integrated CD follows under its own name.
    std::vector<std::string> columns;
    for (const std::string& c : coefs) {
      if (c == "CD" && trefftz) columns.push_back("CDi");
      columns.push_back(c);
    }
    if (trefftz && std::find(columns.begin(), columns.end(), "CDi") == columns.end()) columns.push_back("CDi");
    const auto heading = [&](const std::string& c) {
      if (c == "CDi") return std::string("CDi (Trefftz)");
      if (c == "CD" && trefftz) return std::string("CD (pressure)");
      return c;
    };
    Table& t = v_.key_results;
    if (!single()) t.header.push_back(text_cell("Run"));
    t.header.push_back(text_cell("Body"));
    for (const std::string& c : columns) t.header.push_back(num_cell(heading(c)));
    // Dimensional loads: lift, induced drag and pitching moment in newtons, from q S and q S c.
    const bool lift = coefs.count("CL") > 0, moment = coefs.count("CM") > 0;
    if (dimensional) {
      if (lift) t.header.push_back(num_cell("L [N]"));
      if (trefftz) t.header.push_back(num_cell("Di [N]"));
      if (moment) t.header.push_back(num_cell("M [N\u00b7m]"));
    }
    for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
      const RunData& r = runs_[ri];
      const std::vector<LoadColumn> cols = load_columns(r);
      for (const std::string& b : body_names(r)) {
        const auto value = [&](const std::string& c) -> std::optional<double> {
          if (c == "CDi") return diagnostic(r, b + ".CDi_trefftz");
          for (const LoadColumn& lc : cols)
            if (lc.body == b && lc.component.empty() && lc.coef == c && !r.run.loads.rows.empty())
              return r.run.loads.rows.back()[lc.index];
          return std::nullopt;
        };
        std::vector<Cell> row;
        if (!single()) row.push_back(run_cell(r.label, ri));
        row.push_back(text_cell(b, "key"));
        for (const std::string& c : columns) {
          const std::optional<double> v = value(c);
          row.push_back(num_cell(v ? format_fixed(*v, kCoefficientDecimals + (c == "CDi" ? 1 : 0)) : "\u2013"));
        }
        if (dimensional) {
          const double q = dynamic_pressure(r, b);
          const double area = to_double(body_value(r, b, "reference_area"));
          const double chord = to_double(body_value(r, b, "reference_chord"));
          const auto force = [&](const std::string& c, double length) {
            const std::optional<double> v = value(c);
            return v && q > 0.0 && std::isfinite(area) && std::isfinite(length)
                       ? format_significant(*v * q * area * length, 4)
                       : std::string("\u2013");
          };
          if (lift) row.push_back(num_cell(force("CL", 1.0)));
          if (trefftz) row.push_back(num_cell(force("CDi", 1.0)));
          if (moment) row.push_back(num_cell(force("CM", chord)));
        }
        t.rows.push_back(std::move(row));
      }
    }
    t.caption = single() ? "Body totals, " + last_step_text(runs_[0]) + "." : "Body totals at each run's last step.";
    std::string note;
    if (trefftz)
      note =
          "Quote CDi (Trefftz): the induced drag from the circulation of the wake in the Trefftz plane, converged "
          "with few panels. CD (pressure) integrates the surface pressure; on coarse chordwise panelling it is "
          "inaccurate and can even be negative.";
    if (dimensional)
      note += std::string(note.empty() ? "" : " ") +
              "Dimensional loads use q = \u00bd\u03c1V\u00b2 with the body's density and reference velocity, S and "
              "c (Geometry table).";
    t.note = note;
  }

  /// q = rho V^2 / 2 of a body's reference values, 0 when the run does not give both.
  double dynamic_pressure(const RunData& r, const std::string& body) const {
    const double rho = to_double(body_value(r, body, "density"));
    const double v = to_double(body_value(r, body, "reference_velocity"));
    return std::isfinite(rho) && std::isfinite(v) && rho > 0.0 && v > 0.0 ? 0.5 * rho * v * v : 0.0;
  }

  void geometry() {
    struct Property {
      std::string key;
      std::string label;
    };
    const std::vector<Property> known{
        {"panels", "Panels"},
        {"components", "Components (panels)"},
        {"trailing_edge_segments", "Trailing-edge segments"},
        {"reference_area", "Reference area S [m\u00b2]"},
        {"reference_chord", "Reference chord c [m]"},
        {"reference_span", "Reference span b [m]"},
        {"reference_velocity", "Reference velocity V [m/s]"},
        {"density", "Density \u03c1 [kg/m\u00b3]"},
        {"surface_area", "Wetted area [m\u00b2]"},
        {"volume", "Volume [m\u00b3]"},
    };
    std::vector<std::string> keys;
    for (const Property& p : known) keys.push_back(p.key);
    // Runs of one geometry (a sweep over a flow parameter) share one set of columns.
    const bool shared = !single() && std::all_of(runs_.begin(), runs_.end(), [&](const RunData& r) {
      return r.run.info.bodies == runs_[0].run.info.bodies;
    });
    std::vector<std::pair<const RunData*, std::size_t>> columns;
    for (const RunData& r : runs_) {
      if (shared && &r != &runs_[0]) break;
      for (std::size_t b = 0; b < r.run.info.bodies.size(); ++b) {
        columns.emplace_back(&r, b);
        for (const auto& [k, value] : r.run.info.bodies[b])
          if (k != "name" && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
      }
    }
    if (columns.empty()) return;
    Table& t = v_.geometry;
    t.header.push_back(text_cell(""));
    for (const auto& [r, b] : columns) {
      std::string name;
      for (const auto& [k, value] : r->run.info.bodies[b])
        if (k == "name") name = value;
      Cell c = num_cell(single() || shared ? name : r->label + ": " + name);
      if (!single() && !shared) c.swatch = palette(static_cast<std::size_t>(r - runs_.data()));
      t.header.push_back(std::move(c));
    }
    for (const std::string& key : keys) {
      std::string label = key;
      for (const Property& p : known)
        if (p.key == key) label = p.label;
      std::vector<Cell> row{text_cell(label, "key")};
      bool any = false;
      for (const auto& [r, b] : columns) {
        std::string value = "\u2013";
        for (const auto& [k, text] : r->run.info.bodies[b])
          if (k == key) {
            value = text;
            any = true;
          }
        row.push_back(num_cell(value));
      }
      if (any) t.rows.push_back(std::move(row));
    }
    t.caption = "Bodies, their panelling and the reference values the coefficients are made dimensionless with" +
                std::string(shared ? ", the same in every run." : ".");
    toc("geometry", "Geometry");
  }

  // --- loads ---------------------------------------------------------------------------

  void loads() {
    loads_table();
    if (std::all_of(runs_.begin(), runs_.end(), [](const RunData& r) { return r.run.loads.time.empty(); })) {
      v_.loads_note = "No loads were written before the run stopped.";
      toc("loads", "Loads");
      return;
    }
    if (v_.steady) {
      v_.loads_note =
          "A steady solve has one loads row: the table lists every coefficient; there are no time histories.";
      toc("loads", "Loads");
      return;
    }
    // Bodies in order of first appearance over the runs.
    std::vector<std::string> bodies;
    for (const RunData& r : runs_)
      for (const LoadColumn& c : load_columns(r))
        if (std::find(bodies.begin(), bodies.end(), c.body) == bodies.end()) bodies.push_back(c.body);
    // Time span of the unsteady runs, over which steady ones are drawn as levels.
    std::optional<std::pair<double, double>> span;
    for (const RunData& r : runs_)
      if (r.run.loads.time.size() > 1)
        span = span ? std::make_pair(std::min(span->first, r.run.loads.time.front()),
                                     std::max(span->second, r.run.loads.time.back()))
                    : std::make_pair(r.run.loads.time.front(), r.run.loads.time.back());
    for (const std::string& body : bodies) {
      PlotGroup g;
      g.anchor = "loads-" + slug(body);
      g.title = body;
      std::set<std::string, decltype(&coefficient_less)> coefs(&coefficient_less);
      bool components = false;
      double body_scale = 0.0;
      for (const RunData& r : runs_)
        for (const LoadColumn& c : load_columns(r))
          if (c.body == body) {
            coefs.insert(c.coef);
            components = components || !c.component.empty();
            body_scale = std::max(body_scale, max_abs(column_values(r.run.loads, c.index)));
          }
      for (const std::string& coef : coefs) {
        std::vector<Series> series;
        for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
          const RunData& r = runs_[ri];
          std::size_t component_index = 0;
          for (const LoadColumn& c : load_columns(r)) {
            if (c.body != body || c.coef != coef) continue;
            if (!single() && !c.component.empty()) continue;  // comparisons overlay body totals
            Series s;
            s.x = r.run.loads.time;
            s.y = column_values(r.run.loads, c.index);
            s.column = (single() ? "" : r.label + ": ") + r.run.loads.names[c.index];
            if (single()) {
              s.label = c.component.empty() ? body + " (total)" : c.component;
              s.colour = c.component.empty() ? palette(0) : palette(++component_index);
              s.width = c.component.empty() ? 2.0 : 1.25;
              s.dashed = !c.component.empty();
              if (!components) s.label = body;
            } else {
              s.label = r.label;
              s.colour = palette(ri);
              if (s.x.size() == 1 && span) {
                // A steady run among unsteady ones: its value is the level they tend to.
                s.label += " (steady)";
                s.x = {span->first, span->second};
                s.y = {s.y[0], s.y[0]};
                s.dashed = true;
              }
            }
            series.push_back(std::move(s));
          }
        }
        const double zero_below = roundoff_threshold(body_scale);
        double m = 0.0;
        bool all_zero = !series.empty();
        std::vector<std::string> zero;
        for (const Series& s : series) {
          m = std::max(m, max_abs(s.y));
          zero.push_back(is_roundoff(s.y, zero_below) ? roundoff_text(coef, zero_below) : "");
          all_zero = all_zero && !zero.back().empty();
        }
        std::optional<std::pair<double, double>> range;
        std::string note;
        if (all_zero) {
          // Autoscaling would blow the noise up to the full height: a fixed axis instead.
          const double half = std::max(1e-3, 0.01 * body_scale);
          range = std::make_pair(-half, half);
          note = "Largest |" + coef + "| over the run: " + format_significant(m, 2) + ".";
        }
        const std::string meaning = coefficient_meaning(coef);
        Plot p = time_axis(book_.add(coef + (meaning.empty() ? "" : " \u2014 " + meaning), "time [s]",
                                     coef + " [\u2013]", series,
                                     (single() ? runs_[0].label + "_" : std::string("comparison_")) + body + "_" + coef,
                                     "loads", range, note, zero));
        (range ? g.minor_plots : g.plots).push_back(std::move(p));
      }
      if (components && single())
        g.note = "Solid line: the whole body; dashed: its components.";
      else if (components)
        g.note = "Body totals; the components are in each run's loads.csv.";
      v_.load_groups.push_back(std::move(g));
    }
    v_.loads_note =
        "Coefficients of every body against time, with the body's reference values (Geometry). Drag to zoom "
        "(all plots follow), double-click to reset, tick a legend entry to hide or show a series.";
    toc("loads", "Loads");
  }

  /// Time axes start at t = 0 when the run does (an impulsive start's first row is at t = dt).
  Plot time_range(Plot p) {
    double t0 = INFINITY, t1 = -INFINITY;
    for (const RunData& r : runs_)
      if (!r.run.loads.time.empty()) {
        t0 = std::min(t0, r.run.loads.time.front());
        t1 = std::max(t1, r.run.loads.time.back());
      }
    if (std::isfinite(t0) && t1 > 0.0 && t0 >= 0.0 && t0 <= kStartFraction * t1) book_.set_x_range(p.id, 0.0, t1);
    return p;
  }

  /// time_range, and a load's start transient (an impulsive start's spike) left out of the
  /// default y range.
  Plot time_axis(Plot p) {
    p = time_range(std::move(p));
    double start_end = -INFINITY;  // the longest start transient of the runs
    for (const RunData& r : runs_)
      if (const std::size_t k = start_transient_rows(r.run.loads.time.size()); k > 0)
        start_end = std::max(start_end, r.run.loads.time[k - 1]);
    book_.exclude_start(p, start_end, "t", " s");
    return p;
  }

  void loads_table() {
    std::set<std::string, decltype(&coefficient_less)> coefs(&coefficient_less);
    for (const RunData& r : runs_)
      for (const LoadColumn& c : load_columns(r)) coefs.insert(c.coef);
    if (coefs.empty()) return;
    Table& t = v_.loads_table;
    std::vector<std::string> csv_header;
    if (!single()) {
      t.header.push_back(text_cell("Run"));
      csv_header.push_back("run");
    }
    t.header.push_back(text_cell("Body / component"));
    csv_header.push_back("body");
    csv_header.push_back("component");
    csv_header.push_back("time");
    for (const std::string& c : coefs) {
      t.header.push_back(num_cell(c));
      csv_header.push_back(c);
    }
    std::vector<std::vector<std::string>> csv_rows;
    for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
      const RunData& r = runs_[ri];
      if (r.run.loads.rows.empty()) continue;
      const std::vector<double>& last = r.run.loads.rows.back();
      std::vector<std::pair<std::string, std::string>> owners;  // (body, component)
      const std::vector<LoadColumn> cols = load_columns(r);
      for (const LoadColumn& c : cols)
        if (std::find(owners.begin(), owners.end(), std::make_pair(c.body, c.component)) == owners.end())
          owners.emplace_back(c.body, c.component);
      for (const auto& [body, component] : owners) {
        std::vector<Cell> row;
        std::vector<std::string> csv{};
        if (!single()) {
          row.push_back(run_cell(r.label, ri));
          csv.push_back(r.label);
        }
        row.push_back(component.empty() ? text_cell(body, "key") : text_cell("\u2003" + component, "sub"));
        csv.push_back(body);
        csv.push_back(component);
        csv.push_back(format_number(r.run.loads.time.back()));
        for (const std::string& coef : coefs) {
          std::string text = "\u2013", raw;
          for (const LoadColumn& c : cols)
            if (c.body == body && c.component == component && c.coef == coef) {
              text = format_fixed(last[c.index], kCoefficientDecimals);
              raw = format_number(last[c.index]);
            }
          row.push_back(num_cell(text, component.empty() ? "" : "sub"));
          csv.push_back(raw);
        }
        t.rows.push_back(std::move(row));
        csv_rows.push_back(std::move(csv));
      }
    }
    t.caption = single() ? "Every load coefficient, " + last_step_text(runs_[0]) + "."
                         : "Every load coefficient at each run's last step.";
    t.note =
        "Wind axes: CL lift, CD drag, CY side force; moments Croll (about x, per b/2), CM (pitch, per c), Cn "
        "(yaw, per b) about the moment point; CFx, CFy, CFz body-axis forces. Dimensionless; reference values "
        "in the Geometry table.";
    t.download_file = (single() ? file_slug(runs_[0].label) : std::string("comparison")) + "_loads_last_step.csv";
    t.download_id = book_.add_download(t.download_file, table_csv(csv_header, csv_rows));
  }

  // --- free flight -------------------------------------------------------------------------

  /// The rows of one free body of one run (flight.csv), in the file's order.
  struct FlightLine {
    std::size_t run = 0;
    std::string body;
    std::size_t index_in_run = 0;  ///< 0 for the run's first free body
    std::vector<const snapshot::FlightRow*> rows;
  };

  std::vector<FlightLine> flight_lines() const {
    std::vector<FlightLine> lines;
    for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
      const std::size_t first = lines.size();
      for (const snapshot::FlightRow& row : runs_[ri].flight) {
        auto it = std::find_if(lines.begin() + static_cast<std::ptrdiff_t>(first), lines.end(),
                               [&](const FlightLine& l) { return l.body == row.body; });
        if (it == lines.end()) {
          lines.push_back({ri, row.body, lines.size() - first, {}});
          it = lines.end() - 1;
        }
        it->rows.push_back(&row);
      }
    }
    return lines;
  }

  /// One quantity of the Flight section: a plot (one line per free body and run) and a row of
  /// each free body's table.
  struct FlightQuantity {
    std::string key;          ///< CSV column suffix: "roll_deg", "p_deg_s", "z-z0"
    std::string title;        ///< plot title with its sign convention
    std::string y_label;      ///< with its unit
    std::string name;         ///< in the notes of constant quantities: "pitch θ"
    std::string unit;         ///< of those notes: "°", " m"
    std::string symbol;       ///< of the table's "largest |φ|"
    std::string table_name;   ///< the table's row: "roll φ [deg]"
    int decimals = 2;         ///< of the table
    double zero_below = 0;    ///< a line below this in magnitude throughout is zero (0 = none)
    std::string file_column;  ///< the flight.csv column drawn (for references): factor times it,
    double factor = 1.0;      ///< less its first row's value when relative
    bool relative = false;
    bool plotted = true;  ///< false: the table only
    std::function<double(const snapshot::FlightRow&, const snapshot::FlightRow& first)> value;
  };

  static const std::vector<FlightQuantity>& flight_quantities() {
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    using Row = snapshot::FlightRow;
    static const std::vector<FlightQuantity> q{
        {"roll_deg", "Roll angle \u03c6 (positive: right wing up)", "\u03c6 [deg]", "roll \u03c6", "\u00b0", "\u03c6",
         "roll \u03c6 [deg]", 2, 0.0, "roll_deg", 1.0, false, true,
         [](const Row& r, const Row&) { return r.euler_deg(0); }},
        {"pitch_deg", "Pitch angle \u03b8 (positive: nose up)", "\u03b8 [deg]", "pitch \u03b8", "\u00b0", "\u03b8",
         "pitch \u03b8 [deg]", 2, 0.0, "pitch_deg", 1.0, false, true,
         [](const Row& r, const Row&) { return r.euler_deg(1); }},
        {"yaw_deg", "Yaw angle \u03c8 (positive: nose to the left)", "\u03c8 [deg]", "yaw \u03c8", "\u00b0", "\u03c8",
         "yaw \u03c8 [deg]", 2, 0.0, "yaw_deg", 1.0, false, true,
         [](const Row& r, const Row&) { return r.euler_deg(2); }},
        {"z-z0", "Altitude change of the CG, z \u2212 z\u2080 (positive: climbing)", "z \u2212 z\u2080 [m]",
         "altitude change z \u2212 z\u2080", " m", "", "altitude z of the CG [m]", 3, 0.0, "z", 1.0, true, true,
         [](const Row& r, const Row& f) { return r.position(2) - f.position(2); }},
        {"y-y0", "Lateral deviation of the CG, y \u2212 y\u2080 (positive: to the right)", "y \u2212 y\u2080 [m]",
         "lateral deviation y \u2212 y\u2080", " m", "y \u2212 y\u2080", "lateral deviation y \u2212 y\u2080 [m]", 3,
         0.0, "y", 1.0, true, true, [](const Row& r, const Row& f) { return r.position(1) - f.position(1); }},
        {"speed", "", "", "speed |v|", " m/s", "|v|", "speed |v| of the CG [m/s]", 3, 0.0, "", 1.0, false, false,
         [](const Row& r, const Row&) { return r.velocity.norm(); }},
        {"p_deg_s", "Roll rate p (positive: right wing rising)", "p [deg/s]", "roll rate p", " deg/s", "p",
         "roll rate p [deg/s]", 2, 0.0, "p", kDeg, false, true,
         [](const Row& r, const Row&) { return kDeg * r.rates(0); }},
        {"q_deg_s", "Pitch rate q (positive: nose rising)", "q [deg/s]", "pitch rate q", " deg/s", "q",
         "pitch rate q [deg/s]", 2, 0.0, "q", kDeg, false, true,
         [](const Row& r, const Row&) { return kDeg * r.rates(1); }},
        {"r_deg_s", "Yaw rate r (positive: nose turning left)", "r [deg/s]", "yaw rate r", " deg/s", "r",
         "yaw rate r [deg/s]", 2, 0.0, "r", kDeg, false, true,
         [](const Row& r, const Row&) { return kDeg * r.rates(2); }},
        {"nz", "Normal load factor nz (body z; +1 in level flight)", "n [\u2013]", "load factor nz", "", "nz",
         "load factor nz [\u2013]", 3, kLoadFactorZero, "nz", 1.0, false, true,
         [](const Row& r, const Row&) { return r.load_factor(2); }},
    };
    return q;
  }

  /// A validation reference drawn over a plot in the plot's own units: the inverse of the curve's
  /// x and y scale and offset, then `factor` times (y - `offset`); thin, dashed, reference colour.
  static Series reference_overlay(const snapshot::ReferenceCurve& c, double factor, double offset) {
    Series ref;
    ref.label = c.reference_label;
    ref.colour = kReferenceColour;
    ref.width = 1.5;
    ref.dashed = true;
    ref.column = "reference: " + c.reference_label;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      ref.x.push_back((c.x[i] - c.x_offset) / c.x_scale);
      ref.y.push_back(factor * ((c.y[i] - c.y_offset) / c.y_scale - offset));
    }
    return ref;
  }

  /// The flight.csv references of the runs' validation, drawn on the plot of `column` of free
  /// body `body` in its units (`factor` times the column, less its first row's value when
  /// `relative`): the inverse of the curve's scale and offset, dashed in the reference colour.
  std::vector<Series> flight_overlays(const std::vector<FlightLine>& lines, const std::string& column, double factor,
                                      bool relative) const {
    std::vector<Series> out;
    for (const RunData& r : runs_) {
      if (!r.validation) continue;
      for (const snapshot::ReferenceCurve& c : r.validation->curves) {
        const std::optional<FlightName> n = parse_flight_name(c.against);
        if (!n || n->column != column || c.x_scale == 0.0 || c.y_scale == 0.0) continue;
        const auto line = std::find_if(lines.begin(), lines.end(), [&](const FlightLine& l) {
          return l.body == n->body && &runs_[l.run] == &r && !l.rows.empty();
        });
        if (line == lines.end()) continue;
        if (std::any_of(out.begin(), out.end(), [&](const Series& q) { return q.label == c.reference_label; }))
          continue;
        const double offset = relative ? flight_value(*line->rows.front(), column).value_or(0.0) : 0.0;
        Series ref = reference_overlay(c, factor, offset);
        out.push_back(std::move(ref));
      }
    }
    return out;
  }

  /// Whether `values` stay at one level: within kFlightConstant of it (relative to max(1,
  /// |level|)), or all below `zero_below` in magnitude (then the level is 0). Sets `level`.
  static bool flat(const std::vector<double>& values, double zero_below, double& level) {
    if (values.empty()) return false;
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    if (zero_below > 0.0 && std::abs(*lo) < zero_below && std::abs(*hi) < zero_below) {
      level = 0.0;
      return true;
    }
    level = *lo;
    return *hi - *lo <= kFlightConstant * std::max({1.0, std::abs(*lo), std::abs(*hi)});
  }

  /// "pitch θ = 0°", "load factor nz = 0 (|nz| < 1e-6)" for a quantity that stays at `level`.
  static std::string constant_text(const std::string& name, const std::string& unit, double level, double zero_below) {
    if (zero_below > 0.0 && level == 0.0)
      return name + " = 0 (|" + name.substr(name.rfind(' ') + 1) + "| < " + format_significant(zero_below, 2) + ")";
    return name + " = " + format_significant(std::abs(level) < kFlightConstant ? 0.0 : level, 4) + unit;
  }

  /// The free bodies' motion (flight.csv): per run and free body a table of the state at the
  /// first and last rows and the extremes, then attitude, position, rates and load factor
  /// against time, one line per free body and run. A quantity that no line changes (a held
  /// degree of freedom) is named in a note instead of plotted.
  void flight() {
    const std::vector<FlightLine> lines = flight_lines();
    if (lines.empty()) return;
    // A comparison of one free body (of one name) per run labels its lines by run alone.
    const bool one_per_run = std::all_of(lines.begin(), lines.end(), [&](const FlightLine& l) {
      return l.index_in_run == 0 && l.body == lines.front().body;
    });
    const auto label = [&](const FlightLine& l) {
      if (single()) return l.body;
      return one_per_run ? runs_[l.run].label : runs_[l.run].label + ": " + l.body;
    };
    const auto colour = [&](const FlightLine& l) { return palette(single() ? l.index_in_run : l.run); };
    const auto prefix = [&](const FlightLine& l) { return single() ? std::string() : runs_[l.run].label + ": "; };
    const std::string stem = single() ? runs_[0].label : std::string("comparison");
    const bool one_line = lines.size() == 1;

    std::vector<std::string> constant;
    for (const FlightQuantity& q : flight_quantities()) {
      if (!q.plotted) continue;
      std::vector<Series> series;
      bool changes = false;
      std::optional<double> level;
      for (const FlightLine& l : lines) {
        Series s;
        s.label = label(l);
        s.colour = colour(l);
        s.width = 2.0;
        s.dashed = !single() && l.index_in_run > 0;
        s.column = prefix(l) + l.body + "." + q.key;
        for (const snapshot::FlightRow* row : l.rows) {
          s.x.push_back(row->time);
          s.y.push_back(q.value(*row, *l.rows.front()));
        }
        double own = 0.0;
        const bool line_flat = flat(s.y, q.zero_below, own);
        if (!line_flat || (level && std::abs(*level - own) > kFlightConstant * std::max(1.0, std::abs(own))))
          changes = true;
        level = own;
        series.push_back(std::move(s));
      }
      if (!changes) {
        constant.push_back(constant_text(q.name, q.unit, *level, q.zero_below));
        continue;
      }
      std::string note;
      if (q.key == "nz" && single()) {
        // nx and ny, hidden until ticked: the body-axis components of the same force.
        for (Series& s : series) s.label = (lines.size() > 1 ? s.label + " " : std::string()) + "nz";
        for (const auto& [k, name] : {std::pair{0, "nx"}, std::pair{1, "ny"}})
          for (const FlightLine& l : lines) {
            Series s{(lines.size() > 1 ? l.body + " " : std::string()) + name,
                     {},
                     {},
                     palette(l.index_in_run + 1 + static_cast<std::size_t>(k)),
                     1.25,
                     true,
                     false,
                     l.body + "." + name};
            for (const snapshot::FlightRow* row : l.rows) {
              s.x.push_back(row->time);
              s.y.push_back(row->load_factor(k));
            }
            series.push_back(std::move(s));
          }
        note = "Tick nx (along body x, aft) or ny (along body y, to the right) to show them.";
      }
      for (Series& ref : flight_overlays(lines, q.file_column, q.factor, q.relative)) series.push_back(std::move(ref));
      Plot p =
          book_.add(q.title, "time [s]", q.y_label, series, stem + "_flight_" + q.key, "flight", std::nullopt, note);
      // The load factor is a load: an impulsive start's spike leaves its default range; the
      // state is continuous.
      v_.flight_plots.push_back(q.key == "nz" ? time_axis(std::move(p)) : time_range(std::move(p)));
    }

    for (const FlightLine& l : lines) v_.flight_tables.push_back(flight_table(l, label(l), one_line));
    if (!constant.empty() && !one_line)
      v_.flight_constant_note = "Constant throughout for every free body, so not plotted: " + joined(constant) + ".";
    v_.flight_note =
        "The free bodies (motion.free) as their loads moved them, from flight.csv: one line per free body" +
        std::string(single() ? "" : " and run") +
        ", against time. Axes x aft, y to the right (starboard), z up, for the world and the body; the Euler angles "
        "\u03c6, \u03b8, \u03c8 of R = Rz(\u03c8) Ry(\u03b8) Rx(\u03c6) and the body rates p, q, r are right-handed "
        "about them, so positive roll raises the right wing (the opposite of the usual bank angle, with x forward), "
        "positive pitch raises the nose and positive yaw turns it to the left. Position of the CG in the world; "
        "load factor n = (aerodynamic + thrust force) / weight in body axes, nz = +1 in level flight.";
    toc("flight", "Flight");
  }

  /// "a", "a and b", "a, b and c".
  static std::string joined(const std::vector<std::string>& items) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i)
      out += (i == 0 ? "" : (i + 1 == items.size() ? " and " : ", ")) + items[i];
    return out;
  }

  /// A free body's state at its first and last rows and its extremes, with when they occur; a
  /// quantity that stays constant is named in the note instead (`all`: and the plots leave
  /// it out too, said there when this is the section's only table).
  Table flight_table(const FlightLine& l, const std::string& label, bool all) const {
    const snapshot::FlightRow& first = *l.rows.front();
    const snapshot::FlightRow& last = *l.rows.back();
    Table t;
    Cell head = text_cell(single() ? "" : label);
    if (!single()) head.swatch = palette(l.run);
    t.header = {head,
                num_cell("Start, t = " + time_text(first.time)),
                num_cell("End, t = " + time_text(last.time)),
                text_cell("Extreme"),
                num_cell("Value"),
                num_cell("At t")};
    // The rows whose loads drive the motion: an impulsive start's first row carries the
    // impulse that starts the flow, not a load factor the body feels.
    std::vector<const snapshot::FlightRow*> coupled;
    for (const snapshot::FlightRow* r : l.rows)
      if (r->coupled) coupled.push_back(r);
    std::vector<std::string> constant;
    const auto larger_abs = [](double a, double b) { return std::abs(a) > std::abs(b); };
    const auto less = [](double a, double b) { return a < b; };
    for (const FlightQuantity& q : flight_quantities()) {
      const bool load = q.key == "nz";
      const std::vector<const snapshot::FlightRow*>& over = load ? coupled : l.rows;
      const auto value = [&](const snapshot::FlightRow& r) {
        // The table gives the altitude itself and how much of it was lost.
        return q.key == "z-z0" ? first.position(2) - r.position(2) : q.value(r, first);
      };
      std::vector<double> values;
      for (const snapshot::FlightRow* r : over) values.push_back(value(*r));
      if (values.empty()) continue;  // no coupled row: nz of an impulsive start's first step only
      double level = 0.0;
      if (flat(values, q.zero_below, level)) {
        constant.push_back(constant_text(q.name, q.unit, level, q.zero_below));
        continue;
      }
      const auto extreme = [&](auto&& better) {
        const snapshot::FlightRow* at = nullptr;
        for (const snapshot::FlightRow* r : over)
          if (at == nullptr || better(value(*r), value(*at))) at = r;
        return at;
      };
      const auto add = [&](const std::string& name, const std::string& start, const std::string& end,
                           const std::string& what, const snapshot::FlightRow* at) {
        t.rows.push_back({text_cell(name, "key"), num_cell(start), num_cell(end), text_cell(what),
                          num_cell(format_fixed(value(*at), q.decimals)), num_cell(time_text(at->time))});
      };
      const std::string& name = q.table_name;
      if (q.key == "z-z0") {
        add(name, format_fixed(first.position(2), q.decimals), format_fixed(last.position(2), q.decimals),
            "largest loss z\u2080 \u2212 z", extreme([](double a, double b) { return a > b; }));
      } else if (load) {
        add(name, format_fixed(value(*over.front()), q.decimals), format_fixed(value(*over.back()), q.decimals),
            "lowest", extreme(less));
        add("", "", "", "highest", extreme([](double a, double b) { return a > b; }));
      } else if (q.key == "speed") {
        add(name, format_fixed(value(first), q.decimals), format_fixed(value(last), q.decimals), "lowest",
            extreme(less));
      } else {
        add(name, format_fixed(value(first), q.decimals), format_fixed(value(last), q.decimals),
            "largest |" + q.symbol + "|", extreme(larger_abs));
      }
    }
    t.caption = single() ? label + ": start, end and extremes over the run (flight.csv)."
                         : "Start, end and extremes over the run (flight.csv).";
    if (!constant.empty())
      t.note = "Constant throughout, so " + std::string(all ? "neither tabulated nor plotted" : "not tabulated") +
               ": " + joined(constant) + ".";
    if (coupled.size() < l.rows.size())
      t.note += std::string(t.note.empty() ? "" : " ") +
                "nz leaves out the first step of the impulsive start (coupled = 0 in flight.csv): its pressures carry "
                "the impulse that starts the flow.";
    return t;
  }

  // --- section loads and probes ----------------------------------------------------------

  void sections() {
    std::vector<std::string> bodies;
    for (const RunData& r : runs_)
      for (const snapshot::SectionRow& s : r.sections)
        if (std::find(bodies.begin(), bodies.end(), s.body) == bodies.end()) bodies.push_back(s.body);
    if (bodies.empty()) return;
    for (const std::string& body : bodies) {
      // One line per component (a wing and its tail, each blade of a rotor), against the
      // station in the component's own frame: r/R for a rotor's blades, the span [m] otherwise.
      std::vector<std::string> components;
      bool rotor = false;
      for (const RunData& r : runs_) {
        for (const snapshot::SectionRow& s : r.sections)
          if (s.body == body && std::find(components.begin(), components.end(), s.component) == components.end())
            components.push_back(s.component);
        for (const LoadColumn& c : load_columns(r))
          if (c.body == body && c.component.empty() && c.coef == "CT") rotor = true;
      }
      const bool several = components.size() > 1;
      auto station = [rotor](const snapshot::SectionRow& s) { return rotor ? s.eta : s.span; };
      auto name_of = [](const std::string& component) { return component.empty() ? std::string("Cl") : component; };
      // Cl along the span at a few steps (single run, one component) or at the last step of
      // each run and component.
      std::vector<Series> cl_series, load_series;
      for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
        const RunData& r = runs_[ri];
        std::vector<int> steps;
        for (const snapshot::SectionRow& s : r.sections)
          if (s.body == body && (steps.empty() || steps.back() != s.step)) steps.push_back(s.step);
        std::sort(steps.begin(), steps.end());
        steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
        if (steps.empty()) continue;
        std::vector<int> chosen{steps.back()};
        const bool history = single() && !several && steps.size() > 1;
        if (history) {
          chosen.clear();
          const int n = std::min<int>(kSectionTimes, static_cast<int>(steps.size()));
          for (int i = 0; i < n; ++i) {
            const std::size_t k =
                static_cast<std::size_t>(std::lround(static_cast<double>(i + 1) * (steps.size() - 1) / n));
            if (chosen.empty() || chosen.back() != steps[k]) chosen.push_back(steps[k]);
          }
        }
        const double c_ref = [&] {
          const double c = to_double(body_value(r, body, "reference_chord"));
          return std::isfinite(c) && c > 0 ? c : 1.0;
        }();
        for (std::size_t ki = 0; ki < components.size(); ++ki) {
          const std::string& component = components[ki];
          // Colour: by time (one component's history), by component (single run) or by run.
          const std::size_t colour_index = single() ? ki : ri;
          const std::string run_prefix = single() ? "" : r.label + ": ";
          const std::string part = several ? component + " " : "";
          for (std::size_t ci = 0; ci < chosen.size(); ++ci) {
            std::vector<const snapshot::SectionRow*> rows;
            for (const snapshot::SectionRow& s : r.sections)
              if (s.body == body && s.component == component && s.step == chosen[ci]) rows.push_back(&s);
            if (rows.empty()) continue;
            std::sort(rows.begin(), rows.end(), [&](const snapshot::SectionRow* a, const snapshot::SectionRow* b) {
              return station(*a) < station(*b);
            });
            const std::string at = history ? " at t = " + time_text(rows.front()->time) : "";
            Series cl;
            cl.label = history    ? "t = " + time_text(rows.front()->time)
                       : single() ? name_of(component)
                                  : r.label + (several ? " " + component : "");
            cl.colour = history ? time_ramp(ci, chosen.size()) : palette(colour_index);
            cl.width = ci + 1 == chosen.size() ? 2.0 : 1.25;
            cl.dashed = !single() && several && ki > 0;
            cl.column = run_prefix + body + (component.empty() ? "" : "." + component) + ".Cl" + at;
            for (const snapshot::SectionRow* s : rows) {
              cl.x.push_back(station(*s));
              cl.y.push_back(s->cl);
            }
            cl_series.push_back(std::move(cl));
            if (ci + 1 != chosen.size()) continue;
            const std::string prefix = (single() ? "" : r.label + " ") + part;
            const std::string column = run_prefix + body + (component.empty() ? "" : "." + component);
            Series load{single() ? part + "c\u00b7Cl/c_ref" : r.label + (several ? " " + component : ""),
                        {},
                        {},
                        palette(several && single() ? 4 * ki : colour_index),
                        2.0,
                        !single() && several && ki > 0,
                        true,
                        ""};
            Series cd{prefix + "Cd", {}, {}, palette(single() ? 4 * ki + 1 : ri), 1.25, true, single() && !several, ""};
            Series cm{prefix + "Cm", {}, {}, palette(single() ? 4 * ki + 2 : ri), 1.25, true, single() && !several, ""};
            Series chord{prefix + "chord [m]", {}, {}, palette(single() ? 4 * ki + 3 : ri), 1.0, true, false, ""};
            load.column = column + ".c*Cl/c_ref";
            cd.column = column + ".Cd";
            cm.column = column + ".Cm";
            chord.column = column + ".chord [m]";
            for (const snapshot::SectionRow* s : rows) {
              for (Series* x : {&load, &cd, &cm, &chord}) x->x.push_back(station(*s));
              load.y.push_back(s->chord * s->cl / c_ref);
              cd.y.push_back(s->cd);
              cm.y.push_back(s->cm);
              chord.y.push_back(s->chord);
            }
            load_series.push_back(std::move(load));
            if (single())  // comparisons overlay the spanwise load only; every column is in the runs' sections.csv
              for (Series* x : {&cd, &cm, &chord}) load_series.push_back(std::move(*x));
          }
        }
      }
      const std::string stem = (single() ? runs_[0].label : std::string("comparison")) + "_" + body;
      const std::string when = single() ? last_step_text(runs_[0]) : "each run's last step";
      const std::string x_label = rotor ? "r/R [\u2013]" : "span station [m]";
      const std::string per = several ? (rotor ? ", one line per blade" : ", one line per component") : "";
      std::string cl_note =
          single() && cl_series.size() > 1 && !several ? "Earlier times light, the last step dark." : "";
      v_.section_plots.push_back(book_.add(body + ": section lift coefficient Cl along the span" + per, x_label,
                                           "Cl [\u2013]", cl_series, stem + "_section_Cl", "sections-" + slug(body),
                                           std::nullopt, cl_note));
      v_.section_plots.push_back(book_.add(body + ": spanwise loading, " + when + per, x_label,
                                           single() ? "[\u2013]" : "c\u00b7Cl/c_ref [\u2013]", load_series,
                                           stem + "_section_loads", "sections-" + slug(body), std::nullopt,
                                           single() ? "Tick Cd, Cm or the chord to show them." : ""));
    }
    v_.sections_note =
        "Strip loads along the span, each on its local chord, against the station in each component's own frame "
        "(a wing's y from its plane of symmetry, a rotor blade's r/R), one line per component; c\u00b7Cl/c_ref is "
        "the spanwise lift distribution (elliptic loading is the induced-drag optimum).";
    toc("sections", "Section loads");
  }

  /// Cp(x/c) of the strips at the chosen span stations (chordwise.csv): one plot per body,
  /// component and step written (a single run), upper surface solid and lower dashed, -Cp up
  /// (suction up, as aerodynamicists plot it); a comparison overlays each run's last step.
  void chordwise() {
    struct Key {
      std::string body, component;
      int step;
      double time;
    };
    std::vector<Key> keys;
    for (const RunData& r : runs_) {
      int last = -1;
      for (const snapshot::ChordwiseRow& c : r.chordwise) last = std::max(last, c.step);
      for (const snapshot::ChordwiseRow& c : r.chordwise) {
        if (!single() && c.step != last) continue;
        const int step = single() ? c.step : -1;
        if (std::none_of(keys.begin(), keys.end(), [&](const Key& k) {
              return k.body == c.body && k.component == c.component && k.step == step;
            }))
          keys.push_back({c.body, c.component, step, c.time});
      }
    }
    if (keys.empty()) return;
    std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.step < b.step; });
    std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.body < b.body; });
    const std::size_t shown = std::min(keys.size(), kChordwisePlots);
    for (std::size_t ki = 0; ki < shown; ++ki) {
      const Key& key = keys[ki];
      std::vector<Series> series;
      for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
        const RunData& r = runs_[ri];
        int last = -1;
        for (const snapshot::ChordwiseRow& c : r.chordwise) last = std::max(last, c.step);
        const int step = single() ? key.step : last;
        std::vector<double> stations;
        for (const snapshot::ChordwiseRow& c : r.chordwise)
          if (c.body == key.body && c.component == key.component && c.step == step &&
              std::find(stations.begin(), stations.end(), c.station) == stations.end())
            stations.push_back(c.station);
        for (std::size_t si = 0; si < stations.size(); ++si)
          for (const char* side : {"upper", "lower"}) {
            std::vector<const snapshot::ChordwiseRow*> rows;
            double eta = 0.0;
            for (const snapshot::ChordwiseRow& c : r.chordwise)
              if (c.body == key.body && c.component == key.component && c.step == step && c.station == stations[si] &&
                  c.side == side) {
                rows.push_back(&c);
                eta = c.eta;
              }
            if (rows.empty()) continue;
            std::sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->x_c < b->x_c; });
            const bool upper = std::string(side) == "upper";
            Series s;
            s.label = (single() ? "" : r.label + " ") + "\u03b7 = " + format_significant(std::abs(eta), 3) + " " + side;
            s.colour = palette(single() ? si : ri);
            s.dashed = !upper;
            s.width = upper ? 1.75 : 1.25;
            s.column = (single() ? "" : r.label + ": ") + key.body + "." + key.component +
                       ".eta=" + format_significant(eta, 6) + "." + side + ".-Cp";
            for (const snapshot::ChordwiseRow* c : rows) {
              s.x.push_back(c->x_c);
              s.y.push_back(-c->cp);
            }
            series.push_back(std::move(s));
          }
      }
      // Reference data of a station of this plot, as a validation entry names it.
      for (const RunData& r : runs_) {
        if (!r.validation) continue;
        for (const snapshot::ReferenceCurve& c : r.validation->curves) {
          const std::optional<ChordwiseName> n = parse_chordwise_name(c.against);
          if (!n || std::none_of(r.chordwise.begin(), r.chordwise.end(), [&](const snapshot::ChordwiseRow& row) {
                return row.body == key.body && row.component == key.component &&
                       n->matches(row.body, row.component, row.station);
              }))
            continue;
          for (Series& ref : reference_overlays(c.against))
            if (std::none_of(series.begin(), series.end(), [&](const Series& q) { return q.label == ref.label; }))
              series.push_back(std::move(ref));
        }
      }
      const std::string when = !single()                             ? "each run's last step"
                               : runs_[0].run.loads.time.size() <= 1 ? "steady solve"
                                                                     : "t = " + time_text(key.time);
      const std::string name =
          key.body + (key.component.empty() || key.component == key.body ? "" : " " + key.component);
      v_.chordwise_plots.push_back(
          book_.add(name + ": chordwise pressure, " + when, "x/c [\u2013]", "\u2212Cp [\u2013]", series,
                    (single() ? runs_[0].label : std::string("comparison")) + "_" + key.body + "_" + key.component +
                        "_chordwise_" + std::to_string(std::max(0, key.step)),
                    "chordwise"));
    }
    v_.chordwise_note =
        "Pressure along the chord of the strip nearest each span station \u03b7 (the case's output.chordwise: "
        "stations and times; by default root, mid and 3/4 span at the last step), suction up: upper surface solid, "
        "lower dashed. \u03b7 is the strip's own station (2y/b, r/R for a blade).";
    if (keys.size() > shown)
      v_.chordwise_note += " " + std::to_string(keys.size() - shown) + " more plots are in chordwise.csv (the report " +
                           "shows the first " + std::to_string(shown) + ").";
    if (!std::any_of(runs_.begin(), runs_.end(), [](const RunData& r) { return !r.sections.empty(); }))
      toc("sections", "Section loads");
  }

  /// The references the runs' validation compares with the curve `against`, as series in that
  /// curve's own x and -Cp (the inverse of the curve's scale and offset), dashed in the
  /// reference colour: a cut's or a chordwise station's reference data on its own plot.
  std::vector<Series> reference_overlays(const std::string& against) const {
    std::vector<Series> out;
    std::vector<std::string> labels;
    for (const RunData& r : runs_) {
      if (!r.validation) continue;
      for (const snapshot::ReferenceCurve& c : r.validation->curves) {
        if (c.against != against || c.x_scale == 0.0 || c.y_scale == 0.0) continue;
        if (std::find(labels.begin(), labels.end(), c.reference_label) != labels.end()) continue;
        labels.push_back(c.reference_label);
        Series ref = reference_overlay(c, -1.0, 0.0);
        out.push_back(std::move(ref));
      }
    }
    return out;
  }

  /// Cp along each plane cut (cuts.csv): one plot per cut, a line per step written, -Cp up as
  /// in the chordwise plots; a comparison overlays every run's lines (the rotor on at one
  /// azimuth and off, the paper's Fig. 9).
  void cuts() {
    std::vector<std::string> names;
    for (const RunData& r : runs_)
      for (const snapshot::CutRow& c : r.cuts)
        if (std::find(names.begin(), names.end(), c.cut) == names.end()) names.push_back(c.cut);
    if (names.empty()) return;
    for (const std::string& name : names) {
      std::vector<Series> series;
      std::string body;
      for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
        const RunData& r = runs_[ri];
        std::vector<int> steps;
        for (const snapshot::CutRow& c : r.cuts)
          if (c.cut == name && std::find(steps.begin(), steps.end(), c.step) == steps.end()) steps.push_back(c.step);
        for (std::size_t si = 0; si < steps.size(); ++si) {
          Series line;
          double time = 0.0;
          for (const snapshot::CutRow& c : r.cuts)
            if (c.cut == name && c.step == steps[si]) {
              line.x.push_back(c.s);
              line.y.push_back(-c.cp);
              time = c.time;
              body = c.body;
            }
          const bool steady = r.run.loads.time.size() <= 1;
          const std::string when = steady ? "steady" : "t = " + time_text(time);
          line.label = single() ? when : r.label + (steady ? "" : ", " + when);
          line.colour = palette(single() ? si : ri);
          line.dashed = !single() && si > 0;
          line.width = 1.75;
          line.column = (single() ? "" : r.label + ": ") + name + ".step=" + std::to_string(steps[si]) + ".-Cp";
          // A whole section (no side chosen) is a loop around the body, written from its
          // largest s: its two halves meet at the smallest s and are drawn as two lines.
          const auto turn = std::min_element(line.x.begin(), line.x.end()) - line.x.begin();
          if (!std::is_sorted(line.x.begin(), line.x.end()) && turn > 0) {
            Series back = line;
            line.x.resize(static_cast<std::size_t>(turn) + 1);
            line.y.resize(static_cast<std::size_t>(turn) + 1);
            back.x.erase(back.x.begin(), back.x.begin() + turn);
            back.y.erase(back.y.begin(), back.y.begin() + turn);
            back.dashed = true;
            back.label += " (second half)";
            back.column += ".second_half";
            line.label += " (first half)";
            series.push_back(std::move(line));
            series.push_back(std::move(back));
            continue;
          }
          series.push_back(std::move(line));
        }
      }
      for (Series& ref : reference_overlays("cut:" + name)) series.push_back(std::move(ref));
      v_.cut_plots.push_back(book_.add(name + " (" + body + "): pressure along the cut", "s [m]", "\u2212Cp [\u2013]",
                                       series, (single() ? runs_[0].label : std::string("comparison")) + "_cut_" + name,
                                       "cuts"));
    }
    v_.cuts_note =
        "Pressure on the panels each plane cut of the case's output.cuts crosses, suction up, against s, the "
        "distance along the cut from its point (body frame); one line per step written (output.cuts[].times; by "
        "default the last step)" +
        std::string(single() ? "." : ", every run overlaid.") +
        " A panel's Cp is constant over it: the points sit at the middle of the plane's crossing of each panel.";
    toc("cuts", "Surface cuts");
  }

  /// "root_upper.Cp" -> "root_upper".
  static std::string probe_label(const std::string& n) {
    return n.size() > 3 && n.compare(n.size() - 3, 3, ".Cp") == 0 ? n.substr(0, n.size() - 3) : n;
  }

  void probes() {
    std::vector<std::string> names;
    for (const RunData& r : runs_)
      if (r.probes)
        for (const std::string& n : r.probes->names)
          if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    if (names.empty()) return;
    const bool steady = std::all_of(runs_.begin(), runs_.end(),
                                    [](const RunData& r) { return !r.probes || r.probes->time.size() <= 1; });
    if (steady) {
      Table& t = v_.probe_table;
      t.header.push_back(text_cell("Probe"));
      for (const RunData& r : runs_) t.header.push_back(num_cell(single() ? "Cp" : r.label + " Cp"));
      for (const std::string& n : names) {
        std::vector<Cell> row{text_cell(probe_label(n), "key")};
        for (const RunData& r : runs_) {
          std::string text = "\u2013";
          if (r.probes && !r.probes->rows.empty())
            for (std::size_t i = 0; i < r.probes->names.size(); ++i)
              if (r.probes->names[i] == n) text = format_fixed(r.probes->rows.back()[i], 4);
          row.push_back(num_cell(text));
        }
        t.rows.push_back(std::move(row));
      }
      t.caption = "Pressure coefficient at the probe points (nearest panel centroid).";
    } else if (single()) {
      std::vector<Series> series;
      const snapshot::LoadsTable& p = *runs_[0].probes;
      for (std::size_t i = 0; i < p.names.size(); ++i) {
        const std::string& n = p.names[i];
        series.push_back({probe_label(n), p.time, column_values(p, i), palette(i), 1.5, false, true, n});
      }
      v_.probe_plots.push_back(time_axis(book_.add("Pressure coefficient at the probes", "time [s]", "Cp [\u2013]",
                                                   series, runs_[0].label + "_probes", "probes")));
      probe_harmonics(runs_[0]);
    } else {
      for (const std::string& n : names) {
        std::vector<Series> series;
        for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
          const RunData& r = runs_[ri];
          if (!r.probes) continue;
          for (std::size_t i = 0; i < r.probes->names.size(); ++i)
            if (r.probes->names[i] == n)
              series.push_back({r.label, r.probes->time, column_values(*r.probes, i), palette(ri), 1.5, false, true,
                                r.label + ": " + n});
        }
        v_.probe_plots.push_back(time_axis(book_.add("Probe " + probe_label(n), "time [s]", "Cp [\u2013]", series,
                                                     "comparison_probe_" + n, "probes")));
      }
    }
    toc("probes", "Probes");
  }

  /// Harmonics of every probe's Cp over the last revolution of the run's first spinning body,
  /// the blade-passing harmonics (blades per rev) marked: a rotor's pressure transducers.
  void probe_harmonics(const RunData& r) {
    double hz = 0.0;
    int blades = 0;
    std::string rotor;
    for (const std::string& b : body_names(r)) {
      const double f = to_double(body_value(r, b, "rotation_hz"));
      if (std::isfinite(f) && f > 0.0) {
        hz = f;
        blades = static_cast<int>(std::lround(to_double(body_value(r, b, "blades"))));
        rotor = b;
        break;
      }
    }
    if (hz <= 0.0 || !r.probes) return;
    const snapshot::LoadsTable& p = *r.probes;
    const int top = std::max(kProbeHarmonics, 3 * blades);
    std::vector<Series> series;
    Table t;
    std::vector<int> listed{0, 1};
    for (int k = 1; k <= 3 && blades > 1; ++k) listed.push_back(k * blades);
    t.header = {text_cell("Probe")};
    for (int n : listed)
      t.header.push_back(
          num_cell(n == 0 ? "mean" : std::to_string(n) + "/rev" + (blades > 1 && n % blades == 0 ? " \u2605" : "")));
    t.header.push_back(num_cell("largest"));
    std::string window;
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      const Harmonics h = last_period_harmonics(p.time, column_values(p, i), hz, top);
      if (!h.problem.empty()) {
        v_.harmonics_note = "No probe harmonics: " + h.problem + ".";
        return;
      }
      window = "t = " + time_text(h.window_start) + " to " + time_text(h.window_end) + ", " +
               std::to_string(h.samples) + " samples";
      Series s{probe_label(p.names[i]), {}, {}, palette(i), 1.0, false, true, p.names[i] + " amplitude"};
      for (std::size_t n = 1; n < h.amplitude.size(); ++n) {
        s.x.push_back(static_cast<double>(n));
        s.y.push_back(h.amplitude[n]);
      }
      series.push_back(std::move(s));
      std::vector<Cell> row{text_cell(probe_label(p.names[i]), "key")};
      for (int n : listed)
        row.push_back(num_cell(static_cast<std::size_t>(n) < h.amplitude.size()
                                   ? format_significant(h.amplitude[static_cast<std::size_t>(n)], 3)
                                   : "\u2013"));
      std::size_t big = 1;
      for (std::size_t n = 1; n < h.amplitude.size(); ++n)
        if (h.amplitude[n] > h.amplitude[big]) big = n;
      row.push_back(num_cell(big < h.amplitude.size() ? std::to_string(big) + "/rev" : "\u2013"));
      t.rows.push_back(std::move(row));
    }
    v_.probe_plots.push_back(book_.add("Probe harmonics over the last revolution of " + rotor,
                                       "harmonic of the rotation [per rev]", "amplitude of Cp [\u2013]", series,
                                       r.label + "_probe_harmonics", "harmonics"));
    t.caption = "Amplitude of Cp at each harmonic n\u00b7\u03a9 of " + rotor + "'s rotation (" +
                format_significant(hz, 4) + " rev/s) over its last revolution (" + window + ").";
    t.note = blades > 1
                 ? "\u2605 the blade-passing harmonics (" + std::to_string(blades) +
                       " blades): a rotor's pressure field repeats " + std::to_string(blades) + " times a revolution."
                 : "";
    v_.harmonics_table = std::move(t);
    v_.harmonics_note =
        "Harmonics of the rotation from an FFT of the last revolution's samples (a whole number of steps per "
        "revolution, so each harmonic falls on one bin): the amplitude a\u2099 of a\u2099 cos(n\u03a9t + "
        "\u03c6\u2099).";
  }

  // --- sweep -------------------------------------------------------------------------------

  /// The sweep's members (sweep.csv) and their loads against the first numeric swept key, one
  /// line per value of the other keys: polars of steady sweeps (CL, CD, CM against alpha; CL
  /// against the induced drag), extremes over the run for unsteady ones.
  void sweep() {
    if (o_.sweep_table.empty()) return;
    CsvTable t;
    try {
      t = read_csv(o_.sweep_table);
    } catch (const Error& e) {
      warnings_.push_back("the sweep's table could not be read: " + std::string(e.what()));
      return;
    }
    const int state = t.column("state"), member = t.column("member");
    if (state < 1 || member != 0) {
      warnings_.push_back(o_.sweep_table + " is not a sweep table of upanel sweep (member, keys..., state, ...)");
      return;
    }
    std::vector<std::string> keys(t.header.begin() + 1, t.header.begin() + state);
    const auto cell = [&](const CsvRow& r, const std::string& name) {
      const int c = t.column(name);
      return c < 0 || static_cast<std::size_t>(c) >= r.cells.size() ? std::string()
                                                                    : r.cells[static_cast<std::size_t>(c)];
    };
    const auto number = [&](const CsvRow& r, const std::string& name) {
      double v = kNaN;
      const std::string text = cell(r, name);
      if (!text.empty() && !parse_number(text, v)) v = kNaN;
      return v;
    };
    std::vector<std::string> bodies;
    for (const std::string& h : t.header)
      if (h.size() > 7 && h.compare(h.size() - 7, 7, ".CL_end") == 0 && std::count(h.begin(), h.end(), '.') == 1)
        bodies.push_back(h.substr(0, h.size() - 7));
    const bool unsteady = std::any_of(t.header.begin(), t.header.end(), [](const std::string& h) {
      return h.size() > 7 && h.compare(h.size() - 7, 7, ".CL_min") == 0;
    });

    Table& tab = v_.sweep_table;
    tab.header.push_back(text_cell("Member"));
    for (const std::string& k : keys) tab.header.push_back(text_cell(short_key(k)));
    tab.header.push_back(text_cell("State"));
    std::vector<std::pair<std::string, std::string>> shown;  // column, heading
    for (const std::string& b : bodies) {
      const std::string prefix = bodies.size() > 1 ? b + " " : "";
      if (unsteady) {
        shown.push_back({b + ".CL_min", prefix + "CL min"});
        shown.push_back({b + ".CL_max", prefix + "CL max"});
        shown.push_back({b + ".Croll_min", prefix + "Croll min"});
        shown.push_back({b + ".Croll_max", prefix + "Croll max"});
      } else {
        shown.push_back({b + ".CL_end", prefix + "CL"});
        if (t.column(b + ".CDi_trefftz") >= 0) shown.push_back({b + ".CDi_trefftz", prefix + "CDi (Trefftz)"});
        shown.push_back({b + ".CD_end", prefix + "CD (pressure)"});
        shown.push_back({b + ".CM_end", prefix + "CM"});
      }
    }
    for (const auto& [column, heading] : shown) tab.header.push_back(num_cell(heading));
    std::size_t completed = 0;
    for (const CsvRow& r : t.rows) {
      const bool ok = cell(r, "state") == "completed";
      completed += ok;
      std::vector<Cell> row{text_cell(r.cells[0], "key")};
      for (const std::string& k : keys) row.push_back(text_cell(cell(r, k)));
      const std::string error = cell(r, "error");
      row.push_back(text_cell(error.empty() ? cell(r, "state") : cell(r, "state") + ": " + error,
                              ok ? "status-ok" : "status-fail"));
      for (const auto& [column, heading] : shown) {
        const double v = number(r, column);
        row.push_back(num_cell(std::isfinite(v) ? format_fixed(v, 5) : "\u2013"));
      }
      tab.rows.push_back(std::move(row));
    }
    tab.caption = std::to_string(completed) + " of " + std::to_string(t.rows.size()) +
                  " members completed. Every load of every member, at full precision, is in sweep.csv.";
    tab.download_id = book_.add_download("sweep.csv", read_file(o_.sweep_table));
    tab.download_file = "sweep.csv";
    toc("sweep", "Sweep");

    // x: the first swept key whose completed members all have a number; the other keys'
    // values label the lines.
    std::string x_key;
    for (const std::string& k : keys) {
      bool numeric = true;
      for (const CsvRow& r : t.rows)
        if (cell(r, "state") == "completed" && !std::isfinite(number(r, k))) numeric = false;
      if (numeric) {
        x_key = k;
        break;
      }
    }
    if (x_key.empty() || completed < 2) {
      v_.sweep_note =
          "No plots against the swept values: " +
          std::string(completed < 2 ? "fewer than two members completed." : "no swept key has numbers as values.");
      return;
    }
    std::vector<std::string> lines;  // the other keys' values of each line, in member order
    std::vector<std::vector<const CsvRow*>> members_of;
    for (const CsvRow& r : t.rows) {
      if (cell(r, "state") != "completed") continue;
      std::string label;
      for (const std::string& k : keys)
        if (k != x_key) label += (label.empty() ? "" : ", ") + short_key(k) + " = " + cell(r, k);
      const auto at = std::find(lines.begin(), lines.end(), label);
      if (at == lines.end()) {
        lines.push_back(label);
        members_of.push_back({&r});
      } else {
        members_of[static_cast<std::size_t>(at - lines.begin())].push_back(&r);
      }
    }
    const std::string x_name = short_key(x_key);
    const auto plot = [&](const std::string& title, const std::string& y_label,
                          const std::vector<std::pair<std::string, std::string>>& ys, const std::string& x_column,
                          const std::string& stem, const std::string& x_label = "") {
      std::vector<Series> series;
      for (std::size_t l = 0; l < lines.size(); ++l)
        for (std::size_t q = 0; q < ys.size(); ++q) {
          Series sr;
          sr.label =
              (lines[l].empty() ? "" : lines[l] + (ys.size() > 1 ? ": " : "")) + (ys.size() > 1 ? ys[q].second : "");
          if (sr.label.empty()) sr.label = ys[q].second;
          sr.column = (lines[l].empty() ? "" : lines[l] + ": ") + ys[q].first;
          sr.colour = palette(l);
          sr.dashed = q > 0;
          for (const CsvRow* r : members_of[l]) {
            sr.x.push_back(number(*r, x_column));
            sr.y.push_back(number(*r, ys[q].first));
          }
          if (std::any_of(sr.y.begin(), sr.y.end(), [](double v) { return std::isfinite(v); }))
            series.push_back(std::move(sr));
        }
      if (!series.empty())
        v_.sweep_plots.push_back(book_.add(title, x_label.empty() ? x_name : x_label, y_label, series, stem, "sweep"));
    };
    for (const std::string& b : bodies) {
      if (unsteady) {
        for (const char* c : {"CL", "CM", "Croll"})
          plot(b + ": " + c + " extremes against " + x_name, std::string(c) + " [\u2013]",
               {{b + "." + c + "_min", std::string("min ") + c}, {b + "." + c + "_max", std::string("max ") + c}},
               x_key, "sweep_" + b + "_" + c);
        // A free body (flight.csv): how far it was upset against the swept key.
        if (t.column(b + ".roll_deg_min") >= 0) {
          plot(b + ": roll extremes against " + x_name + " (positive: right wing up)", "\u03c6 [deg]",
               {{b + ".roll_deg_min", "min \u03c6"}, {b + ".roll_deg_max", "max \u03c6"}}, x_key,
               "sweep_" + b + "_roll");
          plot(b + ": height change of the CG against " + x_name, "z \u2212 z\u2080 [m]",
               {{b + ".dz_min", "lowest"}, {b + ".dz_end", "at the end"}}, x_key, "sweep_" + b + "_dz");
          plot(b + ": load factor extremes against " + x_name, "nz [\u2013]",
               {{b + ".nz_min", "min nz"}, {b + ".nz_max", "max nz"}}, x_key, "sweep_" + b + "_nz");
        }
      } else {
        plot(b + ": CL against " + x_name, "CL [\u2013]", {{b + ".CL_end", "CL"}}, x_key, "sweep_" + b + "_CL");
        plot(b + ": CD against " + x_name, "CD [\u2013]",
             {{b + ".CDi_trefftz", "CDi (Trefftz plane)"}, {b + ".CD_end", "CD (pressure integral)"}}, x_key,
             "sweep_" + b + "_CD");
        plot(b + ": CM against " + x_name, "CM [\u2013]", {{b + ".CM_end", "CM"}}, x_key, "sweep_" + b + "_CM");
        if (t.column(b + ".CDi_trefftz") >= 0)
          plot(b + ": drag polar (CL against the Trefftz-plane induced drag)", "CL [\u2013]", {{b + ".CL_end", "CL"}},
               b + ".CDi_trefftz", "sweep_" + b + "_polar", "CDi (Trefftz plane) [\u2013]");
      }
    }
    v_.sweep_note = "Against " + x_key + (lines.size() > 1 ? ", one line per value of the other swept keys" : "") +
                    (unsteady ? "; minimum and maximum over each run after its start transient (sweep.csv)." : ".");
  }

  // --- validation --------------------------------------------------------------------------

  /// The run's curve a reference names (snapshot::measured_curve), or nullopt.
  static std::optional<snapshot::MeasuredCurve> measured(const RunData& r, const std::string& name) {
    return snapshot::measured_curve(name, r.run.loads, r.probes ? &*r.probes : nullptr, r.cuts, r.chordwise, r.flight);
  }

  std::string error_text(const snapshot::ValidationCheck& c, double e) const {
    if (!std::isfinite(e)) return format_significant(e, 3);
    if (c.error_kind == "relative") return format_percent(e, std::abs(e) < 0.001 ? 3 : 2);
    return format_significant(e, 3) + (c.unit.empty() ? "" : " " + c.unit);
  }

  void validation() {
    std::size_t checks = 0, passed = 0;
    Table& t = v_.validation_table;
    bool any = false;
    for (const RunData& r : runs_) any = any || r.validation.has_value();
    if (!any) return;
    v_.has_validation = true;
    if (!single()) t.header.push_back(text_cell("Run"));
    for (const char* h : {"Check", "Quantity"}) t.header.push_back(text_cell(h));
    for (const char* h : {"Expected", "Measured", "Error", "Tolerance"}) t.header.push_back(num_cell(h));
    t.header.push_back(text_cell("Result"));
    std::vector<std::string> csv_header;
    if (!single()) csv_header.push_back("run");
    for (const char* h :
         {"check", "quantity", "unit", "expected", "measured", "error", "error_kind", "tolerance", "pass", "source"})
      csv_header.emplace_back(h);
    std::vector<std::vector<std::string>> csv_rows;
    for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
      const RunData& r = runs_[ri];
      if (!r.validation) continue;
      for (const snapshot::ValidationCheck& c : r.validation->checks) {
        ++checks;
        passed += c.pass ? 1 : 0;
        std::vector<Cell> row;
        if (!single()) row.push_back(run_cell(r.label, ri));
        Cell name = text_cell(c.name, "key");
        name.title = c.source;
        row.push_back(name);
        row.push_back(text_cell(c.quantity, "mono"));
        const std::string unit = c.unit.empty() ? "" : " " + c.unit;
        row.push_back(num_cell(format_significant(c.expected, 5) + unit));
        row.push_back(num_cell(format_significant(c.measured, 5) + unit));
        row.push_back(num_cell(error_text(c, c.error)));
        row.push_back(num_cell(error_text(c, c.tolerance)));
        row.push_back(text_cell(c.pass ? "pass" : "FAIL", c.pass ? "pass" : "fail"));
        t.rows.push_back(std::move(row));
        std::vector<std::string> csv;
        if (!single()) csv.push_back(r.label);
        for (const std::string& s :
             {c.name, c.quantity, c.unit, format_number(c.expected), format_number(c.measured), format_number(c.error),
              c.error_kind, format_number(c.tolerance), std::string(c.pass ? "true" : "false"), c.source})
          csv.push_back(s);
        csv_rows.push_back(std::move(csv));
      }
    }
    if (checks > 0) {
      v_.validation_summary =
          std::to_string(passed) + " of " + std::to_string(checks) + " check" + (checks == 1 ? "" : "s") + " pass";
      v_.validation_css = passed == checks ? "pass" : "fail";
      t.caption =
          "Measured against expected values; relative errors in percent, absolute ones in the quantity's unit. Hover a "
          "check's name for its source.";
      t.download_file = (single() ? file_slug(runs_[0].label) : std::string("comparison")) + "_validation.csv";
      t.download_id = book_.add_download(t.download_file, table_csv(csv_header, csv_rows));
    }

    // Reference curves, one plot per curve name, every run's measured curve overlaid.
    std::vector<std::string> curve_names;
    for (const RunData& r : runs_)
      if (r.validation)
        for (const snapshot::ReferenceCurve& c : r.validation->curves)
          if (std::find(curve_names.begin(), curve_names.end(), c.name) == curve_names.end())
            curve_names.push_back(c.name);
    for (const std::string& name : curve_names) {
      std::vector<Series> series;
      const snapshot::ReferenceCurve* first = nullptr;
      double x_lo = INFINITY, x_hi = -INFINITY;
      double start_end = -INFINITY;  // the measured curves' start transient
      std::vector<std::string> sources;
      std::vector<const snapshot::ReferenceCurve*> references;
      std::vector<std::pair<std::size_t, std::string>> drawn;  // run, against
      for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
        const RunData& r = runs_[ri];
        if (!r.validation) continue;
        for (const snapshot::ReferenceCurve& c : r.validation->curves) {
          if (c.name != name) continue;
          if (first == nullptr) first = &c;
          // Entries of one name share a plot: several references (a limit above and below) over
          // one measured curve per run and `against`.
          if (std::none_of(references.begin(), references.end(), [&](const snapshot::ReferenceCurve* q) {
                return q->reference_label == c.reference_label && q->x == c.x && q->y == c.y;
              }))
            references.push_back(&c);
          if (!c.source.empty() && std::find(sources.begin(), sources.end(), c.source) == sources.end())
            sources.push_back(c.source);
          if (c.against.empty()) continue;
          if (std::find(drawn.begin(), drawn.end(), std::make_pair(ri, c.against)) != drawn.end()) continue;
          drawn.emplace_back(ri, c.against);
          const auto m = measured(r, c.against);
          if (!m) {
            warnings_.push_back(
                r.validation->file + ": curve \"" + c.name + "\": no curve \"" + c.against +
                "\" in loads.csv, probes.csv, cuts.csv, chordwise.csv or flight.csv; the measured curve is left out");
            continue;
          }
          Series s;
          s.label = c.measured_label.empty() ? (single() ? "upanel " + c.against : r.label)
                                             : (single() ? c.measured_label : r.label + ": " + c.measured_label);
          if (const std::size_t k = m->x_name == "time" ? start_transient_rows(m->x.size()) : 0;
              k > 0 && c.x_scale > 0.0) {
            start_end = std::max(start_end, c.x_scale * m->x[k - 1] + c.x_offset);
          }
          s.colour = palette(ri);
          s.width = 1.5;
          for (std::size_t i = 0; i < m->x.size(); ++i) {
            const double x = c.x_scale * m->x[i] + c.x_offset;
            s.x.push_back(x);
            s.y.push_back(c.y_scale * m->y[i] + c.y_offset);
            x_lo = std::min(x_lo, x);
            x_hi = std::max(x_hi, x);
          }
          series.push_back(std::move(s));
        }
      }
      if (first == nullptr) continue;
      const double lo = first->x_min.value_or(std::isfinite(x_lo) ? x_lo : -INFINITY);
      const double hi = first->x_max.value_or(std::isfinite(x_hi) ? x_hi : INFINITY);
      for (std::size_t k = references.size(); k-- > 0;) {
        const snapshot::ReferenceCurve& c = *references[k];
        Series ref;
        ref.label = c.reference_label;
        ref.colour = kReferenceColour;
        ref.width = 2.5;
        ref.dashed = k > 0;
        // The reference within [lo, hi], with its value interpolated at either end it spans: a
        // level given at two points beyond the run (a measured thrust) is still drawn.
        const auto at = [&](double x) {
          const std::size_t i = std::clamp<std::size_t>(
              static_cast<std::size_t>(std::upper_bound(c.x.begin(), c.x.end(), x) - c.x.begin()), 1, c.x.size() - 1);
          return c.y[i - 1] + (x - c.x[i - 1]) / (c.x[i] - c.x[i - 1]) * (c.y[i] - c.y[i - 1]);
        };
        const bool spans = c.x.size() >= 2 && std::isfinite(lo) && std::isfinite(hi);
        if (spans && c.x.front() < lo && c.x.back() > lo) {
          ref.x.push_back(lo);
          ref.y.push_back(at(lo));
        }
        for (std::size_t i = 0; i < c.x.size(); ++i)
          if (c.x[i] >= lo && c.x[i] <= hi) {
            ref.x.push_back(c.x[i]);
            ref.y.push_back(c.y[i]);
          }
        if (spans && c.x.back() > hi && c.x.front() < hi) {
          ref.x.push_back(hi);
          ref.y.push_back(at(hi));
        }
        series.insert(series.begin(), std::move(ref));
      }
      std::string note;
      for (const std::string& s : sources) note += (note.empty() ? "Reference: " : "; ") + s;
      Plot p = book_.add(name, first->x_label, first->y_label, series,
                         (single() ? runs_[0].label : std::string("comparison")) + "_validation_" + name, "validation",
                         std::nullopt, note);
      book_.exclude_start(p, start_end, first->x_label.substr(0, first->x_label.find(' ')), "");
      p.wide = true;
      v_.validation_plots.push_back(std::move(p));
    }
    toc("validation", "Validation");
  }

  // --- per-run images, animation, case ----------------------------------------------------

  /// "t = 6 s, step 24: final wake"; frames not named after a step (a turntable) by position.
  static std::string frame_caption(const Frame& f, const std::string& what, std::size_t index, std::size_t count) {
    if (f.step < 0) return "frame " + std::to_string(index + 1) + " of " + std::to_string(count);
    std::string c = std::isfinite(f.time) ? "t = " + time_text(f.time) + ", step " + std::to_string(f.step)
                                          : "step " + std::to_string(f.step);
    return what.empty() ? c : c + ": " + what;
  }

  void run_sections() {
    std::uintmax_t video_budget = o_.max_inline_video_bytes;
    bool any_animation = false;
    for (const RunData& r : runs_) {
      RunSection s;
      s.anchor = "run-" + slug(r.label);
      s.heading = r.label;
      s.case_file = r.run.info.case_file;
      s.yaml = r.run.info.case_yaml;
      s.render_command = "upanel render " + shell_quote(r.directory) + " --video";
      s.report_command = "upanel report " + shell_quote(r.directory);
      if (r.frames.empty()) {
        s.needs_frames = true;
      } else if (r.frames.size() == 1) {
        s.images.push_back(
            {data_uri(r.frames[0].path), "Rendered snapshot",
             frame_caption(r.frames[0], r.run.loads.time.size() <= 1 ? "steady solution, Cp on the body, wake mu" : "",
                           0, 1)});
      } else {
        const std::size_t n = r.frames.size();
        s.images.push_back({data_uri(r.frames.front().path), "First frame",
                            frame_caption(r.frames.front(), "geometry at the start", 0, n)});
        s.images.push_back(
            {data_uri(r.frames.back().path), "Last frame", frame_caption(r.frames.back(), "final wake", n - 1, n)});
      }
      std::string cameras;  // for the render command of a view without a video
      for (const RenderedView& rv : r.views)
        if (!rv.name.empty()) cameras += " --camera " + shell_quote(rv.name);
      for (const RenderedView& rv : r.views) {
        AnimationView a;
        if (!rv.name.empty()) {
          a.heading = rv.name + " view";
          if (a.heading[0] >= 'a' && a.heading[0] <= 'z') a.heading[0] = static_cast<char>(a.heading[0] - 'a' + 'A');
        }
        a.anchor = s.anchor + "-animation" + (rv.name.empty() ? "" : "-" + slug(rv.name));
        const std::vector<Frame>& frames = rv.frames;
        const std::size_t n = frames.size();
        if (n > 2) {
          const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(0, o_.strip_frames)), n - 2);
          std::size_t previous = 0;
          for (std::size_t i = 1; i <= k; ++i) {
            const std::size_t at = static_cast<std::size_t>(
                std::lround(static_cast<double>(i) * static_cast<double>(n - 1) / static_cast<double>(k + 1)));
            if (at == previous || at == 0 || at + 1 >= n) continue;
            previous = at;
            a.strip.push_back(
                {data_uri(frames[at].path), "Frame " + std::to_string(at), frame_caption(frames[at], "", at, n)});
          }
        }
        const std::string what = rv.name.empty() ? "Animation" : "Animation (" + rv.name + " view)";
        if (!rv.video.empty() && n > 1) {
          Video v;
          v.type = mime_type(rv.video);
          v.playable = v.type == "video/mp4" || v.type == "video/webm";
          std::error_code ec;
          const fs::path rel =
              fs::relative(rv.video, o_.out_directory.empty() ? fs::current_path() : fs::path(o_.out_directory), ec);
          v.link = ec || rel.empty() ? rv.video : rel.string();
          if (v.playable && rv.video_bytes <= video_budget) {
            v.embedded = true;
            v.src = data_uri(rv.video);
            video_budget -= rv.video_bytes;
            v.caption = what + ", " + std::to_string(n) + " frames (" + format_bytes(rv.video_bytes) + ", embedded).";
          } else if (v.playable) {
            v.src = v.link;
            v.caption = what + ", " + std::to_string(n) + " frames (" + format_bytes(rv.video_bytes) +
                        ", too large to embed: it plays from " + v.link +
                        " next to this report; keep the two together).";
          } else {
            v.caption = what + " " + v.link + " (" + format_bytes(rv.video_bytes) +
                        ") is not in a format browsers play (MJPEG); open it in a video player.";
            warnings_.push_back(rv.video +
                                ": not a browser-playable video (H.264 MP4 or WebM); the report links it only");
          }
          a.video = std::move(v);
        } else if (n > 1) {
          a.needs_video = true;
        }
        if (!a.strip.empty())
          a.strip_note = std::to_string(a.strip.size()) + " of the " + std::to_string(n) +
                         " frames, evenly spaced between the first and the last.";
        const bool shown = a.video || !a.strip.empty() || a.needs_video;
        any_animation = any_animation || shown;
        if (shown) s.views.push_back(std::move(a));
      }
      s.render_command += cameras;
      v_.runs.push_back(std::move(s));
    }
    // A comparison where no run has frames (a sweep's members) says so once, not per run.
    if (!single() && std::all_of(v_.runs.begin(), v_.runs.end(), [](const RunSection& r) { return r.needs_frames; }))
      v_.frames_hint = "No frames rendered for any of the " + std::to_string(runs_.size()) +
                       " runs. To include pictures of the geometry and the wake, and the animations, render a run "
                       "with `upanel render RUN_DIR --video` and write this report again.";
    if (any_animation) toc("animation", "Animation");
  }

  void view3d() {
    if (!single() || !o_.three_d_view) return;
    v_.view3d = make_run_view3d(runs_[0].snapshots, o_.view3d, warnings_);
    if (v_.view3d) toc("view3d", "3-D view");
  }

  // --- diagnostics ---------------------------------------------------------------------------

  void diagnostics() {
    Table& t = v_.diagnostics;
    t.header.push_back(text_cell(""));
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      Cell c = single() ? num_cell("Value") : run_cell(runs_[i].label, i);
      c.numeric = true;
      t.header.push_back(std::move(c));
    }
    const auto row = [&](const std::string& label, auto&& value, const std::string& title = "") {
      std::vector<Cell> cells{text_cell(label, "key")};
      cells[0].title = title;
      for (const RunData& r : runs_) cells.push_back(num_cell(value(r)));
      t.rows.push_back(std::move(cells));
    };
    row("Status", [](const RunData& r) { return status_text(r.run.summary.status); });
    row("Time steps completed", [](const RunData& r) { return std::to_string(r.run.summary.steps_completed); });
    row("Time step \u0394t", [](const RunData& r) { return dt_text(r); });
    row("Simulated time", [](const RunData& r) {
      return r.run.loads.time.size() > 1 ? time_text(r.run.loads.time.back()) : std::string("\u2013");
    });
    row("Body panels", [](const RunData& r) { return std::to_string(r.run.summary.body_panels); });
    row("Wake panels (last step)", [](const RunData& r) { return std::to_string(r.run.summary.wake_panels); });
    row("Threads", [](const RunData& r) { return std::to_string(r.run.info.threads); });
    row("Wall time", [](const RunData& r) { return format_duration(r.run.summary.wall_seconds); });
    row("Wall time per step", [](const RunData& r) {
      return r.run.summary.steps_completed > 0
                 ? format_duration(r.run.summary.wall_seconds / r.run.summary.steps_completed)
                 : std::string("\u2013");
    });

    struct Known {
      std::string key;
      std::string label;
      std::string kind;  ///< "count", "relative", "length", "value", "cdi"
      std::string title;
    };
    std::vector<Known> known;
    for (const snapshot::diagnostics::Description& d : snapshot::diagnostics::descriptions())
      known.push_back({std::string(d.key), std::string(d.label), std::string(d.kind), std::string(d.meaning)});
    std::vector<std::string> keys;
    for (const RunData& r : runs_)
      for (const auto& [k, value] : r.run.summary.diagnostics)
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    const auto format_diag = [](const std::string& kind, double v) {
      if (kind == "count")
        return std::isfinite(v) ? std::to_string(static_cast<long long>(std::llround(v))) : format_significant(v, 3);
      if (kind == "relative") return v == 0.0 ? std::string("0") : format_significant(v, 3);
      if (kind == "cdi") return format_fixed(v, kCoefficientDecimals + 1);
      return format_significant(v, kDigits + 2);
    };
    // Known keys first, in the order above; then Trefftz drags; then everything else as written.
    std::vector<std::pair<std::string, Known>> ordered;
    for (const Known& k : known)
      if (std::find(keys.begin(), keys.end(), k.key) != keys.end()) ordered.emplace_back(k.key, k);
    for (const std::string& k : keys) {
      const std::string suffix(snapshot::diagnostics::kTrefftzSuffix);
      if (k.size() > suffix.size() && k.compare(k.size() - suffix.size(), suffix.size(), suffix) == 0)
        ordered.emplace_back(
            k, Known{k, "Induced drag CDi, Trefftz plane: " + k.substr(0, k.size() - suffix.size()), "cdi",
                     "From the wake circulation in a plane far downstream; compare with the pressure-integrated CD."});
    }
    for (const std::string& k : keys) {
      const bool listed = std::any_of(ordered.begin(), ordered.end(), [&](const auto& p) { return p.first == k; });
      if (!listed) ordered.emplace_back(k, Known{k, k, "value", ""});
    }
    for (const auto& [key, info] : ordered) {
      row(
          info.label,
          [&, k = key, kind = info.kind](const RunData& r) {
            const std::optional<double> d = diagnostic(r, k);
            return d ? format_diag(kind, *d) : std::string("\u2013");
          },
          info.title);
    }
    t.caption =
        "What the solver reported about the run (manifest.json \u201csummary\u201d). Hover a name for its meaning.";

    // Time per phase, largest first (of the first run), as a share of the wall time.
    Table& p = v_.phases;
    p.header.push_back(text_cell("Phase"));
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      Cell c = single() ? num_cell("Time") : run_cell(runs_[i].label, i);
      c.numeric = true;
      p.header.push_back(std::move(c));
    }
    if (single()) p.header.push_back(num_cell("Share of wall time"));
    std::vector<std::pair<double, std::string>> phases;
    for (const auto& [name, seconds] : runs_[0].run.summary.phase_seconds) phases.emplace_back(-seconds, name);
    for (const RunData& r : runs_)
      for (const auto& entry : r.run.summary.phase_seconds) {
        const std::string& name = entry.first;  // (clang 14 cannot capture a structured binding)
        if (std::none_of(phases.begin(), phases.end(), [&](const auto& x) { return x.second == name; }))
          phases.emplace_back(0.0, name);
      }
    std::stable_sort(phases.begin(), phases.end());
    const auto add_row = [&](const std::string& label, auto&& seconds_of, const std::string& css) {
      std::vector<Cell> cells{text_cell(label, "key " + css)};
      for (const RunData& r : runs_) {
        const double s = seconds_of(r);
        const double wall = r.run.summary.wall_seconds;
        Cell c = num_cell(std::isfinite(s) ? format_duration(s) : "\u2013", css);
        if (!single() && std::isfinite(s) && wall > 0) c.text += " (" + format_percent(s / wall, 0) + ")";
        if (!single() && std::isfinite(s) && wall > 0) c.bar = format_css_percent(s / wall);
        cells.push_back(std::move(c));
      }
      if (single()) {
        const double s = seconds_of(runs_[0]);
        const double wall = runs_[0].run.summary.wall_seconds;
        Cell c = num_cell(std::isfinite(s) && wall > 0 ? format_percent(s / wall, 1) : "\u2013", css);
        if (std::isfinite(s) && wall > 0) c.bar = format_css_percent(s / wall);
        cells.push_back(std::move(c));
      }
      p.rows.push_back(std::move(cells));
    };
    for (const auto& [neg, name] : phases) {
      add_row(
          name,
          [n = name](const RunData& r) {
            const auto it = r.run.summary.phase_seconds.find(n);
            return it == r.run.summary.phase_seconds.end() ? kNaN : it->second;
          },
          "");
    }
    if (!phases.empty()) {
      add_row(
          "other (not in a phase)",
          [](const RunData& r) {
            double sum = 0.0;
            for (const auto& [n, s] : r.run.summary.phase_seconds) sum += std::isfinite(s) ? s : 0.0;
            return std::max(0.0, r.run.summary.wall_seconds - sum);
          },
          "muted");
      add_row(
          "wall time", [](const RunData& r) { return r.run.summary.wall_seconds; }, "total");
    }
    p.caption = "Where the wall time went (manifest.json \u201cphase_seconds\u201d).";
    cost_plots();
    toc("diagnostics", "Solver diagnostics");
    toc("case", single() ? "Resolved case" : "Resolved cases");
  }

  /// Per step (steps.csv): the linear solve's iterations and residual, the wake's size and the
  /// time by phase, so a slow or struggling stretch of a run shows where it is.
  void cost_plots() {
    const bool any = std::any_of(runs_.begin(), runs_.end(), [](const RunData& r) { return r.steps.size() > 1; });
    if (!any) return;
    const std::string stem = single() ? runs_[0].label : std::string("comparison");
    std::vector<Series> iterations, residual, wake, seconds;
    for (std::size_t ri = 0; ri < runs_.size(); ++ri) {
      const RunData& r = runs_[ri];
      if (r.steps.size() <= 1) continue;
      const std::string prefix = single() ? "" : r.label + ": ";
      Series it{single() ? "GMRES iterations" : r.label, {}, {}, palette(ri), 1.5, false, true, prefix + "iterations"};
      Series res{single() ? "residual" : r.label, {}, {}, palette(ri), 1.5, false, true, prefix + "log10(residual)"};
      Series w{single() ? "wake panels" : r.label, {}, {}, palette(ri), 1.5, false, true, prefix + "wake_panels"};
      for (const snapshot::StepRow& s : r.steps) {
        it.x.push_back(s.time);
        it.y.push_back(s.iterations);
        res.x.push_back(s.time);
        res.y.push_back(s.residual > 0.0 ? std::log10(s.residual) : kNaN);
        w.x.push_back(s.time);
        w.y.push_back(s.wake_panels);
      }
      iterations.push_back(std::move(it));
      residual.push_back(std::move(res));
      wake.push_back(std::move(w));
      if (single()) {
        Series total{"step total", {}, {}, "#000000", 2.0, false, true, "seconds"};
        for (const snapshot::StepRow& s : r.steps) {
          total.x.push_back(s.time);
          total.y.push_back(s.seconds);
        }
        seconds.push_back(std::move(total));
        const std::vector<std::string>& phases = snapshot::step_phases();
        for (std::size_t k = 0; k < phases.size(); ++k) {
          double most = 0.0;
          for (const snapshot::StepRow& s : r.steps)
            if (k < s.phase_seconds.size()) most = std::max(most, s.phase_seconds[k]);
          if (most <= 0.0) continue;  // a phase this run never entered
          Series ph{phases[k], {}, {}, kPalette[k % (kPalette.size() - 1)], 1.25, false, true, "seconds." + phases[k]};
          for (const snapshot::StepRow& s : r.steps) {
            ph.x.push_back(s.time);
            ph.y.push_back(k < s.phase_seconds.size() ? s.phase_seconds[k] : kNaN);
          }
          seconds.push_back(std::move(ph));
        }
      } else {
        Series total{r.label, {}, {}, palette(ri), 1.5, false, true, prefix + "seconds"};
        for (const snapshot::StepRow& s : r.steps) {
          total.x.push_back(s.time);
          total.y.push_back(s.seconds);
        }
        seconds.push_back(std::move(total));
      }
    }
    const bool gmres = std::any_of(runs_.begin(), runs_.end(), [](const RunData& r) {
      return std::any_of(r.steps.begin(), r.steps.end(), [](const snapshot::StepRow& s) { return s.iterations > 0; });
    });
    if (gmres)
      v_.cost_plots.push_back(book_.add("Linear-solver iterations per step (GMRES)", "time [s]", "iterations",
                                        iterations, stem + "_gmres_iterations", "cost"));
    v_.cost_plots.push_back(book_.add("Linear-solve residual per step", "time [s]",
                                      "log\u2081\u2080 |A\u03bc \u2212 b| / |b|", residual, stem + "_residual", "cost",
                                      std::nullopt,
                                      gmres ? "GMRES stops at its tolerance; a dense LU solve is exact to round-off."
                                            : "Dense LU solves: exact to round-off."));
    v_.cost_plots.push_back(
        book_.add("Wake panels after each step", "time [s]", "panels", wake, stem + "_wake_panels", "cost"));
    v_.cost_plots.push_back(book_.add(single() ? "Time per step by phase" : "Time per step", "time [s]", "seconds",
                                      seconds, stem + "_step_seconds", "cost", std::nullopt,
                                      "Wall time of each step (writing its output excluded), from steps.csv; the "
                                      "first step carries the one-time assembly and factorisation."));
  }

  const std::vector<RunData>& runs_;
  const BuildOptions& o_;
  std::vector<std::string>& warnings_;
  ReportView v_;
  PlotBook book_;
};

}  // namespace

void assign_labels(std::vector<RunData>& runs) {
  const auto count = [&](const std::string& label, std::size_t upto, auto&& get) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < upto; ++i) n += get(runs[i]) == label ? 1 : 0;
    return n;
  };
  const auto name_of = [](const RunData& r) {
    return r.run.info.case_name.empty() ? fs::path(r.directory).filename().string() : r.run.info.case_name;
  };
  const auto dir_of = [](const RunData& r) { return fs::path(r.directory).filename().string(); };
  for (RunData& r : runs) r.label = name_of(r);
  for (RunData& r : runs)
    if (count(name_of(r), runs.size(), name_of) > 1) r.label = dir_of(r);
  std::vector<std::string> labels;
  for (const RunData& r : runs) labels.push_back(r.label);
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (std::count(labels.begin(), labels.end(), labels[i]) > 1)
      runs[i].label = labels[i] + " (" + std::to_string(++seen[labels[i]]) + ")";
}

ReportView build_view(const std::vector<RunData>& runs, const BuildOptions& options,
                      std::vector<std::string>& warnings) {
  if (runs.empty()) throw std::invalid_argument("build_view: no runs");
  return Builder(runs, options, warnings).build();
}

}  // namespace upanel::report
