// Bodies overlapping: the solid-angle winding number of the doublet kernel (-1 inside, 0
// outside a closed outward surface), the case-level check at t = 0 built on it, and the check
// at every time step of a run (OverlapWatch, run status Collision).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "common/errors.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/overlap.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/snapshot.hpp"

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

// ---------------------------------------------------------------------------------------
// Every time step (OverlapWatch)

/// A small sphere flying along x through a large one at rest in a 5 m/s stream: the first
/// overlap comes some steps after the start.
const char* const kFlyThrough =
    "name: fly_through\nfreestream: [5, 0, 0]\nbodies:\n"
    "  - name: small\n    placement: {position: [-2.5, 0, 0]}\n    motion: {velocity: [8, 0, 0]}\n"
    "    geometry: {type: sphere, radius: 0.3, axial_panels: 8, azimuthal_panels: 12}\n"
    "  - name: big\n"
    "    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}\n"
    "time: {dt: 0.02, steps: 40}\n";

/// The bodies of a case, built and ready to be placed.
struct Placed {
  std::vector<solver::BodySpec> specs;
  solver::BodySet bodies;
  std::unique_ptr<solver::KinematicTree> tree;
  Eigen::Vector3d freestream;

  explicit Placed(const std::string& yaml) {
    const solver::SimulationInput input = case_file::parse_case(yaml, "watch.yaml").input;
    specs = input.bodies;
    freestream = input.freestream;
    std::vector<InputProblem> problems;
    bodies = solver::BodySet::build(specs, problems);
    EXPECT_TRUE(problems.empty());
    tree = std::make_unique<solver::KinematicTree>(specs);
  }
  void place(double t) { bodies.place(t, *tree, freestream); }
  /// Every body in the world frame as placed, for find_overlap.
  [[nodiscard]] std::vector<solver::BodySurface> surfaces() const {
    std::vector<solver::BodySurface> out;
    for (const solver::BodyRuntime& rt : bodies.bodies)
      out.push_back(
          {rt.spec.name, bodies.vertices.middleRows(rt.vertex_offset, rt.mesh.num_vertices()), rt.mesh.faces});
    return out;
  }
};

TEST(OverlapWatch, FindsTheFirstOverlappingStepAsTheFullTestDoes) {
  Placed p(kFlyThrough);
  solver::OverlapWatch watch(p.bodies, p.tree->parents());
  const std::vector<std::vector<bool>> none(2, std::vector<bool>(2, false));
  int first_full = -1, first_watch = -1;
  std::optional<solver::Overlap> full, seen;
  for (int k = 0; k <= 40 && (first_full < 0 || first_watch < 0); ++k) {
    p.place(0.02 * k);
    if (first_full < 0 && (full = solver::find_overlap(p.surfaces(), none))) first_full = k;
    if (first_watch < 0 && (seen = watch.check(p.bodies))) first_watch = k;
  }
  ASSERT_GT(first_full, 1);  // clear at the start, overlapping before the end
  EXPECT_EQ(first_watch, first_full);
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(seen->inner, full->inner);
  EXPECT_EQ(seen->outer, full->outer);
  EXPECT_EQ(seen->vertex, full->vertex);
  // Far apart first (boxes), then tested each step while the boxes meet: the pair moves.
  EXPECT_GT(watch.counts().boxes_disjoint, 0);
  EXPECT_GT(watch.counts().tested, 0);
  EXPECT_EQ(watch.counts().unmoved, 0);
}

