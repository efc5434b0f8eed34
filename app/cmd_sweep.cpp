// `upanel sweep`: one member run per parameter value, as child `upanel run` processes.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "app/arguments.hpp"
#include "app/sweep_commands.hpp"
#include "common/errors.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/snapshot/ownership.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::app {

namespace fs = std::filesystem;

namespace {

/// Load coefficients whose peak-to-peak over the run the summary shows for every body.
const std::vector<std::string> kSummaryCoefficients = {"CL", "CM", "Croll"};

/// An override as given, split into its path and its values.
struct Swept {
  std::string text;
  std::string path;
  std::vector<std::string> values;
};

/// Splits "v1,v2,..." at commas outside brackets, braces and quotes ("[1,2,3],[4,5,6]" is two).
std::vector<std::string> split_values(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (const char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  return out;
}

Swept parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(
        InputProblem{"--set", 0, 0, text, "expected PATH=v1,v2,... e.g. bodies.1.placement.position.2=1.13,2,3.5"});
  Swept s{text, text.substr(0, eq), split_values(text.substr(eq + 1))};
  for (const std::string& v : s.values)
    if (v.empty()) throw InputError(InputProblem{"--set", 0, 0, text, "an empty value in the list"});
  return s;
}

/// Value of one column at the last row (NaN when missing).
double last_value(const snapshot::LoadsTable& t, const std::string& name) {
  const auto it = std::find(t.names.begin(), t.names.end(), name);
  if (it == t.names.end() || t.rows.empty()) return NAN;
  return t.rows.back()[static_cast<std::size_t>(it - t.names.begin())];
}

/// Peak-to-peak of one column over all rows (NaN when the column is missing or empty).
double peak_to_peak(const snapshot::LoadsTable& t, const std::string& name) {
  const auto it = std::find(t.names.begin(), t.names.end(), name);
  if (it == t.names.end() || t.rows.empty()) return NAN;
  const std::size_t c = static_cast<std::size_t>(it - t.names.begin());
  double lo = INFINITY, hi = -INFINITY;
  for (const std::vector<double>& r : t.rows) {
    lo = std::min(lo, r[c]);
    hi = std::max(hi, r[c]);
  }
  return hi - lo;
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) {
    switch (static_cast<ExitCode>(WEXITSTATUS(status))) {
      case ExitCode::Ok: return "completed";
      case ExitCode::RunFailed: return "run failed";
      case ExitCode::BadInput: return "bad input";
      case ExitCode::IoError: return "I/O error";
      case ExitCode::Internal: break;
    }
    return "exit " + std::to_string(WEXITSTATUS(status));
  }
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + std::to_string(WTERMSIG(status));
  return "unknown";
}

/// fork + exec of this program with `args`, stdout and stderr to `log`; returns the pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log, int omp_threads) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw IoError(std::string("cannot start a sweep member: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    // Members share the cores: each gets its share of OpenMP threads unless the user chose.
    if (omp_threads > 0 && std::getenv("OMP_NUM_THREADS") == nullptr)
      setenv("OMP_NUM_THREADS", std::to_string(omp_threads).c_str(), 1);
    execv("/proc/self/exe", argv.data());
    std::fprintf(stderr, "upanel sweep: cannot exec /proc/self/exe: %s\n", std::strerror(errno));
    _exit(static_cast<int>(ExitCode::Internal));
  }
  return pid;
}

struct Member {
  int index = 0;
  std::vector<std::string> sets;  ///< every --set of this member
  std::string label;              ///< the swept values, for the table
  std::string dir;
  pid_t pid = -1;
  int status = 0;
  double seconds = 0.0;
  std::chrono::steady_clock::time_point started;
};

}  // namespace

