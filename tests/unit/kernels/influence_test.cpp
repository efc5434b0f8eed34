// Unit tests of the panel geometry and the source/doublet influence kernels.
#include "solver/kernels/influence.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "solver/kernels/panels.hpp"

namespace upanel {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Tolerances (each with its reason).

/// Geometry of make_panel_set: a few flops on O(1) coordinates, so round-off only.
constexpr double kGeometryTol = 1e-13;
/// Kernels vs the quadrature reference: the accuracy the kernels are required to reach. The
/// formulas are exact, so the measured error is round-off plus the reference's own error (~1e-12).
constexpr double kQuadratureRelTol = 1e-6;
/// The reference quadrature must itself be converged well below kQuadratureRelTol: two
/// resolutions are compared and must agree to this (it checks the checker).
constexpr double kReferenceSelfTol = 1e-9;
/// In-plane points outside the panel: the doublet potential is exactly zero by construction.
constexpr double kExactZeroTol = 0.0;
/// Same code path with a different loop order (matrix vs point functions): round-off only.
constexpr double kSamePathRelTol = 1e-13;
/// Sums of a few thousand O(1) terms in different orders (induced_velocity vs point sums).
constexpr double kSumOrderRelTol = 1e-12;
/// Fourth-order central differences with step h = 1e-3 * distance: truncation ~(1e-3)^4 and
/// round-off ~1e-16 / 1e-3, relative to the gradient scale.
constexpr double kFiniteDifferenceRelTol = 1e-8;
/// Vortex ring vs the independent Gauss quadrature of the Biot–Savart line integral.
constexpr double kRingRelTol = 1e-10;
/// Solid-angle identity with exact integrals on closed flat-panel meshes: the exact formulas
/// sum to -1 / 0 up to round-off of a few hundred atan2 terms (measured ~1e-14).
constexpr double kSolidAngleTol = 1e-10;
/// Documented bounds of the far-field branch at the default far_field_ratio (influence.hpp,
/// docs/theory.md), relative to each quantity's scale at the switch distance R (see
/// far_field_error): A/(4 pi R^2) for phi_d, A/(4 pi R) for phi_s, 2A/(4 pi R^3) for the doublet
/// velocity, A/(4 pi R^2) for the source velocity. Measured worst cases at ratio 20 over four
/// panel shapes: 1.6e-3 (potentials), 3.1e-3 (velocities, the 8:1 slender quad).
constexpr double kFarFieldPotentialBound = 2e-3;
constexpr double kFarFieldVelocityBound = 4e-3;
/// Row sums of C on closed meshes with the default far field: each far entry carries up to
/// kFarFieldPotentialBound of its own scale, but the errors of a closed surface largely cancel;
/// measured 6.4e-5 on the 3200-panel sphere (8.5e-4 at ratio 10). Bound with a 3x margin.
constexpr double kRowSumFarFieldTol = 2e-4;

// ---------------------------------------------------------------------------------------------
// Helpers.

/// Prints expected/actual/error/tolerance and records a failure when |actual - expected| > tol.
void expect_near_reported(const std::string& what, double expected, double actual, double tol) {
  const double error = std::abs(actual - expected);
  EXPECT_LE(error, tol) << what << ": expected " << expected << ", actual " << actual << ", error " << error
                        << ", tolerance " << tol;
}

/// Relative error with a floor on the denominator (for quantities that pass through zero).
double rel_error(double expected, double actual, double scale) {
  return std::abs(actual - expected) / std::max(std::abs(expected), scale);
}

kernels::KernelOptions exact_options() {
  kernels::KernelOptions o;
  o.far_field_ratio = kInf;
  return o;
}

kernels::PanelSet single_panel(const std::vector<Eigen::Vector3d>& corners) {
  Eigen::MatrixX3d v(static_cast<Eigen::Index>(corners.size()), 3);
  for (std::size_t k = 0; k < corners.size(); ++k) v.row(static_cast<Eigen::Index>(k)) = corners[k].transpose();
  Eigen::MatrixX4i f(1, 4);
  f << 0, 1, 2, (corners.size() == 4 ? 3 : -1);
  return kernels::make_panel_set(v, f);
}

/// A planar test panel placed in 3-D with an arbitrary rotation and offset, so that the local
/// frames are exercised.
struct TestPanel {
  std::string name;
  std::vector<Eigen::Vector3d> corners;  // world
  double size = 1.0;                     // longest edge
};

TestPanel place(const std::string& name, const std::vector<Eigen::Vector2d>& planar) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Eigen::Vector3d offset(0.4, -1.3, 2.1);
  TestPanel t;
  t.name = name;
  for (const Eigen::Vector2d& q : planar) t.corners.push_back(rotation * Eigen::Vector3d(q.x(), q.y(), 0.0) + offset);
  double size = 0.0;
  for (std::size_t k = 0; k < planar.size(); ++k)
    size = std::max(size, (planar[(k + 1) % planar.size()] - planar[k]).norm());
  t.size = size;
  return t;
}

std::vector<TestPanel> test_panels() {
  return {
      place("rectangle", {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.6}, {0.0, 0.6}}),
      place("skewed quad", {{0.0, 0.0}, {1.2, 0.1}, {1.0, 0.9}, {-0.3, 0.7}}),
      place("triangle", {{0.0, 0.0}, {1.0, 0.2}, {0.3, 0.8}}),
      place("slender quad", {{0.0, 0.0}, {2.0, 0.0}, {2.0, 0.2}, {0.0, 0.25}}),
  };
}

// Gauss–Legendre nodes/weights on [0, 1] (Newton on the Legendre recurrence).
struct Gauss {
  std::vector<double> x;
  std::vector<double> w;
};

Gauss gauss_legendre(int n) {
  Gauss g;
  g.x.resize(static_cast<std::size_t>(n));
  g.w.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0;
      double p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double step = p1 / dp;
      t -= step;
      if (std::abs(step) < 1e-16) break;
    }
    g.x[static_cast<std::size_t>(i)] = 0.5 * (1.0 - t);
    g.w[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - t * t) * dp * dp);
  }
  return g;
}

/// Reference integrals over the flat panel by subdivided tensor Gauss–Legendre on the bilinear
/// map of the unit square (a triangle is the quad with corner 3 = corner 2).
struct Reference {
  double doublet = 0.0;
  double source = 0.0;
  Eigen::Vector3d source_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d doublet_velocity = Eigen::Vector3d::Zero();
};

Reference reference_integrals(const TestPanel& t, const Eigen::Vector3d& p, int cells, int order) {
  const Gauss g = gauss_legendre(order);
  std::array<Eigen::Vector3d, 4> c;
  for (int k = 0; k < 4; ++k)
    c[static_cast<std::size_t>(k)] = t.corners[std::min<std::size_t>(k, t.corners.size() - 1)];
  const Eigen::Vector3d n =
      (t.corners.size() == 4 ? (c[2] - c[0]).cross(c[3] - c[1]) : (c[1] - c[0]).cross(c[2] - c[0])).normalized();
  Reference r;
  for (int a = 0; a < cells; ++a) {
    for (int b = 0; b < cells; ++b) {
      for (std::size_t ia = 0; ia < g.x.size(); ++ia) {
        for (std::size_t ib = 0; ib < g.x.size(); ++ib) {
          const double s = (a + g.x[ia]) / cells;
          const double u = (b + g.x[ib]) / cells;
          const Eigen::Vector3d q = (1 - s) * (1 - u) * c[0] + s * (1 - u) * c[1] + s * u * c[2] + (1 - s) * u * c[3];
          const Eigen::Vector3d dq_ds = (1 - u) * (c[1] - c[0]) + u * (c[2] - c[3]);
          const Eigen::Vector3d dq_du = (1 - s) * (c[3] - c[0]) + s * (c[2] - c[1]);
          const double jac = dq_ds.cross(dq_du).norm();
          const double weight = g.w[ia] * g.w[ib] * jac / (static_cast<double>(cells) * cells);
          const Eigen::Vector3d rv = p - q;
          const double rr = rv.norm();
          const double inv3 = 1.0 / (rr * rr * rr);
          const double zn = n.dot(rv);
          r.doublet += weight * zn * inv3;
          r.source += weight / rr;
          r.source_velocity += weight * inv3 * rv;
          r.doublet_velocity += weight * (n * inv3 - 3.0 * zn * inv3 / (rr * rr) * rv);
        }
      }
    }
  }
  const double f = 0.25 / kPi;
  r.doublet *= f;
  r.source *= -f;
  r.source_velocity *= f;
  r.doublet_velocity *= f;
  return r;
}

struct Frame {
  Eigen::Vector3d c;
  Eigen::Vector3d n;
  Eigen::Vector3d l;
  Eigen::Vector3d m;
};

Frame frame_of(const kernels::PanelSet& ps) {
  return {ps.centroid.row(0).transpose(), ps.normal.row(0).transpose(), ps.l.row(0).transpose(),
          ps.m.row(0).transpose()};
}

