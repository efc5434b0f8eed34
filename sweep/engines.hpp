// The engines that run a sweep's members: on this machine (child processes), or on a Slurm
// cluster (one job array, and a gather job that depends on it). Both run each member through
// run_member, so a member does the same wherever it runs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sweep/members.hpp"
#include "sweep/plan.hpp"

namespace upanel::sweep {

/// `upanel sweep --run-member K --member-of DIR`: runs member k of the plan, its output appended to its log
/// under a header line: afresh when it has not run or failed by itself, from its last snapshot
/// when it was stopped from outside (killed, cancelled, preempted: `upanel run --resume`), not
/// at all when it completed or is running elsewhere. Replaces this process by `upanel run`
/// (exec) and so returns only when there is nothing to run (exit code 0) or exec failed.
int run_member(const Plan& plan, int k, const std::string& upanel);

/// Runs the members `which` (indices) on this machine, `jobs` at a time (0 = the core count),
/// each with its share of the cores as OpenMP threads, with one progress display for the
/// sweep (a line per member, and the sweep's progress and ETA every `status_every` seconds).
/// Returns what the engine saw of each member (states.json's entries).
std::map<std::string, EngineState> run_local(const Plan& plan, const std::vector<int>& which, int jobs, bool quiet,
                                             double status_every = 30.0);

/// The batch scripts of a Slurm sweep: the job array of the members `which`, and the gather
/// job (`array_job` names the array it follows; a placeholder in a dry run).
[[nodiscard]] std::string slurm_array_script(const Plan& plan, const std::vector<int>& which,
                                             const std::string& upanel);
[[nodiscard]] std::string slurm_gather_script(const Plan& plan, const std::string& upanel,
                                              const std::string& array_job);

/// Job ids of a submitted sweep.
struct SlurmJobs {
  std::string array, gather;
};

/// Writes DIR/slurm/array.sbatch and gather.sbatch, submits the array and then the gather job
/// with --dependency=afterany on it, and records both ids in DIR/slurm/jobs.json. Throws
/// IoError with sbatch's own message when a submission fails (or sbatch is not found).
SlurmJobs submit_slurm(const Plan& plan, const std::vector<int>& which, const std::string& upanel);

/// The scheduler's state of each task of the array (task index -> "completed", "cancelled",
/// "timeout", "failed", "pending", "running", ...), from sacct where accounting is on, else
/// from scontrol (which keeps finished jobs for MinJobAge). Tasks it does not know are left out.
[[nodiscard]] std::map<int, std::string> slurm_task_states(const std::string& array_job);

/// Waits until the array and the gather job have left the queue, printing the members' states
/// whenever they change (from squeue). Returns false when squeue cannot be run.
bool wait_slurm(const Plan& plan, const SlurmJobs& jobs, bool quiet);

}  // namespace upanel::sweep
