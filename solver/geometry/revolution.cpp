// Bodies of revolution about x: radius profiles (sphere, ellipsoid, fuselage) and their meshes.
#include "solver/geometry/revolution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace upanel::geometry {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// End radii up to this fraction of the largest radius count as closed poles (profiles from
/// analytic formulas end at r ~ 1e-17, not exactly 0).
constexpr double kPoleRadiusFraction = 1e-9;

/// Fewest samples of an analytic profile: below this the arc length is meaningless.
constexpr int kMinProfilePoints = 3;

/// Fewest fuselage samples: two segments each for nose and tail, one for the cylinder, plus
/// a margin so every part is more than a single chord of its curve.
constexpr int kMinFuselagePoints = 8;

InputProblem problem(const std::string& field, const std::string& message) {
  InputProblem p;
  p.field = field;
  p.message = message;
  return p;
}

void require_positive(const std::string& field, double v, std::vector<InputProblem>& problems) {
  if (!(std::isfinite(v) && v > 0.0)) problems.push_back(problem(field, "got " + format_sig(v) + ", expected > 0 [m]"));
}

void require_points(int n, int min_n, std::vector<InputProblem>& problems) {
  if (n < min_n)
    problems.push_back(
        problem("n", "got " + std::to_string(n) + " profile points, expected >= " + std::to_string(min_n)));
}

}  // namespace