struct Probe {
  std::string label;
  Eigen::Vector3d p;
  bool in_plane = false;
};

/// Near points (0.05 to 2 panel sizes; above corners and edges; in-plane outside; on an edge
/// extension) and far points of a test panel.
std::vector<Probe> probes(const TestPanel& t) {
  const kernels::PanelSet ps = single_panel(t.corners);
  const Frame f = frame_of(ps);
  const double h = t.size;
  std::vector<Probe> out;
  for (double z : {0.05, 0.2, 1.0, 2.0, -0.1, -0.7})
    out.push_back({"above centroid z/h=" + std::to_string(z), f.c + z * h * f.n});
  const std::size_t nc = t.corners.size();
  for (std::size_t k = 0; k < nc; ++k) {
    const Eigen::Vector3d a = t.corners[k];
    const Eigen::Vector3d b = t.corners[(k + 1) % nc];
    const Eigen::Vector3d mid = 0.5 * (a + b);
    Eigen::Vector3d outward = (b - a).cross(f.n).normalized();
    const Eigen::Vector3d to_corner = (a - f.c).normalized();
    const std::string e = std::to_string(k);
    out.push_back({"near corner " + e, a + 0.01 * h * to_corner + 0.05 * h * f.n});
    out.push_back({"over corner " + e + " below", a - 0.07 * h * f.n});
    out.push_back({"over edge " + e + " inside", mid - 0.02 * h * outward + 0.05 * h * f.n});
    out.push_back({"over edge " + e + " outside", mid + 0.03 * h * outward - 0.05 * h * f.n});
    out.push_back({"in-plane outside edge " + e, mid + 0.05 * h * outward, true});
    out.push_back({"in-plane outside corner " + e, a + 0.1 * h * to_corner, true});
    out.push_back({"in-plane on edge-line extension " + e, b + 0.3 * (b - a), true});
    out.push_back({"above edge-line extension " + e, b + 0.3 * (b - a) + 0.05 * h * f.n});
  }
  const Eigen::Vector3d dir1 = (f.n + 0.3 * f.l).normalized();
  const Eigen::Vector3d dir2 = (0.2 * f.n - f.m).normalized();
  const Eigen::Vector3d dir3 = (-0.8 * f.n + 0.5 * f.l + 0.4 * f.m).normalized();
  for (double d : {5.0, 20.0, 100.0}) {
    out.push_back({"far dir1 d/h=" + std::to_string(d), f.c + d * h * dir1});
    out.push_back({"far dir2 d/h=" + std::to_string(d), f.c + d * h * dir2});
    out.push_back({"far dir3 d/h=" + std::to_string(d), f.c + d * h * dir3});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Closed meshes.

struct Mesh {
  Eigen::MatrixX3d vertices;
  Eigen::MatrixX4i faces;
};

Mesh cube_mesh(int n) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector4i> f;
  // Each face: origin o and axes a, b with a x b outward.
  const std::array<std::array<Eigen::Vector3d, 3>, 6> sides = {{
      {Eigen::Vector3d(1, -1, -1), Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(0, 0, 2)},
      {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 2, 0)},
      {Eigen::Vector3d(-1, 1, -1), Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(2, 0, 0)},
      {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 0, 2)},
      {Eigen::Vector3d(-1, -1, 1), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 2, 0)},
      {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(2, 0, 0)},
  }};
  for (const std::array<Eigen::Vector3d, 3>& s : sides) {
    const int base = static_cast<int>(v.size());
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) v.push_back(s[0] + (double(i) / n) * s[1] + (double(j) / n) * s[2]);
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const int a = base + i * (n + 1) + j;
        f.emplace_back(a, a + (n + 1), a + (n + 1) + 1, a + 1);
      }
    }
  }
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 4);
  for (std::size_t i = 0; i < f.size(); ++i) m.faces.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  return m;
}

/// Latitude-longitude sphere of radius 1: quads (planar isosceles trapezoids) and pole triangles.
Mesh latlong_sphere(int nlat, int nlon) {
  Mesh m;
  const int nv = 2 + (nlat - 1) * nlon;
  m.vertices.resize(nv, 3);
  m.vertices.row(0) << 0, 0, 1;
  for (int k = 1; k < nlat; ++k) {
    const double theta = kPi * k / nlat;
    for (int j = 0; j < nlon; ++j) {
      const double phi = 2 * kPi * j / nlon;
      m.vertices.row(1 + (k - 1) * nlon + j) << std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
          std::cos(theta);
    }
  }
  m.vertices.row(nv - 1) << 0, 0, -1;
  m.faces.resize(nlat * nlon, 4);
  int f = 0;
  auto ring = [&](int k, int j) { return 1 + (k - 1) * nlon + (j % nlon); };
  for (int j = 0; j < nlon; ++j) m.faces.row(f++) << 0, ring(1, j), ring(1, j + 1), -1;
  for (int k = 1; k < nlat - 1; ++k) {
    for (int j = 0; j < nlon; ++j) m.faces.row(f++) << ring(k, j), ring(k + 1, j), ring(k + 1, j + 1), ring(k, j + 1);
  }
  for (int j = 0; j < nlon; ++j) m.faces.row(f++) << ring(nlat - 1, j), nv - 1, ring(nlat - 1, j + 1), -1;
  return m;
}

/// Icosphere of radius 1 (flat triangles), `levels` midpoint subdivisions.
Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Eigen::Vector3d& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::vector<std::array<int, 3>> next;
    std::vector<std::pair<std::pair<int, int>, int>> cache;
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      for (const auto& entry : cache) {
        if (entry.first == key) return entry.second;
      }
      v.push_back((0.5 * (v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)])).normalized());
      const int id = static_cast<int>(v.size()) - 1;
      cache.push_back({key, id});
      return id;
    };
    for (const std::array<int, 3>& tri : f) {
      const int ab = midpoint(tri[0], tri[1]);
      const int bc = midpoint(tri[1], tri[2]);
      const int ca = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = next;
  }
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 4);
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::array<int, 3> tri = f[i];
    const Eigen::Vector3d a = v[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d b = v[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d c = v[static_cast<std::size_t>(tri[2])];
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(tri[1], tri[2]);
    m.faces.row(static_cast<Eigen::Index>(i)) << tri[0], tri[1], tri[2], -1;
  }
  return m;
}

struct NamedMesh {
  std::string name;
  Mesh mesh;
  double inner_radius;  // points with |p| below this are inside
  double outer_radius;  // points with |p| above this are outside
};

std::vector<NamedMesh> closed_meshes() {
  return {{"cube 6x4x4 quads", cube_mesh(4), 0.95, 1.8},
          {"lat-long sphere 16x32", latlong_sphere(16, 32), 0.95, 1.05},
          {"icosphere 320 triangles", icosphere(2), 0.9, 1.05}};
}

// ---------------------------------------------------------------------------------------------
// Geometry.

TEST(PanelSet, UnitSquareFrameAndLocalCorners) {
  const kernels::PanelSet ps = single_panel({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  ASSERT_EQ(ps.size(), 1);
  expect_near_reported("area", 1.0, ps.area(0), kGeometryTol);
  expect_near_reported("radius", std::sqrt(0.5), ps.radius(0), kGeometryTol);
  expect_near_reported("centroid x", 0.5, ps.centroid(0, 0), kGeometryTol);
  expect_near_reported("centroid y", 0.5, ps.centroid(0, 1), kGeometryTol);
  expect_near_reported("normal z", 1.0, ps.normal(0, 2), kGeometryTol);
  expect_near_reported("l x (towards edge 1-2)", 1.0, ps.l(0, 0), kGeometryTol);
  expect_near_reported("m y (n x l)", 1.0, ps.m(0, 1), kGeometryTol);
  EXPECT_EQ(ps.num_corners(0), 4);
  const std::array<double, 8> local = {-0.5, -0.5, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5};
  for (int k = 0; k < 8; ++k)
    expect_near_reported("local " + std::to_string(k), local[static_cast<std::size_t>(k)], ps.local(0, k),
                         kGeometryTol);
}

TEST(PanelSet, TriangleRepeatsCornerTwo) {
  const kernels::PanelSet ps = single_panel({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}});
  EXPECT_EQ(ps.num_corners(0), 3);
  expect_near_reported("area", 1.0, ps.area(0), kGeometryTol);
  expect_near_reported("centroid x", 2.0 / 3.0, ps.centroid(0, 0), kGeometryTol);
  expect_near_reported("centroid y", 1.0 / 3.0, ps.centroid(0, 1), kGeometryTol);
  expect_near_reported("normal z", 1.0, ps.normal(0, 2), kGeometryTol);
  for (int a = 0; a < 3; ++a)
    expect_near_reported("corner 3 == corner 2", ps.corners(0, 6 + a), ps.corners(0, 9 + a), 0.0);
  for (int a = 0; a < 2; ++a) expect_near_reported("local 3 == local 2", ps.local(0, 4 + a), ps.local(0, 6 + a), 0.0);
  expect_near_reported("radius", (Eigen::Vector2d(2, 0) - Eigen::Vector2d(2.0 / 3, 1.0 / 3)).norm(), ps.radius(0),
                       kGeometryTol);
}

TEST(PanelSet, NonPlanarQuadIsProjected) {
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0.1}, {1, 0, -0.1}, {1, 1, 0.1}, {0, 1, -0.1}};
  const kernels::PanelSet ps = single_panel(v);
  const Eigen::Vector3d n = ps.normal.row(0).transpose();
  const Eigen::Vector3d expected_n = ((v[2] - v[0]).cross(v[3] - v[1])).normalized();
  expect_near_reported("normal along diagonal cross", 1.0, n.dot(expected_n), kGeometryTol);
  expect_near_reported("area = |d1 x d2| / 2", 0.5 * (v[2] - v[0]).cross(v[3] - v[1]).norm(), ps.area(0), kGeometryTol);
  // Corners are kept as given; the local corners are their projections.
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d world = ps.corners.block<1, 3>(0, 3 * k).transpose();
    expect_near_reported("world corner kept", 0.0, (world - v[static_cast<std::size_t>(k)]).norm(), 0.0);
    const Eigen::Vector3d rel = world - ps.centroid.row(0).transpose();
    expect_near_reported("local l", rel.dot(ps.l.row(0).transpose()), ps.local(0, 2 * k), kGeometryTol);
    expect_near_reported("local m", rel.dot(ps.m.row(0).transpose()), ps.local(0, 2 * k + 1), kGeometryTol);
  }
  expect_near_reported("l . n", 0.0, ps.l.row(0).dot(ps.normal.row(0)), kGeometryTol);
}

