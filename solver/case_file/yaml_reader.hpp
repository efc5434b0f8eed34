// Reading mechanics of the case module: where values are, typed readers that report instead of
// throwing, and MapView, which checks a map's keys and writes the resolved echo of every value it
// reads (or defaults), so a key cannot be read one way and echoed another. Internal to
// upanel::case_file (its public face is case_parser.hpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "solver/case_file/enum_names.hpp"

namespace upanel::case_file {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kDeg = std::numbers::pi / 180.0;

// ---- text of messages

[[nodiscard]] std::string join_key(const std::string& parent, const std::string& key);
[[nodiscard]] std::string join_index(const std::string& parent, std::size_t i);
/// True when `prefix` is `path` or one of its ancestors ("a.b" for "a.b", "a.b.c", "a.b[0]").
[[nodiscard]] bool is_path_prefix(const std::string& prefix, const std::string& path);
/// A value cut to a length that keeps one bad list from flooding a message.
[[nodiscard]] std::string shorten(std::string s);
/// How a found value is named in "got X, expected Y" messages.
[[nodiscard]] std::string describe(const YAML::Node& n);
[[nodiscard]] std::string quote_list(const std::vector<std::string>& names);
[[nodiscard]] std::string lower(std::string s);
[[nodiscard]] std::string trim(const std::string& s);
/// The longest case, body, component or probe name: names are joined into file names (a
/// sweep's runs/NAME_sweep/member_K, the report's RUN_BODY_COEF.csv), which must stay under the
/// usual 255-byte limit of a file name.
inline constexpr std::size_t kMaxNameLength = 64;
/// Letters, digits, '_' and '-' (names end up in file names).
[[nodiscard]] bool is_valid_name(const std::string& s);

/// The problem of YAML text that does not parse, at the parser's line:column: its message,
/// with the usual cause named (a tab in the line's indentation), and nesting beyond the
/// parser's depth limit said as such; `what` ("a case file") is what the text should be.
[[nodiscard]] InputProblem malformed_yaml(const YAML::Exception& e, const std::string& source, const std::string& text,
                                          const std::string& what);

// ---- where problems are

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

  void report(const YAML::Mark& mark, const std::string& field, std::string message);
  void report_override(const std::string& override_text, std::string message);
  /// A problem inside another file the case refers to (a path table), at its own line:column.
  void report_in(const std::string& file, int line, int column, const std::string& field, std::string message);
  /// Where a value is, as report() would name it (the message left empty).
  [[nodiscard]] InputProblem locate(const YAML::Mark& mark, const std::string& field) const;
  void add(InputProblem p) { problems_.push_back(std::move(p)); }
  void add_override(AppliedOverride o) { overrides_.push_back(std::move(o)); }
  [[nodiscard]] bool empty() const { return problems_.empty(); }
  /// True when a problem was reported at `field` or below it ("freestream" for
  /// "freestream.speed"): checks that depend on that field are then left out, so a user reads
  /// the cause and not its consequences.
  [[nodiscard]] bool failed(const std::string& field) const;
  /// Problems reported from here on are checks across fields, listed after every problem of a
  /// single field whatever their lines: the cause comes before the consequence.
  void begin_cross_checks() { first_cross_check_ = problems_.size(); }
  [[nodiscard]] std::size_t count() const { return problems_.size(); }
  /// The problems of single fields: those of the case file in file order (line, column), then
  /// those of files it refers to (by file, then line), then those of --set overrides in their
  /// order; then the checks across fields in the same order.
  [[nodiscard]] std::vector<InputProblem> take();

  /// Keys a MapView read but did not echo (a bug of the reader: the echo would not give back
  /// the same case). parse_case fails with an internal error naming them.
  void add_unechoed(const std::string& field) { unechoed_.push_back(field); }
  [[nodiscard]] const std::vector<std::string>& unechoed() const { return unechoed_; }

 private:
  /// under = true: `field` is at or below an override's path; false: above it.
  [[nodiscard]] bool from_override(const std::string& field, bool under) const;

  std::string file_;
  std::vector<AppliedOverride> overrides_;
  std::vector<InputProblem> problems_;
  std::size_t first_cross_check_ = static_cast<std::size_t>(-1);
  std::vector<std::string> unechoed_;
};

/// A value in the tree with its canonical field path and the mark to report it at.
struct Item {
  YAML::Node node;
  YAML::Mark mark;
  std::string field;
};

/// Item `i` of the list `list` (its own mark when it has one).
[[nodiscard]] Item element(const Item& list, const YAML::Node& e, std::size_t i);

// ---- typed readers: report and return nullopt on a problem

