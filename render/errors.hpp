// Exception types of the render module; app/ maps them to exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace upanel::render {

/// A rendering failure: no GL context, a shader that does not compile, an encoder that fails.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A render option out of range or unknown (names the option, the value and the constraint),
/// e.g. "--field: 'cq' is not one of cp, mu, sigma, velocity". Bad user input.
class RenderOptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An image or video file could not be read or written (names the path and the reason).
class ImageIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace upanel::render
