// Reading mechanics of the case module (yaml_reader.hpp).
#include "solver/case_file/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "common/text.hpp"

namespace upanel::case_file {

namespace {

/// Shown values are cut to this many characters so one bad list does not flood the message.
constexpr std::size_t kMaxShownValue = 48;

/// Compact one-line flow rendering of a node, for messages.
void render_flow(const YAML::Node& n, std::string& out) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: out += n.Scalar(); break;
    case YAML::NodeType::Sequence: {
      out += "[";
      bool first = true;
      for (const YAML::Node& e : n) {
        if (!first) out += ", ";
        first = false;
        render_flow(e, out);
        if (out.size() > kMaxShownValue) break;
      }
      out += "]";
      break;
    }
    case YAML::NodeType::Map: {
      out += "{";
      bool first = true;
      for (auto it = n.begin(); it != n.end(); ++it) {
        if (!first) out += ", ";
        first = false;
        render_flow(it->first, out);
        out += ": ";
        render_flow(it->second, out);
        if (out.size() > kMaxShownValue) break;
      }
      out += "}";
      break;
    }
    default: break;
  }
}

}  // namespace

std::string join_key(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string join_index(const std::string& parent, std::size_t i) { return parent + "[" + std::to_string(i) + "]"; }

/// True when `prefix` is `path` or one of its ancestors ("a.b" for "a.b", "a.b.c", "a.b[0]").
bool is_path_prefix(const std::string& prefix, const std::string& path) {
  if (path.size() < prefix.size() || path.compare(0, prefix.size(), prefix) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

std::string shorten(std::string s) {
  if (s.size() > kMaxShownValue) s = s.substr(0, kMaxShownValue - 3) + "...";
  return s;
}

/// How a found value is named in "got X, expected Y" messages.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "an empty value";
  std::string flow;
  render_flow(n, flow);
  if (n.IsScalar()) return "'" + shorten(flow) + "'";
  if (n.IsSequence()) return n.size() == 0 ? "an empty list" : "a list " + shorten(flow);
  return n.size() == 0 ? "an empty map" : "a map " + shorten(flow);
}

std::string quote_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string describe_limits(const Limits& l) {
  std::string s;
  if (l.lo > -kInf && l.hi < kInf) {
    s = "in " + std::string(l.lo_open ? "(" : "[") + format_number(l.lo) + ", " + format_number(l.hi) +
        (l.hi_open ? ")" : "]");
  } else if (l.lo > -kInf) {
    s = std::string(l.lo_open ? "> " : ">= ") + format_number(l.lo);
  } else if (l.hi < kInf) {
    s = std::string(l.hi_open ? "< " : "<= ") + format_number(l.hi);
  } else {
    s = "a finite number";
  }
  if (*l.unit) s += std::string(" [") + l.unit + "]";
  if (*l.why) s += std::string(" (") + l.why + ")";
  return s;
}

std::optional<double> read_number(Diagnostics& d, const Item& it, const Limits& limits) {
  double v = 0.0;
  if (!it.node.IsScalar() || !YAML::convert<double>::decode(it.node, v)) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a number");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    d.report(it.mark, it.field, "got " + it.node.Scalar() + ", expected a finite number");
    return std::nullopt;
  }
  if (!limits.contains(v)) {
    // As written when short; a number written with hundreds of digits is shown in short form.
    const std::string got = it.node.Scalar().size() <= 24 ? it.node.Scalar() : format_sig(v, 6);
    // A physical bound (one with a reason) is named only when it is the side exceeded: "got -1,
    // expected > 0 [m]" reads better than the whole interval with a reason that does not apply.
    Limits shown = limits;
    if (*limits.why) {
      const bool below = limits.lo_open ? !(v > limits.lo) : !(v >= limits.lo);
      if (below) {
        shown.hi = kInf;
        shown.why = "";
      } else {
        shown.lo = -kInf;
      }
    }
    d.report(it.mark, it.field, "got " + got + ", expected " + describe_limits(shown));
    return std::nullopt;
  }
  return v;
}

std::optional<int> read_int(Diagnostics& d, const Item& it, int minimum) {
  long long v = 0;
  if (!it.node.IsScalar() || !YAML::convert<long long>::decode(it.node, v) || v > std::numeric_limits<int>::max() ||
      v < std::numeric_limits<int>::min()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected an integer");
    return std::nullopt;
  }
  if (v < minimum) {
    d.report(it.mark, it.field, "got " + it.node.Scalar() + ", expected an integer >= " + std::to_string(minimum));
    return std::nullopt;
  }
  return static_cast<int>(v);
}

std::optional<bool> read_bool(Diagnostics& d, const Item& it) {
  bool v = false;
  if (!it.node.IsScalar() || !YAML::convert<bool>::decode(it.node, v)) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected true or false");
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> read_string(Diagnostics& d, const Item& it, const std::string& what) {
  if (!it.node.IsScalar()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected " + what);
    return std::nullopt;
  }
  return it.node.Scalar();
}

bool is_valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::optional<std::string> read_name(Diagnostics& d, const Item& it) {
  std::optional<std::string> s = read_string(d, it, "a name");
  if (!s) return std::nullopt;
  if (!is_valid_name(*s)) {
    d.report(it.mark, it.field,
             "got '" + shorten(*s) + "', expected a name of letters, digits, '_' and '-' (it is used in file names)");
    return std::nullopt;
  }
  if (s->size() > kMaxNameLength) {
    d.report(it.mark, it.field,
             "got '" + shorten(*s) + "' (" + std::to_string(s->size()) + " characters), expected at most " +
                 std::to_string(kMaxNameLength) +
                 " (names make file names, runs/NAME and the report's NAME_BODY_COEF.csv, which file systems "
                 "limit to 255 bytes)");
    return std::nullopt;
  }
  return s;
}

/// One of a fixed set of words; a near miss gets a suggestion.
std::optional<std::string> read_choice(Diagnostics& d, const Item& it, const std::vector<std::string>& choices,
                                       const char* what) {
  std::optional<std::string> s = read_string(d, it, "one of: " + quote_list(choices));
  if (!s) return std::nullopt;
  if (std::find(choices.begin(), choices.end(), *s) != choices.end()) return s;
  std::string msg = "got '" + shorten(*s) + "', expected " + (*what ? std::string(what) + " " : "") +
                    "one of: " + quote_list(choices);
  const std::string guess = closest(*s, choices);
  if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
  d.report(it.mark, it.field, msg);
  return std::nullopt;
}

InputProblem malformed_yaml(const YAML::Exception& e, const std::string& source, const std::string& text,
                            const std::string& what) {
  InputProblem p;
  p.file = source;
  if (!e.mark.is_null()) {
    p.line = e.mark.line + 1;
    p.column = e.mark.column + 1;
  }
  p.message = "malformed YAML: " + e.msg;
  if (dynamic_cast<const YAML::DeepRecursion*>(&e) != nullptr) {
    p.message = "malformed YAML: nested deeper than " +
                std::to_string(dynamic_cast<const YAML::DeepRecursion&>(e).depth()) +
                " levels, the most the YAML reader follows; expected " + what + " (a few levels of maps and lists)";
  } else if (p.line > 0) {
    // A tab in a line's indentation is the usual cause of block-structure errors there.
    std::size_t at = 0;
    for (int l = 1; l < p.line && at != std::string::npos; ++l) {
      at = text.find('\n', at);
      if (at != std::string::npos) ++at;
    }
    const std::size_t end = at == std::string::npos ? at : text.find('\n', at);
    const std::string line = at == std::string::npos ? "" : text.substr(at, end == std::string::npos ? end : end - at);
    const std::size_t indent_end = line.find_first_not_of(" \t");
    if (line.substr(0, indent_end).find('\t') != std::string::npos)
      p.message += " (this line is indented with a tab: YAML indents with spaces only)";
  }
  return p;
}

Item element(const Item& list, const YAML::Node& e, std::size_t i) {
  return Item{e, e.Mark().is_null() ? list.mark : e.Mark(), join_index(list.field, i)};
}

std::optional<Eigen::Vector3d> read_vec3(Diagnostics& d, const Item& it, const Limits& limits) {
  if (!it.node.IsSequence() || it.node.size() != 3) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a list of 3 numbers" +
                 (*limits.unit ? std::string(" [") + limits.unit + "]" : ""));
    return std::nullopt;
  }
  Eigen::Vector3d v;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<double> c = read_number(d, element(it, it.node[i], i), limits);
    ok = ok && c.has_value();
    v(static_cast<Eigen::Index>(i)) = c.value_or(0.0);
  }
  if (!ok) return std::nullopt;
  return v;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// ---- Diagnostics

