// Reading case files: YAML -> CaseSpec with every problem reported at once.
#pragma once

#include <string>
#include <vector>

#include "solver/case_file/case_spec.hpp"

namespace upanel::case_file {

/// Reads and validates a case file. `overrides` are "path.to.key=value" strings (CLI --set)
/// applied to the YAML tree before validation; list items are addressed by index
/// ("bodies.0.motion.velocity=[-10,0,0]"). Relative file paths in the case (airfoil files,
/// meshes) are resolved against the case file's directory. Throws InputError listing every
/// problem with file:line:column, the field, the value found and what was expected; unknown
/// keys get a "did you mean" suggestion.
[[nodiscard]] CaseSpec load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from YAML text; `source_name` is used in messages, `base_dir` for relative paths.
[[nodiscard]] CaseSpec parse_case(const std::string& yaml_text, const std::string& source_name,
                                  const std::string& base_dir = ".", const std::vector<std::string>& overrides = {});

}  // namespace upanel::case_file
