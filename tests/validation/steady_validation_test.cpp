// Steady solver against analytic flows: sphere Cp, elliptic-wing induced drag and lift slope,
// Galilean invariance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <filesystem>

#include "solver/case_file/case_parser.hpp"
#include "solver/loads.hpp"
#include "solver/simulation.hpp"
#include "support/capture.hpp"
#include "support/lifting_line.hpp"
#include "support/test_cases.hpp"

namespace upanel {
namespace {

using testing::Capture;

struct SphereError {
  double max_error = 0.0;
  double rms_error = 0.0;
  int panels = 0;
};

/// Cp error of a sphere moving at `velocity` against 1 - 9/4 sin^2(theta), theta from the
/// front stagnation point (Katz & Plotkin §3.12; shared/references/README.md).
SphereError sphere_cp_error(int axial, int azimuthal, const Eigen::Vector3d& velocity,
                            const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(), Capture* out = nullptr) {
  const double r = 1.0;
  solver::Simulation sim(testing::sphere_case(r, axial, azimuthal, velocity, centre));
  Capture cap;
  const snapshot::RunSummary summary = sim.run({&cap});
  EXPECT_EQ(summary.status, snapshot::RunStatus::Completed);
  const Eigen::Vector3d forward = velocity.normalized();  // front stagnation point direction
  SphereError e;
  double sum2 = 0.0;
  for (int f = 0; f < cap.snapshot.num_faces(); ++f) {
    if (cap.snapshot.kind(f) != static_cast<int>(snapshot::PanelKind::Body)) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int nc = 0;
    for (int k = 0; k < 4; ++k)
      if (cap.snapshot.faces(f, k) >= 0) {
        c += cap.snapshot.vertices.row(cap.snapshot.faces(f, k)).transpose();
        ++nc;
      }
    c = c / nc - centre;
    const double cos_theta = c.normalized().dot(forward);
    const double sin2 = 1.0 - cos_theta * cos_theta;
    const double exact = 1.0 - 2.25 * sin2;
    const double err = std::abs(cap.snapshot.cp(f) - exact);
    e.max_error = std::max(e.max_error, err);
    sum2 += err * err;
    ++e.panels;
  }
  e.rms_error = std::sqrt(sum2 / e.panels);
  if (out) *out = cap;
  return e;
}

TEST(SphereValidation, CpMatchesExactPotentialFlowAt2000Panels) {
  // Acceptance: max |Cp - exact| <= 0.02 at about 2000 panels.
  constexpr double kMaxCpError = 0.02;
  Capture cap;
  const SphereError e = sphere_cp_error(32, 64, Eigen::Vector3d(-1.0, 0.0, 0.0), Eigen::Vector3d::Zero(), &cap);
  std::printf("sphere %d panels: max |Cp - exact| = %.5f (tolerance %.3f), rms %.5f\n", e.panels, e.max_error,
              kMaxCpError, e.rms_error);
  EXPECT_LE(e.max_error, kMaxCpError);
  // d'Alembert: no force on a body in steady potential flow. The residual force comes from
  // the surface-gradient discretisation; 2e-3 is ten times what 2000 panels give.
  constexpr double kMaxForceCoefficient = 2e-3;
  std::printf("sphere CD = %.2e, CL = %.2e (tolerance %.1e)\n", cap.load("sphere.CD"), cap.load("sphere.CL"),
              kMaxForceCoefficient);
  EXPECT_LE(std::abs(cap.load("sphere.CD")), kMaxForceCoefficient);
  EXPECT_LE(std::abs(cap.load("sphere.CL")), kMaxForceCoefficient);
}

TEST(SphereValidation, PlaneCutAlongAMeridianMatchesExactCp) {
  // The cut z = 0, y > 0 (body frame) crosses one panel per axial row; its Cp at the crossing's
  // x against 1 - 9/4 (1 - x^2). The panel's Cp belongs to its centroid, half a panel off the
  // plane, which on a sphere changes nothing in x: the error is the solver's, about 0.007.
  constexpr double kMaxCutCpError = 0.01;
  constexpr int kAxial = 32;
  solver::SimulationInput in = testing::sphere_case(1.0, kAxial, 64, Eigen::Vector3d(-1.0, 0.0, 0.0));
  solver::CutSpec cut;
  cut.name = "meridian";
  cut.body = "sphere";
  cut.point = Eigen::Vector3d(0.3, 0.0, 0.0);  // s is measured from here
  cut.normal = Eigen::Vector3d(0.0, 0.0, 2.0);
  cut.side = Eigen::Vector3d(0.0, 1.0, 0.0);
  cut.along = Eigen::Vector3d(1.0, 0.0, 0.5);  // projected onto the plane: +x
  in.cuts.push_back(cut);
  solver::Simulation sim(in);
  Capture cap;
  ASSERT_EQ(sim.run({&cap}).status, snapshot::RunStatus::Completed);
  ASSERT_EQ(cap.cuts.size(), static_cast<std::size_t>(kAxial)) << "one panel per axial row";
  double worst = 0.0;
  for (std::size_t i = 0; i < cap.cuts.size(); ++i) {
    const snapshot::CutRow& r = cap.cuts[i];
    EXPECT_NEAR(r.s, r.x - 0.3, 1e-12) << "s = (midpoint - point) . x";
    EXPECT_NEAR(r.z, 0.0, 1e-12) << "the crossing lies in the plane";
    EXPECT_GT(r.y, 0.0) << "only the side asked for";
    if (i > 0) {
      EXPECT_GT(r.s, cap.cuts[i - 1].s) << "ordered along the cut";
    }
    const double exact = 1.0 - 2.25 * (1.0 - r.x * r.x);
    worst = std::max(worst, std::abs(r.cp - exact));
  }
  std::printf("sphere cut z = 0, y > 0: %zu points, max |Cp - exact| = %.5f (tolerance %.3f)\n", cap.cuts.size(), worst,
              kMaxCutCpError);
  EXPECT_LE(worst, kMaxCutCpError);

  // The whole section (no side): both halves, a closed loop starting at the largest s.
  in.cuts[0].side = Eigen::Vector3d::Zero();
  solver::Simulation loop(in);
  Capture all;
  ASSERT_EQ(loop.run({&all}).status, snapshot::RunStatus::Completed);
  ASSERT_EQ(all.cuts.size(), static_cast<std::size_t>(2 * kAxial));
  const auto first =
      std::max_element(all.cuts.begin(), all.cuts.end(), [](const auto& a, const auto& b) { return a.s < b.s; });
  EXPECT_EQ(first, all.cuts.begin()) << "the loop starts at the largest s";
  for (std::size_t i = 1; i < all.cuts.size(); ++i) {
    const Eigen::Vector3d a(all.cuts[i - 1].x, all.cuts[i - 1].y, all.cuts[i - 1].z);
    const Eigen::Vector3d b(all.cuts[i].x, all.cuts[i].y, all.cuts[i].z);
    EXPECT_LT((b - a).norm(), 0.2) << "neighbours along the loop at " << i;
  }
}

TEST(SphereValidation, CpErrorFallsWithRefinementAtExpectedOrder) {
  // Three meshes, each with 1.5x the resolution in both directions. The constant-strength
  // flat-panel method with a least-squares surface gradient is second order in the panel size
  // h on smooth bodies; we require an observed order of at least 1.5 on the rms error (and the
  // max error must fall too) so a first-order regression is caught.
  constexpr double kMinObservedOrder = 1.5;
  const int sizes[3][2] = {{12, 24}, {18, 36}, {27, 54}};
  double rms[3], mx[3];
  for (int k = 0; k < 3; ++k) {
    const SphereError e = sphere_cp_error(sizes[k][0], sizes[k][1], Eigen::Vector3d(-1.0, 0.0, 0.0));
    rms[k] = e.rms_error;
    mx[k] = e.max_error;
    std::printf("sphere %4d panels: rms %.5f max %.5f\n", e.panels, e.rms_error, e.max_error);
  }
  for (int k = 0; k < 2; ++k) {
    const double order = std::log(rms[k] / rms[k + 1]) / std::log(1.5);
    std::printf("observed order (rms) mesh %d->%d: %.2f (minimum %.2f)\n", k, k + 1, order, kMinObservedOrder);
    EXPECT_GE(order, kMinObservedOrder);
    EXPECT_LT(mx[k + 1], mx[k]);
  }
}

TEST(GalileanInvariance, MovingBodyInStillFluidEqualsFixedBodyInStream) {
  // Same flow seen from two frames: a wing moving at -U through still fluid far from the
  // origin, and the same wing fixed at the origin in a stream +U. Only round-off may differ:
  // coordinates of size 250 m on panels of 0.05 m lose about log10(250/0.05) ~ 4 digits in
  // the kernels' differences, so 1e-16 * 5e3 * (condition of the solve ~ 1e2-1e3) ~ 1e-10..1e-9;
  // 1e-8 keeps a margin while a frame error (order 1e-3 and up) still fails clearly.
  constexpr double kTolerance = 1e-8;
  solver::SimulationInput moving = testing::wing_case(6.0, 1.0, false, "0012", 5.0, 12, 16, geometry::Spacing::Cosine);
  moving.bodies[0].placement.position = Eigen::Vector3d(250.0, -40.0, 10.0);
  moving.bodies[0].motion.velocity = Eigen::Vector3d(-10.0, 0.0, 0.0);
  solver::SimulationInput fixed = moving;
  fixed.bodies[0].placement.position = Eigen::Vector3d::Zero();
  fixed.bodies[0].motion.velocity = Eigen::Vector3d::Zero();
  fixed.freestream = Eigen::Vector3d(10.0, 0.0, 0.0);
  Capture a, b;
  solver::Simulation(moving).run({&a});
  solver::Simulation(fixed).run({&b});
  ASSERT_EQ(a.loads.size(), b.loads.size());
  double max_cp = 0.0;
  for (int f = 0; f < a.snapshot.num_faces(); ++f)
    max_cp = std::max(max_cp, std::abs(a.snapshot.cp(f) - b.snapshot.cp(f)));
  std::printf("Galilean: max |dCp| = %.3e (tolerance %.1e)\n", max_cp, kTolerance);
  EXPECT_LE(max_cp, kTolerance);
  for (std::size_t i = 0; i < a.loads.size(); ++i) {
    std::printf("  %-12s moving %.10f fixed %.10f\n", a.names[i].c_str(), a.loads[i], b.loads[i]);
    EXPECT_NEAR(a.loads[i], b.loads[i], kTolerance) << a.names[i];
  }
}

}  // namespace
}  // namespace upanel

