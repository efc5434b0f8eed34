// `upanel run`: solve a case, write its run directory, print the loads.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <new>
#include <optional>

#include "app/commands.hpp"
#include "app/messages.hpp"
#include "app/progress.hpp"
#include "app/render_commands.hpp"
#include "app/report_commands.hpp"
#include "app/run_info.hpp"
#include "app/validation.hpp"
#include "common/errors.hpp"
#include "common/limits.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/loads.hpp"
#include "solver/overlap.hpp"
#include "solver/run_estimate.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/diagnostics.hpp"
#include "solver/snapshot/ownership.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"
#include "solver/snapshot/vtp.hpp"
#include "solver/trim.hpp"

namespace upanel::app {

namespace {

/// What SIGINT or SIGTERM prints before the run ends by the signal: written by the handler with
/// write(2), the one output call safe there, so it is prepared before the run starts. Every file
/// of the run directory is complete at any instant (temporary files renamed, whole rows
/// appended), so ending at once loses at most the step in progress.
char g_interrupt_hint[4096] = {};
std::size_t g_interrupt_hint_length = 0;

extern "C" void on_interrupt(int sig) {
  if (g_interrupt_hint_length > 0) {
    const ssize_t ignored = write(STDERR_FILENO, g_interrupt_hint, g_interrupt_hint_length);
    (void)ignored;
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// From here on, Ctrl-C (or a kill) prints `hint` ("upanel: interrupted; ..." and what to run).
void on_interrupt_say(const std::string& hint) {
  g_interrupt_hint_length = std::min(hint.size(), sizeof g_interrupt_hint);
  std::memcpy(g_interrupt_hint, hint.data(), g_interrupt_hint_length);
  struct sigaction action = {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// The output policy of the run directory: a .vtp for every snapshot_every-th step, the first
/// and the last step always (and the single step of a steady solve).
bool wants_snapshot(const case_file::OutputOptions& output, const solver::TimeSpec& time, int step) {
  if (!time.unsteady) return true;
  const int first = time.start == solver::TimeSpec::Start::Steady ? 0 : 1;
  return step % std::max(1, output.snapshot_every) == 0 || step == time.steps || step == first;
}

/// Forwards every step to the run directory: snapshots (by wants_snapshot), loads, section
/// loads and probe histories.
class RunDirectoryObserver : public solver::StepObserver {
 public:
  RunDirectoryObserver(snapshot::RunDirectoryWriter& writer, const case_file::CaseFile& c) : writer_(writer), case_(c) {
    for (const solver::ProbeSpec& p : c.input.probes) probe_names_.push_back(p.name);
  }
  void on_step(const solver::StepResult& r) override {
    // Every row of the step first, the snapshot last (RunDirectoryWriter::write_snapshot): a
    // resumed run restarts after the last listed snapshot and finds all of its rows.
    writer_.write_loads(r.snapshot.time, r.loads);
    snapshot::append_sections(writer_, r.sections);
    snapshot::append_probes(writer_, r.snapshot.time, probe_names_, r.probes);
    snapshot::append_chordwise(writer_, r.chordwise);
    snapshot::append_cuts(writer_, r.cuts);
    snapshot::append_flight(writer_, r.flight);
    snapshot::StepRow cost;
    cost.step = r.snapshot.step;
    cost.time = r.snapshot.time;
    cost.wake_panels = r.cost.wake_panels;
    cost.solver = r.cost.iterative ? "gmres" : "lu";
    cost.iterations = r.cost.iterations;
    cost.residual = r.cost.residual;
    cost.seconds = r.cost.seconds;
    for (const std::string& p : snapshot::step_phases()) {
      const auto it = r.cost.phase_seconds.find(p);
      cost.phase_seconds.push_back(it == r.cost.phase_seconds.end() ? 0.0 : it->second);
    }
    snapshot::append_step(writer_, cost);
    if (wants_snapshot(case_.output, case_.input.time, r.snapshot.step)) writer_.write_snapshot(r.snapshot);
    last_loads_ = r.loads;
  }
  const std::vector<double>& last_loads() const { return last_loads_; }

 private:
  snapshot::RunDirectoryWriter& writer_;
  const case_file::CaseFile& case_;
  std::vector<std::string> probe_names_;
  std::vector<double> last_loads_;
};

void print_loads(const solver::Simulation& sim, const std::vector<double>& loads, const snapshot::RunSummary& summary) {
  const std::vector<std::string>& names = sim.load_names();
  if (loads.size() != names.size()) return;
  std::map<std::string, double> value;
  for (std::size_t i = 0; i < names.size(); ++i) value[names[i]] = loads[i];
  const std::vector<std::string> shown{"CL", "CD", "CY", "Croll", "CM", "Cn"};
  std::printf("\n%-24s", "loads (last step)");
  for (const std::string& c : shown) std::printf(" %10s", c.c_str());
  std::printf(" %12s\n", "CDi_trefftz");
  for (const std::string& name : names) {
    if (name.size() < 3 || name.compare(name.size() - 3, 3, ".CL") != 0) continue;
    const std::string label = name.substr(0, name.size() - 3);
    std::printf("%-24s", label.c_str());
    for (const std::string& c : shown) std::printf(" %10s", format_fixed(value[label + "." + c], 5).c_str());
    const auto it = summary.diagnostics.find(label + ".CDi_trefftz");
    if (it != summary.diagnostics.end()) std::printf(" %12s", format_fixed(it->second, 6).c_str());
    if (value.count(label + ".CT"))
      std::printf("   CT %s  CQ %s", format_fixed(value[label + ".CT"], 6).c_str(),
                  format_fixed(value[label + ".CQ"], 6).c_str());
    std::printf("\n");
  }
}

/// The free-flight sub-iteration (time.coupling): solves per step and how far it converged. A
/// step left above the tolerance is a warning, even with -q.
void print_coupling(const solver::TimeSpec& time, const snapshot::RunSummary& summary, bool quiet) {
  const auto at = [&](std::string_view key) {
    const auto it = summary.diagnostics.find(std::string(key));
    return it == summary.diagnostics.end() ? 0.0 : it->second;
  };
  namespace diagnostics = snapshot::diagnostics;
  const double solves = at(diagnostics::kCouplingSolves);
  if (time.coupling.iterations <= 0 || solves <= 0.0) return;
  const double unconverged = at(diagnostics::kCouplingUnconverged);
  const double worst = at(diagnostics::kCouplingMaxChange);
  if (!quiet)
    std::printf(
        "free-flight coupling: %.0f solves over the sub-iterated steps, largest final change %s (tolerance %s)\n",
        solves, format_sig(worst, 3).c_str(), format_sig(time.coupling.tolerance, 3).c_str());
  if (unconverged > 0.0)
    std::fprintf(stderr,
                 "upanel: warning: the free-flight coupling did not converge at %.0f step(s) within %d pass(es): "
                 "largest final change %s against time.coupling.tolerance %s (flight.csv, column change); a "
                 "smaller time.dt, or more time.coupling.iterations\n",
                 unconverged, time.coupling.iterations, format_sig(worst, 3).c_str(),
                 format_sig(time.coupling.tolerance, 3).c_str());
}

}  // namespace

namespace {

/// The case, simulation and writer of a resumed run (upanel run --resume RUN_DIR).
struct Resumed {
  case_file::CaseFile spec;
  std::unique_ptr<solver::Simulation> sim;
  std::unique_ptr<snapshot::RunDirectoryWriter> writer;
  bool complete = false;
};

Resumed open_resumed(const std::string& dir, const std::vector<std::string>& overrides) {
  Resumed r;
  const snapshot::RunDirectory old = snapshot::read_run_directory(dir);
  if (!overrides.empty())
    throw InputError(InputProblem{"--set", 0, 0, "--resume",
                                  "a resumed run continues the case it started with; --set is not allowed"});
  r.spec = case_file::parse_case(old.info.case_yaml, (std::filesystem::path(dir) / "manifest.json").string());
  r.spec.source_file = old.info.case_file;
  if (old.summary.status == snapshot::RunStatus::Completed) {
    r.complete = true;
    return r;
  }
  if (old.snapshots.empty())
    throw IoError("cannot resume " + dir + ": it has no complete snapshot (start the run again)");
  const snapshot::Snapshot last =
      snapshot::read_vtp((std::filesystem::path(dir) / old.snapshots.back().second).string());
  r.sim = std::make_unique<solver::Simulation>(r.spec.input);
  std::vector<snapshot::FlightRow> flight;
  if (r.sim->has_free_bodies()) {
    const std::filesystem::path file = std::filesystem::path(dir) / snapshot::kFlightFile;
    if (!std::filesystem::exists(file))
      throw IoError("cannot resume " + dir + ": its case has free bodies and " + file.string() +
                    " holds their state, but it is missing (start the run again)");
    for (snapshot::FlightRow& row : snapshot::read_flight(file.string()))
      if (row.step <= last.step) flight.push_back(std::move(row));
  }
  r.sim->restore(last, std::move(flight));
  r.writer =
      std::make_unique<snapshot::RunDirectoryWriter>(dir, make_run_info(r.spec, *r.sim), r.sim->load_names(),
                                                     snapshot::RunDirectoryWriter::ResumeFrom{last.step, last.time});
  return r;
}

/// Applies the `trim` of every body that asks for one (solver/trim.hpp) and prints the pitch
/// found; false (and nothing written) when a trim does not converge.
bool trim_bodies(case_file::CaseFile& spec, bool quiet) {
  const std::vector<solver::BodySpec>& bodies = spec.input.bodies;
  if (std::none_of(bodies.begin(), bodies.end(), [](const solver::BodySpec& b) { return b.trim.enabled; })) return true;
  const solver::TrimOutcome trimmed = solver::trim_case(spec.input);
  std::vector<std::pair<int, Eigen::Vector3d>> attitudes;
  for (const solver::TrimResult& r : trimmed.bodies) {
    attitudes.emplace_back(r.body_index,
                           trimmed.input.bodies[static_cast<std::size_t>(r.body_index)].placement.attitude_deg);
    if (r.converged) {
      if (!quiet)
        std::printf("trim %s: pitch %.4f deg gives CL %.6f (target %.6f) in %d steady solve(s)\n", r.body.c_str(),
                    r.alpha_deg, r.cl, r.target_cl, r.solves);
    } else {
      std::fprintf(stderr, "upanel: trim of body '%s' failed: %s\n", r.body.c_str(), r.message.c_str());
      for (const auto& [a, cl] : r.history) std::fprintf(stderr, "  pitch %.6f deg: CL %.6f\n", a, cl);
    }
  }
  std::fflush(stdout);
  if (!trimmed.converged()) return false;
  spec = case_file::with_attitudes(spec, attitudes);
  return true;
}

/// The option or key that chose the run directory, for messages that refuse it.
std::string output_field(const RunOptions& options, const case_file::CaseFile& spec) {
  if (!options.out_dir.empty()) return "--out";
  if (!spec.output.directory.empty()) return options.case_file + ": output.directory";
  return "output.directory (default " + default_run_directory(spec) + ")";
}

}  // namespace

ExitCode cmd_run(const RunOptions& options) {
  const bool quiet = options.quiet;
  if (!quiet) {
    std::printf("%s\n", version_string().c_str());
    std::fflush(stdout);
  }
  case_file::CaseFile spec;
  std::unique_ptr<solver::Simulation> owned_sim;
  std::unique_ptr<snapshot::RunDirectoryWriter> owned_writer;
  std::string dir = options.out_dir;
  std::optional<snapshot::DirectoryLock> lock;
  if (!options.resume_dir.empty()) {
    dir = options.resume_dir;
    // Resume rewrites the directory's tables, so it needs to be upanel's and held by no one.
    const snapshot::DirectoryOwner owner = snapshot::inspect_directory(dir);
    if (const std::string why =
            snapshot::claim_refusal(dir, owner, snapshot::DirectoryKind::Run, owner.case_name, false);
        !why.empty())
      throw InputError(InputProblem{"", 0, 0, "--resume", why});
    lock.emplace(dir, snapshot::command_line());
    announce_phase("upanel", "reading the run directory " + dir + " to resume it", quiet);
    Resumed r = open_resumed(dir, options.overrides);
    if (r.complete) {
      std::printf("run in %s is already complete; nothing to resume\n", dir.c_str());
      return ExitCode::Ok;
    }
    spec = std::move(r.spec);
    owned_sim = std::move(r.sim);
    owned_writer = std::move(r.writer);
  } else {
    announce_phase("upanel", "reading the case " + options.case_file, quiet);
    spec = case_file::load_case(options.case_file, options.overrides);
    if (dir.empty()) dir = default_run_directory(spec);
    // Where the run will write is checked before any work: a case file may name any directory.
    snapshot::require_claimable(dir, snapshot::DirectoryKind::Run, spec.name, options.force,
                                output_field(options, spec));
    snapshot::require_unlocked(dir);
    if (std::any_of(spec.input.bodies.begin(), spec.input.bodies.end(),
                    [](const solver::BodySpec& b) { return b.trim.enabled; }))
      announce_phase(spec.name, "trimming (steady solves of each trimmed body)", quiet);
    if (!trim_bodies(spec, quiet)) return ExitCode::RunFailed;
    announce_phase(spec.name, "building " + std::to_string(spec.input.bodies.size()) + " bodies (meshes and checks)",
                   quiet);
    owned_sim = std::make_unique<solver::Simulation>(spec.input);
  }
  solver::Simulation& sim = *owned_sim;
  // Bad input is found before anything is written: overlapping bodies, render words.
  solver::require_no_overlap_at_start(sim.input(), sim.body_meshes());
  std::vector<render::RenderView> views;
  if (spec.output.render.enabled) views = case_render_views(spec.output.render, spec.output.render.video);
  for (const std::string& w : sim.warnings()) std::fprintf(stderr, "upanel: warning: %s\n", w.c_str());

  // The cost model times a sample of the kernels; its per-step shape drives the ETA.
  const bool steady_normalisation = normalises_by_steady_solve(spec);
  const solver::RunShape shape = sim.run_shape(spec.output.snapshot_every, steady_normalisation);
  const solver::RunEstimate estimate = solver::estimate_run(shape);
  if (options.resume_dir.empty()) solver::require_within_budget(estimate, options.case_file);
  if (!quiet) {
    const solver::RunEstimate& e = estimate;
    std::printf("case %s: %zu bodies, %d panels%s; estimate: about %s s of solving, %s MB of memory\n",
                spec.name.c_str(), spec.input.bodies.size(), sim.total_panels(),
                options.resume_dir.empty() ? "" : " (resumed)", format_sig(e.setup_seconds + e.step_seconds, 2).c_str(),
                format_sig(e.memory_bytes / 1e6, 3).c_str());
    std::fflush(stdout);
  }
  if (!owned_writer) {
    lock.emplace(snapshot::claim_directory(dir, snapshot::DirectoryKind::Run, spec.name, options.force,
                                           output_field(options, spec), snapshot::command_line()));
    owned_writer = std::make_unique<snapshot::RunDirectoryWriter>(dir, make_run_info(spec, sim), sim.load_names());
  }
  snapshot::RunDirectoryWriter& writer = *owned_writer;
  const std::string where = std::filesystem::absolute(dir).lexically_normal().string();
  on_interrupt_say(
      "\nupanel: interrupted; the run directory keeps every complete step: continue with\n"
      "  upanel run --resume " +
      where + "\n");
  RunDirectoryObserver to_disk(writer, spec);
  std::vector<double> wake_panels;
  for (int k = 0; k <= shape.steps; ++k)
    wake_panels.push_back(static_cast<double>(solver::wake_panels_after(shape, k)));
  ProgressObserver progress(spec.name, spec.input.time.unsteady ? spec.input.time.steps : 0,
                            EtaEstimator(solver::step_seconds(shape), std::move(wake_panels), sim.total_panels(),
                                         shape.trailing_edge_segments));
  std::vector<solver::StepObserver*> observers{&to_disk};
  if (!options.quiet) observers.push_back(&progress);
  snapshot::RunSummary summary;
  try {
    summary = sim.run(observers);
  } catch (const std::bad_alloc&) {
    // The estimate fitted the budget, yet an allocation failed (other processes, the wake's
    // growth): the run ends with a status, and what was written stays readable.
    writer.abandon(snapshot::RunStatus::OutOfMemory,
                   "out of memory during the run (estimated peak " + describe_bytes(estimate.memory_bytes) +
                       ", limit " + describe_bytes(memory_budget_bytes()) +
                       "); every complete step is kept: reduce the panels, or free memory and resume");
    throw RunError("out of memory: " + where +
                   " keeps every complete step (manifest status out_of_memory); reduce the panel count, or free "
                   "memory and continue with `upanel run --resume " +
                   where + "`");
  }
  writer.finish(summary);
  on_interrupt_say("\nupanel: interrupted after the run was solved (" + where +
                   " is complete); what was left of the frames and the report: upanel render " + where +
                   ", upanel report " + where + "\n");

  if (!options.quiet) {
    print_loads(sim, to_disk.last_loads(), summary);
    std::printf("\nstatus: %s, %d step(s), %.2f s", to_string(summary.status).c_str(), summary.steps_completed,
                summary.wall_seconds);
    for (const auto& [phase, s] : summary.phase_seconds) std::printf(", %s %.2f s", phase.c_str(), s);
    std::printf("\n");
  }
  print_coupling(spec.input.time, summary, options.quiet);
  // The solver's matrices are not needed any more: the validation's steady solve, the frames
  // and the report run without them (the steady solve would otherwise hold a second set).
  owned_sim.reset();

  if (summary.status != snapshot::RunStatus::Completed)
    std::fprintf(stderr, "upanel: run ended abnormally: %s\n", summary.message.c_str());
  // Products of the run directory asked for by the case: frames and animation.
  ExitCode product_status = ExitCode::Ok;
  if (spec.output.render.enabled && summary.steps_completed > 0) {
    // One frame makes no video.
    if (summary.steps_completed <= 1 &&
        std::any_of(views.begin(), views.end(), [](const render::RenderView& v) { return v.options.video; })) {
      std::fprintf(stderr,
                   "upanel: note: output.render.video: a %s has one frame, and one frame makes no video: "
                   "writing the frame only\n",
                   spec.input.time.unsteady ? "run of one step" : "steady solve");
      for (render::RenderView& v : views) v.options.video = false;
    }
    announce_phase(spec.name, "rendering " + std::to_string(views.size()) + " view(s)", quiet);
    try {
      render_case_views(dir, views, options.quiet);
    } catch (const upanel::Error& e) {
      report_warning("rendering failed", e, "(the run directory is complete)");
      product_status = e.exit_code();
    }
  }
  if (!spec.validation.empty() && summary.steps_completed > 0) {
    announce_phase(spec.name,
                   "validation: comparing with " + std::to_string(spec.validation.size()) + " reference curve(s)" +
                       (steady_normalisation ? ", after a steady solve" : ""),
                   quiet);
    write_validation(dir, spec, options.quiet);
  }
  if (spec.output.report && summary.steps_completed > 0) {
    announce_phase(spec.name, "writing the report", quiet);
    write_report_for_run(dir, options.quiet);
  }
  std::printf("run directory: %s\n", std::filesystem::absolute(dir).lexically_normal().c_str());
  if (summary.status != snapshot::RunStatus::Completed) return ExitCode::RunFailed;
  return product_status;
}

}  // namespace upanel::app
