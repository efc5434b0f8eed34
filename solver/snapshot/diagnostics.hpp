// The keys of RunSummary::diagnostics (manifest.json "summary.diagnostics"): written by the
// solver, shown by the report, one list for both.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace upanel::snapshot::diagnostics {

/// Dense LU factorisations of the system matrix over the run.
inline constexpr std::string_view kFactorisations = "solve.factorisations";
/// GMRES iterations over the run, and the most in one solve.
inline constexpr std::string_view kGmresIterations = "solve.gmres_iterations";
inline constexpr std::string_view kGmresMaxIterations = "solve.gmres_max_iterations";
/// Largest relative residual |A mu - b| / |b| of the linear solves.
inline constexpr std::string_view kResidual = "solve.residual";
/// Largest relative violation of Kelvin's theorem (bound against shed circulation).
inline constexpr std::string_view kKelvinError = "kelvin.max_relative_error";
/// Vortex-core (or cut-off) radius of the wake filaments [m].
inline constexpr std::string_view kCoreRadius = "wake.core_radius";
/// Sums evaluated by the treecode instead of directly.
inline constexpr std::string_view kTreecodeSums = "wake.treecode_sums";
/// Wake points put back outside a body by the keep-out rule.
inline constexpr std::string_view kPointsKeptOutside = "wake.points_kept_outside";
/// Far-wake row pairs left unmerged because they were next to a body.
inline constexpr std::string_view kMergesSkippedNearBodies = "wake.merges_skipped_near_bodies";

/// The free-flight sub-iteration (time.coupling): solves over the run, the largest corrector
/// change a step ended with, and the steps that ended above the tolerance.
inline constexpr std::string_view kCouplingSolves = "flight.coupling_solves";
inline constexpr std::string_view kCouplingMaxChange = "flight.coupling_max_change";
inline constexpr std::string_view kCouplingUnconverged = "flight.coupling_unconverged_steps";

/// "BODY.CDi_trefftz": the Trefftz-plane induced drag coefficient of a body's wake.
[[nodiscard]] inline std::string trefftz_key(const std::string& body) { return body + ".CDi_trefftz"; }
inline constexpr std::string_view kTrefftzSuffix = ".CDi_trefftz";

/// How a reader shows a key: its label, what kind of number it is, and what it means.
struct Description {
  std::string_view key;
  std::string_view label;
  std::string_view kind;  ///< "count", "relative", "length" or "value"
  std::string_view meaning;
};

/// Every key above but the Trefftz drags, in the order a report lists them.
[[nodiscard]] inline const std::vector<Description>& descriptions() {
  static const std::vector<Description> list{
      {kFactorisations, "Matrix factorisations (LU)", "count",
       "Dense LU factorisations of the influence matrix: one for rigid configurations, more when bodies move "
       "relative to each other."},
      {kGmresIterations, "Linear-solver iterations (GMRES, total)", "count",
       "GMRES iterations over the run, when the bodies move relative to each other."},
      {kGmresMaxIterations, "Linear-solver iterations (GMRES, most in one step)", "count", ""},
      {kResidual, "Linear-solve residual, largest (relative)", "relative", "|A x - b| / |b|, largest over the run"},
      {kKelvinError, "Kelvin circulation error (largest, relative)", "relative",
       "Kelvin's theorem: the total circulation of bodies and wakes stays zero; largest violation over the run "
       "relative to the bound circulation."},
      {kCoreRadius, "Wake vortex core radius [m]", "length",
       "Cut-off radius of the wake's vortex filaments for the roll-up velocities."},
      {kTreecodeSums, "Treecode sums", "count", "Wake sums evaluated by the multipole treecode."},
      {kPointsKeptOutside, "Wake points kept outside bodies", "count",
       "Wake points the rollup carried into a body, put back just outside it."},
      {kMergesSkippedNearBodies, "Far-wake merges skipped near bodies", "count",
       "Row pairs of wake.merge_after left as shed because they were within 3 panel sizes of a body."},
      {kCouplingSolves, "Free-flight coupling: solves (total)", "count",
       "Solves of the body system over the run with the sub-iterated free-flight coupling (time.coupling): one "
       "per step plus one per corrector pass."},
      {kCouplingMaxChange, "Free-flight coupling: final change (largest)", "relative",
       "The corrector's last change of a free body's state at a step, relative to its airspeed; largest over "
       "the run."},
      {kCouplingUnconverged, "Free-flight coupling: steps not converged", "count",
       "Steps whose corrector change was still above time.coupling.tolerance after time.coupling.iterations "
       "passes."},
  };
  return list;
}

}  // namespace upanel::snapshot::diagnostics