// ---------------------------------------------------------------------------------------------
// Exact potentials vs quadrature.

TEST(PanelPotential, MatchesQuadratureNearAndFar) {
  const kernels::KernelOptions options = exact_options();
  for (const TestPanel& t : test_panels()) {
    const kernels::PanelSet ps = single_panel(t.corners);
    double worst_d = 0.0;
    double worst_s = 0.0;
    double worst_ref = 0.0;
    for (const Probe& pr : probes(t)) {
      const Reference ref = reference_integrals(t, pr.p, 40, 12);
      const Reference ref_coarse = reference_integrals(t, pr.p, 28, 10);
      const kernels::UnitPotential got = kernels::panel_potential(ps, 0, pr.p, options);
      const std::string what = t.name + ", " + pr.label;
      // Floor for the relative error of the doublet: it passes through zero in the plane.
      const double doublet_scale = ps.area(0) / (4 * kPi * (pr.p - ps.centroid.row(0).transpose()).squaredNorm());
      const double ref_self = std::max(rel_error(ref.source, ref_coarse.source, 0.0),
                                       rel_error(ref.doublet, ref_coarse.doublet, 1e-3 * doublet_scale));
      worst_ref = std::max(worst_ref, ref_self);
      EXPECT_LE(ref_self, kReferenceSelfTol) << what << ": reference quadrature not converged";
      if (pr.in_plane) {
        expect_near_reported(what + " doublet (in plane, outside)", 0.0, got.doublet, kExactZeroTol);
      } else {
        const double e = rel_error(ref.doublet, got.doublet, 0.0);
        worst_d = std::max(worst_d, e);
        EXPECT_LE(e, kQuadratureRelTol) << what << " doublet: expected " << ref.doublet << ", actual " << got.doublet
                                        << ", relative error " << e << ", tolerance " << kQuadratureRelTol;
      }
      const double e = rel_error(ref.source, got.source, 0.0);
      worst_s = std::max(worst_s, e);
      EXPECT_LE(e, kQuadratureRelTol) << what << " source: expected " << ref.source << ", actual " << got.source
                                      << ", relative error " << e << ", tolerance " << kQuadratureRelTol;
    }
    std::printf(
        "[measured] %-13s max relative error vs quadrature: doublet %.2e, source %.2e (reference self-check %.1e)\n",
        t.name.c_str(), worst_d, worst_s, worst_ref);
  }
}

TEST(PanelPotential, SourceVelocityMatchesQuadrature) {
  const kernels::KernelOptions options = exact_options();
  for (const TestPanel& t : test_panels()) {
    const kernels::PanelSet ps = single_panel(t.corners);
    double worst = 0.0;
    for (const Probe& pr : probes(t)) {
      if (pr.in_plane) continue;  // log-singular edge lines are avoided by the other points
      const Reference ref = reference_integrals(t, pr.p, 40, 12);
      const Eigen::Vector3d got = kernels::source_velocity(ps, 0, pr.p, options);
      const double e = (got - ref.source_velocity).norm() / ref.source_velocity.norm();
      worst = std::max(worst, e);
      EXPECT_LE(e, kQuadratureRelTol) << t.name << ", " << pr.label << ": expected " << ref.source_velocity.transpose()
                                      << ", actual " << got.transpose() << ", relative error " << e << ", tolerance "
                                      << kQuadratureRelTol;
    }
    std::printf("[measured] %-13s source velocity max relative error vs quadrature %.2e\n", t.name.c_str(), worst);
  }
}

TEST(PanelPotential, SignConventionsAtTheSheet) {
  const TestPanel t = test_panels()[1];
  const kernels::PanelSet ps = single_panel(t.corners);
  const Frame f = frame_of(ps);
  const kernels::KernelOptions options = exact_options();
  // Distance small enough that the limits are reached to ~z/size.
  constexpr double kOffset = 1e-9;
  constexpr double kLimitTol = 1e-8;  // phi_d = 1/2 - O(z / size)
  const Eigen::Vector3d inside = f.c + 0.1 * f.l - 0.05 * f.m;
  expect_near_reported("doublet just above", 0.5,
                       kernels::panel_potential(ps, 0, inside + kOffset * f.n, options).doublet, kLimitTol);
  expect_near_reported("doublet just below", -0.5,
                       kernels::panel_potential(ps, 0, inside - kOffset * f.n, options).doublet, kLimitTol);
  expect_near_reported("doublet in plane (interior limit)", -0.5,
                       kernels::panel_potential(ps, 0, inside, options).doublet, 0.0);
  expect_near_reported("doublet at centroid (interior limit)", -0.5,
                       kernels::panel_potential(ps, 0, f.c, options).doublet, 0.0);
  // Source: normal velocity jumps by sigma (+1/2 above, -1/2 below), potential continuous.
  expect_near_reported("source normal velocity above", 0.5,
                       kernels::source_velocity(ps, 0, inside + kOffset * f.n, options).dot(f.n), kLimitTol);
  expect_near_reported("source normal velocity below", -0.5,
                       kernels::source_velocity(ps, 0, inside - kOffset * f.n, options).dot(f.n), kLimitTol);
  const double s_above = kernels::panel_potential(ps, 0, inside + kOffset * f.n, options).source;
  const double s_in = kernels::panel_potential(ps, 0, inside, options).source;
  expect_near_reported("source potential continuous across the sheet", s_in, s_above, kLimitTol);
  EXPECT_LT(s_in, 0.0) << "phi_s = -1/(4 pi) int 1/r must be negative";
}

TEST(PanelPotential, DegenerateEdgeQuadEqualsTriangle) {
  const TestPanel tri = test_panels()[2];
  TestPanel quad = tri;
  quad.corners = {tri.corners[0], tri.corners[1], tri.corners[2], tri.corners[0]};  // corner 3 = corner 0
  const kernels::PanelSet pt = single_panel(tri.corners);
  const kernels::PanelSet pq = single_panel(quad.corners);
  const kernels::KernelOptions options = exact_options();
  double worst = 0.0;
  for (const Probe& pr : probes(tri)) {
    const kernels::UnitPotential a = kernels::panel_potential(pt, 0, pr.p, options);
    const kernels::UnitPotential b = kernels::panel_potential(pq, 0, pr.p, options);
    worst = std::max({worst, std::abs(a.doublet - b.doublet), std::abs(a.source - b.source)});
    EXPECT_TRUE(std::isfinite(b.doublet) && std::isfinite(b.source)) << pr.label;
  }
  constexpr double kDegenerateTol = 1e-13;  // same integral, different split: round-off only
  EXPECT_LE(worst, kDegenerateTol) << "quad with a zero-length edge vs triangle: max difference " << worst
                                   << ", tolerance " << kDegenerateTol;
  // A point exactly on a corner and on an edge stays finite.
  for (const Eigen::Vector3d& p : {tri.corners[0], Eigen::Vector3d(0.5 * (tri.corners[0] + tri.corners[1]))}) {
    const kernels::UnitPotential v = kernels::panel_potential(pq, 0, p, options);
    EXPECT_TRUE(std::isfinite(v.doublet) && std::isfinite(v.source));
    EXPECT_TRUE(kernels::source_velocity(pq, 0, p, options).allFinite());
    EXPECT_TRUE(kernels::doublet_velocity(pq, 0, p, options).allFinite());
  }
}