TEST(OverlapWatch, BodiesThatDoNotMoveRelativeToEachOtherAreTestedOnce) {
  // Side by side (their boxes overlap, the spheres do not), flying together through still air.
  Placed p(
      "name: formation\nfreestream: [0, 0, 0]\nbodies:\n"
      "  - name: first\n    motion: {velocity: [-10, 0, 0], rotation: {rate_deg_s: 30}}\n"
      "    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}\n"
      "  - name: second\n    placement: {position: [1.2, 1.2, 0]}\n    motion: {velocity: [-10, 0, 0]}\n"
      "    geometry: {type: sphere, radius: 0.5, axial_panels: 8, azimuthal_panels: 12}\n"
      "time: {dt: 0.02, steps: 30}\n");
  solver::OverlapWatch watch(p.bodies, p.tree->parents());
  for (int k = 0; k <= 30; ++k) {
    p.place(0.02 * k);
    EXPECT_FALSE(watch.check(p.bodies)) << "step " << k;
  }
  // 'first' spins about its own centre: the pair's relative pose changes every step.
  EXPECT_EQ(watch.counts().tested, 31);
  EXPECT_EQ(watch.counts().unmoved, 0);

  Placed still(
      "name: formation\nfreestream: [0, 0, 0]\nbodies:\n"
      "  - name: first\n    motion: {velocity: [-10, 0, 0]}\n"
      "    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}\n"
      "  - name: second\n    placement: {position: [1.2, 1.2, 0]}\n    motion: {velocity: [-10, 0, 0]}\n"
      "    geometry: {type: sphere, radius: 0.5, axial_panels: 8, azimuthal_panels: 12}\n"
      "time: {dt: 0.02, steps: 30}\n");
  solver::OverlapWatch once(still.bodies, still.tree->parents());
  for (int k = 0; k <= 30; ++k) {
    still.place(0.02 * k);
    EXPECT_FALSE(once.check(still.bodies)) << "step " << k;
  }
  EXPECT_EQ(once.counts().tested, 1);
  EXPECT_EQ(once.counts().unmoved, 30);
  EXPECT_EQ(once.counts().boxes_disjoint, 0);
}

TEST(OverlapWatch, AttachedBodiesAreNotChecked) {
  // 'second' spins inside 'first' (its parent), overlapping by design.
  Placed p(
      "name: attached\nfreestream: [10, 0, 0]\nbodies:\n"
      "  - name: first\n    geometry: {type: sphere, radius: 1.0, axial_panels: 12, azimuthal_panels: 16}\n"
      "  - name: second\n    parent: first\n    placement: {position: [0.9, 0, 0]}\n"
      "    motion: {rotation: {rate_deg_s: 90}}\n"
      "    geometry: {type: sphere, radius: 0.5, axial_panels: 8, azimuthal_panels: 12}\n"
      "time: {dt: 0.02, steps: 5}\n");
  solver::OverlapWatch watch(p.bodies, p.tree->parents());
  for (int k = 0; k <= 5; ++k) {
    p.place(0.02 * k);
    EXPECT_FALSE(watch.check(p.bodies));
  }
  EXPECT_EQ(watch.counts().tested + watch.counts().unmoved + watch.counts().boxes_disjoint, 0);
  solver::OverlapOptions all;
  all.check_attached = true;
  solver::OverlapWatch strict(p.bodies, p.tree->parents(), all);
  EXPECT_TRUE(strict.check(p.bodies));
}

/// Records the step and time of every step a run reports.
struct StepLog : solver::StepObserver {
  std::vector<int> steps;
  std::vector<double> times;
  void on_step(const solver::StepResult& r) override {
    steps.push_back(r.snapshot.step);
    times.push_back(r.snapshot.time);
  }
};

TEST(OverlapWatch, RunEndsWithCollisionBeforeTheOverlappingStep) {
  // The first overlapping step, from the full test.
  Placed p(kFlyThrough);
  const std::vector<std::vector<bool>> none(2, std::vector<bool>(2, false));
  int first = -1;
  for (int k = 1; k <= 40 && first < 0; ++k) {
    p.place(0.02 * k);
    if (solver::find_overlap(p.surfaces(), none)) first = k;
  }
  ASSERT_GT(first, 1);

  solver::Simulation sim(case_file::parse_case(kFlyThrough, "fly_through.yaml").input);
  StepLog log;
  const snapshot::RunSummary summary = sim.run({&log});
  EXPECT_EQ(summary.status, snapshot::RunStatus::Collision);
  EXPECT_EQ(to_string(summary.status), "collision");
  // Impulsive start: steps 1 .. first - 1 are reported, the overlapping one is not.
  EXPECT_EQ(summary.steps_completed, first - 1);
  ASSERT_EQ(static_cast<int>(log.steps.size()), first - 1);
  EXPECT_EQ(log.steps.back(), first - 1);
  char at[96];
  std::snprintf(at, sizeof at, "bodies 'small' and 'big' overlap at t = %g s (step %d): vertex ", 0.02 * first, first);
  EXPECT_EQ(summary.message.rfind(at, 0), 0u) << summary.message;
  EXPECT_NE(summary.message.find("of 'small' at ("), std::string::npos) << summary.message;
  EXPECT_NE(summary.message.find(") m is inside 'big'"), std::string::npos) << summary.message;
}

}  // namespace
}  // namespace upanel