ExitCode cmd_sweep(const SweepCliOptions& options) {
  std::vector<Swept> swept, fixed;
  for (const std::string& o : options.overrides) {
    Swept s = parse_override(o);
    (s.values.size() > 1 ? swept : fixed).push_back(std::move(s));
  }
  if (swept.empty())
    throw InputError(
        InputProblem{"--set", 0, 0, "--set", "a sweep needs one --set PATH=v1,v2,... with at least 2 values"});
  for (const Swept& s : swept)
    if (s.values.size() != swept.front().values.size())
      throw InputError(InputProblem{
          "--set", 0, 0, s.text,
          "swept overrides are zipped and must list equally many values: " + std::to_string(s.values.size()) +
              " here, " + std::to_string(swept.front().values.size()) + " in " + swept.front().text});

  // Every member's case is validated before anything runs, so a bad value writes nothing.
  std::vector<Member> members(swept.front().values.size());
  std::string case_name;
  for (std::size_t k = 0; k < members.size(); ++k) {
    Member& m = members[k];
    m.index = static_cast<int>(k);
    for (const Swept& f : fixed) m.sets.push_back(f.text);
    for (const Swept& s : swept) {
      m.sets.push_back(s.path + "=" + s.values[k]);
      m.label += (m.label.empty() ? "" : " ") + s.values[k];
    }
    case_name = case_file::load_case(options.case_file, m.sets).name;
  }
  const std::string out = options.out_dir.empty() ? "runs/" + case_name + "_sweep" : options.out_dir;
  const snapshot::DirectoryLock lock = snapshot::claim_directory(
      out, snapshot::DirectoryKind::Sweep, case_name, false,
      options.out_dir.empty() ? "sweep directory (default " + out + ")" : "--out", snapshot::command_line());

  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int jobs = std::clamp(options.jobs > 0 ? options.jobs : cores, 1, static_cast<int>(members.size()));
  const int omp_threads = std::max(1, cores / jobs);
  if (!options.quiet) {
    std::printf("sweep of %s: %zu members, %d at a time, %d OpenMP thread(s) each, in %s\n", case_name.c_str(),
                members.size(), jobs, omp_threads, out.c_str());
    std::fflush(stdout);
  }

  std::size_t next = 0, running = 0, done = 0;
  std::map<pid_t, std::size_t> by_pid;
  while (done < members.size()) {
    while (running < static_cast<std::size_t>(jobs) && next < members.size()) {
      Member& m = members[next];
      m.dir = (fs::path(out) / ("member_" + std::to_string(m.index))).string();
      std::vector<std::string> args{"upanel", "run", options.case_file, "--out", m.dir, "--quiet"};
      for (const std::string& s : m.sets) {
        args.push_back("--set");
        args.push_back(s);
      }
      m.started = std::chrono::steady_clock::now();
      m.pid = spawn(args, m.dir + ".log", omp_threads);
      by_pid[m.pid] = next;
      ++next;
      ++running;
      if (!options.quiet) std::printf("  started member %d (%s)\n", m.index, m.label.c_str());
      std::fflush(stdout);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw IoError(std::string("waiting for sweep members failed: ") + std::strerror(errno));
    }
    const auto it = by_pid.find(pid);
    if (it == by_pid.end()) continue;
    Member& m = members[it->second];
    m.status = status;
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m.started).count();
    --running;
    ++done;
    if (!options.quiet)
      std::printf("  member %d (%s): %s, %.1f s\n", m.index, m.label.c_str(), describe_exit(status).c_str(), m.seconds);
    std::fflush(stdout);
  }

  // Summary: peak-to-peak of the main coefficients of every body, over each member's run.
  std::vector<std::string> body_names;
  std::vector<snapshot::LoadsTable> loads(members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    try {
      loads[k] = snapshot::read_loads_csv((fs::path(members[k].dir) / "loads.csv").string());
    } catch (const IoError&) {
      continue;  // a member that failed early; its status says so
    }
    for (const std::string& n : loads[k].names)
      if (n.size() > 3 && n.compare(n.size() - 3, 3, ".CL") == 0 && std::count(n.begin(), n.end(), '.') == 1) {
        const std::string b = n.substr(0, n.size() - 3);
        if (std::find(body_names.begin(), body_names.end(), b) == body_names.end()) body_names.push_back(b);
      }
  }
  std::vector<std::string> header{"member", "value", "status", "wall_s"};
  for (const std::string& b : body_names) {
    header.push_back(b + ".CL_end");
    for (const std::string& c : kSummaryCoefficients) header.push_back(b + "." + c + "_ptp");
  }
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < members.size(); ++k) {
    std::vector<std::string> row{std::to_string(members[k].index), members[k].label, describe_exit(members[k].status),
                                 format_fixed(members[k].seconds, 1)};
    for (const std::string& b : body_names) {
      row.push_back(format_fixed(last_value(loads[k], b + ".CL"), 5));
      for (const std::string& c : kSummaryCoefficients)
        row.push_back(format_fixed(peak_to_peak(loads[k], b + "." + c), 5));
    }
    rows.push_back(row);
  }
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& r : rows) width[c] = std::max(width[c], r[c].size());
  }
  std::printf("\nsweep summary (CL at the last step; peak-to-peak over each run)\n");
  auto print_row = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < r.size(); ++c)
      std::printf("%s%-*s", c ? "  " : "", c + 1 < r.size() ? static_cast<int>(width[c]) : 0, r[c].c_str());
    std::printf("\n");
  };
  print_row(header);
  for (const auto& r : rows) print_row(r);
  std::fflush(stdout);
  {
    std::ofstream csv(fs::path(out) / "sweep.csv");
    for (std::size_t c = 0; c < header.size(); ++c) csv << (c ? "," : "") << header[c];
    csv << "\n";
    for (const auto& r : rows) {
      for (std::size_t c = 0; c < r.size(); ++c) csv << (c ? "," : "") << '"' << r[c] << '"';
      csv << "\n";
    }
    if (!csv) throw IoError("cannot write " + (fs::path(out) / "sweep.csv").string());
  }

  bool all_ok = true;
  for (const Member& m : members)
    all_ok = all_ok && WIFEXITED(m.status) && WEXITSTATUS(m.status) == static_cast<int>(ExitCode::Ok);

  // The comparison report overlaying every member: `upanel report DIR1 DIR2 ...` in a child, so
  // the sweep does not depend on the report module's code.
  if (!options.no_report) {
    std::vector<std::string> args{"upanel", "report"};
    for (const Member& m : members)
      if (WIFEXITED(m.status) && WEXITSTATUS(m.status) == static_cast<int>(ExitCode::Ok)) args.push_back(m.dir);
    const std::string html = (fs::path(out) / "comparison.html").string();
    args.insert(args.end(), {"--out", html});
    if (args.size() > 4) {
      const pid_t pid = spawn(args, (fs::path(out) / "report.log").string(), 0);
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (WIFEXITED(status) && WEXITSTATUS(status) == static_cast<int>(ExitCode::Ok))
        std::printf("comparison report: %s\n", fs::absolute(html).lexically_normal().c_str());
      else
        std::fprintf(stderr, "upanel: warning: the comparison report (upanel report) failed (%s); see %s\n",
                     describe_exit(status).c_str(), (fs::path(out) / "report.log").c_str());
    }
  }
  std::printf("sweep directory: %s (summary in sweep.csv)\n", fs::absolute(out).lexically_normal().c_str());
  return all_ok ? ExitCode::Ok : ExitCode::RunFailed;
}

void register_sweep_commands(CLI::App& cli, SweepCliOptions& options, CLI::App** cmd) {
  CLI::App* s =
      cli.add_subcommand("sweep", "Run a case once per value of a parameter (parallel runs) and compare them");
  s->add_option("case", options.case_file, "Case file (YAML)")->required()->check(case_file_argument());
  s->add_option("--set", options.overrides,
                "PATH=v1,v2,... runs one member per value (repeatable; single values apply to every member, "
                "several swept paths are zipped)")
      ->type_name("PATH=VALUES")
      ->required();
  s->add_option("--out,-o", options.out_dir,
                "Sweep directory, one run directory member_K per value (default runs/<case>_sweep)");
  s->add_option("--jobs,-j", options.jobs, "Members run at once (default: the core count)")
      ->check(CLI::NonNegativeNumber);
  s->add_flag("--no-report", options.no_report, "Do not write the comparison report");
  s->add_flag("--quiet,-q", options.quiet, "Print only the summary");
  *cmd = s;
}

}  // namespace upanel::app
