// Case parser: every geometry type, reference defaults, overrides, resolved-YAML round trip and
// the text and location of every class of input error.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "common/errors.hpp"
#include "solver/body_build.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/case_file/enum_names.hpp"
#include "solver/geometry/rotor.hpp"
#include "solver/geometry/wing.hpp"
#include "solver/simulation.hpp"

namespace upanel {
namespace {

namespace fs = std::filesystem;

const std::string kFixtures = std::string(UPANEL_SOURCE_DIR) + "/tests/data/cases";
/// Derived reference values come from closed formulas of a few operations: round-off only.
constexpr double kFormulaTolerance = 1e-12;

/// Test YAML is written as raw strings starting on the line after R"( ; drop that newline so
/// line numbers in the text match the ones asserted.
std::string yaml(const char* text) {
  std::string s(text);
  if (!s.empty() && s.front() == '\n') s.erase(0, 1);
  return s;
}

case_file::CaseFile parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return case_file::parse_case(text, "case.yaml", kFixtures, overrides);
}

/// The problems parse_case throws for `text`; fails the test when it does not throw.
std::vector<InputProblem> problems_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)parse(text, overrides);
  } catch (const InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return {};
}

std::string dump(const std::vector<InputProblem>& problems) {
  std::string s;
  for (const InputProblem& p : problems) s += "  " + p.to_string() + "\n";
  return s;
}

/// Asserts that exactly one problem has `field` and a message containing `text`, and returns it.
InputProblem find_problem(const std::vector<InputProblem>& problems, const std::string& field,
                          const std::string& text) {
  int count = 0;
  InputProblem found;
  for (const InputProblem& p : problems)
    if (p.field == field && p.message.find(text) != std::string::npos) {
      ++count;
      found = p;
    }
  EXPECT_EQ(count, 1) << "field '" << field << "' with message containing '" << text << "' among:\n" << dump(problems);
  return found;
}

void expect_at(const InputProblem& p, int line, int column, const std::string& file = "case.yaml") {
  EXPECT_EQ(p.file, file) << p.to_string();
  EXPECT_EQ(p.line, line) << p.to_string();
  EXPECT_EQ(p.column, column) << p.to_string();
}

// A sphere in a stream: the smallest valid case, extended by each test.
const std::string kSphere = yaml(R"(
name: ball
freestream: [10, 0, 0]
bodies:
  - name: ball
    geometry:
      type: sphere
      radius: 1
)");

// ---- equality of two parsed cases (for the resolved-YAML round trip)

void expect_same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_TRUE(a == b) << what << ":\n" << a << "\nvs\n" << b;
}

void expect_same_reference(const solver::ReferenceValues& a, const solver::ReferenceValues& b,
                           const std::string& what) {
  EXPECT_EQ(a.area, b.area) << what;
  EXPECT_EQ(a.chord, b.chord) << what;
  EXPECT_EQ(a.span, b.span) << what;
  expect_same(a.moment_point, b.moment_point, what + ".moment_point");
  EXPECT_EQ(a.velocity, b.velocity) << what;
  EXPECT_EQ(a.velocity_mode, b.velocity_mode) << what;
  EXPECT_EQ(a.density, b.density) << what;
}

void expect_same_motion(const solver::MotionSpec& a, const solver::MotionSpec& b, const std::string& what) {
  expect_same(a.velocity, b.velocity, what + ".velocity");
  EXPECT_EQ(a.path_file, b.path_file) << what;
  ASSERT_EQ(a.path.size(), b.path.size()) << what;
  for (std::size_t k = 0; k < a.path.size(); ++k) {
    EXPECT_EQ(a.path[k].time, b.path[k].time) << what << " path " << k;
    expect_same(a.path[k].position, b.path[k].position, what + ".path.position");
    expect_same(a.path[k].attitude_deg, b.path[k].attitude_deg, what + ".path.attitude_deg");
  }
  EXPECT_EQ(a.rotation_rate_deg_s, b.rotation_rate_deg_s) << what;
  expect_same(a.rotation_axis, b.rotation_axis, what + ".rotation_axis");
  expect_same(a.rotation_point, b.rotation_point, what + ".rotation_point");
  ASSERT_EQ(a.oscillations.size(), b.oscillations.size()) << what;
  for (std::size_t k = 0; k < a.oscillations.size(); ++k) {
    const solver::Oscillation& x = a.oscillations[k];
    const solver::Oscillation& y = b.oscillations[k];
    EXPECT_EQ(x.kind, y.kind) << what << " oscillation " << k;
    expect_same(x.direction, y.direction, what + ".oscillation.direction");
    expect_same(x.point, y.point, what + ".oscillation.point");
    EXPECT_EQ(x.amplitude, y.amplitude) << what << " oscillation " << k;
    EXPECT_EQ(x.frequency_hz, y.frequency_hz) << what << " oscillation " << k;
    EXPECT_EQ(x.phase_deg, y.phase_deg) << what << " oscillation " << k;
  }
}

void expect_same_case(const case_file::CaseFile& a, const case_file::CaseFile& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  expect_same(a.input.freestream, b.input.freestream, "freestream");
  EXPECT_EQ(a.input.solver.far_field_ratio, b.input.solver.far_field_ratio);
  EXPECT_EQ(a.input.solver.steady_wake_length, b.input.solver.steady_wake_length);
  EXPECT_EQ(a.output.directory, b.output.directory);
  EXPECT_EQ(a.output.snapshot_every, b.output.snapshot_every);
  EXPECT_EQ(a.input.section_loads, b.input.section_loads);
  EXPECT_EQ(a.input.chordwise.stations, b.input.chordwise.stations);
  EXPECT_EQ(a.input.chordwise.times, b.input.chordwise.times);
  ASSERT_EQ(a.input.probes.size(), b.input.probes.size());
  for (std::size_t i = 0; i < a.input.probes.size(); ++i) {
    EXPECT_EQ(a.input.probes[i].name, b.input.probes[i].name);
    EXPECT_EQ(a.input.probes[i].body, b.input.probes[i].body);
    expect_same(a.input.probes[i].point, b.input.probes[i].point, "probe point");
  }
  EXPECT_EQ(a.input.time.unsteady, b.input.time.unsteady);
  EXPECT_EQ(a.input.time.dt, b.input.time.dt);
  EXPECT_EQ(a.input.time.steps, b.input.time.steps);
  EXPECT_EQ(a.input.time.start, b.input.time.start);
  EXPECT_EQ(a.input.time.start_rows, b.input.time.start_rows);
  EXPECT_EQ(a.input.wake.rollup, b.input.wake.rollup);
  EXPECT_EQ(a.input.wake.shed_fraction, b.input.wake.shed_fraction);
  EXPECT_EQ(a.input.wake.core, b.input.wake.core);
  EXPECT_EQ(a.input.wake.core_radius, b.input.wake.core_radius);
  ASSERT_EQ(a.input.bodies.size(), b.input.bodies.size());
  for (std::size_t i = 0; i < a.input.bodies.size(); ++i) {
    const solver::BodySpec& x = a.input.bodies[i];
    const solver::BodySpec& y = b.input.bodies[i];
    const std::string w = "bodies[" + std::to_string(i) + "]";
    EXPECT_EQ(x.name, y.name) << w;
    EXPECT_EQ(x.parent, y.parent) << w;
    expect_same(x.placement.position, y.placement.position, w + ".position");
    expect_same(x.placement.attitude_deg, y.placement.attitude_deg, w + ".attitude");
    expect_same_motion(x.motion, y.motion, w + ".motion");
    expect_same_reference(x.reference, y.reference, w + ".reference");
    ASSERT_EQ(x.components.size(), y.components.size()) << w;
    for (std::size_t j = 0; j < x.components.size(); ++j) {
      const solver::ComponentSpec& p = x.components[j];
      const solver::ComponentSpec& q = y.components[j];
      const std::string c = w + ".components[" + std::to_string(j) + "]";
      EXPECT_EQ(p.name, q.name) << c;
      EXPECT_EQ(p.kind, q.kind) << c;
      expect_same(p.placement.position, q.placement.position, c + ".position");
      expect_same(p.placement.attitude_deg, q.placement.attitude_deg, c + ".attitude");
      if (p.kind == solver::ComponentSpec::Kind::Wing) {
        const geometry::WingSpec& u = p.wing;
        const geometry::WingSpec& v = q.wing;
        EXPECT_EQ(u.name, v.name) << c;
        EXPECT_EQ(u.mirror, v.mirror) << c;
        EXPECT_EQ(u.planform, v.planform) << c;
        EXPECT_EQ(u.chordwise_panels, v.chordwise_panels) << c;
        EXPECT_EQ(u.chordwise_spacing, v.chordwise_spacing) << c;
        EXPECT_EQ(u.spanwise_panels, v.spanwise_panels) << c;
        EXPECT_EQ(u.spanwise_spacing, v.spanwise_spacing) << c;
        EXPECT_EQ(u.close_tips, v.close_tips) << c;
        ASSERT_EQ(u.stations.size(), v.stations.size()) << c;
        for (std::size_t k = 0; k < u.stations.size(); ++k) {
          EXPECT_EQ(u.stations[k].y, v.stations[k].y) << c << " station " << k;
          EXPECT_EQ(u.stations[k].chord, v.stations[k].chord) << c << " station " << k;
          EXPECT_EQ(u.stations[k].twist_deg, v.stations[k].twist_deg) << c << " station " << k;
          EXPECT_EQ(u.stations[k].x_le, v.stations[k].x_le) << c << " station " << k;
          EXPECT_EQ(u.stations[k].z_le, v.stations[k].z_le) << c << " station " << k;
          EXPECT_EQ(u.stations[k].airfoil, v.stations[k].airfoil) << c << " station " << k;
        }
      } else {
        EXPECT_EQ(p.mesh_file, q.mesh_file) << c;
        EXPECT_EQ(p.mesh_scale, q.mesh_scale) << c;
        EXPECT_EQ(p.remesh, q.remesh) << c;
        EXPECT_EQ(p.remesh_options.target_panels, q.remesh_options.target_panels) << c;
        EXPECT_EQ(p.remesh_options.target_edge, q.remesh_options.target_edge) << c;
        EXPECT_EQ(p.remesh_options.feature_angle_deg, q.remesh_options.feature_angle_deg) << c;
        ASSERT_EQ(p.remesh_options.refine.size(), q.remesh_options.refine.size()) << c;
        for (std::size_t k = 0; k < p.remesh_options.refine.size(); ++k) {
          expect_same(p.remesh_options.refine[k].lo, q.remesh_options.refine[k].lo, c + ".refine.lo");
          expect_same(p.remesh_options.refine[k].hi, q.remesh_options.refine[k].hi, c + ".refine.hi");
          EXPECT_EQ(p.remesh_options.refine[k].factor, q.remesh_options.refine[k].factor) << c;
        }
        const geometry::RevolutionSpec& u = p.revolution;
        const geometry::RevolutionSpec& v = q.revolution;
        EXPECT_EQ(u.name, v.name) << c;
        expect_same(u.profile, v.profile, c + ".profile");
        EXPECT_EQ(u.axial_panels, v.axial_panels) << c;
        EXPECT_EQ(u.axial_spacing, v.axial_spacing) << c;
        EXPECT_EQ(u.azimuthal_panels, v.azimuthal_panels) << c;
      }
    }
  }
}

// ============================================================================ happy paths

TEST(CaseParser, SphereDefaultsAndCentring) {
  const case_file::CaseFile spec = parse(kSphere);
  EXPECT_EQ(spec.name, "ball");
  EXPECT_EQ(spec.source_file, "");
  EXPECT_TRUE(spec.input.freestream.isApprox(Eigen::Vector3d(10, 0, 0)));
  ASSERT_EQ(spec.input.bodies.size(), 1u);
  const solver::BodySpec& b = spec.input.bodies[0];
  ASSERT_EQ(b.components.size(), 1u);
  const solver::ComponentSpec& c = b.components[0];
  EXPECT_EQ(c.name, "ball");  // the geometry shorthand names the component after the body
  EXPECT_EQ(c.kind, solver::ComponentSpec::Kind::Revolution);
  EXPECT_EQ(c.revolution.axial_panels, 24);
  EXPECT_EQ(c.revolution.azimuthal_panels, 32);
  EXPECT_EQ(c.revolution.axial_spacing, geometry::Spacing::Cosine);
  ASSERT_GE(c.revolution.profile.rows(), 3);
  EXPECT_NEAR(c.revolution.profile.col(0).maxCoeff(), 2.0, kFormulaTolerance);
  // centered (default): the mesh nose (x = 0) moves to -R so the centre is at the origin.
  EXPECT_TRUE(c.placement.position.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_NEAR(b.reference.area, std::numbers::pi, kFormulaTolerance);
  EXPECT_NEAR(b.reference.chord, 2.0, kFormulaTolerance);
  EXPECT_NEAR(b.reference.span, 2.0, kFormulaTolerance);
  EXPECT_NEAR(b.reference.moment_point.norm(), 0.0, kFormulaTolerance);
  EXPECT_EQ(b.reference.velocity, 0.0);
  EXPECT_EQ(b.reference.density, 1.225);
  EXPECT_EQ(spec.input.solver.far_field_ratio, 20.0);
  EXPECT_EQ(spec.input.solver.steady_wake_length, 50.0);
  EXPECT_EQ(spec.output.directory, "");
  // A steady case: no time stepping, the unsteady options at their defaults.
  EXPECT_FALSE(spec.input.time.unsteady);
  EXPECT_EQ(b.reference.velocity_mode, solver::ReferenceValues::VrefMode::Body);
  EXPECT_EQ(spec.output.snapshot_every, 1);
  EXPECT_TRUE(spec.input.section_loads);
  EXPECT_TRUE(spec.input.probes.empty());
  EXPECT_EQ(b.parent, "");
  EXPECT_TRUE(b.motion.path.empty());
  EXPECT_EQ(b.motion.rotation_rate_deg_s, 0.0);
  EXPECT_TRUE(b.motion.oscillations.empty());
  // 0 = the default, 0.001 x the first body's reference chord, which the solver takes once the
  // bodies are built (a mesh body's chord comes from its surface): 0.002 here.
  EXPECT_EQ(spec.input.wake.core_radius, 0.0);
  solver::Simulation sim(spec.input);
  EXPECT_NEAR(sim.run({}).diagnostics.at("wake.core_radius"), 0.002, kFormulaTolerance);
}

TEST(CaseParser, SphereNotCenteredAndRotatedCentring) {
  const case_file::CaseFile plain = parse(kSphere + "      centered: false\n");
  EXPECT_TRUE(plain.input.bodies[0].components[0].placement.position.isZero());
  EXPECT_TRUE(plain.input.bodies[0].reference.moment_point.isApprox(Eigen::Vector3d(1, 0, 0)));

  // A centred component yawed by 90 deg: its x axis is the body's y axis, so the shift is along -y.
  const case_file::CaseFile yawed = parse(yaml(R"(
name: yawed
freestream: [10, 0, 0]
bodies:
  - name: b
    components:
      - name: s
        placement: {position: [1, 2, 3], attitude_deg: [0, 0, 90]}
        geometry: {type: sphere, radius: 0.5}
)"));
  const solver::ComponentSpec& c = yawed.input.bodies[0].components[0];
  EXPECT_TRUE(c.placement.position.isApprox(Eigen::Vector3d(1, 1.5, 3))) << c.placement.position.transpose();
  EXPECT_TRUE(c.placement.attitude_deg.isApprox(Eigen::Vector3d(0, 0, 90)));
  EXPECT_TRUE(yawed.input.bodies[0].reference.moment_point.isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(CaseParser, EllipsoidFuselageAndProfile) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: shapes
freestream: [5, 0, 0]
bodies:
  - name: egg
    geometry: {type: ellipsoid, a: 2, b: 0.5, axial_panels: 30, azimuthal_panels: 16, axial_spacing: uniform}
  - name: fuse
    geometry: {type: fuselage, length: 10, max_radius: 0.5, nose_fraction: 0.2, tail_fraction: 0.3}
  - name: cone
    geometry:
      type: revolution
      profile: [[0, 0], [1, 1], [2, 0]]
)"));
  ASSERT_EQ(spec.input.bodies.size(), 3u);
  const solver::BodySpec& egg = spec.input.bodies[0];
  EXPECT_EQ(egg.components[0].revolution.axial_panels, 30);
  EXPECT_EQ(egg.components[0].revolution.azimuthal_panels, 16);
  EXPECT_EQ(egg.components[0].revolution.axial_spacing, geometry::Spacing::Uniform);
  EXPECT_TRUE(egg.components[0].placement.position.isApprox(Eigen::Vector3d(-2, 0, 0)));
  EXPECT_NEAR(egg.reference.area, std::numbers::pi * 0.25, kFormulaTolerance);
  EXPECT_NEAR(egg.reference.chord, 4.0, kFormulaTolerance);
  EXPECT_NEAR(egg.reference.span, 4.0, kFormulaTolerance);

  const solver::BodySpec& fuse = spec.input.bodies[1];
  EXPECT_TRUE(fuse.components[0].placement.position.isZero());  // nose at the origin
  EXPECT_NEAR(fuse.reference.area, std::numbers::pi * 0.25, kFormulaTolerance);
  EXPECT_NEAR(fuse.reference.chord, 10.0, kFormulaTolerance);
  EXPECT_GT(fuse.reference.moment_point.x(), 0.0);
  EXPECT_LT(fuse.reference.moment_point.x(), 10.0);
  EXPECT_GE(fuse.components[0].revolution.profile.rows(), 3);

  const solver::BodySpec& cone = spec.input.bodies[2];
  Eigen::MatrixX2d expected(3, 2);
  expected << 0, 0, 1, 1, 2, 0;
  EXPECT_TRUE(cone.components[0].revolution.profile == expected);
  EXPECT_NEAR(cone.reference.area, std::numbers::pi, kFormulaTolerance);
  EXPECT_NEAR(cone.reference.chord, 2.0, kFormulaTolerance);
  EXPECT_TRUE(cone.reference.moment_point.isApprox(Eigen::Vector3d(1, 0, 0)));  // symmetric double cone
}

TEST(CaseParser, TaperedWingFromSpanAndChord) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: tapered
freestream: {speed: 10, alpha_deg: 5}
bodies:
  - name: wing
    geometry:
      type: wing
      airfoil: NACA 2412
      span: 6
      chord: 1
      tip_chord: 0.5
      sweep_deg: 10
      dihedral_deg: 5
      twist_root_deg: 2
      twist_tip_deg: -1
      chordwise_panels: 12
      spanwise_panels: 16
      spanwise_spacing: cosine
      close_tips: false
)"));
  const solver::ComponentSpec& c = spec.input.bodies[0].components[0];
  EXPECT_EQ(c.kind, solver::ComponentSpec::Kind::Wing);
  const geometry::WingSpec& w = c.wing;
  EXPECT_EQ(w.name, "wing");
  EXPECT_TRUE(w.mirror);
  EXPECT_FALSE(w.close_tips);
  EXPECT_EQ(w.planform, geometry::Planform::Stations);
  EXPECT_EQ(w.chordwise_panels, 12);
  EXPECT_EQ(w.chordwise_spacing, geometry::Spacing::Cosine);
  EXPECT_EQ(w.spanwise_panels, 16);
  EXPECT_EQ(w.spanwise_spacing, geometry::Spacing::Cosine);
  ASSERT_EQ(w.stations.size(), 2u);
  EXPECT_EQ(w.stations[0].y, 0.0);
  EXPECT_EQ(w.stations[0].chord, 1.0);
  EXPECT_EQ(w.stations[0].twist_deg, 2.0);
  EXPECT_EQ(w.stations[0].airfoil, "2412");
  EXPECT_EQ(w.stations[1].y, 3.0);  // span is tip to tip
  EXPECT_EQ(w.stations[1].chord, 0.5);
  EXPECT_EQ(w.stations[1].twist_deg, -1.0);
  EXPECT_NEAR(w.stations[1].x_le, 3.0 * std::tan(10.0 * std::numbers::pi / 180.0), kFormulaTolerance);
  EXPECT_NEAR(w.stations[1].z_le, 3.0 * std::tan(5.0 * std::numbers::pi / 180.0), kFormulaTolerance);
  const solver::ReferenceValues& r = spec.input.bodies[0].reference;
  EXPECT_NEAR(r.area, 4.5, kFormulaTolerance);
  EXPECT_NEAR(r.span, 6.0, kFormulaTolerance);
  EXPECT_NEAR(r.chord, 0.75, kFormulaTolerance);
  EXPECT_TRUE(r.moment_point.isApprox(Eigen::Vector3d(0.25, 0, 0)));
  // Freestream from speed and angles: V = U (cos a cos b, -sin b, sin a cos b).
  const double a = 5.0 * std::numbers::pi / 180.0;
  EXPECT_TRUE(spec.input.freestream.isApprox(Eigen::Vector3d(10 * std::cos(a), 0, 10 * std::sin(a))));
}

