// Trim to a target lift coefficient: the pitch attitude that gives a steady CL.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "solver/simulation_input.hpp"

namespace upanel::solver {

/// How the trim of one body went.
struct TrimResult {
  std::string body;        ///< body name
  int body_index = 0;      ///< index in SimulationInput::bodies
  bool converged = false;  ///< |cl - target_cl| < tolerance within max_solves steady solves
  double target_cl = 0.0;  ///< [-]
  double alpha_deg = 0.0;  ///< pitch attitude found (the last one tried when not converged) [deg], nose up +
  double cl = 0.0;         ///< steady CL at alpha_deg [-]
  int solves = 0;          ///< steady solves used
  std::vector<std::pair<double, double>> history;  ///< (pitch [deg], CL) of every solve, in order
  std::string message;                             ///< "" when converged; else why not
};

/// A case with every `trim`-enabled body set to its trimmed pitch, and how each trim went.
struct TrimOutcome {
  SimulationInput input;           ///< the input with every trimmed body's placement.attitude_deg.y() replaced
  std::vector<TrimResult> bodies;  ///< one per trimmed body, in body order
  [[nodiscard]] bool converged() const;
};

/// Trims every body whose `trim.enabled` is set: a secant iteration on its pitch attitude
/// (placement.attitude_deg.y(), nose up positive, about the body's own y axis after yaw) so
/// that a steady solve of the body alone, in the case's freestream with its own motion and
/// reference values, gives CL = target_cl to the trim tolerance. The body alone, not among the
/// others: its trimmed attitude is its flight condition before any encounter, so it does not
/// change with the separation of the bodies (a sweep over the separation flies the same
/// airplanes). The first step uses the lift slope of lifting-line theory, 2 pi AR / (AR + 2)
/// per radian with AR = b^2 / S of the reference values (Katz & Plotkin, Low-Speed
/// Aerodynamics, §8.1 / eq. 8.2 for the elliptic wing), then the secant through the last two
/// solves; potential-flow CL is nearly linear in alpha, so 3-4 solves are typical.
///
/// A trim that does not converge (max_solves reached, a non-finite CL, a zero slope) is
/// reported in its TrimResult (converged = false, message) and leaves the last pitch tried;
/// nothing is thrown for it. The caller carries the attitudes into its case file
/// (case_file::with_attitudes), so the manifest shows what ran and a re-run converges at once.
/// Throws InputError from building the body (bad geometry), as Simulation does.
[[nodiscard]] TrimOutcome trim_case(const SimulationInput& input);

}  // namespace upanel::solver
