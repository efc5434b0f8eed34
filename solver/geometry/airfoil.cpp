// Airfoil sections: NACA 4/5-digit generators, Selig/Lednicer readers and resampling.
#include "solver/geometry/airfoil.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "common/errors.hpp"
#include "common/file_io.hpp"

namespace upanel::geometry {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Fewest points a file may have: fewer cannot describe both surfaces and a round nose.
constexpr int kMinFilePoints = 10;

/// Fewest points per side naca_airfoil accepts; fewer cannot resolve the nose.
constexpr int kMinNacaPointsPerSide = 4;

/// Lednicer count lines hold point counts (>= 2); Selig data rows hold x <= ~1 and |z| << 1. A
/// first data row of two whole numbers above this is a count line.
constexpr double kLednicerCountThreshold = 1.5;

/// A trailing-edge gap above this fraction of the contour's extent means the first and last
/// rows are not both at the TE (one surface only, wrong order): blunt sections, even flatback
/// wind-turbine roots, stay well below it.
constexpr double kMaxTeGapFraction = 0.2;

/// Relative gap (of the chord) below which the two trailing-edge points count as coincident.
constexpr double kClosedTeTolerance = 1e-12;

/// Relative snap distance: a spline leading edge this close to a data point is that point, so
/// symmetric sections keep their LE exactly at (0, 0).
constexpr double kLeSnapTolerance = 1e-12;

// ---------------------------------------------------------------------------------------------
// NACA sections

struct NacaParams {
  enum class Kind { FourDigit, FiveDigit, FiveDigitReflexed };
  Kind kind = Kind::FourDigit;
  std::string canonical;  // e.g. "NACA 23012"
  double thickness = 0.12;
  // 4-digit
  double max_camber = 0.0;
  double camber_position = 0.0;
  // 5-digit
  double m = 0.0;
  double k1 = 0.0;
  double k2_over_k1 = 0.0;
};

std::string trim(const std::string& s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

/// Parses a designation; returns the reason it is not one in `why` when it fails.
std::optional<NacaParams> parse_naca(const std::string& ref, std::string* why) {
  std::string s;
  for (char c : trim(ref)) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s.rfind("naca", 0) == 0) {
    s = s.substr(4);
    while (!s.empty() && (s.front() == ' ' || s.front() == '-' || s.front() == '_')) s.erase(s.begin());
  }
  const bool all_digits = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!all_digits || (s.size() != 4 && s.size() != 5)) {
    if (why) *why = "expected a NACA 4-digit (e.g. 0012, 2412) or 5-digit (e.g. 23012) designation";
    return std::nullopt;
  }
  auto digit = [&](std::size_t i) { return s[i] - '0'; };
  NacaParams p;
  const int tt = 10 * digit(s.size() - 2) + digit(s.size() - 1);
  if (tt == 0) {
    if (why) *why = "thickness digits are 00, expected a thickness of 1..99 % chord";
    return std::nullopt;
  }
  p.thickness = tt / 100.0;
  if (s.size() == 4) {
    p.kind = NacaParams::Kind::FourDigit;
    p.max_camber = digit(0) / 100.0;
    p.camber_position = digit(1) / 10.0;
    if (p.max_camber > 0.0 && p.camber_position == 0.0) {
      if (why) *why = "cambered 4-digit section with camber position 0, expected a second digit 1..9";
      return std::nullopt;
    }
    if (p.max_camber == 0.0) p.camber_position = 0.0;
    p.canonical = "NACA " + s;
    return p;
  }
  // 5-digit LPQXX: design lift coefficient 0.15 L, max camber position P/20, Q = 1 reflexed.
  // Constants for L = 2 (C_l = 0.3) from Abbott & von Doenhoff, Theory of Wing Sections, §6.6;
  // k1 scales linearly with the design lift coefficient.
  const int l = digit(0);
  const int pp = digit(1);
  const int q = digit(2);
  if (l == 0) {
    if (why) *why = "5-digit section with design-lift digit 0, expected 1..9";
    return std::nullopt;
  }
  static constexpr std::array<std::array<double, 2>, 5> kStandard = {
      {{0.0580, 361.400}, {0.1260, 51.640}, {0.2025, 15.957}, {0.2900, 6.643}, {0.3910, 3.230}}};
  static constexpr std::array<std::array<double, 3>, 4> kReflexed = {
      {{0.1300, 51.990, 0.000764}, {0.2170, 15.793, 0.00677}, {0.3180, 6.520, 0.0303}, {0.4410, 3.191, 0.1355}}};
  if (q == 0) {
    if (pp < 1 || pp > 5) {
      if (why) *why = "5-digit camber-position digit " + std::to_string(pp) + ", expected 1..5 (210xx..250xx)";
      return std::nullopt;
    }
    p.kind = NacaParams::Kind::FiveDigit;
    p.m = kStandard[pp - 1][0];
    p.k1 = kStandard[pp - 1][1] * l / 2.0;
  } else if (q == 1) {
    if (pp < 2 || pp > 5) {
      if (why) *why = "reflexed 5-digit camber-position digit " + std::to_string(pp) + ", expected 2..5 (221xx..251xx)";
      return std::nullopt;
    }
    p.kind = NacaParams::Kind::FiveDigitReflexed;
    p.m = kReflexed[pp - 2][0];
    p.k1 = kReflexed[pp - 2][1] * l / 2.0;
    p.k2_over_k1 = kReflexed[pp - 2][2];
  } else {
    if (why) *why = "5-digit reflex digit " + std::to_string(q) + ", expected 0 (standard) or 1 (reflexed)";
    return std::nullopt;
  }
  p.canonical = "NACA " + s;
  return p;
}

