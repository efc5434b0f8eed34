// Reading a run directory's optional tables and products: sections.csv, probes.csv,
// validation.json, frames and animation (found through manifest "files", architecture R3).
#include "report/run_data.hpp"

#include "report/encode.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "report/errors.hpp"

namespace upanel::report {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Newest validation.json schema this reader understands.
constexpr int kValidationSchemaVersion = 1;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = end + 1;
  }
  return lines;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

/// Parses a number as loads.csv writes them (shortest round trip, nan, inf, -inf).
bool parse_number(const std::string& text, double& value) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  if (t == "nan" || t == "NaN" || t == "-nan") {
    value = kNaN;
    return true;
  }
  if (t == "inf" || t == "+inf") {
    value = std::numeric_limits<double>::infinity();
    return true;
  }
  if (t == "-inf") {
    value = -std::numeric_limits<double>::infinity();
    return true;
  }
  const char* first = t.data();
  if (*first == '+') ++first;
  const std::from_chars_result r = std::from_chars(first, t.data() + t.size(), value);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

std::string at_line(const std::string& path, std::size_t line) { return path + ":" + std::to_string(line) + ": "; }

using Json = nlohmann::json;

/// Typed access to validation.json members with messages naming file and key.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ReportIoError(file_ + ": " + key + ": " + what);
  }
  const Json* find(const Json& object, const std::string& name) const {
    const auto it = object.find(name);
    return it == object.end() ? nullptr : &*it;
  }
  std::string string(const Json& object, const std::string& key, const std::string& name, bool required,
                     const std::string& fallback = "") const {
    const Json* v = find(object, name);
    if (v == nullptr) {
      if (required) fail(key + "." + name, "missing (a string is required)");
      return fallback;
    }
    if (!v->is_string()) fail(key + "." + name, "expected a string, got " + v->dump());
    return v->get<std::string>();
  }
  /// A number; JSON null reads as NaN (NaN is written as null, as in manifest.json).
  std::optional<double> number(const Json& object, const std::string& key, const std::string& name,
                               bool required) const {
    const Json* v = find(object, name);
    if (v == nullptr) {
      if (required) fail(key + "." + name, "missing (a number is required)");
      return std::nullopt;
    }
    if (v->is_null()) return kNaN;
    if (!v->is_number()) fail(key + "." + name, "expected a number, got " + v->dump());
    return v->get<double>();
  }
  std::vector<double> numbers(const Json& array, const std::string& key) const {
    if (!array.is_array()) fail(key, "expected an array of numbers");
    std::vector<double> out;
    out.reserve(array.size());
    for (std::size_t i = 0; i < array.size(); ++i) {
      const Json& v = array[i];
      if (v.is_null())
        out.push_back(kNaN);
      else if (v.is_number())
        out.push_back(v.get<double>());
      else
        fail(key + "[" + std::to_string(i) + "]", "expected a number, got " + v.dump());
    }
    return out;
  }

 private:
  std::string file_;
};

ValidationCheck read_check(const JsonReader& r, const Json& j, const std::string& key) {
  if (!j.is_object()) r.fail(key, "expected an object");
  ValidationCheck c;
  c.name = r.string(j, key, "name", true);
  c.quantity = r.string(j, key, "quantity", false);
  c.unit = r.string(j, key, "unit", false);
  c.source = r.string(j, key, "source", false);
  c.error_kind = r.string(j, key, "error_kind", false, "absolute");
  if (c.error_kind != "absolute" && c.error_kind != "relative")
    r.fail(key + ".error_kind", "got \"" + c.error_kind + "\", expected \"absolute\" or \"relative\"");
  c.expected = *r.number(j, key, "expected", true);
  c.measured = *r.number(j, key, "measured", true);
  c.tolerance = *r.number(j, key, "tolerance", true);
  if (const std::optional<double> e = r.number(j, key, "error", false)) {
    c.error = *e;
  } else if (c.error_kind == "relative") {
    c.error = (c.measured - c.expected) / std::abs(c.expected);
  } else {
    c.error = c.measured - c.expected;
  }
  if (const Json* p = r.find(j, "pass")) {
    if (!p->is_boolean()) r.fail(key + ".pass", "expected true or false, got " + p->dump());
    c.pass = p->get<bool>();
  } else {
    c.pass = std::abs(c.error) <= c.tolerance;  // false for NaN
  }
  return c;
}

