// validation.json for cases that declare reference curves (read by the report).
#pragma once

#include <string>

#include "solver/case_file/case_file.hpp"

namespace upanel::app {

/// Compares the run in `run_dir` with the case's reference curves and writes
/// RUN_DIR/validation.json (docs/file-formats.md) plus a copy of each reference CSV, and lists
/// it in manifest.json. A curve with `normalise: steady` is divided by its loads column from
/// a steady solve of the same case (C_L(inf) of an impulsive start). Returns the number of
/// failed checks; throws IoError / InputError for unreadable or malformed references.
int write_validation(const std::string& run_dir, const case_file::CaseFile& spec, bool quiet);

/// True when a reference curve of `spec` is normalised by a steady solve, which write_validation
/// runs after the run (its cost counts in the run's estimate).
[[nodiscard]] bool normalises_by_steady_solve(const case_file::CaseFile& spec);

}  // namespace upanel::app