// ---------------------------------------------------------------------------------------------
// Far field.

/// Relative far-field error at distance R: |far - exact| / scale, with the scale of each
/// quantity the largest value of its far-field term at that distance (the doublet terms vanish
/// in the panel plane, so a plain relative error would be meaningless there).
struct FarFieldError {
  double doublet = 0.0;
  double source = 0.0;
  double doublet_velocity = 0.0;
  double source_velocity = 0.0;
  [[nodiscard]] double max() const { return std::max({doublet, source, doublet_velocity, source_velocity}); }
};

FarFieldError far_field_error(const kernels::PanelSet& ps, double ratio, int directions) {
  kernels::KernelOptions exact = exact_options();
  kernels::KernelOptions far;
  far.far_field_ratio = 1e-3;  // everything beyond 0.001 radius: far field
  FarFieldError err;
  const Eigen::Vector3d c = ps.centroid.row(0).transpose();
  const double big_r = ratio * ps.radius(0);
  const double a4 = ps.area(0) / (4 * kPi);
  for (int i = 0; i < directions; ++i) {
    // Fibonacci sphere.
    const double zc = 1.0 - (2.0 * i + 1.0) / directions;
    const double rho = std::sqrt(1.0 - zc * zc);
    const double phi = i * kPi * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d p = c + big_r * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), zc);
    const kernels::UnitPotential pe = kernels::panel_potential(ps, 0, p, exact);
    const kernels::UnitPotential pf = kernels::panel_potential(ps, 0, p, far);
    err.doublet = std::max(err.doublet, std::abs(pe.doublet - pf.doublet) / (a4 / (big_r * big_r)));
    err.source = std::max(err.source, std::abs(pe.source - pf.source) / (a4 / big_r));
    err.doublet_velocity =
        std::max(err.doublet_velocity,
                 (kernels::doublet_velocity(ps, 0, p, exact) - kernels::doublet_velocity(ps, 0, p, far)).norm() /
                     (2 * a4 / (big_r * big_r * big_r)));
    err.source_velocity =
        std::max(err.source_velocity,
                 (kernels::source_velocity(ps, 0, p, exact) - kernels::source_velocity(ps, 0, p, far)).norm() /
                     (a4 / (big_r * big_r)));
  }
  return err;
}

TEST(FarField, ErrorAtSwitchDistanceTable) {
  // The table behind the default far_field_ratio (docs/theory.md).
  for (const TestPanel& t : test_panels()) {
    const kernels::PanelSet ps = single_panel(t.corners);
    std::printf("[measured] far-field error %-13s", t.name.c_str());
    for (double ratio : {5.0, 10.0, 20.0, 40.0}) {
      const FarFieldError e = far_field_error(ps, ratio, 400);
      std::printf("  R/radius=%-4g phi_d %.1e phi_s %.1e v_d %.1e v_s %.1e |", ratio, e.doublet, e.source,
                  e.doublet_velocity, e.source_velocity);
    }
    std::printf("\n");
  }
  SUCCEED();
}

TEST(FarField, JumpAtDefaultSwitchIsBelowDocumentedBound) {
  const kernels::KernelOptions defaults;
  for (const TestPanel& t : test_panels()) {
    const kernels::PanelSet ps = single_panel(t.corners);
    const Eigen::Vector3d c = ps.centroid.row(0).transpose();
    const double switch_r = defaults.far_field_ratio * ps.radius(0);
    const double a4 = ps.area(0) / (4 * kPi);
    double worst_potential = 0.0;
    double worst_velocity = 0.0;
    constexpr int kDirections = 400;
    for (int i = 0; i < kDirections; ++i) {
      const double zc = 1.0 - (2.0 * i + 1.0) / kDirections;
      const double rho = std::sqrt(1.0 - zc * zc);
      const double phi = i * kPi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3d dir(rho * std::cos(phi), rho * std::sin(phi), zc);
      const Eigen::Vector3d inner = c + switch_r * (1 - 1e-9) * dir;  // exact branch
      const Eigen::Vector3d outer = c + switch_r * (1 + 1e-9) * dir;  // far-field branch
      const kernels::UnitPotential a = kernels::panel_potential(ps, 0, inner, defaults);
      const kernels::UnitPotential b = kernels::panel_potential(ps, 0, outer, defaults);
      const double jd = std::abs(a.doublet - b.doublet) / (a4 / (switch_r * switch_r));
      const double js = std::abs(a.source - b.source) / (a4 / switch_r);
      const double jvd =
          (kernels::doublet_velocity(ps, 0, inner, defaults) - kernels::doublet_velocity(ps, 0, outer, defaults))
              .norm() /
          (2 * a4 / (switch_r * switch_r * switch_r));
      const double jvs =
          (kernels::source_velocity(ps, 0, inner, defaults) - kernels::source_velocity(ps, 0, outer, defaults)).norm() /
          (a4 / (switch_r * switch_r));
      worst_potential = std::max({worst_potential, jd, js});
      worst_velocity = std::max({worst_velocity, jvd, jvs});
    }
    EXPECT_LE(worst_potential, kFarFieldPotentialBound)
        << t.name << ": relative potential jump at the far-field switch " << worst_potential << ", documented bound "
        << kFarFieldPotentialBound;
    EXPECT_LE(worst_velocity, kFarFieldVelocityBound)
        << t.name << ": relative velocity jump at the far-field switch " << worst_velocity << ", documented bound "
        << kFarFieldVelocityBound;
    std::printf(
        "[measured] %-13s relative jump at the default switch (R = %g radius): potentials %.2e (bound %.0e), "
        "velocities %.2e (bound %.0e)\n",
        t.name.c_str(), defaults.far_field_ratio, worst_potential, kFarFieldPotentialBound, worst_velocity,
        kFarFieldVelocityBound);
  }
}

TEST(FarField, DefaultBarelyMovesTheSphereSolution) {
  // Dirichlet problem of a unit sphere in a unit stream along x (sigma = -n_x, C mu = -B sigma):
  // the far field must change mu far less than the discretisation error (exact: mu = x / 2).
  const Mesh mesh = latlong_sphere(20, 40);
  const kernels::PanelSet ps = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const Eigen::VectorXd sigma = -ps.normal.col(0);
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  kernels::potential_influence(ps, ps.centroid, true, exact_options(), C, &B);
  const Eigen::VectorXd mu_exact = Eigen::PartialPivLU<Eigen::MatrixXd>(C).solve(-B * sigma);
  kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, C, &B);
  const Eigen::VectorXd mu_default = Eigen::PartialPivLU<Eigen::MatrixXd>(C).solve(-B * sigma);
  const double change = (mu_default - mu_exact).cwiseAbs().maxCoeff();
  const double discretisation = (mu_exact - 0.5 * ps.centroid.col(0)).cwiseAbs().maxCoeff();
  // Measured 1.6e-6 (800 panels; 8.1e-6 at 3042 panels), against a discretisation error of 4.2e-3.
  constexpr double kFarFieldSolutionTol = 1e-5;
  EXPECT_LE(change, kFarFieldSolutionTol)
      << "max |mu(default far field) - mu(exact)|: actual " << change << ", tolerance " << kFarFieldSolutionTol;
  constexpr double kSphereDiscretisationTol = 1e-2;  // 800 panels: O(h^2), measured 4.2e-3
  EXPECT_LE(discretisation, kSphereDiscretisationTol)
      << "max |mu - x/2|: actual " << discretisation << ", tolerance " << kSphereDiscretisationTol;
  std::printf("[measured] sphere 800 panels: far-field change of mu %.2e, discretisation error %.2e\n", change,
              discretisation);
}

// ---------------------------------------------------------------------------------------------
// Velocities.

/// Independent Biot–Savart: Gauss quadrature of (Gamma / 4 pi) int dl x (p - q) / |p - q|^3 along
/// the segment a -> b, Gamma = -1 (the doublet-panel equivalence of influence.hpp: circulation
/// -mu in corner order).
/// Biot–Savart along segment a -> b at p, with the Rosenhead–Moore kernel
/// r / (|r|^2 + core^2)^(3/2) (core = 0: the singular kernel), by Gauss–Legendre quadrature.
Eigen::Vector3d segment_by_quadrature(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p,
                                      int pieces, double core = 0.0) {
  const Gauss g = gauss_legendre(16);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  const Eigen::Vector3d dl = b - a;
  for (int s = 0; s < pieces; ++s) {
    for (std::size_t q = 0; q < g.x.size(); ++q) {
      const double t = (s + g.x[q]) / pieces;
      const Eigen::Vector3d r = p - (a + t * dl);
      v += (g.w[q] / pieces) * dl.cross(r) / std::pow(r.squaredNorm() + core * core, 1.5);
    }
  }
  return -v / (4 * kPi);
}

Eigen::Vector3d ring_by_quadrature(const std::vector<Eigen::Vector3d>& corners, const Eigen::Vector3d& p,
                                   double core = 0.0) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < corners.size(); ++k)
    v += segment_by_quadrature(corners[k], corners[(k + 1) % corners.size()], p, 64, core);
  return v;
}

