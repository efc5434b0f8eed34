// Text forms of the snapshot value types' enumerations (used in manifest.json).
#include "solver/snapshot/snapshot.hpp"

#include <stdexcept>

namespace upanel::snapshot {

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::Completed: return "completed";
    case RunStatus::NumericalFailure: return "numerical_failure";
    case RunStatus::Interrupted: return "interrupted";
    case RunStatus::OutOfMemory: return "out_of_memory";
    case RunStatus::Collision: return "collision";
  }
  throw std::invalid_argument("to_string: RunStatus value " + std::to_string(static_cast<int>(status)) +
                              " is not an enumerator");
}

RunStatus run_status_from_string(const std::string& text) {
  if (text == "completed") return RunStatus::Completed;
  if (text == "numerical_failure") return RunStatus::NumericalFailure;
  if (text == "interrupted") return RunStatus::Interrupted;
  if (text == "out_of_memory") return RunStatus::OutOfMemory;
  if (text == "collision") return RunStatus::Collision;
  throw std::invalid_argument("unknown run status '" + text +
                              "' (expected completed, numerical_failure, interrupted, out_of_memory or collision)");
}

}  // namespace upanel::snapshot
