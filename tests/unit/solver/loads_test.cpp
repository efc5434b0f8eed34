// Loads: Trefftz-plane induced drag of an elliptic load, wind axes, coefficient signs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "solver/geometry/attitude.hpp"
#include "solver/kinematics.hpp"
#include "solver/loads.hpp"

namespace upanel {
namespace {

TEST(Trefftz, EllipticLoadGivesMinimumInducedDrag) {
  // Gamma(y) = G0 sqrt(1 - (2y/b)^2) has D_i = pi rho G0^2 / 8 (Katz & Plotkin §8.1.1). A
  // piecewise-constant trace with N cosine-spaced strips converges to it; at N = 80 the
  // reconstruction (linear Gamma between strip midpoints) is within 0.1 % (midpoint
  // collocation would be 1.5 % off).
  constexpr double kRelativeTolerance = 2e-3;
  const double b = 8.0, g0 = 1.3, rho = 1.2;
  const int n = 80;
  std::vector<solver::WakeTrace> traces;
  for (int j = 0; j < n; ++j) {
    const double y0 = -0.5 * b * std::cos(std::numbers::pi * j / n);
    const double y1 = -0.5 * b * std::cos(std::numbers::pi * (j + 1) / n);
    const double ym = 0.5 * (y0 + y1);
    solver::WakeTrace t;
    t.a = Eigen::Vector3d(0.0, y0, 0.0);
    t.b = Eigen::Vector3d(0.0, y1, 0.0);
    t.normal = Eigen::Vector3d(0.0, 0.0, 1.0);
    t.mu = g0 * std::sqrt(1.0 - 4.0 * ym * ym / (b * b));
    traces.push_back(t);
  }
  const double exact = std::numbers::pi * rho * g0 * g0 / 8.0;
  const double d = solver::trefftz_induced_drag(traces, Eigen::Vector3d(1.0, 0.0, 0.0), rho);
  std::printf("Trefftz elliptic: D = %.6f, exact %.6f, error %.3f %% (tolerance %.1f %%)\n", d, exact,
              100.0 * (d / exact - 1.0), 100.0 * kRelativeTolerance);
  EXPECT_NEAR(d / exact, 1.0, kRelativeTolerance);
  // The drag must not depend on the side the doublet normal is drawn from.
  for (solver::WakeTrace& t : traces) {
    std::swap(t.a, t.b);
  }
  EXPECT_NEAR(solver::trefftz_induced_drag(traces, Eigen::Vector3d(1.0, 0.0, 0.0), rho) / exact, 1.0,
              kRelativeTolerance);
  // ... nor on the order of the strips.
  std::reverse(traces.begin(), traces.end());
  EXPECT_NEAR(solver::trefftz_induced_drag(traces, Eigen::Vector3d(1.0, 0.0, 0.0), rho) / exact, 1.0,
              kRelativeTolerance);
}

TEST(Loads, WindAxesAndCoefficientSigns) {
  constexpr double kRoundOff = 1e-12;
  // Wing pitched 5 deg nose up, relative wind along +x (from the nose at -x).
  const Eigen::Matrix3d r = geometry::rotation_from_euler_deg(Eigen::Vector3d(0.0, 5.0, 0.0));
  const solver::WindAxes axes = solver::wind_axes(r, Eigen::Vector3d(10.0, 0.0, 0.0));
  EXPECT_LE((axes.drag - Eigen::Vector3d(1, 0, 0)).norm(), kRoundOff);
  EXPECT_LE((axes.lift - Eigen::Vector3d(0, 0, 1)).norm(), kRoundOff);
  EXPECT_LE((axes.side - Eigen::Vector3d(0, 1, 0)).norm(), kRoundOff);
  solver::ReferenceValues ref;
  ref.area = 2.0;
  ref.chord = 0.5;
  ref.span = 4.0;
  solver::Resultant res;
  res.force = Eigen::Vector3d(0.0, 0.0, 10.0);       // upward
  res.moment = r * Eigen::Vector3d(-1.0, 3.0, 0.0);  // body axes: right wing up, nose up
  const std::vector<double> c = solver::load_coefficients(res, r, axes, 5.0, ref);
  EXPECT_NEAR(c[0], 1.0, kRoundOff);                 // CL = 10 / (5 * 2)
  EXPECT_NEAR(c[3], 1.0 / (10.0 * 2.0), kRoundOff);  // Croll = +1/(qS b/2): right wing down is +
  EXPECT_NEAR(c[4], 3.0 / (10.0 * 0.5), kRoundOff);  // CM nose up +
}

}  // namespace
}  // namespace upanel
