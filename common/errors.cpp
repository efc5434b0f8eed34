// The error hierarchy: formatting of input problems into one human-readable message.
#include "common/errors.hpp"

namespace upanel {

std::string InputProblem::to_string() const {
  std::string s;
  if (!file.empty()) {
    s += file;
    if (line > 0) {
      s += ":" + std::to_string(line);
      if (column > 0) s += ":" + std::to_string(column);
    }
    s += ": ";
  }
  if (!field.empty()) s += field + ": ";
  s += message;
  return s;
}

namespace {
std::string join(const std::vector<InputProblem>& problems) {
  std::string s;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i) s += "\n";
    s += problems[i].to_string();
  }
  return s;
}
}  // namespace

InputError::InputError(std::vector<InputProblem> problems) : Error(join(problems)), problems_(std::move(problems)) {}

InputError::InputError(InputProblem problem) : InputError(std::vector<InputProblem>{std::move(problem)}) {}

InputError::InputError(const std::string& message) : InputError(InputProblem{"", 0, 0, "", message}) {}

}  // namespace upanel
