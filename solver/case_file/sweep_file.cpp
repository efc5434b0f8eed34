// Sweep files (docs/sweeps.md): the case, the swept keys with their values or ranges, the
// fixed overrides, and the engines' settings.
#include "solver/case_file/sweep_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/case_file/yaml_reader.hpp"

namespace upanel::case_file {

namespace fs = std::filesystem;

namespace {

/// Splits "v1,v2,..." at commas outside brackets, braces and quotes ("[1,2,3],[4,5,6]" is two).
std::vector<std::string> split_values(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (const char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(trim(cur));
  return out;
}

/// A value node as the YAML text of one --set value: scalars as written, lists and maps in
/// flow style.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

/// True when `n` is a map with the keys of a range (from, to, and count or step).
bool looks_like_range(const YAML::Node& n) { return n.IsMap() && n["from"] && n["to"]; }

/// The values of a range map; problems reported at its keys.
std::vector<std::string> read_range(Diagnostics& d, const Item& it) {
  MapView m(d, it, YAML::Node());
  m.check_keys({"from", "to", "count", "step"}, "for a range");
  const std::optional<double> from = m.required_number("from", kAnyNumber);
  const std::optional<double> to = m.required_number("to", kAnyNumber);
  const bool by_count = m.has("count");
  if (by_count == m.has("step")) {
    d.report(it.mark, it.field, "a range takes exactly one of count (values from..to) and step (from, from+step, ...)");
    return {};
  }
  double count = 0.0, step = 0.0;
  if (by_count) {
    const std::optional<int> c = m.required_int("count", 2);
    if (!c) return {};
    count = *c;
  } else {
    const std::optional<double> s = m.required_number("step", kAnyNumber);
    if (!s) return {};
    step = *s;
  }
  if (!from || !to) return {};
  std::string why;
  std::vector<std::string> values = range_values(*from, *to, count, step, by_count, why);
  if (!why.empty()) d.report(it.mark, it.field, why);
  return values;
}

/// The values of one swept key: a list of values, or a range.
std::vector<std::string> read_axis_values(Diagnostics& d, const Item& it) {
  if (looks_like_range(it.node)) return read_range(d, it);
  if (!it.node.IsSequence() || it.node.size() < 1) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) +
                 ", expected a list of values ([1, 2, 3]) or a range ({from: 0, to: 8, count: 5} or "
                 "{from: 0, to: 8, step: 2})");
    return {};
  }
  std::vector<std::string> values;
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item e = element(it, it.node[i], i);
    if (e.node.IsNull()) {
      d.report(e.mark, e.field, "an empty value; expected the value of this member");
      continue;
    }
    values.push_back(value_text(e.node));
  }
  if (values.size() > kMaxSweepMembers)
    d.report(it.mark, it.field,
             std::to_string(values.size()) + " values; at most " + std::to_string(kMaxSweepMembers) +
                 " members in one sweep (each is a run directory and a process)");
  return values;
}

/// The list of texts under `key` of `m` (none when absent); `what` names one element in
/// messages, `count` says how many are expected ("one per member", or "").
std::vector<std::string> read_text_list(Diagnostics& d, MapView& m, const std::string& key, const std::string& what,
                                        const std::string& count) {
  std::vector<std::string> out;
  const std::optional<Item> list = m.get(key);
  if (!list) return out;
  m.consume(key);
  if (!list->node.IsSequence()) {
    d.report(list->mark, list->field,
             "got " + describe(list->node) + ", expected a list of " + key + (count.empty() ? "" : ", " + count));
    return out;
  }
  for (std::size_t i = 0; i < list->node.size(); ++i)
    if (const std::optional<std::string> t = read_string(d, element(*list, list->node[i], i), what)) out.push_back(*t);
  return out;
}

/// A group `NAME: {zip: {PATH: values, ...}, labels: [...]}`: its keys zipped, one axis of the grid.
void read_group(Diagnostics& d, const Item& it, const std::string& name, std::vector<SweepAxis>& axes) {
  MapView g(d, it, YAML::Node());
  g.check_keys({"zip", "labels"}, "for a group of keys swept together");
  const std::optional<Item> zip = g.get("zip");
  g.consume("zip");
  if (!zip || !zip->node.IsMap() || zip->node.size() == 0) {
    d.report(it.mark, join_key(it.field, "zip"), "expected a map of case paths to their values, zipped");
    return;
  }
  const std::vector<std::string> labels = read_text_list(d, g, "labels", "a label", "one per member");
  const std::size_t first = axes.size();
  for (auto kv = zip->node.begin(); kv != zip->node.end(); ++kv) {
    if (!kv->first.IsScalar()) continue;
    const Item value{kv->second, kv->second.Mark().is_null() ? kv->first.Mark() : kv->second.Mark(),
                     join_key(zip->field, kv->first.Scalar())};
    axes.push_back(SweepAxis{kv->first.Scalar(), read_axis_values(d, value), name, labels});
    if (axes.back().values.size() != axes[first].values.size())
      d.report(value.mark, value.field,
               std::to_string(axes.back().values.size()) + " values; the keys of group '" + name +
                   "' are zipped, so each lists as many as the first (" + std::to_string(axes[first].values.size()) +
                   ")");
  }
  if (!labels.empty() && labels.size() != axes[first].values.size())
    d.report(it.mark, join_key(it.field, "labels"),
             std::to_string(labels.size()) + " labels for " + std::to_string(axes[first].values.size()) +
                 " members of group '" + name + "'; expected one label per member");
}

