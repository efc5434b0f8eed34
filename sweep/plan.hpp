// A sweep's plan: its members (one run each), where each one's files go, and the engines'
// settings, kept in SWEEP_DIR/sweep.json so any later step (a Slurm task, the gather job,
// `--resume`) works from the directory alone.
#pragma once

#include <string>
#include <vector>

#include "solver/case_file/sweep_file.hpp"

namespace upanel::sweep {

/// The plan's file in the sweep directory.
inline constexpr const char* kPlanFile = "sweep.json";
/// The summary table of the members.
inline constexpr const char* kTableFile = "sweep.csv";
/// The comparison report over the members.
inline constexpr const char* kComparisonFile = "comparison.html";

/// One member: one run of the case with one value of every swept key.
struct Member {
  int index = 0;
  std::string name;                 ///< "alpha_deg=4": its label and the name of its files
  std::vector<std::string> values;  ///< one per swept key, as YAML text
  int steps = 0;                    ///< time steps of its run (0 for a steady one)
};

struct Plan {
  std::string directory;  ///< the sweep directory, absolute
  std::string source;     ///< the sweep file, or "" (command line)
  std::string case_file;  ///< absolute
  std::string case_name;
  case_file::SweepCombine combine = case_file::SweepCombine::Grid;
  std::vector<std::string> keys;   ///< the swept case paths, in the order given
  std::vector<std::string> fixed;  ///< PATH=VALUE for every member
  std::vector<Member> members;
  std::string engine = "local";
  int jobs = 0;
  case_file::SlurmOptions slurm;

  /// The member's run directory, its resolved case and its log (absolute paths).
  [[nodiscard]] std::string run_dir(const Member& m) const;
  [[nodiscard]] std::string case_path(const Member& m) const;
  [[nodiscard]] std::string log_path(const Member& m) const;
  /// The --set overrides of member m: the fixed ones, then one per swept key.
  [[nodiscard]] std::vector<std::string> overrides(const Member& m) const;
};

/// The members of a sweep: the cartesian product of the axes (grid, the last axis fastest) or
/// their k-th values (zip), named by their values ("alpha_deg=4,position.2=1.13"; a key is
/// named by the shortest end of its path that does not start with a list index). Names are
/// unique and file-name safe; one that would not be becomes "member_K". Throws InputError
/// when zipped axes differ in length or the product exceeds kMaxSweepMembers.
[[nodiscard]] std::vector<Member> make_members(const std::vector<case_file::SweepAxis>& axes,
                                               case_file::SweepCombine combine);

/// Writes DIR/sweep.json atomically. Throws IoError.
void write_plan(const Plan& plan);
/// Reads DIR/sweep.json. Throws IoError naming the file and what is wrong.
[[nodiscard]] Plan read_plan(const std::string& directory);

}  // namespace upanel::sweep
