// Exception types shared by all modules; app/ maps them to exit codes.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace upanel {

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

/// Bad user input (case file, mesh, airfoil file, CLI value). Carries every problem found.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputProblem> problems);
  explicit InputError(InputProblem problem);
  [[nodiscard]] const std::vector<InputProblem>& problems() const noexcept { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

/// A file could not be read or written (names the path and the OS reason).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace upanel
