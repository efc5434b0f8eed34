// `upanel sweep`: members defined by a sweep file or --set lists, run here or on Slurm.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/arguments.hpp"
#include "app/sweep_commands.hpp"
#include "app/validation.hpp"
#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/limits.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/case_file/sweep_file.hpp"
#include "solver/run_estimate.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/ownership.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "sweep/engines.hpp"
#include "sweep/members.hpp"
#include "sweep/plan.hpp"
#include "sweep/process.hpp"

namespace upanel::app {

namespace fs = std::filesystem;

namespace {

std::string absolute(const std::string& p) {
  std::error_code ec;
  std::string a = fs::absolute(p, ec).lexically_normal().string();
  while (a.size() > 1 && a.back() == '/') a.pop_back();
  return a;
}

/// The command line's engine settings over those of a sweep file or a plan being resumed.
void apply_engine_options(const SweepCliOptions& o, std::string& engine, int& jobs, case_file::SlurmOptions& slurm) {
  if (!o.engine.empty()) engine = o.engine;
  if (o.jobs >= 0) jobs = o.jobs;
  if (!o.partition.empty()) slurm.partition = o.partition;
  if (!o.time_limit.empty()) slurm.time = o.time_limit;
  if (o.cpus_per_task > 0) slurm.cpus_per_task = o.cpus_per_task;
  if (!o.memory.empty()) slurm.memory = o.memory;
  for (const std::string& opt : o.sbatch_options) slurm.options.push_back(opt);
}

/// The sweep as the file and the command line define it (the command line wins).
case_file::SweepFile definition(const SweepCliOptions& o) {
  case_file::SweepFile s;
  if (case_file::is_sweep_file(o.file)) {
    s = case_file::read_sweep_file(o.file);
  } else {
    s.case_file = absolute(o.file);
  }
  // A --set of a key the sweep file sweeps replaces its values (swept) or pins it (one value).
  for (const std::string& text : o.overrides) {
    bool range = false;
    case_file::SweepAxis axis = case_file::sweep_axis_from_override(text, &range);
    const bool swept = range || axis.values.size() > 1;
    const auto same =
        std::find_if(s.axes.begin(), s.axes.end(), [&](const case_file::SweepAxis& a) { return a.path == axis.path; });
    if (same != s.axes.end() && !same->group.empty())
      throw InputError(InputProblem{"--set", 0, 0, text,
                                    "'" + axis.path + "' is swept in group '" + same->group + "' of " + s.source +
                                        ", whose keys change together; change the group in the sweep file"});
    if (swept && same != s.axes.end())
      same->values = std::move(axis.values);
    else if (swept)
      s.axes.push_back(std::move(axis));
    else {
      if (same != s.axes.end()) s.axes.erase(same);
      s.fixed.push_back(text);
    }
  }
  if (o.zip) s.combine = case_file::SweepCombine::Zip;
  if (s.axes.empty())
    throw InputError(InputProblem{
        s.source.empty() ? "--set" : s.source, 0, 0, s.source.empty() ? "--set" : "sweep.parameters",
        "a sweep needs a swept key: --set PATH=v1,v2,... (at least 2 values) or PATH={from: 0, to: 8, count: 5}, "
        "or a sweep file (docs/sweeps.md)"});
  if (!o.out_dir.empty()) s.out_dir = o.out_dir;
  apply_engine_options(o, s.engine, s.jobs, s.slurm);
  return s;
}

/// What one member will cost, as `upanel check` estimates it.
struct Cost {
  int panels = 0;
  double seconds = 0.0, bytes = 0.0;
};

Cost estimate(const case_file::CaseFile& spec) {
  const solver::Simulation sim(spec.input);
  const solver::RunShape shape = sim.run_shape(spec.output.snapshot_every, normalises_by_steady_solve(spec));
  const solver::RunEstimate e = solver::estimate_run(shape);
  return Cost{sim.total_panels(), e.setup_seconds + e.step_seconds, e.memory_bytes};
}

/// Removes what an earlier sweep in `dir` wrote (its members' run files, cases, logs, tables,
/// scripts); files others put there stay.
void remove_earlier_sweep(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(fs::path(dir) / sweep::kPlanFile, ec)) {
    const sweep::Plan old = sweep::read_plan(dir);
    for (const sweep::Member& m : old.members) {
      const std::string run = old.run_dir(m);
      const snapshot::DirectoryOwner owner = snapshot::inspect_directory(run);
      if (owner.state == snapshot::DirectoryOwner::State::Owned && owner.kind == snapshot::DirectoryKind::Run) {
        snapshot::require_unlocked(run);
        snapshot::remove_earlier_run(run);
        fs::remove(fs::path(run) / snapshot::kMarkerFile, ec);
        fs::remove(fs::path(run) / snapshot::kLockFile, ec);
        fs::remove(run, ec);  // only when empty: files the user added keep it
      }
      fs::remove(old.case_path(m), ec);
      fs::remove(old.log_path(m), ec);
    }
  }
  for (const char* f : {sweep::kPlanFile, sweep::kTableFile, sweep::kComparisonFile, sweep::kStatesFile, "report.log"})
    fs::remove(fs::path(dir) / f, ec);
  for (const char* f : {"array.sbatch", "gather.sbatch", "jobs.json"}) fs::remove(fs::path(dir) / "slurm" / f, ec);
  if (fs::is_directory(fs::path(dir) / "slurm", ec))
    for (const fs::directory_entry& e : fs::directory_iterator(fs::path(dir) / "slurm", ec)) {
      const std::string n = e.path().filename().string();
      if ((n.rfind("task_", 0) == 0 || n.rfind("gather_", 0) == 0) && e.path().extension() == ".out")
        fs::remove(e.path(), ec);
    }
  fs::remove(fs::path(dir) / "slurm", ec);
}

/// sweep.csv, the comparison report and the summary printed; the exit code by the members.
ExitCode finish(const sweep::Plan& plan, const std::map<std::string, sweep::EngineState>& states, bool no_report,
                bool quiet) {
  const std::vector<sweep::MemberStatus> statuses = sweep::write_table(plan, states);
  const int completed =
      static_cast<int>(std::count_if(statuses.begin(), statuses.end(), [](const sweep::MemberStatus& st) {
        return st.state == sweep::MemberStatus::State::Completed;
      }));
  const std::string html = (fs::path(plan.directory) / sweep::kComparisonFile).string();
  if (!no_report && completed > 0) {
    std::vector<std::string> args{sweep::self_executable(), "report"};
    // Every member with a run directory, so the report shows the failed and cancelled ones
    // with their status beside the completed ones.
    for (std::size_t k = 0; k < plan.members.size(); ++k)
      if (statuses[k].has_run) args.push_back(plan.run_dir(plan.members[k]));
    args.insert(args.end(), {"--out", html, "--sweep-table", (fs::path(plan.directory) / sweep::kTableFile).string()});
    const std::string log = (fs::path(plan.directory) / "report.log").string();
    std::error_code ec;
    fs::remove(log, ec);
    const int status = sweep::wait_for(sweep::spawn(args, log, {}, true));
    if (sweep::describe_exit(status) != "completed")
      std::fprintf(stderr, "upanel: warning: the comparison report (upanel report) failed (%s); see %s\n",
                   sweep::describe_exit(status).c_str(), log.c_str());
    else if (!quiet)
      std::printf("comparison report: %s\n", html.c_str());
  }
  // The summary: state, wall time and the lift of every body at the end, from sweep.csv.
  const CsvTable t = read_csv((fs::path(plan.directory) / sweep::kTableFile).string());
  std::vector<int> shown{t.column("member"), t.column("state"), t.column("wall_s")};
  for (std::size_t c = 0; c < t.header.size() && shown.size() < 8; ++c) {
    const std::string& h = t.header[c];
    if (h.size() > 7 && h.compare(h.size() - 7, 7, ".CL_end") == 0 && std::count(h.begin(), h.end(), '.') == 1)
      shown.push_back(static_cast<int>(c));
  }
  auto cell = [&](const CsvRow& r, std::size_t c) {
    std::string v = r.cells[c];
    double x = 0.0;
    if (c >= 3 && t.header[c] != "wall_s" && parse_number(v, x)) v = format_fixed(x, 5);
    return v;
  };
  std::vector<std::size_t> width(shown.size());
  for (std::size_t i = 0; i < shown.size(); ++i) {
    width[i] = t.header[static_cast<std::size_t>(shown[i])].size();
    for (const CsvRow& r : t.rows) width[i] = std::max(width[i], cell(r, static_cast<std::size_t>(shown[i])).size());
  }
  std::printf("\nsweep summary (%d of %zu completed; every load in sweep.csv)\n", completed, plan.members.size());
  auto print_row = [&](auto text) {
    for (std::size_t i = 0; i < shown.size(); ++i)
      std::printf("  %-*s", i + 1 < shown.size() ? static_cast<int>(width[i]) : 0,
                  text(static_cast<std::size_t>(shown[i])).c_str());
    std::printf("\n");
  };
  print_row([&](std::size_t c) { return t.header[c]; });
  for (const CsvRow& r : t.rows) {
    print_row([&](std::size_t c) { return cell(r, c); });
    const std::string& error = r.cells[static_cast<std::size_t>(t.column("error"))];
    if (!error.empty()) std::printf("      %s\n", error.c_str());
  }
  std::printf("sweep directory: %s (sweep.csv, one run directory and log per member)\n", plan.directory.c_str());
  std::fflush(stdout);
  return completed == static_cast<int>(plan.members.size()) ? ExitCode::Ok : ExitCode::RunFailed;
}

std::vector<int> all_members(const sweep::Plan& plan) {
  std::vector<int> v;
  for (const sweep::Member& m : plan.members) v.push_back(m.index);
  return v;
}

/// Runs or submits the members `which`. `lock` holds the sweep directory: for Slurm it is let
/// go once the jobs are submitted, since the gather job takes it.
ExitCode launch(sweep::Plan& plan, const std::vector<int>& which, const SweepCliOptions& o,
                std::optional<snapshot::DirectoryLock>& lock) {
  std::map<std::string, sweep::EngineState> states = sweep::read_states(plan.directory);
  for (int k : which) states.erase(plan.members[static_cast<std::size_t>(k)].name);
  if (plan.engine == "local") {
    for (auto& [name, s] : sweep::run_local(plan, which, plan.jobs, o.quiet)) states[name] = s;
    sweep::write_states(plan.directory, states);
    return finish(plan, states, o.no_report, o.quiet);
  }
  sweep::write_states(plan.directory, states);
  const sweep::SlurmJobs jobs = sweep::submit_slurm(plan, which, sweep::self_executable());
  lock.reset();
  std::printf("submitted %s: job array %s (%zu member(s)) and gather job %s (after the array)\n",
              plan.case_name.c_str(), jobs.array.c_str(), which.size(), jobs.gather.c_str());
  std::printf("  follow with `squeue -j %s,%s`; sweep.csv and comparison.html appear in %s when the gather job ends\n",
              jobs.array.c_str(), jobs.gather.c_str(), plan.directory.c_str());
  std::fflush(stdout);
  if (!o.wait) return ExitCode::Ok;
  if (!sweep::wait_slurm(plan, jobs, o.quiet)) throw IoError("cannot run squeue to follow the sweep's jobs");
  std::error_code ec;
  if (!fs::exists(fs::path(plan.directory) / sweep::kTableFile, ec))
    throw RunError("the gather job " + jobs.gather + " ended without writing sweep.csv; see " + plan.directory +
                   "/slurm/gather_" + jobs.gather + ".out");
  const CsvTable t = read_csv((fs::path(plan.directory) / sweep::kTableFile).string());
  std::size_t completed = 0;
  for (const CsvRow& r : t.rows) completed += r.cells[static_cast<std::size_t>(t.column("state"))] == "completed";
  std::printf("sweep %s: %zu of %zu members completed; sweep.csv and comparison.html in %s\n", plan.case_name.c_str(),
              completed, t.rows.size(), plan.directory.c_str());
  return completed == t.rows.size() ? ExitCode::Ok : ExitCode::RunFailed;
}

ExitCode resume(const SweepCliOptions& o) {
  const snapshot::DirectoryOwner owner = snapshot::inspect_directory(o.resume);
  if (owner.state != snapshot::DirectoryOwner::State::Owned || owner.kind != snapshot::DirectoryKind::Sweep)
    throw InputError(InputProblem{"--resume", 0, 0, o.resume,
                                  "expected a sweep directory that `upanel sweep` wrote (it holds sweep.json)"});
  std::optional<snapshot::DirectoryLock> lock;
  lock.emplace(o.resume, snapshot::command_line());
  sweep::Plan plan = sweep::read_plan(o.resume);
  apply_engine_options(o, plan.engine, plan.jobs, plan.slurm);
  std::vector<int> which;
  std::string list;
  for (const sweep::Member& m : plan.members) {
    const sweep::MemberStatus st = sweep::inspect_member(plan, m);
    if (!sweep::needs_run(st)) continue;
    which.push_back(m.index);
    list += "\n  " + m.name + " (" + st.word + (st.resumable ? ", continues from its last snapshot" : "") + ")";
  }
  if (which.empty()) {
    std::printf("every member of the sweep in %s has completed (or is running); nothing to resume\n",
                plan.directory.c_str());
    return finish(plan, sweep::read_states(plan.directory), o.no_report, o.quiet);
  }
  std::printf("resuming the sweep in %s: %zu of %zu member(s) to run:%s\n", plan.directory.c_str(), which.size(),
              plan.members.size(), list.c_str());
  std::fflush(stdout);
  if (o.dry_run) {
    if (plan.engine == "slurm")
      std::printf("\n%s", sweep::slurm_array_script(plan, which, sweep::self_executable()).c_str());
    return ExitCode::Ok;
  }
  sweep::write_plan(plan);
  return launch(plan, which, o, lock);
}

ExitCode gather(const SweepCliOptions& o) {
  const snapshot::DirectoryLock lock(o.gather, snapshot::command_line());
  const sweep::Plan plan = sweep::read_plan(o.gather);
  std::map<std::string, sweep::EngineState> states = sweep::read_states(plan.directory);
  if (!o.slurm_job.empty())
    for (const auto& [k, word] : sweep::slurm_task_states(o.slurm_job))
      if (k >= 0 && k < static_cast<int>(plan.members.size()))
        states[plan.members[static_cast<std::size_t>(k)].name] =
            sweep::EngineState{"slurm", word, o.slurm_job + "_" + std::to_string(k)};
  sweep::write_states(plan.directory, states);
  return finish(plan, states, o.no_report, o.quiet);
}

}  // namespace

