// Reference curves of a case against its run: errors, checks, validation.json.
#include "app/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "common/errors.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"
#include "solver/snapshot/validation_file.hpp"

namespace upanel::app {

namespace {

namespace fs = std::filesystem;

/// The loads column `name` of the last step of a steady solve of `spec`.
double steady_value(solver::SimulationInput input, const std::string& name) {
  input.time.unsteady = false;
  struct Last : solver::StepObserver {
    std::vector<double> loads;
    void on_step(const solver::StepResult& r) override { loads = r.loads; }
  } last;
  solver::Simulation sim(input);
  sim.run({&last});
  const std::vector<std::string>& names = sim.load_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end() || last.loads.empty()) return std::numeric_limits<double>::quiet_NaN();
  return last.loads[static_cast<std::size_t>(it - names.begin())];
}

}  // namespace

bool normalises_by_steady_solve(const case_file::CaseFile& spec) {
  return std::any_of(spec.validation.begin(), spec.validation.end(),
                     [](const case_file::ValidationSpec& v) { return v.normalise_by_steady; });
}

int write_validation(const std::string& run_dir, const case_file::CaseFile& spec, bool quiet) {
  if (spec.validation.empty()) return 0;
  const fs::path dir(run_dir);
  const snapshot::LoadsTable loads = snapshot::read_loads_csv((dir / "loads.csv").string());
  std::optional<snapshot::LoadsTable> probes;
  if (fs::exists(dir / snapshot::kProbesFile)) probes = snapshot::read_probes((dir / snapshot::kProbesFile).string());
  const std::vector<snapshot::CutRow> cuts = fs::exists(dir / snapshot::kCutsFile)
                                                 ? snapshot::read_cuts((dir / snapshot::kCutsFile).string())
                                                 : std::vector<snapshot::CutRow>{};
  const std::vector<snapshot::ChordwiseRow> chordwise =
      fs::exists(dir / snapshot::kChordwiseFile) ? snapshot::read_chordwise((dir / snapshot::kChordwiseFile).string())
                                                 : std::vector<snapshot::ChordwiseRow>{};
  const std::vector<snapshot::FlightRow> flight = fs::exists(dir / snapshot::kFlightFile)
                                                      ? snapshot::read_flight((dir / snapshot::kFlightFile).string())
                                                      : std::vector<snapshot::FlightRow>{};
  snapshot::Validation doc;
  int failed = 0;
  for (const case_file::ValidationSpec& v : spec.validation) {
    const std::vector<double>& rx = v.reference_x;
    const std::vector<double>& ry = v.reference_y;
    double y_scale = v.y_scale;
    if (v.normalise_by_steady) {
      const double steady = steady_value(spec.input, v.against);
      y_scale /= steady;
    }
    // Copy the reference next to the run, so the run directory stays complete, under a name of
    // upanel's: the file's own name comes from a case file, which may be anyone's, and must not
    // choose what is replaced (a reference named .bashrc in a run directory set to $HOME).
    const std::string copy = "reference_" + std::to_string(doc.curves.size() + 1) + ".csv";
    std::error_code ec;
    fs::copy_file(v.reference, fs::path(run_dir) / copy, fs::copy_options::overwrite_existing, ec);
    if (ec) throw IoError("cannot copy " + v.reference + " into " + run_dir + ": " + ec.message());

    snapshot::ReferenceCurve c;
    c.name = v.name;
    c.x_label = v.x_label;
    c.y_label = v.y_label;
    c.reference_label = v.reference_label;
    c.source = v.source;
    c.csv = copy;
    c.x_column = v.x_column;
    c.y_column = v.y_column;
    c.against = v.against;
    c.x_scale = v.x_scale;
    c.x_offset = v.x_offset;
    c.y_scale = y_scale;
    c.y_offset = v.y_offset;
    if (v.x_min > -1e299) c.x_min = v.x_min;
    if (v.x_max < 1e299) c.x_max = v.x_max;
    doc.curves.push_back(c);

    if (v.tolerance <= 0.0) continue;
    // Largest error of the measured curve over the compared range (reference interpolated
    // linearly between its rows), relative or absolute.
    const bool relative = v.error_kind == case_file::ValidationSpec::Error::Relative;
    const std::optional<snapshot::MeasuredCurve> m =
        snapshot::measured_curve(v.against, loads, probes ? &*probes : nullptr, cuts, chordwise, flight);
    double worst = std::numeric_limits<double>::quiet_NaN();
    if (m) {
      int compared = 0;
      for (std::size_t k = 0; k < m->x.size(); ++k) {
        const double x = v.x_scale * m->x[k] + v.x_offset;
        if (x < v.x_min - 1e-9 || x > v.x_max + 1e-9 || x < rx.front() || x > rx.back()) continue;
        const std::size_t i = std::clamp<std::size_t>(
            static_cast<std::size_t>(std::upper_bound(rx.begin(), rx.end(), x) - rx.begin()), 1, rx.size() - 1);
        const double ref = ry[i - 1] + (x - rx[i - 1]) / (rx[i] - rx[i - 1]) * (ry[i] - ry[i - 1]);
        const double y = y_scale * m->y[k] + v.y_offset;
        const double err = relative ? std::abs(y / ref - 1.0) : std::abs(y - ref);
        worst = compared++ == 0 || std::isnan(err) ? err : std::max(worst, err);
      }
      // No measured point in the compared range (a short run): NaN, which never passes.
    }
    snapshot::ValidationCheck check;
    check.name = v.name;
    check.quantity = (relative ? "max |y / y_ref - 1| of " : "max |y - y_ref| of ") + v.against;
    check.expected = 0.0;
    check.measured = worst;
    check.error = worst;
    check.error_kind = relative ? "relative" : "absolute";
    check.tolerance = v.tolerance;
    check.pass = std::isfinite(worst) && worst <= v.tolerance;
    check.source = v.source;
    doc.checks.push_back(check);
    if (!check.pass) ++failed;
    if (!quiet && relative)
      std::printf("validation: %s: max relative error %.2f %% (tolerance %.2f %%): %s\n", v.name.c_str(), 100.0 * worst,
                  100.0 * v.tolerance, check.pass ? "pass" : "FAIL");
    else if (!quiet)
      std::printf("validation: %s: max error %.3g (tolerance %.3g): %s\n", v.name.c_str(), worst, v.tolerance,
                  check.pass ? "pass" : "FAIL");
  }
  snapshot::write_validation(run_dir, doc);
  return failed;
}

}  // namespace upanel::app
