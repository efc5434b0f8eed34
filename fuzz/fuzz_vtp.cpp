// libFuzzer target: bytes as a snapshot file -> read_vtp and read_pvd (both use the same XML
// reader). IoError naming the file is the documented outcome of a malformed file.
#include <cstddef>
#include <cstdint>

#include "common/errors.hpp"
#include "fuzz/fuzz_common.hpp"
#include "solver/snapshot/vtp.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = upanel::fuzz::input_file(data, size, ".vtp");
  try {
    const upanel::snapshot::Snapshot s = upanel::snapshot::read_vtp(path);
    (void)s;
  } catch (const upanel::IoError&) {
  }
  try {
    const auto entries = upanel::snapshot::read_pvd(path);
    (void)entries;
  } catch (const upanel::IoError&) {
  }
  return 0;
}
