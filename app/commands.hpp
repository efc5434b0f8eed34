// Subcommands of the upanel CLI; each returns an exit code (app/exit_codes.hpp).
#pragma once

#include <string>
#include <vector>

#include "common/errors.hpp"

namespace upanel::app {

struct RunOptions {
  std::string case_file;
  std::string out_dir;                 ///< "" = case output.directory or runs/<name>
  std::vector<std::string> overrides;  ///< --set path=value
  std::string resume_dir;              ///< --resume: continue this run directory
  bool force = false;                  ///< --force: replace the run directory of another case
  bool quiet = false;
};

struct CheckOptions {
  std::string case_file;
  std::vector<std::string> overrides;
};

ExitCode cmd_run(const RunOptions& options);
ExitCode cmd_check(const CheckOptions& options);

/// `upanel mesh IN OUT [--target-panels N | --edge L] [--refine BOX:F]... [--scale S]
/// [--feature-angle DEG] [--preserve-volume]` (docs/mesh.md).
struct MeshCliOptions {
  std::string input;                ///< surface file: .stl, .obj, .off, .ply
  std::string output;               ///< .obj or .vtp
  int target_panels = 0;            ///< 0 = not given
  double edge = 0.0;                ///< target edge length [m]; 0 = not given
  std::vector<std::string> refine;  ///< "xmin,ymin,zmin,xmax,ymax,zmax:factor" [m, m, m, m, m, m : -]
  double scale = 1.0;               ///< file units -> m
  double feature_angle = 30.0;      ///< [deg]
  bool preserve_volume = false;     ///< offset vertices to keep the input volume
  bool no_fix_orientation = false;  ///< fail on inside-out surfaces instead of flipping them
};

ExitCode cmd_mesh(const MeshCliOptions& options);

/// "upanel 0.1.0 (git abc1234)".
std::string version_string();
/// Short git commit the binary was built from ("" outside a checkout); generated at build time
/// by cmake/git_revision.cmake.
const char* git_revision();

}  // namespace upanel::app
