// Members' states and sweep.csv.
#include "sweep/members.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/snapshot/diagnostics.hpp"
#include "solver/snapshot/ownership.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"

namespace upanel::sweep {

namespace fs = std::filesystem;
using nlohmann::json;
namespace diagnostics = snapshot::diagnostics;

namespace {

std::string trim_copy(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

/// The first error line of a member's log ("upanel: error: ...", with the indented lines
/// that follow it), or "".
std::string error_in_log(const std::string& log) {
  if (!input_file_problem(log).empty()) return "";
  std::ifstream in(log);
  std::string line, out;
  bool in_error = false;
  while (std::getline(in, line)) {
    if (line.rfind("== upanel sweep:", 0) == 0) {  // a new attempt: only its errors count
      out.clear();
      in_error = false;
      continue;
    }
    if (!in_error && line.find("error:") != std::string::npos && line.find("upanel") != std::string::npos) {
      out = trim_copy(line);
      in_error = true;
    } else if (in_error && !line.empty() && (line[0] == ' ' || line[0] == '\t') && out.size() < 600) {
      out += " " + trim_copy(line);
    } else {
      in_error = false;
    }
  }
  return out.size() > 600 ? out.substr(0, 600) + "..." : out;
}

bool is_locked(const std::string& dir) {
  try {
    snapshot::require_unlocked(dir);
    return false;
  } catch (const IoError&) {
    return true;
  }
}

}  // namespace

MemberStatus inspect_member(const Plan& plan, const Member& m, snapshot::RunDirectory* run_out) {
  MemberStatus st;
  const std::string dir = plan.run_dir(m);
  const std::string log_error = error_in_log(plan.log_path(m));
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / snapshot::kManifestFile, ec)) {
    if (fs::is_directory(dir, ec) && is_locked(dir)) {
      st.state = MemberStatus::State::Running;
      st.word = "running";
      return st;
    }
    st.state = log_error.empty() ? MemberStatus::State::NotRun : MemberStatus::State::Failed;
    st.word =
        log_error.empty() ? "not run" : (log_error.find("bad input") != std::string::npos ? "bad input" : "failed");
    st.error = log_error;
    return st;
  }
  if (is_locked(dir)) {
    st.state = MemberStatus::State::Running;
    st.word = "running";
    return st;
  }
  try {
    snapshot::RunDirectory run = snapshot::read_run_directory(dir);
    st.has_run = true;
    st.wall_seconds = run.summary.wall_seconds;
    const snapshot::RunStatus status = run.summary.status;
    const std::string message = run.summary.message;
    const bool snapshots = !run.snapshots.empty();
    if (run_out) *run_out = std::move(run);
    switch (status) {
      case snapshot::RunStatus::Completed:
        st.state = MemberStatus::State::Completed;
        st.word = "completed";
        return st;
      case snapshot::RunStatus::Interrupted:
        st.state = MemberStatus::State::Interrupted;
        st.word = "interrupted";
        st.resumable = snapshots;
        st.error = log_error;
        return st;
      default:
        st.state = MemberStatus::State::Failed;
        st.word = snapshot::to_string(status);
        st.error = message.empty() ? log_error : message;
        return st;
    }
  } catch (const Error& e) {
    st.state = MemberStatus::State::Failed;
    st.word = "failed";
    st.error = log_error.empty() ? e.what() : log_error;
    return st;
  }
}

std::map<std::string, EngineState> read_states(const std::string& directory) {
  const std::string path = (fs::path(directory) / kStatesFile).string();
  std::map<std::string, EngineState> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  try {
    const json j = json::parse(read_file(path));
    for (const auto& [name, v] : j.items())
      out[name] = EngineState{v.value("engine", ""), v.value("state", ""), v.value("job", "")};
  } catch (const json::exception& e) {
    throw IoError(path + ": " + e.what());
  }
  return out;
}

void write_states(const std::string& directory, const std::map<std::string, EngineState>& states) {
  json j = json::object();
  for (const auto& [name, s] : states) j[name] = {{"engine", s.engine}, {"state", s.state}, {"job", s.job}};
  snapshot::write_file_atomic((fs::path(directory) / kStatesFile).string(), j.dump(2) + "\n");
}

std::string reported_state(const MemberStatus& status, const EngineState* engine) {
  using State = MemberStatus::State;
  if (status.state == State::Completed || status.state == State::Running) return status.word;
  const std::string seen = engine ? engine->state : "";
  const bool stopped_outside =
      !seen.empty() && seen != "completed" && seen != "failed" && seen != "running" && seen != "pending";
  if (status.state == State::Failed) return status.word;
  if (stopped_outside) return seen;
  return status.word;
}

bool needs_run(const MemberStatus& status) {
  return status.state != MemberStatus::State::Completed && status.state != MemberStatus::State::Running;
}