/// Mean camber line z_c(x) and its slope dz_c/dx, x in [0, 1].
void naca_camber(const NacaParams& p, double x, double& yc, double& dyc) {
  switch (p.kind) {
    case NacaParams::Kind::FourDigit: {
      const double m = p.max_camber;
      const double pc = p.camber_position;
      if (m == 0.0) {
        yc = 0.0;
        dyc = 0.0;
      } else if (x < pc) {
        yc = m / (pc * pc) * (2.0 * pc * x - x * x);
        dyc = 2.0 * m / (pc * pc) * (pc - x);
      } else {
        const double q = (1.0 - pc) * (1.0 - pc);
        yc = m / q * ((1.0 - 2.0 * pc) + 2.0 * pc * x - x * x);
        dyc = 2.0 * m / q * (pc - x);
      }
      return;
    }
    case NacaParams::Kind::FiveDigit: {
      const double m = p.m;
      const double k1 = p.k1;
      if (x < m) {
        yc = k1 / 6.0 * (x * x * x - 3.0 * m * x * x + m * m * (3.0 - m) * x);
        dyc = k1 / 6.0 * (3.0 * x * x - 6.0 * m * x + m * m * (3.0 - m));
      } else {
        yc = k1 * m * m * m / 6.0 * (1.0 - x);
        dyc = -k1 * m * m * m / 6.0;
      }
      return;
    }
    case NacaParams::Kind::FiveDigitReflexed: {
      const double m = p.m;
      const double k1 = p.k1;
      const double r = p.k2_over_k1;
      const double a = r * std::pow(1.0 - m, 3) + m * m * m;
      const double d = x - m;
      if (x < m) {
        yc = k1 / 6.0 * (d * d * d - a * x + m * m * m);
        dyc = k1 / 6.0 * (3.0 * d * d - a);
      } else {
        yc = k1 / 6.0 * (r * d * d * d - a * x + m * m * m);
        dyc = k1 / 6.0 * (3.0 * r * d * d - a);
      }
      return;
    }
  }
}

/// Half thickness with the closed-trailing-edge last coefficient (-0.1036 instead of -0.1015).
double naca_half_thickness(double t, double x) {
  return 5.0 * t * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
}

// ---------------------------------------------------------------------------------------------
// Natural cubic spline through the whole contour (TE -> upper -> LE -> lower -> TE), in the
// cumulative chord-length parameter. The trailing-edge corner is the two free ends, the nose is
// interior, so the round leading edge is resolved between data points.