TEST(Velocity, DoubletPanelEqualsVortexRing) {
  const kernels::KernelOptions options = exact_options();
  std::vector<TestPanel> panels = test_panels();
  // A non-planar quad: the ring runs through the corners as given.
  panels.push_back({"non-planar", {{0, 0, 0.1}, {1, 0, -0.1}, {1.1, 0.9, 0.1}, {0, 1, -0.1}}, 1.1});
  for (const TestPanel& t : panels) {
    const kernels::PanelSet ps = single_panel(t.corners);
    double worst = 0.0;
    for (const Probe& pr : probes(t)) {
      if (pr.in_plane) continue;  // points on edge lines: singular segment
      const Eigen::Vector3d ref = ring_by_quadrature(t.corners, pr.p);
      const Eigen::Vector3d got = kernels::doublet_velocity(ps, 0, pr.p, options);
      const double e = (got - ref).norm() / ref.norm();
      worst = std::max(worst, e);
      EXPECT_LE(e, kRingRelTol) << t.name << ", " << pr.label << ": expected " << ref.transpose() << ", actual "
                                << got.transpose() << ", relative error " << e << ", tolerance " << kRingRelTol;
    }
    std::printf("[measured] %-13s doublet velocity vs independent vortex ring: max relative error %.2e\n",
                t.name.c_str(), worst);
  }
}

/// Fourth-order central difference of f along axis a with step h.
template <class F>
Eigen::Vector3d gradient_fd(const F& f, const Eigen::Vector3d& p, double h) {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(a);
    g(a) = (-f(p + 2 * e) + 8 * f(p + e) - 8 * f(p - e) + f(p - 2 * e)) / (12 * h);
  }
  return g;
}

TEST(Velocity, VelocitiesAreGradientsOfPotentials) {
  const kernels::KernelOptions options = exact_options();
  for (const TestPanel& t : test_panels()) {
    const kernels::PanelSet ps = single_panel(t.corners);
    const Frame f = frame_of(ps);
    double worst_d = 0.0;
    double worst_s = 0.0;
    for (const Probe& pr : probes(t)) {
      if (pr.in_plane) continue;  // some in-plane probes lie on edge lines (singular source gradient)
      // Step well inside the distance to the panel plane and to the corners, the scale on which
      // the potentials vary.
      double dist = std::abs((pr.p - f.c).dot(f.n));
      for (const Eigen::Vector3d& c : t.corners) dist = std::min(dist, (pr.p - c).norm());
      const double h = 1e-3 * dist;
      const Eigen::Vector3d gd = gradient_fd(
          [&](const Eigen::Vector3d& q) { return kernels::panel_potential(ps, 0, q, options).doublet; }, pr.p, h);
      const Eigen::Vector3d gs = gradient_fd(
          [&](const Eigen::Vector3d& q) { return kernels::panel_potential(ps, 0, q, options).source; }, pr.p, h);
      const Eigen::Vector3d vd = kernels::doublet_velocity(ps, 0, pr.p, options);
      const Eigen::Vector3d vs = kernels::source_velocity(ps, 0, pr.p, options);
      const double ed = (vd - gd).norm() / vd.norm();
      const double es = (vs - gs).norm() / vs.norm();
      worst_d = std::max(worst_d, ed);
      worst_s = std::max(worst_s, es);
      EXPECT_LE(ed, kFiniteDifferenceRelTol)
          << t.name << ", " << pr.label << " doublet: expected (FD) " << gd.transpose() << ", actual " << vd.transpose()
          << ", relative error " << ed << ", tolerance " << kFiniteDifferenceRelTol;
      EXPECT_LE(es, kFiniteDifferenceRelTol)
          << t.name << ", " << pr.label << " source: expected (FD) " << gs.transpose() << ", actual " << vs.transpose()
          << ", relative error " << es << ", tolerance " << kFiniteDifferenceRelTol;
    }
    std::printf("[measured] %-13s velocity vs finite-difference gradient: doublet %.2e, source %.2e\n", t.name.c_str(),
                worst_d, worst_s);
  }
}

TEST(Velocity, CutoffAndCoreRadius) {
  const TestPanel t = test_panels()[0];
  const kernels::PanelSet ps = single_panel(t.corners);
  const Frame f = frame_of(ps);
  const Eigen::Vector3d a = t.corners[0];
  const Eigen::Vector3d b = t.corners[1];
  const Eigen::Vector3d mid = 0.5 * (a + b);
  // Within the cut-off of edge 0-1: only the other three segments contribute.
  kernels::KernelOptions cut = exact_options();
  cut.cutoff = 1e-3;
  const Eigen::Vector3d p = mid + 5e-4 * f.n;
  const std::vector<Eigen::Vector3d> c = t.corners;
  // Expected: the three other segments, by independent quadrature.
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < c.size(); ++k) expected += segment_by_quadrature(c[k], c[(k + 1) % c.size()], p, 64);
  const Eigen::Vector3d got = kernels::doublet_velocity(ps, 0, p, cut);
  constexpr double kCutoffTol = 1e-10;  // same as kRingRelTol: closed form vs quadrature
  expect_near_reported("ring with edge inside cut-off, |error|", 0.0, (got - expected).norm() / expected.norm(),
                       kCutoffTol);

  // Core radius: a smooth, bounded velocity at the edge; far from the edges it agrees with the
  // singular ring to O((core / distance)^2).
  kernels::KernelOptions core = exact_options();
  core.core_radius = 1e-2;
  const Eigen::Vector3d on_edge = kernels::doublet_velocity(ps, 0, mid + 1e-6 * f.n, core);
  EXPECT_TRUE(on_edge.allFinite());
  EXPECT_LT(on_edge.norm(), 1.0 / (4 * kPi * core.core_radius)) << "core-regularised velocity must stay bounded";
  const Eigen::Vector3d centre = f.c + 0.3 * f.n;
  const Eigen::Vector3d v0 = kernels::doublet_velocity(ps, 0, centre, exact_options());
  const Eigen::Vector3d v1 = kernels::doublet_velocity(ps, 0, centre, core);
  constexpr double kCoreFarTol = 1e-3;  // (core / 0.3)^2 ~ 1e-3
  expect_near_reported("core radius far from the edges, relative change", 0.0, (v1 - v0).norm() / v0.norm(),
                       kCoreFarTol);
}

TEST(Velocity, CoredRingIsTheRosenheadMooreKernelIntegrated) {
  // The core regularises the Biot–Savart kernel itself, r / (|r|^2 + delta^2)^(3/2), and each
  // segment integrates it exactly: checked against quadrature on, near and far from the ring,
  // including points at a corner and on an edge, where the singular kernel has no value.
  const TestPanel t = test_panels()[0];
  const kernels::PanelSet ps = single_panel(t.corners);
  const Frame f = frame_of(ps);
  kernels::KernelOptions core = exact_options();
  core.core_radius = 0.05;
  const Eigen::Vector3d mid = 0.5 * (t.corners[0] + t.corners[1]);
  const std::vector<std::pair<const char*, Eigen::Vector3d>> points = {
      {"at a corner", t.corners[2]},
      {"on an edge", mid},
      {"0.02 off an edge", mid + 0.02 * f.n},
      {"above the centre", f.c + 0.1 * f.n},
      {"beyond a corner, in line with an edge", t.corners[1] + 0.3 * (t.corners[1] - t.corners[0])},
      {"far, 6 sizes", f.c + 6.0 * Eigen::Vector3d(0.3, 0.5, 0.8).normalized()}};
  double worst = 0.0;
  for (const auto& [label, p] : points) {
    const Eigen::Vector3d ref = ring_by_quadrature(t.corners, p, core.core_radius);
    const Eigen::Vector3d got = kernels::doublet_velocity(ps, 0, p, core);
    const double e = (got - ref).norm() / ref.norm();
    worst = std::max(worst, e);
    EXPECT_LE(e, kRingRelTol) << label << ": expected " << ref.transpose() << ", actual " << got.transpose();
  }
  std::printf("[measured] cored ring vs Rosenhead–Moore quadrature: max relative error %.2e\n", worst);

  // Beyond the far-field switch the regularised point doublet stands in for the cored ring, with
  // the point doublet's own error (as for the singular ring, FarField tests) and not the core's:
  // a panel small against its core (the ring scaled by 1/50), so the core changes the velocity
  // at the switch by far more than the point doublet's error.
  std::vector<Eigen::Vector3d> small;
  for (const Eigen::Vector3d& c : t.corners) small.push_back(f.c + 0.02 * (c - f.c));
  const kernels::PanelSet sp = single_panel(small);
  kernels::KernelOptions switched = core;
  switched.far_field_ratio = 20.0;
  const double d = 21.0 * sp.radius(0);
  double worst_far = 0.0;
  double core_effect = 1.0;
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 1)}) {
    const Eigen::Vector3d p = f.c + d * dir.normalized();
    const Eigen::Vector3d ring = kernels::doublet_velocity(sp, 0, p, core);
    worst_far = std::max(worst_far, (kernels::doublet_velocity(sp, 0, p, switched) - ring).norm() / ring.norm());
    core_effect =
        std::min(core_effect, (kernels::doublet_velocity(sp, 0, p, exact_options()) - ring).norm() / ring.norm());
  }
  // The panel's quadrupole at 21 radii: (1/21)^2 ~ 2e-3, the bound the FarField tests document.
  constexpr double kSwitchTol = 3.1e-3;
  std::printf("[measured] cored point doublet at 21 radii vs the cored ring: %.2e (the core itself: >= %.2e)\n",
              worst_far, core_effect);
  EXPECT_LE(worst_far, kSwitchTol);
  EXPECT_GT(core_effect, 10.0 * kSwitchTol) << "the core must matter at the switch for this check to see it";
}