ExitCode cmd_sweep(const SweepCliOptions& o) {
  if (o.run_member >= 0) {
    const sweep::Plan plan = sweep::read_plan(o.member_dir);
    return static_cast<ExitCode>(sweep::run_member(plan, o.run_member, sweep::self_executable()));
  }
  if (!o.gather.empty()) return gather(o);
  if (!o.resume.empty()) return resume(o);
  if (o.file.empty())
    throw InputError(InputProblem{"", 0, 0, "sweep",
                                  "expected a case file with --set PATH=v1,v2,..., a sweep file, or --resume "
                                  "SWEEP_DIR; see `upanel sweep --help`"});

  const case_file::SweepFile def = definition(o);
  sweep::Plan plan;
  plan.source = def.source;
  plan.case_file = def.case_file;
  plan.combine = def.combine;
  plan.fixed = def.fixed;
  plan.engine = def.engine;
  plan.jobs = def.jobs;
  plan.slurm = def.slurm;
  for (const case_file::SweepAxis& a : def.axes) plan.keys.push_back(a.path);
  plan.members = sweep::make_members(def.axes, def.combine);

  // Every member's case is read before anything runs, so a bad value writes nothing.
  std::vector<case_file::CaseFile> specs;
  for (sweep::Member& m : plan.members) {
    try {
      specs.push_back(case_file::load_case(plan.case_file, plan.overrides(m)));
    } catch (const InputError&) {
      std::fprintf(stderr, "upanel: in sweep member %s:\n", m.name.c_str());
      throw;
    }
    const case_file::CaseFile& spec = specs.back();
    if (plan.case_name.empty()) plan.case_name = spec.name;
    m.steps = spec.input.time.unsteady ? spec.input.time.steps : 0;
  }
  const std::string out = def.out_dir.empty() ? "runs/" + plan.case_name + "_sweep" : def.out_dir;
  plan.directory = absolute(out);
  const std::string field = !o.out_dir.empty()     ? "--out"
                            : !def.out_dir.empty() ? "sweep.output"
                                                   : "sweep directory (default " + out + ")";
  const snapshot::DirectoryOwner owner = snapshot::inspect_directory(plan.directory);
  const bool earlier = owner.state == snapshot::DirectoryOwner::State::Owned &&
                       owner.kind == snapshot::DirectoryKind::Sweep &&
                       fs::exists(fs::path(plan.directory) / sweep::kPlanFile);
  if (earlier && !o.force)
    throw InputError(
        InputProblem{field == "sweep.output" ? def.source : "", 0, 0, field,
                     "'" + out + "' holds an earlier sweep of case '" + owner.case_name +
                         "': continue it with `upanel sweep --resume " + out +
                         "` (runs only the members that are missing or failed), or pass --force to replace it"});
  if (!o.dry_run)
    snapshot::require_claimable(plan.directory, snapshot::DirectoryKind::Sweep, plan.case_name, o.force, field);
  // Slurm's commands are needed before anything is written: a sweep directory with a plan and
  // no jobs would have to be resumed by hand.
  if (!o.dry_run && plan.engine == "slurm" && !sweep::run_capture({"sbatch", "--version"}).ok())
    throw IoError(
        "--engine slurm: sbatch cannot be run (not found on PATH, or it fails): submit from a Slurm login "
        "node, or run the members here with --engine local");

  if (!o.quiet || o.dry_run) {
    // "a (4) x crossing_deg (2: velocity, attitude_deg zipped)"; zip: "a (3) zipped with b (3)".
    std::string shape;
    for (std::size_t a = 0; a < def.axes.size(); ++a) {
      const case_file::SweepAxis& axis = def.axes[a];
      if (def.combine == case_file::SweepCombine::Zip) {
        shape += (a ? " zipped with " : "") + axis.path + " (" + std::to_string(axis.values.size()) + ")";
      } else if (axis.group.empty()) {
        shape += (shape.empty() ? "" : " x ") + axis.path + " (" + std::to_string(axis.values.size()) + ")";
      } else if (a == 0 || def.axes[a - 1].group != axis.group) {
        std::string keys;
        for (std::size_t b = a; b < def.axes.size() && def.axes[b].group == axis.group; ++b)
          keys += (b > a ? ", " : "") + def.axes[b].path;
        shape += (shape.empty() ? "" : " x ") + axis.group + " (" + std::to_string(axis.values.size()) + ": " + keys +
                 " together)";
      }
    }
    std::printf("sweep of %s: %zu members, %s, engine %s, into %s%s\n", plan.case_name.c_str(), plan.members.size(),
                shape.c_str(), plan.engine.c_str(), out.c_str(),
                earlier                                                  ? " (replacing the earlier sweep)"
                : owner.state == snapshot::DirectoryOwner::State::Absent ? " (a new directory)"
                                                                         : "");
  }
  if (o.dry_run) {
    std::printf("  %-32s %8s %7s %12s %10s\n", "member", "panels", "steps", "time (est.)", "memory");
    double total = 0.0, peak = 0.0;
    for (std::size_t k = 0; k < plan.members.size(); ++k) {
      const Cost c = estimate(specs[k]);
      total += c.seconds;
      peak = std::max(peak, c.bytes);
      std::printf("  %-32s %8d %7d %12s %10s\n", plan.members[k].name.c_str(), c.panels, plan.members[k].steps,
                  describe_duration(c.seconds).c_str(), describe_bytes(c.bytes).c_str());
    }
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    std::printf(
        "  total: about %s of solving one after another (the estimate of `upanel check`, this machine);\n"
        "         the largest member needs about %s\n",
        describe_duration(total).c_str(), describe_bytes(peak).c_str());
    if (plan.engine == "local") {
      const int jobs = std::clamp(plan.jobs > 0 ? plan.jobs : cores, 1, static_cast<int>(plan.members.size()));
      std::printf("  local engine: %d member(s) at a time, %d thread(s) each: about %s\n", jobs,
                  std::max(1, cores / jobs), describe_duration(total / jobs).c_str());
    } else {
      const std::string upanel = sweep::self_executable();
      std::printf("\n# %s/slurm/array.sbatch\n%s", plan.directory.c_str(),
                  sweep::slurm_array_script(plan, all_members(plan), upanel).c_str());
      std::printf("\n# %s/slurm/gather.sbatch (submitted with --dependency=afterany:ARRAY_JOB_ID)\n%s",
                  plan.directory.c_str(), sweep::slurm_gather_script(plan, upanel, "ARRAY_JOB_ID").c_str());
    }
    std::printf("dry run: nothing written, nothing run\n");
    return ExitCode::Ok;
  }

  std::optional<snapshot::DirectoryLock> lock;
  lock.emplace(snapshot::claim_directory(plan.directory, snapshot::DirectoryKind::Sweep, plan.case_name, o.force, field,
                                         snapshot::command_line()));
  if (earlier) remove_earlier_sweep(plan.directory);
  for (std::size_t k = 0; k < plan.members.size(); ++k)
    snapshot::write_file_atomic(plan.case_path(plan.members[k]), specs[k].resolved_yaml);
  sweep::write_plan(plan);
  return launch(plan, all_members(plan), o, lock);
}