ReferenceCurve read_curve(const JsonReader& r, const Json& j, const std::string& key,
                          const std::string& run_directory) {
  if (!j.is_object()) r.fail(key, "expected an object");
  ReferenceCurve c;
  c.name = r.string(j, key, "name", true);
  c.x_label = r.string(j, key, "x_label", true);
  c.y_label = r.string(j, key, "y_label", true);
  c.reference_label = r.string(j, key, "reference_label", false, "reference");
  c.measured_label = r.string(j, key, "measured_label", false);
  c.source = r.string(j, key, "source", false);
  c.against = r.string(j, key, "against", false);
  c.x_scale = r.number(j, key, "x_scale", false).value_or(1.0);
  c.x_offset = r.number(j, key, "x_offset", false).value_or(0.0);
  c.y_scale = r.number(j, key, "y_scale", false).value_or(1.0);
  c.y_offset = r.number(j, key, "y_offset", false).value_or(0.0);
  c.x_min = r.number(j, key, "x_min", false);
  c.x_max = r.number(j, key, "x_max", false);
  const Json* x = r.find(j, "x");
  const Json* y = r.find(j, "y");
  const std::string csv = r.string(j, key, "csv", false);
  if (!csv.empty()) {
    if (x != nullptr || y != nullptr) r.fail(key, "give either \"csv\" or \"x\" and \"y\", not both");
    const std::string x_column = r.string(j, key, "x_column", true);
    const std::string y_column = r.string(j, key, "y_column", true);
    fs::path path(csv);
    if (path.is_relative()) path = fs::path(run_directory) / path;
    const NumericTable table = read_numeric_csv(path.lexically_normal().string());
    const auto column = [&](const std::string& name, const std::string& field) {
      const auto it = std::find(table.names.begin(), table.names.end(), name);
      if (it == table.names.end()) r.fail(key + "." + field, "column \"" + name + "\" is not in " + path.string());
      return static_cast<std::size_t>(it - table.names.begin());
    };
    const std::size_t xc = column(x_column, "x_column");
    const std::size_t yc = column(y_column, "y_column");
    for (const std::vector<double>& row : table.rows) {
      c.x.push_back(row[xc]);
      c.y.push_back(row[yc]);
    }
  } else {
    if (x == nullptr || y == nullptr)
      r.fail(key, "give the reference as \"x\" and \"y\" arrays or as \"csv\" with \"x_column\" and \"y_column\"");
    c.x = r.numbers(*x, key + ".x");
    c.y = r.numbers(*y, key + ".y");
    if (c.x.size() != c.y.size())
      r.fail(key, "\"x\" has " + std::to_string(c.x.size()) + " values, \"y\" " + std::to_string(c.y.size()));
  }
  if (c.x.empty() && c.against.empty()) r.fail(key, "no reference points and no \"against\" column: nothing to plot");
  return c;
}

std::map<std::string, std::string> products_of(const snapshot::RunDirectory& run) {
  std::map<std::string, std::string> files;
  for (const auto& [key, value] : run.info.products) files[key] = value;
  return files;
}

/// Step number of "step_NNNNNN.png" / "step_NNNNNN.vtp", -1 for other names.
int step_of(const std::string& file_name) {
  if (file_name.rfind("step_", 0) != 0) return -1;
  const std::size_t dot = file_name.find('.');
  int step = -1;
  const char* first = file_name.data() + 5;
  const char* last = file_name.data() + (dot == std::string::npos ? file_name.size() : dot);
  const std::from_chars_result r = std::from_chars(first, last, step);
  return r.ec == std::errc() && r.ptr == last ? step : -1;
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else if (ch != '\r' || i + 1 != line.size()) {
      field += ch;
    }
  }
  fields.push_back(std::move(field));
  return fields;
}