TEST(CaseParser, EllipticWingBothForms) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: elliptic
freestream: [10, 0, 0]
bodies:
  - name: short
    geometry: {type: wing, planform: elliptic, span: 8, chord: 1}
  - name: stations
    geometry:
      type: wing
      planform: elliptic
      stations:
        - {y: 0, chord: 1}
        - {y: 2}
        - {y: 4, chord: 0}
)"));
  for (const solver::BodySpec& b : spec.input.bodies) {
    const geometry::WingSpec& w = b.components[0].wing;
    EXPECT_EQ(w.planform, geometry::Planform::Elliptic) << b.name;
    EXPECT_EQ(w.stations.back().chord, 0.0) << b.name;
    EXPECT_NEAR(b.reference.area, std::numbers::pi / 4.0 * 8.0, kFormulaTolerance) << b.name;
    EXPECT_NEAR(b.reference.span, 8.0, kFormulaTolerance) << b.name;
  }
  EXPECT_NEAR(spec.input.bodies[1].components[0].wing.stations[1].chord, std::sqrt(0.75), kFormulaTolerance);
}

TEST(CaseParser, WingStationsWithAirfoilFileRelativeToCase) {
  const std::string path = kFixtures + "/wing_stations.yaml";
  const case_file::CaseFile spec = case_file::load_case(path);
  EXPECT_EQ(spec.source_file, path);
  const geometry::WingSpec& w = spec.input.bodies[0].components[0].wing;
  ASSERT_EQ(w.stations.size(), 3u);
  const std::string dat = (fs::path(kFixtures) / "test_section.dat").lexically_normal().string();
  EXPECT_EQ(w.stations[0].airfoil, dat);
  EXPECT_TRUE(fs::path(w.stations[0].airfoil).is_absolute());
  EXPECT_EQ(w.stations[1].airfoil, dat);
  EXPECT_EQ(w.stations[2].airfoil, "0009");
  EXPECT_EQ(w.stations[1].x_le, 0.2);
  EXPECT_EQ(w.stations[1].twist_deg, -2.0);
  EXPECT_EQ(w.stations[2].z_le, 0.1);
  // Area of the piecewise-linear half wing, doubled: (1.2+0.8)/2*2 + (0.8+0.4)/2*1 = 2.6.
  EXPECT_NEAR(spec.input.bodies[0].reference.area, 5.2, kFormulaTolerance);
  EXPECT_NEAR(spec.input.bodies[0].reference.span, 6.0, kFormulaTolerance);
  EXPECT_TRUE(spec.input.bodies[0].reference.moment_point.isApprox(Eigen::Vector3d(0.3, 0, 0)));
  EXPECT_NE(spec.resolved_yaml.find(dat), std::string::npos);
}

TEST(CaseParser, UnmirroredWingAndComponentPlacement) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: fin
freestream: [10, 0, 0]
bodies:
  - name: plane
    components:
      - name: fin
        placement: {position: [4, 0, 0.2], attitude_deg: [90, 0, 0]}
        geometry: {type: wing, mirror: false, span: 1.5, chord: 0.8, spanwise_panels: 1}
      - name: fuselage
        geometry: {type: fuselage, length: 6, max_radius: 0.4, nose_fraction: 0.25, tail_fraction: 0.4}
)"));
  const solver::BodySpec& b = spec.input.bodies[0];
  ASSERT_EQ(b.components.size(), 2u);
  EXPECT_EQ(b.components[0].name, "fin");
  EXPECT_EQ(b.components[1].name, "fuselage");
  EXPECT_FALSE(b.components[0].wing.mirror);
  EXPECT_EQ(b.components[0].wing.stations[1].y, 1.5);  // not mirrored: span is root to tip
  EXPECT_NEAR(b.reference.area, 1.2, kFormulaTolerance);
  EXPECT_NEAR(b.reference.span, 1.5, kFormulaTolerance);
  // Root quarter chord (0.2, 0, 0) of the fin, rolled 90 deg and moved: still on the roll axis.
  EXPECT_TRUE(b.reference.moment_point.isApprox(Eigen::Vector3d(4.2, 0, 0.2))) << b.reference.moment_point.transpose();
}

TEST(CaseParser, ReferencePrecedenceBodyThenCaseThenDerived) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: refs
freestream: [0, 0, 0]
reference: {area: 2, density: 1000, velocity: 3}
bodies:
  - name: a
    motion: {velocity: [-3, 0, 0]}
    geometry: {type: sphere, radius: 1}
  - name: b
    placement: {position: [0, 5, 0]}
    motion: {velocity: [-3, 0, 0]}
    reference: {area: 7, chord: 0.5, moment_point: [1, 2, 3], velocity: 0}
    geometry: {type: sphere, radius: 2}
)"));
  const solver::ReferenceValues& a = spec.input.bodies[0].reference;
  EXPECT_EQ(a.area, 2.0);                        // case
  EXPECT_NEAR(a.chord, 2.0, kFormulaTolerance);  // derived: 2R
  EXPECT_EQ(a.density, 1000.0);                  // case
  EXPECT_EQ(a.velocity, 3.0);                    // case
  const solver::ReferenceValues& b = spec.input.bodies[1].reference;
  EXPECT_EQ(b.area, 7.0);                       // body
  EXPECT_EQ(b.chord, 0.5);                      // body
  EXPECT_NEAR(b.span, 4.0, kFormulaTolerance);  // derived
  EXPECT_TRUE(b.moment_point.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(b.velocity, 0.0);  // body says kinematic
  EXPECT_EQ(b.density, 1000.0);
  EXPECT_TRUE(spec.input.bodies[1].placement.position.isApprox(Eigen::Vector3d(0, 5, 0)));
  EXPECT_TRUE(spec.input.bodies[1].motion.velocity.isApprox(Eigen::Vector3d(-3, 0, 0)));
}

TEST(CaseParser, FreestreamWithSideslip) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: slip
freestream: {speed: 20, alpha_deg: 4, beta_deg: 3}
bodies:
  - name: ball
    geometry: {type: sphere, radius: 1}
)"));
  const double a = 4.0 * std::numbers::pi / 180.0, b = 3.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d expected =
      20.0 * Eigen::Vector3d(std::cos(a) * std::cos(b), -std::sin(b), std::sin(a) * std::cos(b));
  EXPECT_TRUE(spec.input.freestream.isApprox(expected)) << spec.input.freestream.transpose();
  EXPECT_NEAR(spec.input.freestream.norm(), 20.0, 1e-12);
}

TEST(CaseParser, OverridesReplaceAndCreateValues) {
  const case_file::CaseFile spec =
      parse(kSphere, {"bodies.0.motion.velocity=[-10,0,0]", "freestream=[0, 0, 0]", "solver.far_field_ratio=5",
                      "reference.area=7", "bodies[0].geometry.radius=2", "description=set from the command line",
                      "output.directory=runs/x"});
  EXPECT_TRUE(spec.input.bodies[0].motion.velocity.isApprox(Eigen::Vector3d(-10, 0, 0)));
  EXPECT_TRUE(spec.input.freestream.isZero());
  EXPECT_EQ(spec.input.solver.far_field_ratio, 5.0);
  EXPECT_EQ(spec.input.bodies[0].reference.area, 7.0);  // 'reference' did not exist in the file
  EXPECT_NEAR(spec.input.bodies[0].reference.span, 4.0, kFormulaTolerance);
  EXPECT_EQ(spec.description, "set from the command line");
  EXPECT_EQ(spec.output.directory, "runs/x");
  // The override shows in the resolved YAML.
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  expect_same_case(spec, again);
}

TEST(CaseParser, ResolvedYamlKeepsTheFreestreamAsWritten) {
  // Speed and angles stay speed and angles (not a vector with alpha lost), and a vector stays a vector.
  auto with_freestream = [](const std::string& f) {
    std::string text = kSphere;
    return text.replace(text.find("freestream: [10, 0, 0]"), 22, "freestream: " + f);
  };
  const case_file::CaseFile polar = parse(with_freestream("{speed: 30, alpha_deg: 5}"));
  EXPECT_NE(polar.resolved_yaml.find("freestream: {speed: 30, alpha_deg: 5, beta_deg: 0}"), std::string::npos)
      << polar.resolved_yaml;
  const case_file::CaseFile vector = parse(with_freestream("[-0.0, 0, 3]"));
  EXPECT_NE(vector.resolved_yaml.find("freestream: [0, 0, 3]"), std::string::npos) << "no -0:\n"
                                                                                   << vector.resolved_yaml;
}

TEST(CaseParser, ResolvedYamlRoundTripsEveryGeometry) {
  const std::string text = yaml(R"(
name: everything
description: "all geometry types: round trip"
freestream: {speed: 12.5, alpha_deg: 3.3, beta_deg: -1.1}
reference: {density: 1.2, chord: 0.3}
bodies:
  - name: plane
    placement: {position: [0.1, 0.2, 0.3], attitude_deg: [1, 2, 3]}
    motion: {velocity: [-0.1, 0.2, 0]}
    components:
      - name: wing
        placement: {position: [1.3, 0, -0.1], attitude_deg: [0, 2.5, 0]}
        geometry: {type: wing, airfoil: "naca 23012", span: 7.3, chord: 1.1, tip_chord: 0.37, sweep_deg: 12.7,
                   dihedral_deg: 3.1, twist_root_deg: 0.3, twist_tip_deg: -2.9, spanwise_panels: 9}
      - name: tail
        placement: {position: [5, 0, 0.4]}
        geometry:
          type: wing
          mirror: true
          chordwise_spacing: uniform
          stations:
            - {y: 0, chord: 0.6, airfoil: "0009"}
            - {y: 1.1, chord: 0.3, x_le: 0.31, z_le: 0.07, twist_deg: -1.3, airfoil: test_section.dat}
      - name: body
        geometry: {type: fuselage, length: 7.7, max_radius: 0.43, nose_fraction: 0.21, tail_fraction: 0.33}
  - name: pod
    reference: {velocity: 30, moment_point: [0.1, 0, 0]}
    components:
      - name: egg
        placement: {attitude_deg: [0, 0, 17]}
        geometry: {type: ellipsoid, a: 1.7, b: 0.3}
      - name: ball
        placement: {position: [0, 1, 0]}
        geometry: {type: sphere, radius: 0.7, centered: false, azimuthal_panels: 12}
      - name: cone
        geometry: {type: revolution, profile: [[0.1, 0], [0.5, 0.11], [1.3, 0]], axial_panels: 7}
  - name: oval
    geometry: {type: wing, planform: elliptic, span: 5, chord: 0.9, sweep_deg: 3, spanwise_spacing: cosine}
solver: {far_field_ratio: 7.5, steady_wake_length: 33}
output: {directory: runs/everything}
)");
  const case_file::CaseFile first = parse(text);
  ASSERT_FALSE(first.resolved_yaml.empty());
  const case_file::CaseFile second = parse(first.resolved_yaml);
  expect_same_case(first, second);
  // Canonical form: a second pass prints the same text.
  EXPECT_EQ(first.resolved_yaml, second.resolved_yaml);
  // Every default is written out, and the NACA digits stay a quoted string.
  for (const char* key : {"chordwise_panels:", "spanwise_spacing:", "close_tips:", "axial_spacing:",
                          "azimuthal_panels:", "centered:", "density:", "steady_wake_length:", "\"23012\""})
    EXPECT_NE(first.resolved_yaml.find(key), std::string::npos) << key << " in\n" << first.resolved_yaml;
}

/// The YAML block after `marker` in docs/case-format.md.
std::string doc_example(const std::string& marker) {
  std::ifstream doc(std::string(UPANEL_SOURCE_DIR) + "/docs/case-format.md");
  EXPECT_TRUE(doc.good());
  std::stringstream ss;
  ss << doc.rdbuf();
  const std::string text = ss.str();
  const std::size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  if (at == std::string::npos) return "";
  const std::size_t start = text.find("```yaml\n", at);
  EXPECT_NE(start, std::string::npos);
  const std::size_t end = text.find("```", start + 8);
  return text.substr(start + 8, end - start - 8);
}

/// Every word of `words` appears in backticks in docs/case-format.md.
template <class E, std::size_t N>
void expect_documented(const case_file::Words<E, N>& words, const std::string& doc, const char* table) {
  for (const case_file::Word<E>& w : words)
    EXPECT_NE(doc.find("`" + std::string(w.word) + "`"), std::string::npos)
        << table << ": '" << w.word << "' is read and echoed but not in docs/case-format.md";
}

TEST(CaseParser, EveryWordOfEveryEnumTableIsDocumented) {
  // The parser reads and echoes enum words through one table each (enum_names.hpp); a word
  // added there must be documented too.
  std::ifstream in(std::string(UPANEL_SOURCE_DIR) + "/docs/case-format.md");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  expect_documented(case_file::kGeometryTypes, doc, "kGeometryTypes");
  expect_documented(case_file::kSpacings, doc, "kSpacings");
  expect_documented(case_file::kPlanforms, doc, "kPlanforms");
  expect_documented(case_file::kRotorDirections, doc, "kRotorDirections");
  expect_documented(case_file::kVelocityModes, doc, "kVelocityModes");
  expect_documented(case_file::kOscillationKinds, doc, "kOscillationKinds");
  expect_documented(case_file::kTimeStarts, doc, "kTimeStarts");
  expect_documented(case_file::kRollups, doc, "kRollups");
  expect_documented(case_file::kCores, doc, "kCores");
  expect_documented(case_file::kBodyInfluences, doc, "kBodyInfluences");
  expect_documented(case_file::kSummations, doc, "kSummations");
  expect_documented(case_file::kLinearSolvers, doc, "kLinearSolvers");
  expect_documented(case_file::kNormalise, doc, "kNormalise");
}

