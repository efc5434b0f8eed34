// Synthetic snapshots: analytic sphere flow and a wing with a rolled-up wake sheet.
#include "fixtures.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace upanel::fixtures {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Builder {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector4i> faces;
  std::vector<int> kind;
  std::vector<double> mu, sigma, cp;
  std::vector<Eigen::Vector3d> velocity;

  int add_vertex(const Eigen::Vector3d& p) {
    vertices.push_back(p);
    return static_cast<int>(vertices.size()) - 1;
  }
  void add_face(int a, int b, int c, int d, snapshot::PanelKind k, double m, double s, double p,
                const Eigen::Vector3d& v) {
    faces.emplace_back(a, b, c, d);
    kind.push_back(static_cast<int>(k));
    mu.push_back(m);
    sigma.push_back(s);
    cp.push_back(p);
    velocity.push_back(v);
  }
  Eigen::Vector3d centroid(int a, int b, int c, int d) const {
    Eigen::Vector3d sum = vertices[static_cast<std::size_t>(a)] + vertices[static_cast<std::size_t>(b)] +
                          vertices[static_cast<std::size_t>(c)];
    if (d < 0) return sum / 3.0;
    return (sum + vertices[static_cast<std::size_t>(d)]) / 4.0;
  }
  Eigen::Vector3d normal(int a, int b, int c, int d) const {
    const Eigen::Vector3d& pa = vertices[static_cast<std::size_t>(a)];
    const Eigen::Vector3d& pc = vertices[static_cast<std::size_t>(c)];
    const Eigen::Vector3d& pb = vertices[static_cast<std::size_t>(b)];
    const Eigen::Vector3d& pd = d < 0 ? pa : vertices[static_cast<std::size_t>(d)];
    const Eigen::Vector3d n =
        d < 0 ? Eigen::Vector3d((pb - pa).cross(pc - pa)) : Eigen::Vector3d((pc - pa).cross(pd - pb));
    return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  }
  snapshot::Snapshot finish(int body_id, const std::string& name) const {
    snapshot::Snapshot s;
    const auto nv = static_cast<Eigen::Index>(vertices.size());
    const auto nf = static_cast<Eigen::Index>(faces.size());
    s.vertices.resize(nv, 3);
    for (Eigen::Index i = 0; i < nv; ++i) s.vertices.row(i) = vertices[static_cast<std::size_t>(i)].transpose();
    s.faces.resize(nf, 4);
    s.kind.resize(nf);
    s.body_id.setConstant(nf, body_id);
    s.component_id.setConstant(nf, body_id);
    s.mu.resize(nf);
    s.sigma.resize(nf);
    s.cp.resize(nf);
    s.velocity.resize(nf, 3);
    for (Eigen::Index f = 0; f < nf; ++f) {
      const auto i = static_cast<std::size_t>(f);
      s.faces.row(f) = faces[i].transpose();
      s.kind(f) = kind[i];
      s.mu(f) = mu[i];
      s.sigma(f) = sigma[i];
      s.cp(f) = cp[i];
      s.velocity.row(f) = velocity[i].transpose();
    }
    s.body_names.resize(static_cast<std::size_t>(body_id) + 1, "body");
    s.body_names[static_cast<std::size_t>(body_id)] = name;
    s.component_names.resize(static_cast<std::size_t>(body_id) + 1, "body.main");
    s.component_names[static_cast<std::size_t>(body_id)] = name + ".main";
    return s;
  }
};

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

