// Command-line arguments checked while they are parsed, and command-line mistakes turned into
// the one message form of docs/errors.md ("did you mean ...", what a command expects).
#pragma once

#include <string>
#include <vector>

#include "common/errors.hpp"

namespace CLI {
class App;
class ParseError;
class Validator;
}  // namespace CLI

namespace upanel::app {

/// A case file (YAML) that exists; a run directory or a missing file is told apart, with the
/// command that takes it.
CLI::Validator case_file_argument();

/// A run directory (one with manifest.json) for `command` ("upanel render"); a case file given
/// instead is answered with the `upanel run` to do first.
CLI::Validator run_directory_argument(const std::string& command);

/// An existing directory.
CLI::Validator directory_argument();

/// A finite number in [lo, hi] (or (lo, hi] when `lo_open`): nan and inf are refused, which
/// CLI11's Range and NonNegativeNumber let through (a nan compares false with both bounds).
CLI::Validator finite_number(double lo, double hi, bool lo_open = false);

/// Refuses `out` as the output of `option` when it does not end in `extension`, is a
/// directory, is one of `inputs` (the same file), or exists without `own_marker` in its first
/// 64 kB (a file that command did not write: a run's tables, someone's page); an empty marker
/// allows replacing any file but the inputs. Throws InputError naming the option, the path and
/// what is expected.
void check_output_path(const std::string& option, const std::string& out, const std::string& extension,
                       const std::vector<std::string>& inputs, const std::string& own_marker);

/// The problem of argv[1] when it names no command of `commands` ("did you mean", including
/// common synonyms such as solve -> run); empty when it is a command, an option or absent.
std::vector<InputProblem> unknown_command(int argc, char** argv, const std::vector<std::string>& commands);

/// What went wrong in a failed parse of `cli`, with "did you mean" for unknown options and the
/// `--help` of the command that was reached.
std::vector<InputProblem> parse_problems(const CLI::App& cli, const CLI::ParseError& e);

}  // namespace upanel::app