TEST(CaseParser, FullExampleInDocsParses) {
  // The full example of docs/case-format.md must stay a valid case.
  const case_file::CaseFile spec = parse(doc_example("<!-- full-example -->"));
  EXPECT_GE(spec.input.bodies.size(), 2u);
  EXPECT_FALSE(spec.input.time.unsteady);
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParser, UnsteadyExampleInDocsParses) {
  const case_file::CaseFile spec = parse(doc_example("<!-- full-example-unsteady -->"));
  ASSERT_EQ(spec.input.bodies.size(), 4u);
  EXPECT_TRUE(spec.input.time.unsteady);
  EXPECT_EQ(spec.input.time.dt, 0.005);
  EXPECT_EQ(spec.input.time.steps, 200);
  const solver::BodySpec& rotor = spec.input.bodies[0];
  EXPECT_EQ(rotor.parent, "helicopter");
  EXPECT_EQ(rotor.motion.rotation_rate_deg_s, 1800.0);
  EXPECT_EQ(rotor.reference.velocity_mode, solver::ReferenceValues::VrefMode::Local);
  ASSERT_EQ(rotor.components.size(), 2u);  // the YAML alias repeats the blade
  EXPECT_EQ(rotor.components[1].wing.stations[0].y, 0.3);
  EXPECT_EQ(spec.input.bodies[2].motion.oscillations.size(), 2u);
  EXPECT_EQ(spec.input.bodies[3].motion.path.size(), 2u);
  EXPECT_EQ(spec.input.probes.size(), 2u);
  EXPECT_EQ(spec.output.snapshot_every, 5);
  EXPECT_EQ(spec.input.wake.core_radius, 0.0);  // the solver's default: 0.001 x the first body's chord
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  expect_same_case(spec, again);
  EXPECT_EQ(spec.resolved_yaml, again.resolved_yaml);
}

// ---- unsteady keys

TEST(CaseParser, ParentRotationAndUnsteadyDefaults) {
  // The rotor comes before its parent: parents may be anywhere in the list.
  const case_file::CaseFile spec = parse(yaml(R"(
name: heli
bodies:
  - name: rotor
    parent: fuselage
    placement: {position: [1, 0, 1]}
    motion:
      rotation: {rpm: 120, axis: [0, 0, 2], point: [0.1, 0, 0]}
    geometry: {type: wing, mirror: false, span: 2, chord: 0.2}
  - name: fuselage
    motion: {velocity: [-5, 0, 0]}
    geometry: {type: fuselage, length: 4, max_radius: 0.3, nose_fraction: 0.2, tail_fraction: 0.4}
time: {dt: 0.01, steps: 50}
)"));
  ASSERT_EQ(spec.input.bodies.size(), 2u);
  const solver::BodySpec& rotor = spec.input.bodies[0];
  EXPECT_EQ(rotor.parent, "fuselage");
  EXPECT_EQ(spec.input.bodies[1].parent, "");
  EXPECT_EQ(rotor.motion.rotation_rate_deg_s, 720.0);                   // 120 rpm = 2 rev/s
  EXPECT_TRUE(rotor.motion.rotation_axis == Eigen::Vector3d(0, 0, 1));  // normalised
  EXPECT_TRUE(rotor.motion.rotation_point == Eigen::Vector3d(0.1, 0, 0));
  EXPECT_TRUE(rotor.motion.velocity.isZero());
  EXPECT_TRUE(rotor.placement.position == Eigen::Vector3d(1, 0, 1));
  // time: defaults
  EXPECT_TRUE(spec.input.time.unsteady);
  EXPECT_EQ(spec.input.time.dt, 0.01);
  EXPECT_EQ(spec.input.time.steps, 50);
  EXPECT_EQ(spec.input.time.start, solver::TimeSpec::Start::Impulsive);
  EXPECT_EQ(spec.input.time.start_rows, 20);
  // wake: defaults; the core radius 0 is 0.001 x the first body's reference chord (the solver's).
  EXPECT_EQ(spec.input.wake.rollup, solver::WakeOptions::Rollup::Free);
  EXPECT_EQ(spec.input.wake.shed_fraction, 0.25);
  EXPECT_EQ(spec.input.wake.core, solver::WakeOptions::Core::Cutoff);
  EXPECT_EQ(spec.input.wake.core_radius, 0.0);
  EXPECT_EQ(spec.output.snapshot_every, 1);
  EXPECT_TRUE(spec.input.section_loads);
  // The rotor's origin is carried by its parent, so its default reference velocity is defined.
  EXPECT_EQ(rotor.reference.velocity, 0.0);
  EXPECT_EQ(rotor.reference.velocity_mode, solver::ReferenceValues::VrefMode::Body);
  // The echo keeps the keys as written (rpm) with every default filled in (point, normalised axis).
  for (const char* key : {"parent: fuselage", "rotation: {rpm: 120, axis: [0, 0, 1], point: [0.1, 0, 0]}",
                          "time:", "steps: 50", "start: impulsive", "start_rows: 20", "rollup: free", "core_radius: ",
                          "probes: []", "snapshot_every: 1", "section_loads: true", "velocity_mode: body"})
    EXPECT_NE(spec.resolved_yaml.find(key), std::string::npos) << key << " in\n" << spec.resolved_yaml;
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParser, RotationRateAndDirectionsKeptWhenAlreadyUnit) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: spin
freestream: [5, 0, 0]
bodies:
  - name: prop
    motion:
      rotation: {rate_deg_s: -90, axis: [0.6, 0, 0.8]}
    geometry: {type: sphere, radius: 1}
time: {dt: 0.1, steps: 1}
)"));
  const solver::MotionSpec& m = spec.input.bodies[0].motion;
  EXPECT_EQ(m.rotation_rate_deg_s, -90.0);
  EXPECT_TRUE(m.rotation_axis == Eigen::Vector3d(0.6, 0, 0.8));  // of unit length to round-off: as written
  EXPECT_TRUE(m.rotation_point.isZero());
  // A direction that needs scaling is scaled once; the printed value reads back unchanged.
  const case_file::CaseFile skew = parse(spec.resolved_yaml, {"bodies.0.motion.rotation.axis=[1, 1, 1]"});
  EXPECT_NEAR(skew.input.bodies[0].motion.rotation_axis.norm(), 1.0, 1e-15);
  EXPECT_NEAR(skew.input.bodies[0].motion.rotation_axis.x(), 1.0 / std::sqrt(3.0), 1e-15);
  expect_same_case(skew, parse(skew.resolved_yaml));
}

TEST(CaseParser, HeaveAndPitchOscillations) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: flap
freestream: [10, 0, 0]
bodies:
  - name: wing
    motion:
      oscillations:
        - {kind: pitch, point: [0.25, 0, 0], amplitude_deg: 5, frequency_hz: 2}
        - {kind: heave, amplitude: 0.1, frequency_hz: 2, phase_deg: 90}
        - {kind: heave, direction: [3, 0, 4], amplitude: 0.01, frequency_hz: 0.5}
        - {kind: pitch, axis: [1, 0, 0], amplitude_deg: 2, frequency_hz: 1, phase_deg: -30}
    geometry: {type: wing, span: 4, chord: 1}
time: {dt: 0.01, end_time: 0.5}
)"));
  const std::vector<solver::Oscillation>& o = spec.input.bodies[0].motion.oscillations;
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].kind, solver::Oscillation::Kind::Pitch);
  EXPECT_TRUE(o[0].direction == Eigen::Vector3d(0, 1, 0));  // default pitch axis: body y (nose up)
  EXPECT_TRUE(o[0].point == Eigen::Vector3d(0.25, 0, 0));
  EXPECT_EQ(o[0].amplitude, 5.0);
  EXPECT_EQ(o[0].frequency_hz, 2.0);
  EXPECT_EQ(o[0].phase_deg, 0.0);
  EXPECT_EQ(o[1].kind, solver::Oscillation::Kind::Heave);
  EXPECT_TRUE(o[1].direction == Eigen::Vector3d(0, 0, 1));  // default heave direction: up
  EXPECT_EQ(o[1].amplitude, 0.1);
  EXPECT_EQ(o[1].phase_deg, 90.0);
  EXPECT_TRUE(o[2].direction.isApprox(Eigen::Vector3d(0.6, 0, 0.8)));
  EXPECT_TRUE(o[3].direction == Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(o[3].phase_deg, -30.0);
  EXPECT_EQ(spec.input.time.steps, 50);  // end_time / dt
  for (const char* key : {"kind: pitch", "amplitude_deg: 5", "kind: heave", "amplitude: 0.1", "direction: [0, 0, 1]"})
    EXPECT_NE(spec.resolved_yaml.find(key), std::string::npos) << key << " in\n" << spec.resolved_yaml;
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParser, InlinePathSetsTheInitialPlacement) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: flyby
bodies:
  - name: ball
    motion:
      path:
        - {time: -1, position: [10, 0, 0], attitude_deg: [0, 10, 0]}
        - {time: 1, position: [-10, 2, 0]}
        - {time: 3, position: [-30, 2, 0]}
    geometry: {type: sphere, radius: 1}
time: {dt: 0.1, steps: 30}
)"));
  const solver::BodySpec& b = spec.input.bodies[0];
  ASSERT_EQ(b.motion.path.size(), 3u);
  EXPECT_EQ(b.motion.path[0].time, -1.0);
  EXPECT_TRUE(b.motion.path[0].attitude_deg == Eigen::Vector3d(0, 10, 0));
  EXPECT_TRUE(b.motion.path[1].attitude_deg.isZero());  // default
  EXPECT_TRUE(b.motion.path[2].position == Eigen::Vector3d(-30, 2, 0));
  EXPECT_EQ(b.motion.path_file, "");
  // The placement is the pose at t = 0, halfway between the first two waypoints.
  EXPECT_TRUE(b.placement.position.isApprox(Eigen::Vector3d(0, 1, 0))) << b.placement.position.transpose();
  EXPECT_TRUE(b.placement.attitude_deg.isApprox(Eigen::Vector3d(0, 5, 0)));
  // A path is motion: no reference velocity is needed although there is no freestream.
  EXPECT_EQ(b.reference.velocity, 0.0);
  // The resolved case gives the path, without placement or velocity.
  EXPECT_NE(spec.resolved_yaml.find("path:"), std::string::npos) << spec.resolved_yaml;
  EXPECT_EQ(spec.resolved_yaml.find("placement: {position: [0, 1, 0]"), std::string::npos) << spec.resolved_yaml;
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  expect_same_case(spec, again);
  EXPECT_EQ(spec.resolved_yaml, again.resolved_yaml);
}

TEST(CaseParser, PathFileRelativeToTheCaseFile) {
  const std::string text = yaml(R"(
name: flyby_file
bodies:
  - name: ball
    motion:
      path_file: path_flyby.csv
    geometry: {type: sphere, radius: 1}
  - name: other
    motion: {path_file: path_xyz.csv}
    geometry: {type: sphere, radius: 1}
time: {dt: 0.1, steps: 30}
)");
  const case_file::CaseFile spec = parse(text);
  const std::string csv = (fs::path(kFixtures) / "path_flyby.csv").lexically_normal().string();
  const solver::MotionSpec& m = spec.input.bodies[0].motion;
  EXPECT_EQ(m.path_file, csv);
  ASSERT_EQ(m.path.size(), 3u);  // comments and blank lines skipped
  EXPECT_EQ(m.path[1].time, 1.5);
  EXPECT_TRUE(m.path[1].position == Eigen::Vector3d(5, 5, 0.5));
  EXPECT_TRUE(m.path[1].attitude_deg == Eigen::Vector3d(1, 2.5, -1));
  EXPECT_TRUE(spec.input.bodies[0].placement.position == Eigen::Vector3d(20, 5, 0));
  EXPECT_TRUE(spec.input.bodies[0].placement.attitude_deg == Eigen::Vector3d(0, 2, 0));
  // Columns in any order; the angles are optional.
  const solver::MotionSpec& o = spec.input.bodies[1].motion;
  ASSERT_EQ(o.path.size(), 2u);
  EXPECT_EQ(o.path[1].time, 2.0);
  EXPECT_TRUE(o.path[1].position == Eigen::Vector3d(3, 4, 0.5));
  EXPECT_TRUE(o.path[1].attitude_deg.isZero());
  // The resolved case names the table by its absolute path.
  EXPECT_NE(spec.resolved_yaml.find("path_file: \"" + csv + "\""), std::string::npos) << spec.resolved_yaml;
  expect_same_case(spec, parse(spec.resolved_yaml));

  // From a file on disk, the table is found next to the case file.
  const fs::path dir = fs::temp_directory_path() / "upanel_case_parser_path_test";
  fs::create_directories(dir);
  fs::copy_file(kFixtures + "/path_flyby.csv", dir / "track.csv", fs::copy_options::overwrite_existing);
  {
    std::ofstream f(dir / "case.yaml");
    f << "name: disk\nbodies:\n  - name: b\n    motion: {path_file: track.csv}\n"
         "    geometry: {type: sphere, radius: 1}\ntime: {dt: 0.1, steps: 2}\n";
  }
  const case_file::CaseFile disk = case_file::load_case((dir / "case.yaml").string());
  EXPECT_EQ(fs::path(disk.input.bodies[0].motion.path_file), fs::absolute(dir / "track.csv").lexically_normal());
  EXPECT_EQ(disk.input.bodies[0].motion.path.size(), 3u);
  fs::remove_all(dir);
}

TEST(CaseParser, TimeWakeAndOutputOptions) {
  const case_file::CaseFile spec = parse(kSphere + yaml(R"(
    reference: {velocity_mode: local}
time: {dt: 0.1, end_time: 1, start: steady, start_rows: 7}
wake: {rollup: frozen, shed_fraction: 1, core: smooth, core_radius: 0.05}
output:
  directory: runs/x
  snapshot_every: 10
  section_loads: false
  chordwise: {stations: [0.25, 0.9], times: [0.5]}
  probes:
    - {name: nose, body: ball, point: [-1, 0, 0]}
    - {name: top, body: ball, point: [0, 0, 1]}
)"));
  EXPECT_EQ(spec.input.time.steps, 10);  // 1 / 0.1 is 9.999999999999998: a whole number to round-off
  EXPECT_EQ(spec.input.time.start, solver::TimeSpec::Start::Steady);
  EXPECT_EQ(spec.input.time.start_rows, 7);
  EXPECT_EQ(spec.input.wake.rollup, solver::WakeOptions::Rollup::Frozen);
  EXPECT_EQ(spec.input.wake.shed_fraction, 1.0);
  EXPECT_EQ(spec.input.wake.core, solver::WakeOptions::Core::Smooth);
  EXPECT_EQ(spec.input.wake.core_radius, 0.05);
  EXPECT_EQ(spec.output.snapshot_every, 10);
  EXPECT_FALSE(spec.input.section_loads);
  EXPECT_EQ(spec.input.chordwise.stations, (std::vector<double>{0.25, 0.9}));
  EXPECT_EQ(spec.input.chordwise.times, (std::vector<double>{0.5}));
  ASSERT_EQ(spec.input.probes.size(), 2u);
  EXPECT_EQ(spec.input.probes[1].name, "top");
  EXPECT_EQ(spec.input.probes[1].body, "ball");
  EXPECT_TRUE(spec.input.probes[1].point == Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(spec.input.bodies[0].reference.velocity_mode, solver::ReferenceValues::VrefMode::Local);
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  expect_same_case(spec, again);
  EXPECT_EQ(spec.resolved_yaml, again.resolved_yaml);
}

TEST(CaseParser, WakeInASteadyCaseIsAllowed) {
  const case_file::CaseFile spec = parse(kSphere + "wake: {rollup: frozen}\n");
  EXPECT_FALSE(spec.input.time.unsteady);
  EXPECT_EQ(spec.input.wake.rollup, solver::WakeOptions::Rollup::Frozen);
  EXPECT_EQ(spec.resolved_yaml.find("time:"), std::string::npos);
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParser, VelocityModePrecedence) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: modes
freestream: [10, 0, 0]
reference: {velocity_mode: local}
bodies:
  - name: a
    geometry: {type: sphere, radius: 1}
  - name: b
    placement: {position: [0, 5, 0]}
    reference: {velocity_mode: body}
    geometry: {type: sphere, radius: 1}
)"));
  EXPECT_EQ(spec.input.bodies[0].reference.velocity_mode, solver::ReferenceValues::VrefMode::Local);
  EXPECT_EQ(spec.input.bodies[1].reference.velocity_mode, solver::ReferenceValues::VrefMode::Body);
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParser, HoveringRotorNeedsAReferenceVelocityOrLocalMode) {
  const std::string rotor = yaml(R"(
name: hover
bodies:
  - name: rotor
    motion:
      rotation: {rpm: 300}
    geometry: {type: wing, span: 4, chord: 0.2}
time: {dt: 0.01, steps: 10}
)");
  const std::vector<InputProblem> p = problems_of(rotor);
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].field, "bodies[0]");
  EXPECT_NE(p[0].message.find("the body only rotates or oscillates"), std::string::npos) << p[0].message;
  EXPECT_NE(p[0].message.find("give reference.velocity (e.g. the blade tip speed) or reference.velocity_mode: local"),
            std::string::npos)
      << p[0].message;
  expect_at(p[0], 3, 5);
  EXPECT_NO_THROW((void)parse(rotor, {"bodies.0.reference.velocity_mode=local"}));
  EXPECT_NO_THROW((void)parse(rotor, {"bodies.0.reference.velocity=62.8"}));
  // A wing heaving in still air is the same: its origin speed passes through 0.
  const std::vector<InputProblem> h =
      problems_of(rotor, {"bodies.0.motion={oscillations: [{kind: heave, amplitude: 0.1, frequency_hz: 1}]}"});
  ASSERT_EQ(h.size(), 1u) << dump(h);
  EXPECT_NE(h[0].message.find("the body only rotates or oscillates"), std::string::npos) << h[0].message;
}

