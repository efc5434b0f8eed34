// Child processes of a sweep: members as `upanel` children, scheduler commands with their output.
#pragma once

#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace upanel::sweep {

/// The absolute path of this program (/proc/self/exe resolved), for children and batch scripts.
[[nodiscard]] std::string self_executable();

/// Starts args[0] (a path) with `args`, stdout and stderr appended to `log` (created 0644),
/// with `env` added to the environment (existing variables win when `keep_existing`). Returns
/// the pid. Throws IoError when fork fails.
pid_t spawn(const std::vector<std::string>& args, const std::string& log,
            const std::vector<std::pair<std::string, std::string>>& env = {}, bool keep_existing = true);

/// A finished command: how it ended and what it printed.
struct Captured {
  bool started = false;  ///< false: the program was not found or could not be run
  int status = 0;        ///< as waitpid gives it
  std::string out, err;
  [[nodiscard]] bool ok() const;
};

/// Runs `args` (args[0] looked up on PATH) to the end, capturing stdout and stderr; stdin is
/// /dev/null. Never throws for the command's own failure.
[[nodiscard]] Captured run_capture(const std::vector<std::string>& args);

/// "completed", "run failed", "bad input", "I/O error", "exit 7", "killed (signal 9)".
[[nodiscard]] std::string describe_exit(int status);

/// Waits for `pid` (retrying on EINTR); returns the status.
int wait_for(pid_t pid);

}  // namespace upanel::sweep