std::string csv_field(const std::string& text) {
  const bool needs = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!needs) return text;
  std::string q = "\"";
  for (const char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

NumericTable read_numeric_csv(const std::string& path) {
  const std::vector<std::string> lines = lines_of(read_bytes(path));
  NumericTable table;
  bool header = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string t = trim(lines[i]);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields = split_csv_line(lines[i]);
    if (!header) {
      for (std::string& f : fields) f = trim(f);
      table.names = std::move(fields);
      header = true;
      continue;
    }
    if (fields.size() != table.names.size())
      throw ReportIoError(at_line(path, i + 1) + std::to_string(fields.size()) + " values, expected " +
                          std::to_string(table.names.size()) + " (as in the header)");
    std::vector<double> row(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (!parse_number(fields[c], row[c]))
        throw ReportIoError(at_line(path, i + 1) + "column " + std::to_string(c + 1) + " (" + table.names[c] + "): \"" +
                            fields[c] + "\" is not a number");
    table.rows.push_back(std::move(row));
  }
  if (!header) throw ReportIoError(path + ": no header line");
  return table;
}

std::vector<SectionRow> read_sections_csv(const std::string& path) {
  const std::vector<std::string> lines = lines_of(read_bytes(path));
  std::vector<SectionRow> rows;
  if (lines.empty()) throw ReportIoError(path + ": empty file, expected a header");
  const std::vector<std::string> header = split_csv_line(lines[0]);
  const std::vector<std::string> wanted{"step", "time", "body", "strip", "y", "chord", "Cl", "Cd", "Cm"};
  std::vector<std::size_t> at;
  for (const std::string& w : wanted) {
    const auto it = std::find(header.begin(), header.end(), w);
    if (it == header.end()) throw ReportIoError(at_line(path, 1) + "no column \"" + w + "\" in the header");
    at.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const std::vector<std::string> f = split_csv_line(lines[i]);
    if (f.size() != header.size()) {
      // A row cut short by a kill is the last line (the table is appended, like loads.csv).
      if (i + 1 == lines.size()) break;
      throw ReportIoError(at_line(path, i + 1) + std::to_string(f.size()) + " values, expected " +
                          std::to_string(header.size()) + " (as in the header)");
    }
    SectionRow r;
    double v[9];
    for (std::size_t k = 0; k < wanted.size(); ++k) {
      if (k == 2) continue;
      if (!parse_number(f[at[k]], v[k]))
        throw ReportIoError(at_line(path, i + 1) + "column " + wanted[k] + ": \"" + f[at[k]] + "\" is not a number");
    }
    r.step = static_cast<int>(v[0]);
    r.time = v[1];
    r.body = f[at[2]];
    r.strip = static_cast<int>(v[3]);
    r.y = v[4];
    r.chord = v[5];
    r.cl = v[6];
    r.cd = v[7];
    r.cm = v[8];
    rows.push_back(std::move(r));
  }
  return rows;
}

Validation read_validation(const std::string& path, const std::string& run_directory) {
  const std::string text = read_bytes(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ReportIoError(path + ": not valid JSON: " + e.what());
  }
  const JsonReader r(path);
  if (!j.is_object()) r.fail("(top level)", "expected an object");
  const std::optional<double> version = r.number(j, "", "schema_version", true);
  if (!(*version >= 1.0) || *version != std::floor(*version)) r.fail("schema_version", "expected a positive integer");
  if (*version > kValidationSchemaVersion)
    r.fail("schema_version", "version " + std::to_string(static_cast<int>(*version)) +
                                 " is newer than this upanel reads (" + std::to_string(kValidationSchemaVersion) +
                                 "); update upanel");
  Validation v;
  v.file = path;
  if (const Json* checks = r.find(j, "checks")) {
    if (!checks->is_array()) r.fail("checks", "expected an array");
    for (std::size_t i = 0; i < checks->size(); ++i)
      v.checks.push_back(read_check(r, (*checks)[i], "checks[" + std::to_string(i) + "]"));
  }
  if (const Json* curves = r.find(j, "curves")) {
    if (!curves->is_array()) r.fail("curves", "expected an array");
    for (std::size_t i = 0; i < curves->size(); ++i)
      v.curves.push_back(read_curve(r, (*curves)[i], "curves[" + std::to_string(i) + "]", run_directory));
  }
  return v;
}

RunData read_run_data(const std::string& directory) {
  RunData d;
  d.directory = fs::absolute(directory).lexically_normal().string();
  while (d.directory.size() > 1 && d.directory.back() == '/') d.directory.pop_back();
  d.run = snapshot::read_run_directory(d.directory);
  const fs::path dir(d.directory);
  const std::map<std::string, std::string> files = products_of(d.run);
  const auto product = [&](const std::string& key, const std::string& fallback) -> std::string {
    const auto it = files.find(key);
    if (it != files.end()) return (dir / it->second).lexically_normal().string();
    if (fallback.empty()) return "";
    const fs::path p = dir / fallback;
    return fs::exists(p) ? p.string() : "";
  };

  if (const std::string sections = product("sections", ""); !sections.empty() && fs::exists(sections))
    d.sections = read_sections_csv(sections);
  if (const std::string probes = product("probes", ""); !probes.empty() && fs::exists(probes)) {
    try {
      d.probes = snapshot::read_loads_csv(probes);
    } catch (const std::exception& e) {
      throw ReportIoError(e.what());
    }
  }
  // validation.json is written by the app for cases that declare references; it may or may
  // not be listed in "files".
  if (const std::string validation = product("validation", "validation.json"); !validation.empty())
    d.validation = read_validation(validation, d.directory);

  // Step -> time from the snapshot list (frames are named after the snapshot's step).
  std::map<int, double> step_time;
  for (const auto& [time, file] : d.run.snapshots) step_time[step_of(fs::path(file).filename().string())] = time;
  if (!d.run.snapshots.empty()) d.last_snapshot = (dir / d.run.snapshots.back().second).lexically_normal().string();

  // Views: files.frames (the single-view layout) and files."frames.NAME", in manifest order;
  // an empty path is a product a later render replaced.
  const auto read_frames = [&](const std::string& frames) {
    std::vector<Frame> out;
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(frames))
      if (e.is_regular_file() && e.path().extension() == ".png") names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    for (const std::string& n : names) {
      Frame f;
      f.path = (fs::path(frames) / n).string();
      f.step = step_of(n);
      const auto it = step_time.find(f.step);
      f.time = it == step_time.end() ? kNaN : it->second;
      out.push_back(std::move(f));
    }
    return out;
  };
  for (const auto& [key, value] : d.run.info.products) {
    if (value.empty() || (key != "frames" && key.rfind("frames.", 0) != 0)) continue;
    const std::string frames = product(key, "");
    if (frames.empty() || !fs::is_directory(frames)) continue;
    RenderedView v;
    v.name = key == "frames" ? "" : key.substr(7);
    v.frames = read_frames(frames);
    if (v.frames.empty() && !v.name.empty()) continue;
    const std::string animation_key = v.name.empty() ? "animation" : "animation." + v.name;
    if (files.count(animation_key) && !files.at(animation_key).empty())
      if (const std::string video = product(animation_key, ""); fs::is_regular_file(video)) {
        v.video = video;
        v.video_bytes = fs::file_size(video);
      }
    d.views.push_back(std::move(v));
  }
  if (!d.views.empty()) {
    d.frames = d.views.front().frames;
    d.video = d.views.front().video;
    d.video_bytes = d.views.front().video_bytes;
  }
  return d;
}

}  // namespace upanel::report