TEST(CaseParser, OverridesOnUnsteadyKeys) {
  const std::string text = yaml(R"(
name: heli
bodies:
  - name: fuselage
    motion: {velocity: [-5, 0, 0]}
    geometry: {type: sphere, radius: 1}
  - name: rotor
    parent: fuselage
    placement: {position: [0, 0, 2]}
    motion:
      rotation: {rpm: 300}
    geometry: {type: wing, span: 4, chord: 0.2}
time: {dt: 0.01, steps: 10}
)");
  const case_file::CaseFile spec =
      parse(text, {"time.dt=0.05", "bodies.1.motion.rotation.rpm=600", "wake.shed_fraction=0.5",
                   "output.probes=[{name: tip, body: rotor, point: [0, 2, 0]}]",
                   "bodies[1].reference.velocity_mode=local", "time.start=steady"});
  EXPECT_EQ(spec.input.time.dt, 0.05);
  EXPECT_EQ(spec.input.time.start, solver::TimeSpec::Start::Steady);
  EXPECT_EQ(spec.input.bodies[1].motion.rotation_rate_deg_s, 3600.0);
  EXPECT_EQ(spec.input.wake.shed_fraction, 0.5);
  ASSERT_EQ(spec.input.probes.size(), 1u);
  EXPECT_EQ(spec.input.probes[0].body, "rotor");
  EXPECT_EQ(spec.input.bodies[1].reference.velocity_mode, solver::ReferenceValues::VrefMode::Local);
  expect_same_case(spec, parse(spec.resolved_yaml));
  // --set can make a steady case unsteady.
  const case_file::CaseFile unsteady = parse(kSphere, {"time={dt: 0.02, steps: 3}"});
  EXPECT_TRUE(unsteady.input.time.unsteady);
  EXPECT_EQ(unsteady.input.time.steps, 3);
  // ... and its problems point at --set.
  const std::vector<InputProblem> p = problems_of(text, {"time.dt=0", "bodies.1.motion.rotation.rate_deg_s=10"});
  expect_at(find_problem(p, "time.dt", "got 0, expected > 0 [s]"), 0, 0, "--set");
  find_problem(p, "bodies[1].motion.rotation.rpm", "give either 'rate_deg_s' or 'rpm'");
  EXPECT_EQ(p.size(), 2u) << dump(p);
}

// ============================================================================ errors

TEST(CaseParserErrors, MalformedYamlHasLineAndColumn) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: broken
bodies: [1, 2
other: 3
)"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].message.rfind("malformed YAML: ", 0), 0u) << p[0].message;
  EXPECT_EQ(p[0].file, "case.yaml");
  EXPECT_EQ(p[0].line, 3);
  EXPECT_GT(p[0].column, 0);
}

TEST(CaseParserErrors, ChordwiseStationsAndTimes) {
  // A station beyond the tip, a list that does not ascend and a negative time, each at its
  // element.
  const std::vector<InputProblem> p = problems_of(kSphere + yaml(R"(
output:
  chordwise: {stations: [0.5, 1.5, 0.2], times: [-1]}
)"));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].field, "output.chordwise.stations[1]");
  EXPECT_NE(p[0].message.find("1.5"), std::string::npos) << p[0].message;
  EXPECT_EQ(p[1].field, "output.chordwise.stations[2]");
  EXPECT_NE(p[1].message.find("expected > 0.5 (the list ascends)"), std::string::npos) << p[1].message;
  EXPECT_EQ(p[2].field, "output.chordwise.times[0]");
  for (const InputProblem& q : p) EXPECT_GT(q.line, 0) << q.field;
}

TEST(CaseParser, CutsAndTheirDefaults) {
  const case_file::CaseFile spec = parse(kSphere + yaml(R"(
output:
  cuts:
    - {name: top, body: ball, point: [0.5, 0, 0], normal: [0, 1, 0], side: [0, 0, 1], times: [0.1, 0.2]}
    - {name: ring, body: ball, normal: [1, 0, 0], along: [0, 1, 0]}
)"));
  ASSERT_EQ(spec.input.cuts.size(), 2u);
  const solver::CutSpec& top = spec.input.cuts[0];
  EXPECT_EQ(top.name, "top");
  EXPECT_EQ(top.body, "ball");
  EXPECT_EQ(top.point, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(top.side, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(top.along, Eigen::Vector3d(1, 0, 0)) << "default along";
  EXPECT_EQ(top.times, (std::vector<double>{0.1, 0.2}));
  const solver::CutSpec& ring = spec.input.cuts[1];
  EXPECT_EQ(ring.point, Eigen::Vector3d::Zero()) << "default point";
  EXPECT_EQ(ring.side, Eigen::Vector3d::Zero()) << "default: the whole section";
  EXPECT_TRUE(ring.times.empty()) << "default: the last step";
  EXPECT_NE(spec.resolved_yaml.find("ring"), std::string::npos) << "cuts are echoed";
}

TEST(CaseParserErrors, CutsNameTheirFieldAndWhatIsExpected) {
  const std::vector<InputProblem> p = problems_of(kSphere + yaml(R"(
output:
  cuts:
    - {name: a, body: ball, normal: [0, 0, 0]}
    - {name: b, body: ball, normal: [0, 2, 0], along: [0, -1, 0]}
    - {name: a, body: ball, normal: [0, 1, 0]}
    - {name: c, body: bal, normal: [0, 1, 0]}
    - {name: d, body: ball, normal: [0, 1, 0], times: [0.2, 0.1]}
    - {name: e, body: ball, normal: [0, 1, 0], colour: red}
validation:
  - {name: v, reference: missing.csv, x_column: x, y_column: Cp, against: "cut:nope"}
  - {name: w, reference: missing.csv, x_column: x, y_column: Cp, against: "chordwise:ball@0.3:top"}
  - {name: e, reference: missing.csv, x_column: x, y_column: Cp, against: "cut:a", error: squared}
)"));
  find_problem(p, "output.cuts[0].normal", "got [0, 0, 0], expected a non-zero vector");
  find_problem(p, "output.cuts[1].along", "along the normal [0, 2, 0], expected a direction in the plane");
  find_problem(p, "output.cuts[2].name", "duplicate cut name 'a' (first at line 10)");
  find_problem(p, "output.cuts[3].body", "got 'bal', expected the name of a body: ball (did you mean 'ball'?)");
  find_problem(p, "output.cuts[4].times[1]", "expected > 0.2 (the list ascends)");
  find_problem(p, "output.cuts[5].colour", "unknown key 'colour'");
  find_problem(p, "validation[0].against",
               "got 'cut:nope', expected cut:NAME with NAME one of output.cuts: a, b, a, c, d, e");
  find_problem(p, "validation[1].against",
               "expected chordwise:BODY.COMPONENT@ETA:upper (or :lower) with ETA one of "
               "output.chordwise.stations [0, 0.5, 0.75]");
  find_problem(p, "validation[2].error", "squared");
  for (const InputProblem& q : p) EXPECT_GT(q.line, 0) << q.field << ": " << q.message;
}

TEST(CaseParserErrors, WrongType) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [10, 0, 0]
bodies:
  - name: ball
    geometry:
      type: sphere
      radius: abc
      centered: maybe
      axial_panels: 2.5
    motion: {velocity: [1, 2]}
)"));
  expect_at(find_problem(p, "bodies[0].geometry.radius", "got 'abc', expected a number"), 7, 15);
  expect_at(find_problem(p, "bodies[0].geometry.centered", "got 'maybe', expected true or false"), 8, 17);
  expect_at(find_problem(p, "bodies[0].geometry.axial_panels", "got '2.5', expected an integer"), 9, 21);
  expect_at(find_problem(p, "bodies[0].motion.velocity", "got a list [1, 2], expected a list of 3 numbers [m/s]"), 10,
            24);
  EXPECT_EQ(p.size(), 4u) << dump(p);
}

TEST(CaseParserErrors, WrongTypeOfBlocks) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: fast
reference: [1, 2]
bodies:
  name: ball
)"));
  expect_at(find_problem(p, "freestream",
                         "got 'fast', expected a velocity [vx, vy, vz] [m/s] or {speed, alpha_deg, beta_deg}"),
            2, 13);
  expect_at(find_problem(p, "reference", "got a list [1, 2], expected a map of keys"), 3, 12);
  expect_at(find_problem(p, "bodies", "got a map {name: ball}, expected a list of at least 1 body"), 5, 3);
  EXPECT_EQ(p.size(), 3u) << dump(p);
}

TEST(CaseParserErrors, MissingRequiredKeys) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
freestream: [1, 0, 0]
bodies:
  - geometry:
      type: sphere
  - name: nogeo
  - name: w
    geometry: {type: wing, chord: 1}
)"));
  expect_at(find_problem(p, "", "missing required key 'name'"), 1, 1);
  expect_at(find_problem(p, "bodies[0]", "missing required key 'name'"), 3, 5);
  expect_at(find_problem(p, "bodies[0].geometry", "missing required key 'radius'"), 4, 7);
  expect_at(find_problem(p, "bodies[1]", "missing required key 'geometry' (or 'components'"), 5, 5);
  expect_at(find_problem(p, "bodies[2].geometry", "missing required key 'span' (or give 'stations')"), 7, 15);
  EXPECT_EQ(p.size(), 5u) << dump(p);
}

TEST(CaseParserErrors, UnknownKeysSuggestTheNearestOne) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestrem: [10, 0, 0]
bodies:
  - name: ball
    geometry:
      type: sphere
      raduis: 1
      colour: red
    refrence: {area: 1}
solver: {far_field: 3}
)"));
  expect_at(find_problem(p, "freestrem", "unknown key 'freestrem', did you mean 'freestream'?"), 2, 1);
  expect_at(
      find_problem(p, "bodies[0].geometry.raduis", "unknown key 'raduis' for type 'sphere', did you mean 'radius'?"), 7,
      7);
  expect_at(find_problem(p, "bodies[0].geometry.colour",
                         "unknown key 'colour' for type 'sphere'; valid keys: type, radius, centered, axial_panels, "
                         "axial_spacing, azimuthal_panels"),
            8, 7);
  expect_at(find_problem(p, "bodies[0].refrence", "did you mean 'reference'?"), 9, 5);
  expect_at(find_problem(p, "solver.far_field", "did you mean 'far_field_ratio'?"), 10, 10);
  // The sphere also lacks its radius: every problem comes at once.
  find_problem(p, "bodies[0].geometry", "missing required key 'radius'");
  EXPECT_EQ(p.size(), 6u) << dump(p);
}

TEST(CaseParserErrors, OutOfRange) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: {speed: -1, alpha_deg: 200}
bodies:
  - name: ball
    geometry: {type: sphere, radius: -1, axial_panels: 1, azimuthal_panels: 2}
  - name: egg
    geometry: {type: ellipsoid, a: .nan, b: .inf}
  - name: w
    reference: {area: 0, density: -1}
    geometry: {type: wing, span: 0, chord: 1, chordwise_panels: 1, sweep_deg: 90, spanwise_panels: 0}
solver: {far_field_ratio: 0.5, steady_wake_length: 0}
)"));
  expect_at(find_problem(p, "freestream.speed", "got -1, expected >= 0 [m/s]"), 2, 21);
  find_problem(p, "freestream.alpha_deg", "got 200, expected in [-180, 180] [deg]");
  expect_at(find_problem(p, "bodies[0].geometry.radius", "got -1, expected > 0 [m]"), 5, 38);
  find_problem(p, "bodies[0].geometry.axial_panels", "got 1, expected an integer >= 2");
  find_problem(p, "bodies[0].geometry.azimuthal_panels", "got 2, expected an integer >= 3");
  find_problem(p, "bodies[1].geometry.a", "got .nan, expected a finite number");
  find_problem(p, "bodies[1].geometry.b", "got .inf, expected a finite number");
  find_problem(p, "bodies[2].reference.area", "got 0, expected > 0 [m^2]");
  find_problem(p, "bodies[2].reference.density", "got -1, expected >= 0 [kg/m^3]");
  find_problem(p, "bodies[2].geometry.span", "got 0, expected > 0 [m]");
  find_problem(p, "bodies[2].geometry.chordwise_panels", "got 1, expected an integer >= 2");
  find_problem(p, "bodies[2].geometry.sweep_deg", "got 90, expected in (-90, 90) [deg]");
  find_problem(p, "bodies[2].geometry.spanwise_panels", "got 0, expected an integer >= 1");
  find_problem(p, "solver.far_field_ratio", "got 0.5, expected >= 1");
  find_problem(p, "solver.steady_wake_length", "got 0, expected > 0 [reference spans]");
  EXPECT_EQ(p.size(), 15u) << dump(p);
}

TEST(CaseParserErrors, UnknownGeometryTypeListsValidOnes) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [1, 0, 0]
bodies:
  - name: a
    geometry: {type: cube, side: 1}
  - name: b
    geometry: {type: sphear, radius: 1}
)"));
  expect_at(
      find_problem(
          p, "bodies[0].geometry.type",
          "got 'cube', expected a geometry type, one of: wing, sphere, ellipsoid, fuselage, revolution, rotor, mesh"),
      5, 22);
  const InputProblem b = find_problem(p, "bodies[1].geometry.type", "got 'sphear'");
  EXPECT_NE(b.message.find("(did you mean 'sphere'?)"), std::string::npos) << b.message;
  EXPECT_EQ(p.size(), 2u) << dump(p);  // keys of an unknown type are not checked
}

TEST(CaseParserErrors, DuplicateNamesAndKeys) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [1, 0, 0]
bodies:
  - name: twin
    components:
      - name: part
        geometry: {type: sphere, radius: 1}
      - name: part
        geometry: {type: sphere, radius: 1, radius: 2}
  - name: twin
    geometry: {type: sphere, radius: 1}
)"));
  expect_at(find_problem(p, "bodies[1].name", "duplicate body name 'twin' (first at line 4)"), 10, 11);
  expect_at(find_problem(p, "bodies[0].components[1].name",
                         "duplicate component name 'part' in body 'twin' (first at line 6)"),
            8, 15);
  expect_at(
      find_problem(p, "bodies[0].components[1].geometry.radius", "duplicate key 'radius' (first given at line 9)"), 9,
      45);
  EXPECT_EQ(p.size(), 3u) << dump(p);
}

TEST(CaseParserErrors, NamesAreShortEnoughForFileNames) {
  // 300 characters passed `check` and failed `run` (runs/NAME is longer than a file name may be).
  const std::string long_name(300, 'a'), longest(64, 'b');  // 64: docs/case-format.md's limit
  const std::string text = "name: " + long_name + "\nfreestream: [1, 0, 0]\nbodies:\n  - name: " + longest +
                           "\n    geometry: {type: sphere, radius: 1}\n";
  const std::vector<InputProblem> p = problems_of(text);
  ASSERT_EQ(p.size(), 1u) << dump(p);  // the 64-character body name is fine
  EXPECT_EQ(p[0].field, "name");
  EXPECT_NE(p[0].message.find("(300 characters), expected at most 64"), std::string::npos) << p[0].message;
}

TEST(CaseParserErrors, BadNameCharacters) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: my case
freestream: [1, 0, 0]
bodies:
  - name: "wing/left"
    geometry: {type: sphere, radius: 1}
)"));
  expect_at(find_problem(p, "name", "got 'my case', expected a name of letters, digits, '_' and '-'"), 1, 7);
  expect_at(find_problem(p, "bodies[0].name", "got 'wing/left', expected a name of letters, digits, '_' and '-'"), 4,
            11);
  EXPECT_EQ(p.size(), 2u) << dump(p);
}

TEST(CaseParserErrors, MissingAirfoilFileAndBadNaca) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [1, 0, 0]
bodies:
  - name: w
    geometry:
      type: wing
      airfoil: sections/missing.dat
      stations:
        - {y: 0, chord: 1, airfoil: NACA 0000}
        - {y: 1, chord: 1, airfoil: "NACA 123"}
        - {y: 2, chord: 1, airfoil: "21112"}
)"));
  const std::string missing = (fs::path(kFixtures) / "sections/missing.dat").lexically_normal().string();
  expect_at(find_problem(p, "bodies[0].geometry.airfoil", "airfoil file '" + missing + "' not found"), 7, 16);
  expect_at(find_problem(p, "bodies[0].geometry.stations[0].airfoil",
                         "got 'NACA 0000', expected a NACA 4-digit ('2412') or 5-digit ('23012') designation "
                         "(thickness digits are 00)"),
            9, 37);
  find_problem(p, "bodies[0].geometry.stations[1].airfoil", "(not 4 or 5 digits)");
  find_problem(p, "bodies[0].geometry.stations[2].airfoil", "(reflex camber needs a camber position digit of 2 to 5)");
  EXPECT_EQ(p.size(), 4u) << dump(p);
}

TEST(CaseParserErrors, WingPlanformConsistency) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [1, 0, 0]
bodies:
  - name: a
    geometry:
      type: wing
      span: 4
      stations:
        - {y: 0.5, chord: 0}
        - {y: 0.2, chord: 1}
  - name: b
    geometry: {type: wing, planform: elliptic, span: 4, chord: 1, tip_chord: 0.2}
  - name: c
    geometry:
      type: wing
      planform: elliptic
      spanwise_panels: 1
      stations: [{y: 0, chord: 1}, {y: 1, chord: 0.5}, {y: 2}]
  - name: d
    geometry: {type: wing, stations: [{y: 0, chord: 1}]}
)"));
  expect_at(find_problem(p, "bodies[0].geometry.span", "'span' cannot be combined with 'stations'"), 7, 13);
  find_problem(p, "bodies[0].geometry.stations[0].y", "got 0.5, expected 0 (the root station of a mirrored wing");
  find_problem(p, "bodies[0].geometry.stations[0].chord", "got 0, expected > 0 [m]");
  find_problem(p, "bodies[0].geometry.stations[1].y", "got 0.2, expected > 0.5 (the previous station's y");
  find_problem(p, "bodies[1].geometry.tip_chord", "not used with planform: elliptic");
  find_problem(p, "bodies[2].geometry.stations[1].chord",
               "got 0.5, expected 0.8660254037844386 (with planform: elliptic the chord follows the ellipse");
  find_problem(p, "bodies[2].geometry.spanwise_panels",
               "got 1, expected an integer >= 2 (a mirrored wing with pointed tips");
  find_problem(p, "bodies[3].geometry.stations", "expected a list of at least 2 stations");
  EXPECT_EQ(p.size(), 8u) << dump(p);
}

