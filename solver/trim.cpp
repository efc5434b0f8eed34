// Trim to a target lift coefficient: secant iteration on a body's pitch over steady solves.
#include "solver/trim.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "common/text.hpp"
#include "solver/body_build.hpp"
#include "solver/simulation.hpp"

namespace upanel::solver {

namespace {

/// Largest pitch change of one secant step [deg]: a bad first slope (a body that hardly lifts)
/// must not throw the attitude past stall-free potential-flow angles in one go.
constexpr double kMaxStepDeg = 10.0;
/// A secant slope below this [1/deg] is taken as "CL does not change with pitch" (a body that
/// makes no lift, e.g. a sphere): the iteration stops instead of dividing by round-off.
constexpr double kMinSlopePerDeg = 1e-6;

/// Keeps the named column of the (single) step of a steady solve.
class LastCl : public StepObserver {
 public:
  explicit LastCl(std::string column) : column_(std::move(column)) {}
  void on_start(const std::vector<std::string>& names, int) override {
    index_ = -1;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == column_) index_ = static_cast<int>(i);
  }
  void on_step(const StepResult& r) override {
    if (index_ >= 0 && static_cast<std::size_t>(index_) < r.loads.size())
      cl_ = r.loads[static_cast<std::size_t>(index_)];
  }
  [[nodiscard]] double cl() const { return cl_; }

 private:
  std::string column_;
  int index_ = -1;
  double cl_ = NAN;
};

/// The case reduced to one body, steady, writing nothing.
SimulationInput single_body_steady(const SimulationInput& spec, std::size_t body) {
  SimulationInput one = spec;
  one.bodies = {spec.bodies[body]};
  one.bodies.front().trim.enabled = false;
  one.bodies.front().free.enabled = false;  // a free body is trimmed at its initial state
  one.time = TimeSpec{};
  one.section_loads = false;
  one.chordwise.stations.clear();
  one.probes.clear();
  return one;
}

/// Steady CL of body `body` of `spec` at pitch `pitch_deg` (NaN if the solve failed).
double steady_cl(const SimulationInput& one, double pitch_deg) {
  SimulationInput c = one;
  c.bodies.front().placement.attitude_deg.y() = pitch_deg;
  Simulation sim(c);
  LastCl obs(c.bodies.front().name + ".CL");
  const snapshot::RunSummary s = sim.run({&obs});
  return s.status == snapshot::RunStatus::Completed ? obs.cl() : NAN;
}

std::string fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

TrimResult trim_body(const SimulationInput& spec, std::size_t b) {
  const BodySpec& body = spec.bodies[b];
  const TrimSpec& t = body.trim;
  TrimResult r;
  r.body = body.name;
  r.body_index = static_cast<int>(b);
  r.target_cl = t.target_cl;
  const SimulationInput one = single_body_steady(spec, b);
  // A mesh body's reference values may wait for its surface: the built body has them.
  const ReferenceValues ref = body.reference_from_surface.any() ? build_body(body).reference : body.reference;
  const double ar = ref.span * ref.span / ref.area;
  const double slope0 = 2.0 * std::numbers::pi * ar / (ar + 2.0) * std::numbers::pi / 180.0;  // [1/deg]

  double a0 = body.placement.attitude_deg.y();
  double cl0 = steady_cl(one, a0);
  r.history.emplace_back(a0, cl0);
  double a_prev = 0.0, cl_prev = 0.0;
  bool have_prev = false;
  while (true) {
    r.solves = static_cast<int>(r.history.size());
    r.alpha_deg = a0;
    r.cl = cl0;
    if (!std::isfinite(cl0)) {
      r.message = "the steady solve at pitch " + fixed(a0, 4) + " deg gave no finite CL";
      return r;
    }
    if (std::abs(cl0 - t.target_cl) < t.tolerance) {
      r.converged = true;
      return r;
    }
    if (r.solves >= t.max_solves) {
      r.message = "no convergence in " + std::to_string(t.max_solves) + " steady solves: CL " + fixed(cl0, 6) +
                  " at pitch " + fixed(a0, 4) + " deg, target " + fixed(t.target_cl, 6) + " +- " +
                  format_number(t.tolerance);
      return r;
    }
    double slope = slope0;
    if (have_prev && a0 != a_prev) slope = (cl0 - cl_prev) / (a0 - a_prev);
    if (!std::isfinite(slope) || std::abs(slope) < kMinSlopePerDeg) {
      r.message = "CL does not change with pitch (slope " + format_number(slope) + " per deg near " + fixed(a0, 4) +
                  " deg): the body cannot be trimmed";
      return r;
    }
    double step = (t.target_cl - cl0) / slope;
    if (std::abs(step) > kMaxStepDeg) step = std::copysign(kMaxStepDeg, step);
    a_prev = a0;
    cl_prev = cl0;
    have_prev = true;
    a0 += step;
    cl0 = steady_cl(one, a0);
    r.history.emplace_back(a0, cl0);
  }
}

}  // namespace

bool TrimOutcome::converged() const {
  for (const TrimResult& r : bodies)
    if (!r.converged) return false;
  return true;
}

TrimOutcome trim_case(const SimulationInput& input) {
  TrimOutcome out;
  out.input = input;
  for (std::size_t b = 0; b < input.bodies.size(); ++b) {
    if (!input.bodies[b].trim.enabled) continue;
    TrimResult r = trim_body(input, b);
    out.input.bodies[b].placement.attitude_deg.y() = r.alpha_deg;
    out.bodies.push_back(std::move(r));
  }
  return out;
}

}  // namespace upanel::solver