// ---------------------------------------------------------------------------------------------
// Closed meshes: solid-angle identity.

TEST(SolidAngle, ClosedMeshesInteriorMinusOneExteriorZero) {
  const kernels::KernelOptions options = exact_options();
  for (const NamedMesh& nm : closed_meshes()) {
    const kernels::PanelSet ps = kernels::make_panel_set(nm.mesh.vertices, nm.mesh.faces);
    for (int j = 0; j < ps.size(); ++j) {
      ASSERT_GT(ps.normal.row(j).dot(ps.centroid.row(j)), 0.0) << nm.name << ": test mesh must be outward";
    }
    std::vector<std::pair<Eigen::Vector3d, double>> cases;
    const Eigen::Vector3d d1 = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    const Eigen::Vector3d d2 = Eigen::Vector3d(-0.9, 0.1, 0.2).normalized();
    for (double r : {0.0, 0.5, 1.0}) cases.push_back({r * nm.inner_radius * d1, -1.0});
    cases.push_back({0.99 * nm.inner_radius * d2, -1.0});
    for (double r : {1.0, 1.5, 4.0}) cases.push_back({r * nm.outer_radius * d2, 0.0});
    cases.push_back({1.01 * nm.outer_radius * d1, 0.0});
    double worst = 0.0;
    for (const auto& [p, expected] : cases) {
      double sum = 0.0;
      for (int j = 0; j < ps.size(); ++j) sum += kernels::panel_potential(ps, j, p, options).doublet;
      worst = std::max(worst, std::abs(sum - expected));
      expect_near_reported(nm.name + " sum of doublet potentials at |p|=" + std::to_string(p.norm()), expected, sum,
                           kSolidAngleTol);
    }
    std::printf("[measured] %-24s solid-angle identity: max error %.2e\n", nm.name.c_str(), worst);
  }
}

TEST(SolidAngle, RowSumsOfCollocationMatrix) {
  for (const NamedMesh& nm : closed_meshes()) {
    const kernels::PanelSet ps = kernels::make_panel_set(nm.mesh.vertices, nm.mesh.faces);
    Eigen::MatrixXd C;
    kernels::potential_influence(ps, ps.centroid, true, exact_options(), C, nullptr);
    const Eigen::VectorXd rows_exact = C.rowwise().sum();
    const double err_exact = (rows_exact.array() + 1.0).abs().maxCoeff();
    EXPECT_LE(err_exact, kSolidAngleTol) << nm.name << " (exact): row sums expected -1, worst error " << err_exact
                                         << ", tolerance " << kSolidAngleTol;
    kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, C, nullptr);
    const Eigen::VectorXd rows_far = C.rowwise().sum();
    const double err_far = (rows_far.array() + 1.0).abs().maxCoeff();
    EXPECT_LE(err_far, kRowSumFarFieldTol) << nm.name << " (default far field): row sums expected -1, worst error "
                                           << err_far << ", tolerance " << kRowSumFarFieldTol;
    std::printf("[measured] %-24s row sums of C + 1: exact %.2e, default far field %.2e\n", nm.name.c_str(), err_exact,
                err_far);
  }
  // A finer sphere, where most entries use the far field.
  const Mesh fine = latlong_sphere(40, 80);
  const kernels::PanelSet ps = kernels::make_panel_set(fine.vertices, fine.faces);
  Eigen::MatrixXd C;
  kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, C, nullptr);
  const double err_far = (C.rowwise().sum().array() + 1.0).abs().maxCoeff();
  EXPECT_LE(err_far, kRowSumFarFieldTol) << "lat-long 40x80 (default far field): worst row-sum error " << err_far
                                         << ", tolerance " << kRowSumFarFieldTol;
  std::printf("[measured] lat-long sphere 40x80 (%d panels) row sums of C + 1, default far field: %.2e\n", ps.size(),
              err_far);
}

// ---------------------------------------------------------------------------------------------
// Dense loops vs point functions.

TEST(DenseLoops, PotentialInfluenceMatchesPointFunctions) {
  const Mesh mesh = latlong_sphere(10, 20);
  const kernels::PanelSet ps = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const kernels::KernelOptions options;  // default far field: both branches are used
  // Collocation points.
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  kernels::potential_influence(ps, ps.centroid, true, options, C, &B);
  ASSERT_EQ(C.rows(), ps.size());
  ASSERT_EQ(B.cols(), ps.size());
  double worst = 0.0;
  for (int i = 0; i < ps.size(); ++i) {
    for (int j = 0; j < ps.size(); ++j) {
      const kernels::UnitPotential u = kernels::panel_potential(ps, j, ps.centroid.row(i).transpose(), options);
      const double scale =
          ps.area(j) / (4 * kPi * std::max(1e-30, (ps.centroid.row(i) - ps.centroid.row(j)).squaredNorm()));
      const double ed = rel_error(u.doublet, C(i, j), std::min(scale, 1.0));
      const double es = rel_error(u.source, B(i, j), 0.0);
      worst = std::max({worst, ed, es});
    }
    expect_near_reported("C(i,i) interior limit", -0.5, C(i, i), 0.0);
  }
  EXPECT_LE(worst, kSamePathRelTol) << "collocation matrices vs panel_potential: worst relative error " << worst
                                    << ", tolerance " << kSamePathRelTol;
  // Arbitrary field points, and B skipped.
  Eigen::MatrixX3d pts(7, 3);
  pts << 0, 0, 0, 0.3, 0.2, -0.1, 1.02, 0, 0, 0, 1.5, 0.2, -2, 1, 3, 0.1, -0.99, 0.05, 10, 0, 0;
  Eigen::MatrixXd C2;
  kernels::potential_influence(ps, pts, false, options, C2, nullptr);
  double worst2 = 0.0;
  for (int i = 0; i < pts.rows(); ++i) {
    for (int j = 0; j < ps.size(); ++j) {
      const kernels::UnitPotential u = kernels::panel_potential(ps, j, pts.row(i).transpose(), options);
      worst2 = std::max(worst2, std::abs(u.doublet - C2(i, j)) / std::max(std::abs(u.doublet), 1e-12));
    }
  }
  EXPECT_LE(worst2, kSamePathRelTol) << "field-point C vs panel_potential: worst relative error " << worst2
                                     << ", tolerance " << kSamePathRelTol;
  EXPECT_THROW(kernels::potential_influence(ps, pts, true, options, C2, nullptr), std::invalid_argument);
  std::printf("[measured] potential_influence vs panel_potential: collocation %.2e, field points %.2e\n", worst,
              worst2);
}

TEST(DenseLoops, InducedVelocityMatchesPointFunctions) {
  const Mesh mesh = latlong_sphere(10, 20);
  const kernels::PanelSet ps = kernels::make_panel_set(mesh.vertices, mesh.faces);
  Eigen::VectorXd mu(ps.size());
  Eigen::VectorXd sigma(ps.size());
  for (int j = 0; j < ps.size(); ++j) {
    mu(j) = std::sin(0.37 * j) + 0.2;
    sigma(j) = std::cos(0.11 * j) - 0.4;
  }
  Eigen::MatrixX3d pts(6, 3);
  pts << 0, 0, 0.2, 1.05, 0.1, 0.0, 0.0, -1.3, 0.4, 3, 2, 1, 0.2, 0.3, 1.01, 20, -5, 2;
  double worst = 0.0;
  for (const double core : {0.0, 0.05}) {
    kernels::KernelOptions options;
    options.core_radius = core;
    for (const bool with_source : {true, false}) {
      const Eigen::VectorXd s = with_source ? sigma : Eigen::VectorXd();
      const Eigen::MatrixX3d v = kernels::induced_velocity(ps, mu, s, pts, options);
      for (int i = 0; i < pts.rows(); ++i) {
        Eigen::Vector3d ref = Eigen::Vector3d::Zero();
        double magnitude = 0.0;
        for (int j = 0; j < ps.size(); ++j) {
          Eigen::Vector3d term = mu(j) * doublet_velocity(ps, j, pts.row(i).transpose(), options);
          if (with_source) term += sigma(j) * source_velocity(ps, j, pts.row(i).transpose(), options);
          ref += term;
          magnitude += term.norm();
        }
        const double e = (v.row(i).transpose() - ref).norm() / magnitude;
        worst = std::max(worst, e);
        EXPECT_LE(e, kSumOrderRelTol) << "point " << i << " core " << core << " source " << with_source << ": expected "
                                      << ref.transpose() << ", actual " << v.row(i) << ", error " << e << ", tolerance "
                                      << kSumOrderRelTol;
      }
    }
  }
  EXPECT_THROW((void)kernels::induced_velocity(ps, Eigen::VectorXd::Zero(3), sigma, pts, kernels::KernelOptions{}),
               std::invalid_argument);
  std::printf("[measured] induced_velocity vs summed point functions: max relative error %.2e\n", worst);
}