TEST(CaseParserErrors, BodyStructure) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [1, 0, 0]
bodies:
  - name: both
    geometry: {type: sphere, radius: 1}
    components: []
  - name: empty
    components: []
  - name: prof
    geometry: {type: revolution, profile: [[0, 0.1], [1, 1], [0.5, 0]]}
  - name: fuse
    geometry: {type: fuselage, length: 3, max_radius: 0.2, nose_fraction: 0.6, tail_fraction: 0.5}
)"));
  expect_at(find_problem(p, "bodies[0].components", "give either 'geometry'"), 6, 17);
  find_problem(p, "bodies[1].components", "got an empty list, expected a list of at least 1 component");
  find_problem(p, "bodies[2].geometry.profile[0]", "got r = 0.1, expected 0 (the profile is closed at nose and tail)");
  find_problem(p, "bodies[2].geometry.profile[2]", "got x = 0.5, expected > 1 (x increases from nose to tail)");
  find_problem(p, "bodies[3].geometry.tail_fraction", "expected nose_fraction + tail_fraction <= 1");
  EXPECT_EQ(p.size(), 5u) << dump(p);
}

TEST(CaseParserErrors, NothingMovesRelativeToTheFluid) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: still
bodies:
  - name: ball
    geometry: {type: sphere, radius: 1}
)"));
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].field, "bodies[0]");
  EXPECT_NE(p[0].message.find("does not move relative to the fluid"), std::string::npos);
  expect_at(p[0], 3, 5);
  // A reference velocity makes it a valid (if quiet) case.
  EXPECT_NO_THROW((void)parse(yaml(R"(
name: still
reference: {velocity: 1}
bodies:
  - name: ball
    geometry: {type: sphere, radius: 1}
)")));
}

TEST(CaseParserErrors, EmptyAndNonMapDocuments) {
  std::vector<InputProblem> p = problems_of("");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].message.find("the case is empty"), std::string::npos);
  p = problems_of("- a\n- b\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].message, "got a list [a, b], expected a map of keys");
  p = problems_of(kSphere + "---\nname: second\n");
  find_problem(p, "", "the file holds 2 YAML documents");
}

TEST(CaseParserErrors, OverrideProblems) {
  const std::vector<InputProblem> p = problems_of(
      kSphere, {"nonsense", "=3", "bodies.3.name=x", "name.first=x", "bodies.name=x", "freestream.speed=1", "name=[1,",
                "bodies.0.geometry.radius=abc", "bodies.0.geometry.raduis=2", "bodies.0.motion.velocity=[-10,0,0]"});
  auto set_problem = [&](const std::string& field, const std::string& text) {
    const InputProblem q = find_problem(p, field, text);
    expect_at(q, 0, 0, "--set");
  };
  set_problem("nonsense", "expected path=value, e.g. bodies.0.motion.velocity=[-10,0,0]");
  set_problem("=3", "expected path=value");
  set_problem("bodies.3.name=x", "unknown path: 'bodies' is a list of 1 items; address them by index 0..0 (got '3')");
  set_problem("name.first=x", "unknown path: 'name' is a value ('ball'), so it has no key 'first'");
  set_problem("bodies.name=x", "unknown path: 'bodies' is a list of 1 items");
  set_problem("freestream.speed=1", "unknown path: 'freestream' is a list of 3 items");
  set_problem("name=[1,", "the value is not valid YAML: ");
  // Applied overrides are validated like the file, and their problems point at --set.
  set_problem("bodies[0].geometry.radius", "got 'abc', expected a number");
  set_problem("bodies[0].geometry.raduis", "unknown key 'raduis' for type 'sphere', did you mean 'radius'?");
  EXPECT_EQ(p.size(), 9u) << dump(p);
}

TEST(CaseParserErrors, OverrideCreatingAMapReportsAtSet) {
  // bodies.0.reference does not exist: the override creates it, so its problems point at --set.
  const std::vector<InputProblem> p = problems_of(kSphere, {"bodies.0.reference.area=-2", "bodies.0.reference.spn=2"});
  expect_at(find_problem(p, "bodies[0].reference.area", "got -2, expected > 0 [m^2]"), 0, 0, "--set");
  expect_at(find_problem(p, "bodies[0].reference.spn", "did you mean 'span'?"), 0, 0, "--set");
  EXPECT_EQ(p.size(), 2u) << dump(p);
}

TEST(CaseParserErrors, AllProblemsInOneErrorFromFile) {
  const std::string path = kFixtures + "/bad_case.yaml";
  try {
    (void)case_file::load_case(path, {"solver.far_field_ratio=0"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::vector<InputProblem>& p = e.problems();
    expect_at(find_problem(p, "name", "got 'bad case'"), 2, 7, path);
    expect_at(find_problem(p, "bodies[0].geometry.raduis", "did you mean 'radius'?"), 7, 7, path);
    expect_at(find_problem(p, "bodies[0].geometry", "missing required key 'radius'"), 6, 7, path);
    expect_at(find_problem(p, "bodies[0].geometry.azimuthal_panels", "got 2, expected an integer >= 3"), 8, 25, path);
    expect_at(find_problem(p, "solver.far_field_ratio", "got 0, expected >= 1"), 0, 0, "--set");
    EXPECT_EQ(p.size(), 5u) << dump(p);
    // what() lists every problem as file:line:column: field: message.
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":7:7: bodies[0].geometry.raduis: unknown key 'raduis'"), std::string::npos) << what;
    EXPECT_NE(what.find("--set: solver.far_field_ratio: got 0, expected >= 1"), std::string::npos) << what;
  }
}

// ---- unsteady keys

TEST(CaseParserErrors, UnknownAndSelfParents) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [10, 0, 0]
bodies:
  - name: fuselage
    geometry: {type: sphere, radius: 1}
  - name: rotor
    parent: fuselag
    geometry: {type: sphere, radius: 1}
  - name: tail
    parent: tail
    geometry: {type: sphere, radius: 1}
  - name: fin
    parent: [a]
    geometry: {type: sphere, radius: 1}
)"));
  expect_at(
      find_problem(p, "bodies[1].parent",
                   "got 'fuselag', expected the name of another body: fuselage, tail, fin (did you mean 'fuselage'?)"),
      7, 13);
  expect_at(find_problem(p, "bodies[2].parent", "got 'tail', the body itself; a body cannot be its own parent"), 10,
            13);
  expect_at(find_problem(p, "bodies[3].parent", "got a list [a], expected a name"), 13, 13);
  EXPECT_EQ(p.size(), 3u) << dump(p);
}

TEST(CaseParserErrors, ParentCycleIsReportedOnce) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [10, 0, 0]
bodies:
  - name: root
    geometry: {type: sphere, radius: 1}
  - name: b
    parent: c
    geometry: {type: sphere, radius: 1}
  - name: a
    parent: b
    geometry: {type: sphere, radius: 1}
  - name: c
    parent: a
    geometry: {type: sphere, radius: 1}
  - name: below
    parent: a
    geometry: {type: sphere, radius: 1}
)"));
  // Reported at the first body of the cycle in the file; the body hanging below it is not.
  expect_at(
      find_problem(p, "bodies[1].parent",
                   "the parents form a cycle: b -> c -> a -> b (each body moves relative to its parent, so one of "
                   "them must have no parent)"),
      7, 13);
  EXPECT_EQ(p.size(), 1u) << dump(p);
}

TEST(CaseParserErrors, CauseWithoutItsConsequence) {
  // A negative speed leaves the wing still in the fluid: only the cause is reported.
  const std::string wing = yaml(R"(
name: w
freestream: {speed: 30, alpha_deg: 5}
bodies:
  - name: wing
    geometry: {type: wing, span: 4, chord: 1, airfoil: NACA 0012}
)");
  std::vector<InputProblem> p = problems_of(wing, {"freestream.speed=-3"});
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].field, "freestream.speed");
  EXPECT_NE(p[0].message.find("got -3, expected >= 0"), std::string::npos) << p[0].message;

  // A motion that failed to read is not also checked against the freestream.
  p = problems_of(wing, {"freestream.speed=0", "bodies.0.motion.velocity=[a,0,0]"});
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].field, "bodies[0].motion.velocity[0]");
}

TEST(CaseParserErrors, FieldProblemsComeBeforeChecksAcrossFields) {
  // The still body (line 3) is a check across fields; the bad snapshot interval (line 6) is a
  // field of its own: it is listed first, and both are reported (one does not cause the other).
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: still
bodies:
  - name: ball
    geometry: {type: sphere, radius: 1}
output: {snapshot_every: -1}
)"));
  ASSERT_EQ(p.size(), 2u) << dump(p);
  EXPECT_EQ(p[0].field, "output.snapshot_every");
  EXPECT_EQ(p[1].field, "bodies[0]");
  EXPECT_LT(p[1].line, p[0].line);
}

TEST(CaseParserErrors, ChildStillInTheFluid) {
  // The parent flies at -10 m/s yawed by 180 deg; the child moves at -10 m/s along the
  // parent's x axis, which is the world's -x: +10 m/s in the world, so it stands still.
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
bodies:
  - name: carrier
    placement: {attitude_deg: [0, 0, 180]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: sphere, radius: 1}
  - name: stillborn
    parent: carrier
    placement: {position: [0, 5, 0]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: sphere, radius: 1}
)"));
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].field, "bodies[1]");
  EXPECT_NE(p[0].message.find("does not move relative to the fluid"), std::string::npos) << p[0].message;
  expect_at(p[0], 7, 5);
}

TEST(CaseParserErrors, InlinePathProblems) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
bodies:
  - name: a
    placement: {position: [1, 0, 0]}
    motion:
      velocity: [-1, 0, 0]
      path:
        - {time: 0, position: [0, 0, 0]}
        - {time: 2, position: [1, 0, 0]}
        - {time: 2, position: [2, 0, 0], atitude_deg: [0, 0, 0]}
        - {time: 1}
    geometry: {type: sphere, radius: 1}
  - name: b
    motion:
      path: [{time: 0, position: [0, 0, 0]}]
      path_file: path_flyby.csv
    geometry: {type: sphere, radius: 1}
time: {dt: 0.1, steps: 10}
)"));
  expect_at(find_problem(p, "bodies[0].placement",
                         "a path replaces placement and velocity: the body's initial position and attitude are the "
                         "path's at t = 0; remove 'placement' (or the path)"),
            4, 16);
  expect_at(
      find_problem(p, "bodies[0].motion.velocity",
                   "got a list [-1, 0, 0], expected no velocity with 'path': a path replaces placement and velocity"),
      6, 17);
  expect_at(
      find_problem(p, "bodies[0].motion.path[2].time",
                   "got 2, expected > 2 (the previous waypoint's time; time is strictly increasing along a path)"),
      10, 18);
  find_problem(p, "bodies[0].motion.path[2].atitude_deg", "did you mean 'attitude_deg'?");
  find_problem(p, "bodies[0].motion.path[3].time", "got 1, expected > 2");
  find_problem(p, "bodies[0].motion.path[3]", "missing required key 'position'");
  expect_at(find_problem(p, "bodies[1].motion.path_file",
                         "give either 'path' (inline waypoints) or 'path_file' (a CSV table), not both"),
            16, 18);
  EXPECT_EQ(p.size(), 7u) << dump(p);
  // One waypoint is not a path.
  const std::vector<InputProblem> q =
      problems_of(kSphere, {"bodies.0.motion.path=[{time: 0, position: [0, 0, 0]}]", "time={dt: 1, steps: 1}"});
  find_problem(q, "bodies[0].motion.path", "expected a list of at least 2 waypoints {time, position, attitude_deg}");
  EXPECT_EQ(q.size(), 1u) << dump(q);
}

/// The problems of a case whose only body follows the table `csv` (a fixture file).
std::vector<InputProblem> path_file_problems(const std::string& csv) {
  return problems_of(kSphere, {"bodies.0.motion.path_file=" + csv, "time={dt: 0.1, steps: 5}"});
}

std::string fixture(const std::string& name) { return (fs::path(kFixtures) / name).lexically_normal().string(); }

TEST(CaseParserErrors, PathFileNonMonotonicTime) {
  const std::vector<InputProblem> p = path_file_problems("path_nonmonotonic.csv");
  const std::string file = fixture("path_nonmonotonic.csv");
  const std::string field = "bodies[0].motion.path_file";
  expect_at(
      find_problem(p, field, "got time 1, expected > 1 (the time of the row at line 3; time is strictly increasing)"),
      4, 1, file);
  expect_at(find_problem(p, field, "got time 0.5, expected > 1 (the time of the row at line 4;"), 5, 1, file);
  EXPECT_EQ(p.size(), 2u) << dump(p);
}

TEST(CaseParserErrors, PathFileMalformedRows) {
  const std::vector<InputProblem> p = path_file_problems("path_malformed.csv");
  const std::string file = fixture("path_malformed.csv");
  const std::string field = "bodies[0].motion.path_file";
  expect_at(find_problem(p, field, "got 3 values, expected 4 (one per header column: time, x, y, z)"), 3, 1, file);
  expect_at(find_problem(p, field, "got 'abc' in column 'x', expected a number"), 4, 3, file);
  expect_at(find_problem(p, field, "got 'nan' in column 'y', expected a finite number"), 5, 5, file);
  expect_at(find_problem(p, field, "got 5 values, expected 4"), 6, 1, file);
  expect_at(find_problem(p, field, "got an empty value in column 'y', expected a number"), 7, 5, file);
  EXPECT_EQ(p.size(), 5u) << dump(p);
  // what() shows the table's own file:line:column.
  try {
    (void)parse(kSphere, {"bodies.0.motion.path_file=path_malformed.csv", "time={dt: 0.1, steps: 5}"});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file + ":4:3: " + field + ": got 'abc' in column 'x'"), std::string::npos)
        << e.what();
  }
}

TEST(CaseParserErrors, PathFileHeaderAndSize) {
  const std::string field = "bodies[0].motion.path_file";
  std::vector<InputProblem> p = path_file_problems("path_bad_header.csv");
  expect_at(find_problem(p, field, "unknown column 'tme', did you mean 'time'?"), 1, 1, fixture("path_bad_header.csv"));
  expect_at(find_problem(p, field, "unknown column 'roll', did you mean 'roll_deg'?"), 1, 11,
            fixture("path_bad_header.csv"));
  EXPECT_EQ(p.size(), 2u) << dump(p);  // the rows are not read without a valid header

  p = path_file_problems("path_one_row.csv");
  expect_at(find_problem(p, field, "got 1 data row, expected at least 2 (a path needs a start and an end)"), 1, 1,
            fixture("path_one_row.csv"));
  EXPECT_EQ(p.size(), 1u) << dump(p);

  p = path_file_problems("path_no_header.csv");
  expect_at(find_problem(p, field, "got '0,0,0,0' as the first line, expected a header line: time,x,y,z"), 1, 1,
            fixture("path_no_header.csv"));
  EXPECT_EQ(p.size(), 1u) << dump(p);

  p = path_file_problems("path_missing_column.csv");
  expect_at(find_problem(p, field, "missing column 'y' (the header needs time, x, y, z)"), 1, 1,
            fixture("path_missing_column.csv"));
  EXPECT_EQ(p.size(), 1u) << dump(p);

  p = path_file_problems("path_many_problems.csv");  // 15 bad rows: 10 shown, then a count
  EXPECT_EQ(p.size(), 11u) << dump(p);
  expect_at(find_problem(p, field, "5 more problems in this file not shown"), 12, 0, fixture("path_many_problems.csv"));

  p = path_file_problems("no_such_path.csv");
  expect_at(
      find_problem(p, field, "path file '" + fixture("no_such_path.csv") + "' not found (got 'no_such_path.csv';"), 0,
      0, "--set");
  EXPECT_EQ(p.size(), 1u) << dump(p);
}

TEST(CaseParserErrors, PathFileProblemsComeAfterTheCaseFile) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
bodies:
  - name: a
    motion: {path_file: path_nonmonotonic.csv}
    geometry: {type: sphere, radius: -1}
time: {dt: 0.1, steps: 10}
)"));
  ASSERT_EQ(p.size(), 3u) << dump(p);
  expect_at(p[0], 5, 38);  // the case file first, then the table, in line order
  expect_at(p[1], 4, 1, fixture("path_nonmonotonic.csv"));
  expect_at(p[2], 5, 1, fixture("path_nonmonotonic.csv"));
}

TEST(CaseParserErrors, RotationProblems) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [10, 0, 0]
bodies:
  - name: a
    motion:
      rotation: {rate_deg_s: 10, rpm: 100}
    geometry: {type: sphere, radius: 1}
  - name: b
    motion:
      rotation: {rpm: 100, axis: [0, 0, 0], pont: [0, 0, 0]}
    geometry: {type: sphere, radius: 1}
  - name: c
    motion:
      rotation: {axis: [1, 0, 0]}
    geometry: {type: sphere, radius: 1}
time: {dt: 0.1, steps: 10}
)"));
  expect_at(
      find_problem(p, "bodies[0].motion.rotation.rpm", "give either 'rate_deg_s' or 'rpm' (1 rpm = 6 deg/s), not both"),
      6, 39);
  expect_at(find_problem(p, "bodies[1].motion.rotation.axis",
                         "got a list [0, 0, 0], expected a non-zero direction (it is scaled to unit length)"),
            10, 34);
  find_problem(p, "bodies[1].motion.rotation.pont", "did you mean 'point'?");
  expect_at(find_problem(p, "bodies[2].motion.rotation", "missing required key 'rate_deg_s' or 'rpm' (the spin rate)"),
            14, 17);
  EXPECT_EQ(p.size(), 4u) << dump(p);
}

