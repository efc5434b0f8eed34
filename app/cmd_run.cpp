// `upanel run`: solve a case, write its run directory, print the loads.
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "app/progress.hpp"
#include "app/run_info.hpp"
#include "solver/case_parser.hpp"
#include "solver/loads.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::app {

namespace {

/// Forwards every step to the run directory.
class RunDirectoryObserver : public StepObserver {
 public:
  explicit RunDirectoryObserver(RunDirectoryWriter& writer) : writer_(writer) {}
  void on_step(const Snapshot& snapshot, const std::vector<double>& loads) override {
    writer_.write_step(snapshot, loads);
    last_loads_ = loads;
  }
  const std::vector<double>& last_loads() const { return last_loads_; }

 private:
  RunDirectoryWriter& writer_;
  std::vector<double> last_loads_;
};

void print_loads(const Simulation& sim, const std::vector<double>& loads, const RunSummary& summary) {
  const std::vector<std::string>& names = sim.load_names();
  const std::vector<std::string>& coefs = load_coefficient_names();
  std::printf("\n%-24s", "loads (last step)");
  for (std::size_t c = 0; c < 6; ++c) std::printf(" %10s", coefs[c].c_str());
  std::printf(" %12s\n", "CDi_trefftz");
  for (std::size_t i = 0; i + coefs.size() <= names.size() && i < loads.size(); i += coefs.size()) {
    const std::string label = names[i].substr(0, names[i].size() - coefs[0].size() - 1);
    std::printf("%-24s", label.c_str());
    for (std::size_t c = 0; c < 6; ++c) std::printf(" %10.5f", loads[i + c]);
    const auto it = summary.diagnostics.find(label + ".CDi_trefftz");
    if (it != summary.diagnostics.end())
      std::printf(" %12.6f", it->second);
    std::printf("\n");
  }
}

}  // namespace

int cmd_run(const RunOptions& options) {
  const CaseSpec spec = load_case(options.case_file, options.overrides);
  Simulation sim(spec);
  std::string dir = options.out_dir;
  if (dir.empty()) dir = spec.output.directory.empty() ? "runs/" + spec.name : spec.output.directory;

  if (!options.quiet) {
    std::printf("%s\ncase %s: %zu bodies, %d panels\n", version_string().c_str(), spec.name.c_str(), spec.bodies.size(),
                sim.total_panels());
    std::fflush(stdout);
  }
  RunDirectoryWriter writer(dir, make_run_info(sim, options.case_file), sim.load_names());
  RunDirectoryObserver to_disk(writer);
  ProgressObserver progress(spec.name);
  std::vector<StepObserver*> observers{&to_disk};
  if (!options.quiet) observers.push_back(&progress);
  const RunSummary summary = sim.run(observers);
  writer.finish(summary);

  if (!options.quiet) {
    print_loads(sim, to_disk.last_loads(), summary);
    std::printf("\nstatus: %s, %d step(s), %.2f s", to_string(summary.status).c_str(), summary.steps_completed,
                summary.wall_seconds);
    for (const auto& [phase, s] : summary.phase_seconds) std::printf(", %s %.2f s", phase.c_str(), s);
    std::printf("\n");
  }
  if (summary.status != RunStatus::Completed) std::fprintf(stderr, "upanel: run ended abnormally: %s\n", summary.message.c_str());
  std::printf("run directory: %s\n", std::filesystem::absolute(dir).lexically_normal().c_str());
  return summary.status == RunStatus::Completed ? kExitOk : kExitRunFailed;
}

}  // namespace upanel::app
