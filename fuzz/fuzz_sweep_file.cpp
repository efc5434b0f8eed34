// libFuzzer target: YAML text -> parse_sweep, and each line as a swept --set value.
// InputError is the documented outcome of bad input; anything else escaping, a sanitizer
// report, a crash or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "common/errors.hpp"
#include "solver/case_file/sweep_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const upanel::case_file::SweepFile s = upanel::case_file::parse_sweep(text, "fuzz.sweep.yaml", "/nonexistent");
    (void)s;
  } catch (const upanel::InputError&) {
  }
  std::istringstream lines(text);
  std::string line;
  for (int n = 0; n < 4 && std::getline(lines, line); ++n) {
    try {
      const upanel::case_file::SweepAxis a = upanel::case_file::sweep_axis_from_override(line);
      (void)a;
    } catch (const upanel::InputError&) {
    }
  }
  return 0;
}
