// Whole-file reading shared by the modules (snapshot reader, surface import).
#pragma once

#include <string>

#include "common/limits.hpp"

namespace upanel {

/// Why `path` cannot be read as an input file, or "" when it can: "no such file", "is a
/// directory", "is a FIFO (named pipe), not a regular file" (reading one blocks until a writer
/// comes), "is a character device ..." (never ends), or "is 3.1 GB, above the limit ...". It
/// names no path: callers put the path or the case-file key in front.
[[nodiscard]] std::string input_file_problem(const std::string& path);

/// Reads a whole regular file of at most max_input_bytes(). Throws IoError naming the path and
/// the reason (the OS's, or input_file_problem's for something that is not a regular file).
[[nodiscard]] std::string read_file(const std::string& path);

}  // namespace upanel