class ContourSpline {
 public:
  explicit ContourSpline(const Eigen::MatrixX2d& pts) {
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      if (!s_.empty() && std::hypot(pts(i, 0) - x_.back(), pts(i, 1) - z_.back()) == 0.0) continue;
      s_.push_back(s_.empty() ? 0.0 : s_.back() + std::hypot(pts(i, 0) - x_.back(), pts(i, 1) - z_.back()));
      x_.push_back(pts(i, 0));
      z_.push_back(pts(i, 1));
    }
    mx_ = second_derivatives(x_);
    mz_ = second_derivatives(z_);
  }

  [[nodiscard]] int knots() const { return static_cast<int>(s_.size()); }
  [[nodiscard]] double s(int i) const { return s_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double x_at_knot(int i) const { return x_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double z_at_knot(int i) const { return z_[static_cast<std::size_t>(i)]; }

  /// Interval index i with s in [s_i, s_{i+1}].
  [[nodiscard]] int interval(double s) const {
    const auto it = std::upper_bound(s_.begin(), s_.end(), s);
    int i = static_cast<int>(it - s_.begin()) - 1;
    return std::clamp(i, 0, knots() - 2);
  }

  [[nodiscard]] double x(double s) const { return eval(x_, mx_, s); }
  [[nodiscard]] double z(double s) const { return eval(z_, mz_, s); }

  /// Parameter of the minimum of x(s) (the leading edge), searched over every interval.
  [[nodiscard]] double argmin_x() const {
    double best_s = s_[0];
    double best_x = x_[0];
    for (int i = 0; i + 1 < knots(); ++i) {
      auto consider = [&](double sv) {
        const double xv = x(sv);
        if (xv < best_x) {
          best_x = xv;
          best_s = sv;
        }
      };
      consider(s_[static_cast<std::size_t>(i) + 1]);
      // x(s) on the interval is a cubic in t = s - s_i: solve x'(t) = 0.
      const double h = s_[static_cast<std::size_t>(i) + 1] - s_[static_cast<std::size_t>(i)];
      const double m0 = mx_[static_cast<std::size_t>(i)];
      const double m1 = mx_[static_cast<std::size_t>(i) + 1];
      const double y0 = x_[static_cast<std::size_t>(i)];
      const double y1 = x_[static_cast<std::size_t>(i) + 1];
      // x(t) = y0 + b t + m0/2 t^2 + (m1-m0)/(6h) t^3
      const double b = (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0;
      const double qa = (m1 - m0) / (2.0 * h);
      const double qb = m0;
      const double qc = b;
      std::vector<double> roots;
      if (std::abs(qa) < 1e-300) {
        if (qb != 0.0) roots.push_back(-qc / qb);
      } else {
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc >= 0.0) {
          const double sq = std::sqrt(disc);
          roots.push_back((-qb + sq) / (2.0 * qa));
          roots.push_back((-qb - sq) / (2.0 * qa));
        }
      }
      for (double t : roots)
        if (t > 0.0 && t < h) consider(s_[static_cast<std::size_t>(i)] + t);
    }
    return best_s;
  }

  /// Parameter in [lo, hi] where x(s) = target, taking the root closest to `from` (lo or hi):
  /// the first data interval, walking away from `from`, whose end values bracket the target.
  [[nodiscard]] double solve_x(double target, double lo, double hi, bool from_lo) const {
    std::vector<double> cuts{lo};
    for (int i = 0; i < knots(); ++i)
      if (s_[static_cast<std::size_t>(i)] > lo && s_[static_cast<std::size_t>(i)] < hi)
        cuts.push_back(s_[static_cast<std::size_t>(i)]);
    cuts.push_back(hi);
    if (!from_lo) std::reverse(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      double a = cuts[k];
      double b = cuts[k + 1];
      double fa = x(a) - target;
      const double fb = x(b) - target;
      if (fa == 0.0) return a;
      if (fb == 0.0) return b;
      if ((fa < 0.0) == (fb < 0.0)) continue;
      for (int it = 0; it < 200 && a != b; ++it) {
        const double mid = 0.5 * (a + b);
        if (mid == a || mid == b) break;
        const double fm = x(mid) - target;
        if ((fm < 0.0) == (fa < 0.0)) {
          a = mid;
          fa = fm;
        } else {
          b = mid;
        }
      }
      return 0.5 * (a + b);
    }
    // No bracket (target outside the surface's x range by rounding): nearest end.
    return std::abs(x(lo) - target) < std::abs(x(hi) - target) ? lo : hi;
  }

 private:
  [[nodiscard]] std::vector<double> second_derivatives(const std::vector<double>& y) const {
    const std::size_t n = s_.size();
    std::vector<double> m(n, 0.0);
    if (n < 3) return m;
    // Tridiagonal system for interior second derivatives, natural ends (m_0 = m_{n-1} = 0).
    std::vector<double> diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = s_[i] - s_[i - 1];
      const double h1 = s_[i + 1] - s_[i];
      diag[i] = (h0 + h1) / 3.0;
      upper[i] = h1 / 6.0;
      rhs[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
    }
    // Thomas algorithm on rows 1..n-2 (lower coefficient of row i is h0/6).
    for (std::size_t i = 2; i + 1 < n; ++i) {
      const double lower = (s_[i] - s_[i - 1]) / 6.0;
      const double w = lower / diag[i - 1];
      diag[i] -= w * upper[i - 1];
      rhs[i] -= w * rhs[i - 1];
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
      if (i == 1) break;
    }
    return m;
  }

  [[nodiscard]] double eval(const std::vector<double>& y, const std::vector<double>& m, double s) const {
    const int i = interval(s);
    const std::size_t u = static_cast<std::size_t>(i);
    const double h = s_[u + 1] - s_[u];
    const double a = (s_[u + 1] - s) / h;
    const double b = (s - s_[u]) / h;
    return a * y[u] + b * y[u + 1] + ((a * a * a - a) * m[u] + (b * b * b - b) * m[u + 1]) * h * h / 6.0;
  }

  std::vector<double> s_, x_, z_, mx_, mz_;
};

// ---------------------------------------------------------------------------------------------
// Files

struct RawPoint {
  double x = 0.0;
  double z = 0.0;
  int line = 0;
};

InputProblem file_problem(const std::string& path, int line, const std::string& message) {
  InputProblem p;
  p.file = path;
  p.line = line;
  p.message = message;
  return p;
}

std::vector<std::string> split_tokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::string cur;
  for (char c : line) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == ';') {
      if (!cur.empty()) tokens.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) tokens.push_back(cur);
  return tokens;
}

