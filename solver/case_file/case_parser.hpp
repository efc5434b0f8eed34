// Reading case files: YAML -> CaseFile with every problem reported at once.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "solver/case_file/case_file.hpp"

namespace upanel::case_file {

/// Reads and validates a case file. `overrides` are "path.to.key=value" strings (CLI --set)
/// applied to the YAML tree before validation; list items are addressed by index
/// ("bodies.0.motion.velocity=[-10,0,0]"). Relative file paths in the case (airfoil files,
/// meshes) are resolved against the case file's directory. Throws InputError listing every
/// problem with file:line:column, the field, the value found and what was expected; unknown
/// keys get a "did you mean" suggestion.
[[nodiscard]] CaseFile load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from YAML text; `source_name` is used in messages, `base_dir` for relative paths.
[[nodiscard]] CaseFile parse_case(const std::string& yaml_text, const std::string& source_name,
                                  const std::string& base_dir = ".", const std::vector<std::string>& overrides = {});

/// The case with the attitude of some bodies replaced (body index, roll/pitch/yaw [deg]): what
/// trim found. The resolved YAML is re-read with the new attitudes, so the echo stays exactly
/// what runs and a re-run starts from the trimmed pitch.
[[nodiscard]] CaseFile with_attitudes(const CaseFile& c, const std::vector<std::pair<int, Eigen::Vector3d>>& attitudes);

}  // namespace upanel::case_file