namespace upanel {
namespace {

using testing::Capture;

struct WingResult {
  double cl = 0.0, cd = 0.0, cdi = 0.0;
};

WingResult elliptic_wing(double alpha_deg, double aspect_ratio, int chordwise, int spanwise) {
  const double span = 8.0;
  const double root_chord = 4.0 * span / (std::numbers::pi * aspect_ratio);
  solver::SimulationInput c =
      testing::wing_case(span, root_chord, true, "0012", alpha_deg, chordwise, spanwise, geometry::Spacing::Cosine);
  solver::Simulation sim(c);
  Capture cap;
  const snapshot::RunSummary s = sim.run({&cap});
  WingResult r;
  r.cl = cap.load("wing.CL");
  r.cd = cap.load("wing.CD");
  r.cdi = s.diagnostics.at("wing.CDi_trefftz");
  return r;
}

TEST(EllipticWing, InducedDragAndLiftSlopeMatchLiftingLine) {
  // An untwisted elliptic planform carries an elliptic load, so lifting-line theory gives
  // CDi = CL^2 / (pi AR) (e = 1) and CL_alpha = a0 / (1 + a0 / (pi AR)) (Katz & Plotkin §8.1).
  // a0 is the 2-D lift slope of the 12 % thick section in potential flow, 2 pi (1 + 0.77 t/c)
  // (Katz & Plotkin §6.6, symmetric Joukowski sections: thickness raises the slope).
  // Tolerances:
  //  - span efficiency e from the Trefftz plane within 2 % of 1: the Trefftz integral is within
  //    0.3 % at 40 strips (tests/unit/loads_test.cpp) and pressure-integrated CL differs from
  //    the wake circulation's lift by < 0.5 % at 32 chordwise panels (measured: e = 1.005);
  //  - lift slope within 6 % of lifting line, which over-predicts the slope at AR 8 by about
  //    3 % (lifting-surface theory; Helmbold's equation captures it), plus ~2 % uncertainty of
  //    the thickness factor; and within 3 % of Helmbold's low-aspect-ratio equation
  //    a = a0 / (sqrt(1 + (a0/(pi AR))^2) + a0/(pi AR)).
  constexpr double kEfficiencyTolerance = 0.02;
  constexpr double kLiftingLineTolerance = 0.06;
  constexpr double kHelmboldTolerance = 0.03;
  const double ar = 8.0;
  const double alpha = 4.0;
  const WingResult r = elliptic_wing(alpha, ar, 32, 40);
  const double e = r.cl * r.cl / (std::numbers::pi * ar * r.cdi);
  const double a0 = 2.0 * std::numbers::pi * (1.0 + 0.77 * 0.12);
  const double k = a0 / (std::numbers::pi * ar);
  const double slope_ll = a0 / (1.0 + k);
  const double slope_helmbold = a0 / (std::sqrt(1.0 + k * k) + k);
  const double slope = r.cl / (alpha * std::numbers::pi / 180.0);
  std::printf(
      "elliptic AR %.0f alpha %.0f deg: CL %.5f, CD(pressure) %.6f, CDi(Trefftz) %.6f, "
      "CL^2/(pi AR) %.6f, e %.4f (tolerance %.2f)\n",
      ar, alpha, r.cl, r.cd, r.cdi, r.cl * r.cl / (std::numbers::pi * ar), e, kEfficiencyTolerance);
  std::printf(
      "lift slope %.4f /rad; lifting line %.4f /rad (error %.2f %%, tolerance %.0f %%); "
      "Helmbold %.4f /rad (error %.2f %%, tolerance %.0f %%)\n",
      slope, slope_ll, 100.0 * (slope / slope_ll - 1.0), 100.0 * kLiftingLineTolerance, slope_helmbold,
      100.0 * (slope / slope_helmbold - 1.0), 100.0 * kHelmboldTolerance);
  EXPECT_NEAR(e, 1.0, kEfficiencyTolerance);
  EXPECT_NEAR(slope / slope_ll, 1.0, kLiftingLineTolerance);
  EXPECT_NEAR(slope / slope_helmbold, 1.0, kHelmboldTolerance);
}

/// Spanwise lift distribution c_l(eta) of an untwisted rectangular wing by Prandtl's lifting
/// line (Glauert series, symmetric: odd terms, collocation on the half span), lift slope a0.
struct LiftingLine {
  std::vector<double> a;  ///< A_1, A_3, ...
  double ar = 0.0;
  LiftingLine(double aspect_ratio, double a0, double alpha_rad, int terms)
      : a(testing::glauert_coefficients(aspect_ratio, a0, testing::Loading::Symmetric, terms,
                                        [alpha_rad](double) { return alpha_rad; })),
        ar(aspect_ratio) {}
  /// c_l = 2 Gamma / (U c) = 4 AR sum A_n sin(n theta), eta = 2y/b = cos(theta).
  [[nodiscard]] double cl(double eta) const {
    const double th = std::acos(std::clamp(std::abs(eta), 0.0, 1.0));
    double g = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) g += a[j] * std::sin((2.0 * j + 1.0) * th);
    return 4.0 * ar * g;
  }
  /// Mean c_l over [lo, hi] (midpoint rule).
  [[nodiscard]] double mean(double lo, double hi) const {
    constexpr int kPoints = 200;
    double sum = 0.0;
    for (int k = 0; k < kPoints; ++k) sum += cl(lo + (hi - lo) * (k + 0.5) / kPoints);
    return sum / kPoints;
  }
};

// Near a free tip the loading falls smoothly. The gradient of the surface potential (the
// velocity, and so Cp) of the panels next to the flat tip cap must not reach across the cap's
// sharp edge: a fit mixing panels at 90 deg whose potentials belong to the upper surface, the
// cap and the lower surface gave the last strip c_l 0.275 against 0.141 one strip inboard
// (Cp -4.0 and -2.1 at the tip's trailing edge), so the strip nearest the tip carried twice
// its neighbour's lift. Lifting-line theory has the loading fall to zero at the tip; the panel
// method's last strip keeps about its neighbour's c_l, because the flat cap (0.12 c high) carries
// the last part of the circulation's fall. So the test compares the share of the wing's lift
// carried by the last 5 % of the span, and asks for a loading that falls outward strip by strip.
TEST(WingTip, LoadingFallsSmoothlyOverTheLastFivePercentOfSpan) {
  // Share of the lift beyond 95 % of the semispan against lifting line's (both their own
  // totals: lifting line over-predicts the lift at AR 6 by 6 %): measured 2026-12-25, 1.058 at
  // 30 strips and 1.017 at 60; with the gradient across the cap it was 1.172 at 30.
  constexpr double kTipShareTolerance = 0.10;
  constexpr double kMonotoneSlack = 1e-3;  // c_l may not rise outward by more than this
  const std::filesystem::path file =
      std::filesystem::path(UPANEL_SOURCE_DIR) / "cases" / "02_wing_steady" / "case.yaml";
  const case_file::CaseFile base = case_file::load_case(file.string());
  const solver::ReferenceValues& ref = base.input.bodies[0].reference;
  const double ar = ref.span / ref.chord;
  const double a0 = 2.0 * std::numbers::pi * (1.0 + 0.77 * 0.12);
  const LiftingLine ll(ar, a0, 5.0 * std::numbers::pi / 180.0, 60);
  for (int strips : {30, 60}) {
    solver::SimulationInput in = base.input;
    in.bodies[0].components[0].wing.spanwise_panels = strips;
    in.section_loads = true;
    solver::Simulation sim(in);
    Capture cap;
    ASSERT_EQ(sim.run({&cap}).status, snapshot::RunStatus::Completed);
    const std::vector<snapshot::SectionRow>& rows = cap.sections.back();
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(strips));
    // Strip j spans eta = -cos(pi j / n) .. -cos(pi (j + 1) / n) (cosine spacing, left to right).
    double panel_tip = 0.0, panel_all = 0.0, ll_tip = 0.0, ll_all = 0.0, worst_rise = -1.0;
    std::string tip;
    for (int j = 0; j < strips; ++j) {
      const double lo = -std::cos(std::numbers::pi * j / strips), hi = -std::cos(std::numbers::pi * (j + 1) / strips);
      const double cl = rows[static_cast<std::size_t>(j)].cl, expected = ll.mean(lo, hi);
      ASSERT_NEAR(rows[static_cast<std::size_t>(j)].eta, 0.5 * (lo + hi), 1e-9) << "strip " << j;
      panel_all += cl * (hi - lo);
      ll_all += expected * (hi - lo);
      if (lo < 0.95 - 1e-9) continue;
      panel_tip += cl * (hi - lo);
      ll_tip += expected * (hi - lo);
      worst_rise = std::max(worst_rise, cl - rows[static_cast<std::size_t>(j - 1)].cl);
      char buf[64];
      std::snprintf(buf, sizeof buf, " %.4f: %.3f (%.3f)", rows[static_cast<std::size_t>(j)].eta, cl, expected);
      tip += buf;
    }
    const double ratio = (panel_tip / panel_all) / (ll_tip / ll_all);
    std::printf(
        "[measured] AR %.0f rectangular wing, %d strips: c_l (lifting line) beyond 95 %% of the semispan:%s; share "
        "of the lift there %.4f against lifting line's %.4f, ratio %.3f (tolerance 1 +- %.2f); largest outward "
        "rise of c_l %+.4f (tolerance %.0e)\n",
        ar, strips, tip.c_str(), panel_tip / panel_all, ll_tip / ll_all, ratio, kTipShareTolerance, worst_rise,
        kMonotoneSlack);
    EXPECT_NEAR(ratio, 1.0, kTipShareTolerance);
    EXPECT_LE(worst_rise, kMonotoneSlack);
  }
}

