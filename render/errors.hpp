// Errors of the render module, in the one hierarchy of common/errors.hpp.
#pragma once

#include <string>

#include "common/errors.hpp"

namespace upanel::render {

/// A rendering failure: no GL context, a shader that does not compile, an encoder that fails.
class RenderError : public RunError {
 public:
  using RunError::RunError;
};

/// A render option out of range or unknown (names the option, the value and the constraint),
/// e.g. "--field: 'cq' is not one of cp, mu, sigma, velocity". Bad user input.
class RenderOptionError : public InputError {
 public:
  using InputError::InputError;
};

/// An image or video file could not be read or written (names the path and the reason).
class ImageIoError : public IoError {
 public:
  using IoError::IoError;
};

}  // namespace upanel::render
