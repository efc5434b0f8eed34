// libFuzzer target: YAML text -> parse_case. InputError (and IoError for a file the case
// names) is the documented outcome of bad input; anything else escaping, a sanitizer report,
// a crash or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/errors.hpp"
#include "solver/case_file/case_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // base_dir: a directory with no case data, so relative airfoil/path/reference files are
    // simply missing (absolute paths in the input are read, which is harmless).
    const upanel::case_file::CaseFile spec =
        upanel::case_file::parse_case(text, "fuzz.yaml", "/nonexistent-upanel-fuzz");
    (void)spec;
  } catch (const upanel::InputError&) {
  } catch (const upanel::IoError&) {
  }
  return 0;
}