std::vector<MemberStatus> write_table(const Plan& plan, const std::map<std::string, EngineState>& states) {
  struct Row {
    std::vector<std::string> fixed;
    std::map<std::string, double> loads;
  };
  std::vector<std::string> load_columns;
  std::set<std::string> seen_columns;
  auto add_column = [&](const std::string& c) {
    if (seen_columns.insert(c).second) load_columns.push_back(c);
  };
  std::vector<Row> rows;
  std::vector<MemberStatus> statuses;
  for (const Member& m : plan.members) {
    snapshot::RunDirectory run;
    const MemberStatus st = inspect_member(plan, m, &run);
    statuses.push_back(st);
    const auto it = states.find(m.name);
    const std::string state = reported_state(st, it == states.end() ? nullptr : &it->second);
    Row row;
    row.fixed.push_back(m.name);
    for (const std::string& v : m.values) row.fixed.push_back(v);
    row.fixed.push_back(state);
    row.fixed.push_back(st.error);
    row.fixed.push_back(fs::path(plan.log_path(m)).filename().string());
    row.fixed.push_back(st.state == MemberStatus::State::NotRun ? "" : format_sig(st.wall_seconds, 4));
    if (st.has_run) {
      const snapshot::LoadsTable& t = run.loads;
      if (!t.rows.empty()) {
        // The start transient (the impulsive start's spike) is left out of the statistics:
        // the first 5 % of the rows, at least one, when there are more than two.
        const std::size_t first = t.rows.size() > 2 ? std::max<std::size_t>(1, t.rows.size() / 20) : 0;
        for (std::size_t c = 0; c < t.names.size(); ++c) {
          const std::string& n = t.names[c];
          row.loads[n + "_end"] = t.rows.back()[c];
          add_column(n + "_end");
          if (m.steps > 0 && t.rows.size() > 1) {
            double lo = INFINITY, hi = -INFINITY, sum = 0.0;
            for (std::size_t r = first; r < t.rows.size(); ++r) {
              lo = std::min(lo, t.rows[r][c]);
              hi = std::max(hi, t.rows[r][c]);
              sum += t.rows[r][c];
            }
            row.loads[n + "_min"] = lo;
            row.loads[n + "_max"] = hi;
            row.loads[n + "_mean"] = sum / static_cast<double>(t.rows.size() - first);
            for (const char* s : {"_min", "_max", "_mean"}) add_column(n + s);
          }
        }
      }
      // Free bodies (flight.csv): how far each was upset, the extremes over the whole run.
      const fs::path flight = fs::path(plan.run_dir(m)) / snapshot::kFlightFile;
      if (std::error_code ec; fs::exists(flight, ec)) {
        std::map<std::string, std::vector<const snapshot::FlightRow*>> by_body;
        const std::vector<snapshot::FlightRow> flight_rows = snapshot::read_flight(flight.string());
        for (const snapshot::FlightRow& f : flight_rows) by_body[f.body].push_back(&f);
        for (const auto& [body, body_rows] : by_body) {
          // The height is the CG's above where it started (dz); the angles and nz as written.
          for (const std::string name : {"roll_deg", "pitch_deg", "nz", "z"}) {
            const double base = name == "z" ? body_rows.front()->position.z() : 0.0;
            const auto value = [&](const snapshot::FlightRow& f) { return *snapshot::flight_value(f, name) - base; };
            const std::string column = body + "." + (name == "z" ? std::string("dz") : name);
            double lo = INFINITY, hi = -INFINITY;
            for (const snapshot::FlightRow* f : body_rows) {
              lo = std::min(lo, value(*f));
              hi = std::max(hi, value(*f));
            }
            row.loads[column + "_min"] = lo;
            row.loads[column + "_max"] = hi;
            row.loads[column + "_end"] = value(*body_rows.back());
            for (const char* suffix : {"_min", "_max", "_end"}) add_column(column + suffix);
          }
        }
      }
      for (const auto& [key, value] : run.summary.diagnostics)
        if (key.size() > diagnostics::kTrefftzSuffix.size() && key.ends_with(diagnostics::kTrefftzSuffix)) {
          row.loads[key] = value;
          add_column(key);
        }
    }
    rows.push_back(std::move(row));
  }
  std::string text = "member";
  for (const std::string& k : plan.keys) text += "," + csv_field(k);
  text += ",state,error,log,wall_s";
  for (const std::string& c : load_columns) text += "," + csv_field(c);
  text += "\n";
  for (const Row& r : rows) {
    for (std::size_t i = 0; i < r.fixed.size(); ++i) text += (i ? "," : "") + csv_field(r.fixed[i]);
    for (const std::string& c : load_columns) {
      const auto it = r.loads.find(c);
      text += ",";
      if (it != r.loads.end()) text += format_exact(it->second);
    }
    text += "\n";
  }
  snapshot::write_file_atomic((fs::path(plan.directory) / kTableFile).string(), text);
  return statuses;
}

}  // namespace upanel::sweep
