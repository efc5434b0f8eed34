// Parametric wing and blade meshes: lofted airfoil sections, trailing-edge segments, tip caps.
#include "solver/geometry/wing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace upanel::geometry {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Points per side of generated NACA sections before resampling: the resampled contour is
/// then within ~1e-7 chord of the analytic one for any practical chordwise_panels.
constexpr int kNacaPointsPerSide = 200;

/// Fewest chordwise panels per surface: one panel per side would give a flat, volume-less
/// section.
constexpr int kMinChordwisePanels = 2;

/// A section whose chord is below this fraction of the largest chord is a pointed tip.
constexpr double kCollapsedChordFraction = 1e-12;

/// Largest twist magnitude accepted [deg]; beyond 90 the section faces backwards.
constexpr double kMaxTwistDeg = 90.0;

/// Geometry of one spanwise panel edge: chord, twist, LE and the blended unit-chord section.
struct EdgeSection {
  double y = 0.0;
  double chord = 0.0;
  double twist_rad = 0.0;
  double x_le = 0.0;
  double z_le = 0.0;
  Eigen::MatrixX2d section;  // (2 nc + 1) x 2, TE first and last, LE at nc
};

void validate(const WingSpec& spec, std::vector<InputProblem>& problems) {
  auto add = [&](const std::string& field, const std::string& message) {
    InputProblem p;
    p.field = field;
    p.message = "wing '" + spec.name + "': " + message;
    problems.push_back(p);
  };
  const std::size_t ns = spec.stations.size();
  if (ns < 2) add("stations", "got " + std::to_string(ns) + " stations, expected at least 2 (root and tip)");
  if (spec.chordwise_panels < kMinChordwisePanels) {
    add("chordwise_panels", "got " + std::to_string(spec.chordwise_panels) +
                                ", expected >= " + std::to_string(kMinChordwisePanels) + " panels per surface");
  }
  if (spec.spanwise_panels < 1)
    add("spanwise_panels", "got " + std::to_string(spec.spanwise_panels) + ", expected >= 1");
  for (std::size_t i = 0; i < ns; ++i) {
    const WingStation& s = spec.stations[i];
    const std::string f = "stations[" + std::to_string(i) + "]";
    if (!std::isfinite(s.y)) add(f + ".y", "got " + format_sig(s.y) + ", expected a finite value [m]");
    if (!std::isfinite(s.x_le)) add(f + ".x_le", "got " + format_sig(s.x_le) + ", expected a finite value [m]");
    if (!std::isfinite(s.z_le)) add(f + ".z_le", "got " + format_sig(s.z_le) + ", expected a finite value [m]");
    if (!std::isfinite(s.twist_deg) || std::abs(s.twist_deg) >= kMaxTwistDeg) {
      add(f + ".twist_deg", "got " + format_sig(s.twist_deg) + ", expected a value in (-90, 90) [deg]");
    }
    const bool outermost = i + 1 == ns;
    const bool chord_used = spec.planform == Planform::Stations || i == 0;
    if (chord_used) {
      if (!std::isfinite(s.chord) || s.chord < 0.0 || (s.chord == 0.0 && !outermost)) {
        add(f + ".chord", "got " + format_sig(s.chord) + ", expected > 0 [m]" +
                              (outermost ? std::string(" (or 0 for a pointed tip)") : std::string()));
      }
    }
    if (i > 0 && std::isfinite(s.y) && std::isfinite(spec.stations[i - 1].y) && !(s.y > spec.stations[i - 1].y)) {
      add(f + ".y", "got " + format_sig(s.y) + " after " + format_sig(spec.stations[i - 1].y) +
                        ", expected strictly increasing y from root to tip");
    }
  }
  if (spec.mirror && ns >= 1 && spec.stations[0].y != 0.0) {
    add("stations[0].y", "got " + format_sig(spec.stations[0].y) +
                             ", expected 0 when mirror is true (the half wing starts at the symmetry plane y = 0)");
  }
  if (spec.planform == Planform::Elliptic && ns >= 2 && !(spec.stations.back().y > 0.0)) {
    add("stations[" + std::to_string(ns - 1) + "].y",
        "got " + format_sig(spec.stations.back().y) + ", expected > 0 for an elliptic planform (tip at y_tip > 0)");
  }
  const bool pointed = spec.planform == Planform::Elliptic || (ns >= 2 && spec.stations.back().chord == 0.0);
  if (spec.mirror && pointed && spec.spanwise_panels < 2) {
    add("spanwise_panels", "got " + std::to_string(spec.spanwise_panels) +
                               ", expected >= 2 for a mirrored wing with pointed tips (both ends collapse)");
  }
}

