// Whole-file reading shared by the modules (snapshot reader, surface import).
#pragma once

#include <string>

namespace upanel {

/// Reads a whole file. Throws IoError naming the path and the OS reason.
[[nodiscard]] std::string read_file(const std::string& path);

}  // namespace upanel