TEST(CaseParserErrors, OscillationProblems) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [10, 0, 0]
bodies:
  - name: a
    motion:
      oscillations:
        - {kind: plunge, amplitude: 1, frequency_hz: 1}
        - {kind: pich, amplitude_deg: 1, frequency_hz: 1}
        - {kind: heave, amplitude: 0.1, frequency_hz: 0}
        - {kind: pitch, amplitude: 3, frequency_hz: -2, axis: [0, 0, 0]}
        - {amplitude: 1}
    geometry: {type: sphere, radius: 1}
  - name: b
    motion: {oscillations: {kind: heave}}
    geometry: {type: sphere, radius: 1}
time: {dt: 0.1, steps: 10}
)"));
  expect_at(find_problem(p, "bodies[0].motion.oscillations[0].kind",
                         "got 'plunge', expected an oscillation kind, one of: heave, pitch"),
            7, 18);
  find_problem(p, "bodies[0].motion.oscillations[1].kind", "(did you mean 'pitch'?)");
  expect_at(find_problem(p, "bodies[0].motion.oscillations[2].frequency_hz", "got 0, expected > 0 [Hz]"), 9, 55);
  find_problem(p, "bodies[0].motion.oscillations[3].frequency_hz", "got -2, expected > 0 [Hz]");
  find_problem(p, "bodies[0].motion.oscillations[3].amplitude",
               "unknown key 'amplitude' for kind 'pitch', did you mean 'amplitude_deg'?");
  find_problem(p, "bodies[0].motion.oscillations[3]", "missing required key 'amplitude_deg'");
  find_problem(p, "bodies[0].motion.oscillations[3].axis", "expected a non-zero direction");
  find_problem(p, "bodies[0].motion.oscillations[4]", "missing required key 'kind' (one of: heave, pitch)");
  expect_at(
      find_problem(p, "bodies[1].motion.oscillations", "got a map {kind: heave}, expected a list of oscillations"), 14,
      28);
  EXPECT_EQ(p.size(), 9u) << dump(p);
}

TEST(CaseParserErrors, MotionOfASteadyCase) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: s
freestream: [10, 0, 0]
bodies:
  - name: a
    motion:
      rotation: {rpm: 100}
      oscillations: [{kind: heave, amplitude: 0.1, frequency_hz: 1}]
    geometry: {type: sphere, radius: 1}
  - name: b
    motion:
      path: [{time: 0, position: [0, 5, 0]}, {time: 1, position: [1, 5, 0]}]
      rotation: {rpm: 0}
    geometry: {type: sphere, radius: 1}
)"));
  expect_at(
      find_problem(p, "bodies[0].motion.rotation", "a rotation needs an unsteady run: add a 'time' map (dt and steps)"),
      6, 17);
  expect_at(find_problem(p, "bodies[0].motion.oscillations", "an oscillation needs an unsteady run"), 7, 21);
  expect_at(find_problem(p, "bodies[1].motion.path", "a path needs an unsteady run"), 11, 13);
  EXPECT_EQ(p.size(), 3u) << dump(p);  // a zero rotation rate is no motion
}

TEST(CaseParserErrors, TimeProblems) {
  auto time_problems = [](const std::string& time) { return problems_of(kSphere + "time: " + time + "\n"); };
  std::vector<InputProblem> p = time_problems("{dt: 0, steps: 0}");
  expect_at(find_problem(p, "time.dt", "got 0, expected > 0 [s]"), 8, 12);
  expect_at(find_problem(p, "time.steps", "got 0, expected an integer >= 1"), 8, 22);
  EXPECT_EQ(p.size(), 2u) << dump(p);
  p = time_problems("{dt: -0.1, steps: 2.5, start: impulse, start_rows: 0}");
  find_problem(p, "time.dt", "got -0.1, expected > 0 [s]");
  find_problem(p, "time.steps", "got '2.5', expected an integer");
  find_problem(p, "time.start", "got 'impulse', expected one of: impulsive, steady (did you mean 'impulsive'?)");
  find_problem(p, "time.start_rows", "got 0, expected an integer >= 1");
  EXPECT_EQ(p.size(), 4u) << dump(p);
  p = time_problems("{dt: 0.1, end_time: 1.05}");
  expect_at(
      find_problem(p, "time.end_time",
                   "got 1.05, expected a whole number of time steps of dt = 0.1 s (it is 10.5 steps), or give 'steps'"),
      8, 27);
  EXPECT_EQ(p.size(), 1u) << dump(p);
  p = time_problems("{dt: 0.1, end_time: 0.01}");
  find_problem(p, "time.end_time", "(it is 0.1 steps)");
  p = time_problems("{dt: 0.1, steps: 10, end_time: 1}");
  find_problem(p, "time.end_time", "give either 'steps' or 'end_time' (= steps x dt), not both");
  EXPECT_EQ(p.size(), 1u) << dump(p);
  p = time_problems("{dt: 0.1, stesp: 10}");
  find_problem(p, "time.stesp", "did you mean 'steps'?");
  expect_at(find_problem(p, "time", "missing required key 'steps' (or 'end_time')"), 8, 7);
  EXPECT_EQ(p.size(), 2u) << dump(p);
  p = time_problems("");
  expect_at(find_problem(p, "time", "missing required key 'dt'"), 8, 1);
}

TEST(CaseParserErrors, WakeProblems) {
  const std::vector<InputProblem> p =
      problems_of(kSphere + "wake: {rollup: fre, shed_fraction: 0, core: soft, core_radius: -1, cor: 1}\n");
  find_problem(p, "wake.rollup", "got 'fre', expected one of: free, frozen (did you mean 'free'?)");
  expect_at(find_problem(p, "wake.shed_fraction", "got 0, expected in (0, 1]"), 8, 36);
  find_problem(p, "wake.core", "got 'soft', expected one of: cutoff, smooth");
  find_problem(p, "wake.core_radius", "got -1, expected >= 0 [m]");
  find_problem(p, "wake.cor", "did you mean 'core'?");
  EXPECT_EQ(p.size(), 5u) << dump(p);
  const std::vector<InputProblem> q = problems_of(kSphere, {"wake.shed_fraction=1.5"});
  expect_at(find_problem(q, "wake.shed_fraction", "got 1.5, expected in (0, 1]"), 0, 0, "--set");
}

TEST(CaseParserErrors, OwnWakeAndMergeOptions) {
  const std::vector<InputProblem> p = problems_of(kSphere + "wake: {own_potential_rows: 2, merge_after: 1}\n");
  find_problem(p, "wake.own_potential_rows", "got 2, expected 0 (off) or an integer >= 4");
  find_problem(p, "wake.merge_after", "got 1, expected 0 (off) or an integer >= 2 (the newest rows stay as shed)");
  EXPECT_EQ(p.size(), 2u) << dump(p);
  const std::vector<InputProblem> q = problems_of(kSphere + "wake: {own_potential_rows: 12, merge_after: 12}\n");
  find_problem(q, "wake.merge_after",
               "got 12, expected 0 or more than wake.own_potential_rows (12): rows are merged only after they act in "
               "velocity form");
  EXPECT_EQ(q.size(), 1u) << dump(q);
  const case_file::CaseFile ok = parse(kSphere + "wake: {own_potential_rows: 12, merge_after: 24}\n");
  EXPECT_EQ(ok.input.wake.merge_after, 24);
  EXPECT_EQ(parse(ok.resolved_yaml).input.wake.merge_after, 24);
}

TEST(CaseParserErrors, OutputProblems) {
  const std::vector<InputProblem> p = problems_of(kSphere + yaml(R"(
output:
  snapshot_every: 0
  section_loads: sometimes
  probes:
    - {name: p1, body: bal, point: [0, 0, 1]}
    - {name: p1, body: ball, point: [0, 0]}
    - {name: "p 3", body: ball}
)"));
  expect_at(find_problem(p, "output.snapshot_every", "got 0, expected an integer >= 1"), 9, 19);
  find_problem(p, "output.section_loads", "got 'sometimes', expected true or false");
  expect_at(
      find_problem(p, "output.probes[0].body", "got 'bal', expected the name of a body: ball (did you mean 'ball'?)"),
      12, 24);
  expect_at(find_problem(p, "output.probes[1].name", "duplicate probe name 'p1' (first at line 12)"), 13, 14);
  find_problem(p, "output.probes[1].point", "expected a list of 3 numbers [m]");
  find_problem(p, "output.probes[2].name", "got 'p 3', expected a name of letters");
  find_problem(p, "output.probes[2]", "missing required key 'point'");
  EXPECT_EQ(p.size(), 7u) << dump(p);
}

TEST(CaseParser, TrimDefaultsAndResolvedRoundTrip) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: trimmed
bodies:
  - name: wing
    placement: {attitude_deg: [0, 2, 0]}
    motion: {velocity: [-10, 0, 0]}
    trim: {target_cl: 0.38}
    geometry: {type: wing, span: 6, chord: 1}
  - name: other
    motion: {velocity: [-10, 0, 0]}
    placement: {position: [0, 20, 0]}
    trim: {target_cl: -0.2, tolerance: 1e-5, max_solves: 6}
    geometry: {type: wing, span: 6, chord: 1}
  - name: free
    motion: {velocity: [-10, 0, 0]}
    placement: {position: [0, 40, 0]}
    geometry: {type: wing, span: 6, chord: 1}
)"));
  ASSERT_EQ(spec.input.bodies.size(), 3u);
  const solver::TrimSpec& t0 = spec.input.bodies[0].trim;
  EXPECT_TRUE(t0.enabled);
  EXPECT_EQ(t0.target_cl, 0.38);
  EXPECT_EQ(t0.tolerance, 1e-4);
  EXPECT_EQ(t0.max_solves, 10);
  const solver::TrimSpec& t1 = spec.input.bodies[1].trim;
  EXPECT_TRUE(t1.enabled);
  EXPECT_EQ(t1.target_cl, -0.2);
  EXPECT_EQ(t1.tolerance, 1e-5);
  EXPECT_EQ(t1.max_solves, 6);
  EXPECT_FALSE(spec.input.bodies[2].trim.enabled);
  // The resolved case keeps every trim key and reads back to the same values.
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  for (std::size_t b = 0; b < 3; ++b) {
    EXPECT_EQ(again.input.bodies[b].trim.enabled, spec.input.bodies[b].trim.enabled) << b;
    EXPECT_EQ(again.input.bodies[b].trim.target_cl, spec.input.bodies[b].trim.target_cl) << b;
    EXPECT_EQ(again.input.bodies[b].trim.tolerance, spec.input.bodies[b].trim.tolerance) << b;
    EXPECT_EQ(again.input.bodies[b].trim.max_solves, spec.input.bodies[b].trim.max_solves) << b;
  }
  EXPECT_EQ(spec.resolved_yaml.find("trim", spec.resolved_yaml.find("name: free")), std::string::npos)
      << "an untrimmed body writes no trim map:\n"
      << spec.resolved_yaml;
  // --set reaches the trim keys like any other.
  const case_file::CaseFile set = parse(spec.resolved_yaml, {"bodies.0.trim.target_cl=0.5"});
  EXPECT_EQ(set.input.bodies[0].trim.target_cl, 0.5);
}

TEST(CaseParserErrors, TrimProblems) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: t
time: {dt: 0.1, steps: 2}
bodies:
  - name: a
    motion: {velocity: [-10, 0, 0]}
    trim: {target_cl: .nan, tolerance: 0, max_solves: 1, target: 2}
    geometry: {type: wing, span: 6, chord: 1}
  - name: b
    parent: a
    placement: {position: [0, 10, 0]}
    trim: {target_cl: 0.3}
    geometry: {type: wing, span: 6, chord: 1}
  - name: c
    motion:
      path: [{time: 0, position: [0, 20, 0]}, {time: 1, position: [-10, 20, 0]}]
    trim: {target_cl: 0.3}
    geometry: {type: wing, span: 6, chord: 1}
  - name: d
    placement: {position: [0, 30, 0]}
    motion:
      velocity: [-10, 0, 0]
      oscillations: [{kind: heave, amplitude: 0.1, frequency_hz: 1}]
    trim: {target_cl: 0.3}
    geometry: {type: wing, span: 6, chord: 1}
  - name: e
    placement: {position: [0, 40, 0]}
    motion: {velocity: [-10, 0, 0]}
    trim: {tolerance: 1e-3}
    geometry: {type: wing, span: 6, chord: 1}
)"));
  expect_at(find_problem(p, "bodies[0].trim.target_cl", "got .nan, expected a finite number"), 6, 23);
  find_problem(p, "bodies[0].trim.tolerance", "got 0, expected > 0");
  find_problem(p, "bodies[0].trim.max_solves", "got 1, expected an integer >= 2");
  find_problem(p, "bodies[0].trim.target", "unknown key 'target'");
  expect_at(find_problem(p, "bodies[1].trim", "a body with 'parent' cannot be trimmed"), 11, 11);
  find_problem(p, "bodies[2].trim", "a body with a path cannot be trimmed");
  find_problem(p, "bodies[3].trim", "a rotating or oscillating body cannot be trimmed");
  find_problem(p, "bodies[4].trim", "missing required key 'target_cl'");
  EXPECT_EQ(p.size(), 8u) << dump(p);
}

TEST(CaseParserErrors, FreeFlightProblems) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: f
time: {dt: 0.1, steps: 2}
bodies:
  - name: a
    motion:
      velocity: [-10, 0, 0]
      free: {mass: 0, cg: [0, 0, 0], inertia: {Ixx: 1, Iyy: 1, Izz: 1}, dof: [roll, bank], spin: 1}
    geometry: {type: wing, span: 6, chord: 1}
  - name: b
    parent: a
    placement: {position: [0, 10, 0]}
    motion:
      free: {mass: 1, cg: [0, 0, 0], inertia: {Ixx: 1, Iyy: 1, Izz: 3}}
    geometry: {type: wing, span: 6, chord: 1}
  - name: c
    placement: {position: [0, 20, 0]}
    motion:
      rotation: {rpm: 60}
      free: {mass: 1, inertia: {Ixx: 1, Iyy: -1, Izz: 1}}
    geometry: {type: wing, span: 6, chord: 1}
  - name: d
    placement: {position: [0, 30, 0]}
    motion:
      free: {mass: 1, cg: [0, 0, 0], inertia: {Izz: 1}}
    geometry: {type: wing, span: 6, chord: 1}
)"));
  expect_at(find_problem(p, "bodies[0].motion.free.mass", "got 0, expected > 0 [kg]"), 7, 20);
  find_problem(p, "bodies[0].motion.free.dof", "got 'bank' in the list, expected 'all' or a list of the free degrees");
  find_problem(p, "bodies[0].motion.free.spin", "unknown key 'spin'");
  for (const char* body : {"bodies[0]", "bodies[1]", "bodies[2]", "bodies[3]"})
    find_problem(p, std::string(body) + ".motion.free", "missing 'reference.density'");
  expect_at(find_problem(p, "bodies[1].motion.free", "a body with 'parent' cannot be free"), 13, 13);
  find_problem(p, "bodies[1].motion.free.inertia", "principal moment");
  find_problem(p, "bodies[2].motion.free", "missing required key 'cg'");
  find_problem(p, "bodies[2].motion.free", "a rotating or oscillating body cannot be free");
  find_problem(p, "bodies[3].motion.free.inertia", "missing required key 'Ixx'");
  find_problem(p, "bodies[3].motion.free.inertia", "missing required key 'Iyy'");
  EXPECT_EQ(p.size(), 13u) << dump(p);

  // Free flight needs time steps, and is accepted with a stated density.
  const std::string steady = yaml(R"(
name: f
reference: {density: 1.2}
bodies:
  - name: a
    motion: {velocity: [-10, 0, 0], free: {mass: 2, cg: [0.25, 0, 0], inertia: {Ixx: 2, Iyy: 2, Izz: 3, Ixz: 0.1}}}
    geometry: {type: wing, span: 6, chord: 1}
)");
  find_problem(problems_of(steady), "bodies[0].motion.free", "free flight needs an unsteady run");
  const case_file::CaseFile ok = parse(steady + "time: {dt: 0.1, steps: 2}\n");
  const solver::FreeFlightSpec& f = ok.input.bodies[0].free;
  EXPECT_TRUE(f.enabled);
  EXPECT_EQ(f.inertia(0, 2), -0.1) << "the tensor carries the product of inertia with its minus sign";
  EXPECT_EQ(f.gravity, 9.80665);
  EXPECT_EQ(ok.input.time.coupling.iterations, 0) << "the explicit coupling unless asked";

  // The sub-iteration: its two keys, their ranges, and a free body to couple.
  const case_file::CaseFile iterated = parse(steady + "time: {dt: 0.1, steps: 2, coupling: {iterations: 4}}\n");
  EXPECT_EQ(iterated.input.time.coupling.iterations, 4);
  EXPECT_EQ(iterated.input.time.coupling.tolerance, 1e-6);
  const std::vector<InputProblem> bad =
      problems_of(steady + "time: {dt: 0.1, steps: 2, coupling: {iterations: 101, tolerance: 1, passes: 2}}\n");
  find_problem(bad, "time.coupling.iterations", "got 101, expected at most 100");
  find_problem(bad, "time.coupling.tolerance", "got 1, expected < 1");
  find_problem(bad, "time.coupling.passes", "unknown key 'passes'");
  EXPECT_EQ(bad.size(), 3u) << dump(bad);
  const std::vector<InputProblem> none =
      problems_of(kSphere + "time: {dt: 0.1, steps: 2, coupling: {iterations: 2}}\n");
  find_problem(none, "time.coupling", "needs a free body (motion.free); no body of this case is free");
  EXPECT_EQ(none.size(), 1u) << dump(none);
}

TEST(CaseParserErrors, BadVelocityMode) {
  const std::vector<InputProblem> p = problems_of(kSphere + "reference: {velocity_mode: panel}\n");
  expect_at(find_problem(p, "reference.velocity_mode", "got 'panel', expected one of: body, local"), 8, 28);
  EXPECT_EQ(p.size(), 1u) << dump(p);
}

