// upanel command line: parses arguments, dispatches subcommands, maps failures to exit codes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "app/arguments.hpp"
#include "app/commands.hpp"
#include "app/messages.hpp"
#include "app/render_commands.hpp"
#include "app/report_commands.hpp"
#include "app/sweep_commands.hpp"
#include "common/errors.hpp"
#include "solver/snapshot/ownership.hpp"

namespace {

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 run ended abnormally (numerical failure, bodies colliding; outputs so far kept),\n"
    "            2 bad input (case file, mesh, airfoil file, arguments; nothing written),\n"
    "            3 I/O error, 4 internal error.";

}  // namespace

int main(int argc, char** argv) {
  using namespace upanel::app;
  upanel::snapshot::set_command_line(argc, argv);
  using upanel::ExitCode;
  CLI::App cli{"upanel: unsteady multi-body 3-D potential-flow panel method", "upanel"};
  cli.footer(kExitCodesHelp);
  cli.set_version_flag("--version", version_string());
  cli.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = cli.add_subcommand("run", "Solve a case and write its run directory");
  CLI::Option* case_opt = run_cmd->add_option("case", run.case_file, "Case file (YAML), see docs/case-format.md")
                              ->check(case_file_argument());
  CLI::Option* resume_opt =
      run_cmd
          ->add_option("--resume", run.resume_dir,
                       "Continue an interrupted run in RUN_DIR from its last complete snapshot (no case file)")
          ->check(run_directory_argument("upanel run --resume"));
  case_opt->excludes(resume_opt);
  run_cmd->callback([&] {
    if (run.case_file.empty() && run.resume_dir.empty()) throw CLI::RequiredError("a case file (or --resume RUN_DIR)");
  });
  run_cmd->add_option("--out,-o", run.out_dir,
                      "Run directory (default: output.directory of the case, else runs/<name>)");
  run_cmd->add_option("--set", run.overrides, "Override a case value: path.to.key=value (repeatable)")
      ->type_name("PATH=VALUE");
  run_cmd->add_flag("--force", run.force,
                    "Replace the run directory of another case (upanel never replaces a directory it did not write)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print only errors and the run directory");

  CheckOptions check;
  CLI::App* check_cmd = cli.add_subcommand("check", "Validate a case and print its bodies, panels and references");
  check_cmd->add_option("case", check.case_file, "Case file (YAML)")->required()->check(case_file_argument());
  check_cmd->add_option("--set", check.overrides, "Override a case value: path.to.key=value (repeatable)")
      ->type_name("PATH=VALUE");

  MeshCliOptions mesh;
  CLI::App* mesh_cmd = cli.add_subcommand(
      "mesh", "Import a surface (STL/OBJ/OFF/PLY), check it, optionally remesh it, write .obj/.vtp, print quality");
  mesh_cmd->add_option("input", mesh.input, "Surface file: .stl (ascii/binary), .obj, .off, .ply")->required();
  mesh_cmd->add_option("output", mesh.output, "Output file: .obj or .vtp")->required();
  CLI::Option* panels_opt =
      mesh_cmd->add_option("--target-panels", mesh.target_panels, "Remesh to about N triangles (within 5 %)")
          ->type_name("N");
  CLI::Option* edge_opt =
      mesh_cmd->add_option("--edge", mesh.edge, "Remesh to target edge length L [m]")->type_name("L");
  panels_opt->excludes(edge_opt);
  mesh_cmd->add_option("--refine", mesh.refine, "Edge length / F inside the box (repeatable)")
      ->type_name("XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX:F");
  mesh_cmd->add_option("--scale", mesh.scale, "Scale factor applied on import (file units -> m, default 1)")
      ->type_name("S");
  mesh_cmd
      ->add_option("--feature-angle", mesh.feature_angle,
                   "Edges with a dihedral angle above DEG are kept as features (default 30)")
      ->type_name("DEG");
  mesh_cmd->add_flag("--preserve-volume", mesh.preserve_volume,
                     "Offset remeshed vertices along their normals to keep the input volume");
  mesh_cmd->add_flag("--no-fix-orientation", mesh.no_fix_orientation,
                     "Fail on an inside-out surface instead of flipping it");

  RenderCliOptions render;
  DiffCliOptions diff;
  CLI::App* render_cmd = nullptr;
  CLI::App* diff_cmd = nullptr;
  register_render_commands(cli, render, diff, &render_cmd, &diff_cmd);
  SweepCliOptions sweep;
  CLI::App* sweep_cmd = nullptr;
  register_sweep_commands(cli, sweep, &sweep_cmd);
  ReportCliOptions report;
  CLI::App* report_cmd = nullptr;
  register_report_commands(cli, report, &report_cmd);

  std::vector<std::string> commands;
  for (const CLI::App* sub : cli.get_subcommands({})) commands.push_back(sub->get_name());
  if (std::vector<upanel::InputProblem> problems = unknown_command(argc, argv, commands); !problems.empty())
    return static_cast<int>(report_error(upanel::InputError(std::move(problems))));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help, --version
      cli.exit(e);
      return static_cast<int>(ExitCode::Ok);
    }
    return static_cast<int>(report_error(upanel::InputError(parse_problems(cli, e))));
  }

  // The only catch ladder: every failure is an upanel::Error carrying its exit code.
  ExitCode code = ExitCode::Ok;
  try {
    if (*run_cmd) code = cmd_run(run);
    if (*check_cmd) code = cmd_check(check);
    if (*mesh_cmd) code = cmd_mesh(mesh);
    if (*render_cmd) code = cmd_render(render);
    if (*diff_cmd) code = cmd_diff(diff);
    if (*sweep_cmd) code = cmd_sweep(sweep);
    if (*report_cmd) code = cmd_report(report);
  } catch (const upanel::Error& e) {
    code = report_error(e);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "upanel: error: out of memory (reduce the panel count)\n");
    code = ExitCode::RunFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "upanel: internal error: %s\nPlease report this with the case file.\n", e.what());
    code = ExitCode::Internal;
  }
  return static_cast<int>(code);
}