/// Spanwise panel edge positions, left to right; mirrored wings are exactly symmetric.
Eigen::VectorXd spanwise_edges(const WingSpec& spec) {
  const int n = spec.spanwise_panels;
  const Eigen::VectorXd f = spacing_fractions(n, spec.spanwise_spacing);
  Eigen::VectorXd y(n + 1);
  const double y_root = spec.stations.front().y;
  const double y_tip = spec.stations.back().y;
  if (!spec.mirror) {
    for (int j = 0; j <= n; ++j) y(j) = y_root + f(j) * (y_tip - y_root);
    y(n) = y_tip;
    return y;
  }
  // Full-span spacing over [-y_tip, y_tip]: cosine clusters at both tips; an even count puts an
  // edge exactly on the symmetry plane.
  for (int j = 0; j <= n; ++j) y(j) = y_tip * (2.0 * f(j) - 1.0);
  for (int j = 0; 2 * j < n; ++j) {
    y(j) = -y_tip * (1.0 - 2.0 * f(j));
    y(n - j) = -y(j);
  }
  if (n % 2 == 0) y(n / 2) = 0.0;
  y(0) = -y_tip;
  y(n) = y_tip;
  return y;
}

}  // namespace

PanelMesh make_wing(const WingSpec& spec) {
  std::vector<InputProblem> problems;
  validate(spec, problems);
  if (!problems.empty()) throw InputError(problems);

  const int nc = spec.chordwise_panels;
  const int ns = static_cast<int>(spec.stations.size());

  // Sections: load once per distinct reference, resample to the common chordwise layout.
  std::map<std::string, Eigen::MatrixX2d> resampled;
  std::vector<const Eigen::MatrixX2d*> station_section(static_cast<std::size_t>(ns));
  for (int i = 0; i < ns; ++i) {
    const std::string& ref = spec.stations[static_cast<std::size_t>(i)].airfoil;
    auto it = resampled.find(ref);
    if (it == resampled.end()) {
      try {
        const Airfoil foil = is_naca_designation(ref) ? naca_airfoil(ref, kNacaPointsPerSide) : load_airfoil(ref);
        it = resampled.emplace(ref, resample_airfoil(foil, nc, spec.chordwise_spacing).points).first;
      } catch (const InputError& e) {
        std::vector<InputProblem> ps = e.problems();
        for (InputProblem& p : ps) {
          p.field = "stations[" + std::to_string(i) + "].airfoil";
          p.message = "wing '" + spec.name + "': " + p.message;
        }
        throw InputError(ps);
      }
    }
    station_section[static_cast<std::size_t>(i)] = &it->second;
  }

  const Eigen::VectorXd y_edges = spanwise_edges(spec);
  const int n_span = spec.spanwise_panels;
  const double y_tip = spec.stations.back().y;
  const double c_root = spec.stations.front().chord;

  // Evaluate every spanwise edge (mirror: the half-wing law at |y|).
  std::vector<EdgeSection> edges(static_cast<std::size_t>(n_span) + 1);
  double max_chord = 0.0;
  for (int j = 0; j <= n_span; ++j) {
    EdgeSection& e = edges[static_cast<std::size_t>(j)];
    e.y = y_edges(j);
    const double ya = spec.mirror ? std::abs(e.y) : e.y;
    int i = 0;
    while (i + 2 < ns && ya > spec.stations[static_cast<std::size_t>(i) + 1].y) ++i;
    const WingStation& a = spec.stations[static_cast<std::size_t>(i)];
    const WingStation& b = spec.stations[static_cast<std::size_t>(i) + 1];
    const double t = std::clamp((ya - a.y) / (b.y - a.y), 0.0, 1.0);
    auto lerp = [t](double u, double v) { return (1.0 - t) * u + t * v; };
    e.twist_rad = lerp(a.twist_deg, b.twist_deg) * kPi / 180.0;
    e.x_le = lerp(a.x_le, b.x_le);
    e.z_le = lerp(a.z_le, b.z_le);
    if (spec.planform == Planform::Elliptic) {
      const double r = ya / y_tip;
      e.chord = c_root * std::sqrt(std::max(0.0, 1.0 - r * r));
      // Straight quarter-chord line: x_le from the stations is the root leading edge.
      e.x_le += 0.25 * (c_root - e.chord);
    } else {
      e.chord = lerp(a.chord, b.chord);
    }
    e.section = (1.0 - t) * (*station_section[static_cast<std::size_t>(i)]) +
                t * (*station_section[static_cast<std::size_t>(i) + 1]);
    max_chord = std::max(max_chord, e.chord);
  }

  // Vertices: per edge either 2 nc section points (k = 0 TE, 1..nc-1 upper TE->LE, nc LE,
  // nc+1..2nc-1 lower LE->TE) or one point for a collapsed (zero-chord) tip.
  const int per_section = 2 * nc;
  std::vector<int> base(static_cast<std::size_t>(n_span) + 1);
  std::vector<char> collapsed(static_cast<std::size_t>(n_span) + 1);
  int nv = 0;
  for (int j = 0; j <= n_span; ++j) {
    base[static_cast<std::size_t>(j)] = nv;
    collapsed[static_cast<std::size_t>(j)] =
        edges[static_cast<std::size_t>(j)].chord <= kCollapsedChordFraction * max_chord;
    nv += collapsed[static_cast<std::size_t>(j)] ? 1 : per_section;
  }
  PanelMesh mesh;
  mesh.vertices.resize(nv, 3);
  for (int j = 0; j <= n_span; ++j) {
    const EdgeSection& e = edges[static_cast<std::size_t>(j)];
    const double c = e.chord;
    const double ct = std::cos(e.twist_rad);
    const double st = std::sin(e.twist_rad);
    const double x_qc = e.x_le + 0.25 * c;
    if (collapsed[static_cast<std::size_t>(j)]) {
      mesh.vertices.row(base[static_cast<std::size_t>(j)]) << x_qc, e.y, e.z_le;
      continue;
    }
    for (int k = 0; k < per_section; ++k) {
      // Twist: rotation about +y through the quarter chord, nose up for positive twist.
      const double dx = c * e.section(k, 0) - 0.25 * c;
      const double dz = c * e.section(k, 1);
      mesh.vertices.row(base[static_cast<std::size_t>(j)] + k) << x_qc + dx * ct + dz * st, e.y,
          e.z_le - dx * st + dz * ct;
    }
  }
  auto vid = [&](int j, int k) {
    return collapsed[static_cast<std::size_t>(j)] ? base[static_cast<std::size_t>(j)]
                                                  : base[static_cast<std::size_t>(j)] + (k % per_section);
  };

  const bool cap_left = spec.close_tips && !collapsed.front();
  const bool cap_right = spec.close_tips && !collapsed.back();
  const int cap_faces = nc;  // TE triangle, nc - 2 quads, LE triangle
  const int n_faces = n_span * per_section + (cap_left ? cap_faces : 0) + (cap_right ? cap_faces : 0);
  mesh.faces.resize(n_faces, 4);
  mesh.strip.resize(n_faces);
  mesh.component = Eigen::VectorXi::Zero(n_faces);
  mesh.component_names = {spec.name};
  int f = 0;
  auto add_face = [&](std::array<int, 4> c, int n_corners, int strip) {
    // Drop cyclically repeated corners (quads at a collapsed tip become triangles).
    std::array<int, 4> out{kNoVertex, kNoVertex, kNoVertex, kNoVertex};
    int m = 0;
    for (int k = 0; k < n_corners; ++k)
      if (c[static_cast<std::size_t>(k)] != c[static_cast<std::size_t>((k + 1) % n_corners)])
        out[static_cast<std::size_t>(m++)] = c[static_cast<std::size_t>(k)];
    for (int k = 0; k < 4; ++k) mesh.faces(f, k) = out[static_cast<std::size_t>(k)];
    mesh.strip(f) = strip;
    return f++;
  };

  // Surface panels, strip by strip from the left; within a strip k = 0..nc-1 upper surface
  // TE -> LE, k = nc..2nc-1 lower surface LE -> TE. Corner order (j,k) (j+1,k) (j+1,k+1)
  // (j,k+1) is counter-clockwise seen from outside.
  for (int j = 0; j < n_span; ++j) {
    int upper_te = -1;
    int lower_te = -1;
    for (int k = 0; k < per_section; ++k) {
      const int face = add_face({vid(j, k), vid(j + 1, k), vid(j + 1, k + 1), vid(j, k + 1)}, 4, j);
      if (k == 0) upper_te = face;
      if (k == per_section - 1) lower_te = face;
    }
    TrailingEdgeSegment te;
    te.upper_panel = upper_te;
    te.lower_panel = lower_te;
    te.v0 = vid(j, 0);
    te.v1 = vid(j + 1, 0);
    mesh.trailing_edges.push_back(te);
  }

  // Flat tip caps: quads join upper and lower points of equal chordwise index, triangles at the
  // TE and LE. Listed in contour order they face -y (outward at the left/root end); reversed
  // they face +y (right/tip end).
  auto add_cap = [&](int j, bool reverse) {
    auto face = [&](std::array<int, 4> c, int n) {
      if (reverse) std::reverse(c.begin(), c.begin() + n);
      add_face(c, n, -1);
    };
    face({vid(j, 0), vid(j, 1), vid(j, per_section - 1), kNoVertex}, 3);
    for (int k = 1; k <= nc - 2; ++k)
      face({vid(j, k), vid(j, k + 1), vid(j, per_section - k - 1), vid(j, per_section - k)}, 4);
    face({vid(j, nc - 1), vid(j, nc), vid(j, nc + 1), kNoVertex}, 3);
  };
  if (cap_left) add_cap(0, false);
  if (cap_right) add_cap(n_span, true);
  return mesh;
}

}  // namespace upanel::geometry