TEST(CaseParserErrors, MissingCaseFileIsAnIoError) {
  EXPECT_THROW((void)case_file::load_case(kFixtures + "/no_such_case.yaml"), IoError);
}

}  // namespace
}  // namespace upanel

namespace upanel {
namespace {

TEST(CaseParserValidation, ReferenceCurvesAreReadResolvedAndChecked) {
  const std::string base = std::string(UPANEL_SOURCE_DIR) + "/cases/03_wagner";
  const case_file::CaseFile spec = case_file::load_case(base + "/case.yaml");
  ASSERT_EQ(spec.validation.size(), 1u);
  const case_file::ValidationSpec& v = spec.validation.front();
  EXPECT_EQ(v.against, "wing.CL");
  EXPECT_TRUE(v.normalise_by_steady);
  EXPECT_DOUBLE_EQ(v.x_scale, 2.0);
  EXPECT_DOUBLE_EQ(v.tolerance, 0.03);
  EXPECT_EQ(v.reference, (std::filesystem::path(base) / "wagner.csv").lexically_normal().string());
  // The resolved case reads back to the same curve.
  const case_file::CaseFile again = case_file::parse_case(spec.resolved_yaml, "resolved.yaml");
  ASSERT_EQ(again.validation.size(), 1u);
  EXPECT_EQ(again.validation.front().reference, v.reference);
  EXPECT_DOUBLE_EQ(again.validation.front().x_max, v.x_max);
}

TEST(CaseParserValidation, FlightCurvesNameAFreeBodyAndAColumnOfFlightCsv) {
  // The shipped roll-subsidence case compares flight.csv's p of its free wing with a prediction.
  const std::string base = std::string(UPANEL_SOURCE_DIR) + "/cases/06_roll_subsidence";
  const case_file::CaseFile spec = case_file::load_case(base + "/case.yaml");
  ASSERT_EQ(spec.validation.size(), 1u);
  EXPECT_EQ(spec.validation[0].against, "flight:wing.p");
  EXPECT_EQ(spec.validation[0].reference_x.size(), 91u) << "t = 0, 0.05, ..., 4.5 s";
  EXPECT_DOUBLE_EQ(spec.validation[0].x_min, 0.5);

  // A body that is not free, a typo, a column flight.csv does not have, no column at all, and a
  // steady solve to normalise by: each an error at its key, saying what is expected.
  const std::string free_wing = yaml(R"(
name: f
reference: {density: 1.2}
time: {dt: 0.1, steps: 2}
bodies:
  - name: wing
    motion: {velocity: [-10, 0, 0], free: {mass: 2, cg: [0.25, 0, 0], inertia: {Ixx: 2, Iyy: 2, Izz: 3}}}
    geometry: {type: wing, span: 6, chord: 1}
  - name: ball
    placement: {position: [0, 20, 0]}
    geometry: {type: sphere, radius: 1}
validation:
  - {name: a, reference: missing.csv, x_column: t, y_column: p, against: "flight:wng.p"}
  - {name: b, reference: missing.csv, x_column: t, y_column: p, against: "flight:ball.p"}
  - {name: c, reference: missing.csv, x_column: t, y_column: p, against: "flight:wing.roll_rate"}
  - {name: d, reference: missing.csv, x_column: t, y_column: p, against: "flight:wing"}
  - {name: e, reference: missing.csv, x_column: t, y_column: p, against: "flight:wing.p", normalise: steady}
  - {name: f, reference: missing.csv, x_column: t, y_column: p, against: "flight:wing.roll_deg"}
)");
  const std::vector<InputProblem> p = problems_of(free_wing);
  expect_at(find_problem(p, "validation[0].against",
                         "got 'flight:wng.p', expected flight:BODY.COLUMN with BODY a free body (motion.free): wing "
                         "(did you mean 'wing'?)"),
            12, 74);
  find_problem(p, "validation[1].against",
               "got 'flight:ball.p', expected flight:BODY.COLUMN with BODY a free body (motion.free): wing");
  find_problem(p, "validation[2].against",
               "got 'flight:wing.roll_rate', expected flight:BODY.COLUMN with COLUMN a column of flight.csv: x, y, z, "
               "vx, vy, vz, qw, qx, qy, qz, p, q, r, roll_deg, pitch_deg, yaw_deg, nx, ny, nz, Fx, Fy, Fz, L, M, N");
  find_problem(p, "validation[3].against",
               "got 'flight:wing', expected flight:BODY.COLUMN with BODY a free body (motion.free): wing and COLUMN "
               "a column of flight.csv: x, y, z,");
  find_problem(p, "validation[4].normalise", "a steady solve has no free flight to divide by");
  for (const InputProblem& q : p) {
    EXPECT_NE(q.field, "validation[4].against") << "flight:wing.p is a curve of the case: " << q.message;
    EXPECT_NE(q.field, "validation[5].against") << "flight:wing.roll_deg is a curve of the case: " << q.message;
  }
  // A case without free bodies says so.
  const std::vector<InputProblem> none = problems_of(kSphere + yaml(R"(
validation:
  - {name: a, reference: missing.csv, x_column: t, y_column: p, against: "flight:ball.p"}
)"));
  find_problem(none, "validation[0].against", "with BODY a free body (motion.free) (the case has none)");
}

TEST(CaseParserValidation, ReferenceTableIsReadWhenTheCaseIs) {
  // The shipped Wagner table: every row read, x increasing (its first row is phi(0)).
  const case_file::CaseFile wagner =
      case_file::load_case(std::string(UPANEL_SOURCE_DIR) + "/cases/03_wagner/case.yaml");
  const case_file::ValidationSpec& w = wagner.validation.front();
  ASSERT_GE(w.reference_x.size(), 10u);
  EXPECT_EQ(w.reference_x.size(), w.reference_y.size());
  EXPECT_EQ(w.reference_x.front(), 0.0);
  EXPECT_EQ(w.reference_y.front(), 0.5);  // phi(0) = 1/2

  // Bad tables are bad input at parse time, at the file's line and column.
  const fs::path dir = fs::temp_directory_path() / "upanel_case_parser_reference_test";
  fs::create_directories(dir);
  auto problems_with_table = [&](const std::string& table) {
    std::ofstream(dir / "ref.csv") << table;
    return problems_of(R"(name: v
bodies:
  - name: s
    motion: {velocity: [-1, 0, 0]}
    geometry: {type: sphere, radius: 1}
validation:
  - name: c
    reference: )" + (dir / "ref.csv").string() +
                       R"(
    x_column: s
    y_column: phi
    against: s.CL
)");
  };
  const std::string ref = (dir / "ref.csv").string();
  std::vector<InputProblem> p = problems_with_table("# comment\ns,phi\n0,0.5\n1,abc\n");
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].file, ref);
  EXPECT_EQ(p[0].line, 4);
  EXPECT_EQ(p[0].column, 3);
  EXPECT_NE(p[0].message.find("'abc' is not a number"), std::string::npos) << p[0].message;

  p = problems_with_table("s,psi\n0,0.5\n1,0.6\n");
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].line, 1);
  EXPECT_EQ(p[0].field, "validation[0].y_column");
  EXPECT_NE(p[0].message.find("got 'phi', expected a column of the header: s, psi"), std::string::npos) << p[0].message;

  p = problems_with_table("s,phi\n0,0.5\n2,0.6\n1,0.7\n");
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].line, 4);
  EXPECT_NE(p[0].message.find("got 1, expected > 2"), std::string::npos) << p[0].message;

  p = problems_with_table("s,phi\n0,0.5\n1,inf\n");
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_EQ(p[0].line, 3);
  EXPECT_NE(p[0].message.find("expected a finite number"), std::string::npos) << p[0].message;

  p = problems_with_table("s,phi\n0,0.5\n");
  ASSERT_EQ(p.size(), 1u) << dump(p);
  EXPECT_NE(p[0].message.find("got 1 data row(s), expected at least 2"), std::string::npos) << p[0].message;
  fs::remove_all(dir);
}