void Diagnostics::report(const YAML::Mark& mark, const std::string& field, std::string message) {
  InputProblem p;
  p.field = field;
  p.message = std::move(message);
  if (from_override(field, true)) {
    p.file = "--set";
  } else if (!mark.is_null()) {
    p.file = file_;
    p.line = mark.line + 1;
    p.column = mark.column + 1;
  } else if (from_override(field, false)) {
    p.file = "--set";  // a map the override created on the way to its key
  } else {
    p.file = file_;
  }
  problems_.push_back(std::move(p));
}

void Diagnostics::report_override(const std::string& override_text, std::string message) {
  InputProblem p;
  p.file = "--set";
  p.field = override_text;
  p.message = std::move(message);
  problems_.push_back(std::move(p));
}

void Diagnostics::report_in(const std::string& file, int line, int column, const std::string& field,
                            std::string message) {
  InputProblem p;
  p.file = file;
  p.line = line;
  p.column = column;
  p.field = field;
  p.message = std::move(message);
  problems_.push_back(std::move(p));
}

InputProblem Diagnostics::locate(const YAML::Mark& mark, const std::string& field) const {
  InputProblem p;
  p.field = field;
  if (from_override(field, true) || (mark.is_null() && from_override(field, false))) {
    p.file = "--set";
  } else {
    p.file = file_;
    if (!mark.is_null()) {
      p.line = mark.line + 1;
      p.column = mark.column + 1;
    }
  }
  return p;
}