// The 2-D-like section lift of a thin and a thick wing converges with chordwise panels. The
// surface-velocity fit unfolds each neighbour about the edge (or vertex) it shares with the
// panel; the straight distance between centroids, used before, is half the distance along the
// surface across a coarse leading edge, which doubled the fitted velocity on the leading-edge
// panels: NACA 0008's mid-span c_l was +31.6 % of lifting line's at 8 panels per side, +7.0 %
// at 12 and 0.0 % at 24 (the 12-to-24 spread the issue found, 6.5 %), NACA 0015's +3.1 %,
// -0.8 %, -1.0 %. What is left is the solution's own convergence (docs/theory.md, "Coarse
// leading edges and thin sections").
TEST(ThinSection, MidSpanLiftConvergesWithChordwisePanels) {
  // Reference: lifting line (AR 50, rectangular) with the thickness-corrected section lift
  // slope a0 = 2 pi (1 + 0.77 t/c), at the mid-span strip's station. Measured 2026-12-25
  // (errors at 8, 12, 16, 24, 32 panels per side): NACA 0008 +1.7, -0.0, -0.6, -0.7, -0.6 %;
  // NACA 0015 -3.1, -2.6, -2.1, -1.4, -0.9 %. The circulation 2 Gamma / (U c) of the strip rises
  // monotonically, from -5.8 to -1.4 % and from -7.4 to -1.2 %, at an observed order below one.
  constexpr double kAspectRatio = 50.0;
  constexpr double kAlphaDeg = 5.0;
  constexpr double kCoarseTolerance = 0.05;   // 8 panels per side
  constexpr double kTolerance = 0.035;        // 12 panels per side and more
  constexpr double kSpreadTolerance = 0.015;  // |c_l(12) / c_l(24) - 1|
  const std::vector<int> panels = {8, 12, 16, 24, 32};
  for (const auto& [airfoil, thickness] : {std::pair<std::string, double>{"0008", 0.08}, {"0015", 0.15}}) {
    const double a0 = 2.0 * std::numbers::pi * (1.0 + 0.77 * thickness);
    const LiftingLine ll(kAspectRatio, a0, kAlphaDeg * std::numbers::pi / 180.0, 60);
    std::vector<double> cl, gamma;
    std::string line;
    for (int n : panels) {
      solver::SimulationInput in =
          testing::wing_case(kAspectRatio, 1.0, false, airfoil, kAlphaDeg, n, 20, geometry::Spacing::Cosine);
      in.section_loads = true;
      Capture cap;
      ASSERT_EQ(solver::Simulation(in).run({&cap}).status, snapshot::RunStatus::Completed);
      const std::vector<snapshot::SectionRow>& rows = cap.sections.back();
      const auto mid = std::min_element(rows.begin(), rows.end(),
                                        [](const auto& a, const auto& b) { return std::abs(a.eta) < std::abs(b.eta); });
      const double expected = ll.cl(mid->eta);
      const double error = mid->cl / expected - 1.0;
      cl.push_back(mid->cl);
      // The strip's circulation: its wake panel (one steady row, strips in order) after the
      // body's panels; c_l = 2 Gamma / (U c) with U = 1 m/s, c = 1 m.
      const snapshot::Snapshot& snap = cap.snapshot;
      const int first_wake = static_cast<int>(snap.mu.size()) - static_cast<int>(rows.size());
      const double cl_gamma = 2.0 * std::abs(snap.mu(first_wake + static_cast<int>(mid - rows.begin())));
      if (!gamma.empty()) {
        EXPECT_GT(cl_gamma, gamma.back()) << "NACA " << airfoil << ", " << n << " panels";
      }
      gamma.push_back(cl_gamma);
      char buf[128];
      std::snprintf(buf, sizeof buf, " %d: %.4f (%+.2f %%), 2 Gamma/(U c) %.4f (%+.2f %%);", n, mid->cl, 100.0 * error,
                    cl_gamma, 100.0 * (cl_gamma / expected - 1.0));
      line += buf;
      EXPECT_NEAR(error, 0.0, n < 12 ? kCoarseTolerance : kTolerance) << "NACA " << airfoil << ", " << n << " panels";
    }
    // Observed order of the circulation from its changes 8 -> 16 -> 32 (panel size ~ 1/n).
    const double order = std::log((gamma[2] - gamma[0]) / (gamma[4] - gamma[2])) / std::log(2.0);
    const double spread = cl[1] / cl[3] - 1.0;
    std::printf(
        "[measured] NACA %s, AR %.0f, %.0f deg: mid-span c_l from the pressure and from the circulation "
        "(against lifting line %.4f, a0 %.3f /rad):%s observed order of the circulation %.2f; 12-to-24 spread of "
        "the pressure c_l %+.2f %% (tolerance %.1f %%)\n",
        airfoil.c_str(), kAspectRatio, kAlphaDeg, ll.cl(0.0), a0, line.c_str(), order, 100.0 * spread,
        100.0 * kSpreadTolerance);
    EXPECT_LE(std::abs(spread), kSpreadTolerance) << "NACA " << airfoil;
  }
}