TEST(DenseLoops, ResultsDoNotDependOnTheThreadCount) {
  // Every entry / every point's sum is computed in a fixed order whatever the schedule, so the
  // results are bit-identical for any number of threads (reproducible runs).
  const Mesh mesh = latlong_sphere(12, 24);
  const kernels::PanelSet ps = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const Eigen::VectorXd mu = Eigen::VectorXd::LinSpaced(ps.size(), -1.0, 2.0);
  const Eigen::VectorXd sigma = Eigen::VectorXd::LinSpaced(ps.size(), 0.5, -0.5);
  const Eigen::MatrixX3d points = 1.03 * ps.centroid;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Eigen::MatrixXd C1;
  Eigen::MatrixXd B1;
  kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, C1, &B1);
  const Eigen::MatrixX3d v1 = kernels::induced_velocity(ps, mu, sigma, points, kernels::KernelOptions{});
  omp_set_num_threads(3);
  Eigen::MatrixXd C3;
  Eigen::MatrixXd B3;
  kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, C3, &B3);
  const Eigen::MatrixX3d v3 = kernels::induced_velocity(ps, mu, sigma, points, kernels::KernelOptions{});
  omp_set_num_threads(saved);
  EXPECT_EQ((C1 - C3).cwiseAbs().maxCoeff(), 0.0) << "C differs between 1 and 3 threads";
  EXPECT_EQ((B1 - B3).cwiseAbs().maxCoeff(), 0.0) << "B differs between 1 and 3 threads";
  EXPECT_EQ((v1 - v3).cwiseAbs().maxCoeff(), 0.0) << "induced velocity differs between 1 and 3 threads";
}

TEST(DenseLoops, StreamedSourceProductIsBSigmaWithTheSameC) {
  // B sigma formed block by block (B never held) against the product of the full B, with C
  // bit for bit that of the full assembly, on 1 and 3 threads; 288 panels span three blocks.
  const Mesh mesh = latlong_sphere(12, 24);
  const kernels::PanelSet ps = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const Eigen::VectorXd sigma = Eigen::VectorXd::LinSpaced(ps.size(), 0.5, -0.5).array().cos();
  Eigen::MatrixXd c, b;
  kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, c, &b);
  const Eigen::VectorXd expected = b * sigma;
  const int saved = omp_get_max_threads();
  Eigen::VectorXd first;
  for (const int threads : {1, 3}) {
    omp_set_num_threads(threads);
    Eigen::MatrixXd cs;
    Eigen::VectorXd bs, only;
    kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, &cs, sigma, bs);
    kernels::potential_influence(ps, ps.centroid, true, kernels::KernelOptions{}, nullptr, sigma, only);
    const double diff = (bs - expected).norm() / expected.norm();
    std::printf("%d threads: streamed B sigma against B * sigma: relative difference %.2e (tolerance %.0e)\n", threads,
                diff, kSumOrderRelTol);
    EXPECT_LE(diff, kSumOrderRelTol);
    EXPECT_EQ((cs - c).cwiseAbs().maxCoeff(), 0.0) << "C differs from the full assembly's";
    EXPECT_EQ((only - bs).cwiseAbs().maxCoeff(), 0.0) << "B sigma differs when C is not kept";
    if (first.size() == 0) first = bs;
    EXPECT_EQ((bs - first).cwiseAbs().maxCoeff(), 0.0) << "B sigma differs between 1 and 3 threads";
  }
  omp_set_num_threads(saved);
}

TEST(DenseLoops, ConstantDoubletOnClosedSurfaceInducesNoVelocity) {
  // Rings of a closed mesh share every edge with opposite orientation, so a uniform mu induces
  // zero velocity everywhere (the potential is the constant -mu inside, 0 outside).
  const Mesh mesh = cube_mesh(4);
  const kernels::PanelSet ps = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const Eigen::VectorXd mu = Eigen::VectorXd::Ones(ps.size());
  Eigen::MatrixX3d pts(3, 3);
  pts << 0.1, 0.2, 0.3, 0.9, -0.9, 0.5, 2, 1, -1.5;
  const Eigen::MatrixX3d v = kernels::induced_velocity(ps, mu, Eigen::VectorXd(), pts, exact_options());
  constexpr double kCancellationTol = 1e-12;  // O(1) segment terms cancelling pairwise
  for (int i = 0; i < pts.rows(); ++i)
    expect_near_reported("|v| of uniform mu", 0.0, v.row(i).norm(), kCancellationTol);
  std::printf("[measured] uniform mu on the closed cube: max |v| %.2e\n", v.rowwise().norm().maxCoeff());
}

// ---------------------------------------------------------------------------------------------
// wake_on_points (the velocity form of a wake acting on other components' points).

/// A wavy sheet of rings, nx × ny quads (or twice as many triangles), like a rolled-up wake.
Mesh wavy_sheet(int nx, int ny, bool triangles) {
  Mesh mesh;
  mesh.vertices.resize((nx + 1) * (ny + 1), 3);
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const double x = 0.3 * i;
      const double y = 0.25 * j - 0.125 * ny;
      mesh.vertices.row(i * (ny + 1) + j) << x, y, 0.15 * std::sin(1.3 * x) + 0.05 * y * y;
    }
  }
  mesh.faces.resize(triangles ? 2 * nx * ny : nx * ny, 4);
  int f = 0;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const int a = i * (ny + 1) + j;
      const int b = a + ny + 1;
      if (triangles) {
        mesh.faces.row(f++) << a, b, b + 1, -1;
        mesh.faces.row(f++) << a, b + 1, a + 1, -1;
      } else {
        mesh.faces.row(f++) << a, b, b + 1, a + 1;
      }
    }
  }
  return mesh;
}

/// Points scattered around a sheet (some within a panel size of it, most farther), enough of
/// them to fill several tiles and near-field blocks.
Eigen::MatrixX3d points_around_sheet(int count) {
  Eigen::MatrixX3d pts(count, 3);
  for (int i = 0; i < count; ++i) {
    const double s = static_cast<double>(i);
    pts.row(i) << -0.5 + 3.2 * std::fmod(0.6180339887 * s, 1.0), -1.6 + 3.2 * std::fmod(0.7548776662 * s, 1.0),
        -0.9 + 1.8 * std::fmod(0.5698402910 * s, 1.0);
  }
  return pts;
}

TEST(WakeOnPoints, VelocityEqualsInducedVelocityWithoutPointCores) {
  // With no per-point core the velocity form is the rings' induced velocity (same segment law,
  // same far field), summed by a different loop.
  const Mesh mesh = wavy_sheet(8, 12, false);
  const kernels::PanelSet rings = kernels::make_panel_set(mesh.vertices, mesh.faces);
  Eigen::VectorXd mu(rings.size());
  for (int j = 0; j < rings.size(); ++j) mu(j) = std::sin(0.21 * j) + 0.3;
  const Eigen::MatrixX3d pts = points_around_sheet(700);
  const Eigen::MatrixX3d vp = Eigen::MatrixX3d::Zero(pts.rows(), 3);
  const Eigen::VectorXd no_core = Eigen::VectorXd::Zero(pts.rows());
  double worst = 0.0;
  for (const double core : {0.0, 0.05}) {
    kernels::KernelOptions options;
    options.core_radius = core;
    const kernels::WakeOnPoints w = kernels::wake_on_points(rings, mu, nullptr, pts, vp, no_core, options);
    const Eigen::MatrixX3d ref = kernels::induced_velocity(rings, mu, Eigen::VectorXd(), pts, options);
    EXPECT_EQ(w.potential_rate.size(), 0) << "no corner velocities: potential_rate stays empty";
    const double scale = ref.rowwise().norm().maxCoeff();
    const double e = (w.velocity - ref).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, e);
    EXPECT_LE(e, kSumOrderRelTol) << "core " << core << ": wake_on_points vs induced_velocity, max error " << e
                                  << " of the largest velocity " << scale << ", tolerance " << kSumOrderRelTol;
  }
  std::printf("[measured] wake_on_points vs induced_velocity (no point cores): %.2e\n", worst);
}

