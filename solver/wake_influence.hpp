// The sums of wake panels on points, direct or by treecode (one decision for velocity and
// potential), the frozen wake rows acting on the bodies, and the rollup velocities of the wakes.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/kernels/treecode.hpp"
#include "solver/simulation_input.hpp"
#include "solver/wake.hpp"

namespace upanel::solver {

/// wake.summation: auto uses the treecode for a sum over at least this many source panels; below
/// it the direct loops are as fast (bench/RESULTS.md, "Wake treecode" and "Unsteady solver").
inline constexpr int kTreecodeMinPanels = 500;
/// Old wake rows are summed into the right-hand side in blocks of this many panels, so the
/// influence matrix of a long wake is never held whole (N x 2048 doubles at a time).
inline constexpr int kWakeBlock = 2048;
/// A wake point moving faster than this multiple of the largest kinematic speed in the run
/// means the rollup has become unstable (a vortex core too small for the time step, or a
/// wake point through a panel): the run stops with a numerical-failure status.
inline constexpr double kRunawayFactor = 50.0;

/// Sums over many source panels with the wake kernel: the treecode where wake.summation and the
/// thresholds above ask for it (each such sum counted in the diagnostics, wake.treecode_sums),
/// else the direct loops.
class WakeSums {
 public:
  WakeSums(const WakeOptions& options, const kernels::KernelOptions& kernel, std::map<std::string, double>& diagnostics)
      : options_(options), kernel_(kernel), diagnostics_(&diagnostics) {}
  /// The treecode options for a sum over `sources`, or nothing for a direct sum.
  [[nodiscard]] std::optional<kernels::TreecodeOptions> treecode_for(const kernels::PanelSet& sources) const;
  /// Velocity at `points` (#P×3) of `panels` (doublets mu, sources sigma, which may be empty).
  [[nodiscard]] Eigen::MatrixX3d velocity(const kernels::PanelSet& panels, const Eigen::VectorXd& mu,
                                          const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points) const;
  /// Potential C mu at `points` (#P) of doublet panels: treecode, or direct in blocks of
  /// kWakeBlock panels (never the whole matrix).
  [[nodiscard]] Eigen::VectorXd potential(const std::vector<Eigen::Vector3d>& vertices,
                                          const std::vector<Eigen::Vector4i>& faces, const std::vector<double>& mu,
                                          const Eigen::MatrixX3d& points) const;
  [[nodiscard]] const kernels::KernelOptions& kernel() const { return kernel_; }

 private:
  WakeOptions options_;
  kernels::KernelOptions kernel_;
  std::map<std::string, double>* diagnostics_;
};

/// What the wake rows with frozen strengths (all but the newest fold_rows) do to the bodies.
struct FrozenWake {
  /// Velocity form (on other components): induced velocity at each collocation point (#N×3)
  /// [m/s], part of the onset flow; and the rate of change of their potential following the
  /// panel (#N) [m^2/s^2], for the unsteady Bernoulli equation.
  Eigen::MatrixX3d velocity;
  Eigen::VectorXd rate;
  /// Potential form (on the component that shed them): the right-hand side -C mu (#N).
  Eigen::VectorXd own;
};

/// The frozen wake rows on the bodies at their current placement (docs/theory.md, "Wakes near
/// bodies"); the bodies' sigma take the normal component of the velocity form.
[[nodiscard]] FrozenWake frozen_wake_on_body(const WakeSet& wakes, BodySet& bodies, int fold_rows, double dt,
                                             const WakeSums& sums, const WakeOptions& options);

/// Velocities of every free wake point (force-free rollup, paper eqs. 8 and 14: every body and
/// wake; frozen rollup: the freestream only) into wakes.velocity. Returns "" or, when a point
/// moves faster than kRunawayFactor times the largest kinematic speed, why the run must stop.
[[nodiscard]] std::string rollup(WakeSet& wakes, const BodySet& bodies, const Eigen::VectorXd& mu, const WakeSums& sums,
                                 const SimulationInput& input);

}  // namespace upanel::solver
