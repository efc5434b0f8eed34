// The one form of every message upanel prints about a failure (docs/errors.md).
#pragma once

#include <string_view>

#include "common/errors.hpp"

namespace upanel::app {

/// Prints `e` to stderr as "upanel: error: ..." (bad input: every problem on its own line) and
/// returns its exit code. The catch ladder of main() is the only caller for command failures.
ExitCode report_error(const Error& e);

/// Prints a failure of a secondary product (the report or the frames after a run, whose run
/// directory is complete without them) as "upanel: warning: WHAT: ..." with the hint.
void report_warning(std::string_view what, const Error& e, std::string_view hint);

}  // namespace upanel::app
