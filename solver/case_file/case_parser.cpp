// Case files: YAML text (plus --set overrides) -> validated CaseFile and its resolved YAML echo.
//
// The schema is documented key by key in docs/case-format.md; keep the two in step. Reading
// never stops at the first problem: every reader reports into Diagnostics and carries on with
// a default, and parse_case throws one InputError with everything found.
#include "solver/case_file/case_parser.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

#include "solver/common/errors.hpp"
#include "solver/common/text.hpp"
#include "solver/geometry/rotor.hpp"
#include "solver/surface/surface.hpp"

namespace upanel::case_file {
namespace {

using solver::BodySpec;
using solver::ComponentSpec;
using solver::DownwashSpec;
using solver::MotionSpec;
using solver::Oscillation;
using solver::PathPoint;
using solver::Placement;
using solver::ProbeSpec;
using solver::ReferenceValues;
using solver::SolverOptions;
using solver::TimeSpec;
using solver::TrimSpec;
using solver::WakeOptions;

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;
/// Shown values are cut to this many characters so one bad list does not flood the message.
constexpr std::size_t kMaxShownValue = 48;
/// Station chords given with `planform: elliptic` must match the ellipse to this fraction of
/// the root chord: round-off of a printed value passes, a different number does not.
constexpr double kEllipticChordTolerance = 1e-9;

// ------------------------------------------------------------------------------------------
// Paths, values and where problems are

std::string join_key(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string join_index(const std::string& parent, std::size_t i) { return parent + "[" + std::to_string(i) + "]"; }

/// True when `prefix` is `path` or one of its ancestors ("a.b" for "a.b", "a.b.c", "a.b[0]").
bool is_path_prefix(const std::string& prefix, const std::string& path) {
  if (path.size() < prefix.size() || path.compare(0, prefix.size(), prefix) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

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

/// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions), case-insensitive:
/// "raduis" is one edit from "radius".
std::size_t edit_distance(const std::string& a_in, const std::string& b_in) {
  const std::string a = lower(a_in), b = lower(b_in);
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

/// The closest candidate within a length-dependent number of edits, or "".
std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::size_t allowed = word.size() <= 3 ? 1 : word.size() <= 6 ? 2 : word.size() / 3;
  std::string best;
  std::size_t best_d = allowed + 1;
  for (const std::string& c : candidates) {
    std::size_t dist = edit_distance(word, c);
    // A clipped or extended key ("far_field" for "far_field_ratio") is a near miss too.
    const std::string& shorter = word.size() < c.size() ? word : c;
    const std::string& longer = word.size() < c.size() ? c : word;
    if (shorter.size() >= 4 && lower(longer).rfind(lower(shorter), 0) == 0) dist = std::min<std::size_t>(dist, 1);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

/// One --set override, once applied: which field of the tree it replaced.
struct AppliedOverride {
  std::string text;   ///< as given on the command line
  std::string field;  ///< canonical path, e.g. "bodies[0].motion.velocity"
};

/// Collects problems and decides where each one is: in the file (line:column from the YAML
/// mark) or in a --set override (every field at or under an override's path comes from it).
class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : file_(std::move(file)) {}

  void report(const YAML::Mark& mark, const std::string& field, std::string message) {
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

  void report_override(const std::string& override_text, std::string message) {
    InputProblem p;
    p.file = "--set";
    p.field = override_text;
    p.message = std::move(message);
    problems_.push_back(std::move(p));
  }

  /// A problem inside another file the case refers to (a path table), at its own line:column.
  void report_in(const std::string& file, int line, int column, const std::string& field, std::string message) {
    InputProblem p;
    p.file = file;
    p.line = line;
    p.column = column;
    p.field = field;
    p.message = std::move(message);
    problems_.push_back(std::move(p));
  }

  /// Where a value is, as report() would name it (the message left empty).
  [[nodiscard]] InputProblem locate(const YAML::Mark& mark, const std::string& field) {
    report(mark, field, "");
    InputProblem p = std::move(problems_.back());
    problems_.pop_back();
    return p;
  }

  void add(InputProblem p) { problems_.push_back(std::move(p)); }
  void add_override(AppliedOverride o) { overrides_.push_back(std::move(o)); }
  [[nodiscard]] bool empty() const { return problems_.empty(); }
  [[nodiscard]] std::size_t count() const { return problems_.size(); }
  /// The problems of the case file in file order (line, column), then those of files it refers
  /// to (by file, then line), then those of --set overrides in their order.
  [[nodiscard]] std::vector<InputProblem> take() {
    auto rank = [this](const InputProblem& p) { return p.file == "--set" ? 2 : p.file == file_ ? 0 : 1; };
    std::stable_sort(problems_.begin(), problems_.end(), [&](const InputProblem& x, const InputProblem& y) {
      const int rx = rank(x), ry = rank(y);
      if (rx != ry) return rx < ry;
      if (rx == 2) return false;
      if (rx == 1 && x.file != y.file) return x.file < y.file;
      return std::pair(x.line, x.column) < std::pair(y.line, y.column);
    });
    return std::move(problems_);
  }

 private:
  /// under = true: `field` is at or below an override's path; false: above it.
  [[nodiscard]] bool from_override(const std::string& field, bool under) const {
    for (const AppliedOverride& o : overrides_)
      if (under ? is_path_prefix(o.field, field) : is_path_prefix(field, o.field)) return true;
    return false;
  }

  std::string file_;
  std::vector<AppliedOverride> overrides_;
  std::vector<InputProblem> problems_;
};

/// A value in the tree with its canonical field path and the mark to report it at.
struct Item {
  YAML::Node node;
  YAML::Mark mark;
  std::string field;
};

// ------------------------------------------------------------------------------------------
// Typed readers: report and return nullopt on a problem

/// Accepted interval of a number; the unit only decorates messages.
struct Limits {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  const char* unit = "";

  [[nodiscard]] bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
};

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
  return s;
}

constexpr Limits kLength{0.0, kInf, true, false, "m"};  // > 0
constexpr Limits kCoordinate{-kInf, kInf, false, false, "m"};
constexpr Limits kAngle{-kInf, kInf, false, false, "deg"};
constexpr Limits kHalfTurn{-90.0, 90.0, true, true, "deg"};  // sweep, dihedral, twist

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
    d.report(it.mark, it.field, "got " + it.node.Scalar() + ", expected " + describe_limits(limits));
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

std::optional<std::string> read_string(Diagnostics& d, const Item& it, const std::string& what = "a string") {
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
  return s;
}

/// One of a fixed set of words; a near miss gets a suggestion.
std::optional<std::string> read_choice(Diagnostics& d, const Item& it, const std::vector<std::string>& choices,
                                       const char* what = "") {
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

/// A map node with its keys checked: not a map, duplicate keys and unknown keys are reported.
class MapView {
 public:
  /// An empty value (`reference:` with nothing after it) is read as an empty map.
  MapView(Diagnostics& d, Item self) : d_(d), self_(std::move(self)) {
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

  /// Reports every key not in `allowed`; `what` names the map in the message ("for type 'sphere'").
  void check_keys(const std::vector<std::string>& allowed, const std::string& what = "") {
    for (const Entry& e : entries_) {
      if (std::find(allowed.begin(), allowed.end(), e.key) != allowed.end()) continue;
      std::string msg = "unknown key '" + e.key + "'" + (what.empty() ? "" : " " + what);
      const std::string guess = closest(e.key, allowed);
      if (!guess.empty())
        msg += ", did you mean '" + guess + "'?";
      else
        msg += "; valid keys: " + quote_list(allowed);
      d_.report(e.key_mark, e.value.field, msg);
    }
  }

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] bool has(const std::string& key) const { return find(key) != nullptr; }
  [[nodiscard]] const Item& self() const { return self_; }
  [[nodiscard]] std::string path(const std::string& key) const { return join_key(self_.field, key); }

  [[nodiscard]] std::optional<Item> get(const std::string& key) const {
    const Entry* e = find(key);
    if (!e) return std::nullopt;
    return e->value;
  }

  /// The value of a required key; reports it missing.
  [[nodiscard]] std::optional<Item> require(const std::string& key, const std::string& hint = "") const {
    std::optional<Item> it = get(key);
    if (!it && valid_) d_.report(self_.mark, self_.field, "missing required key '" + key + "'" + hint);
    return it;
  }

  [[nodiscard]] std::optional<double> number(const std::string& key, const Limits& limits) const {
    const std::optional<Item> it = get(key);
    return it ? read_number(d_, *it, limits) : std::nullopt;
  }
  [[nodiscard]] double number_or(const std::string& key, double fallback, const Limits& limits) const {
    return number(key, limits).value_or(fallback);
  }
  [[nodiscard]] std::optional<double> required_number(const std::string& key, const Limits& limits) const {
    const std::optional<Item> it = require(key);
    return it ? read_number(d_, *it, limits) : std::nullopt;
  }
  [[nodiscard]] int int_or(const std::string& key, int fallback, int minimum) const {
    const std::optional<Item> it = get(key);
    return it ? read_int(d_, *it, minimum).value_or(fallback) : fallback;
  }
  [[nodiscard]] bool bool_or(const std::string& key, bool fallback) const {
    const std::optional<Item> it = get(key);
    return it ? read_bool(d_, *it).value_or(fallback) : fallback;
  }
  [[nodiscard]] Eigen::Vector3d vec3_or(const std::string& key, const Eigen::Vector3d& fallback,
                                        const Limits& limits) const {
    const std::optional<Item> it = get(key);
    return it ? read_vec3(d_, *it, limits).value_or(fallback) : fallback;
  }

  [[nodiscard]] Diagnostics& diagnostics() const { return d_; }

 private:
  struct Entry {
    std::string key;
    YAML::Mark key_mark;
    Item value;
  };
  [[nodiscard]] const Entry* find(const std::string& key) const {
    for (const Entry& e : entries_)
      if (e.key == key) return &e;
    return nullptr;
  }

  Diagnostics& d_;
  Item self_;
  bool valid_ = true;
  std::vector<Entry> entries_;
};

// ------------------------------------------------------------------------------------------
// Airfoils

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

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
  if (!fs::is_regular_file(p, ec)) {
    d.report(
        it.mark, it.field,
        "airfoil file '" + p.string() + "' not found (got '" + shorten(*ref) +
            "'; expected a NACA designation like '0012' or an airfoil file, relative to the case file's directory)");
    return std::nullopt;
  }
  return p.string();
}

// ------------------------------------------------------------------------------------------
// The parsed case, with what the resolved YAML needs beyond CaseFile

const std::vector<std::string> kGeometryTypes = {"wing",       "sphere", "ellipsoid", "fuselage",
                                                 "revolution", "rotor",  "mesh"};
const std::vector<std::string> kSpacings = {"cosine", "uniform"};

struct ReferenceInput {
  std::optional<double> area, chord, span, velocity, density;
  std::optional<Eigen::Vector3d> moment_point;
  std::optional<ReferenceValues::VrefMode> velocity_mode;
};

const std::vector<std::string> kVelocityModes = {"body", "local"};
const char* velocity_mode_name(ReferenceValues::VrefMode m) {
  return m == ReferenceValues::VrefMode::Local ? "local" : "body";
}

struct ComponentInput {
  ComponentSpec spec;
  std::string type;          ///< geometry type as written: wing, sphere, ...
  Placement user_placement;  ///< as written (spec.placement has the centring shift applied)
  bool centered = false;     ///< sphere/ellipsoid: origin at the centre
  bool valid = false;        ///< geometry read without problems
  double radius = 0, a = 0, b = 0, length = 0, max_radius = 0, nose_fraction = 0, tail_fraction = 0;
  // type: rotor. The component stands for its blades: `blades` are what the body gets (named
  // blade1..N, placed at the hub placement turned by each blade's azimuth).
  geometry::RotorSpec rotor;
  std::vector<ComponentSpec> blades;
  std::optional<Item> direction_item;  ///< where `direction` is (or the geometry map), for motion checks
  [[nodiscard]] bool is_rotor() const { return type == "rotor"; }
};

struct BodyInput {
  BodySpec spec;
  YAML::Mark mark;       ///< of the body's map
  YAML::Mark name_mark;  ///< of its name value
  ReferenceInput reference;
  std::vector<ComponentInput> components;
  // Where the keys checked against other bodies and the time block are (when given).
  std::optional<Item> parent, placement, path, rotation, oscillations, trim;
  std::optional<Item> downwash, downwash_rotor;  ///< `downwash` and its `rotor` (resolved against the bodies)
  bool has_path = false;                         ///< 'path' or 'path_file' given (even if it had problems)
};

struct CaseInput {
  CaseFile spec;
  ReferenceInput reference;  ///< case-level keys as given
  std::vector<BodyInput> bodies;
  std::vector<std::optional<Item>> probe_bodies;  ///< output.probes[i].body, checked against the bodies
};

Eigen::Matrix3d rotation(const Eigen::Vector3d& attitude_deg) {
  return (Eigen::AngleAxisd(attitude_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(attitude_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(attitude_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Placement read_placement(Diagnostics& d, const std::optional<Item>& it) {
  Placement p;
  if (!it) return p;
  MapView m(d, *it);
  m.check_keys({"position", "attitude_deg"});
  p.position = m.vec3_or("position", p.position, kCoordinate);
  p.attitude_deg = m.vec3_or("attitude_deg", p.attitude_deg, kAngle);
  return p;
}

ReferenceInput read_reference(Diagnostics& d, const std::optional<Item>& it) {
  ReferenceInput r;
  if (!it) return r;
  MapView m(d, *it);
  m.check_keys({"area", "chord", "span", "moment_point", "velocity", "velocity_mode", "density"});
  r.area = m.number("area", {0.0, kInf, true, false, "m^2"});
  r.chord = m.number("chord", kLength);
  r.span = m.number("span", kLength);
  if (const std::optional<Item> mp = m.get("moment_point")) r.moment_point = read_vec3(d, *mp, kCoordinate);
  r.velocity = m.number("velocity", {0.0, kInf, false, false, "m/s"});
  if (const std::optional<Item> vm = m.get("velocity_mode"))
    if (const std::optional<std::string> s = read_choice(d, *vm, kVelocityModes))
      r.velocity_mode = *s == "local" ? ReferenceValues::VrefMode::Local : ReferenceValues::VrefMode::Body;
  r.density = m.number("density", {0.0, kInf, true, false, "kg/m^3"});
  return r;
}

geometry::Spacing spacing_of(const std::string& s) {
  return s == "uniform" ? geometry::Spacing::Uniform : geometry::Spacing::Cosine;
}
const char* spacing_name(geometry::Spacing s) { return s == geometry::Spacing::Uniform ? "uniform" : "cosine"; }

geometry::Spacing read_spacing(const MapView& m, const std::string& key, geometry::Spacing fallback) {
  const std::optional<Item> it = m.get(key);
  if (!it) return fallback;
  const std::optional<std::string> s = read_choice(m.diagnostics(), *it, kSpacings);
  return s ? spacing_of(*s) : fallback;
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

bool read_wing(const MapView& g, const fs::path& base_dir, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  geometry::WingSpec& w = out.spec.wing;
  w = geometry::WingSpec{};
  w.name = out.spec.name;

  std::string default_airfoil = geometry::WingStation{}.airfoil;
  if (const std::optional<Item> a = g.get("airfoil"))
    default_airfoil = read_airfoil(d, *a, base_dir).value_or(default_airfoil);
  w.mirror = g.bool_or("mirror", w.mirror);
  w.close_tips = g.bool_or("close_tips", w.close_tips);
  w.chordwise_panels = g.int_or("chordwise_panels", w.chordwise_panels, 2);
  w.chordwise_spacing = read_spacing(g, "chordwise_spacing", w.chordwise_spacing);
  w.spanwise_panels = g.int_or("spanwise_panels", w.spanwise_panels, 1);
  w.spanwise_spacing = read_spacing(g, "spanwise_spacing", w.spanwise_spacing);
  if (const std::optional<Item> p = g.get("planform"))
    if (const std::optional<std::string> s = read_choice(d, *p, {"linear", "elliptic"}))
      w.planform = *s == "elliptic" ? geometry::Planform::Elliptic : geometry::Planform::Stations;
  const bool elliptic = w.planform == geometry::Planform::Elliptic;

  if (const std::optional<Item> st = g.get("stations")) {
    for (const std::string& k : kPlanformKeys)
      if (g.has(k))
        d.report(
            g.get(k)->mark, g.path(k),
            "'" + k +
                "' cannot be combined with 'stations' (give the planform either by span and chord or by stations)");
    if (!st->node.IsSequence() || st->node.size() < 2) {
      d.report(st->mark, st->field,
               "got " + describe(st->node) + ", expected a list of at least 2 stations (root to tip)");
      return false;
    }
    std::vector<std::optional<Item>> given_chords;  // elliptic: checked against the ellipse below
    for (std::size_t i = 0; i < st->node.size(); ++i) {
      const Item si = element(*st, st->node[i], i);
      MapView s(d, si);
      s.check_keys(kStationKeys);
      geometry::WingStation ws;
      ws.airfoil = default_airfoil;
      ws.y = s.required_number("y", kCoordinate).value_or(static_cast<double>(i));
      ws.twist_deg = s.number_or("twist_deg", 0.0, kHalfTurn);
      ws.x_le = s.number_or("x_le", 0.0, kCoordinate);
      ws.z_le = s.number_or("z_le", 0.0, kCoordinate);
      if (const std::optional<Item> a = s.get("airfoil"))
        ws.airfoil = read_airfoil(d, *a, base_dir).value_or(ws.airfoil);
      const bool last = i + 1 == st->node.size();
      const Limits chord_limits{0.0, kInf, !last, false, "m"};  // only the tip may be pointed
      if (elliptic && i > 0) {
        ws.chord = -1.0;  // computed below from the ellipse; checked against a given value
        if (const std::optional<Item> c = s.get("chord")) ws.chord = read_number(d, *c, chord_limits).value_or(-1.0);
        given_chords.resize(i + 1);
        given_chords[i] = s.get("chord");
      } else {
        ws.chord = s.valid() ? s.required_number("chord", chord_limits).value_or(1.0) : 1.0;
      }
      if (i > 0 && s.has("y") && ws.y <= w.stations.back().y)
        d.report(s.get("y")->mark, join_key(si.field, "y"),
                 "got " + format_number(ws.y) + ", expected > " + format_number(w.stations.back().y) +
                     " (the previous station's y; stations go from root to tip)");
      if (i == 0 && (w.mirror || elliptic) && s.has("y") && ws.y != 0.0)
        d.report(s.get("y")->mark, join_key(si.field, "y"),
                 "got " + format_number(ws.y) + ", expected 0 (the root station of a " +
                     (elliptic ? "elliptic" : "mirrored") + " wing lies on the symmetry plane y = 0)");
      w.stations.push_back(ws);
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
      if (g.has("tip_chord"))
        d.report(g.get("tip_chord")->mark, g.path("tip_chord"),
                 "not used with planform: elliptic (the chord follows the ellipse to 0 at the tip)");
      tip_chord = 0.0;
    } else {
      tip_chord = g.number_or("tip_chord", tip_chord, {0.0, kInf, false, false, "m"});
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
    d.report(g.get("spanwise_panels")->mark, g.path("spanwise_panels"),
             "got " + std::to_string(w.spanwise_panels) +
                 ", expected an integer >= 2 (a mirrored wing with pointed tips needs a panel on each side)");
  return d.count() == before;
}

// ---- bodies of revolution

const std::vector<std::string> kRevolutionPanelKeys = {"axial_panels", "axial_spacing", "azimuthal_panels"};

std::vector<std::string> revolution_keys(const std::string& type) {
  std::vector<std::string> keys = {"type"};
  if (type == "sphere") keys.insert(keys.end(), {"radius", "centered"});
  if (type == "ellipsoid") keys.insert(keys.end(), {"a", "b", "centered"});
  if (type == "fuselage") keys.insert(keys.end(), {"length", "max_radius", "nose_fraction", "tail_fraction"});
  if (type == "revolution") keys.insert(keys.end(), {"profile"});
  keys.insert(keys.end(), kRevolutionPanelKeys.begin(), kRevolutionPanelKeys.end());
  keys.push_back("remesh");
  return keys;
}

// ---- remeshing and mesh files

const std::vector<std::string> kRemeshKeys = {"target_panels", "edge", "feature_angle_deg", "refine"};

/// A `remesh:` map into options; false (reported) when something is wrong.
bool read_remesh(Diagnostics& d, const Item& it, surface::RemeshOptions& o) {
  const std::size_t before = d.count();
  MapView m(d, it);
  m.check_keys(kRemeshKeys);
  if (!m.valid()) return false;
  o = surface::RemeshOptions{};
  const std::optional<Item> panels = m.get("target_panels");
  const std::optional<Item> edge = m.get("edge");
  if (panels && edge) {
    d.report(edge->mark, edge->field, "give either 'target_panels' or 'edge' (the target edge length), not both");
  } else if (panels) {
    o.target_panels = read_int(d, *panels, 4).value_or(0);
  } else if (edge) {
    o.target_edge = read_number(d, *edge, kLength).value_or(0.0);
  } else {
    d.report(it.mark, it.field, "missing required key 'target_panels' or 'edge' (how fine the remeshed surface is)");
  }
  o.feature_angle_deg = m.number_or("feature_angle_deg", o.feature_angle_deg, {0.0, 180.0, true, true, "deg"});
  if (const std::optional<Item> r = m.get("refine")) {
    if (!r->node.IsSequence()) {
      d.report(r->mark, r->field,
               "got " + describe(r->node) + ", expected a list of {box: [x0, y0, z0, x1, y1, z1], factor}");
    } else {
      for (std::size_t i = 0; i < r->node.size(); ++i) {
        const Item ri = element(*r, r->node[i], i);
        MapView rm(d, ri);
        rm.check_keys({"box", "factor"});
        if (!rm.valid()) continue;
        surface::RefineBox box;
        if (const std::optional<Item> b = rm.require("box")) {
          if (!b->node.IsSequence() || b->node.size() != 6) {
            d.report(b->mark, b->field,
                     "got " + describe(b->node) + ", expected 6 numbers [x0, y0, z0, x1, y1, z1] [m]");
          } else {
            for (std::size_t k = 0; k < 6; ++k) {
              const double v = read_number(d, element(*b, b->node[k], k), kCoordinate).value_or(0.0);
              (k < 3 ? box.lo : box.hi)(static_cast<Eigen::Index>(k % 3)) = v;
            }
            for (Eigen::Index k = 0; k < 3; ++k)
              if (box.hi(k) < box.lo(k)) {
                d.report(b->mark, b->field,
                         "got " + describe(b->node) + ", expected the min corner first: x1 >= x0, y1 >= y0, z1 >= z0");
                break;
              }
          }
        }
        box.factor = rm.required_number("factor", {0.0, kInf, true, false, ""}).value_or(1.0);
        o.refine.push_back(box);
      }
    }
  }
  return d.count() == before;
}

const std::vector<std::string> kMeshKeys = {"type", "file", "scale", "remesh"};

/// Mesh-file bodies: the file is read here, so a bad file is reported at its `file` key and
/// the reference values can be derived from the surface.
bool read_mesh(const MapView& g, const fs::path& base_dir, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  ComponentSpec& c = out.spec;
  c.mesh_scale = g.number_or("scale", 1.0, {0.0, kInf, true, false, ""});
  if (const std::optional<Item> r = g.get("remesh")) c.remesh = read_remesh(d, *r, c.remesh_options);
  const std::optional<Item> f = g.require("file", " (the surface file: .stl, .obj, .off or .ply)");
  if (!f) return false;
  const std::optional<std::string> file = read_string(d, *f, "a file path");
  if (!file) return false;
  fs::path path(*file);
  if (path.is_relative()) path = base_dir / path;
  path = path.lexically_normal();
  c.mesh_file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    d.report(f->mark, f->field,
             "mesh file '" + path.string() + "' not found (got '" + shorten(*file) +
                 "'; expected a .stl, .obj, .off or .ply file, relative to the case file's directory)");
    return false;
  }
  if (d.count() != before) return false;
  surface::SurfaceImportOptions options;
  options.scale = c.mesh_scale;
  options.component_name = c.name;
  try {
    c.surface = surface::import_surface(path.string(), options);
  } catch (const InputError& e) {
    for (const InputProblem& p : e.problems())
      d.report(f->mark, f->field, "mesh file '" + path.string() + "': " + p.message);
    return false;
  } catch (const IoError& e) {
    d.report(f->mark, f->field, std::string(e.what()));
    return false;
  }
  return true;
}

std::optional<Eigen::MatrixX2d> read_profile(Diagnostics& d, const Item& it) {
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
    const std::optional<double> r = read_number(d, element(row, row.node[1], 1), {0.0, kInf, false, false, "m"});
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
  }
  if (!ok) return std::nullopt;
  return p;
}

bool read_revolution(const MapView& g, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  geometry::RevolutionSpec& r = out.spec.revolution;
  r = geometry::RevolutionSpec{};
  r.name = out.spec.name;
  r.axial_panels = g.int_or("axial_panels", r.axial_panels, 2);
  r.axial_spacing = read_spacing(g, "axial_spacing", r.axial_spacing);
  r.azimuthal_panels = g.int_or("azimuthal_panels", r.azimuthal_panels, 3);
  const std::string& type = out.type;
  if (type == "sphere") {
    out.radius = g.required_number("radius", kLength).value_or(1.0);
    out.centered = g.bool_or("centered", true);
  } else if (type == "ellipsoid") {
    out.a = g.required_number("a", kLength).value_or(1.0);
    out.b = g.required_number("b", kLength).value_or(1.0);
    out.centered = g.bool_or("centered", true);
  } else if (type == "fuselage") {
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
  } else if (type == "revolution") {
    if (const std::optional<Item> p = g.require("profile"))
      if (std::optional<Eigen::MatrixX2d> prof = read_profile(d, *p)) r.profile = *prof;
  }
  if (const std::optional<Item> rm = g.get("remesh")) out.spec.remesh = read_remesh(d, *rm, out.spec.remesh_options);
  if (d.count() != before) return false;
  try {
    if (type == "sphere") r.profile = geometry::sphere_profile(out.radius);
    if (type == "ellipsoid") r.profile = geometry::ellipsoid_profile(out.a, out.b);
    if (type == "fuselage")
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
const std::vector<std::string> kRotorDirections = {"ccw", "cw"};

/// `chord:` of a rotor: a number (constant chord) or a list of [r/R, chord] points.
std::optional<std::vector<geometry::RotorChordStation>> read_rotor_chord(Diagnostics& d, const Item& it,
                                                                         double root_cutout) {
  if (it.node.IsScalar()) {
    const std::optional<double> c = read_number(d, it, kLength);
    if (!c) return std::nullopt;
    return std::vector<geometry::RotorChordStation>{{0.0, *c}};
  }
  if (!it.node.IsSequence() || it.node.size() < 2) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a chord [m] or a list of at least 2 [r/R, chord] points");
    return std::nullopt;
  }
  std::vector<geometry::RotorChordStation> out;
  bool ok = true;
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
  }
  if (!ok) return std::nullopt;
  return out;
}

/// Reads a `type: rotor` map into out.rotor and generates the blades (placement applied later).
bool read_rotor(const MapView& g, const fs::path& base_dir, ComponentInput& out) {
  Diagnostics& d = g.diagnostics();
  const std::size_t before = d.count();
  geometry::RotorSpec& r = out.rotor;
  r = geometry::RotorSpec{};
  if (const std::optional<Item> b = g.require("blades")) r.blades = read_int(d, *b, 1).value_or(r.blades);
  r.radius = g.required_number("radius", kLength).value_or(r.radius);
  r.root_cutout =
      g.required_number("root_cutout", {0.0, 1.0, true, true, "fraction of radius"}).value_or(r.root_cutout);
  if (const std::optional<Item> c = g.require("chord", " (a chord [m] or a list of [r/R, chord] points)"))
    if (std::optional<std::vector<geometry::RotorChordStation>> chord = read_rotor_chord(d, *c, r.root_cutout))
      r.chord = *chord;
  r.twist_deg = g.number_or("twist_deg", r.twist_deg, kAngle);
  r.collective_deg = g.required_number("collective_deg", kHalfTurn).value_or(r.collective_deg);
  r.azimuth_deg = g.number_or("azimuth_deg", r.azimuth_deg, kAngle);
  if (const std::optional<Item> a = g.get("airfoil")) r.airfoil = read_airfoil(d, *a, base_dir).value_or(r.airfoil);
  out.direction_item = g.get("direction");
  if (out.direction_item)
    if (const std::optional<std::string> s =
            read_choice(d, *out.direction_item, kRotorDirections, "a sense of rotation seen from above,"))
      r.direction = *s == "cw" ? geometry::RotorSpec::Direction::Cw : geometry::RotorSpec::Direction::Ccw;
  r.chordwise_panels = g.int_or("chordwise_panels", r.chordwise_panels, 2);
  r.chordwise_spacing = read_spacing(g, "chordwise_spacing", r.chordwise_spacing);
  r.spanwise_panels = g.int_or("spanwise_panels", r.spanwise_panels, 1);
  r.spanwise_spacing = read_spacing(g, "spanwise_spacing", r.spanwise_spacing);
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

/// Reads a `geometry:` map into `out` (name and user placement already set).
void read_geometry(Diagnostics& d, const Item& it, const fs::path& base_dir, ComponentInput& out) {
  MapView g(d, it);
  if (!g.valid()) return;
  if (it.node.IsNull() || !it.node.IsDefined()) {
    d.report(it.mark, it.field,
             "got an empty value, expected a geometry map with a 'type' (one of: " + quote_list(kGeometryTypes) + ")");
    return;
  }
  const std::optional<Item> t = g.require("type", " (one of: " + quote_list(kGeometryTypes) + ")");
  if (!t) return;
  const std::optional<std::string> type = read_choice(d, *t, kGeometryTypes, "a geometry type,");
  if (!type) return;
  out.type = *type;
  if (*type == "wing") {
    g.check_keys(kWingKeys, "for type 'wing'");
    out.spec.kind = ComponentSpec::Kind::Wing;
    out.valid = read_wing(g, base_dir, out);
  } else if (*type == "mesh") {
    g.check_keys(kMeshKeys, "for type 'mesh'");
    out.spec.kind = ComponentSpec::Kind::Mesh;
    out.valid = read_mesh(g, base_dir, out);
  } else if (*type == "rotor") {
    g.check_keys(kRotorKeys, "for type 'rotor'");
    out.spec.kind = ComponentSpec::Kind::Wing;
    out.valid = read_rotor(g, base_dir, out);
    // Each blade: the hub placement (the component's), then the blade's yaw about the shaft.
    const Eigen::Matrix3d hub = rotation(out.user_placement.attitude_deg);
    for (ComponentSpec& b : out.blades) {
      b.placement.attitude_deg = geometry::attitude_from_rotation(hub * rotation(b.placement.attitude_deg));
      b.placement.position = out.user_placement.position;
    }
    out.spec.placement = out.user_placement;
    return;
  } else {
    g.check_keys(revolution_keys(*type), "for type '" + *type + "'");
    out.spec.kind = ComponentSpec::Kind::Revolution;
    out.valid = read_revolution(g, out);
  }
  out.spec.placement = out.user_placement;
  if (out.centered) {
    // The mesh has its nose at x = 0; move it so the centre sits at the given position.
    const double half_length = *type == "sphere" ? out.radius : out.a;
    out.spec.placement.position -= rotation(out.user_placement.attitude_deg) * Eigen::Vector3d(half_length, 0.0, 0.0);
  }
}

// ---- reference defaults

struct RevolutionStats {
  double length = 0.0, max_radius = 0.0, centroid_x = 0.0;
};

/// Length, largest radius and volume centroid (x) of a piecewise-linear profile (frusta).
RevolutionStats profile_stats(const Eigen::MatrixX2d& p) {
  RevolutionStats s;
  if (p.rows() < 2) return s;
  s.length = p(p.rows() - 1, 0) - p(0, 0);
  s.max_radius = p.col(1).maxCoeff();
  double volume = 0.0, moment = 0.0;
  for (Eigen::Index i = 0; i + 1 < p.rows(); ++i) {
    const double x0 = p(i, 0), h = p(i + 1, 0) - p(i, 0), r0 = p(i, 1), dr = p(i + 1, 1) - p(i, 1);
    const double a = r0 * r0 + r0 * dr + dr * dr / 3.0;                    // int_0^1 r^2 dt
    const double b = r0 * r0 / 2.0 + 2.0 * r0 * dr / 3.0 + dr * dr / 4.0;  // int_0^1 t r^2 dt
    volume += h * a;
    moment += h * (x0 * a + h * b);
  }
  s.centroid_x = volume > 0.0 ? moment / volume : 0.5 * (p(0, 0) + p(p.rows() - 1, 0));
  return s;
}

/// Planform area (projected on the wing's x-y plane, both halves when mirrored) and tip-to-tip span.
std::pair<double, double> wing_area_span(const geometry::WingSpec& w) {
  const double y0 = w.stations.front().y, y1 = w.stations.back().y;
  double half = 0.0;
  if (w.planform == geometry::Planform::Elliptic) {
    half = std::numbers::pi / 4.0 * w.stations.front().chord * y1;
  } else {
    for (std::size_t i = 0; i + 1 < w.stations.size(); ++i)
      half += 0.5 * (w.stations[i].chord + w.stations[i + 1].chord) * (w.stations[i + 1].y - w.stations[i].y);
  }
  return w.mirror ? std::pair{2.0 * half, 2.0 * y1} : std::pair{half, y1 - y0};
}

/// A mesh body's reference values as if it were a body of revolution about x: length = x
/// extent, max_radius = half the mean of the y and z extents (so pi max_radius^2 is the frontal
/// area of an axisymmetric body), centroid = volume centroid (x; y and z are dropped like a
/// profile's, hence stats.centroid_x only).
RevolutionStats mesh_stats(const geometry::PanelMesh& m) {
  RevolutionStats s;
  if (m.num_vertices() == 0) return s;
  const Eigen::Vector3d lo = m.vertices.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = m.vertices.colwise().maxCoeff().transpose();
  s.length = hi.x() - lo.x();
  s.max_radius = 0.25 * ((hi.y() - lo.y()) + (hi.z() - lo.z()));
  // Volume centroid from signed tetrahedra (centre, a, b, c); quads as two triangles.
  const Eigen::Vector3d o = 0.5 * (lo + hi);
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int f = 0; f < m.num_faces(); ++f) {
    const int corners = m.is_triangle(f) ? 3 : 4;
    for (int k = 1; k + 1 < corners; ++k) {
      const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)).transpose() - o;
      const Eigen::Vector3d b = m.vertices.row(m.faces(f, k)).transpose() - o;
      const Eigen::Vector3d c = m.vertices.row(m.faces(f, k + 1)).transpose() - o;
      const double v = a.dot(b.cross(c)) / 6.0;
      volume += v;
      moment += v * (a + b + c) / 4.0;
    }
  }
  s.centroid_x = (volume > 0.0 ? moment.x() / volume : 0.0) + o.x();
  return s;
}

ReferenceValues derive_reference(const BodyInput& body) {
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
    const auto [area, span] = wing_area_span(wing->spec.wing);
    r.area = area;
    r.span = span;
    r.chord = area / span;
    const geometry::WingStation& root = wing->spec.wing.stations.front();
    const Eigen::Vector3d quarter_chord(root.x_le + 0.25 * root.chord, root.y, root.z_le);
    r.moment_point = rotation(wing->spec.placement.attitude_deg) * quarter_chord + wing->spec.placement.position;
  } else {
    const ComponentInput& c = comps.front();
    RevolutionStats s = profile_stats(c.spec.revolution.profile);
    // Analytic values where the shape has them, so they do not depend on the profile sampling.
    if (c.type == "sphere") s = {2.0 * c.radius, c.radius, c.radius};
    if (c.type == "ellipsoid") s = {2.0 * c.a, c.b, c.a};
    if (c.type == "fuselage") {
      s.length = c.length;
      s.max_radius = c.max_radius;
    }
    if (c.type == "mesh") s = mesh_stats(c.spec.surface);
    r.area = std::numbers::pi * s.max_radius * s.max_radius;
    r.chord = r.span = s.length;
    r.moment_point =
        rotation(c.spec.placement.attitude_deg) * Eigen::Vector3d(s.centroid_x, 0.0, 0.0) + c.spec.placement.position;
  }
  return r;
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

// ---- the whole case

const std::vector<std::string> kTopKeys = {"name",   "description", "freestream", "reference", "bodies",
                                           "solver", "time",        "wake",       "output",    "validation"};
const std::vector<std::string> kBodyKeys = {"name",     "parent",     "placement",     "motion", "reference",
                                            "geometry", "components", "transpiration", "trim",   "downwash"};

Eigen::Vector3d read_freestream(Diagnostics& d, const Item& it) {
  if (it.node.IsMap()) {
    MapView m(d, it);
    m.check_keys({"speed", "alpha_deg", "beta_deg"});
    const double speed = m.required_number("speed", {0.0, kInf, false, false, "m/s"}).value_or(0.0);
    const double a = m.number_or("alpha_deg", 0.0, {-180.0, 180.0, false, false, "deg"}) * kDeg;
    const double b = m.number_or("beta_deg", 0.0, {-90.0, 90.0, false, false, "deg"}) * kDeg;
    return speed * Eigen::Vector3d(std::cos(a) * std::cos(b), -std::sin(b), std::sin(a) * std::cos(b));
  }
  if (it.node.IsSequence())
    return read_vec3(d, it, {-kInf, kInf, false, false, "m/s"}).value_or(Eigen::Vector3d::Zero());
  d.report(it.mark, it.field,
           "got " + describe(it.node) + ", expected a velocity [vx, vy, vz] [m/s] or {speed, alpha_deg, beta_deg}");
  return Eigen::Vector3d::Zero();
}

// ---- motion

const std::vector<std::string> kMotionKeys = {"velocity", "path", "path_file", "rotation", "oscillations"};
const std::vector<std::string> kWaypointKeys = {"time", "position", "attitude_deg"};
const std::vector<std::string> kRotationKeys = {"rate_deg_s", "rpm", "axis", "point"};
const std::vector<std::string> kOscillationKinds = {"heave", "pitch"};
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

constexpr Limits kVelocity{-kInf, kInf, false, false, "m/s"};
constexpr Limits kTime{-kInf, kInf, false, false, "s"};

/// A direction: a non-zero vector, scaled to unit length.
std::optional<Eigen::Vector3d> read_direction(Diagnostics& d, const Item& it) {
  std::optional<Eigen::Vector3d> v = read_vec3(d, it, {-kInf, kInf, false, false, ""});
  if (!v) return std::nullopt;
  const double n = v->stableNorm();
  if (n == 0.0 || !std::isfinite(n)) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a non-zero direction (it is scaled to unit length)");
    return std::nullopt;
  }
  if (std::abs(n - 1.0) > kUnitLengthTolerance) *v /= n;
  return v;
}

std::optional<std::vector<PathPoint>> read_waypoints(Diagnostics& d, const Item& it) {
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
    MapView w(d, wi);
    w.check_keys(kWaypointKeys);
    if (!w.valid()) continue;
    PathPoint p;
    const std::optional<double> t = w.required_number("time", kTime);
    if (const std::optional<Item> pos = w.require("position"))
      p.position = read_vec3(d, *pos, kCoordinate).value_or(p.position);
    p.attitude_deg = w.vec3_or("attitude_deg", p.attitude_deg, kAngle);
    if (t && previous && *t <= *previous)
      d.report(w.get("time")->mark, w.path("time"),
               "got " + format_number(*t) + ", expected > " + format_number(*previous) +
                   " (the previous waypoint's time; time is strictly increasing along a path)");
    if (t) previous = t;
    p.time = t.value_or(0.0);
    path.push_back(p);
  }
  if (d.count() != before) return std::nullopt;
  return path;
}

struct CsvField {
  std::string text;  ///< trimmed
  int column = 0;    ///< 1-based character column of its first non-blank character
};

std::vector<CsvField> split_csv(const std::string& line) {
  std::vector<CsvField> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t lead = raw.find_first_not_of(" \t");
    out.push_back(CsvField{trim(raw), static_cast<int>(start + (lead == std::string::npos ? 0 : lead)) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// Whole-field decimal number (a leading '+' allowed); nullopt if it is not one. "nan" and
/// "inf" are read as numbers and rejected by the caller as not finite.
std::optional<double> parse_decimal(const std::string& s) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (b == e || ptr != e) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return kInf;
  if (ec != std::errc()) return std::nullopt;
  return v;
}

/// Reads a path table (see docs/case-format.md, "path files"). Problems are reported in the
/// table's own file:line:column, with `field` (the path_file key) as the field.
std::optional<std::vector<PathPoint>> read_path_table(Diagnostics& d, const std::string& file, const std::string& field,
                                                      const std::string& text) {
  int shown = 0, hidden = 0, first_hidden_line = 0;
  auto problem = [&](int line, int column, std::string message) {
    if (shown < kMaxTableProblems) {
      d.report_in(file, line, column, field, std::move(message));
      ++shown;
    } else if (hidden++ == 0) {
      first_hidden_line = line;
    }
  };
  std::vector<int> index(kPathColumns.size(), -1);  // column of each name in the table, -1 = absent
  std::vector<std::string> names;                   // header as written
  int header_line = 0;
  bool bad = false;
  std::vector<PathPoint> rows;
  std::optional<double> previous;
  int previous_line = 0;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.replace(0, 3, "   ");  // UTF-8 byte order mark
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    const std::vector<CsvField> fields = split_csv(line);
    if (header_line == 0) {
      header_line = number;
      if (parse_decimal(fields.front().text)) {
        problem(number, fields.front().column,
                "got '" + shorten(content) +
                    "' as the first line, expected a header line: time,x,y,z (optionally "
                    "followed by roll_deg,pitch_deg,yaw_deg)");
        bad = true;
        break;
      }
      for (std::size_t j = 0; j < fields.size(); ++j) {
        const CsvField& f = fields[j];
        names.push_back(f.text);
        const auto known = std::find(kPathColumns.begin(), kPathColumns.end(), f.text);
        if (known == kPathColumns.end()) {
          std::string msg =
              f.text.empty() ? std::string("empty column name") : "unknown column '" + shorten(f.text) + "'";
          const std::string guess = f.text.empty() ? "" : closest(f.text, kPathColumns);
          msg += guess.empty() ? "; valid columns: " + quote_list(kPathColumns) : ", did you mean '" + guess + "'?";
          problem(number, f.column, msg);
          bad = true;
          continue;
        }
        int& slot = index[static_cast<std::size_t>(known - kPathColumns.begin())];
        if (slot >= 0) {
          problem(number, f.column, "duplicate column '" + f.text + "'");
          bad = true;
          continue;
        }
        slot = static_cast<int>(j);
      }
      for (std::size_t k = 0; k < kRequiredPathColumns; ++k)
        if (index[k] < 0 && !bad) {
          problem(number, 1, "missing column '" + kPathColumns[k] + "' (the header needs time, x, y, z)");
          bad = true;
        }
      if (bad) break;  // the rows cannot be read without their columns
      continue;
    }
    if (fields.size() != names.size()) {
      problem(number, 1,
              "got " + std::to_string(fields.size()) + " values, expected " + std::to_string(names.size()) +
                  " (one per header column: " + quote_list(names) + ")");
      bad = true;
      continue;
    }
    double values[7] = {0, 0, 0, 0, 0, 0, 0};
    bool row_ok = true;
    for (std::size_t k = 0; k < kPathColumns.size(); ++k) {
      if (index[k] < 0) continue;
      const CsvField& f = fields[static_cast<std::size_t>(index[k])];
      const std::optional<double> v = parse_decimal(f.text);
      if (!v) {
        problem(number, f.column,
                (f.text.empty() ? std::string("got an empty value") : "got '" + shorten(f.text) + "'") +
                    " in column '" + kPathColumns[k] + "', expected a number");
        row_ok = false;
      } else if (!std::isfinite(*v)) {
        problem(number, f.column,
                "got '" + shorten(f.text) + "' in column '" + kPathColumns[k] + "', expected a finite number");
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
      problem(number, fields[static_cast<std::size_t>(index[0])].column,
              "got time " + format_number(values[0]) + ", expected > " + format_number(*previous) +
                  " (the time of the row at line " + std::to_string(previous_line) + "; time is strictly increasing)");
      bad = true;
    }
    previous = values[0];
    previous_line = number;
    PathPoint p;
    p.time = values[0];
    p.position = Eigen::Vector3d(values[1], values[2], values[3]);
    p.attitude_deg = Eigen::Vector3d(values[4], values[5], values[6]);
    rows.push_back(p);
  }
  if (header_line == 0) {
    problem(0, 0, "the file has no header and no rows; expected a header line time,x,y,z and at least 2 rows");
    bad = true;
  } else if (!bad && rows.size() < 2) {
    problem(header_line, 1,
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

/// Reads `path_file`: the absolute path goes to `resolved`, the rows are returned.
std::optional<std::vector<PathPoint>> read_path_file(Diagnostics& d, const Item& it, const fs::path& base_dir,
                                                     std::string& resolved) {
  const std::optional<std::string> ref = read_string(d, it, "the path of a CSV file");
  if (!ref) return std::nullopt;
  fs::path p(*ref);
  if (p.is_relative()) p = base_dir / p;
  p = p.lexically_normal();
  resolved = p.string();
  std::error_code ec;
  std::ifstream file(p, std::ios::binary);
  if (ref->empty() || !file || !fs::is_regular_file(p, ec)) {
    d.report(it.mark, it.field,
             "path file '" + p.string() + "' " + (fs::exists(p, ec) ? "is not a readable file" : "not found") +
                 " (got '" + shorten(*ref) + "'; expected a CSV file, relative to the case file's directory)");
    return std::nullopt;
  }
  std::ostringstream text;
  text << file.rdbuf();
  return read_path_table(d, resolved, it.field, text.str());
}

/// Pose on a path at time t: the end rows are held, linear in position and angles between rows.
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

void read_rotation(Diagnostics& d, const Item& it, MotionSpec& motion) {
  MapView r(d, it);
  r.check_keys(kRotationKeys);
  if (!r.valid()) return;
  const std::optional<Item> rate = r.get("rate_deg_s");
  const std::optional<Item> rpm = r.get("rpm");
  if (rate && rpm) {
    d.report(rpm->mark, rpm->field, "give either 'rate_deg_s' or 'rpm' (1 rpm = 6 deg/s), not both");
  } else if (rate) {
    motion.rotation_rate_deg_s = read_number(d, *rate, {-kInf, kInf, false, false, "deg/s"}).value_or(0.0);
  } else if (rpm) {
    motion.rotation_rate_deg_s = 6.0 * read_number(d, *rpm, {-kInf, kInf, false, false, "rev/min"}).value_or(0.0);
  } else {
    d.report(it.mark, it.field, "missing required key 'rate_deg_s' or 'rpm' (the spin rate)");
  }
  if (const std::optional<Item> a = r.get("axis"))
    motion.rotation_axis = read_direction(d, *a).value_or(motion.rotation_axis);
  motion.rotation_point = r.vec3_or("point", motion.rotation_point, kCoordinate);
}

std::vector<Oscillation> read_oscillations(Diagnostics& d, const Item& it) {
  std::vector<Oscillation> out;
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field,
             "got " + describe(it.node) + ", expected a list of oscillations {kind: heave or pitch, ...}");
    return out;
  }
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item oi = element(it, it.node[i], i);
    MapView m(d, oi);
    if (!m.valid()) continue;
    const std::optional<Item> k = m.require("kind", " (one of: " + quote_list(kOscillationKinds) + ")");
    if (!k) continue;
    const std::optional<std::string> kind = read_choice(d, *k, kOscillationKinds, "an oscillation kind,");
    if (!kind) continue;  // the other keys depend on the kind
    Oscillation o;
    if (*kind == "heave") {
      m.check_keys(kHeaveKeys, "for kind 'heave'");
      o.kind = Oscillation::Kind::Heave;
      if (const std::optional<Item> dir = m.get("direction"))
        o.direction = read_direction(d, *dir).value_or(o.direction);
      o.amplitude = m.required_number("amplitude", {0.0, kInf, false, false, "m"}).value_or(0.0);
    } else {
      m.check_keys(kPitchKeys, "for kind 'pitch'");
      o.kind = Oscillation::Kind::Pitch;
      o.direction = Eigen::Vector3d::UnitY();  // body y: spanwise, positive = nose up
      if (const std::optional<Item> ax = m.get("axis")) o.direction = read_direction(d, *ax).value_or(o.direction);
      o.point = m.vec3_or("point", o.point, kCoordinate);
      o.amplitude = m.required_number("amplitude_deg", {0.0, 180.0, false, false, "deg"}).value_or(0.0);
    }
    o.frequency_hz = m.required_number("frequency_hz", {0.0, kInf, true, false, "Hz"}).value_or(1.0);
    o.phase_deg = m.number_or("phase_deg", 0.0, kAngle);
    out.push_back(o);
  }
  return out;
}

void read_motion(Diagnostics& d, const Item& it, const fs::path& base_dir, BodyInput& body) {
  MapView m(d, it);
  m.check_keys(kMotionKeys);
  if (!m.valid()) return;
  MotionSpec& motion = body.spec.motion;
  motion.velocity = m.vec3_or("velocity", Eigen::Vector3d::Zero(), kVelocity);
  const std::optional<Item> path = m.get("path");
  const std::optional<Item> file = m.get("path_file");
  if (path && file) {
    d.report(file->mark, file->field, "give either 'path' (inline waypoints) or 'path_file' (a CSV table), not both");
  } else if (path) {
    body.path = path;
    motion.path = read_waypoints(d, *path).value_or(std::vector<PathPoint>{});
  } else if (file) {
    body.path = file;
    motion.path = read_path_file(d, *file, base_dir, motion.path_file).value_or(std::vector<PathPoint>{});
  }
  body.has_path = path || file;
  if (body.has_path && m.has("velocity") && !motion.velocity.isZero(0.0))
    d.report(m.get("velocity")->mark, m.path("velocity"),
             "got " + describe(m.get("velocity")->node) + ", expected no velocity with '" +
                 (path ? "path" : "path_file") +
                 "': a path replaces placement and velocity (the body follows the path's positions and attitudes)");
  if ((body.rotation = m.get("rotation"))) read_rotation(d, *body.rotation, motion);
  if ((body.oscillations = m.get("oscillations"))) motion.oscillations = read_oscillations(d, *body.oscillations);
}

bool oscillates(const std::vector<Oscillation>& oscillations) {
  return std::any_of(oscillations.begin(), oscillations.end(), [](const Oscillation& o) { return o.amplitude != 0.0; });
}

/// True when the motion turns or shakes the body frame (beyond the constant velocity).
bool spins_or_oscillates(const MotionSpec& m) { return m.rotation_rate_deg_s != 0.0 || oscillates(m.oscillations); }

/// `trim: {target_cl, tolerance, max_solves}` of a body whose parent and motion are read.
/// Trim sets the pitch of placement.attitude_deg, so it needs a body in straight flight: a
/// parent's frame, a path (its own attitudes), a spin or an oscillation would leave no single
/// steady angle of attack to find (solver/trim.hpp).
void read_trim(Diagnostics& d, BodyInput& body) {
  const Item& it = *body.trim;
  MapView m(d, it);
  m.check_keys({"target_cl", "tolerance", "max_solves"});
  if (!m.valid()) return;
  TrimSpec& t = body.spec.trim;
  const std::optional<double> cl = m.required_number("target_cl", {-kInf, kInf, false, false, ""});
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

/// `downwash: {rotor, thrust_coefficient, factor}` or, without a rotor body, the disk itself
/// `{hub, axis, radius, tip_speed, thrust_coefficient, factor}` (this body's frame). The rotor
/// name is resolved against the other bodies once all are read (resolve_downwash).
void read_downwash(Diagnostics& d, BodyInput& body) {
  const Item& it = *body.downwash;
  MapView m(d, it);
  m.check_keys({"rotor", "thrust_coefficient", "factor", "hub", "axis", "radius", "tip_speed"});
  if (!m.valid()) return;
  DownwashSpec& w = body.spec.downwash;
  const std::optional<double> ct = m.required_number("thrust_coefficient", {-kInf, kInf, false, false, ""});
  w.factor = m.number_or("factor", w.factor, {0.0, kInf, true, false, ""});
  if ((body.downwash_rotor = m.get("rotor"))) {
    w.rotor = read_name(d, *body.downwash_rotor).value_or("");
    for (const char* k : {"hub", "axis", "radius", "tip_speed"})
      if (const std::optional<Item> extra = m.get(k))
        d.report(extra->mark, extra->field,
                 std::string("'") + k +
                     "' is taken from the rotor body when 'rotor' is given; give either 'rotor' or the "
                     "disk (hub, axis, radius, tip_speed)");
  } else {
    w.hub = m.vec3_or("hub", w.hub, kCoordinate);
    const Eigen::Vector3d axis = m.vec3_or("axis", w.axis, kCoordinate);
    if (axis.norm() <= 0.0) {
      if (const std::optional<Item> a = m.get("axis"))
        d.report(a->mark, a->field, "got [0, 0, 0], expected a non-zero vector");
    } else {
      w.axis = axis.normalized();
    }
    const std::optional<double> radius = m.required_number("radius", {0.0, kInf, true, false, "m"});
    const std::optional<double> tip = m.required_number("tip_speed", {0.0, kInf, true, false, "m/s"});
    if (!radius || !tip) return;
    w.radius = *radius;
    w.tip_speed = *tip;
  }
  if (!ct) return;
  w.thrust_coefficient = *ct;
  w.enabled = true;
}

/// A body holds at most one rotor, and its blades (blade1..N) must not share a name with
/// another component (loads.csv has a column per component).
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

BodyInput read_body(Diagnostics& d, const Item& it, const fs::path& base_dir) {
  BodyInput body;
  body.mark = body.name_mark = it.mark;
  MapView m(d, it);
  m.check_keys(kBodyKeys);
  if (!m.valid()) return body;
  if (const std::optional<Item> n = m.require("name")) {
    body.spec.name = read_name(d, *n).value_or("");
    body.name_mark = n->mark;
  }
  if ((body.parent = m.get("parent"))) body.spec.parent = read_name(d, *body.parent).value_or("");
  body.spec.transpiration = m.number_or("transpiration", 0.0, {-kInf, kInf, false, false, "m/s"});
  body.placement = m.get("placement");
  body.spec.placement = read_placement(d, body.placement);
  if (const std::optional<Item> mo = m.get("motion")) read_motion(d, *mo, base_dir, body);
  if (body.has_path && body.placement)
    d.report(
        body.placement->mark, body.placement->field,
        "a path replaces placement and velocity: the body's initial position and attitude are the path's at t = 0; "
        "remove 'placement' (or the path)");
  if (!body.spec.motion.path.empty()) body.spec.placement = path_pose(body.spec.motion.path, 0.0);
  if ((body.trim = m.get("trim"))) read_trim(d, body);
  if ((body.downwash = m.get("downwash"))) read_downwash(d, body);
  body.reference = read_reference(d, m.get("reference"));

  const std::optional<Item> geometry = m.get("geometry");
  const std::optional<Item> components = m.get("components");
  if (geometry && components) {
    d.report(components->mark, components->field,
             "give either 'geometry' (one component named after the body) or 'components', not both");
  } else if (geometry) {
    ComponentInput c;
    c.spec.name = body.spec.name;
    read_geometry(d, *geometry, base_dir, c);
    body.components.push_back(std::move(c));
  } else if (components) {
    if (!components->node.IsSequence() || components->node.size() == 0) {
      d.report(components->mark, components->field,
               "got " + describe(components->node) + ", expected a list of at least 1 component");
    } else {
      std::vector<std::pair<std::string, int>> seen;  // name, line
      for (std::size_t i = 0; i < components->node.size(); ++i) {
        const Item ci = element(*components, components->node[i], i);
        MapView cm(d, ci);
        cm.check_keys({"name", "placement", "geometry"});
        if (!cm.valid()) continue;
        ComponentInput c;
        if (const std::optional<Item> n = cm.require("name")) {
          if (std::optional<std::string> name = read_name(d, *n)) {
            const auto dup = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == *name; });
            if (dup != seen.end())
              d.report(n->mark, n->field,
                       "duplicate component name '" + *name + "' in body '" + body.spec.name + "'" +
                           (dup->second > 0 ? " (first at line " + std::to_string(dup->second) + ")" : ""));
            seen.emplace_back(*name, n->mark.is_null() ? 0 : n->mark.line + 1);
            c.spec.name = *name;
          }
        }
        c.user_placement = read_placement(d, cm.get("placement"));
        if (const std::optional<Item> g = cm.require("geometry")) read_geometry(d, *g, base_dir, c);
        body.components.push_back(std::move(c));
      }
    }
  } else {
    d.report(m.self().mark, m.self().field,
             "missing required key 'geometry' (or 'components', a list of named geometries)");
  }
  check_rotor_components(d, body, geometry ? *geometry : components ? *components : m.self());
  return body;
}

/// `end_time` must be a whole number of steps to this fraction of end_time (round-off of a
/// decimal dt such as 0.1 passes, half a step does not).
constexpr double kWholeStepsTolerance = 1e-9;
/// A body whose velocity relative to the fluid is below this fraction of the speeds that make it
/// up (parents' velocities, freestream) stands still: the rest is round-off of rotated frames.
constexpr double kStillTolerance = 1e-12;
/// Default vortex-core radius as a fraction of the first body's reference chord (paper).
constexpr double kDefaultCoreRadiusFraction = 1e-3;

void read_time(Diagnostics& d, const Item& it, TimeSpec& t) {
  t.unsteady = true;
  MapView m(d, it);
  m.check_keys({"dt", "steps", "end_time", "start", "start_rows"});
  if (!m.valid()) return;
  const std::optional<double> dt = m.required_number("dt", {0.0, kInf, true, false, "s"});
  t.dt = dt.value_or(0.0);
  const std::optional<Item> steps = m.get("steps");
  const std::optional<Item> end = m.get("end_time");
  if (steps && end) {
    d.report(end->mark, end->field, "give either 'steps' or 'end_time' (= steps x dt), not both");
  } else if (steps) {
    t.steps = read_int(d, *steps, 1).value_or(0);
  } else if (end) {
    const std::optional<double> e = read_number(d, *end, {0.0, kInf, true, false, "s"});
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
  if (const std::optional<Item> s = m.get("start"))
    if (const std::optional<std::string> v = read_choice(d, *s, {"impulsive", "steady"}))
      t.start = *v == "steady" ? TimeSpec::Start::Steady : TimeSpec::Start::Impulsive;
  t.start_rows = m.int_or("start_rows", t.start_rows, 1);
}

void read_wake(Diagnostics& d, const Item& it, WakeOptions& w) {
  MapView m(d, it);
  m.check_keys({"rollup", "shed_fraction", "core", "core_radius", "body_influence", "near_core_factor", "max_rows",
                "summation", "treecode_theta", "own_potential_rows", "merge_after"});
  if (const std::optional<Item> r = m.get("rollup"))
    if (const std::optional<std::string> v = read_choice(d, *r, {"free", "frozen"}))
      w.rollup = *v == "frozen" ? WakeOptions::Rollup::Frozen : WakeOptions::Rollup::Free;
  w.shed_fraction = m.number_or("shed_fraction", w.shed_fraction, {0.0, 1.0, true, false, ""});
  if (const std::optional<Item> c = m.get("core"))
    if (const std::optional<std::string> v = read_choice(d, *c, {"cutoff", "smooth"}))
      w.core = *v == "smooth" ? WakeOptions::Core::Smooth : WakeOptions::Core::Cutoff;
  w.core_radius = m.number_or("core_radius", w.core_radius, {0.0, kInf, false, false, "m"});
  if (const std::optional<Item> b = m.get("body_influence"))
    if (const std::optional<std::string> v = read_choice(d, *b, {"velocity", "potential"}))
      w.body_influence =
          *v == "potential" ? WakeOptions::BodyInfluence::Potential : WakeOptions::BodyInfluence::Velocity;
  w.near_core_factor = m.number_or("near_core_factor", w.near_core_factor, {0.0, 2.0, false, false, ""});
  w.max_rows = m.int_or("max_rows", w.max_rows, 0);
  if (const std::optional<Item> su = m.get("summation"))
    if (const std::optional<std::string> v = read_choice(d, *su, {"auto", "direct", "treecode"}))
      w.summation = *v == "direct"     ? WakeOptions::Summation::Direct
                    : *v == "treecode" ? WakeOptions::Summation::Treecode
                                       : WakeOptions::Summation::Auto;
  w.treecode_theta = m.number_or("treecode_theta", w.treecode_theta, {0.1, 0.6, false, false, ""});
  if (const std::optional<Item> o = m.get("own_potential_rows"))
    if (const std::optional<int> v = read_int(d, *o, 0)) {
      if (*v != 0 && *v < 4) {
        d.report(o->mark, o->field, "got " + std::to_string(*v) + ", expected 0 (off) or an integer >= 4");
      } else {
        w.own_potential_rows = *v;
      }
    }
  if (const std::optional<Item> o = m.get("merge_after"))
    if (const std::optional<int> v = read_int(d, *o, 0)) {
      if (*v == 1) {
        d.report(o->mark, o->field, "got 1, expected 0 (off) or an integer >= 2 (the newest rows stay as shed)");
      } else if (*v != 0 && w.own_potential_rows > 0 && *v <= w.own_potential_rows) {
        d.report(o->mark, o->field,
                 "got " + std::to_string(*v) + ", expected 0 or more than wake.own_potential_rows (" +
                     std::to_string(w.own_potential_rows) + "): rows are merged only after they act in velocity form");
      } else {
        w.merge_after = *v;
      }
    }
}

void read_output(Diagnostics& d, const Item& it, CaseInput& in) {
  OutputOptions& out = in.spec.output;
  MapView m(d, it);
  m.check_keys({"directory", "snapshot_every", "section_loads", "probes", "render", "report"});
  if (const std::optional<Item> dir = m.get("directory"))
    out.directory = read_string(d, *dir, "a directory path").value_or("");
  out.snapshot_every = m.int_or("snapshot_every", out.snapshot_every, 1);
  in.spec.input.section_loads = m.bool_or("section_loads", in.spec.input.section_loads);
  out.report = m.bool_or("report", out.report);
  if (const std::optional<Item> r = m.get("render")) {
    RenderRequest& rr = out.render;
    if (r->node.IsScalar()) {
      rr.enabled = read_bool(d, *r).value_or(false);
    } else {
      MapView rm(d, *r);
      rm.check_keys({"camera", "views", "field", "size", "every", "video", "fps", "wake_extent"});
      if (rm.valid()) {
        rr.enabled = true;
        // The words are the renderer's: the app checks them (app/cmd_render.cpp) at their place here.
        const std::optional<Item> c = rm.get("camera");
        if (c) {
          rr.camera = read_string(d, *c, "a camera name").value_or(rr.camera);
          rr.camera_at = d.locate(c->mark, c->field);
        }
        if (const std::optional<Item> f = rm.get("field")) {
          rr.field = read_string(d, *f, "a field name").value_or(rr.field);
          rr.field_at = d.locate(f->mark, f->field);
        }
        if (const std::optional<Item> vs = rm.get("views")) {
          if (c) d.report(c->mark, c->field, "give either camera (one view) or views (several), not both");
          if (!vs->node.IsSequence() || vs->node.size() == 0) {
            d.report(vs->mark, vs->field,
                     "got " + describe(vs->node) + ", expected a non-empty list of views {camera, name, field}");
          } else {
            std::vector<std::pair<std::string, int>> seen;  // name, line
            for (std::size_t i = 0; i < vs->node.size(); ++i) {
              const Item vi = element(*vs, vs->node[i], i);
              MapView vm(d, vi);
              vm.check_keys({"camera", "name", "field"});
              if (!vm.valid()) continue;
              RenderViewSpec view;
              if (const std::optional<Item> vc = vm.require("camera")) {
                view.camera = read_string(d, *vc, "a camera name").value_or(view.camera);
                view.camera_at = d.locate(vc->mark, vc->field);
              }
              if (const std::optional<Item> vf = vm.get("field")) {
                view.field = read_string(d, *vf, "a field name").value_or("");
                view.field_at = d.locate(vf->mark, vf->field);
              }
              view.name = view.camera;
              std::optional<Item> vn = vm.get("name");
              if (vn) view.name = read_name(d, *vn).value_or(view.name);
              const Item& where = vn ? *vn : vi;
              const auto dup =
                  std::find_if(seen.begin(), seen.end(), [&](const auto& e) { return e.first == view.name; });
              if (dup != seen.end())
                d.report(where.mark, where.field,
                         "duplicate view name '" + view.name + "'" +
                             (dup->second > 0 ? " (first at line " + std::to_string(dup->second) + ")" : "") +
                             "; give the views different names");
              seen.emplace_back(view.name, where.mark.is_null() ? 0 : where.mark.line + 1);
              rr.views.push_back(std::move(view));
            }
          }
        }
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
        rr.every = rm.int_or("every", rr.every, 1);
        rr.video = rm.bool_or("video", rr.video);
        rr.fps = rm.number_or("fps", rr.fps, {0.0, 240.0, true, false, "1/s"});
        if (rm.get("wake_extent"))
          rr.wake_extent = rm.number_or("wake_extent", 0.0, {-kInf, kInf, true, true, "body sizes"});
      }
    }
  }
  const std::optional<Item> probes = m.get("probes");
  if (!probes) return;
  if (!probes->node.IsSequence()) {
    d.report(probes->mark, probes->field,
             "got " + describe(probes->node) + ", expected a list of probes {name, body, point}");
    return;
  }
  std::vector<std::pair<std::string, int>> seen;  // name, line
  for (std::size_t i = 0; i < probes->node.size(); ++i) {
    const Item pi = element(*probes, probes->node[i], i);
    MapView pm(d, pi);
    pm.check_keys({"name", "body", "point"});
    if (!pm.valid()) continue;
    ProbeSpec p;
    if (const std::optional<Item> n = pm.require("name")) {
      if (const std::optional<std::string> name = read_name(d, *n)) {
        const auto dup = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == *name; });
        if (dup != seen.end())
          d.report(n->mark, n->field,
                   "duplicate probe name '" + *name + "'" +
                       (dup->second > 0 ? " (first at line " + std::to_string(dup->second) + ")" : ""));
        seen.emplace_back(*name, n->mark.is_null() ? 0 : n->mark.line + 1);
        p.name = *name;
      }
    }
    const std::optional<Item> body = pm.require("body");
    if (body) p.body = read_name(d, *body).value_or("");
    in.probe_bodies.push_back(p.body.empty() ? std::nullopt : body);
    if (const std::optional<Item> pt = pm.require("point")) p.point = read_vec3(d, *pt, kCoordinate).value_or(p.point);
    in.spec.input.probes.push_back(p);
  }
}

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
  const Eigen::Matrix3d rot = rotation(r.spec.placement.attitude_deg);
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
  c.rotation = c.rotation * rotation(b.placement.attitude_deg);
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
    const Eigen::Vector3d shaft = rotation(c.user_placement.attitude_deg) * Eigen::Vector3d::UnitZ();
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
}

void read_validation(Diagnostics& d, const Item& it, const fs::path& base_dir, std::vector<ValidationSpec>& out) {
  if (!it.node.IsSequence()) {
    d.report(it.mark, it.field, "got " + describe(it.node) + ", expected a list of reference curves");
    return;
  }
  for (std::size_t i = 0; i < it.node.size(); ++i) {
    const Item vi = element(it, it.node[i], i);
    MapView m(d, vi);
    m.check_keys({"name", "reference", "x_column", "y_column", "against", "x_scale", "x_offset", "y_scale", "y_offset",
                  "normalise", "x_min", "x_max", "tolerance", "x_label", "y_label", "reference_label", "source"});
    if (!m.valid()) continue;
    ValidationSpec v;
    auto text = [&](const char* key, std::string& target, bool required) {
      const std::optional<Item> t = required ? m.require(key) : m.get(key);
      if (t) target = read_string(d, *t).value_or(target);
    };
    text("name", v.name, true);
    text("x_column", v.x_column, true);
    text("y_column", v.y_column, true);
    text("against", v.against, true);
    text("x_label", v.x_label, false);
    text("y_label", v.y_label, false);
    text("reference_label", v.reference_label, false);
    text("source", v.source, false);
    if (const std::optional<Item> r = m.require("reference")) {
      if (const std::optional<std::string> ref = read_string(d, *r, "a CSV file path")) {
        fs::path p(*ref);
        if (p.is_relative()) p = base_dir / p;
        p = p.lexically_normal();
        std::error_code ec;
        if (!fs::is_regular_file(p, ec))
          d.report(r->mark, r->field,
                   "reference file '" + p.string() + "' not found (relative to the case file's directory)");
        v.reference = p.string();
      }
    }
    const Limits any{-kInf, kInf, false, false, ""};
    v.x_scale = m.number_or("x_scale", v.x_scale, any);
    v.x_offset = m.number_or("x_offset", v.x_offset, any);
    v.y_scale = m.number_or("y_scale", v.y_scale, any);
    v.y_offset = m.number_or("y_offset", v.y_offset, any);
    v.x_min = m.number_or("x_min", v.x_min, any);
    v.x_max = m.number_or("x_max", v.x_max, any);
    v.tolerance = m.number_or("tolerance", v.tolerance, {0.0, kInf, false, false, ""});
    if (const std::optional<Item> n = m.get("normalise"))
      v.normalise_by_steady = read_choice(d, *n, {"none", "steady"}).value_or("none") == "steady";
    out.push_back(v);
  }
}

CaseInput read_case(Diagnostics& d, const Item& root, const fs::path& base_dir) {
  CaseInput in;
  if (!root.node.IsDefined() || root.node.IsNull()) {
    d.report(root.mark, "", "the case is empty; expected a map with at least 'name' and 'bodies'");
    return in;
  }
  MapView m(d, root);
  m.check_keys(kTopKeys);
  if (!m.valid()) return in;
  CaseFile& spec = in.spec;
  if (const std::optional<Item> n = m.require("name")) spec.name = read_name(d, *n).value_or("");
  if (const std::optional<Item> desc = m.get("description")) spec.description = read_string(d, *desc).value_or("");
  if (const std::optional<Item> fs_item = m.get("freestream")) spec.input.freestream = read_freestream(d, *fs_item);
  in.reference = read_reference(d, m.get("reference"));

  if (const std::optional<Item> s = m.get("solver")) {
    MapView sm(d, *s);
    sm.check_keys({"far_field_ratio", "steady_wake_length", "linear_solver"});
    if (const std::optional<Item> ls = sm.get("linear_solver"))
      if (const std::optional<std::string> v = read_choice(d, *ls, {"auto", "dense", "rebuild"}))
        spec.input.solver.linear_solver = *v == "dense"     ? SolverOptions::Linear::Dense
                                          : *v == "rebuild" ? SolverOptions::Linear::Rebuild
                                                            : SolverOptions::Linear::Auto;
    spec.input.solver.far_field_ratio =
        sm.number_or("far_field_ratio", spec.input.solver.far_field_ratio, {1.0, kInf, false, false, ""});
    spec.input.solver.steady_wake_length = sm.number_or("steady_wake_length", spec.input.solver.steady_wake_length,
                                                        {0.0, kInf, true, false, "reference spans"});
  }
  if (const std::optional<Item> t = m.get("time")) read_time(d, *t, spec.input.time);
  if (const std::optional<Item> w = m.get("wake")) read_wake(d, *w, spec.input.wake);
  if (const std::optional<Item> o = m.get("output")) read_output(d, *o, in);
  if (const std::optional<Item> v = m.get("validation")) read_validation(d, *v, base_dir, spec.validation);

  if (const std::optional<Item> b = m.require("bodies")) {
    if (!b->node.IsSequence() || b->node.size() == 0) {
      d.report(b->mark, b->field, "got " + describe(b->node) + ", expected a list of at least 1 body");
    } else {
      std::vector<std::pair<std::string, int>> seen;
      for (std::size_t i = 0; i < b->node.size(); ++i) {
        const Item bi = element(*b, b->node[i], i);
        BodyInput body = read_body(d, bi, base_dir);
        if (!body.spec.name.empty()) {
          const auto dup =
              std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == body.spec.name; });
          if (dup != seen.end()) {
            d.report(body.name_mark, join_key(bi.field, "name"),
                     "duplicate body name '" + body.spec.name + "'" +
                         (dup->second > 0 ? " (first at line " + std::to_string(dup->second) + ")" : ""));
          }
          seen.emplace_back(body.spec.name, body.name_mark.is_null() ? 0 : body.name_mark.line + 1);
        }
        in.bodies.push_back(std::move(body));
      }
    }
  }

  std::vector<bool> sound;
  const std::vector<int> parent = resolve_parents(d, in.bodies, sound);
  std::vector<ChainMotion> chain(in.bodies.size());
  // Reference values need every component of a body; skip bodies with problems (already reported).
  for (std::size_t i = 0; i < in.bodies.size(); ++i) {
    BodyInput& body = in.bodies[i];
    const bool complete = !body.components.empty() && std::all_of(body.components.begin(), body.components.end(),
                                                                  [](const ComponentInput& c) { return c.valid; });
    const ReferenceValues derived = complete ? derive_reference(body) : ReferenceValues{};
    body.spec.reference = merge_reference(body.reference, in.reference, derived);
    for (const ComponentInput& c : body.components) {
      if (c.is_rotor())
        body.spec.components.insert(body.spec.components.end(), c.blades.begin(), c.blades.end());
      else
        body.spec.components.push_back(c.spec);
    }
    if (complete) check_rotor_motion(d, body);
    if (!spec.input.time.unsteady) check_steady_motion(d, body);
    if (complete && sound[i]) {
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
  for (BodyInput& body : in.bodies) spec.input.bodies.push_back(body.spec);
  // Case-level reference: the keys given there, else the first body's values.
  if (!in.bodies.empty()) {
    if (spec.input.wake.core_radius == 0.0)
      spec.input.wake.core_radius = kDefaultCoreRadiusFraction * spec.input.bodies.front().reference.chord;
  }
  return in;
}

// ------------------------------------------------------------------------------------------
// --set overrides

/// Splits "bodies.0.motion.velocity" (or "bodies[0].motion.velocity") into its keys and indices.
std::optional<std::vector<std::string>> split_override_path(const std::string& path) {
  std::string p;
  for (char c : path) {
    if (c == '[')
      p += '.';
    else if (c != ']')
      p += c;
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = p.find('.', start);
    const std::string part = p.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!is_valid_name(part)) return std::nullopt;
    parts.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

/// Applies each override to the tree; problems with the override itself are reported, and the
/// fields that were set are registered so later problems under them are attributed to --set.
void apply_overrides(Diagnostics& d, YAML::Node& root, const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) {
    const std::size_t eq = text.find('=');
    const std::optional<std::vector<std::string>> parts =
        eq == std::string::npos ? std::nullopt : split_override_path(trim(text.substr(0, eq)));
    if (!parts) {
      d.report_override(text,
                        "expected path=value, e.g. bodies.0.motion.velocity=[-10,0,0] (keys separated by '.', "
                        "list items by index)");
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(text.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      d.report_override(text, "the value is not valid YAML: " + e.msg);
      continue;
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    YAML::Node cur = root;
    std::string field;
    bool ok = true;
    for (std::size_t i = 0; i < parts->size() && ok; ++i) {
      const std::string& part = (*parts)[i];
      const bool last = i + 1 == parts->size();
      const std::string shown = field.empty() ? "the case" : "'" + field + "'";
      if (cur.IsSequence()) {
        if (!is_index(part) || part.size() > 9 || std::stoul(part) >= cur.size()) {
          d.report_override(text, "unknown path: " + shown + " is a list of " + std::to_string(cur.size()) +
                                      " items; address them by index 0.." +
                                      std::to_string(cur.size() - (cur.size() > 0)) + " (got '" + part + "')");
          ok = false;
          break;
        }
        const std::size_t idx = std::stoul(part);
        field = join_index(field, idx);
        if (last) {
          cur[idx] = value;
        } else {
          YAML::Node next = cur[idx];
          cur.reset(next);
        }
      } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
        if (is_index(part)) {
          d.report_override(text, "unknown path: " + shown + " is not a list, so it has no item " + part +
                                      " (lists cannot be created by --set; set the whole list instead)");
          ok = false;
          break;
        }
        field = join_key(field, part);
        if (last) {
          cur[part] = value;
        } else {
          YAML::Node next = cur[part];
          cur.reset(next);
        }
      } else {
        d.report_override(
            text, "unknown path: " + shown + " is a value (" + describe(cur) + "), so it has no key '" + part + "'");
        ok = false;
      }
    }
    if (ok) d.add_override(AppliedOverride{text, field});
  }
}

// ------------------------------------------------------------------------------------------
// Resolved YAML: the case as it ran, in canonical form (components lists, wing stations)

class Writer {
 public:
  Writer() { e_.SetIndent(2); }
  YAML::Emitter& e() { return e_; }
  void key(const char* k) { e_ << YAML::Key << k << YAML::Value; }
  void num(const char* k, double v) {
    key(k);
    e_ << format_number(v);
  }
  void integer(const char* k, int v) {
    key(k);
    e_ << v;
  }
  void boolean(const char* k, bool v) {
    key(k);
    e_ << YAML::TrueFalseBool << v;
  }
  void str(const char* k, const std::string& v) {
    key(k);
    e_ << YAML::DoubleQuoted << v;
  }
  /// Names are plain unless YAML would read them as null.
  void name(const char* k, const std::string& v) {
    key(k);
    if (v == "null" || v == "Null" || v == "NULL")
      e_ << YAML::DoubleQuoted << v;
    else
      e_ << v;
  }
  void word(const char* k, const std::string& v) {
    key(k);
    e_ << v;
  }
  void vec3(const char* k, const Eigen::Vector3d& v) {
    key(k);
    e_ << YAML::Flow << YAML::BeginSeq << format_number(v.x()) << format_number(v.y()) << format_number(v.z())
       << YAML::EndSeq;
  }
  void placement(const Placement& p) {
    key("placement");
    e_ << YAML::BeginMap;
    vec3("position", p.position);
    vec3("attitude_deg", p.attitude_deg);
    e_ << YAML::EndMap;
  }

 private:
  YAML::Emitter e_;
};

void emit_reference(Writer& w, const ReferenceInput& given) {
  YAML::Emitter& e = w.e();
  w.key("reference");
  e << YAML::BeginMap;
  if (given.area) w.num("area", *given.area);
  if (given.chord) w.num("chord", *given.chord);
  if (given.span) w.num("span", *given.span);
  if (given.moment_point) w.vec3("moment_point", *given.moment_point);
  if (given.velocity) w.num("velocity", *given.velocity);
  if (given.velocity_mode) w.word("velocity_mode", velocity_mode_name(*given.velocity_mode));
  if (given.density) w.num("density", *given.density);
  e << YAML::EndMap;
}

ReferenceInput explicit_reference(const ReferenceValues& r) {
  return ReferenceInput{r.area, r.chord, r.span, r.velocity, r.density, r.moment_point, r.velocity_mode};
}

void emit_remesh(Writer& w, const surface::RemeshOptions& o) {
  YAML::Emitter& e = w.e();
  w.key("remesh");
  e << YAML::BeginMap;
  if (o.target_panels > 0)
    w.integer("target_panels", o.target_panels);
  else
    w.num("edge", o.target_edge);
  w.num("feature_angle_deg", o.feature_angle_deg);
  w.key("refine");
  if (o.refine.empty()) e << YAML::Flow;
  e << YAML::BeginSeq;
  for (const surface::RefineBox& b : o.refine) {
    e << YAML::Flow << YAML::BeginMap;
    w.key("box");
    e << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 6; ++k) e << format_number(k < 3 ? b.lo(k) : b.hi(k - 3));
    e << YAML::EndSeq;
    w.num("factor", b.factor);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
}

void emit_geometry(Writer& w, const ComponentInput& c) {
  YAML::Emitter& e = w.e();
  w.key("geometry");
  e << YAML::BeginMap;
  w.word("type", c.type);
  if (c.is_rotor()) {
    const geometry::RotorSpec& r = c.rotor;
    w.integer("blades", r.blades);
    w.num("radius", r.radius);
    w.num("root_cutout", r.root_cutout);
    if (r.chord.size() == 1) {
      w.num("chord", r.chord.front().chord);
    } else {
      w.key("chord");
      e << YAML::BeginSeq;
      for (const geometry::RotorChordStation& st : r.chord)
        e << YAML::Flow << YAML::BeginSeq << format_number(st.r_over_r) << format_number(st.chord) << YAML::EndSeq;
      e << YAML::EndSeq;
    }
    w.num("twist_deg", r.twist_deg);
    w.num("collective_deg", r.collective_deg);
    w.num("azimuth_deg", r.azimuth_deg);
    w.str("airfoil", r.airfoil);
    w.word("direction", r.direction == geometry::RotorSpec::Direction::Cw ? "cw" : "ccw");
    w.integer("chordwise_panels", r.chordwise_panels);
    w.word("chordwise_spacing", spacing_name(r.chordwise_spacing));
    w.integer("spanwise_panels", r.spanwise_panels);
    w.word("spanwise_spacing", spacing_name(r.spanwise_spacing));
  } else if (c.spec.kind == ComponentSpec::Kind::Mesh) {
    w.str("file", c.spec.mesh_file);
    w.num("scale", c.spec.mesh_scale);
    if (c.spec.remesh) emit_remesh(w, c.spec.remesh_options);
  } else if (c.spec.kind == ComponentSpec::Kind::Wing) {
    const geometry::WingSpec& g = c.spec.wing;
    w.boolean("mirror", g.mirror);
    w.word("planform", g.planform == geometry::Planform::Elliptic ? "elliptic" : "linear");
    w.integer("chordwise_panels", g.chordwise_panels);
    w.word("chordwise_spacing", spacing_name(g.chordwise_spacing));
    w.integer("spanwise_panels", g.spanwise_panels);
    w.word("spanwise_spacing", spacing_name(g.spanwise_spacing));
    w.boolean("close_tips", g.close_tips);
    w.key("stations");
    e << YAML::BeginSeq;
    for (const geometry::WingStation& s : g.stations) {
      e << YAML::Flow << YAML::BeginMap;
      w.num("y", s.y);
      w.num("chord", s.chord);
      w.num("twist_deg", s.twist_deg);
      w.num("x_le", s.x_le);
      w.num("z_le", s.z_le);
      w.str("airfoil", s.airfoil);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  } else {
    const geometry::RevolutionSpec& r = c.spec.revolution;
    if (c.type == "sphere") w.num("radius", c.radius);
    if (c.type == "ellipsoid") {
      w.num("a", c.a);
      w.num("b", c.b);
    }
    if (c.type == "sphere" || c.type == "ellipsoid") w.boolean("centered", c.centered);
    if (c.type == "fuselage") {
      w.num("length", c.length);
      w.num("max_radius", c.max_radius);
      w.num("nose_fraction", c.nose_fraction);
      w.num("tail_fraction", c.tail_fraction);
    }
    if (c.type == "revolution") {
      w.key("profile");
      e << YAML::BeginSeq;
      for (Eigen::Index i = 0; i < r.profile.rows(); ++i)
        e << YAML::Flow << YAML::BeginSeq << format_number(r.profile(i, 0)) << format_number(r.profile(i, 1))
          << YAML::EndSeq;
      e << YAML::EndSeq;
    }
    w.integer("axial_panels", r.axial_panels);
    w.word("axial_spacing", spacing_name(r.axial_spacing));
    w.integer("azimuthal_panels", r.azimuthal_panels);
    if (c.spec.remesh) emit_remesh(w, c.spec.remesh_options);
  }
  e << YAML::EndMap;
}

void emit_motion(Writer& w, const MotionSpec& m) {
  YAML::Emitter& e = w.e();
  w.key("motion");
  e << YAML::BeginMap;
  if (!m.path_file.empty()) {
    w.str("path_file", m.path_file);
  } else if (!m.path.empty()) {
    w.key("path");
    e << YAML::BeginSeq;
    for (const PathPoint& p : m.path) {
      e << YAML::Flow << YAML::BeginMap;
      w.num("time", p.time);
      w.vec3("position", p.position);
      w.vec3("attitude_deg", p.attitude_deg);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  } else {
    w.vec3("velocity", m.velocity);
  }
  w.key("rotation");
  e << YAML::Flow << YAML::BeginMap;
  w.num("rate_deg_s", m.rotation_rate_deg_s);
  w.vec3("axis", m.rotation_axis);
  w.vec3("point", m.rotation_point);
  e << YAML::EndMap;
  w.key("oscillations");
  if (m.oscillations.empty()) e << YAML::Flow;
  e << YAML::BeginSeq;
  for (const Oscillation& o : m.oscillations) {
    e << YAML::Flow << YAML::BeginMap;
    if (o.kind == Oscillation::Kind::Heave) {
      w.word("kind", "heave");
      w.vec3("direction", o.direction);
      w.num("amplitude", o.amplitude);
    } else {
      w.word("kind", "pitch");
      w.vec3("axis", o.direction);
      w.vec3("point", o.point);
      w.num("amplitude_deg", o.amplitude);
    }
    w.num("frequency_hz", o.frequency_hz);
    w.num("phase_deg", o.phase_deg);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
}

std::string emit_resolved(const CaseInput& in) {
  const CaseFile& spec = in.spec;
  Writer w;
  YAML::Emitter& e = w.e();
  e << YAML::BeginMap;
  w.name("name", spec.name);
  w.str("description", spec.description);
  w.vec3("freestream", spec.input.freestream);
  const ReferenceInput& r = in.reference;
  if (r.area || r.chord || r.span || r.moment_point || r.velocity || r.density || r.velocity_mode) emit_reference(w, r);
  w.key("bodies");
  e << YAML::BeginSeq;
  for (const BodyInput& b : in.bodies) {
    e << YAML::BeginMap;
    w.name("name", b.spec.name);
    if (!b.spec.parent.empty()) w.name("parent", b.spec.parent);
    if (b.spec.motion.path.empty()) w.placement(b.spec.placement);  // a path gives the placement
    emit_motion(w, b.spec.motion);
    emit_reference(w, explicit_reference(b.spec.reference));
    if (b.spec.transpiration != 0.0) w.num("transpiration", b.spec.transpiration);
    if (b.spec.trim.enabled) {
      w.key("trim");
      e << YAML::BeginMap;
      w.num("target_cl", b.spec.trim.target_cl);
      w.num("tolerance", b.spec.trim.tolerance);
      w.integer("max_solves", b.spec.trim.max_solves);
      e << YAML::EndMap;
    }
    if (b.spec.downwash.enabled) {
      const DownwashSpec& dw = b.spec.downwash;
      w.key("downwash");
      e << YAML::BeginMap;
      if (!dw.rotor.empty()) {
        w.name("rotor", dw.rotor);
      } else {
        w.vec3("hub", dw.hub);
        w.vec3("axis", dw.axis);
        w.num("radius", dw.radius);
        w.num("tip_speed", dw.tip_speed);
      }
      w.num("thrust_coefficient", dw.thrust_coefficient);
      w.num("factor", dw.factor);
      e << YAML::EndMap;
    }
    w.key("components");
    e << YAML::BeginSeq;
    for (const ComponentInput& c : b.components) {
      e << YAML::BeginMap;
      w.name("name", c.spec.name);
      w.placement(c.user_placement);
      emit_geometry(w, c);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  w.key("solver");
  e << YAML::BeginMap;
  w.num("far_field_ratio", spec.input.solver.far_field_ratio);
  w.num("steady_wake_length", spec.input.solver.steady_wake_length);
  w.word("linear_solver", spec.input.solver.linear_solver == SolverOptions::Linear::Dense     ? "dense"
                          : spec.input.solver.linear_solver == SolverOptions::Linear::Rebuild ? "rebuild"
                                                                                              : "auto");
  e << YAML::EndMap;
  if (spec.input.time.unsteady) {
    w.key("time");
    e << YAML::BeginMap;
    w.num("dt", spec.input.time.dt);
    w.integer("steps", spec.input.time.steps);
    w.word("start", spec.input.time.start == TimeSpec::Start::Steady ? "steady" : "impulsive");
    w.integer("start_rows", spec.input.time.start_rows);
    e << YAML::EndMap;
  }
  w.key("wake");
  e << YAML::BeginMap;
  w.word("rollup", spec.input.wake.rollup == WakeOptions::Rollup::Frozen ? "frozen" : "free");
  w.num("shed_fraction", spec.input.wake.shed_fraction);
  w.word("core", spec.input.wake.core == WakeOptions::Core::Smooth ? "smooth" : "cutoff");
  w.num("core_radius", spec.input.wake.core_radius);
  w.word("body_influence",
         spec.input.wake.body_influence == WakeOptions::BodyInfluence::Potential ? "potential" : "velocity");
  w.num("near_core_factor", spec.input.wake.near_core_factor);
  w.integer("max_rows", spec.input.wake.max_rows);
  w.word("summation", spec.input.wake.summation == WakeOptions::Summation::Direct     ? "direct"
                      : spec.input.wake.summation == WakeOptions::Summation::Treecode ? "treecode"
                                                                                      : "auto");
  w.num("treecode_theta", spec.input.wake.treecode_theta);
  w.integer("own_potential_rows", spec.input.wake.own_potential_rows);
  w.integer("merge_after", spec.input.wake.merge_after);
  e << YAML::EndMap;
  if (!spec.validation.empty()) {
    w.key("validation");
    e << YAML::BeginSeq;
    for (const ValidationSpec& v : spec.validation) {
      e << YAML::BeginMap;
      w.str("name", v.name);
      w.str("reference", v.reference);
      w.str("x_column", v.x_column);
      w.str("y_column", v.y_column);
      w.str("against", v.against);
      w.num("x_scale", v.x_scale);
      w.num("x_offset", v.x_offset);
      w.num("y_scale", v.y_scale);
      w.num("y_offset", v.y_offset);
      w.word("normalise", v.normalise_by_steady ? "steady" : "none");
      w.num("x_min", v.x_min);
      w.num("x_max", v.x_max);
      w.num("tolerance", v.tolerance);
      w.str("x_label", v.x_label);
      w.str("y_label", v.y_label);
      w.str("reference_label", v.reference_label);
      w.str("source", v.source);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  w.key("output");
  e << YAML::BeginMap;
  w.str("directory", spec.output.directory);
  w.integer("snapshot_every", spec.output.snapshot_every);
  w.boolean("section_loads", spec.input.section_loads);
  w.boolean("report", spec.output.report);
  w.key("render");
  if (!spec.output.render.enabled) {
    e << false;
  } else {
    e << YAML::BeginMap;
    if (spec.output.render.views.empty()) {
      w.word("camera", spec.output.render.camera);
    } else {
      w.key("views");
      e << YAML::BeginSeq;
      for (const RenderViewSpec& v : spec.output.render.views) {
        e << YAML::Flow << YAML::BeginMap;
        w.word("camera", v.camera);
        w.name("name", v.name);
        if (!v.field.empty()) w.word("field", v.field);
        e << YAML::EndMap;
      }
      e << YAML::EndSeq;
    }
    w.word("field", spec.output.render.field);
    w.key("size");
    e << YAML::Flow << YAML::BeginSeq << spec.output.render.width << spec.output.render.height << YAML::EndSeq;
    w.integer("every", spec.output.render.every);
    w.boolean("video", spec.output.render.video);
    w.num("fps", spec.output.render.fps);
    if (spec.output.render.wake_extent) w.num("wake_extent", *spec.output.render.wake_extent);
    e << YAML::EndMap;
  }
  w.key("probes");
  if (spec.input.probes.empty()) e << YAML::Flow;
  e << YAML::BeginSeq;
  for (const ProbeSpec& p : spec.input.probes) {
    e << YAML::Flow << YAML::BeginMap;
    w.name("name", p.name);
    w.name("body", p.body);
    w.vec3("point", p.point);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
  e << YAML::EndMap;
  return "# upanel case with every default filled in (docs/case-format.md); it parses back to the same case.\n" +
         std::string(e.c_str()) + "\n";
}

}  // namespace

namespace {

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
    InputProblem p;
    p.file = source_name;
    if (!e.mark.is_null()) {
      p.line = e.mark.line + 1;
      p.column = e.mark.column + 1;
    }
    p.message = "malformed YAML: " + e.msg;
    d.add(std::move(p));
    YAML::Node scratch;
    apply_overrides(d, scratch, overrides);  // so their syntax problems come in the same report
    throw InputError(d.take());
  }

  std::error_code ec;
  fs::path base = fs::absolute(fs::path(base_dir.empty() ? "." : base_dir), ec);
  if (ec) base = fs::path(base_dir);

  CaseInput in;
  try {
    apply_overrides(d, root, overrides);
    in = read_case(d, Item{root, root.Mark().is_null() ? YAML::Mark() : root.Mark(), ""}, base);
  } catch (const YAML::Exception& e) {
    // Readers avoid throwing conversions; this is a safety net that still names the place.
    d.report(e.mark, "", std::string("could not read the case: ") + e.msg);
  }
  if (!d.empty()) throw InputError(d.take());
  in.spec.resolved_yaml = emit_resolved(in);
  return in.spec;
}

CaseFile load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream file(path, std::ios::binary);
  std::error_code ec;
  if (!file || fs::is_directory(path, ec))
    throw IoError("cannot read case file '" + path +
                  "': " + (fs::exists(path, ec) ? "not a readable file" : "no such file"));
  std::ostringstream text;
  text << file.rdbuf();
  const fs::path dir = fs::absolute(fs::path(path), ec).parent_path();
  CaseFile spec = parse_case(text.str(), path, dir.string(), overrides);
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