TEST(CaseParserValidation, MissingReferenceAndBadNormaliseAreReported) {
  const std::string text = R"(name: v
bodies:
  - name: s
    motion: {velocity: [-1, 0, 0]}
    geometry: {type: sphere, radius: 1}
validation:
  - name: c
    reference: no_such.csv
    x_column: s
    y_column: phi
    against: s.CL
    normalise: always
)";
  try {
    (void)case_file::parse_case(text, "v.yaml", "/tmp");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("v.yaml:8:"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such.csv' not found"), std::string::npos) << what;
    EXPECT_NE(what.find("v.yaml:12:"), std::string::npos) << what;
    EXPECT_NE(what.find("always"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace upanel

// ============================================================================ rotors

namespace upanel {
namespace {

/// Rotation of a placement's attitude, child to parent (docs/case-format.md conventions).
Eigen::Matrix3d attitude_matrix(const Eigen::Vector3d& deg) {
  const double k = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(deg.z() * k, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg.y() * k, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg.x() * k, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Blade placements are composed rotations turned into angles and back: round-off only.
constexpr double kRotationTolerance = 1e-12;

const std::string kHoverRotor = yaml(R"(
name: hover
bodies:
  - name: rotor
    motion:
      rotation: {rpm: 600, axis: [0, 0, 1]}
    reference: {velocity_mode: local}
    geometry:
      type: rotor
      blades: 4
      radius: 2
      root_cutout: 0.2
      chord: 0.15
      twist_deg: 13
      collective_deg: 8
      airfoil: "0012"
time: {dt: 0.005, steps: 4}
)");

TEST(CaseParserRotor, BladesTwistCollectiveAzimuthAndReference) {
  const case_file::CaseFile spec = parse(kHoverRotor);
  ASSERT_EQ(spec.input.bodies.size(), 1u);
  const solver::BodySpec& body = spec.input.bodies[0];
  ASSERT_EQ(body.components.size(), 4u);
  const double radius = 2.0, root = 0.4, chord = 0.15;
  for (int k = 0; k < 4; ++k) {
    const solver::ComponentSpec& b = body.components[static_cast<std::size_t>(k)];
    EXPECT_EQ(b.name, "blade" + std::to_string(k + 1));
    EXPECT_EQ(b.kind, solver::ComponentSpec::Kind::Wing);
    EXPECT_FALSE(b.wing.mirror);
    ASSERT_EQ(b.wing.stations.size(), 2u);
    const geometry::WingStation& r0 = b.wing.stations.front();
    const geometry::WingStation& r1 = b.wing.stations.back();
    EXPECT_NEAR(r0.y, root, kFormulaTolerance);
    EXPECT_EQ(r1.y, radius);
    EXPECT_EQ(r0.x_le, -0.25 * chord);  // quarter chord on the pitch axis
    EXPECT_EQ(r0.chord, chord);
    // theta(r) = collective + twist (0.75 R - r) / (R - r_root): 13 deg more at the root than the tip.
    const double expected_root = 8.0 + 13.0 * (0.75 * radius - root) / (radius - root);
    const double expected_tip = 8.0 + 13.0 * (0.75 * radius - radius) / (radius - root);
    EXPECT_NEAR(r0.twist_deg, expected_root, kFormulaTolerance);
    EXPECT_NEAR(r1.twist_deg, expected_tip, kFormulaTolerance);
    EXPECT_NEAR(r0.twist_deg - r1.twist_deg, 13.0, kFormulaTolerance);
    // Blade k at azimuth (k - 1) 90 deg from +y, counted with the (ccw) rotation.
    const Eigen::Matrix3d expected =
        Eigen::AngleAxisd(k * std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((attitude_matrix(b.placement.attitude_deg) - expected).norm(), kRotationTolerance) << b.name;
  }
  // Disk reference values: C_T uses R = span / 2.
  EXPECT_NEAR(body.reference.area, std::numbers::pi * radius * radius, kFormulaTolerance);
  EXPECT_EQ(body.reference.span, 2.0 * radius);
  EXPECT_NEAR(body.reference.chord, chord, kFormulaTolerance);
  expect_same(body.reference.moment_point, Eigen::Vector3d::Zero(), "moment point at the hub");
  // The resolved case keeps the rotor form and parses back to the same blades.
  EXPECT_NE(spec.resolved_yaml.find("type: rotor"), std::string::npos) << spec.resolved_yaml;
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  expect_same_case(spec, again);
  EXPECT_EQ(spec.resolved_yaml, again.resolved_yaml);
}

/// Leading edge minus trailing edge of blade `b`'s mid-span section, and the kinematic velocity
/// of its mid-chord point, both in the body frame: a blade must move leading edge first.
std::pair<Eigen::Vector3d, Eigen::Vector3d> le_direction_and_velocity(const solver::BodySpec& body, std::size_t b) {
  const solver::ComponentSpec& c = body.components[b];
  geometry::WingSpec w = c.wing;
  w.chordwise_panels = 4;
  w.spanwise_panels = 2;
  const geometry::PanelMesh m = geometry::make_wing(w);
  const Eigen::Index mid = 2 * w.chordwise_panels;  // edge j = 1 (mid span): vertex k = 0 TE, k = nc LE
  const Eigen::Matrix3d rot = attitude_matrix(c.placement.attitude_deg);
  const Eigen::Vector3d te = rot * m.vertices.row(mid).transpose() + c.placement.position;
  const Eigen::Vector3d le = rot * m.vertices.row(mid + w.chordwise_panels).transpose() + c.placement.position;
  const Eigen::Vector3d omega = body.motion.rotation_rate_deg_s * body.motion.rotation_axis;
  return {le - te, omega.cross(0.5 * (le + te) - body.motion.rotation_point)};
}

TEST(CaseParserRotor, BothSensesMoveLeadingEdgeFirstWithThrustUp) {
  for (const bool cw : {false, true}) {
    const std::vector<std::string> sets =
        cw ? std::vector<std::string>{"bodies.0.geometry.direction=cw", "bodies.0.motion.rotation.rpm=-600"}
           : std::vector<std::string>{};
    const case_file::CaseFile spec = parse(kHoverRotor, sets);
    const solver::BodySpec& body = spec.input.bodies[0];
    for (std::size_t b = 0; b < body.components.size(); ++b) {
      const auto [le, v] = le_direction_and_velocity(body, b);
      EXPECT_GT(le.normalized().dot(v.normalized()), 0.9) << (cw ? "cw " : "ccw ") << body.components[b].name;
      // Positive pitch: the leading edge is above the trailing edge (thrust along +z).
      EXPECT_GT(le.z(), 0.0) << (cw ? "cw " : "ccw ") << body.components[b].name;
    }
    // Blade 1 lies along +y at azimuth 0 in both senses.
    const solver::ComponentSpec& b1 = body.components[0];
    const Eigen::Vector3d tip = attitude_matrix(b1.placement.attitude_deg) *
                                Eigen::Vector3d(0.0, cw ? b1.wing.stations.front().y : b1.wing.stations.back().y, 0.0);
    EXPECT_NEAR(tip.y(), 2.0, kRotationTolerance) << (cw ? "cw" : "ccw");
    // Blade 2 is a quarter turn further in the sense of rotation: -x for ccw, +x for cw.
    const solver::ComponentSpec& b2 = body.components[1];
    const Eigen::Vector3d axis2 =
        attitude_matrix(b2.placement.attitude_deg) * Eigen::Vector3d(0.0, cw ? -1.0 : 1.0, 0.0);
    EXPECT_NEAR(axis2.x(), cw ? 1.0 : -1.0, kRotationTolerance) << (cw ? "cw" : "ccw");
  }
}

TEST(CaseParserRotor, TiltedHubOnAComponentListAndChordStations) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: tilted
bodies:
  - name: rotor
    motion:
      rotation: {rate_deg_s: 1000, axis: [0.08715574274765817, 0, 0.9961946980917455], point: [0.5, 0, 1]}
    reference: {velocity: 50}
    components:
      - name: main
        placement: {position: [0.5, 0, 1], attitude_deg: [0, 5, 0]}
        geometry:
          type: rotor
          blades: 3
          radius: 1.5
          root_cutout: 0.25
          chord: [[0, 0.12], [0.5, 0.12], [1, 0.08]]
          twist_deg: 10
          collective_deg: 6
          azimuth_deg: 30
          spanwise_panels: 8
          chordwise_panels: 6
      - name: hub
        placement: {position: [0.5, 0, 1]}
        geometry: {type: sphere, radius: 0.2}
time: {dt: 0.01, steps: 2}
)"));
  const solver::BodySpec& body = spec.input.bodies[0];
  ASSERT_EQ(body.components.size(), 4u);
  EXPECT_EQ(body.components[3].name, "hub");
  const Eigen::Matrix3d hub = attitude_matrix(Eigen::Vector3d(0.0, 5.0, 0.0));
  for (int k = 0; k < 3; ++k) {
    const solver::ComponentSpec& b = body.components[static_cast<std::size_t>(k)];
    EXPECT_EQ(b.name, "blade" + std::to_string(k + 1));
    expect_same(b.placement.position, Eigen::Vector3d(0.5, 0.0, 1.0), b.name + " at the hub");
    const Eigen::Matrix3d expected =
        hub *
        Eigen::AngleAxisd((30.0 + 120.0 * k) * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((attitude_matrix(b.placement.attitude_deg) - expected).norm(), kRotationTolerance) << b.name;
    EXPECT_EQ(b.wing.spanwise_panels, 8);
    EXPECT_EQ(b.wing.chordwise_panels, 6);
    // Stations at the root, the inner chord station r/R = 0.5, and the tip.
    ASSERT_EQ(b.wing.stations.size(), 3u);
    EXPECT_EQ(b.wing.stations[0].y, 0.375);
    EXPECT_EQ(b.wing.stations[1].y, 0.75);
    EXPECT_EQ(b.wing.stations[2].y, 1.5);
    EXPECT_EQ(b.wing.stations[0].chord, 0.12);
    EXPECT_EQ(b.wing.stations[2].chord, 0.08);
    EXPECT_EQ(b.wing.stations[2].x_le, -0.02);
  }
  // Mean blade chord: blade area / (R - r_root); disk area pi R^2; moments about the hub.
  const double area = 0.12 * (0.75 - 0.375) + 0.5 * (0.12 + 0.08) * 0.75;
  EXPECT_NEAR(body.reference.chord, area / 1.125, kFormulaTolerance);
  EXPECT_NEAR(body.reference.area, std::numbers::pi * 2.25, kFormulaTolerance);
  expect_same(body.reference.moment_point, Eigen::Vector3d(0.5, 0.0, 1.0), "hub");
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParserRotor, RotorExampleInDocsParses) {
  // The rotor-on-a-fuselage example of docs/case-format.md must stay a valid case.
  const case_file::CaseFile spec = parse(doc_example("<!-- rotor-example -->"));
  ASSERT_EQ(spec.input.bodies.size(), 2u);
  const solver::BodySpec& rotor = spec.input.bodies[1];
  EXPECT_EQ(rotor.parent, "fuselage");
  ASSERT_EQ(rotor.components.size(), 4u);
  EXPECT_EQ(rotor.components[3].name, "blade4");
  EXPECT_EQ(rotor.reference.span, 10.0);
  expect_same_case(spec, parse(spec.resolved_yaml));
}

TEST(CaseParserRotorErrors, MissingAndOutOfRangeKeys) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: bad
bodies:
  - name: rotor
    reference: {velocity: 10}
    geometry: {type: rotor, radius: -1, root_cutout: 1, chord: [[0.3, 0.1], [0.9, 0.1]], direction: clockwise, twist: 3}
)"));
  find_problem(p, "bodies[0].geometry", "missing required key 'blades'");
  find_problem(p, "bodies[0].geometry", "missing required key 'collective_deg'");
  expect_at(find_problem(p, "bodies[0].geometry.radius", "got -1, expected > 0 [m]"), 5, 37);
  find_problem(p, "bodies[0].geometry.root_cutout", "got 1, expected in (0, 1) [fraction of radius]");
  find_problem(p, "bodies[0].geometry.chord[1][0]", "expected 1 (the chord law must reach the tip)");
  find_problem(p, "bodies[0].geometry.direction",
               "got 'clockwise', expected a sense of rotation seen from above, one of: ccw, cw");
  find_problem(p, "bodies[0].geometry.twist", "unknown key 'twist' for type 'rotor', did you mean 'twist_deg'?");
}

TEST(CaseParserRotorErrors, BladesOverlappingAtTheHubAndPitchOutOfRange) {
  std::vector<InputProblem> p = problems_of(kHoverRotor, {"bodies.0.geometry.root_cutout=0.03"});
  const InputProblem o = find_problem(p, "bodies[0].geometry.root_cutout", "neighbouring blades overlap at r = 0.06 m");
  EXPECT_EQ(o.file, "--set");
  p = problems_of(kHoverRotor, {"bodies.0.geometry.twist_deg=200"});
  find_problem(p, "bodies[0].geometry.twist_deg", "the pitch at the root is");
}

TEST(CaseParserRotorErrors, RotationMustBeAboutTheShaftInTheBuiltSense) {
  // Axis not the shaft.
  std::vector<InputProblem> p = problems_of(kHoverRotor, {"bodies.0.motion.rotation.axis=[1, 0, 0]"});
  find_problem(p, "bodies[0].motion.rotation.axis", "expected the shaft of rotor 'rotor', [0, 0, 1]");
  // Point off the shaft.
  p = problems_of(kHoverRotor, {"bodies.0.motion.rotation.point=[0.1, 0, 0]"});
  find_problem(p, "bodies[0].motion.rotation.point", "expected a point on the shaft of rotor 'rotor'");
  // Clockwise spin of a ccw rotor: reported at the rotation (no direction key in the file).
  p = problems_of(kHoverRotor, {"bodies.0.motion.rotation.rpm=-600"});
  const InputProblem d = find_problem(p, "bodies[0].motion.rotation.rpm", "the blades would move trailing edge first");
  EXPECT_NE(d.message.find("expected direction: cw or the opposite rate"), std::string::npos) << d.message;
  // The same with `axis: [0, 0, -1]` and a positive rate, and a direction key to point at.
  p = problems_of(kHoverRotor, {"bodies.0.motion.rotation.axis=[0, 0, -1]", "bodies.0.geometry.direction=ccw"});
  find_problem(p, "bodies[0].geometry.direction", "is built to turn ccw seen from above");
}

TEST(CaseParserRotorErrors, BladeNamesAndOneRotorPerBody) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: bad
bodies:
  - name: rotor
    reference: {velocity: 10}
    components:
      - name: r1
        geometry: &r {type: rotor, blades: 2, radius: 1, root_cutout: 0.2, chord: 0.1, collective_deg: 5}
      - name: r2
        geometry: *r
  - name: rotor2
    reference: {velocity: 10}
    components:
      - name: r
        geometry: *r
      - name: blade2
        geometry: {type: sphere, radius: 0.1}
)"));
  expect_at(find_problem(p, "bodies[0].components", "has 2 rotor components, expected at most 1"), 6, 7);
  find_problem(p, "bodies[1].components", "component name 'blade2' is also the name of a blade of rotor 'r'");
}

// ============================================================================ mesh files

TEST(CaseParserMesh, MeshFileScaledWithRemeshAndReference) {
  const case_file::CaseFile spec = parse(yaml(R"(
name: meshes
freestream: [5, 0, 0]
bodies:
  - name: box
    geometry:
      type: mesh
      file: ../meshes/cube.obj
      scale: 2
      remesh: {target_panels: 200, feature_angle_deg: 40, refine: [{box: [0, 0, 0, 1, 1, 1], factor: 2}]}
  - name: pod
    placement: {position: [0, 5, 0]}
    geometry: {type: fuselage, length: 4, max_radius: 0.4, nose_fraction: 0.2, tail_fraction: 0.4, remesh: {edge: 0.2}}
)"));
  const solver::ComponentSpec& box = spec.input.bodies[0].components[0];
  EXPECT_EQ(box.kind, solver::ComponentSpec::Kind::Mesh);
  EXPECT_EQ(box.mesh_file, (fs::path(kFixtures) / "../meshes/cube.obj").lexically_normal().string());
  EXPECT_EQ(box.mesh_scale, 2.0);
  EXPECT_TRUE(box.remesh);
  EXPECT_EQ(box.remesh_options.target_panels, 200);
  EXPECT_EQ(box.remesh_options.target_edge, 0.0);
  EXPECT_EQ(box.remesh_options.feature_angle_deg, 40.0);
  ASSERT_EQ(box.remesh_options.refine.size(), 1u);
  EXPECT_EQ(box.remesh_options.refine[0].factor, 2.0);
  expect_same(box.remesh_options.refine[0].hi, Eigen::Vector3d(1, 1, 1), "refine box");
  // The file is read when the body is built: 6 quads, triangulated on import, scaled by 2.
  solver::ComponentSpec raw = box;
  raw.remesh = false;
  const geometry::PanelMesh imported = solver::make_component_mesh(raw);
  EXPECT_EQ(imported.num_faces(), 12);
  EXPECT_EQ(imported.vertices.maxCoeff(), 2.0);
  // Reference of a mesh body, from its surface when built: length 2 along x, frontal area
  // pi (2/2)^2, volume centroid x = 1.
  const solver::BodySpec::FromSurface& from = spec.input.bodies[0].reference_from_surface;
  EXPECT_TRUE(from.area && from.chord && from.span && from.moment_point);
  EXPECT_FALSE(spec.input.bodies[1].reference_from_surface.any());
  const solver::ReferenceValues r = solver::build_body(spec.input.bodies[0]).reference;
  EXPECT_NEAR(r.chord, 2.0, kFormulaTolerance);
  EXPECT_NEAR(r.area, std::numbers::pi, kFormulaTolerance);
  EXPECT_NEAR(r.moment_point.x(), 1.0, kFormulaTolerance);
  const solver::ComponentSpec& pod = spec.input.bodies[1].components[0];
  EXPECT_EQ(pod.kind, solver::ComponentSpec::Kind::Revolution);
  EXPECT_TRUE(pod.remesh);
  EXPECT_EQ(pod.remesh_options.target_edge, 0.2);
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  expect_same_case(spec, again);
  EXPECT_EQ(spec.resolved_yaml, again.resolved_yaml);
}

TEST(CaseParserMeshErrors, FileProblemsAreAtTheFileKey) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: meshes
freestream: [5, 0, 0]
bodies:
  - name: a
    geometry: {type: mesh, file: missing.stl}
  - name: b
    geometry: {type: mesh, file: ../meshes/cube.obj, scale: 0}
  - name: c
    geometry:
      type: mesh
      file: ../meshes/open_cube.obj
  - name: d
    geometry:
      type: fuselage
      length: 4
      max_radius: 0.4
      nose_fraction: 0.2
      tail_fraction: 0.4
      remesh: {edge: 0.2, target_panels: 100, refine: [{box: [0, 0, 0, 1], factor: 2}, {box: [1, 0, 0, 0, 1, 1]}]}
)"));
  const InputProblem missing = find_problem(p, "bodies[0].geometry.file", "not found (got 'missing.stl'");
  expect_at(missing, 5, 34);
  find_problem(p, "bodies[1].geometry.scale", "got 0, expected > 0");
  find_problem(p, "bodies[3].geometry.remesh.edge", "give either 'target_panels' or 'edge'");
  find_problem(p, "bodies[3].geometry.remesh.refine[0].box", "expected 6 numbers");
  find_problem(p, "bodies[3].geometry.remesh.refine[1].box", "expected the min corner first");
  find_problem(p, "bodies[3].geometry.remesh.refine[1]", "missing required key 'factor'");
}

TEST(CaseParserMeshErrors, AFileThatCannotBeImportedIsReportedAtItsKeyWhenTheBodyIsBuilt) {
  // The parser checks that the file exists; the import's own message (an open surface) comes
  // when the body is built, located at the file key of the case.
  const case_file::CaseFile spec = parse(yaml(R"(
name: meshes
freestream: [5, 0, 0]
bodies:
  - name: c
    geometry:
      type: mesh
      file: ../meshes/open_cube.obj
)"));
  try {
    (void)solver::build_body(spec.input.bodies[0]);
    FAIL() << "an open surface is bad input";
  } catch (const InputError& e) {
    expect_at(find_problem(e.problems(), "bodies[0].geometry.file", "open_cube.obj': "), 7, 13);
  }
}

}  // namespace
}  // namespace upanel

namespace upanel {
namespace {

/// A fuselage with a rotor child (shaft tilted 10 deg about y, hub at (0.6, 0, 0.14) under a
/// parent placement), as cases/05_rotor_fuselage: the downwash disk is taken from the rotor.
const char* const kDownwashCase = R"(
name: dw
time: {dt: 0.001, steps: 2}
freestream: [7.5, 0, 0]
bodies:
  - name: fuselage
    reference: {velocity: 100}
    downwash: {rotor: rotor, thrust_coefficient: 0.0086}
    geometry: {type: fuselage, length: 2.0, max_radius: 0.0667, nose_fraction: 0.1, tail_fraction: 0.3, axial_panels: 12, azimuthal_panels: 8}
  - name: rotor
    parent: fuselage
    placement: {position: [0.6, 0, 0.14], attitude_deg: [0, 10, 0]}
    motion:
      rotation: {rpm: 2100, axis: [0, 0, 1], point: [0, 0, 0.01]}
    reference: {velocity: 100, velocity_mode: local}
    geometry: {type: rotor, blades: 2, radius: 0.45, root_cutout: 0.2, chord: 0.05, twist_deg: 8, collective_deg: 8, airfoil: "0012", direction: ccw, chordwise_panels: 4, spanwise_panels: 4}
  - name: alone
    placement: {position: [0, 5, 0]}
    reference: {velocity: 10}
    downwash: {hub: [1, 0, 0.3], axis: [0, 0, 2], radius: 0.5, tip_speed: 100, thrust_coefficient: 0.006, factor: 2}
    geometry: {type: fuselage, length: 2.0, max_radius: 0.0667, nose_fraction: 0.1, tail_fraction: 0.3, axial_panels: 12, azimuthal_panels: 8}
)";

TEST(CaseParser, DownwashFromRotorAndExplicitDiskRoundTrip) {
  const case_file::CaseFile spec = parse(yaml(kDownwashCase));
  ASSERT_EQ(spec.input.bodies.size(), 3u);
  const solver::DownwashSpec& a = spec.input.bodies[0].downwash;
  EXPECT_TRUE(a.enabled);
  EXPECT_EQ(a.rotor, "rotor");
  EXPECT_EQ(a.thrust_coefficient, 0.0086);
  EXPECT_EQ(a.factor, 1.0);
  const double t = 10.0 * std::numbers::pi / 180.0;
  // Hub: the rotor's placement applied to its rotation point; axis: its rotation axis.
  EXPECT_NEAR((a.hub - Eigen::Vector3d(0.6 + 0.01 * std::sin(t), 0.0, 0.14 + 0.01 * std::cos(t))).norm(), 0.0,
              kFormulaTolerance);
  EXPECT_NEAR((a.axis - Eigen::Vector3d(std::sin(t), 0.0, std::cos(t))).norm(), 0.0, kFormulaTolerance);
  EXPECT_NEAR(a.radius, 0.45, kFormulaTolerance);
  EXPECT_NEAR(a.tip_speed, 2100.0 / 60.0 * 2.0 * std::numbers::pi * 0.45, 1e-9);
  EXPECT_FALSE(spec.input.bodies[1].downwash.enabled);
  const solver::DownwashSpec& c = spec.input.bodies[2].downwash;
  EXPECT_TRUE(c.enabled);
  EXPECT_TRUE(c.rotor.empty());
  EXPECT_EQ(c.hub, Eigen::Vector3d(1, 0, 0.3));
  EXPECT_EQ(c.axis, Eigen::Vector3d(0, 0, 1));  // normalised
  EXPECT_EQ(c.radius, 0.5);
  EXPECT_EQ(c.tip_speed, 100.0);
  EXPECT_EQ(c.thrust_coefficient, 0.006);
  EXPECT_EQ(c.factor, 2.0);
  // The resolved case reads back to the same disks; --set reaches the keys.
  const case_file::CaseFile again = parse(spec.resolved_yaml);
  for (std::size_t b = 0; b < 3; ++b) {
    const solver::DownwashSpec& x = spec.input.bodies[b].downwash;
    const solver::DownwashSpec& y = again.input.bodies[b].downwash;
    EXPECT_EQ(x.enabled, y.enabled) << b;
    EXPECT_EQ(x.rotor, y.rotor) << b;
    EXPECT_NEAR((x.hub - y.hub).norm(), 0.0, kFormulaTolerance) << b;
    EXPECT_NEAR((x.axis - y.axis).norm(), 0.0, kFormulaTolerance) << b;
    EXPECT_NEAR(x.radius, y.radius, kFormulaTolerance) << b;
    EXPECT_NEAR(x.tip_speed, y.tip_speed, 1e-9) << b;
    EXPECT_EQ(x.thrust_coefficient, y.thrust_coefficient) << b;
    EXPECT_EQ(x.factor, y.factor) << b;
  }
  EXPECT_EQ(parse(spec.resolved_yaml, {"bodies.0.downwash.thrust_coefficient=0.01"})
                .input.bodies[0]
                .downwash.thrust_coefficient,
            0.01);
}

TEST(CaseParserErrors, DownwashProblems) {
  const std::vector<InputProblem> p = problems_of(yaml(R"(
name: dw
time: {dt: 0.001, steps: 2}
bodies:
  - name: a
    reference: {velocity: 10}
    downwash: {rotor: rotr, thrust_coefficient: 0.01}
    geometry: {type: fuselage, length: 2.0, max_radius: 0.1, nose_fraction: 0.1, tail_fraction: 0.3, axial_panels: 8, azimuthal_panels: 8}
  - name: b
    placement: {position: [0, 5, 0]}
    reference: {velocity: 10}
    downwash: {rotor: a, radius: 1, thrust_coefficient: 0.01}
    geometry: {type: fuselage, length: 2.0, max_radius: 0.1, nose_fraction: 0.1, tail_fraction: 0.3, axial_panels: 8, azimuthal_panels: 8}
  - name: c
    placement: {position: [0, 10, 0]}
    reference: {velocity: 10}
    downwash: {hub: [0, 0, 1], axis: [0, 0, 0], radius: 0, factor: -1, thrust: 1}
    geometry: {type: fuselage, length: 2.0, max_radius: 0.1, nose_fraction: 0.1, tail_fraction: 0.3, axial_panels: 8, azimuthal_panels: 8}
)"));
  expect_at(find_problem(p, "bodies[0].downwash.rotor", "got 'rotr', expected the name of another body"), 6, 23);
  find_problem(p, "bodies[1].downwash.radius", "is taken from the rotor body when 'rotor' is given");
  find_problem(p, "bodies[1].downwash.rotor", "expected a body with a 'type: rotor' geometry");
  find_problem(p, "bodies[2].downwash.axis", "expected a non-zero vector");
  find_problem(p, "bodies[2].downwash.radius", "got 0, expected > 0");
  find_problem(p, "bodies[2].downwash.factor", "got -1, expected > 0");
  find_problem(p, "bodies[2].downwash.thrust", "unknown key 'thrust'");
  find_problem(p, "bodies[2].downwash", "missing required key 'thrust_coefficient'");
  find_problem(p, "bodies[2].downwash", "missing required key 'tip_speed'");
  EXPECT_EQ(p.size(), 9u) << dump(p);
}

}  // namespace
}  // namespace upanel
