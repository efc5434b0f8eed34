// A wake aimed straight at a body: a wing's wake convects into a sphere that
// flies with it. Wake points must never end up inside the sphere, the run must finish, and the
// sphere's loads must stay smooth while the sheet wraps around it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "solver/surface/surface.hpp"
#include "support/capture.hpp"

namespace upanel {
namespace {

/// Largest |second difference| / range of the sphere's lift after the starting vortex has
/// passed: a sheet sweeping through in one step gives >= 1; a resolved history stays well below.
constexpr double kMaxRelativeSecondDifference = 0.3;

/// The sphere's lift: a sheet sweeping through it must not make it jump. The starting vortex
/// (still in the fluid) passes the sphere, which flies at 10 m/s, within steps 3-6: a real,
/// two-step event. From step kFirstStep on the sheet only wraps around the sphere.
constexpr int kFirstStep = 8;
/// |CL| of the sphere (on its cross-section): measured 0.16 at the starting vortex's passage.
constexpr double kMaxAbsLift = 0.5;

struct Loads {
  double max_abs = 0.0;
  double smoothness = 0.0;
};

Loads sphere_lift(const testing::Capture& cap) {
  const std::vector<double> cl = cap.series("sphere.CL");
  Loads l;
  if (cl.size() < static_cast<std::size_t>(kFirstStep) + 3) return {INFINITY, INFINITY};
  for (double c : cl) l.max_abs = std::isfinite(c) ? std::max(l.max_abs, std::abs(c)) : INFINITY;
  const auto [lo, hi] = std::minmax_element(cl.begin() + kFirstStep - 1, cl.end());
  const double range = *hi - *lo;
  for (std::size_t k = kFirstStep; k + 1 < cl.size(); ++k) {
    const double d2 = std::abs(cl[k + 1] - 2.0 * cl[k] + cl[k - 1]) / range;
    l.smoothness = std::isnan(d2) ? INFINITY : std::max(l.smoothness, d2);
  }
  return l;
}

solver::SimulationInput wake_into_sphere() {
  // Wing: span 4 m, chord 1 m, 8 deg, trailing edge near z = -0.14 m. Sphere: radius 0.4 m,
  // centred 1.2 m behind the trailing edge on the sheet, at y = 1 m (inboard of the tip).
  const std::string text = R"(
name: wake_into_sphere
bodies:
  - name: wing
    placement: {attitude_deg: [0, 8, 0]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: wing, span: 4, chord: 1, chordwise_panels: 8, spanwise_panels: 12}
  - name: sphere
    placement: {position: [2.2, 1.0, -0.14]}
    motion: {velocity: [-10, 0, 0]}
    geometry: {type: sphere, radius: 0.4, axial_panels: 12, azimuthal_panels: 16}
time: {dt: 0.04, steps: 30}
output: {section_loads: false, report: false}
)";
  return case_file::parse_case(text, "wake_into_sphere.yaml").input;
}

TEST(WakeIntoBody, PointsStayOutsideAndLoadsStaySmooth) {
  solver::Simulation sim(wake_into_sphere());
  testing::Capture cap;
  cap.keep_snapshots = true;
  const snapshot::RunSummary summary = sim.run({&cap});
  ASSERT_EQ(summary.status, snapshot::RunStatus::Completed) << summary.message;
  const double kept =
      summary.diagnostics.count("wake.points_kept_outside") ? summary.diagnostics.at("wake.points_kept_outside") : 0.0;
  std::printf("wake points put back outside the sphere over the run: %.0f\n", kept);
  EXPECT_GT(kept, 0.0) << "the wake never reached the sphere: the test would not exercise the rule";

  int inside = 0, checked = 0;
  for (const snapshot::Snapshot& s : cap.snapshots) {
    // The sphere's panels (body 1) of this step, world frame.
    std::vector<int> rows;
    for (int f = 0; f < s.num_faces(); ++f)
      if (s.kind(f) == static_cast<int>(snapshot::PanelKind::Body) && s.body_id(f) == 1) rows.push_back(f);
    Eigen::MatrixX4i faces(static_cast<Eigen::Index>(rows.size()), 4);
    for (std::size_t i = 0; i < rows.size(); ++i) faces.row(static_cast<Eigen::Index>(i)) = s.faces.row(rows[i]);
    surface::SurfaceLocator sphere;
    sphere.build(s.vertices, faces);
    for (int f = 0; f < s.num_faces(); ++f) {
      if (s.kind(f) != static_cast<int>(snapshot::PanelKind::Wake)) continue;
      for (int c = 0; c < 4; ++c) {
        const int v = s.faces(f, c);
        if (v < 0) continue;
        ++checked;
        if (sphere.inside(s.vertices.row(v).transpose())) ++inside;
      }
    }
  }
  std::printf("wake corners checked %d, inside the sphere %d\n", checked, inside);
  EXPECT_EQ(inside, 0);

  const Loads steady = sphere_lift(cap);
  std::printf("velocity form: sphere |CL| max %.4f; smoothness after the starting vortex %.4f (tolerance %.2f)\n",
              steady.max_abs, steady.smoothness, kMaxRelativeSecondDifference);
  EXPECT_LE(steady.max_abs, kMaxAbsLift);
  EXPECT_LE(steady.smoothness, kMaxRelativeSecondDifference);

  // Negative control: the paper's potential form on the same run jumps by the sheet's mu as it
  // sweeps through the sphere's collocation points (measured |CL| up to 5, S > 1).
  solver::SimulationInput potential = wake_into_sphere();
  potential.wake.body_influence = solver::WakeOptions::BodyInfluence::Potential;
  solver::Simulation sim_p(potential);
  testing::Capture cap_p;
  sim_p.run({&cap_p});
  const Loads spiky = sphere_lift(cap_p);
  std::printf("potential form: sphere |CL| max %.4f; smoothness %.4f\n", spiky.max_abs, spiky.smoothness);
  EXPECT_GT(spiky.max_abs, kMaxAbsLift);
}

}  // namespace
}  // namespace upanel
