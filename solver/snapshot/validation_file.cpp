// validation.json, written and read in one place.
#include "solver/snapshot/validation_file.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::snapshot {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Json = nlohmann::json;

/// Typed access to validation.json members with messages naming file and key.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw IoError(file_ + ": " + key + ": " + what);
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
    if (const std::string why = outside_run_directory(run_directory, csv); !why.empty()) r.fail(key + ".csv", why);
    const fs::path path = fs::path(run_directory) / csv;
    c.csv = csv;
    c.x_column = x_column;
    c.y_column = y_column;
    try {
      const CsvTable table = read_csv(path.lexically_normal().string());
      const auto column = [&](const std::string& name, const std::string& field) {
        const int at = table.column(name);
        if (at < 0) r.fail(key + "." + field, "column \"" + name + "\" is not in " + path.string());
        return at;
      };
      const int xc = column(x_column, "x_column");
      const int yc = column(y_column, "y_column");
      for (const CsvRow& row : table.rows) {
        c.x.push_back(table.number(row, xc));
        c.y.push_back(table.number(row, yc));
      }
    } catch (const CsvError& e) {
      throw IoError(e.what());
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

/// A number as JSON; NaN and infinities as null (as in manifest.json).
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

void write_validation(const std::string& run_directory, const Validation& validation) {
  Json doc;
  doc["schema_version"] = kValidationSchemaVersion;
  doc["checks"] = Json::array();
  doc["curves"] = Json::array();
  for (const ValidationCheck& v : validation.checks) {
    Json c;
    c["name"] = v.name;
    c["quantity"] = v.quantity;
    if (!v.unit.empty()) c["unit"] = v.unit;
    c["expected"] = number(v.expected);
    c["measured"] = number(v.measured);
    c["error"] = number(v.error);
    c["error_kind"] = v.error_kind;
    c["tolerance"] = number(v.tolerance);
    c["pass"] = v.pass;
    c["source"] = v.source;
    doc["checks"].push_back(c);
  }
  for (const ReferenceCurve& v : validation.curves) {
    Json c;
    c["name"] = v.name;
    c["x_label"] = v.x_label;
    c["y_label"] = v.y_label;
    c["reference_label"] = v.reference_label;
    if (!v.measured_label.empty()) c["measured_label"] = v.measured_label;
    c["source"] = v.source;
    if (!v.csv.empty()) {
      c["csv"] = v.csv;
      c["x_column"] = v.x_column;
      c["y_column"] = v.y_column;
    } else {
      c["x"] = Json::array();
      c["y"] = Json::array();
      for (const double x : v.x) c["x"].push_back(number(x));
      for (const double y : v.y) c["y"].push_back(number(y));
    }
    c["against"] = v.against;
    c["x_scale"] = number(v.x_scale);
    c["x_offset"] = number(v.x_offset);
    c["y_scale"] = number(v.y_scale);
    c["y_offset"] = number(v.y_offset);
    if (v.x_min) c["x_min"] = *v.x_min;
    if (v.x_max) c["x_max"] = *v.x_max;
    doc["curves"].push_back(c);
  }
  write_file_atomic((fs::path(run_directory) / kValidationFile).string(), doc.dump(2) + "\n");
  record_products(run_directory, {{"validation", kValidationFile}});
}

Validation read_validation(const std::string& path, const std::string& run_directory) {
  const std::string text = read_file(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw IoError(path + ": not valid JSON: " + e.what());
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

}  // namespace upanel::snapshot