std::vector<InputProblem> Diagnostics::take() {
  auto rank = [this](const InputProblem& p) { return p.file == "--set" ? 2 : p.file == file_ ? 0 : 1; };
  auto in_order = [&](const InputProblem& x, const InputProblem& y) {
    const int rx = rank(x), ry = rank(y);
    if (rx != ry) return rx < ry;
    if (rx == 2) return false;
    if (rx == 1 && x.file != y.file) return x.file < y.file;
    return std::pair(x.line, x.column) < std::pair(y.line, y.column);
  };
  const auto cross = problems_.begin() + static_cast<std::ptrdiff_t>(std::min(first_cross_check_, problems_.size()));
  std::stable_sort(problems_.begin(), cross, in_order);
  std::stable_sort(cross, problems_.end(), in_order);
  first_cross_check_ = static_cast<std::size_t>(-1);
  return std::move(problems_);
}

bool Diagnostics::failed(const std::string& field) const {
  return std::any_of(problems_.begin(), problems_.end(),
                     [&](const InputProblem& p) { return is_path_prefix(field, p.field); });
}

bool Diagnostics::from_override(const std::string& field, bool under) const {
  for (const AppliedOverride& o : overrides_)
    if (under ? is_path_prefix(o.field, field) : is_path_prefix(field, o.field)) return true;
  return false;
}

// ---- the echo

YAML::Node echo_number(double v) { return YAML::Node(format_number(v)); }
YAML::Node echo_int(long long v) { return YAML::Node(std::to_string(v)); }
YAML::Node echo_bool(bool v) { return YAML::Node(std::string(v ? "true" : "false")); }