TEST(ComponentSections, WingAndTailStripsAddUpToEachComponentsLift) {
  // A wing and a tail on one body: sections.csv names each strip's component and measures its
  // station in that component's frame, so each component's strips alone integrate to that
  // component's CL (its load column). The strips' widths follow from their midpoints, which
  // tile the span from tip to tip. The strips hold the tip caps' panels too, so the sums agree
  // to round-off; 1 % allows for a cap left out of its strip.
  constexpr double kSumTolerance = 0.01;
  solver::SimulationInput c = testing::wing_case(6.0, 1.0, false, "0012", 4.0, 10, 12, geometry::Spacing::Cosine);
  solver::ComponentSpec tail = c.bodies[0].components[0];
  tail.name = "tail";
  tail.wing.stations[0].chord = tail.wing.stations[1].chord = 0.5;
  tail.wing.stations[1].y = 1.0;
  tail.wing.spanwise_panels = 8;
  tail.placement.position = Eigen::Vector3d(4.0, 0.0, 0.3);
  c.bodies[0].components.push_back(tail);
  Capture cap;
  solver::Simulation(c).run({&cap});
  const std::vector<snapshot::SectionRow>& rows = cap.sections.back();
  ASSERT_EQ(rows.size(), 20u);
  for (const auto& [component, strips, tip] : {std::tuple{"wing", 12, 3.0}, std::tuple{"tail", 8, 1.0}}) {
    std::vector<const snapshot::SectionRow*> mine;
    for (const snapshot::SectionRow& r : rows)
      if (r.component == component) mine.push_back(&r);
    ASSERT_EQ(mine.size(), static_cast<std::size_t>(strips)) << component;
    std::sort(mine.begin(), mine.end(), [](auto* a, auto* b) { return a->span < b->span; });
    double edge = -tip, sum = 0.0;
    for (const snapshot::SectionRow* r : mine) {
      const double width = 2.0 * (r->span - edge);
      edge += width;
      sum += r->cl * r->chord * width;
      EXPECT_NEAR(r->eta, r->span / tip, 1e-12) << component;
    }
    EXPECT_NEAR(edge, tip, 1e-9) << component << ": the strips tile the span";
    const double from_strips = sum / c.bodies[0].reference.area;
    const double cl = cap.load(std::string("wing.") + component + ".CL");
    const double err = std::abs(from_strips / cl - 1.0);
    std::printf("%s: sum Cl c ds / S_ref = %.5f, component CL %.5f (error %.3f %%, tolerance %.1f %%)\n", component,
                from_strips, cl, 100 * err, 100 * kSumTolerance);
    EXPECT_LE(err, kSumTolerance) << component;
  }
}

