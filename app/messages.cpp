// The one form of every message upanel prints about a failure.
#include "app/messages.hpp"

#include <cstdio>
#include <string>

namespace upanel::app {

namespace {

std::string describe(const Error& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr) return std::string("bad input:\n") + e.what();
  return e.what();
}

}  // namespace

ExitCode report_error(const Error& e) {
  std::fprintf(stderr, "upanel: error: %s\n", describe(e).c_str());
  return e.exit_code();
}

void report_warning(std::string_view what, const Error& e, std::string_view hint) {
  std::fprintf(stderr, "upanel: warning: %.*s: %s%s%.*s\n", static_cast<int>(what.size()), what.data(),
               describe(e).c_str(), hint.empty() ? "" : " ", static_cast<int>(hint.size()), hint.data());
}

}  // namespace upanel::app
