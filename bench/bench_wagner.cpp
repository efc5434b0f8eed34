// The paper's Wagner case end to end (3000 panels, 100 steps, free wake): time per phase, for
// the plain direct method and for the default (fast) path, run in one process on the same
// machine, with the largest load difference between the two.
//
//   direct: solver.linear_solver = rebuild (every influence matrix rebuilt and a dense LU every
//           step) and wake.summation = direct (every panel pair of the rollup and the wake-on-body
//           sums evaluated exactly);
//   fast:   the defaults (rigid body matrices and LU reused, GMRES when the matrix changes, the
//           treecode above kTreecodeMinPanels source panels).
//
// Run: OMP_NUM_THREADS=2 build/release/bench/bench_wagner [--benchmark_filter=...]; the counters
// give seconds per phase, and on the fast run the load difference against the direct one
// (max_rel_load_diff: largest |fast - direct| over steps and load columns, divided by the largest
// |direct| of that column or by 0.01 if smaller) when the direct run came first (it does in the default order).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"

namespace {

struct Record : upanel::solver::StepObserver {
  std::vector<std::vector<double>> loads;
  void on_step(const upanel::solver::StepResult& r) override { loads.push_back(r.loads); }
};

std::map<int, std::vector<std::vector<double>>> g_loads;  // by steps: the direct run's loads
std::map<int, double> g_direct_seconds;

double max_relative_difference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size() || a.empty()) return NAN;
  double worst = 0.0;
  for (std::size_t c = 0; c < a.front().size(); ++c) {
    double scale = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      scale = std::max(scale, std::abs(a[k][c]));
      diff = std::max(diff, std::abs(a[k][c] - b[k][c]));
    }
    worst = std::max(worst, diff / std::max(scale, 0.01));  // round-off columns (CY, Croll) at 0.01
  }
  return worst;
}

enum class Mode { Direct, Fast, Treecode };

void run_case(benchmark::State& state, Mode mode) {
  const bool direct = mode == Mode::Direct;
  const int steps = static_cast<int>(state.range(0));
  std::vector<std::string> sets = {"time.steps=" + std::to_string(steps)};
  if (direct) {
    sets.emplace_back("solver.linear_solver=rebuild");
    sets.emplace_back("wake.summation=direct");
  }
  if (mode == Mode::Treecode) sets.emplace_back("wake.summation=treecode");
  const upanel::solver::SimulationInput spec =
      upanel::case_file::load_case(std::string(UPANEL_SOURCE_DIR) + "/cases/03_wagner/case.yaml", sets).input;
  upanel::snapshot::RunSummary summary;
  int panels = 0;
  Record record;
  for (auto _ : state) {
    upanel::solver::Simulation sim(spec);
    panels = sim.total_panels();
    record.loads.clear();
    summary = sim.run({&record});
  }
  state.counters["body_panels"] = panels;
  state.counters["wake_panels_end"] = summary.wake_panels;
  state.counters["steps"] = summary.steps_completed;
  state.counters["s_per_step"] = summary.wall_seconds / summary.steps_completed;
  for (const auto& [phase, seconds] : summary.phase_seconds) state.counters[phase + "_s"] = seconds;
  if (direct) {
    g_loads[steps] = record.loads;
    g_direct_seconds[steps] = summary.wall_seconds;
  } else if (g_loads.count(steps) != 0) {
    state.counters["max_rel_load_diff"] = max_relative_difference(g_loads[steps], record.loads);
    state.counters["speedup_vs_direct"] = g_direct_seconds[steps] / summary.wall_seconds;
  }
}

void BM_WagnerDirect(benchmark::State& state) { run_case(state, Mode::Direct); }
void BM_WagnerFast(benchmark::State& state) { run_case(state, Mode::Fast); }
// The treecode for every sum, the body's 3030 panels on the wake points included.
void BM_WagnerTreecodeEverywhere(benchmark::State& state) { run_case(state, Mode::Treecode); }
BENCHMARK(BM_WagnerDirect)->Arg(100)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_WagnerFast)->Arg(100)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_WagnerTreecodeEverywhere)->Arg(100)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
