// Time per step of the unsteady solver against body panels and against wake panels, for the
// default (fast) path and the plain direct method. Writes one CSV row per
// measured step; bench/solver_scaling.py plots it.
//
//   body sweep: impulsively started AR-8 wings of 500 ... 6000 panels, 8 steps each; the time per
//               step is the mean of steps 3..8 (a small wake: the cost is the body's);
//   wake sweep: the paper's Wagner case (3030 body panels), one run each, the time of every step
//               against the wake panels at that step (fast: 250 steps = 25 000 wake panels;
//               direct: 100 steps, its rebuild + dense LU costing ~1 s per step).
//
// direct = solver.linear_solver: rebuild + wake.summation: direct; fast = the defaults.
// Usage: OMP_NUM_THREADS=2 bench_solver_scaling OUT.csv [--quick]   (--quick: smaller sweeps)
#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"

namespace {

using Clock = std::chrono::steady_clock;

/// Wall time between consecutive steps (the observer is called once per solved step).
struct StepClock : upanel::solver::StepObserver {
  int body_panels = 0;
  Clock::time_point last = Clock::now();
  std::vector<int> wake_panels;
  std::vector<double> seconds;
  void on_start(const std::vector<std::string>&, int) override { last = Clock::now(); }
  void on_step(const upanel::solver::StepResult& r) override {
    const Clock::time_point now = Clock::now();
    seconds.push_back(std::chrono::duration<double>(now - last).count());
    wake_panels.push_back(r.snapshot.num_faces() - body_panels);
    last = now;
  }
};

std::vector<std::string> mode_sets(bool direct) {
  if (!direct) return {};
  return {"solver.linear_solver=rebuild", "wake.summation=direct"};
}

StepClock run(const upanel::solver::SimulationInput& spec) {
  upanel::solver::Simulation sim(spec);
  StepClock clock;
  clock.body_panels = sim.total_panels();
  const upanel::snapshot::RunSummary s = sim.run({&clock});
  if (s.status != upanel::snapshot::RunStatus::Completed) throw std::runtime_error("run failed: " + s.message);
  return clock;
}

upanel::solver::SimulationInput wing(int chordwise, int spanwise, bool direct) {
  const std::string text =
      "name: scaling_wing\n"
      "bodies:\n"
      "  - name: wing\n"
      "    placement: {attitude_deg: [0, 5, 0]}\n"
      "    motion: {velocity: [-1, 0, 0]}\n"
      "    geometry: {type: wing, span: 8, chord: 1, chordwise_panels: " +
      std::to_string(chordwise) + ", spanwise_panels: " + std::to_string(spanwise) +
      "}\n"
      "time: {dt: 0.125, steps: 8}\n"
      "output: {section_loads: false, report: false}\n";
  return upanel::case_file::parse_case(text, "scaling_wing.yaml", ".", mode_sets(direct)).input;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.csv [--quick]\n", argv[0]);
    return 2;
  }
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  std::ofstream csv(argv[1]);
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 3;
  }
  csv << "sweep,method,body_panels,wake_panels,step,seconds\n";
  try {
    // Body sweep: (chordwise per surface, spanwise) -> 2 c s + tip caps panels.
    std::vector<std::pair<int, int>> sizes = {{10, 25}, {12, 40}, {16, 60}, {20, 75}, {24, 84}, {30, 100}};
    if (quick) sizes.resize(3);
    for (const bool direct : {false, true}) {
      for (const auto& [c, s] : sizes) {
        const StepClock clock = run(wing(c, s, direct));
        double sum = 0.0;
        int n = 0;
        for (std::size_t k = 2; k < clock.seconds.size(); ++k, ++n) sum += clock.seconds[k];
        for (std::size_t k = 0; k < clock.seconds.size(); ++k)
          csv << "body," << (direct ? "direct" : "fast") << ',' << clock.body_panels << ',' << clock.wake_panels[k]
              << ',' << k << ',' << clock.seconds[k] << '\n';
        std::printf("body sweep %-6s %5d body panels: %.4f s per step (mean of steps 3..%zu)\n",
                    direct ? "direct" : "fast", clock.body_panels, n ? sum / n : 0.0, clock.seconds.size());
        std::fflush(stdout);
      }
    }
    // Wake sweep: the Wagner case.
    for (const bool direct : {false, true}) {
      std::vector<std::string> sets = mode_sets(direct);
      sets.push_back("time.steps=" + std::to_string(quick ? 30 : (direct ? 100 : 250)));
      const StepClock clock =
          run(upanel::case_file::load_case(std::string(UPANEL_SOURCE_DIR) + "/cases/03_wagner/case.yaml", sets).input);
      double total = 0.0;
      for (std::size_t k = 0; k < clock.seconds.size(); ++k) {
        csv << "wake," << (direct ? "direct" : "fast") << ',' << clock.body_panels << ',' << clock.wake_panels[k] << ','
            << k << ',' << clock.seconds[k] << '\n';
        total += clock.seconds[k];
      }
      std::printf("wake sweep %-6s %d steps, %d wake panels at the end: %.1f s, last step %.3f s\n",
                  direct ? "direct" : "fast", static_cast<int>(clock.seconds.size()), clock.wake_panels.back(), total,
                  clock.seconds.back());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
