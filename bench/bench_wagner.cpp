// The paper's Wagner case end to end (3000 panels, 100 steps, free wake): time per phase.
#include <benchmark/benchmark.h>

#include <string>

#include "solver/case_parser.hpp"
#include "solver/simulation.hpp"

namespace {

struct Null : upanel::StepObserver {
  void on_step(const upanel::StepResult&) override {}
};

void BM_WagnerPaperCase(benchmark::State& state) {
  const int steps = static_cast<int>(state.range(0));
  const upanel::CaseSpec spec = upanel::load_case(std::string(UPANEL_SOURCE_DIR) + "/cases/03_wagner/case.yaml",
                                                  {"time.steps=" + std::to_string(steps)});
  upanel::RunSummary summary;
  int panels = 0;
  for (auto _ : state) {
    upanel::Simulation sim(spec);
    panels = sim.total_panels();
    Null null;
    summary = sim.run({&null});
  }
  state.counters["body_panels"] = panels;
  state.counters["wake_panels_end"] = summary.wake_panels;
  state.counters["steps"] = summary.steps_completed;
  state.counters["s_per_step"] = summary.wall_seconds / summary.steps_completed;
  for (const auto& [phase, seconds] : summary.phase_seconds) state.counters[phase + "_s"] = seconds;
}
BENCHMARK(BM_WagnerPaperCase)->Arg(100)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
