// libFuzzer target: bytes as an airfoil .dat file -> read_airfoil_file, then resampling as a
// wing generator would. InputError is the documented outcome of a bad file.
#include <cstddef>
#include <cstdint>

#include "common/errors.hpp"
#include "fuzz/fuzz_common.hpp"
#include "solver/geometry/airfoil.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = upanel::fuzz::input_file(data, size, ".dat");
  try {
    const upanel::geometry::Airfoil a = upanel::geometry::read_airfoil_file(path);
    const upanel::geometry::Airfoil r = upanel::geometry::resample_airfoil(a, 12, upanel::geometry::Spacing::Cosine);
    (void)r;
  } catch (const upanel::InputError&) {
  }
  return 0;
}