/// Strict number parse: the whole token must be a number (std::strtod also accepts nan/inf).
bool parse_number(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0';
}

/// Proper intersection of segments p1p2 and p3p4 (touching at shared ends does not count).
bool segments_cross(const RawPoint& p1, const RawPoint& p2, const RawPoint& p3, const RawPoint& p4) {
  auto orient = [](const RawPoint& a, const RawPoint& b, const RawPoint& c) {
    return (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
  };
  const double d1 = orient(p3, p4, p1);
  const double d2 = orient(p3, p4, p2);
  const double d3 = orient(p1, p2, p3);
  const double d4 = orient(p1, p2, p4);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool is_naca_designation(const std::string& ref) { return parse_naca(ref, nullptr).has_value(); }

Airfoil naca_airfoil(const std::string& designation, int points_per_side) {
  std::string why;
  const std::optional<NacaParams> params = parse_naca(designation, &why);
  if (!params) {
    InputProblem p;
    p.field = "airfoil";
    p.message = "got '" + designation + "', " + why;
    throw InputError(p);
  }
  if (points_per_side < kMinNacaPointsPerSide) {
    InputProblem p;
    p.field = "points_per_side";
    p.message = "got " + std::to_string(points_per_side) + ", expected >= " + std::to_string(kMinNacaPointsPerSide);
    throw InputError(p);
  }
  const int n = points_per_side;
  Airfoil foil;
  foil.name = params->canonical;
  foil.points.resize(2 * n + 1, 2);
  // Cosine distribution of the chordwise parameter resolves the nose and the trailing edge.
  for (int i = 0; i <= n; ++i) {
    const double x = 0.5 * (1.0 - std::cos(kPi * i / n));
    double yc = 0.0;
    double dyc = 0.0;
    naca_camber(*params, x, yc, dyc);
    const double yt = naca_half_thickness(params->thickness, x);
    const double theta = std::atan(dyc);
    const double s = std::sin(theta);
    const double c = std::cos(theta);
    // Upper surface from the TE (i = n) to the LE (i = 0) at rows 0..n; lower from LE to TE.
    foil.points(n - i, 0) = x - yt * s;
    foil.points(n - i, 1) = yc + yt * c;
    foil.points(n + i, 0) = x + yt * s;
    foil.points(n + i, 1) = yc - yt * c;
  }
  // The closed-TE thickness vanishes at x = 1 and every camber line ends at (1, 0).
  foil.points.row(0) << 1.0, 0.0;
  foil.points.row(2 * n) << 1.0, 0.0;
  foil.points.row(n) << 0.0, 0.0;
  return foil;
}

Airfoil read_airfoil_file(const std::string& path) {
  if (const std::string why = input_file_problem(path); !why.empty() && why != "no such file")
    throw InputError(file_problem(path, 0, "cannot open airfoil file: it " + why));
  std::ifstream in(path);
  if (!in) {
    throw InputError(file_problem(path, 0, "cannot open airfoil file (missing or unreadable)"));
  }
  Airfoil foil;
  std::vector<RawPoint> rows;
  std::string line;
  int line_no = 0;
  bool have_name = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> tokens = split_tokens(t);
    if (!have_name) {
      have_name = true;
      // A first line that is a plain "x z" row with x near the chord range is data: the file
      // has no name line. Anything else (including Lednicer's count line) is the name.
      double a = 0.0;
      double b = 0.0;
      const bool numeric_row = tokens.size() == 2 && parse_number(tokens[0], a) && parse_number(tokens[1], b);
      if (!numeric_row) {
        foil.name = t;
        continue;
      }
      foil.name = std::filesystem::path(path).stem().string();
    }
    if (tokens.size() != 2) {
      throw InputError(
          file_problem(path, line_no,
                       "got " + std::to_string(tokens.size()) + " values in '" + t + "', expected two numbers 'x z'"));
    }
    RawPoint p;
    p.line = line_no;
    for (int k = 0; k < 2; ++k) {
      double v = 0.0;
      if (!parse_number(tokens[static_cast<std::size_t>(k)], v)) {
        throw InputError(
            file_problem(path, line_no,
                         "'" + tokens[static_cast<std::size_t>(k)] + "' is not a number, expected two numbers 'x z'"));
      }
      if (!std::isfinite(v)) {
        throw InputError(file_problem(
            path, line_no,
            "non-finite value '" + tokens[static_cast<std::size_t>(k)] + "', expected finite coordinates"));
      }
      (k == 0 ? p.x : p.z) = v;
    }
    rows.push_back(p);
  }
  if (in.bad()) throw IoError("error reading airfoil file '" + path + "'");
  if (!have_name) throw InputError(file_problem(path, 0, "file is empty, expected a name line and 'x z' rows"));

  // Lednicer: a count line "NU NL", then the upper then the lower surface, each LE -> TE.
  std::vector<RawPoint> pts;
  const bool lednicer = !rows.empty() && rows[0].x > kLednicerCountThreshold && rows[0].z > kLednicerCountThreshold &&
                        rows[0].x == std::floor(rows[0].x) && rows[0].z == std::floor(rows[0].z);
  if (lednicer) {
    const RawPoint counts = rows[0];
    const double nu_d = counts.x;
    const double nl_d = counts.z;
    const std::size_t found = rows.size() - 1;
    // Compared as doubles (exact for any count a file can hold): a count like 1e20 does not
    // fit a size_t, and converting it would be undefined (found by fuzzing).
    if (nu_d + nl_d != static_cast<double>(found)) {
      const auto count = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.0f", v);
        return std::string(buf);
      };
      throw InputError(file_problem(path, counts.line,
                                    "Lednicer count line announces " + count(nu_d) + " upper + " + count(nl_d) +
                                        " lower points, found " + std::to_string(found) + " coordinate rows"));
    }
    const auto nu = static_cast<std::size_t>(nu_d);  // both <= found now
    std::vector<RawPoint> upper(rows.begin() + 1, rows.begin() + 1 + static_cast<std::ptrdiff_t>(nu));
    std::vector<RawPoint> lower(rows.begin() + 1 + static_cast<std::ptrdiff_t>(nu), rows.end());
    for (auto it = upper.rbegin(); it != upper.rend(); ++it) pts.push_back(*it);
    std::size_t first_lower = 0;
    if (!lower.empty() && !upper.empty() && lower[0].x == upper[0].x && lower[0].z == upper[0].z) first_lower = 1;
    for (std::size_t i = first_lower; i < lower.size(); ++i) pts.push_back(lower[i]);
  } else {
    pts = rows;
  }

  const int last_line = pts.empty() ? line_no : pts.back().line;
  if (static_cast<int>(pts.size()) < kMinFilePoints) {
    throw InputError(file_problem(path, last_line,
                                  "only " + std::to_string(pts.size()) + " coordinate rows, expected at least " +
                                      std::to_string(kMinFilePoints)));
  }

  // Close a blunt trailing edge by moving both TE points to their midpoint.
  const double xmin0 = std::min_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.x < b.x; })->x;
  const double xmax0 = std::max_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.x < b.x; })->x;
  const double zmin0 = std::min_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.z < b.z; })->z;
  const double zmax0 = std::max_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.z < b.z; })->z;
  const double extent = std::max(xmax0 - xmin0, zmax0 - zmin0);
  if (!(extent > 0.0)) {
    throw InputError(file_problem(path, pts.front().line, "all points coincide, expected an airfoil contour"));
  }
  {
    RawPoint& a = pts.front();
    RawPoint& b = pts.back();
    const double gap = std::hypot(a.x - b.x, a.z - b.z);
    if (gap > kMaxTeGapFraction * extent) {
      throw InputError(file_problem(path, b.line,
                                    "first row (line " + std::to_string(a.line) + ") and last row are " +
                                        std::to_string(gap) +
                                        " apart, expected both at the trailing edge (order "
                                        "TE -> upper surface -> LE -> lower surface -> TE)"));
    }
    if (std::hypot(a.x - b.x, a.z - b.z) > kClosedTeTolerance * extent) {
      const double mx = 0.5 * (a.x + b.x);
      const double mz = 0.5 * (a.z + b.z);
      a.x = b.x = mx;
      a.z = b.z = mz;
    } else {
      b.x = a.x;
      b.z = a.z;
    }
  }
  // Drop repeated consecutive points (some files repeat the LE).
  {
    std::vector<RawPoint> unique;
    for (const RawPoint& p : pts)
      if (unique.empty() || unique.back().x != p.x || unique.back().z != p.z) unique.push_back(p);
    pts.swap(unique);
  }

  // Leading edge: the point of minimum x. It must be interior (the contour runs TE -> LE -> TE).
  std::size_t ile = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].x < pts[ile].x) ile = i;
  if (ile < 2 || ile + 2 >= pts.size()) {
    throw InputError(file_problem(path, pts[ile].line,
                                  "the point of smallest x is at the " + std::string(ile < 2 ? "start" : "end") +
                                      " of the contour, expected the order TE -> upper surface -> LE -> lower "
                                      "surface -> TE (Selig) or a Lednicer count line"));
  }
  const double te_x = pts.front().x;
  const double te_z = pts.front().z;
  const double chord = std::hypot(te_x - pts[ile].x, te_z - pts[ile].z);
  if (!(chord > 0.0)) {
    throw InputError(file_problem(path, pts[ile].line, "zero chord (LE and TE coincide), expected an airfoil contour"));
  }

  // Self-intersection: the surfaces must not cross (swapped columns, mixed-up blocks, ...).
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    for (std::size_t j = i + 2; j + 1 < pts.size(); ++j) {
      if (i == 0 && j + 2 == pts.size()) continue;  // the two TE segments share the TE point
      if (segments_cross(pts[i], pts[i + 1], pts[j], pts[j + 1])) {
        throw InputError(file_problem(path, pts[j].line,
                                      "the contour crosses itself (segment at line " + std::to_string(pts[i].line) +
                                          " crosses segment at line " + std::to_string(pts[j].line) +
                                          "), expected a simple closed airfoil contour"));
      }
    }
  }

  // Normalise: LE to (0, 0), the TE onto (1, 0) (rotation and scale of the chord line).
  const double ux = (te_x - pts[ile].x) / chord;
  const double uz = (te_z - pts[ile].z) / chord;
  const double lx = pts[ile].x;
  const double lz = pts[ile].z;
  foil.points.resize(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double dx = pts[i].x - lx;
    const double dz = pts[i].z - lz;
    foil.points(static_cast<Eigen::Index>(i), 0) = (dx * ux + dz * uz) / chord;
    foil.points(static_cast<Eigen::Index>(i), 1) = (-dx * uz + dz * ux) / chord;
  }
  foil.points.row(static_cast<Eigen::Index>(ile)) << 0.0, 0.0;
  foil.points.row(0) << 1.0, 0.0;
  foil.points.row(foil.points.rows() - 1) << 1.0, 0.0;

  // Orientation: Selig order (upper first) encloses positive area in (x, z). A file listing the
  // lower surface first is reversed; a contour with no area is not a thick section.
  double area2 = 0.0;
  for (Eigen::Index i = 0; i + 1 < foil.points.rows(); ++i)
    area2 += foil.points(i, 0) * foil.points(i + 1, 1) - foil.points(i + 1, 0) * foil.points(i, 1);
  const double height = foil.points.col(1).maxCoeff() - foil.points.col(1).minCoeff();
  if (height > 1.0) {
    throw InputError(file_problem(path, pts.front().line,
                                  "contour is taller than its chord (height " + std::to_string(height) +
                                      " chords), expected 'x z' columns with x along the chord"));
  }
  if (std::abs(area2) < 1e-8) {
    throw InputError(
        file_problem(path, pts.front().line, "contour encloses no area, expected a section with thickness"));
  }
  if (area2 < 0.0) foil.points = foil.points.colwise().reverse().eval();
  if (foil.name.empty()) foil.name = std::filesystem::path(path).stem().string();
  return foil;
}