/// Accepted interval of a number; the unit only decorates messages.
struct Limits {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  const char* unit = "";
  const char* why = "";  ///< the reason for a finite bound, shown when a value is outside it

  [[nodiscard]] bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
};

// The finite bounds of physical inputs (docs/case-format.md, "Ranges"). Lengths are metres:
// 1e6 m (1000 km) is beyond any body a panel method models, and the squares and cubes the
// geometry and the kernels form (areas, r^2, volumes) stay far from overflow. Speeds are m/s:
// the method is incompressible potential flow, and 1e4 m/s (Mach 30) bounds unit mistakes.
// Times are seconds: 1e6 s (11.6 days) bounds a step or a path far beyond any run.
inline constexpr double kMaxLength = 1e6;
inline constexpr double kMaxSpeed = 1e4;
inline constexpr double kMaxTime = 1e6;
inline constexpr const char* kLengthWhy =
    "lengths are metres: beyond 1000 km is a unit mistake, and areas and volumes must stay finite";
inline constexpr const char* kSpeedWhy =
    "speeds are m/s: beyond 10 km/s is a unit mistake for incompressible potential flow";
inline constexpr const char* kTimeWhy = "times are seconds: beyond 1e6 s, 11.6 days, is a unit mistake";
inline constexpr Limits kLength{0.0, kMaxLength, true, false, "m", kLengthWhy};  // > 0
inline constexpr Limits kCoordinate{-kMaxLength, kMaxLength, false, false, "m", kLengthWhy};
inline constexpr Limits kSpeed{0.0, kMaxSpeed, false, false, "m/s", kSpeedWhy};  // >= 0
inline constexpr Limits kVelocityComponent{-kMaxSpeed, kMaxSpeed, false, false, "m/s", kSpeedWhy};
inline constexpr Limits kAngle{-kInf, kInf, false, false, "deg"};
inline constexpr Limits kHalfTurn{-90.0, 90.0, true, true, "deg"};  // sweep, dihedral, twist
inline constexpr Limits kAnyNumber{-kInf, kInf, false, false, ""};

[[nodiscard]] std::string describe_limits(const Limits& l);
[[nodiscard]] std::optional<double> read_number(Diagnostics& d, const Item& it, const Limits& limits);
[[nodiscard]] std::optional<int> read_int(Diagnostics& d, const Item& it, int minimum);
[[nodiscard]] std::optional<bool> read_bool(Diagnostics& d, const Item& it);
[[nodiscard]] std::optional<std::string> read_string(Diagnostics& d, const Item& it,
                                                     const std::string& what = "a string");
[[nodiscard]] std::optional<std::string> read_name(Diagnostics& d, const Item& it);
/// One of a fixed set of words; a near miss gets a suggestion.
[[nodiscard]] std::optional<std::string> read_choice(Diagnostics& d, const Item& it,
                                                     const std::vector<std::string>& choices, const char* what = "");
[[nodiscard]] std::optional<Eigen::Vector3d> read_vec3(Diagnostics& d, const Item& it, const Limits& limits);

// ---- the echo

/// Echo values: numbers as the shortest text that reads back the same double.
[[nodiscard]] YAML::Node echo_number(double v);
[[nodiscard]] YAML::Node echo_int(long long v);
[[nodiscard]] YAML::Node echo_bool(bool v);
/// A flow-style list [x, y, z].
[[nodiscard]] YAML::Node echo_vec3(const Eigen::Vector3d& v);
/// An empty flow-style list [].
[[nodiscard]] YAML::Node echo_empty_list();
/// Text shown in double quotes (descriptions, paths, labels, airfoil digits such as "0012",
/// which a plain scalar would make look like a number); names and words stay plain.
[[nodiscard]] YAML::Node echo_text(const std::string& s);
/// The echo as YAML text: flow style where a node asks for it, echo_text in double quotes.
[[nodiscard]] std::string emit_echo(const YAML::Node& echo);

/// A map node with its keys checked: not a map, duplicate keys and unknown keys are reported.
/// Every typed accessor also writes what it returns (the value given, or the default) under the
/// key into `echo`, the resolved case's node for this map; other keys are echoed with echo() or
/// declared consumed with consume(). A key that is present and neither read by an accessor,
/// echoed nor consumed is registered in Diagnostics::unechoed when the view is destroyed.
class MapView {
 public:
  /// An empty value (`reference:` with nothing after it) is read as an empty map. `echo` is a
  /// handle into the resolved echo (a node of the parent's map or list, possibly not yet
  /// assigned); a map read only to check it passes a scratch node.
  MapView(Diagnostics& d, Item self, YAML::Node echo);
  ~MapView();
  MapView(const MapView&) = delete;
  MapView& operator=(const MapView&) = delete;