TEST(ChordwiseCp, IntegratesToTheSectionsNormalForce) {
  // chordwise.csv's rows of a strip (panel Cp at x/c, upper or lower) integrate to the strip's
  // normal-force coefficient, c_n = integral of (Cp_lower - Cp_upper) d(x/c), which at small
  // incidence is the section Cl of sections.csv (c_l = c_n cos(alpha) + c_t sin(alpha); the
  // chordwise force's share is below 0.5 % at 4 deg). The trapezoid rule over 16 panels a side
  // and the panel centroids' offset from the surface leave about 2 %: 4 % allowed. The upper
  // surface's suction peak lies in the first 10 % of the chord.
  constexpr double kIntegralTolerance = 0.04;
  constexpr double kPeakWithin = 0.10;
  solver::SimulationInput c = testing::wing_case(6.0, 1.0, false, "0012", 4.0, 16, 12, geometry::Spacing::Cosine);
  struct Rows : solver::StepObserver {
    std::vector<snapshot::ChordwiseRow> chordwise;
    std::vector<snapshot::SectionRow> sections;
    void on_step(const solver::StepResult& r) override {
      chordwise = r.chordwise;
      sections = r.sections;
    }
  } rows;
  solver::Simulation(c).run({&rows});
  ASSERT_FALSE(rows.chordwise.empty());
  std::set<int> strips;
  for (const snapshot::ChordwiseRow& r : rows.chordwise) strips.insert(r.strip);
  EXPECT_EQ(strips.size(), 3u) << "root, mid and 3/4 span by default";
  for (int strip : strips) {
    std::vector<std::pair<double, double>> upper, lower;
    double station = 0.0;
    for (const snapshot::ChordwiseRow& r : rows.chordwise)
      if (r.strip == strip) {
        (r.side == "upper" ? upper : lower).emplace_back(r.x_c, r.cp);
        station = r.station;
        EXPECT_GE(r.x_c, 0.0);
        EXPECT_LE(r.x_c, 1.0);
      }
    ASSERT_EQ(upper.size(), 16u);
    ASSERT_EQ(lower.size(), 16u);
    std::sort(upper.begin(), upper.end());
    std::sort(lower.begin(), lower.end());
    const auto integral = [](const std::vector<std::pair<double, double>>& v) {
      double sum = 0.0;
      for (std::size_t i = 1; i < v.size(); ++i)
        sum += 0.5 * (v[i].second + v[i - 1].second) * (v[i].first - v[i - 1].first);
      // Out to the leading and trailing edges with the end values.
      return sum + v.front().second * v.front().first + v.back().second * (1.0 - v.back().first);
    };
    const double cn = integral(lower) - integral(upper);
    double cl = 0.0;
    for (const snapshot::SectionRow& r : rows.sections)
      if (r.strip == strip) cl = r.cl;
    const auto peak =
        std::min_element(upper.begin(), upper.end(), [](auto& a, auto& b) { return a.second < b.second; });
    const double err = std::abs(cn / cl - 1.0);
    std::printf(
        "station %.2f (strip %d): integral of Cp over x/c %.4f, section Cl %.4f (error %.2f %%, tolerance "
        "%.0f %%); suction peak Cp %.3f at x/c %.3f\n",
        station, strip, cn, cl, 100 * err, 100 * kIntegralTolerance, peak->second, peak->first);
    EXPECT_LE(err, kIntegralTolerance);
    EXPECT_LE(peak->first, kPeakWithin);
  }
}

}  // namespace
}  // namespace upanel
