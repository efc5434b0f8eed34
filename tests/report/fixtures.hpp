// Synthetic run directories for report tests: deterministic (rational functions only, no libm
// transcendental calls, so baselines hold across libm versions), small, every optional file.
#pragma once

#include <string>

#include "solver/snapshot/snapshot.hpp"

namespace upanel::testing {

/// What a synthetic unsteady run directory holds.
struct SyntheticRunOptions {
  std::string name = "flyby";
  std::string description = "Wing and tail passing a tethered balloon (synthetic report fixture)";
  int steps = 20;           ///< time steps 1..steps (an impulsive start: no step 0)
  double dt = 0.1;          ///< [s]
  double lift_scale = 1.0;  ///< scales the lift, so two runs of a comparison differ
  int snapshot_every = 5;   ///< snapshots (and frames) every k steps and at the last
  bool frames = true;       ///< frames/step_NNNNNN.png (tiny PNGs), listed in the manifest
  bool sections = true;     ///< sections.csv
  bool probes = true;       ///< probes.csv
  bool validation = true;   ///< validation.json (with one failing check) and wagner.csv
  /// flight.csv: "aircraft" free, rolling, pitching up and sinking, its yaw, lateral position
  /// and pitch and yaw rates held (write_unsteady_fixture says what each column holds).
  bool flight = false;
  snapshot::RunStatus status = snapshot::RunStatus::Completed;
  std::string message;  ///< summary message for a status other than Completed
};

/// Writes an unsteady two-body run directory (body "aircraft" with components "wing" and
/// "tail", body "balloon") to `directory`. Throws on I/O errors. With `flight`, flight.csv has
/// a row per step for "aircraft" (T = steps dt, t = k dt): roll 10 t / (1 + t) deg, pitch
/// 8 t (T - t) / T^2 deg (2 deg at T/2), yaw 0, CG at (-10 t, 0, 1 - t^2 / 2) m, velocity
/// (-10, 0, -t) m/s, p = 0.1 / (1 + t) rad/s, q = r = 0, n = (-0.05, 0.01 t, 1 + t / (1 + t));
/// the first row is an impulsive start's (coupled 0, nz = 50).
void write_unsteady_fixture(const std::string& directory, const SyntheticRunOptions& options);

/// Writes a steady (one loads row) run of a wing and a sphere, with sections.csv and
/// probes.csv but no frames, to `directory`.
void write_steady_fixture(const std::string& directory);

/// Fixed values the fixtures use, for tests that check them.
inline constexpr const char* kFixtureVersion = "0.0.0-test";
inline constexpr const char* kFixtureStarted = "2026-01-02T03:04:05Z";

}  // namespace upanel::testing