  /// Reports every key not in `allowed`; `what` names the map in the message ("for type 'sphere'").
  void check_keys(const std::vector<std::string>& allowed, const std::string& what = "");

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] bool has(const std::string& key) const { return find(key) != nullptr; }
  [[nodiscard]] const Item& self() const { return self_; }
  [[nodiscard]] std::string path(const std::string& key) const { return join_key(self_.field, key); }
  [[nodiscard]] Diagnostics& diagnostics() const { return d_; }

  /// The value of a key, not echoed (the caller echoes or consumes it).
  [[nodiscard]] std::optional<Item> get(const std::string& key) const;
  /// The value of a required key; reports it missing. Not echoed.
  [[nodiscard]] std::optional<Item> require(const std::string& key, const std::string& hint = "") const;

  // Echoing accessors.
  [[nodiscard]] std::optional<double> number(const std::string& key, const Limits& limits);
  [[nodiscard]] double number_or(const std::string& key, double fallback, const Limits& limits);
  [[nodiscard]] std::optional<double> required_number(const std::string& key, const Limits& limits);
  [[nodiscard]] int int_or(const std::string& key, int fallback, int minimum);
  [[nodiscard]] std::optional<int> required_int(const std::string& key, int minimum);
  [[nodiscard]] bool bool_or(const std::string& key, bool fallback);
  [[nodiscard]] Eigen::Vector3d vec3_or(const std::string& key, const Eigen::Vector3d& fallback, const Limits& limits);
  [[nodiscard]] std::optional<Eigen::Vector3d> vec3(const std::string& key, const Limits& limits);
  /// Text, echoed in double quotes (echo_text).
  [[nodiscard]] std::optional<std::string> text(const std::string& key, const std::string& what = "a string");
  [[nodiscard]] std::string text_or(const std::string& key, const std::string& fallback,
                                    const std::string& what = "a string");
  [[nodiscard]] std::optional<std::string> name(const std::string& key, bool required);
  /// A word of `words` (a near miss gets a suggestion); the default when absent or wrong.
  template <class E, std::size_t N>
  [[nodiscard]] E choice_or(const std::string& key, const Words<E, N>& words, E fallback, const char* what = "") {
    const std::optional<Item> it = get(key);
    E v = fallback;
    if (it)
      if (const std::optional<std::string> s = read_choice(d_, *it, word_list(words), what)) v = *value_of(words, *s);
    echo(key, YAML::Node(std::string(word_of(words, v))));
    return v;
  }
  /// Like choice_or, but nothing when absent (and nothing echoed).
  template <class E, std::size_t N>
  [[nodiscard]] std::optional<E> choice(const std::string& key, const Words<E, N>& words, const char* what = "") {
    const std::optional<Item> it = get(key);
    if (!it) return std::nullopt;
    consume(key);
    const std::optional<std::string> s = read_choice(d_, *it, word_list(words), what);
    if (!s) return std::nullopt;
    const E v = *value_of(words, *s);
    echo(key, YAML::Node(std::string(word_of(words, v))));
    return v;
  }

  /// Writes `value` under `key` in the echo (and marks the key consumed).
  void echo(const std::string& key, const YAML::Node& value);
  /// The key is read and deliberately not echoed as given (its resolved form is echoed elsewhere).
  void consume(const std::string& key);
  /// The echo node of this map (for a child map or list the reader fills itself).
  [[nodiscard]] YAML::Node echo_node() const { return echo_; }
  /// The echo node for the value under `key`, marked consumed: a child map or list.
  [[nodiscard]] YAML::Node echo_child(const std::string& key);
  /// Echo this map in flow style ({a: 1, b: 2}).
  void flow();

 private:
  struct Entry {
    std::string key;
    YAML::Mark key_mark;
    Item value;
    bool consumed = false;
  };
  [[nodiscard]] const Entry* find(const std::string& key) const;
  [[nodiscard]] Entry* find(const std::string& key);

  Diagnostics& d_;
  Item self_;
  YAML::Node echo_;
  bool valid_ = true;
  std::vector<Entry> entries_;
};

/// A list of maps each with a unique `name` (bodies, components, probes, views): reports
/// duplicates with the line of the first, returns the names ("" where missing or invalid).
class NameRegistry {
 public:
  NameRegistry(std::string what, std::string owner = "") : what_(std::move(what)), owner_(std::move(owner)) {}
  /// Records `name` read at `at`; reports it when it is a duplicate.
  void add(Diagnostics& d, const std::string& name, const Item& at);

 private:
  std::string what_, owner_;
  std::vector<std::pair<std::string, int>> seen_;  // name, line (0 = unknown)
};

}  // namespace upanel::case_file
