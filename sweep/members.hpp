// What each member of a sweep has done, read from its run directory and its log, and what the
// engine that ran it saw (an exit status, a scheduler's job state).
#pragma once

#include <map>
#include <string>

#include "solver/snapshot/run_dir.hpp"
#include "sweep/plan.hpp"

namespace upanel::sweep {

/// The states file in the sweep directory: what the engines saw of each member.
inline constexpr const char* kStatesFile = "states.json";

/// A member as its run directory and log show it.
struct MemberStatus {
  enum class State {
    NotRun,       ///< no run directory with a manifest (never started, or refused its input)
    Running,      ///< its run directory's lock is held
    Completed,    ///< manifest status completed
    Interrupted,  ///< the run stopped from outside (killed, cancelled, preempted)
    Failed        ///< the run ended by itself without completing, or its input was refused
  };
  State state = State::NotRun;
  std::string word;           ///< "completed", "interrupted", "numerical_failure", "bad input", ...
  std::string error;          ///< the log's error line, or the manifest's message ("" when none)
  bool resumable = false;     ///< interrupted with at least one complete snapshot
  bool has_run = false;       ///< its run directory was read (manifest and loads)
  double wall_seconds = 0.0;  ///< of its run (the manifest's)
};

/// Reads member m's run directory and log; the run directory read goes to *run when asked
/// for (has_run says whether it was). Never throws for a member's own trouble (an unreadable
/// manifest is a Failed member with the reason).
[[nodiscard]] MemberStatus inspect_member(const Plan& plan, const Member& m, snapshot::RunDirectory* run = nullptr);

/// What an engine saw of a member: "completed", "failed", "cancelled", "timeout", "preempted",
/// "node_fail", "out_of_memory", "killed (signal 9)", ... and the job ("1234_2") when any.
struct EngineState {
  std::string engine;
  std::string state;
  std::string job;
};

/// Reads / writes DIR/states.json (member name -> EngineState). read_states gives an empty map
/// when the file is absent. Throws IoError.
[[nodiscard]] std::map<std::string, EngineState> read_states(const std::string& directory);
void write_states(const std::string& directory, const std::map<std::string, EngineState>& states);

/// The state a member is reported with in sweep.csv and the summary: its own when it completed
/// or failed by itself; the engine's when it was stopped from outside (cancelled, timeout).
[[nodiscard]] std::string reported_state(const MemberStatus& status, const EngineState* engine);

/// True when a member needs running again (`--resume`): anything but completed or running.
[[nodiscard]] bool needs_run(const MemberStatus& status);

/// Writes SWEEP_DIR/sweep.csv: one row per member with the swept values (one column per key,
/// named by its path), state, error, log, wall_s, and every load of every body and component
/// of its loads.csv (NAME_end; for unsteady runs also NAME_min, NAME_max, NAME_mean over the
/// run after its start transient) and the Trefftz-plane induced drag, all at full precision.
/// Returns each member's status, in the plan's order. Throws IoError.
std::vector<MemberStatus> write_table(const Plan& plan, const std::map<std::string, EngineState>& states);

}  // namespace upanel::sweep