PanelMesh make_revolution(const RevolutionSpec& spec) {
  std::vector<InputProblem> problems;
  const std::string who = "body of revolution '" + spec.name + "': ";
  auto add = [&](const std::string& field, const std::string& message) {
    problems.push_back(problem(field, who + message));
  };
  const Eigen::MatrixX2d& p = spec.profile;
  const Eigen::Index np = p.rows();
  if (spec.axial_panels < 2) add("axial_panels", "got " + std::to_string(spec.axial_panels) + ", expected >= 2");
  if (spec.azimuthal_panels < 3)
    add("azimuthal_panels", "got " + std::to_string(spec.azimuthal_panels) + ", expected >= 3");
  if (np < 3) {
    add("profile", "got " + std::to_string(np) + " points, expected >= 3 (nose, interior, tail)");
  } else if (!p.allFinite()) {
    add("profile", "contains non-finite values, expected finite (x, r) rows [m]");
  } else {
    const double r_max = p.col(1).maxCoeff();
    if (!(r_max > 0.0)) add("profile", "largest radius is " + format_sig(r_max) + ", expected > 0 [m]");
    for (Eigen::Index i = 1; i < np; ++i) {
      if (!(p(i, 0) > p(i - 1, 0))) {
        add("profile[" + std::to_string(i) + "].x", "got " + format_sig(p(i, 0)) + " after " + format_sig(p(i - 1, 0)) +
                                                        ", expected strictly increasing x from nose to tail");
        break;
      }
    }
    for (Eigen::Index i : {Eigen::Index{0}, np - 1}) {
      if (std::abs(p(i, 1)) > kPoleRadiusFraction * r_max) {
        add("profile[" + std::to_string(i) + "].r",
            "got " + format_sig(p(i, 1)) + ", expected 0 (the profile must close on the axis at the nose and tail)");
      }
    }
    for (Eigen::Index i = 1; i + 1 < np; ++i) {
      if (!(p(i, 1) > 0.0)) {
        add("profile[" + std::to_string(i) + "].r",
            "got " + format_sig(p(i, 1)) + ", expected > 0 between nose and tail (one closed body)");
        break;
      }
    }
  }
  if (!problems.empty()) throw InputError(problems);

  // Axial stations equally spaced (or cosine-clustered at the poles) in profile arc length.
  std::vector<double> s(static_cast<std::size_t>(np), 0.0);
  for (Eigen::Index i = 1; i < np; ++i)
    s[static_cast<std::size_t>(i)] = s[static_cast<std::size_t>(i) - 1] + (p.row(i) - p.row(i - 1)).norm();
  const double total = s.back();
  const int na = spec.axial_panels;
  const int nz = spec.azimuthal_panels;
  const Eigen::VectorXd f = spacing_fractions(na, spec.axial_spacing);
  std::vector<double> xs(static_cast<std::size_t>(na) + 1), rs(static_cast<std::size_t>(na) + 1);
  std::size_t seg = 0;
  for (int i = 0; i <= na; ++i) {
    const double target = total * f(i);
    while (seg + 2 < s.size() && s[seg + 1] < target) ++seg;
    const double h = s[seg + 1] - s[seg];
    const double t = std::clamp((target - s[seg]) / h, 0.0, 1.0);
    xs[static_cast<std::size_t>(i)] =
        (1.0 - t) * p(static_cast<Eigen::Index>(seg), 0) + t * p(static_cast<Eigen::Index>(seg) + 1, 0);
    rs[static_cast<std::size_t>(i)] =
        (1.0 - t) * p(static_cast<Eigen::Index>(seg), 1) + t * p(static_cast<Eigen::Index>(seg) + 1, 1);
  }
  xs.front() = p(0, 0);
  xs.back() = p(np - 1, 0);
  rs.front() = 0.0;
  rs.back() = 0.0;

  // Vertices: nose pole 0, rings 1..na-1 of nz vertices (azimuth phi_m = 2 pi m / nz from +y
  // towards +z), tail pole last.
  PanelMesh mesh;
  const int nv = 2 + (na - 1) * nz;
  mesh.vertices.resize(nv, 3);
  mesh.vertices.row(0) << xs.front(), 0.0, 0.0;
  for (int i = 1; i < na; ++i) {
    for (int m = 0; m < nz; ++m) {
      const double phi = 2.0 * kPi * m / nz;
      mesh.vertices.row(1 + (i - 1) * nz + m) << xs[static_cast<std::size_t>(i)],
          rs[static_cast<std::size_t>(i)] * std::cos(phi), rs[static_cast<std::size_t>(i)] * std::sin(phi);
    }
  }
  const int tail = nv - 1;
  mesh.vertices.row(tail) << xs.back(), 0.0, 0.0;
  auto ring = [&](int i, int m) { return 1 + (i - 1) * nz + (m % nz); };

  // Faces, nose to tail, each band in azimuth order. Corner order (i,m) (i,m+1) (i+1,m+1)
  // (i+1,m) is counter-clockwise seen from outside; the pole bands are its collapsed triangles.
  const int nf = na * nz;
  mesh.faces.resize(nf, 4);
  int f_index = 0;
  for (int m = 0; m < nz; ++m) mesh.faces.row(f_index++) << 0, ring(1, m + 1), ring(1, m), kNoVertex;
  for (int i = 1; i + 1 < na; ++i)
    for (int m = 0; m < nz; ++m)
      mesh.faces.row(f_index++) << ring(i, m), ring(i, m + 1), ring(i + 1, m + 1), ring(i + 1, m);
  for (int m = 0; m < nz; ++m) mesh.faces.row(f_index++) << ring(na - 1, m), ring(na - 1, m + 1), tail, kNoVertex;
  mesh.component = Eigen::VectorXi::Zero(nf);
  mesh.component_names = {spec.name};
  mesh.strip = Eigen::VectorXi::Constant(nf, -1);
  return mesh;
}

Eigen::MatrixX2d sphere_profile(double radius, int n) { return ellipsoid_profile(radius, radius, n); }

Eigen::MatrixX2d ellipsoid_profile(double a, double b, int n) {
  std::vector<InputProblem> problems;
  require_positive("a", a, problems);
  require_positive("b", b, problems);
  require_points(n, kMinProfilePoints, problems);
  if (!problems.empty()) throw InputError(problems);
  // Sampled in the polar angle, so the blunt poles are resolved as well as the equator.
  Eigen::MatrixX2d p(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = kPi * i / (n - 1);
    p(i, 0) = a * (1.0 - std::cos(t));
    p(i, 1) = b * std::sin(t);
  }
  p.row(0) << 0.0, 0.0;
  p.row(n - 1) << 2.0 * a, 0.0;
  return p;
}

