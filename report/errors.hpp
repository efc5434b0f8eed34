// Errors of the report module, in the one hierarchy of common/errors.hpp.
#pragma once

#include <string>

#include "common/errors.hpp"

namespace upanel::report {

/// A template directory or template that cannot be used: missing file, Mustache syntax error,
/// a partial that does not exist (names the file and the problem). Bad user input when the
/// directory came from `--templates`.
class TemplateError : public InputError {
 public:
  using InputError::InputError;
};

/// A report input or output file that cannot be read, parsed or written: validation.json,
/// sections.csv, a reference curve, a frame, the report itself (names the path and the reason).
class ReportIoError : public IoError {
 public:
  using IoError::IoError;
};

}  // namespace upanel::report