YAML::Node echo_vec3(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(format_number(v(i)));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node echo_empty_list() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

namespace {
/// Marks a scalar of the echo as text to quote (a tag the emitter below drops).
constexpr const char* kQuotedTag = "!upanel-quoted";

void emit_node(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      if (n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginMap;
      for (auto it = n.begin(); it != n.end(); ++it) {
        e << YAML::Key << it->first.Scalar() << YAML::Value;
        emit_node(e, it->second);
      }
      e << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence: {
      // A list of maps or lists goes one item per line (each item may be in flow style).
      bool nested = false;
      for (const YAML::Node& item : n) nested = nested || item.IsMap() || item.IsSequence();
      if (n.Style() == YAML::EmitterStyle::Flow && !nested) e << YAML::Flow;
      e << YAML::BeginSeq;
      for (const YAML::Node& item : n) emit_node(e, item);
      e << YAML::EndSeq;
      break;
    }
    case YAML::NodeType::Scalar:
      if (n.Tag() == kQuotedTag) e << YAML::DoubleQuoted;
      e << n.Scalar();
      break;
    default: e << YAML::Null; break;
  }
}
}  // namespace

YAML::Node echo_text(const std::string& s) {
  YAML::Node n(s);
  n.SetTag(kQuotedTag);
  return n;
}

std::string emit_echo(const YAML::Node& echo) {
  YAML::Emitter e;
  e.SetIndent(2);
  emit_node(e, echo);
  return e.c_str();
}

// ---- MapView

MapView::MapView(Diagnostics& d, Item self, YAML::Node echo) : d_(d), self_(std::move(self)), echo_(std::move(echo)) {
  if (!self_.node.IsDefined() || self_.node.IsNull()) return;
  if (!self_.node.IsMap()) {
    d_.report(self_.mark, self_.field, "got " + describe(self_.node) + ", expected a map of keys");
    valid_ = false;
    return;
  }
  for (auto it = self_.node.begin(); it != self_.node.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    if (!key.IsScalar()) {
      d_.report(key.Mark().is_null() ? self_.mark : key.Mark(), self_.field,
                "got key " + describe(key) + ", expected a key name");
      continue;
    }
    const std::string name = key.Scalar();
    const std::string field = join_key(self_.field, name);
    const YAML::Mark key_mark = key.Mark().is_null() ? self_.mark : key.Mark();
    auto dup = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == name; });
    if (dup != entries_.end()) {
      std::string where =
          dup->key_mark.is_null() ? "" : " (first given at line " + std::to_string(dup->key_mark.line + 1) + ")";
      d_.report(key_mark, field, "duplicate key '" + name + "'" + where);
      continue;
    }
    // An empty value points at its key: yaml-cpp marks it at the start of the next line.
    const YAML::Mark value_mark = (value.IsNull() || value.Mark().is_null()) ? key_mark : value.Mark();
    entries_.push_back(Entry{name, key_mark, Item{value, value_mark, field}});
  }
}

MapView::~MapView() {
  for (const Entry& e : entries_)
    if (!e.consumed) d_.add_unechoed(e.value.field);
}

void MapView::check_keys(const std::vector<std::string>& allowed, const std::string& what) {
  for (Entry& e : entries_) {
    if (std::find(allowed.begin(), allowed.end(), e.key) != allowed.end()) continue;
    e.consumed = true;  // reported: there is no echo when there are problems
    std::string msg = "unknown key '" + e.key + "'" + (what.empty() ? "" : " " + what);
    const std::string guess = closest(e.key, allowed);
    if (!guess.empty())
      msg += ", did you mean '" + guess + "'?";
    else
      msg += "; valid keys: " + quote_list(allowed);
    d_.report(e.key_mark, e.value.field, msg);
  }
}