Eigen::MatrixX2d fuselage_profile(double length, double max_radius, double nose_fraction, double tail_fraction, int n) {
  std::vector<InputProblem> problems;
  require_positive("length", length, problems);
  require_positive("max_radius", max_radius, problems);
  auto fraction = [&](const std::string& field, double v) {
    if (!(std::isfinite(v) && v > 0.0 && v <= 1.0))
      problems.push_back(problem(field, "got " + format_sig(v) + ", expected in (0, 1]"));
  };
  fraction("nose_fraction", nose_fraction);
  fraction("tail_fraction", tail_fraction);
  if (std::isfinite(nose_fraction) && std::isfinite(tail_fraction) && nose_fraction + tail_fraction > 1.0) {
    problems.push_back(problem("tail_fraction", "nose_fraction + tail_fraction = " +
                                                    format_sig(nose_fraction + tail_fraction) + ", expected <= 1"));
  }
  require_points(n, kMinFuselagePoints, problems);
  if (!problems.empty()) throw InputError(problems);

  const double l_nose = nose_fraction * length;
  const double l_tail = tail_fraction * length;
  // A cylinder shorter than rounding of the fractions is no cylinder (x must stay increasing).
  const double l_cyl_raw = length - l_nose - l_tail;
  const double l_cyl = l_cyl_raw > 1e-12 * length ? l_cyl_raw : 0.0;
  const double r = max_radius;
  // Segment counts proportional to the arc length of each part (nose: quarter ellipse,
  // Ramanujan's perimeter; tail: parabola, polyline estimate).
  const double h = std::pow(l_nose - r, 2) / std::pow(l_nose + r, 2);
  const double arc_nose = 0.25 * kPi * (l_nose + r) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
  double arc_tail = 0.0;
  for (int k = 0; k < 64; ++k) {
    const double e0 = k / 64.0;
    const double e1 = (k + 1) / 64.0;
    arc_tail += std::hypot(l_tail * (e1 - e0), r * ((1.0 - e1 * e1) - (1.0 - e0 * e0)));
  }
  const int segments = n - 1;
  const int cyl_min = l_cyl > 0.0 ? 1 : 0;
  const double arc_total = arc_nose + l_cyl + arc_tail;
  int sn = std::max(2, static_cast<int>(std::lround((segments)*arc_nose / arc_total)));
  int st = std::max(2, static_cast<int>(std::lround((segments)*arc_tail / arc_total)));
  while (sn + st + cyl_min > segments && std::max(sn, st) > 2) (sn > st ? sn : st) -= 1;
  const int sc = segments - sn - st;
  // If there is no cylinder, the spare segments go to the nose and tail.
  int extra = l_cyl > 0.0 ? 0 : sc;
  sn += extra / 2;
  st += extra - extra / 2;
  const int sc_used = l_cyl > 0.0 ? sc : 0;

  Eigen::MatrixX2d p(n, 2);
  int row = 0;
  for (int i = 0; i <= sn; ++i) {
    const double t = 0.5 * kPi * i / sn;
    p.row(row++) << l_nose * (1.0 - std::cos(t)), r * std::sin(t);
  }
  for (int i = 1; i <= sc_used; ++i) p.row(row++) << l_nose + l_cyl * i / sc_used, r;
  const double x_tail = length - l_tail;
  for (int i = 1; i <= st; ++i) {
    const double e = static_cast<double>(i) / st;
    p.row(row++) << x_tail + l_tail * e, r * (1.0 - e * e);
  }
  p.row(0) << 0.0, 0.0;
  p(sn, 0) = l_nose;
  p(sn, 1) = r;
  p.row(n - 1) << length, 0.0;
  return p;
}

}  // namespace upanel::geometry
