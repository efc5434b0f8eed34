// Unit tests of the geometry module: airfoils, wings, bodies of revolution and mesh checks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "solver/geometry/airfoil.hpp"
#include "solver/geometry/mesh.hpp"
#include "solver/geometry/revolution.hpp"
#include "solver/geometry/wing.hpp"

namespace upanel {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Coordinates that are computed by the same few float operations along two paths (exact
/// copies, mirrored values, closed-form positions) agree to round-off of O(1) numbers.
constexpr double kRoundOff = 1e-12;

/// Test airfoil files are written with 6 decimals: rows agree to half a unit in the last place,
/// plus round-off of the normalisation (scaled file: /2).
constexpr double kFilePrecision = 1e-6;

const std::string kAirfoilDir = std::string(UPANEL_SOURCE_DIR) + "/tests/data/airfoils/";

/// "what: expected E, actual A, error |A-E|, tolerance T" on failure.
::testing::AssertionResult close(const std::string& what, double expected, double actual, double tolerance) {
  const double error = std::abs(actual - expected);
  if (error <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s.precision(12);
  s << what << ": expected " << expected << ", actual " << actual << ", error " << error << ", tolerance " << tolerance;
  return ::testing::AssertionFailure() << s.str();
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += "\n  " + l;
  return s;
}

/// Message of the InputError thrown by f ("" and a test failure if none is thrown).
template <class F>
std::string input_error_message(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return "";
}

Eigen::Vector3d vertex(const geometry::PanelMesh& m, int v) { return m.vertices.row(v).transpose(); }

/// Right-hand normal of the header convention (not normalised; |n| = 2 area).
Eigen::Vector3d face_normal(const geometry::PanelMesh& m, int f) {
  if (m.is_triangle(f)) {
    return (vertex(m, m.faces(f, 1)) - vertex(m, m.faces(f, 0)))
        .cross(vertex(m, m.faces(f, 2)) - vertex(m, m.faces(f, 0)));
  }
  return (vertex(m, m.faces(f, 2)) - vertex(m, m.faces(f, 0)))
      .cross(vertex(m, m.faces(f, 3)) - vertex(m, m.faces(f, 1)));
}

Eigen::Vector3d face_centroid(const geometry::PanelMesh& m, int f) {
  const int n = m.is_triangle(f) ? 3 : 4;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) c += vertex(m, m.faces(f, k));
  return c / n;
}

bool face_has_vertex(const geometry::PanelMesh& m, int f, int v) {
  const int n = m.is_triangle(f) ? 3 : 4;
  for (int k = 0; k < n; ++k)
    if (m.faces(f, k) == v) return true;
  return false;
}

void reverse_face(geometry::PanelMesh& m, int f) {
  const int n = m.is_triangle(f) ? 3 : 4;
  std::vector<int> c;
  for (int k = 0; k < n; ++k) c.push_back(m.faces(f, k));
  std::reverse(c.begin(), c.end());
  for (int k = 0; k < n; ++k) m.faces(f, k) = c[static_cast<std::size_t>(k)];
}

void remove_face(geometry::PanelMesh& m, int f) {
  const int n = m.num_faces();
  Eigen::MatrixX4i faces(n - 1, 4);
  faces.topRows(f) = m.faces.topRows(f);
  faces.bottomRows(n - 1 - f) = m.faces.bottomRows(n - 1 - f);
  m.faces = faces;
  Eigen::VectorXi comp(n - 1), strip(n - 1);
  comp << m.component.head(f), m.component.tail(n - 1 - f);
  strip << m.strip.head(f), m.strip.tail(n - 1 - f);
  m.component = comp;
  m.strip = strip;
}

/// Unit cube [0,1]^3, six outward quads.
geometry::PanelMesh unit_cube() {
  geometry::PanelMesh m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.vertices.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.faces.resize(6, 4);
  m.faces << 0, 2, 3, 1,  // z = 0, normal -z
      4, 5, 7, 6,         // z = 1, +z
      0, 1, 5, 4,         // y = 0, -y
      2, 6, 7, 3,         // y = 1, +y
      0, 4, 6, 2,         // x = 0, -x
      1, 3, 7, 5;         // x = 1, +x
  m.component = Eigen::VectorXi::Zero(6);
  m.component_names = {"cube"};
  m.strip = Eigen::VectorXi::Constant(6, -1);
  return m;
}

bool any_contains(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

/// Shoelace area of a closed (x, z) contour [chord^2].
double contour_area(const Eigen::MatrixX2d& p) {
  double a2 = 0.0;
  for (Eigen::Index i = 0; i + 1 < p.rows(); ++i) a2 += p(i, 0) * p(i + 1, 1) - p(i + 1, 0) * p(i, 1);
  return 0.5 * a2;
}

// ============================================================================================
// Airfoils

TEST(Airfoil, SpacingFractions) {
  const Eigen::VectorXd u = geometry::spacing_fractions(4, geometry::Spacing::Uniform);
  const Eigen::VectorXd c = geometry::spacing_fractions(4, geometry::Spacing::Cosine);
  ASSERT_EQ(u.size(), 5);
  ASSERT_EQ(c.size(), 5);
  for (int i = 0; i <= 4; ++i) {
    EXPECT_TRUE(close("uniform fraction " + std::to_string(i), i / 4.0, u(i), kRoundOff));
    EXPECT_TRUE(close("cosine fraction " + std::to_string(i), 0.5 * (1.0 - std::cos(kPi * i / 4)), c(i), kRoundOff));
  }
  EXPECT_EQ(c(0), 0.0);
  EXPECT_EQ(c(4), 1.0);
  EXPECT_THROW((void)geometry::spacing_fractions(0, geometry::Spacing::Uniform), InputError);
}

TEST(Airfoil, Naca0012MaxThickness) {
  const int n = 200;
  const geometry::Airfoil a = geometry::naca_airfoil("0012", n);
  ASSERT_EQ(a.points.rows(), 2 * n + 1);
  // Upper row n-i and lower row n+i share the chordwise parameter; uncambered, so the same x.
  double t_max = 0.0;
  double x_at_max = 0.0;
  for (int i = 0; i <= n; ++i) {
    ASSERT_EQ(a.points(n - i, 0), a.points(n + i, 0));
    const double t = a.points(n - i, 1) - a.points(n + i, 1);
    if (t > t_max) {
      t_max = t;
      x_at_max = a.points(n - i, 0);
    }
  }
  // The closed-TE coefficient (-0.1036 vs -0.1015) thins x = 0.3 by 2e-5 chord; sampling the
  // flat maximum on a 200-point cosine grid costs < 1e-5.
  constexpr double kThicknessTolerance = 1e-4;
  // The maximum is flat: anywhere within 1 % chord of x = 0.30 is the maximum to 1e-5.
  constexpr double kLocationTolerance = 0.01;
  EXPECT_TRUE(close("NACA 0012 max thickness", 0.12, t_max, kThicknessTolerance));
  EXPECT_TRUE(close("NACA 0012 max thickness location", 0.30, x_at_max, kLocationTolerance));
}

/// Camber line recovered exactly from a generated section: the mean of upper and lower points of
/// the same parameter is (x, z_c(x)).
void camber_line(const geometry::Airfoil& a, std::vector<double>& x, std::vector<double>& zc) {
  const Eigen::Index n = (a.points.rows() - 1) / 2;
  for (Eigen::Index i = 0; i <= n; ++i) {
    x.push_back(0.5 * (a.points(n - i, 0) + a.points(n + i, 0)));
    zc.push_back(0.5 * (a.points(n - i, 1) + a.points(n + i, 1)));
  }
}

TEST(Airfoil, Naca2412Camber) {
  std::vector<double> x, zc;
  camber_line(geometry::naca_airfoil("2412", 200), x, zc);
  const auto it = std::max_element(zc.begin(), zc.end());
  const double x_max = x[static_cast<std::size_t>(it - zc.begin())];
  // The camber maximum is quadratic: sampling on a ~0.004-chord grid near x = 0.4 misses the
  // value by < 1e-5 and the location by one grid step.
  constexpr double kCamberTolerance = 1e-5;
  constexpr double kLocationTolerance = 0.005;
  EXPECT_TRUE(close("NACA 2412 max camber", 0.02, *it, kCamberTolerance));
  EXPECT_TRUE(close("NACA 2412 max camber location", 0.4, x_max, kLocationTolerance));
}

TEST(Airfoil, Naca23012Camber) {
  std::vector<double> x, zc;
  camber_line(geometry::naca_airfoil("23012", 200), x, zc);
  const auto it = std::max_element(zc.begin(), zc.end());
  const double x_max = x[static_cast<std::size_t>(it - zc.begin())];
  // Abbott & von Doenhoff: m = 0.2025, k1 = 15.957; dz_c/dx = 0 at x = m (1 - sqrt(m/3)).
  const double m = 0.2025;
  const double k1 = 15.957;
  const double xs = m * (1.0 - std::sqrt(m / 3.0));
  const double zs = k1 / 6.0 * (xs * xs * xs - 3.0 * m * xs * xs + m * m * (3.0 - m) * xs);
  constexpr double kLocationTolerance = 0.005;  // one grid step of the 200-point cosine grid
  constexpr double kCamberTolerance = 1e-5;     // quadratic maximum sampled on that grid
  EXPECT_TRUE(close("NACA 23012 max camber location", 0.15, x_max, kLocationTolerance));
  EXPECT_TRUE(close("NACA 23012 max camber", zs, *it, kCamberTolerance));
}

TEST(Airfoil, ReflexedFiveDigitTurnsUpAtTrailingEdge) {
  // A reflexed camber line ends with positive slope (z_c < 0 just ahead of the TE); the
  // standard 250 line of the same series keeps descending to the TE.
  std::vector<double> x, zs, zr;
  camber_line(geometry::naca_airfoil("25012", 100), x, zs);
  x.clear();
  camber_line(geometry::naca_airfoil("25112", 100), x, zr);
  const std::size_t near_te = x.size() - 3;
  EXPECT_GT(zs[near_te], 0.0) << "25012 camber at x = " << x[near_te];
  EXPECT_LT(zr[near_te], 0.0) << "25112 camber at x = " << x[near_te];
  EXPECT_TRUE(geometry::is_naca_designation("23112"));
  EXPECT_FALSE(geometry::is_naca_designation("21112"));  // no reflexed 211 series
}

TEST(Airfoil, ClosedTrailingEdgeAndOrder) {
  for (const std::string d : {"0012", "2412", "4415", "23012", "23112", "0006"}) {
    const geometry::Airfoil a = geometry::naca_airfoil(d, 50);
    SCOPED_TRACE(d);
    ASSERT_EQ(a.points.rows(), 101);
    EXPECT_EQ(a.points(0, 0), 1.0);
    EXPECT_EQ(a.points(0, 1), 0.0);
    EXPECT_EQ(a.points(100, 0), 1.0);
    EXPECT_EQ(a.points(100, 1), 0.0);
    EXPECT_EQ(a.points(50, 0), 0.0);
    EXPECT_EQ(a.points(50, 1), 0.0);
    EXPECT_GT(a.points(25, 1), a.points(75, 1)) << "upper surface first";
    EXPECT_GT(contour_area(a.points), 0.0) << "TE -> upper -> LE -> lower is counter-clockwise in (x, z)";
  }
}

TEST(Airfoil, Designations) {
  for (const std::string d : {"0012", "naca0012", "NACA 0012", "Naca 2412", "NACA-23012", "  nAcA23012 ", "25112"})
    EXPECT_TRUE(geometry::is_naca_designation(d)) << d;
  for (const std::string d :
       {"", "12", "001", "0000", "2012", "00012", "26012", "23212", "0012.dat", "naca", "NACA 00x2"})
    EXPECT_FALSE(geometry::is_naca_designation(d)) << d;
  EXPECT_EQ(geometry::naca_airfoil("naca 2412").name, "NACA 2412");
  const std::string msg = input_error_message([] { (void)geometry::naca_airfoil("9x12"); });
  EXPECT_NE(msg.find("9x12"), std::string::npos) << msg;
}

TEST(Airfoil, LoadAirfoilAcceptsDesignationsAndFiles) {
  const geometry::Airfoil ref = geometry::naca_airfoil("23012");
  for (const std::string d : {"23012", "naca23012", "NACA 23012"}) {
    const geometry::Airfoil a = geometry::load_airfoil(d);
    ASSERT_EQ(a.points.rows(), ref.points.rows()) << d;
    EXPECT_EQ((a.points - ref.points).cwiseAbs().maxCoeff(), 0.0) << d;
  }
  const geometry::Airfoil f = geometry::load_airfoil(kAirfoilDir + "naca2412_selig.dat");
  EXPECT_EQ(f.points.rows(), 71);
  const std::string missing = kAirfoilDir + "no_such_airfoil.dat";
  const std::string msg = input_error_message([&] { (void)geometry::load_airfoil(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
}

TEST(Airfoil, SeligAndLednicerGiveTheSameSection) {
  const geometry::Airfoil selig = geometry::read_airfoil_file(kAirfoilDir + "naca2412_selig.dat");
  const geometry::Airfoil lednicer = geometry::read_airfoil_file(kAirfoilDir + "naca2412_lednicer.dat");
  const geometry::Airfoil scaled = geometry::read_airfoil_file(kAirfoilDir + "naca2412_scaled.dat");
  const geometry::Airfoil generated = geometry::naca_airfoil("2412", 35);
  EXPECT_NE(selig.name.find("NACA 2412"), std::string::npos) << selig.name;
  ASSERT_EQ(selig.points.rows(), generated.points.rows());
  ASSERT_EQ(lednicer.points.rows(), generated.points.rows());
  ASSERT_EQ(scaled.points.rows(), generated.points.rows());
  for (Eigen::Index i = 0; i < selig.points.rows(); ++i) {
    for (int c = 0; c < 2; ++c) {
      const std::string at = "row " + std::to_string(i) + (c ? " z" : " x");
      EXPECT_TRUE(close("Lednicer vs Selig " + at, selig.points(i, c), lednicer.points(i, c), kRoundOff));
      EXPECT_TRUE(close("Selig file vs generator " + at, generated.points(i, c), selig.points(i, c), kFilePrecision));
      EXPECT_TRUE(close("normalised chord-2 file " + at, selig.points(i, c), scaled.points(i, c), kFilePrecision));
    }
  }
}

TEST(Airfoil, BluntTrailingEdgeIsClosedAtTheMidpoint) {
  const geometry::Airfoil a = geometry::read_airfoil_file(kAirfoilDir + "naca0012_blunt_te.dat");
  const Eigen::Index last = a.points.rows() - 1;
  EXPECT_EQ(a.points(0, 0), a.points(last, 0));
  EXPECT_EQ(a.points(0, 1), a.points(last, 1));
  EXPECT_TRUE(close("closed TE x", 1.0, a.points(0, 0), kRoundOff));
  EXPECT_TRUE(close("closed TE z (midpoint of +-0.00126)", 0.0, a.points(0, 1), kRoundOff));
  // The points next to the TE keep their (open-TE) thickness.
  EXPECT_GT(a.points(1, 1), 0.0);
  EXPECT_LT(a.points(last - 1, 1), 0.0);
}

struct MalformedCase {
  const char* file;
  int line;            // expected line in the message, 0 = any
  const char* phrase;  // expected part of the message
};

TEST(Airfoil, MalformedFilesNameFileLineAndProblem) {
  const std::vector<MalformedCase> cases = {
      {"bad_non_numeric.dat", 5, "'abc' is not a number"},
      {"bad_non_finite.dat", 8, "non-finite value 'nan'"},
      {"bad_columns.dat", 4, "got 3 values"},
      {"bad_too_few.dat", 7, "only 6 coordinate rows, expected at least 10"},
      {"bad_one_surface.dat", 37, "expected both at the trailing edge"},
      {"bad_crossing.dat", 0, "crosses itself"},
      {"bad_lednicer_count.dat", 2, "announces 37 upper + 36 lower points, found 72"},
  };
  for (const MalformedCase& c : cases) {
    const std::string path = kAirfoilDir + c.file;
    const std::string msg = input_error_message([&] { (void)geometry::read_airfoil_file(path); });
    const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ":" : path + ":";
    EXPECT_NE(msg.find(where), std::string::npos) << "expected '" << where << "' in: " << msg;
    EXPECT_NE(msg.find(c.phrase), std::string::npos) << "expected '" << c.phrase << "' in: " << msg;
  }
}

TEST(Airfoil, ResampleKeepsLayoutAndShape) {
  const int n = 16;
  const geometry::Airfoil r =
      geometry::resample_airfoil(geometry::naca_airfoil("0012", 200), n, geometry::Spacing::Cosine);
  ASSERT_EQ(r.points.rows(), 2 * n + 1);
  EXPECT_EQ(r.points(0, 0), 1.0);
  EXPECT_EQ(r.points(2 * n, 0), 1.0);
  EXPECT_TRUE(close("LE x", 0.0, r.points(n, 0), kRoundOff));
  EXPECT_TRUE(close("LE z", 0.0, r.points(n, 1), kRoundOff));
  // Symmetric section: z_upper(x) = -z_lower(x) = y_t(x), known in closed form. Spline
  // interpolation of the 200-point contour is accurate to ~1e-7 chord (fourth order in a
  // spacing of < 0.016 chord, worse only at the nose where the samples are densest).
  constexpr double kInterpolationTolerance = 1e-6;
  const Eigen::VectorXd f = geometry::spacing_fractions(n, geometry::Spacing::Cosine);
  for (int i = 1; i < n; ++i) {
    const double x = f(i);
    const double yt =
        0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
    EXPECT_TRUE(close("upper x " + std::to_string(i), x, r.points(n - i, 0), kRoundOff));
    EXPECT_TRUE(close("upper z " + std::to_string(i), yt, r.points(n - i, 1), kInterpolationTolerance));
    EXPECT_TRUE(close("lower z " + std::to_string(i), -yt, r.points(n + i, 1), kInterpolationTolerance));
  }
  const geometry::Airfoil u = geometry::resample_airfoil(
      geometry::read_airfoil_file(kAirfoilDir + "naca2412_selig.dat"), 10, geometry::Spacing::Uniform);
  EXPECT_TRUE(close("uniform upper x at 0.5", 0.5, u.points(5, 0), 1e-3));  // LE of 2412 sits at x ~ -1e-4
}

TEST(Airfoil, SectionAreaOfNaca0012) {
  // Closed-TE NACA 0012 area: 2 * 5 t * int_0^1 (thickness polynomial) dx.
  const double exact = 1.2 * (0.2969 * 2.0 / 3.0 - 0.1260 / 2.0 - 0.3516 / 3.0 + 0.2843 / 4.0 - 0.1036 / 5.0);
  EXPECT_TRUE(close("analytic area", 0.0817060, exact, 1e-6));
  const geometry::Airfoil dense = geometry::naca_airfoil("0012", 400);
  // The inscribed 800-gon misses O(h^2) slivers: ~1e-6 of the area on this cosine grid.
  constexpr double kDenseAreaTolerance = 1e-6;
  EXPECT_TRUE(close("400-point polygon area", exact, contour_area(dense.points), kDenseAreaTolerance));
}

// ============================================================================================
// Wings

geometry::WingSpec rectangular_wing(int chordwise, int spanwise) {
  geometry::WingSpec w;
  w.name = "rect";
  geometry::WingStation root;
  root.y = 0.0;
  root.chord = 1.0;
  root.airfoil = "0012";
  geometry::WingStation tip = root;
  tip.y = 2.0;
  w.stations = {root, tip};
  w.mirror = true;
  w.chordwise_panels = chordwise;
  w.spanwise_panels = spanwise;
  w.spanwise_spacing = geometry::Spacing::Uniform;
  return w;
}

TEST(Wing, RectangularNaca0012) {
  const int nc = 12;
  const int ns = 10;
  const geometry::PanelMesh m = geometry::make_wing(rectangular_wing(nc, ns));
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  ASSERT_EQ(m.num_faces(), ns * 2 * nc + 2 * nc);
  ASSERT_EQ(m.component_names.size(), 1u);
  EXPECT_EQ(m.component_names[0], "rect");
  EXPECT_EQ(m.component.size(), m.num_faces());
  EXPECT_EQ(m.strip.size(), m.num_faces());

  // An untwisted constant section is a prism: volume = section polygon area * span exactly.
  const geometry::Airfoil section =
      geometry::resample_airfoil(geometry::naca_airfoil("0012", 200), nc, geometry::Spacing::Cosine);
  const double area = contour_area(section.points);
  const double span = 4.0;
  constexpr double kPrismVolumeTolerance = 1e-12;  // relative; round-off of the divergence sum
  EXPECT_TRUE(close("prism volume / (area span)", 1.0, rep.volume / (area * span), kPrismVolumeTolerance));
  // The 24-gon of the cosine-resampled section is inscribed: it misses O(h^2) slivers, mostly
  // at the nose, 1.1 % of the 0.081706 area at 12 panels per side.
  constexpr double kCoarseSectionTolerance = 0.015;
  EXPECT_LT(area, 0.0817060) << "an inscribed polygon holds less area than the section";
  EXPECT_TRUE(close("section area relative to analytic 0.081706", 1.0, area / 0.0817060, kCoarseSectionTolerance));

  // Span and the symmetry-plane edge (even count).
  EXPECT_TRUE(close("min y", -2.0, m.vertices.col(1).minCoeff(), kRoundOff));
  EXPECT_TRUE(close("max y", 2.0, m.vertices.col(1).maxCoeff(), kRoundOff));
  EXPECT_TRUE((m.vertices.col(1).array() == 0.0).any()) << "an even strip count must put an edge at y = 0";

  // Trailing edge segments: one per strip, left to right, panels touching both ends.
  ASSERT_EQ(static_cast<int>(m.trailing_edges.size()), ns);
  for (int s = 0; s < ns; ++s) {
    const geometry::TrailingEdgeSegment& te = m.trailing_edges[static_cast<std::size_t>(s)];
    SCOPED_TRACE("segment " + std::to_string(s));
    EXPECT_TRUE(face_has_vertex(m, te.upper_panel, te.v0) && face_has_vertex(m, te.upper_panel, te.v1));
    EXPECT_TRUE(face_has_vertex(m, te.lower_panel, te.v0) && face_has_vertex(m, te.lower_panel, te.v1));
    EXPECT_LT(vertex(m, te.v0).y(), vertex(m, te.v1).y());
    if (s > 0) {
      EXPECT_EQ(te.v0, m.trailing_edges[static_cast<std::size_t>(s) - 1].v1);
    }
    EXPECT_TRUE(close("TE x", 1.0, vertex(m, te.v0).x(), kRoundOff));
    EXPECT_TRUE(close("TE z", 0.0, vertex(m, te.v0).z(), kRoundOff));
    EXPECT_GT(face_normal(m, te.upper_panel).z(), 0.0);
    EXPECT_LT(face_normal(m, te.lower_panel).z(), 0.0);
    EXPECT_EQ(m.strip(te.upper_panel), s);
    EXPECT_EQ(m.strip(te.lower_panel), s);
    // Documented layout: strip s holds faces s*2nc .. s*2nc+2nc-1, upper TE first, lower TE last.
    EXPECT_EQ(te.upper_panel, s * 2 * nc);
    EXPECT_EQ(te.lower_panel, s * 2 * nc + 2 * nc - 1);
  }
  // Strips: 2nc surface panels each; caps are strip -1.
  for (int s = 0; s < ns; ++s) EXPECT_EQ((m.strip.array() == s).count(), 2 * nc) << "strip " << s;
  EXPECT_EQ((m.strip.array() == -1).count(), 2 * nc);
  // Every upper-surface panel faces up, every lower one down, caps face sideways outward.
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d n = face_normal(m, f);
    if (m.strip(f) >= 0) {
      const int k = f % (2 * nc);
      if (k < nc) {
        EXPECT_GT(n.z(), 0.0) << "upper panel " << f;
      } else {
        EXPECT_LT(n.z(), 0.0) << "lower panel " << f;
      }
    } else {
      EXPECT_GT(n.y() * face_centroid(m, f).y(), 0.0) << "cap panel " << f;
    }
  }
}

TEST(Wing, CosineMirroredSpacingIsSymmetric) {
  geometry::WingSpec w = rectangular_wing(6, 12);
  w.spanwise_spacing = geometry::Spacing::Cosine;
  const geometry::PanelMesh m = geometry::make_wing(w);
  ASSERT_TRUE(geometry::check_mesh(m).ok());
  std::vector<double> ys;
  for (const geometry::TrailingEdgeSegment& te : m.trailing_edges) ys.push_back(vertex(m, te.v0).y());
  ys.push_back(vertex(m, m.trailing_edges.back().v1).y());
  for (std::size_t j = 0; j < ys.size(); ++j) {
    EXPECT_EQ(ys[j], -ys[ys.size() - 1 - j]) << "edge " << j;
    EXPECT_TRUE(close("full-span cosine edge " + std::to_string(j), -2.0 * std::cos(kPi * static_cast<double>(j) / 12),
                      ys[j], kRoundOff));
  }
  EXPECT_EQ(ys[6], 0.0);
}

TEST(Wing, TaperedSweptTwistedDihedral) {
  geometry::WingSpec w;
  w.name = "tapered";
  geometry::WingStation root;
  root.y = 0.0;
  root.chord = 1.2;
  root.twist_deg = 2.0;
  root.airfoil = "2412";
  geometry::WingStation tip;
  tip.y = 3.0;
  tip.chord = 0.5;
  tip.twist_deg = 6.0;
  tip.x_le = 1.0;
  tip.z_le = 0.3;
  tip.airfoil = "0012";
  w.stations = {root, tip};
  w.chordwise_panels = 10;
  w.spanwise_panels = 8;
  w.spanwise_spacing = geometry::Spacing::Cosine;
  const geometry::PanelMesh m = geometry::make_wing(w);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_GT(rep.volume, 0.0);
  ASSERT_EQ(m.trailing_edges.size(), 8u);

  // Right tip section: its TE vertex is v1 of the last segment, its LE is nc further on.
  const int nc = 10;
  const int te = m.trailing_edges.back().v1;
  const int le = te + nc;
  const double th = 6.0 * kPi / 180.0;
  const double c = 0.5;
  const double x_qc = 1.0 + 0.25 * c;
  // Nose-up rotation about the quarter chord: the LE rises, the TE drops.
  EXPECT_TRUE(close("tip LE x", x_qc - 0.25 * c * std::cos(th), vertex(m, le).x(), kRoundOff));
  EXPECT_TRUE(close("tip LE z", 0.3 + 0.25 * c * std::sin(th), vertex(m, le).z(), kRoundOff));
  EXPECT_TRUE(close("tip TE x", x_qc + 0.75 * c * std::cos(th), vertex(m, te).x(), kRoundOff));
  EXPECT_TRUE(close("tip TE z", 0.3 - 0.75 * c * std::sin(th), vertex(m, te).z(), kRoundOff));
  EXPECT_GT(vertex(m, le).z(), vertex(m, te).z()) << "positive twist is nose up";
  // Mirror image at the left tip.
  const int te_left = m.trailing_edges.front().v0;
  EXPECT_EQ(vertex(m, te_left).x(), vertex(m, te).x());
  EXPECT_EQ(vertex(m, te_left).z(), vertex(m, te).z());
  EXPECT_EQ(vertex(m, te_left).y(), -vertex(m, te).y());
  // Root (y = 0 edge of the even count): 2412 section at chord 1.2, twist 2 deg.
  const int te_root = m.trailing_edges[4].v0;
  EXPECT_EQ(vertex(m, te_root).y(), 0.0);
  const double th0 = 2.0 * kPi / 180.0;
  EXPECT_TRUE(close("root TE z", -0.75 * 1.2 * std::sin(th0), vertex(m, te_root).z(), kRoundOff));
}

TEST(Wing, SectionsBlendLinearly) {
  geometry::WingSpec w;
  geometry::WingStation a;
  a.y = 0.0;
  a.airfoil = "0012";
  geometry::WingStation b = a;
  b.y = 1.0;
  b.airfoil = "4412";
  w.stations = {a, b};
  w.mirror = false;
  w.chordwise_panels = 8;
  w.spanwise_panels = 2;
  w.spanwise_spacing = geometry::Spacing::Uniform;
  const geometry::PanelMesh m = geometry::make_wing(w);
  ASSERT_TRUE(geometry::check_mesh(m).ok());
  const int per = 16;
  for (int k = 0; k < per; ++k) {
    const Eigen::Vector3d mid = vertex(m, per + k);
    const Eigen::Vector3d avg = 0.5 * (vertex(m, k) + vertex(m, 2 * per + k));
    EXPECT_TRUE(close("blended x " + std::to_string(k), avg.x(), mid.x(), kRoundOff));
    EXPECT_TRUE(close("blended z " + std::to_string(k), avg.z(), mid.z(), kRoundOff));
  }
}

TEST(Wing, EllipticPlanformConvergesAndIsClosed) {
  const double c_root = 1.0;
  const double half_span = 3.0;
  const double exact = kPi * (2.0 * half_span) * c_root / 4.0;
  std::vector<double> errors;
  for (int ns : {8, 16, 32}) {
    geometry::WingSpec w;
    w.name = "ellipse";
    geometry::WingStation root;
    root.chord = c_root;
    geometry::WingStation tip;
    tip.y = half_span;
    tip.chord = 0.0;
    w.stations = {root, tip};
    w.planform = geometry::Planform::Elliptic;
    w.chordwise_panels = 8;
    w.spanwise_panels = ns;
    w.spanwise_spacing = geometry::Spacing::Cosine;
    const geometry::PanelMesh m = geometry::make_wing(w);
    const geometry::MeshCheckReport rep = geometry::check_mesh(m);
    ASSERT_TRUE(rep.ok()) << "ns = " << ns << join(rep.problems);
    EXPECT_EQ((m.strip.array() < 0).count(), 0) << "pointed tips need no caps";
    ASSERT_EQ(static_cast<int>(m.trailing_edges.size()), ns);
    // Tip strips are triangles meeting at the tip point, the others quads.
    const int per = 16;
    for (int k = 0; k < per; ++k) {
      EXPECT_TRUE(m.is_triangle(k)) << "left tip strip panel " << k;
      EXPECT_TRUE(m.is_triangle((ns - 1) * per + k)) << "right tip strip panel";
      EXPECT_FALSE(m.is_triangle(per + k));
    }
    // Planform from the LE and TE vertices of every edge (untwisted, LE at the section x min).
    double area = 0.0;
    for (const geometry::TrailingEdgeSegment& te : m.trailing_edges) {
      auto chord_at = [&](int v_te) {
        const Eigen::Vector3d p = vertex(m, v_te);
        // The LE is nc vertices after the TE in a full section; a tip point is its own LE.
        const bool point = std::abs(std::abs(p.y()) - half_span) < kRoundOff;
        const Eigen::Vector3d le = point ? p : vertex(m, v_te + 8);
        if (!point) {
          EXPECT_TRUE(close("quarter chord x", 0.25 * c_root, le.x() + 0.25 * (p.x() - le.x()), kRoundOff));
        }
        return p.x() - le.x();
      };
      area += 0.5 * (chord_at(te.v0) + chord_at(te.v1)) * (vertex(m, te.v1).y() - vertex(m, te.v0).y());
    }
    errors.push_back(std::abs(area - exact));
  }
  // Cosine edges are equal-angle points on the ellipse: the inscribed planform polygon errs by
  // O(1/N^2), so each doubling cuts the error about fourfold (>= 3 allows for the tips).
  constexpr double kMinErrorRatio = 3.0;
  EXPECT_GT(errors[0] / errors[1], kMinErrorRatio) << errors[0] << " " << errors[1];
  EXPECT_GT(errors[1] / errors[2], kMinErrorRatio) << errors[1] << " " << errors[2];
  // 32 cosine strips: (pi/32)^2/6 ~ 0.16 % of the area.
  constexpr double kFinePlanformTolerance = 0.003;
  EXPECT_TRUE(close("planform area / (pi b c_root / 4)", 1.0, 1.0 - errors[2] / exact, kFinePlanformTolerance));
}

TEST(Wing, NonMirroredBlade) {
  geometry::WingSpec w;
  w.name = "blade";
  geometry::WingStation root;
  root.y = 0.2;
  root.chord = 0.1;
  root.twist_deg = 12.0;
  root.airfoil = "0012";
  geometry::WingStation tip;
  tip.y = 1.0;
  tip.chord = 0.05;
  tip.twist_deg = 2.0;
  tip.airfoil = "0012";
  w.stations = {root, tip};
  w.mirror = false;
  w.chordwise_panels = 8;
  w.spanwise_panels = 10;
  w.spanwise_spacing = geometry::Spacing::Cosine;
  const geometry::PanelMesh m = geometry::make_wing(w);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_TRUE(close("root y", 0.2, m.vertices.col(1).minCoeff(), kRoundOff));
  EXPECT_TRUE(close("tip y", 1.0, m.vertices.col(1).maxCoeff(), kRoundOff));
  ASSERT_EQ(m.trailing_edges.size(), 10u);
  EXPECT_EQ((m.strip.array() == -1).count(), 2 * 8) << "root and tip caps";
  std::vector<double> widths;
  for (const geometry::TrailingEdgeSegment& te : m.trailing_edges)
    widths.push_back(vertex(m, te.v1).y() - vertex(m, te.v0).y());
  EXPECT_LT(widths.front(), widths[5]) << "cosine spacing clusters at the root";
  EXPECT_LT(widths.back(), widths[4]) << "and at the tip";
  EXPECT_TRUE(close("root/tip strip symmetry", widths.front(), widths.back(), kRoundOff));
}

TEST(Wing, PointedTipFromStations) {
  geometry::WingSpec w;
  geometry::WingStation root;
  root.chord = 1.0;
  geometry::WingStation tip;
  tip.y = 2.0;
  tip.chord = 0.0;
  tip.x_le = 0.5;
  w.stations = {root, tip};
  w.mirror = false;
  w.chordwise_panels = 6;
  w.spanwise_panels = 5;
  const geometry::PanelMesh m = geometry::make_wing(w);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_EQ((m.strip.array() == -1).count(), 6) << "root cap only";
  for (int k = 0; k < 12; ++k) EXPECT_TRUE(m.is_triangle(4 * 12 + k));
  const geometry::TrailingEdgeSegment& last = m.trailing_edges.back();
  EXPECT_TRUE(close("tip point x (quarter chord of a zero chord = x_le)", 0.5, vertex(m, last.v1).x(), kRoundOff));
}

TEST(Wing, AirfoilFromFile) {
  geometry::WingSpec w = rectangular_wing(10, 4);
  w.stations[0].airfoil = kAirfoilDir + "naca2412_lednicer.dat";
  w.stations[1].airfoil = kAirfoilDir + "naca2412_selig.dat";
  const geometry::PanelMesh m = geometry::make_wing(w);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  EXPECT_TRUE(rep.ok()) << join(rep.problems);
}

TEST(Wing, BadSpecsNameTheField) {
  {
    geometry::WingSpec w = rectangular_wing(8, 4);
    w.stations[0].y = 0.5;
    w.stations[1].y = 0.4;
    const std::string msg = input_error_message([&] { (void)geometry::make_wing(w); });
    EXPECT_NE(msg.find("stations[0].y"), std::string::npos) << msg;  // mirror needs y = 0
    EXPECT_NE(msg.find("stations[1].y"), std::string::npos) << msg;  // not increasing
  }
  {
    geometry::WingSpec w = rectangular_wing(1, 4);
    w.stations[0].chord = -1.0;
    const std::string msg = input_error_message([&] { (void)geometry::make_wing(w); });
    EXPECT_NE(msg.find("chordwise_panels"), std::string::npos) << msg;
    EXPECT_NE(msg.find("stations[0].chord: wing 'rect': got -1"), std::string::npos) << msg;
  }
  {
    geometry::WingSpec w = rectangular_wing(8, 4);
    w.stations[1].airfoil = kAirfoilDir + "bad_non_numeric.dat";
    const std::string msg = input_error_message([&] { (void)geometry::make_wing(w); });
    EXPECT_NE(msg.find("bad_non_numeric.dat:5:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("stations[1].airfoil"), std::string::npos) << msg;
  }
}

// ============================================================================================
// Bodies of revolution

TEST(Revolution, SphereConvergesSecondOrder) {
  const double r = 1.5;
  const double v_exact = 4.0 / 3.0 * kPi * r * r * r;
  const double a_exact = 4.0 * kPi * r * r;
  // A dense profile keeps its own chord error (~(pi/4000)^2/8) far below the panel error.
  const Eigen::MatrixX2d profile = geometry::sphere_profile(r, 4001);
  std::vector<double> ev, ea;
  for (int n : {8, 16, 32}) {
    geometry::RevolutionSpec s;
    s.profile = profile;
    s.axial_panels = n;
    s.azimuthal_panels = 2 * n;
    const geometry::PanelMesh m = geometry::make_revolution(s);
    const geometry::MeshCheckReport rep = geometry::check_mesh(m);
    ASSERT_TRUE(rep.ok()) << join(rep.problems);
    ASSERT_EQ(m.num_faces(), n * 2 * n);
    ev.push_back(std::abs(rep.volume - v_exact) / v_exact);
    ea.push_back(std::abs(rep.area - a_exact) / a_exact);
  }
  // Inscribed flat panels err by O(h^2): the observed order over each doubling is ~2.
  constexpr double kOrder = 2.0;
  constexpr double kOrderTolerance = 0.25;  // pre-asymptotic spread at 8 panels
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(close("volume order " + std::to_string(k), kOrder, std::log2(ev[k] / ev[k + 1]), kOrderTolerance));
    EXPECT_TRUE(close("area order " + std::to_string(k), kOrder, std::log2(ea[k] / ea[k + 1]), kOrderTolerance));
  }
  // 32 x 64 panels: the 64-gon cross-sections lose 0.16 %, the cosine axial spacing doubles
  // the equatorial step (its chords lose ~0.45 %): 0.6 % in all.
  constexpr double kFineTolerance = 0.01;
  EXPECT_TRUE(close("relative volume error at 32x64", 0.0, ev[2], kFineTolerance));
  EXPECT_TRUE(close("relative area error at 32x64", 0.0, ea[2], kFineTolerance));
}

TEST(Revolution, SphereNormalsPointOutward) {
  geometry::RevolutionSpec s;
  s.profile = geometry::sphere_profile(1.0);
  const geometry::PanelMesh m = geometry::make_revolution(s);
  const Eigen::Vector3d centre(1.0, 0.0, 0.0);
  int triangles = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_GT(face_normal(m, f).dot(face_centroid(m, f) - centre), 0.0) << "panel " << f;
    triangles += m.is_triangle(f) ? 1 : 0;
  }
  EXPECT_EQ(triangles, 2 * s.azimuthal_panels) << "triangle fans at both poles only";
  EXPECT_EQ(m.vertices(0, 0), 0.0);
  EXPECT_EQ(m.vertices(m.num_vertices() - 1, 0), 2.0);
  EXPECT_TRUE(m.trailing_edges.empty());
  EXPECT_EQ((m.strip.array() == -1).count(), m.num_faces());
}

TEST(Revolution, Ellipsoid) {
  const double a = 2.0;
  const double b = 0.5;
  geometry::RevolutionSpec s;
  s.name = "ellipsoid";
  s.profile = geometry::ellipsoid_profile(a, b, 2001);
  s.axial_panels = 48;
  s.azimuthal_panels = 48;
  const geometry::PanelMesh m = geometry::make_revolution(s);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  const double exact = 4.0 / 3.0 * kPi * a * b * b;
  // 48 azimuthal panels: the inscribed polygon holds (1 - sin(2 pi/48)/(2 pi/48)) = 0.29 % less
  // area per cross-section; the axial chords take a little more.
  constexpr double kVolumeTolerance = 0.005;
  EXPECT_TRUE(close("ellipsoid volume / exact", 1.0, rep.volume / exact, kVolumeTolerance));
  EXPECT_TRUE(close("length", 2.0 * a, m.vertices.col(0).maxCoeff(), kRoundOff));
  EXPECT_LE(m.vertices.col(1).maxCoeff(), b + kRoundOff);
}

TEST(Revolution, FuselageClosedWithDocumentedShape) {
  const double length = 10.0;
  const double radius = 0.6;
  const double fn = 0.2;
  const double ft = 0.3;
  const Eigen::MatrixX2d p = geometry::fuselage_profile(length, radius, fn, ft, 2001);
  ASSERT_EQ(p.rows(), 2001);
  for (Eigen::Index i = 1; i < p.rows(); ++i) ASSERT_GT(p(i, 0), p(i - 1, 0)) << "row " << i;
  // Documented formula at a few points.
  auto r_of = [&](double x) {
    if (x < fn * length) return radius * std::sqrt(1.0 - std::pow(1.0 - x / (fn * length), 2));
    if (x <= length - ft * length) return radius;
    const double e = (x - (length - ft * length)) / (ft * length);
    return radius * (1.0 - e * e);
  };
  for (Eigen::Index i = 0; i < p.rows(); i += 50) {
    EXPECT_TRUE(close("profile r at x = " + std::to_string(p(i, 0)), r_of(p(i, 0)), p(i, 1), 1e-9));
  }
  geometry::RevolutionSpec s;
  s.name = "fuselage";
  s.profile = p;
  s.axial_panels = 60;
  s.azimuthal_panels = 48;
  const geometry::PanelMesh m = geometry::make_revolution(s);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  // Half ellipsoid nose + cylinder + parabolic tail (pi R^2 L_t 8/15).
  const double exact =
      kPi * radius * radius * (2.0 / 3.0 * fn * length + (1.0 - fn - ft) * length + 8.0 / 15.0 * ft * length);
  constexpr double kVolumeTolerance = 0.005;  // 48-gon cross-sections hold 0.29 % less area
  EXPECT_TRUE(close("fuselage volume / exact", 1.0, rep.volume / exact, kVolumeTolerance));
}

TEST(Revolution, BadProfiles) {
  geometry::RevolutionSpec s;
  s.profile.resize(4, 2);
  s.profile << 0.0, 0.1, 1.0, 0.5, 0.9, 0.5, 2.0, 0.0;
  const std::string msg = input_error_message([&] { (void)geometry::make_revolution(s); });
  EXPECT_NE(msg.find("profile[0].r"), std::string::npos) << msg;
  EXPECT_NE(msg.find("profile[2].x"), std::string::npos) << msg;
  EXPECT_THROW((void)geometry::sphere_profile(-1.0), InputError);
  EXPECT_THROW((void)geometry::fuselage_profile(10.0, 1.0, 0.6, 0.6), InputError);
  s.profile = geometry::sphere_profile(1.0);
  s.azimuthal_panels = 2;
  EXPECT_NE(input_error_message([&] { (void)geometry::make_revolution(s); }).find("azimuthal_panels"),
            std::string::npos);
}

// ============================================================================================
// Mesh checks and editing

TEST(MeshCheck, CubeIsValid) {
  const geometry::MeshCheckReport rep = geometry::check_mesh(unit_cube());
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_TRUE(close("cube volume", 1.0, rep.volume, kRoundOff));
  EXPECT_TRUE(close("cube area", 6.0, rep.area, kRoundOff));
}

geometry::PanelMesh test_sphere() {
  geometry::RevolutionSpec s;
  s.profile = geometry::sphere_profile(1.0, 101);
  s.axial_panels = 8;
  s.azimuthal_panels = 8;
  return geometry::make_revolution(s);
}

TEST(MeshCheck, DetectsOpenMesh) {
  geometry::PanelMesh m = test_sphere();
  const int removed = 20;  // an interior quad
  ASSERT_FALSE(m.is_triangle(removed));
  remove_face(m, removed);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_FALSE(rep.ok());
  int open = 0;
  for (const std::string& p : rep.problems) open += p.find("is open") != std::string::npos ? 1 : 0;
  EXPECT_EQ(open, 4) << join(rep.problems);
  EXPECT_EQ(open, static_cast<int>(rep.problems.size()))
      << "no inside-out report for an open mesh" << join(rep.problems);
}

TEST(MeshCheck, DetectsOneFlippedFace) {
  geometry::PanelMesh m = test_sphere();
  const int flipped = 30;
  reverse_face(m, flipped);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_FALSE(rep.ok());
  int bad = 0;
  for (const std::string& p : rep.problems) {
    if (p.find("inconsistently oriented") != std::string::npos) {
      ++bad;
      EXPECT_NE(p.find(std::to_string(flipped)), std::string::npos) << p;
    }
  }
  EXPECT_EQ(bad, 4) << join(rep.problems);
}

TEST(MeshCheck, DetectsInsideOutMesh) {
  geometry::PanelMesh m = test_sphere();
  for (int f = 0; f < m.num_faces(); ++f) reverse_face(m, f);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_EQ(rep.problems.size(), 1u) << join(rep.problems);
  EXPECT_NE(rep.problems[0].find("inside out"), std::string::npos) << rep.problems[0];
  EXPECT_LT(rep.volume, 0.0);
}

TEST(MeshCheck, DetectsDegeneratePanel) {
  // Cube whose top face is a fan about the midpoint m of its edge (4,5): panel (4,5,m) is a
  // zero-area sliver, yet every edge still pairs up.
  geometry::PanelMesh m = unit_cube();
  m.vertices.conservativeResize(9, 3);
  m.vertices.row(8) << 0.5, 0.0, 1.0;
  Eigen::MatrixX4i faces(9, 4);
  faces.topRows(1) = m.faces.topRows(1);
  faces.middleRows(1, 4) = m.faces.bottomRows(4);
  faces.bottomRows(4) << 4, 5, 8, -1,  // degenerate
      8, 5, 7, -1, 8, 7, 6, -1, 8, 6, 4, -1;
  m.faces = faces;
  m.component = Eigen::VectorXi::Zero(9);
  m.strip = Eigen::VectorXi::Constant(9, -1);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_EQ(rep.problems.size(), 1u) << join(rep.problems);
  EXPECT_EQ(rep.problems[0].rfind("panel 5: area 0 (degenerate", 0), 0u) << rep.problems[0];
  EXPECT_TRUE(close("volume of the fanned cube", 1.0, rep.volume, kRoundOff));
}

TEST(MeshCheck, DetectsNonManifoldEdge) {
  // Two cubes touching along one edge: that edge borders four panels.
  geometry::PanelMesh m = unit_cube();
  geometry::PanelMesh other = unit_cube();
  geometry::transform_mesh(other, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 1.0, 0.0));
  geometry::append_mesh(m, other);
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_FALSE(rep.ok());
  EXPECT_TRUE(any_contains(rep.problems, "is non-manifold: shared by 4 panels")) << join(rep.problems);
}

TEST(MeshCheck, MergesSeamDuplicatesBeforeChecking) {
  // Every face with its own four vertices, jittered well below the merge tolerance.
  const geometry::PanelMesh cube = unit_cube();
  geometry::PanelMesh soup = cube;
  soup.vertices.resize(24, 3);
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 4; ++k) {
      soup.vertices.row(4 * f + k) = cube.vertices.row(cube.faces(f, k)).array() + 1e-13 * (f + 1);
      soup.faces(f, k) = 4 * f + k;
    }
  const geometry::MeshCheckReport rep = geometry::check_mesh(soup);
  EXPECT_TRUE(rep.ok()) << join(rep.problems);
  geometry::merge_close_vertices(soup, 1e-9);
  EXPECT_EQ(soup.num_vertices(), 8);
  geometry::MeshCheckOptions exact;
  exact.merge_tolerance = 0.0;
  EXPECT_TRUE(geometry::check_mesh(soup, exact).ok()) << join(geometry::check_mesh(soup, exact).problems);
}

TEST(MeshCheck, MergeTurnsCollapsedQuadsIntoTriangles) {
  // Square pyramid whose sides are quads ending in two copies of the apex.
  geometry::PanelMesh m;
  m.vertices.resize(8, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,        // base
      0.5, 0.5, 1, 0.5, 0.5, 1, 0.5, 0.5, 1, 0.5, 0.5, 1;  // apex copies 4..7
  m.faces.resize(5, 4);
  m.faces << 0, 3, 2, 1,  // base, normal -z
      0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7;
  m.component = Eigen::VectorXi::Zero(5);
  m.component_names = {"pyramid"};
  m.strip = Eigen::VectorXi::Constant(5, -1);
  m.trailing_edges.push_back(geometry::TrailingEdgeSegment{1, 3, 7, 2});
  geometry::merge_close_vertices(m, 1e-9);
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_FALSE(m.is_triangle(0));
  for (int f = 1; f < 5; ++f) EXPECT_TRUE(m.is_triangle(f)) << "side " << f;
  EXPECT_EQ(m.trailing_edges[0].v0, 4);  // renumbered apex
  EXPECT_EQ(m.trailing_edges[0].v1, 2);
  geometry::MeshCheckOptions exact;
  exact.merge_tolerance = 0.0;
  m.trailing_edges.clear();
  const geometry::MeshCheckReport rep = geometry::check_mesh(m, exact);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_TRUE(close("pyramid volume", 1.0 / 3.0, rep.volume, kRoundOff));
}

TEST(MeshCheck, TrailingEdgeSegmentsAreChecked) {
  geometry::PanelMesh m = geometry::make_wing(rectangular_wing(6, 4));
  ASSERT_TRUE(geometry::check_mesh(m).ok());
  m.trailing_edges[2].lower_panel = 0;
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  EXPECT_TRUE(any_contains(rep.problems, "trailing edge 2: lower panel 0 does not contain vertex"))
      << join(rep.problems);
}

TEST(MeshCheck, RequireValidMeshThrowsWithSummary) {
  geometry::PanelMesh m = test_sphere();
  EXPECT_NO_THROW(geometry::require_valid_mesh(m, "body 'ball'"));
  remove_face(m, 20);
  try {
    geometry::require_valid_mesh(m, "body 'ball'");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].field, "body 'ball'");
    const std::string msg = e.what();
    EXPECT_NE(msg.find("4 problems"), std::string::npos) << msg;
    EXPECT_NE(msg.find("of panel"), std::string::npos) << msg;
  }
}

TEST(MeshEdit, AppendMeshOffsetsEverything) {
  const geometry::PanelMesh wing = geometry::make_wing(rectangular_wing(6, 4));
  geometry::PanelMesh ball = test_sphere();
  geometry::transform_mesh(ball, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 5.0));
  geometry::PanelMesh all;
  geometry::append_mesh(all, wing);
  geometry::append_mesh(all, ball);
  ASSERT_EQ(all.num_faces(), wing.num_faces() + ball.num_faces());
  ASSERT_EQ(all.num_vertices(), wing.num_vertices() + ball.num_vertices());
  ASSERT_EQ(all.component_names.size(), 2u);
  EXPECT_EQ(all.component_names[0], "rect");
  EXPECT_EQ(all.component_names[1], "body");
  EXPECT_EQ(all.component(0), 0);
  EXPECT_EQ(all.component(all.num_faces() - 1), 1);
  EXPECT_EQ(all.strip(0), 0);
  EXPECT_EQ(all.strip(all.num_faces() - 1), -1);
  ASSERT_EQ(all.trailing_edges.size(), wing.trailing_edges.size());
  EXPECT_EQ(all.faces(wing.num_faces(), 0), ball.faces(0, 0) + wing.num_vertices());
  EXPECT_EQ(all.faces(wing.num_faces(), 3), geometry::kNoVertex);
  const geometry::MeshCheckReport rep = geometry::check_mesh(all);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_TRUE(close("volumes add", geometry::check_mesh(wing).volume + geometry::check_mesh(ball).volume, rep.volume,
                    kRoundOff));
}

TEST(MeshEdit, TransformMesh) {
  geometry::PanelMesh m = unit_cube();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  geometry::transform_mesh(m, r, Eigen::Vector3d(1.0, 2.0, 3.0));
  // Vertex 1 = (1, 0, 0) -> R (1,0,0) + t = (0, 1, 0) + t.
  EXPECT_TRUE(close("x", 1.0, m.vertices(1, 0), kRoundOff));
  EXPECT_TRUE(close("y", 3.0, m.vertices(1, 1), kRoundOff));
  EXPECT_TRUE(close("z", 3.0, m.vertices(1, 2), kRoundOff));
  const geometry::MeshCheckReport rep = geometry::check_mesh(m);
  ASSERT_TRUE(rep.ok()) << join(rep.problems);
  EXPECT_TRUE(close("rotated volume", 1.0, rep.volume, kRoundOff));
}

}  // namespace
}  // namespace upanel