snapshot::Snapshot sphere(int polar_panels, int azimuth_panels, double radius, const Eigen::Vector3d& centre,
                          int body_id) {
  Builder b;
  const int np = std::max(2, polar_panels);
  const int na = std::max(3, azimuth_panels);
  const int north = b.add_vertex(centre + radius * Eigen::Vector3d::UnitZ());
  std::vector<int> ring;  // (np-1) rings of na vertices
  for (int i = 1; i < np; ++i) {
    const double theta = kPi * i / np;
    for (int j = 0; j < na; ++j) {
      const double phi = 2.0 * kPi * j / na;
      ring.push_back(b.add_vertex(centre + radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                                    std::sin(theta) * std::sin(phi), std::cos(theta))));
    }
  }
  const int south = b.add_vertex(centre - radius * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  const auto add = [&](int p, int q, int r, int s) {
    const Eigen::Vector3d c = b.centroid(p, q, r, s);
    const Eigen::Vector3d n = (c - centre).normalized();
    const double cos_t = n.dot(u);
    const double cp = 1.0 - 2.25 * (1.0 - cos_t * cos_t);
    b.add_face(p, q, r, s, snapshot::PanelKind::Body, -1.5 * radius * cos_t, -n.dot(u), cp, 1.5 * (u - u.dot(n) * n));
  };
  const auto at = [&](int i, int j) { return ring[static_cast<std::size_t>(i * na + (j % na))]; };
  for (int j = 0; j < na; ++j) add(north, at(0, j), at(0, j + 1), -1);
  for (int i = 0; i + 1 < np - 1; ++i)
    for (int j = 0; j < na; ++j) add(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  for (int j = 0; j < na; ++j) add(at(np - 2, j), south, at(np - 2, j + 1), -1);
  snapshot::Snapshot s = b.finish(body_id, "sphere");
  return s;
}

snapshot::Snapshot wing(const WingFixture& o) {
  Builder b;
  const int nc = std::max(2, o.chordwise_panels);
  const int ns = std::max(1, o.spanwise_panels);
  const double half = 0.5 * o.span;
  const double alpha = o.incidence_deg * kPi / 180.0;
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitY()).toRotationMatrix();  // nose up
  // Loop of 2nc points per section: trailing edge, lower surface to the leading edge, upper back.
  const int loop = 2 * nc;
  std::vector<double> xi(static_cast<std::size_t>(loop));
  std::vector<int> upper(static_cast<std::size_t>(loop));
  for (int i = 0; i < loop; ++i) {
    const double t = i <= nc ? static_cast<double>(nc - i) / nc : static_cast<double>(i - nc) / nc;  // 1 → 0 → 1
    xi[static_cast<std::size_t>(i)] = 0.5 * (1.0 - std::cos(kPi * t));
    upper[static_cast<std::size_t>(i)] = i > nc ? 1 : 0;
  }
  const auto chord_at = [&](double y) { return o.root_chord * (1.0 - 0.45 * std::abs(y) / half); };
  const auto section_point = [&](double y, double x_over_c, int up) {
    const double c = chord_at(y);
    const double x = x_over_c;
    // NACA 0012 half-thickness with a closed trailing edge.
    const double t =
        0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
    const Eigen::Vector3d local((x - 0.25) * c, 0.0, (up ? t : -t) * c);
    return Eigen::Vector3d(pitch * local + Eigen::Vector3d(0.25 * c, y, 0.0) + o.offset);
  };
  std::vector<std::vector<int>> sec(static_cast<std::size_t>(ns) + 1);
  std::vector<double> ys(static_cast<std::size_t>(ns) + 1);
  for (int j = 0; j <= ns; ++j) {
    const double y = -half * std::cos(kPi * j / ns);  // cosine spacing: finer at the tips
    ys[static_cast<std::size_t>(j)] = y;
    for (int i = 0; i < loop; ++i)
      sec[static_cast<std::size_t>(j)].push_back(
          b.add_vertex(section_point(y, xi[static_cast<std::size_t>(i)], upper[static_cast<std::size_t>(i)])));
  }
  const Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  const auto gamma = [&](double y) { return 1.2 * std::sqrt(std::max(0.0, 1.0 - (y / half) * (y / half))); };
  const auto body_face = [&](int p, int q, int r, int s, double y, double x_over_c, int up) {
    const double ef = std::sqrt(std::max(0.02, 1.0 - (y / half) * (y / half)));
    const double cp = up ? 0.2 - 0.45 * ef * std::sqrt((1.0 - x_over_c) / (x_over_c + 0.05))
                         : 0.9 * std::exp(-x_over_c / 0.03) + 0.15 * (1.0 - x_over_c) * ef;
    const double m = (up ? 0.5 : -0.5) * gamma(y) * (0.3 + 0.7 * x_over_c);
    const Eigen::Vector3d n = b.normal(p, q, r, s);
    const Eigen::Vector3d tangential = (u - u.dot(n) * n).normalized();
    b.add_face(p, q, r, s, snapshot::PanelKind::Body, m, -n.dot(u), cp,
               std::sqrt(std::max(0.0, 1.0 - cp)) * tangential);
  };
  for (int j = 0; j < ns; ++j) {
    const double y = 0.5 * (ys[static_cast<std::size_t>(j)] + ys[static_cast<std::size_t>(j) + 1]);
    for (int i = 0; i < loop; ++i) {
      const int i1 = (i + 1) % loop;
      const double x_over_c = 0.5 * (xi[static_cast<std::size_t>(i)] + xi[static_cast<std::size_t>(i1)]);
      body_face(sec[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)],
                sec[static_cast<std::size_t>(j) + 1][static_cast<std::size_t>(i)],
                sec[static_cast<std::size_t>(j) + 1][static_cast<std::size_t>(i1)],
                sec[static_cast<std::size_t>(j)][static_cast<std::size_t>(i1)], y, x_over_c, i >= nc ? 1 : 0);
    }
  }
  // Tip caps: triangle fans about the section centre.
  for (int end = 0; end < 2; ++end) {
    const auto j = static_cast<std::size_t>(end == 0 ? 0 : ns);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : sec[j]) c += b.vertices[static_cast<std::size_t>(v)];
    const int centre = b.add_vertex(c / loop);
    for (int i = 0; i < loop; ++i) {
      const int a = sec[j][static_cast<std::size_t>(i)];
      const int d = sec[j][static_cast<std::size_t>((i + 1) % loop)];
      if (end == 0)
        body_face(centre, a, d, -1, ys[j], xi[static_cast<std::size_t>(i)], i >= nc ? 1 : 0);
      else
        body_face(centre, d, a, -1, ys[j], xi[static_cast<std::size_t>(i)], i >= nc ? 1 : 0);
    }
  }

  // Wake: rows of points shed from the trailing-edge vertices (index 0 of each loop).
  if (o.wake_rows > 0) {
    const int nw = o.wake_rows;
    const double length = 2.5 * o.span * o.time / (1.0 + o.time);
    const double core_y = 0.78 * half;
    const double curl_length = std::min(0.25 * half, 0.3 * length);
    // Centre line of the sheet: straight, then curling up into the starting vortex.
    const int sub = 16;
    std::vector<double> cx(static_cast<std::size_t>(nw) + 1), cz(static_cast<std::size_t>(nw) + 1),
        cs(static_cast<std::size_t>(nw) + 1);
    {
      double x = 0.0, z = 0.0, s = 0.0;
      for (int k = 0; k <= nw; ++k) {
        const double target = length * std::pow(static_cast<double>(k) / nw, 1.15);
        while (s < target - 1e-12) {
          const double ds = std::min((target - s), length / (nw * sub));
          const double t = std::max(0.0, (s - (length - curl_length)) / curl_length);
          const double psi = 5.5 * t * t;
          x += ds * std::cos(psi);
          z += ds * std::sin(psi) * 1.0 - ds * 0.035;
          s += ds;
        }
        cx[static_cast<std::size_t>(k)] = x;
        cz[static_cast<std::size_t>(k)] = z;
        cs[static_cast<std::size_t>(k)] = s;
      }
    }
    std::vector<std::vector<int>> rows(static_cast<std::size_t>(nw) + 1);
    for (int j = 0; j <= ns; ++j) rows[0].push_back(sec[static_cast<std::size_t>(j)][0]);
    for (int k = 1; k <= nw; ++k) {
      const double s = cs[static_cast<std::size_t>(k)];
      const double roll = 1.0 - std::exp(-s / (0.6 * half));
      for (int j = 0; j <= ns; ++j) {
        const Eigen::Vector3d te = b.vertices[static_cast<std::size_t>(sec[static_cast<std::size_t>(j)][0])];
        const double y0 = te.y() - o.offset.y();
        const double side = y0 >= 0.0 ? 1.0 : -1.0;
        const double eta = std::abs(y0) / half;
        const double r0 = std::abs(y0) - core_y;
        const double w = smoothstep(0.35, 0.95, eta);
        const double theta = roll * w * 2.0 / (std::abs(r0) / half + 0.1);
        const double d = 1.0 - 0.35 * roll * w;
        const double ly = r0 * d * std::cos(theta);
        const double lz = r0 * d * std::sin(theta);
        rows[static_cast<std::size_t>(k)].push_back(b.add_vertex(
            Eigen::Vector3d(te.x() + cx[static_cast<std::size_t>(k)], o.offset.y() + side * (core_y + ly),
                            te.z() + cz[static_cast<std::size_t>(k)] + lz * (w > 0 ? 1.0 : 0.0) - 0.04 * s * w)));
      }
    }
    for (int k = 0; k < nw; ++k) {
      const double s = 0.5 * (cs[static_cast<std::size_t>(k)] + cs[static_cast<std::size_t>(k) + 1]);
      for (int j = 0; j < ns; ++j) {
        const double y = 0.5 * (ys[static_cast<std::size_t>(j)] + ys[static_cast<std::size_t>(j) + 1]);
        const double m = gamma(y) * (0.7 + 0.3 * std::exp(-s / (0.5 * length + 1e-9)));
        b.add_face(rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)],
                   rows[static_cast<std::size_t>(k) + 1][static_cast<std::size_t>(j)],
                   rows[static_cast<std::size_t>(k) + 1][static_cast<std::size_t>(j) + 1],
                   rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(j) + 1], snapshot::PanelKind::Wake, m,
                   0.0, 0.0, Eigen::Vector3d::Zero());
      }
    }
  }
  snapshot::Snapshot s = b.finish(o.body_id, "wing");
  s.step = o.step;
  s.time = o.time;
  return s;
}

