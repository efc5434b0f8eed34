// Trim to a target CL (solver/trim.hpp): the pitch found gives that CL in a following steady solve.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "solver/trim.hpp"
#include "support/capture.hpp"

namespace upanel {
namespace {

/// The trim's own tolerance (the TrimSpec default): the following solve is the same solve as
/// the trim's last one, so it must meet it exactly as the trim did.
constexpr double kTrimTolerance = 1e-4;
/// Steady solves a near-linear CL(alpha) needs: first step from lifting-line slope, then
/// secant steps; more means the iteration has gone wrong (the default limit is 10).
constexpr int kMaxExpectedSolves = 5;

case_file::CaseFile wing_file(const std::string& trim) {
  return case_file::parse_case(R"(
name: trim_wing
bodies:
  - name: wing
    placement: {position: [0, 0, 0], attitude_deg: [0, 1, 30]}
    motion: {velocity: [-8.660254037844386, -5, 0]}
    trim: )" + trim + R"(
    geometry: {type: wing, airfoil: "2412", span: 6, chord: 1, chordwise_panels: 10, spanwise_panels: 16}
output: {section_loads: false, report: false}
)",
                               "trim_wing.yaml");
}

solver::SimulationInput wing_case(const std::string& trim) { return wing_file(trim).input; }

double steady_cl(const solver::SimulationInput& spec) {
  solver::Simulation sim(spec);
  testing::Capture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  EXPECT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
  return cap.load("wing.CL");
}

TEST(FlybyTrim, RectangularWingTrimmedToCLGivesThatCL) {
  // Yawed 30 deg and flying along its own nose: the pitch is about the body's own y axis.
  const case_file::CaseFile file = wing_file("{target_cl: 0.5}");
  const solver::TrimOutcome out = solver::trim_case(file.input);
  ASSERT_EQ(out.bodies.size(), 1u);
  const solver::TrimResult& r = out.bodies.front();
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.solves, kMaxExpectedSolves);
  const double cl = steady_cl(out.input);
  std::printf("trimmed pitch %.4f deg in %d solves; CL expected 0.5, actual %.6f, error %.2e, tolerance %.0e\n",
              r.alpha_deg, r.solves, cl, std::abs(cl - 0.5), kTrimTolerance);
  EXPECT_NEAR(cl, 0.5, kTrimTolerance);
  EXPECT_DOUBLE_EQ(out.input.bodies.front().placement.attitude_deg.y(), r.alpha_deg);
  EXPECT_DOUBLE_EQ(out.input.bodies.front().placement.attitude_deg.z(), 30.0);
  // The case file with the trimmed attitude carries it in its resolved echo, so a re-run
  // converges at its first solve.
  const case_file::CaseFile trimmed =
      case_file::with_attitudes(file, {{0, out.input.bodies.front().placement.attitude_deg}});
  const solver::SimulationInput again = case_file::parse_case(trimmed.resolved_yaml, "resolved.yaml").input;
  EXPECT_DOUBLE_EQ(again.bodies.front().placement.attitude_deg.y(), r.alpha_deg);
  const solver::TrimOutcome twice = solver::trim_case(again);
  EXPECT_EQ(twice.bodies.front().solves, 1);
}

TEST(FlybyTrim, UnreachableInTooFewSolvesIsAClearFailure) {
  // Two solves cannot reach a tolerance of 1e-12 from 1 deg: reported, not thrown.
  const solver::TrimOutcome out = solver::trim_case(wing_case("{target_cl: 0.9, tolerance: 1e-12, max_solves: 2}"));
  ASSERT_EQ(out.bodies.size(), 1u);
  EXPECT_FALSE(out.converged());
  EXPECT_EQ(out.bodies.front().solves, 2);
  EXPECT_NE(out.bodies.front().message.find("no convergence in 2 steady solves"), std::string::npos)
      << out.bodies.front().message;
}

}  // namespace
}  // namespace upanel
