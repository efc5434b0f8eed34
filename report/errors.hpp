// Exception types of the report module; app/ maps them to exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace upanel::report {

/// A template directory or template that cannot be used: missing file, Mustache syntax error,
/// a partial that does not exist (names the file and the problem). Bad user input when the
/// directory came from `--templates`.
class TemplateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A report input or output file that cannot be read, parsed or written: validation.json,
/// sections.csv, a reference curve, a frame, the report itself (names the path and the reason).
class ReportIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace upanel::report
