// Bodies overlapping at t = 0: the solid-angle winding number of the doublet kernel
// (-1 inside, 0 outside a closed outward surface) and the case-level check built on it.
#include <gtest/gtest.h>

#include <string>

#include "common/errors.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/overlap.hpp"
#include "solver/simulation.hpp"

namespace upanel {
namespace {

/// The winding number is a sum of exact flat-panel solid angles: round-off only away from the
/// surface (the far-field switch of the kernels is exact to well below this for these points).
constexpr double kWindingTolerance = 1e-6;

/// Unit cube [0, 1]^3, quads counter-clockwise seen from outside.
solver::BodySurface cube(const std::string& name, const Eigen::Vector3d& offset, double size = 1.0) {
  solver::BodySurface s;
  s.name = name;
  s.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    s.vertices.row(i) = (offset + size * Eigen::Vector3d((i >> 2) & 1, (i >> 1) & 1, i & 1)).transpose();
  s.faces.resize(6, 4);
  s.faces << 0, 1, 3, 2,  // x = 0
      4, 6, 7, 5,         // x = 1
      0, 4, 5, 1,         // y = 0
      2, 3, 7, 6,         // y = 1
      0, 2, 6, 4,         // z = 0
      1, 5, 7, 3;         // z = 1
  return s;
}

TEST(Overlap, WindingNumberIsMinusOneInsideAndZeroOutside) {
  const solver::BodySurface c = cube("c", Eigen::Vector3d::Zero());
  const kernels::PanelSet panels = kernels::make_panel_set(c.vertices, c.faces);
  Eigen::MatrixX3d points(6, 3);
  points << 0.5, 0.5, 0.5,   // centre
      0.01, 0.3, 0.99,       // inside, near a corner
      1.5, 0.5, 0.5,         // outside, beside a face
      -3.0, 7.0, 2.0,        // far outside
      0.5, 0.4, 1.0 - 1e-6,  // just inside the top face
      0.5, 0.4, 1.0 + 1e-6;  // just outside it
  const Eigen::VectorXd w = solver::winding_numbers(panels, points);
  EXPECT_NEAR(w(0), -1.0, kWindingTolerance);
  EXPECT_NEAR(w(1), -1.0, kWindingTolerance);
  EXPECT_NEAR(w(2), 0.0, kWindingTolerance);
  EXPECT_NEAR(w(3), 0.0, kWindingTolerance);
  EXPECT_NEAR(w(4), -1.0, kWindingTolerance);
  EXPECT_NEAR(w(5), 0.0, kWindingTolerance);
}

TEST(Overlap, FindsAVertexInsideAnotherBody) {
  const std::vector<solver::BodySurface> bodies{cube("a", Eigen::Vector3d::Zero()),
                                                cube("b", Eigen::Vector3d(0.7, 0.2, 0.2), 0.5)};
  const std::vector<std::vector<bool>> none(2, std::vector<bool>(2, false));
  const std::optional<solver::Overlap> o = solver::find_overlap(bodies, none);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->inner, 1);  // b's corners at x = 0.7 are inside a; none of a's are inside b
  EXPECT_EQ(o->outer, 0);
  EXPECT_NEAR(o->winding, -1.0, kWindingTolerance);
  EXPECT_LT(o->point.x(), 1.0);
}

TEST(Overlap, TouchingAndSeparateBodiesPass) {
  const std::vector<std::vector<bool>> none(2, std::vector<bool>(2, false));
  // Sharing the face x = 1: every shared vertex is on the other's surface, none inside.
  EXPECT_FALSE(solver::find_overlap({cube("a", Eigen::Vector3d::Zero()), cube("b", Eigen::Vector3d(1, 0, 0))}, none));
  // A smaller cube resting on the top face, its bottom corners inside that face.
  EXPECT_FALSE(
      solver::find_overlap({cube("a", Eigen::Vector3d::Zero()), cube("b", Eigen::Vector3d(0.25, 0.25, 1), 0.5)}, none));
  EXPECT_FALSE(
      solver::find_overlap({cube("a", Eigen::Vector3d::Zero()), cube("b", Eigen::Vector3d(1.01, 0.3, -0.2))}, none));
  // A small body entirely inside a large one: its vertices are inside.
  EXPECT_TRUE(solver::find_overlap(
      {cube("big", Eigen::Vector3d(-2, -2, -2), 5), cube("small", Eigen::Vector3d::Zero())}, none));
}

/// Bodies as a run builds them: parsed, then meshed by the simulation.
void check_overlap(const std::string& yaml, const solver::OverlapOptions& options = {}) {
  const solver::Simulation sim(case_file::parse_case(yaml, "two.yaml").input);
  solver::require_no_overlap_at_start(sim.input(), sim.body_meshes(), options);
}

std::string two_spheres(double x2, const std::string& parent = "") {
  std::string s =
      "name: two\nfreestream: [10, 0, 0]\nbodies:\n"
      "  - name: first\n    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}\n"
      "  - name: second\n";
  if (!parent.empty()) s += "    parent: " + parent + "\n";
  s += "    placement: {position: [" + std::to_string(x2) +
       ", 0, 0]}\n    geometry: {type: sphere, radius: 0.5, axial_panels: 12, azimuthal_panels: 16}\n";
  return s;
}

TEST(Overlap, CaseWithOverlappingBodiesIsBadInput) {
  try {
    check_overlap(two_spheres(1.2));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    const std::string m = e.problems()[0].to_string();
    EXPECT_EQ(e.problems()[0].field, "bodies");
    // The first body's vertices are tested first: its side near x = 1 is inside the second.
    EXPECT_NE(m.find("bodies 'first' and 'second' overlap at t = 0: vertex"), std::string::npos) << m;
    EXPECT_NE(m.find("of 'first' at ("), std::string::npos) << m;
    EXPECT_NE(m.find("is inside 'second'"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(check_overlap(two_spheres(1.6)));
}

TEST(Overlap, AttachedBodiesAreNotCheckedUnlessAsked) {
  // 'second' moves with 'first' (a hub on a fuselage): overlapping by design.
  EXPECT_NO_THROW(check_overlap(two_spheres(1.2, "first")));
  solver::OverlapOptions all;
  all.check_attached = true;
  EXPECT_THROW(check_overlap(two_spheres(1.2, "first"), all), InputError);
}

}  // namespace
}  // namespace upanel