SweepFile read_sweep(Diagnostics& d, const Item& root, const fs::path& base) {
  SweepFile s;
  MapView top(d, root, YAML::Node());
  top.check_keys({"sweep"}, "in a sweep file (everything goes under sweep:)");
  const std::optional<Item> body = top.require("sweep");
  if (!body) return s;
  MapView m(d, *body, YAML::Node());
  m.check_keys({"case", "combine", "parameters", "set", "output", "engine", "jobs", "slurm"}, "for a sweep");
  if (const std::optional<std::string> c = m.text("case", "the path of the case file"); c) {
    fs::path p(*c);
    s.case_file = (p.is_absolute() ? p : base / p).lexically_normal().string();
  } else if (!m.has("case")) {
    (void)m.require("case", "the case file every member runs, e.g. case: ../04_flyby/case.yaml");
  }
  const std::optional<Item> combine = m.get("combine");
  if (combine) {
    m.consume("combine");
    if (const std::optional<std::string> w = read_choice(d, *combine, {"grid", "zip"}))
      s.combine = *w == "zip" ? SweepCombine::Zip : SweepCombine::Grid;
  }
  if (const std::optional<Item> params =
          m.require("parameters", "the swept keys, e.g. freestream.alpha_deg: [0, 4, 8]")) {
    m.consume("parameters");
    if (!params->node.IsMap() || params->node.size() == 0) {
      d.report(params->mark, params->field,
               "got " + describe(params->node) + ", expected a map of case paths to their values");
    } else {
      for (auto kv = params->node.begin(); kv != params->node.end(); ++kv) {
        if (!kv->first.IsScalar()) continue;
        const std::string path = kv->first.Scalar();
        const Item value{kv->second, kv->second.Mark().is_null() ? kv->first.Mark() : kv->second.Mark(),
                         join_key(params->field, path)};
        for (const SweepAxis& a : s.axes)
          if (a.path == path || (!a.group.empty() && a.group == path))
            d.report(kv->first.Mark(), value.field, "duplicate swept key '" + path + "'");
        if (value.node.IsMap() && value.node["zip"]) {
          read_group(d, value, path, s.axes);
          continue;
        }
        s.axes.push_back(SweepAxis{path, read_axis_values(d, value), "", {}});
      }
    }
  }
  if (const std::optional<Item> fixed = m.get("set")) {
    m.consume("set");
    if (!fixed->node.IsMap()) {
      d.report(fixed->mark, fixed->field,
               "got " + describe(fixed->node) + ", expected a map of case paths to the value every member takes");
    } else {
      for (auto kv = fixed->node.begin(); kv != fixed->node.end(); ++kv)
        if (kv->first.IsScalar()) s.fixed.push_back(kv->first.Scalar() + "=" + value_text(kv->second));
    }
  }
  if (const std::optional<std::string> o = m.text("output", "the sweep directory")) {
    fs::path p(*o);
    s.out_dir = (p.is_absolute() ? p : base / p).lexically_normal().string();
  }
  if (const std::optional<Item> e = m.get("engine")) {
    m.consume("engine");
    if (const std::optional<std::string> w = read_choice(d, *e, {"local", "slurm"})) s.engine = *w;
  }
  s.jobs = m.int_or("jobs", 0, 0);
  if (const std::optional<Item> sl = m.get("slurm")) {
    m.consume("slurm");
    MapView q(d, *sl, YAML::Node());
    q.check_keys({"partition", "time", "cpus_per_task", "memory", "options"}, "for slurm");
    s.slurm.partition = q.text_or("partition", "");
    s.slurm.time = q.text_or("time", "", "a time limit as sbatch takes it, e.g. \"00:30:00\" or \"2-00:00:00\"");
    s.slurm.cpus_per_task = q.int_or("cpus_per_task", 0, 1);
    s.slurm.memory = q.text_or("memory", "", "a memory size as sbatch --mem takes it, e.g. \"4G\"");
    s.slurm.options = read_text_list(d, q, "options", "an sbatch option such as \"--account=proj\"", "");
  }
  if (s.combine == SweepCombine::Zip)
    for (const SweepAxis& a : s.axes)
      if (a.values.size() != s.axes.front().values.size())
        d.report(body->mark, join_key(body->field, "parameters"),
                 "combine: zip takes the k-th value of every key, so each lists equally many: '" + a.path + "' has " +
                     std::to_string(a.values.size()) + ", '" + s.axes.front().path + "' has " +
                     std::to_string(s.axes.front().values.size()));
  return s;
}

}  // namespace