const MapView::Entry* MapView::find(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

MapView::Entry* MapView::find(const std::string& key) {
  for (Entry& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

std::optional<Item> MapView::get(const std::string& key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  return e->value;
}

std::optional<Item> MapView::require(const std::string& key, const std::string& hint) const {
  std::optional<Item> it = get(key);
  if (!it && valid_) d_.report(self_.mark, self_.field, "missing required key '" + key + "'" + hint);
  return it;
}

void MapView::consume(const std::string& key) {
  if (Entry* e = find(key)) e->consumed = true;
}

void MapView::echo(const std::string& key, const YAML::Node& value) {
  consume(key);
  echo_[key] = value;
}

YAML::Node MapView::echo_child(const std::string& key) {
  consume(key);
  return echo_[key];
}

void MapView::flow() { echo_.SetStyle(YAML::EmitterStyle::Flow); }

std::optional<double> MapView::number(const std::string& key, const Limits& limits) {
  const std::optional<Item> it = get(key);
  if (!it) return std::nullopt;
  consume(key);
  const std::optional<double> v = read_number(d_, *it, limits);
  if (v) echo(key, echo_number(*v));
  return v;
}

double MapView::number_or(const std::string& key, double fallback, const Limits& limits) {
  const double v = number(key, limits).value_or(fallback);
  echo(key, echo_number(v));
  return v;
}

std::optional<double> MapView::required_number(const std::string& key, const Limits& limits) {
  if (!require(key)) return std::nullopt;
  return number(key, limits);
}

int MapView::int_or(const std::string& key, int fallback, int minimum) {
  const std::optional<Item> it = get(key);
  const int v = it ? read_int(d_, *it, minimum).value_or(fallback) : fallback;
  echo(key, echo_int(v));
  return v;
}

std::optional<int> MapView::required_int(const std::string& key, int minimum) {
  const std::optional<Item> it = require(key);
  if (!it) return std::nullopt;
  consume(key);
  const std::optional<int> v = read_int(d_, *it, minimum);
  if (v) echo(key, echo_int(*v));
  return v;
}

bool MapView::bool_or(const std::string& key, bool fallback) {
  const std::optional<Item> it = get(key);
  const bool v = it ? read_bool(d_, *it).value_or(fallback) : fallback;
  echo(key, echo_bool(v));
  return v;
}

std::optional<Eigen::Vector3d> MapView::vec3(const std::string& key, const Limits& limits) {
  const std::optional<Item> it = get(key);
  if (!it) return std::nullopt;
  consume(key);
  const std::optional<Eigen::Vector3d> v = read_vec3(d_, *it, limits);
  if (v) echo(key, echo_vec3(*v));
  return v;
}

Eigen::Vector3d MapView::vec3_or(const std::string& key, const Eigen::Vector3d& fallback, const Limits& limits) {
  const Eigen::Vector3d v = vec3(key, limits).value_or(fallback);
  echo(key, echo_vec3(v));
  return v;
}

std::optional<std::string> MapView::text(const std::string& key, const std::string& what) {
  const std::optional<Item> it = get(key);
  if (!it) return std::nullopt;
  consume(key);
  const std::optional<std::string> v = read_string(d_, *it, what);
  if (v) echo(key, echo_text(*v));
  return v;
}

std::string MapView::text_or(const std::string& key, const std::string& fallback, const std::string& what) {
  const std::string v = text(key, what).value_or(fallback);
  echo(key, echo_text(v));
  return v;
}

std::optional<std::string> MapView::name(const std::string& key, bool required) {
  const std::optional<Item> it = required ? require(key) : get(key);
  if (!it) return std::nullopt;
  consume(key);
  const std::optional<std::string> v = read_name(d_, *it);
  if (v) echo(key, YAML::Node(*v));
  return v;
}

// ---- NameRegistry

void NameRegistry::add(Diagnostics& d, const std::string& name, const Item& at) {
  if (name.empty()) return;
  const auto dup = std::find_if(seen_.begin(), seen_.end(), [&](const auto& s) { return s.first == name; });
  if (dup != seen_.end())
    d.report(at.mark, at.field,
             "duplicate " + what_ + " name '" + name + "'" + (owner_.empty() ? "" : " in " + owner_) +
                 (dup->second > 0 ? " (first at line " + std::to_string(dup->second) + ")" : ""));
  seen_.emplace_back(name, at.mark.is_null() ? 0 : at.mark.line + 1);
}

}  // namespace upanel::case_file