snapshot::Snapshot merge(const snapshot::Snapshot& a, const snapshot::Snapshot& b) {
  snapshot::Snapshot s;
  const Eigen::Index va = a.vertices.rows();
  const Eigen::Index fa = a.faces.rows();
  const Eigen::Index fb = b.faces.rows();
  s.step = a.step;
  s.time = a.time;
  s.vertices.resize(va + b.vertices.rows(), 3);
  s.vertices << a.vertices, b.vertices;
  s.faces.resize(fa + fb, 4);
  s.faces.topRows(fa) = a.faces;
  Eigen::MatrixX4i shifted = b.faces;
  for (Eigen::Index f = 0; f < fb; ++f)
    for (int i = 0; i < 4; ++i)
      if (shifted(f, i) >= 0) shifted(f, i) += static_cast<int>(va);
  s.faces.bottomRows(fb) = shifted;
  const auto cat_i = [&](const Eigen::VectorXi& x, const Eigen::VectorXi& y, int shift) {
    Eigen::VectorXi r(x.size() + y.size());
    r << x, (y.array() + shift).matrix();
    return r;
  };
  const auto cat_d = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    Eigen::VectorXd r(x.size() + y.size());
    r << x, y;
    return r;
  };
  const int nb = static_cast<int>(a.body_names.size());
  const int nc = static_cast<int>(a.component_names.size());
  s.kind = cat_i(a.kind, b.kind, 0);
  s.body_id = cat_i(a.body_id, b.body_id, nb);
  s.component_id = cat_i(a.component_id, b.component_id, nc);
  s.mu = cat_d(a.mu, b.mu);
  s.sigma = cat_d(a.sigma, b.sigma);
  s.cp = cat_d(a.cp, b.cp);
  s.velocity.resize(fa + fb, 3);
  s.velocity << a.velocity, b.velocity;
  s.body_names = a.body_names;
  s.body_names.insert(s.body_names.end(), b.body_names.begin(), b.body_names.end());
  s.component_names = a.component_names;
  s.component_names.insert(s.component_names.end(), b.component_names.begin(), b.component_names.end());
  return s;
}

}  // namespace upanel::fixtures