Airfoil load_airfoil(const std::string& ref) {
  if (is_naca_designation(ref)) return naca_airfoil(ref);
  std::error_code ec;
  if (const std::string why = input_file_problem(ref); !why.empty()) {
    InputProblem p;
    p.file = ref;
    p.field = "airfoil";
    p.message =
        why == "no such file"
            ? "'" + ref + "' is neither a NACA designation (e.g. 'NACA 0012', '23012') nor an existing airfoil file"
            : "'" + ref + "' " + why;
    throw InputError(p);
  }
  return read_airfoil_file(ref);
}

Eigen::VectorXd spacing_fractions(int n, Spacing spacing) {
  if (n < 1) {
    InputProblem p;
    p.field = "panels";
    p.message = "got " + std::to_string(n) + " panels, expected >= 1";
    throw InputError(p);
  }
  Eigen::VectorXd f(n + 1);
  for (int i = 0; i <= n; ++i) {
    f(i) = spacing == Spacing::Cosine ? 0.5 * (1.0 - std::cos(kPi * i / n)) : static_cast<double>(i) / n;
  }
  f(0) = 0.0;
  f(n) = 1.0;
  return f;
}

Airfoil resample_airfoil(const Airfoil& airfoil, int panels_per_side, Spacing spacing) {
  if (panels_per_side < 1) {
    InputProblem p;
    p.field = "chordwise_panels";
    p.message = "got " + std::to_string(panels_per_side) + ", expected >= 1";
    throw InputError(p);
  }
  if (airfoil.points.rows() < 5) {
    InputProblem p;
    p.field = "airfoil";
    p.message =
        "airfoil '" + airfoil.name + "' has " + std::to_string(airfoil.points.rows()) + " points, expected at least 5";
    throw InputError(p);
  }
  const ContourSpline spline(airfoil.points);
  const double s_end = spline.s(spline.knots() - 1);
  double s_le = spline.argmin_x();
  // Snap to a data point when the spline minimum is (to rounding) that point.
  {
    const int i = spline.interval(s_le);
    for (int k : {i, i + 1}) {
      if (std::abs(spline.s(k) - s_le) <= kLeSnapTolerance * s_end) s_le = spline.s(k);
    }
  }
  const double x_le = spline.x(s_le);
  const double z_le = spline.z(s_le);
  const double x_te_upper = spline.x_at_knot(0);
  const double x_te_lower = spline.x_at_knot(spline.knots() - 1);
  const Eigen::VectorXd f = spacing_fractions(panels_per_side, spacing);
  const int n = panels_per_side;

  Airfoil out;
  out.name = airfoil.name;
  out.points.resize(2 * n + 1, 2);
  out.points.row(n) << x_le, z_le;
  out.points.row(0) << spline.x_at_knot(0), spline.z_at_knot(0);
  out.points.row(2 * n) << spline.x_at_knot(spline.knots() - 1), spline.z_at_knot(spline.knots() - 1);
  for (int i = 1; i < n; ++i) {
    const double xu = x_le + f(i) * (x_te_upper - x_le);
    const double su = spline.solve_x(xu, 0.0, s_le, /*from_lo=*/false);
    out.points.row(n - i) << xu, spline.z(su);
    const double xl = x_le + f(i) * (x_te_lower - x_le);
    const double sl = spline.solve_x(xl, s_le, s_end, /*from_lo=*/true);
    out.points.row(n + i) << xl, spline.z(sl);
  }
  return out;
}

}  // namespace upanel::geometry