TEST(WakeOnPoints, PointCoreBoundsTheVelocityNearASegment) {
  // A point on a ring's edge: without a core the segment is cut off (0); with a point core c
  // the velocity at distance h from a long straight segment is ~ Gamma h / (2 pi (h^2 + c^2)).
  const kernels::PanelSet ring = single_panel({{0, 0, 0}, {40, 0, 0}, {40, 40, 0}, {0, 40, 0}});
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(1, 2.0);
  constexpr double kH = 0.01;
  constexpr double kCore = 0.02;
  Eigen::MatrixX3d pts(1, 3);
  pts << 20, -kH, 0;  // beside the middle of the edge y = 0, in the ring's plane
  const kernels::WakeOnPoints w = kernels::wake_on_points(ring, mu, nullptr, pts, Eigen::MatrixX3d::Zero(1, 3),
                                                          Eigen::VectorXd::Constant(1, kCore), exact_options());
  const double expected = 2.0 * kH / (2 * kPi * (kH * kH + kCore * kCore));
  // The other three edges are >= 20 m away: 2 / (4 pi 20) ~ 0.008 of induced velocity each,
  // bounded by 0.03 in all.
  constexpr double kFarEdgesTol = 0.03;
  expect_near_reported("|v| at h = 0.01 with core 0.02", expected, w.velocity.row(0).norm(), kFarEdgesTol);
  std::printf("[measured] point core: |v| %.4f vs %.4f (line vortex)\n", w.velocity.row(0).norm(), expected);
}

TEST(WakeOnPoints, PotentialRateEqualsFiniteDifferenceOfThePotential) {
  // Rings translating with U and points moving with their own V: d(phi)/dt following a point is
  // exactly -sum (U - V) . v_segment, i.e. (V - U) . grad phi; compared with a central difference
  // of the summed ring potentials (triangles: always planar, so the flat-panel potential is the
  // ring's solid angle). Exact kernels, no core, points away from the sheet.
  const Mesh mesh = wavy_sheet(6, 8, true);
  const kernels::PanelSet rings0 = kernels::make_panel_set(mesh.vertices, mesh.faces);
  Eigen::VectorXd mu(rings0.size());
  for (int j = 0; j < rings0.size(); ++j) mu(j) = std::cos(0.17 * j) + 0.5;
  const Eigen::Vector3d u(1.5, -0.4, 0.7);
  Eigen::MatrixXd corner_velocity(rings0.size(), 12);
  for (int j = 0; j < rings0.size(); ++j) {
    for (int c = 0; c < 4; ++c) corner_velocity.block(j, 3 * c, 1, 3) = u.transpose();
  }
  Eigen::MatrixX3d pts(5, 3);
  pts << 0.4, 0.1, 0.5, 1.2, -0.6, -0.35, 2.0, 0.9, 0.3, -0.6, 0.0, 0.2, 0.9, 0.2, 0.3;
  Eigen::MatrixX3d vp(5, 3);
  vp << 0, 0, 0, -2, 1, 0.5, 0.3, 0.3, -1, 1.5, -0.4, 0.7, 4, 0, 0;
  const kernels::KernelOptions options = exact_options();
  const kernels::WakeOnPoints w =
      kernels::wake_on_points(rings0, mu, &corner_velocity, pts, vp, Eigen::VectorXd::Zero(pts.rows()), options);
  ASSERT_EQ(w.potential_rate.size(), pts.rows());
  const auto phi_at = [&](double t, int i) {
    const Eigen::MatrixX3d vertices = mesh.vertices.rowwise() + t * u.transpose();
    const kernels::PanelSet rings = kernels::make_panel_set(vertices, mesh.faces);
    const Eigen::Vector3d p = pts.row(i).transpose() + t * vp.row(i).transpose();
    double phi = 0.0;
    for (int j = 0; j < rings.size(); ++j) phi += mu(j) * panel_potential(rings, j, p, options).doublet;
    return phi;
  };
  constexpr double kStep = 4e-4;  // fourth-order central difference (kFiniteDifferenceRelTol)
  double worst = 0.0;
  for (int i = 0; i < pts.rows(); ++i) {
    const double fd =
        (8 * (phi_at(kStep, i) - phi_at(-kStep, i)) - (phi_at(2 * kStep, i) - phi_at(-2 * kStep, i))) / (12 * kStep);
    const double scale = std::max(1.0, (vp.row(i) - u.transpose()).norm() * w.velocity.row(i).norm());
    const double e = std::abs(w.potential_rate(i) - fd) / scale;
    worst = std::max(worst, e);
    EXPECT_LE(e, kFiniteDifferenceRelTol)
        << "point " << i << ": potential_rate " << w.potential_rate(i) << ", central difference " << fd << ", error "
        << e << ", tolerance " << kFiniteDifferenceRelTol;
  }
  // Point 3 moves with the sheet: its potential does not change.
  expect_near_reported("rate of a point moving with the sheet", 0.0, w.potential_rate(3), kSumOrderRelTol);
  std::printf("[measured] potential_rate vs central difference: max error %.2e\n", worst);
}

TEST(WakeOnPoints, RingsSkipPointsOfTheirOwnGroupAndThreadsDoNotMatter) {
  const Mesh mesh = wavy_sheet(8, 12, false);
  const kernels::PanelSet rings = kernels::make_panel_set(mesh.vertices, mesh.faces);
  const int n = rings.size();
  Eigen::VectorXd mu(n);
  Eigen::VectorXi ring_group(n);
  for (int j = 0; j < n; ++j) {
    mu(j) = std::sin(0.3 * j) - 0.2;
    ring_group(j) = j % 3 == 0 ? 7 : -4;  // two groups, interleaved
  }
  const Eigen::MatrixX3d pts = points_around_sheet(500);
  Eigen::VectorXi point_group(pts.rows());
  for (int i = 0; i < pts.rows(); ++i) point_group(i) = i % 2 == 0 ? 7 : 1;
  Eigen::MatrixXd corner_velocity(n, 12);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 12; ++k) corner_velocity(j, k) = std::sin(0.1 * j + k);
  }
  const Eigen::MatrixX3d vp = 0.5 * pts;
  const Eigen::VectorXd core = Eigen::VectorXd::Constant(pts.rows(), 0.05);
  const kernels::KernelOptions options;
  const kernels::WakeOnPoints grouped =
      kernels::wake_on_points(rings, mu, &corner_velocity, pts, vp, core, options, ring_group, point_group);
  // Reference: the rings of group 7 zeroed for the points of group 7.
  Eigen::VectorXd mu_other = mu;
  for (int j = 0; j < n; ++j) {
    if (ring_group(j) == 7) mu_other(j) = 0.0;
  }
  const kernels::WakeOnPoints all = kernels::wake_on_points(rings, mu, &corner_velocity, pts, vp, core, options);
  const kernels::WakeOnPoints others =
      kernels::wake_on_points(rings, mu_other, &corner_velocity, pts, vp, core, options);
  double worst = 0.0;
  for (int i = 0; i < pts.rows(); ++i) {
    const kernels::WakeOnPoints& ref = point_group(i) == 7 ? others : all;
    worst = std::max({worst, (grouped.velocity.row(i) - ref.velocity.row(i)).norm(),
                      std::abs(grouped.potential_rate(i) - ref.potential_rate(i))});
  }
  EXPECT_LE(worst, kSumOrderRelTol) << "grouped vs masked strengths: max difference " << worst;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const kernels::WakeOnPoints one =
      kernels::wake_on_points(rings, mu, &corner_velocity, pts, vp, core, options, ring_group, point_group);
  omp_set_num_threads(3);
  const kernels::WakeOnPoints three =
      kernels::wake_on_points(rings, mu, &corner_velocity, pts, vp, core, options, ring_group, point_group);
  omp_set_num_threads(saved);
  EXPECT_EQ((one.velocity - three.velocity).cwiseAbs().maxCoeff(), 0.0) << "velocity differs between 1 and 3 threads";
  EXPECT_EQ((one.potential_rate - three.potential_rate).cwiseAbs().maxCoeff(), 0.0)
      << "potential_rate differs between 1 and 3 threads";
  std::printf("[measured] groups vs masked strengths: %.2e\n", worst);
}

TEST(Options, InvalidValuesThrow) {
  const kernels::PanelSet ps = single_panel({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  kernels::KernelOptions bad;
  bad.far_field_ratio = 0.0;
  EXPECT_THROW((void)kernels::panel_potential(ps, 0, Eigen::Vector3d(0, 0, 1), bad), std::invalid_argument);
  bad = kernels::KernelOptions{};
  bad.core_radius = -1.0;
  EXPECT_THROW((void)kernels::doublet_velocity(ps, 0, Eigen::Vector3d(0, 0, 1), bad), std::invalid_argument);
  EXPECT_THROW((void)kernels::panel_potential(ps, 3, Eigen::Vector3d(0, 0, 1), kernels::KernelOptions{}),
               std::out_of_range);
}

}  // namespace
}  // namespace upanel
