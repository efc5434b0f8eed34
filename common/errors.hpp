// The one error hierarchy of upanel: every failure a user can meet is an upanel::Error that
// carries its exit code; app/main.cpp holds the only catch ladder that maps them to messages.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace upanel {

/// Exit codes of the upanel command (README.md, `upanel --help`, docs/errors.md).
enum class ExitCode : int {
  Ok = 0,         ///< finished normally
  RunFailed = 1,  ///< a run (or rendering) ended abnormally; everything written so far is kept
  BadInput = 2,   ///< bad case file, mesh, airfoil file, template or command-line value; nothing written
  IoError = 3,    ///< a file could not be read or written
  Internal = 4,   ///< a bug: please report it with the case file
};

/// Base of every upanel failure: a message for the user and the exit code it maps to.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  [[nodiscard]] virtual ExitCode exit_code() const noexcept = 0;
};

/// One problem found in user input: where it is and what was wrong.
struct InputProblem {
  std::string file;     ///< file the problem is in ("" when not from a file, e.g. --set)
  int line = 0;         ///< 1-based line, 0 when unknown
  int column = 0;       ///< 1-based column, 0 when unknown
  std::string field;    ///< dotted path of the offending key, e.g. "bodies[0].geometry.radius"
  std::string message;  ///< what was found and what was expected, e.g. "got -1, expected > 0"

  /// "file:line:column: field: message" (parts that are unknown are left out).
  [[nodiscard]] std::string to_string() const;
};

/// Bad user input (case file, mesh, airfoil file, template, CLI value). Carries every problem
/// found, so a user fixes them all in one pass.
class InputError : public Error {
 public:
  explicit InputError(std::vector<InputProblem> problems);
  explicit InputError(InputProblem problem);
  /// One problem known only by its message (the message names the option or file itself).
  explicit InputError(const std::string& message);
  [[nodiscard]] const std::vector<InputProblem>& problems() const noexcept { return problems_; }
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::BadInput; }

 private:
  std::vector<InputProblem> problems_;
};

/// A file could not be read or written (names the path and the OS reason).
class IoError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::IoError; }
};

/// Work that started could not finish (a rendering failure, a trim that does not converge);
/// what was written before is kept. A numerical failure of the solver itself is not thrown: it
/// ends the run with a status in its RunSummary.
class RunError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::RunFailed; }
};

/// A broken promise inside upanel (a bug), reported as such.
class InternalError : public Error {
 public:
  using Error::Error;
  [[nodiscard]] ExitCode exit_code() const noexcept override { return ExitCode::Internal; }
};

}  // namespace upanel