void register_sweep_commands(CLI::App& cli, SweepCliOptions& options, CLI::App** cmd) {
  CLI::App* s = cli.add_subcommand(
      "sweep", "Run a family of cases (values of case keys, as a grid or zipped) here or on Slurm, and compare them");
  s->add_option("file", options.file, "Case file with --set PATH=v1,v2,..., or a sweep file (docs/sweeps.md)")
      ->check(case_file_argument());
  s->add_option("--set", options.overrides,
                "PATH=v1,v2,... or PATH={from: 0, to: 8, count: 5} sweeps a key (repeatable: a grid of all keys, or "
                "--zip); PATH=VALUE applies to every member")
      ->type_name("PATH=VALUES");
  s->add_flag("--zip", options.zip, "Zip the swept keys (member k takes the k-th value of each) instead of the grid");
  s->add_option("--out,-o", options.out_dir, "Sweep directory (default runs/<case>_sweep)");
  s->add_option("--engine", options.engine, "Where members run: local (this machine) or slurm (a job array)")
      ->check(CLI::IsMember({"local", "slurm"}));
  s->add_option("--jobs,-j", options.jobs, "Local engine: members run at once (default: the core count)")
      ->check(CLI::NonNegativeNumber);
  s->add_flag("--dry-run", options.dry_run,
              "List the members and their estimated cost (and the Slurm scripts); write and run nothing");
  s->add_flag("--force", options.force, "Replace an earlier sweep in the sweep directory");
  s->add_option("--resume", options.resume, "Run only the members of SWEEP_DIR that are missing or failed")
      ->type_name("SWEEP_DIR")
      ->check(directory_argument());
  s->add_flag("--wait", options.wait, "Slurm: wait until the sweep has ended, showing its progress");
  s->add_option("--partition", options.partition, "Slurm partition");
  s->add_option("--time", options.time_limit, "Slurm time limit per member (sbatch --time, e.g. 00:30:00)");
  s->add_option("--cpus-per-task", options.cpus_per_task, "Slurm CPUs (and OpenMP threads) per member")
      ->check(CLI::PositiveNumber);
  s->add_option("--mem", options.memory, "Slurm memory per member (sbatch --mem, e.g. 4G)");
  s->add_option("--sbatch-option", options.sbatch_options, "A further sbatch option for every job (repeatable)")
      ->type_name("OPTION");
  s->add_flag("--no-report", options.no_report, "Do not write the comparison report");
  s->add_flag("--quiet,-q", options.quiet, "Print only the summary");
  // The steps the Slurm scripts run; not for people.
  s->add_option("--run-member", options.run_member, "")->group("");
  s->add_option("--member-of", options.member_dir, "")->group("");
  s->add_option("--gather", options.gather, "")->group("");
  s->add_option("--slurm-job", options.slurm_job, "")->group("");
  *cmd = s;
}

}  // namespace upanel::app
