// Subcommands of the upanel CLI; each returns an exit code (app/exit_codes.hpp).
#pragma once

#include <string>
#include <vector>

namespace upanel::app {

struct RunOptions {
  std::string case_file;
  std::string out_dir;                 ///< "" = case output.directory or runs/<name>
  std::vector<std::string> overrides;  ///< --set path=value
  std::string resume_dir;              ///< --resume: continue this run directory
  bool quiet = false;
};

struct CheckOptions {
  std::string case_file;
  std::vector<std::string> overrides;
};

int cmd_run(const RunOptions& options);
int cmd_check(const CheckOptions& options);

/// "upanel 0.1.0 (git abc1234)".
std::string version_string();

}  // namespace upanel::app
