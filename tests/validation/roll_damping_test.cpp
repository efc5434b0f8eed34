// Antisymmetric loading: the roll damping of a rectangular wing rolling steadily about its
// flight path, against Prandtl's lifting-line theory. This is the response behind the flyby's
// rolling moments (cases/04_flyby/README.md): a spanwise-antisymmetric upwash, here the roll
// rate's p y / V, with the 3-D relief of the antisymmetric trailing vortices.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "support/capture.hpp"
#include "support/lifting_line.hpp"

namespace upanel {
namespace {

constexpr double kPi = std::numbers::pi;

/// Panel method against lifting line with the thin-airfoil slope 2 pi: lifting-line theory is
/// accurate to a few per cent at aspect ratio 6.4 for roll damping, and the 12 % section's lift
/// slope in potential flow is larger than 2 pi (~ +9 %) while the finite chord lowers the 3-D
/// slope below lifting line's; 5 % allows either. Measured 2026-12-25: 4.9 % below (0.5132),
/// and 0.5096 and 0.5117 with 20 and 40 chordwise panels: the panel method's converged roll
/// damping lies below lifting line's, as a lifting surface's does at this aspect ratio.
constexpr double kLiftingLineRelTol = 0.05;
/// The rolling moment has settled when the last 10 steps change it by less than this (relative).
constexpr double kSettledRelTol = 1e-4;

/// Roll damping of a rectangular wing by lifting-line theory (Glauert series): returns
/// C_l / (p b / 2V), rolling moment on q S b, for aspect ratio `ar` and section slope `a0`.
double lifting_line_roll_damping(double ar, double a0, int terms) {
  // Antisymmetric loading (n even); alpha(theta) = p y / V = k (2y/b) = -k cos(theta), per unit k.
  const std::vector<double> a = testing::glauert_coefficients(ar, a0, testing::Loading::Antisymmetric, terms,
                                                              [](double th) { return -std::cos(th); });
  // C_l = -(pi AR / 4) A_2 about the forward axis with y = -(b/2) cos(theta); the damping
  // moment opposes the roll, so its magnitude per unit k is (pi AR / 4) |A_2|.
  return kPi * ar / 4.0 * std::abs(a[0]);
}

TEST(RollDamping, RectangularWingMatchesLiftingLine) {
  // The flyby's small wing (AR 6.43, chord 0.6 m) with a symmetric section at zero incidence,
  // flying at 10 m/s and rolling about its flight path at p b / 2V = 0.05 (right wing rising:
  // +14.85 deg/s about body x, aft). 20 chords of travel; the helical wake is steady in the body.
  constexpr double kSpan = 3.858;
  constexpr double kChord = 0.6;
  constexpr double kSpeed = 10.0;
  constexpr double kRollParameter = 0.05;  // p b / 2V
  const double rate_deg_s = kRollParameter * 2.0 * kSpeed / kSpan * 180.0 / kPi;
  const std::string text = R"(
name: rolling_wing
bodies:
  - name: wing
    motion:
      velocity: [-10, 0, 0]
      rotation: {rate_deg_s: )" +
                           std::to_string(rate_deg_s) + R"(, axis: [1, 0, 0], point: [0, 0, 0]}
    geometry: {type: wing, airfoil: "0012", span: 3.858, chord: 0.6, chordwise_panels: 10, spanwise_panels: 16}
time: {dt: 0.015, steps: 80}
output: {section_loads: false, report: false}
)";
  const solver::SimulationInput spec = case_file::parse_case(text, "rolling_wing.yaml").input;
  solver::Simulation sim(spec);
  testing::Capture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  ASSERT_EQ(s.status, snapshot::RunStatus::Completed) << s.message;
  const auto col = static_cast<std::size_t>(cap.column("wing.Croll"));
  const double last = cap.history.back()[col];
  const double earlier = cap.history[cap.history.size() - 11][col];
  EXPECT_LE(std::abs(last - earlier), kSettledRelTol * std::abs(last))
      << "rolling moment not settled: " << earlier << " -> " << last;
  // Croll is on q S (b/2) and positive right wing down: the damping of a right-wing-up roll.
  const double panel = last / 2.0 / kRollParameter;  // C_l on q S b, per unit p b / 2V
  const double ll = lifting_line_roll_damping(kSpan / kChord, 2.0 * kPi, 40);
  const double strip = 2.0 * kPi / 6.0;  // strip theory, 2-D slope: C_l / k = a0 / 6
  const double err = std::abs(panel - ll) / ll;
  std::printf(
      "roll damping -C_lp per (p b/2V): panel %.4f, lifting line (a0 = 2 pi) %.4f, error %.2e (tolerance "
      "%.0e); strip theory %.4f (panel / strip %.2f)\n",
      panel, ll, err, kLiftingLineRelTol, strip, panel / strip);
  EXPECT_GT(last, 0.0) << "a right-wing-up roll must be damped by a right-wing-down moment";
  EXPECT_LE(err, kLiftingLineRelTol);
}

}  // namespace
}  // namespace upanel