std::vector<std::string> range_values(double from, double to, double count, double step, bool by_count,
                                      std::string& why) {
  why.clear();
  std::vector<std::string> out;
  if (!std::isfinite(from) || !std::isfinite(to)) {
    why = "a range needs finite from and to";
    return out;
  }
  if (by_count) {
    if (!(count >= 2.0) || count > static_cast<double>(kMaxSweepMembers)) {
      why = "count " + format_sig(count) + ": expected 2 to " + std::to_string(kMaxSweepMembers) + " values";
      return out;
    }
    const int n = static_cast<int>(count);
    for (int k = 0; k < n; ++k) out.push_back(format_number(k == n - 1 ? to : from + (to - from) * k / (n - 1)));
    return out;
  }
  if (!(step != 0.0) || !std::isfinite(step) || (to - from) * step < 0.0) {
    why = "step " + format_sig(step) + ": expected a step that leads from " + format_sig(from) + " to " +
          format_sig(to) + (to >= from ? " (positive)" : " (negative)");
    return out;
  }
  const double n = std::floor((to - from) / step + 1e-9) + 1.0;
  if (n > static_cast<double>(kMaxSweepMembers)) {
    why = "the range gives " + format_sig(n) + " values; at most " + std::to_string(kMaxSweepMembers) +
          " members in one sweep";
    return out;
  }
  for (int k = 0; k < static_cast<int>(n); ++k) out.push_back(format_number(from + step * k));
  return out;
}

bool is_sweep_file(const std::string& path) {
  if (!input_file_problem(path).empty()) return false;
  try {
    const YAML::Node root = YAML::Load(read_file(path));
    return root.IsMap() && root["sweep"];
  } catch (const std::exception&) {
    return false;
  }
}

SweepFile read_sweep_file(const std::string& path) {
  if (const std::string why = input_file_problem(path); !why.empty())
    throw IoError("cannot read sweep file '" + path + "': " + why);
  std::error_code ec;
  return parse_sweep(read_file(path), path, fs::absolute(fs::path(path), ec).parent_path().string());
}

SweepFile parse_sweep(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  Diagnostics d(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(malformed_yaml(e, source_name, yaml_text, "a sweep file"));
  }
  SweepFile s;
  try {
    s = read_sweep(d, Item{root, root.Mark(), ""}, fs::path(base_dir));
  } catch (const YAML::Exception& e) {
    d.report(e.mark, "", std::string("could not read the sweep: ") + e.msg);
  }
  if (!d.empty()) throw InputError(d.take());
  s.source = source_name;
  return s;
}

SweepAxis sweep_axis_from_override(const std::string& text, bool* is_range) {
  if (is_range) *is_range = false;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(InputProblem{"--set", 0, 0, text,
                                  "expected PATH=v1,v2,... or PATH={from: 0, to: 8, count: 5}, e.g. "
                                  "freestream.alpha_deg=0,4,8"});
  SweepAxis axis{trim(text.substr(0, eq)), {}, "", {}};
  const std::string rhs = trim(text.substr(eq + 1));
  if (!rhs.empty() && rhs.front() == '{') {
    YAML::Node n;
    try {
      n = YAML::Load(rhs);
    } catch (const YAML::Exception& e) {
      throw InputError(InputProblem{"--set", 0, 0, text, "the value is not valid YAML: " + e.msg});
    }
    if (looks_like_range(n)) {
      if (is_range) *is_range = true;
      Diagnostics d("--set");
      axis.values = read_range(d, Item{n, YAML::Mark::null_mark(), axis.path});
      if (!d.empty()) {
        std::vector<InputProblem> problems = d.take();
        for (InputProblem& p : problems) {
          p.file = "--set";
          p.line = p.column = 0;
          p.field = text;
        }
        throw InputError(problems);
      }
      return axis;
    }
  }
  axis.values = split_values(rhs);
  for (const std::string& v : axis.values)
    if (v.empty()) throw InputError(InputProblem{"--set", 0, 0, text, "an empty value in the list"});
  if (axis.values.size() > kMaxSweepMembers)
    throw InputError(InputProblem{"--set", 0, 0, text,
                                  std::to_string(axis.values.size()) + " values; at most " +
                                      std::to_string(kMaxSweepMembers) + " members in one sweep"});
  return axis;
}

}  // namespace upanel::case_file
