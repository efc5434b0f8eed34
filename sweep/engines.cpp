// Local and Slurm engines, and the one way a member runs.
#include "sweep/engines.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/errors.hpp"
#include "common/text.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "sweep/process.hpp"

namespace upanel::sweep {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

/// A word in single quotes for a shell script ('it'\''s').
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string minutes_seconds(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

/// Rows of a running member's loads.csv (its completed steps): a line count, done for the
/// status line only (every status_every seconds), never per step.
int rows_written(const std::string& run_dir) {
  std::ifstream in(fs::path(run_dir) / snapshot::kLoadsFile);
  if (!in) return 0;
  int lines = 0;
  std::string line;
  while (std::getline(in, line)) ++lines;
  return std::max(0, lines - 1);
}

/// The sbatch lines every job of the sweep shares: partition, time, memory and the user's own.
std::string common_directives(const Plan& plan) {
  std::string s;
  if (!plan.slurm.partition.empty()) s += "#SBATCH --partition=" + plan.slurm.partition + "\n";
  if (!plan.slurm.time.empty()) s += "#SBATCH --time=" + plan.slurm.time + "\n";
  if (!plan.slurm.memory.empty()) s += "#SBATCH --mem=" + plan.slurm.memory + "\n";
  for (const std::string& o : plan.slurm.options) s += "#SBATCH " + o + "\n";
  return s;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "CANCELLED by 0" -> "cancelled"; "OUT_OF_MEMORY" -> "out_of_memory".
std::string state_word(const std::string& slurm_state) {
  const std::string first = slurm_state.substr(0, slurm_state.find(' '));
  return lower(first.substr(0, first.find('+')));
}

/// Task indices of an ArrayTaskId field: "3", "2-5", "0,2-3", "1-7%2".
std::vector<int> task_ids(std::string field) {
  std::vector<int> out;
  field = field.substr(0, field.find('%'));
  std::stringstream ss(field);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const std::size_t dash = part.find('-');
    try {
      const int a = std::stoi(part.substr(0, dash));
      const int b = dash == std::string::npos ? a : std::stoi(part.substr(dash + 1));
      for (int k = a; k <= b && out.size() < 100000; ++k) out.push_back(k);
    } catch (const std::exception&) {
    }
  }
  return out;
}

}  // namespace

int run_member(const Plan& plan, int k, const std::string& upanel) {
  if (k < 0 || k >= static_cast<int>(plan.members.size()))
    throw InputError(InputProblem{"--run-member", 0, 0, std::to_string(k),
                                  "expected a member index from 0 to " + std::to_string(plan.members.size() - 1)});
  const Member& m = plan.members[static_cast<std::size_t>(k)];
  const MemberStatus st = inspect_member(plan, m);
  const char* job = std::getenv("SLURM_JOB_ID");
  std::string header = "== upanel sweep: member " + std::to_string(k) + " (" + m.name + "), " + utc_now();
  if (job) header += ", Slurm job " + std::string(job);
  std::vector<std::string> args;
  if (st.state == MemberStatus::State::Completed) {
    header += ": already complete, nothing to run";
  } else if (st.state == MemberStatus::State::Running) {
    header += ": its run directory is locked by a run in progress; not started again";
  } else if (st.state == MemberStatus::State::Interrupted && st.resumable) {
    header += ": resuming from its last snapshot";
    args = {upanel, "run", "--resume", plan.run_dir(m)};
  } else {
    header += st.state == MemberStatus::State::NotRun ? ": starting" : ": starting again (was " + st.word + ")";
    args = {upanel, "run", plan.case_path(m), "--out", plan.run_dir(m)};
  }
  const int fd = open(plan.log_path(m).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot open the member's log " + plan.log_path(m) + ": " + std::strerror(errno));
  header += "\n";
  if (write(fd, header.data(), header.size()) < 0) {
    // The log is where the member reports; without it the member still runs.
  }
  if (args.empty()) {
    close(fd);
    return st.state == MemberStatus::State::Completed ? 0 : static_cast<int>(ExitCode::RunFailed);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  dup2(fd, STDOUT_FILENO);
  dup2(fd, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  std::fprintf(stderr, "upanel sweep: cannot run %s: %s\n", argv[0], std::strerror(errno));
  return static_cast<int>(ExitCode::Internal);
}

std::map<std::string, EngineState> run_local(const Plan& plan, const std::vector<int>& which, int jobs_asked,
                                             bool quiet, double status_every) {
  const std::string upanel = self_executable();
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int jobs = std::clamp(jobs_asked > 0 ? jobs_asked : cores, 1, std::max(1, static_cast<int>(which.size())));
  const int threads = std::max(1, cores / jobs);
  if (!quiet) {
    std::printf("sweep of %s: %zu member(s) to run, %d at a time, %d OpenMP thread(s) each, in %s\n",
                plan.case_name.c_str(), which.size(), jobs, threads, plan.directory.c_str());
    std::fflush(stdout);
  }
  struct Running {
    int k;
    Clock::time_point started;
  };
  std::map<pid_t, Running> running;
  std::map<std::string, EngineState> seen;
  std::size_t next = 0, done = 0, failed = 0;
  const Clock::time_point t0 = Clock::now();
  Clock::time_point last_status = t0;
  // Work is counted in steps (a steady member is one): the ETA comes from what is done.
  auto weight = [&](int k) { return std::max(1, plan.members[static_cast<std::size_t>(k)].steps); };
  double total = 0.0, finished_work = 0.0;
  for (int k : which) total += weight(k);
  auto print_status = [&]() {
    double work = finished_work;
    for (const auto& [pid, r] : running)
      work += std::min<double>(weight(r.k), rows_written(plan.run_dir(plan.members[static_cast<std::size_t>(r.k)])));
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    std::string eta = "ETA unknown";
    if (work > 0.0) eta = "ETA " + minutes_seconds(elapsed * (total - work) / work);
    std::printf("  [sweep] %zu/%zu done (%zu failed), %zu running, %.0f %% of the steps, elapsed %s, %s\n", done,
                which.size(), failed, running.size(), 100.0 * work / total, minutes_seconds(elapsed).c_str(),
                eta.c_str());
    std::fflush(stdout);
  };
  while (done < which.size()) {
    while (running.size() < static_cast<std::size_t>(jobs) && next < which.size()) {
      const int k = which[next++];
      const Member& m = plan.members[static_cast<std::size_t>(k)];
      const pid_t pid = spawn({upanel, "sweep", "--run-member", std::to_string(k), "--member-of", plan.directory},
                              plan.log_path(m), {{"OMP_NUM_THREADS", std::to_string(threads)}});
      running[pid] = Running{k, Clock::now()};
      if (!quiet) std::printf("  started %s\n", m.name.c_str());
      std::fflush(stdout);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (!quiet && std::chrono::duration<double>(Clock::now() - last_status).count() >= status_every) {
        print_status();
        last_status = Clock::now();
      }
      continue;
    }
    if (pid < 0) throw IoError(std::string("waiting for sweep members failed: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Member& m = plan.members[static_cast<std::size_t>(it->second.k)];
    const double seconds = std::chrono::duration<double>(Clock::now() - it->second.started).count();
    running.erase(it);
    ++done;
    finished_work += weight(m.index);
    const MemberStatus st = inspect_member(plan, m);
    EngineState e{"local",
                  WIFSIGNALED(status) ? describe_exit(status)
                                      : (st.state == MemberStatus::State::Completed ? "completed" : "failed"),
                  ""};
    const std::string state = reported_state(st, &e);
    if (state != "completed") ++failed;
    seen[m.name] = e;
    if (!quiet) {
      std::printf("  %s: %s, %.1f s%s\n", m.name.c_str(), state.c_str(), seconds,
                  st.error.empty() ? "" : ("\n      " + st.error).c_str());
      print_status();
      last_status = Clock::now();
    }
  }
  return seen;
}

std::string slurm_array_script(const Plan& plan, const std::vector<int>& which, const std::string& upanel) {
  std::string list;
  for (std::size_t i = 0; i < which.size(); ++i) list += (i ? "," : "") + std::to_string(which[i]);
  const std::string dir = plan.directory;
  std::string s = "#!/bin/bash\n";
  s += "# upanel sweep of " + plan.case_name + ": one array task per member (written by upanel sweep).\n";
  s += "#SBATCH --job-name=upanel-" + plan.case_name + "\n";
  s += "#SBATCH --array=" + list + "\n";
  s += "#SBATCH --output=" + dir + "/slurm/task_%A_%a.out\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(std::max(1, plan.slurm.cpus_per_task)) + "\n";
  s += common_directives(plan);
  // A preempted task is requeued and continues from its member's last snapshot.
  s += "#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  s += "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n";
  s += "exec " + shell_quote(upanel) + " sweep --run-member \"$SLURM_ARRAY_TASK_ID\" --member-of " + shell_quote(dir) +
       "\n";
  return s;
}

std::string slurm_gather_script(const Plan& plan, const std::string& upanel, const std::string& array_job) {
  const std::string dir = plan.directory;
  std::string s = "#!/bin/bash\n";
  s += "# upanel sweep of " + plan.case_name + ": gathers sweep.csv and the comparison report once every task\n";
  s += "# of the array has ended (submitted with --dependency=afterany:" + array_job + ").\n";
  s += "#SBATCH --job-name=upanel-" + plan.case_name + "-gather\n";
  s += "#SBATCH --output=" + dir + "/slurm/gather_%j.out\n";
  s += "#SBATCH --cpus-per-task=1\n";
  s += common_directives(plan);
  s += "exec " + shell_quote(upanel) + " sweep --gather " + shell_quote(dir) + " --slurm-job " + array_job + "\n";
  return s;
}

SlurmJobs submit_slurm(const Plan& plan, const std::vector<int>& which, const std::string& upanel) {
  const fs::path dir = fs::path(plan.directory) / "slurm";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir.string() + ": " + ec.message());
  auto sbatch = [&](const std::vector<std::string>& args, const std::string& what) {
    const Captured c = run_capture(args);
    if (!c.started)
      throw IoError("cannot run sbatch to submit the " + what +
                    ": not found on PATH (is this a Slurm login node? the local engine is --engine local)");
    std::string id = c.out.substr(0, c.out.find_first_of(";\n"));
    if (!c.ok() || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw IoError("sbatch refused the " + what + " (" + describe_exit(c.status) +
                    "): " + (c.err.empty() ? c.out : c.err));
    return id;
  };
  snapshot::write_file_atomic((dir / "array.sbatch").string(), slurm_array_script(plan, which, upanel));
  SlurmJobs jobs;
  jobs.array = sbatch({"sbatch", "--parsable", (dir / "array.sbatch").string()}, "job array");
  snapshot::write_file_atomic((dir / "gather.sbatch").string(), slurm_gather_script(plan, upanel, jobs.array));
  jobs.gather = sbatch({"sbatch", "--parsable", "--dependency=afterany:" + jobs.array, "--kill-on-invalid-dep=no",
                        (dir / "gather.sbatch").string()},
                       "gather job");
  nlohmann::json j = nlohmann::json::array();
  const std::string path = (dir / "jobs.json").string();
  if (fs::exists(path, ec)) {
    try {
      j = nlohmann::json::parse(std::ifstream(path));
    } catch (const nlohmann::json::exception&) {
      j = nlohmann::json::array();
    }
  }
  j.push_back({{"array", jobs.array}, {"gather", jobs.gather}, {"members", which}, {"submitted", utc_now()}});
  snapshot::write_file_atomic(path, j.dump(2) + "\n");
  return jobs;
}

std::map<int, std::string> slurm_task_states(const std::string& array_job) {
  std::map<int, std::string> out;
  const Captured acct = run_capture({"sacct", "-n", "-P", "-X", "-j", array_job, "-o", "JobID,State"});
  if (acct.ok() && !acct.out.empty()) {
    std::stringstream ss(acct.out);
    std::string line;
    while (std::getline(ss, line)) {
      const std::size_t bar = line.find('|'), under = line.find('_');
      if (bar == std::string::npos || under == std::string::npos || under > bar) continue;
      std::string ids = line.substr(under + 1, bar - under - 1);
      if (!ids.empty() && ids.front() == '[') ids = ids.substr(1, ids.size() - 2);
      for (int k : task_ids(ids)) out[k] = state_word(line.substr(bar + 1));
    }
    if (!out.empty()) return out;
  }
  const Captured sc = run_capture({"scontrol", "-o", "show", "job", array_job});
  if (!sc.ok()) return out;
  std::stringstream ss(sc.out);
  std::string line;
  while (std::getline(ss, line)) {
    auto field = [&](const std::string& key) {
      const std::size_t at = line.find(" " + key + "=");
      if (at == std::string::npos) return std::string();
      const std::size_t from = at + key.size() + 2;
      return line.substr(from, line.find(' ', from) - from);
    };
    const std::string ids = field("ArrayTaskId"), state = field("JobState");
    if (ids.empty() || state.empty()) continue;
    for (int k : task_ids(ids)) out[k] = state_word(state);
  }
  return out;
}

bool wait_slurm(const Plan& plan, const SlurmJobs& jobs, bool quiet) {
  std::string last;
  while (true) {
    const Captured q = run_capture({"squeue", "-h", "-j", jobs.array + "," + jobs.gather, "-o", "%i %T"});
    if (!q.started) return false;
    std::map<std::string, int> counts;
    bool gather_queued = false;
    std::stringstream ss(q.out);
    std::string line;
    while (std::getline(ss, line)) {
      const std::size_t sp = line.find(' ');
      if (sp == std::string::npos) continue;
      const std::string id = line.substr(0, sp), state = lower(line.substr(sp + 1));
      if (id == jobs.gather) {
        gather_queued = true;
        continue;
      }
      const std::size_t under = id.find('_');
      std::string ids = under == std::string::npos ? "" : id.substr(under + 1);
      if (!ids.empty() && ids.front() == '[') ids = ids.substr(1, ids.size() - 2);
      counts[state] += std::max<int>(1, static_cast<int>(task_ids(ids).size()));
    }
    // squeue of finished (purged) jobs fails with "Invalid job id": then nothing is queued.
    if (!q.ok()) gather_queued = false;
    std::string now;
    for (const auto& [state, n] : counts) now += (now.empty() ? "" : ", ") + std::to_string(n) + " " + state;
    if (now.empty()) now = "every member has ended";
    now += gather_queued ? "; gather job " + jobs.gather + " waiting" : "";
    if (!quiet && now != last) {
      std::printf("  [slurm %s] %s: %s\n", utc_now().substr(11, 8).c_str(), plan.case_name.c_str(), now.c_str());
      std::fflush(stdout);
      last = now;
    }
    if (counts.empty() && !gather_queued) return true;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
}

}  // namespace upanel::sweep
