// Programmatic snapshot fixtures for render tests and benchmarks: a sphere in potential flow,
// a wing with a rolled-up synthetic wake sheet, and multi-body combinations.
#pragma once

#include <Eigen/Core>

#include "solver/snapshot/snapshot.hpp"

namespace upanel::fixtures {

/// A sphere of `radius` [m] at `centre` in a unit stream along +x: latitude-longitude quads
/// with triangle fans at the poles (z axis). Fields are the analytic potential-flow values:
/// Cp = 1 − 9/4 sin²θ, mu = −3/2 R cosθ, sigma = −n·U, velocity = 3/2 (U − (U·n) n).
[[nodiscard]] snapshot::Snapshot sphere(int polar_panels, int azimuth_panels, double radius = 1.0,
                                        const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(), int body_id = 0);

/// A tapered wing with a synthetic wake that rolls up into tip vortices and curls into a
/// starting vortex at its downstream end. The fields are plausible, not solved.
struct WingFixture {
  int chordwise_panels = 12;   ///< per surface (upper and lower)
  int spanwise_panels = 16;    ///< full span
  int wake_rows = 24;          ///< streamwise wake panels (0: no wake)
  double span = 6.0;           ///< [m]
  double root_chord = 1.0;     ///< [m]
  double incidence_deg = 6.0;  ///< nose up, about the quarter chord
  double time = 1.0;           ///< [s]: wake length = 2.5 span · time / (1 + time), roll-up grows with it
  int step = 10;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m] added to every vertex
  int body_id = 0;
};

[[nodiscard]] snapshot::Snapshot wing(const WingFixture& options);

/// Both snapshots' panels in one (vertex indices and body ids of `b` shifted, names joined).
[[nodiscard]] snapshot::Snapshot merge(const snapshot::Snapshot& a, const snapshot::Snapshot& b);

}  // namespace upanel::fixtures
