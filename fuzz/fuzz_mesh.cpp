// libFuzzer target: bytes as a surface mesh file -> import_surface (CGAL importer). The first
// byte picks the format (.stl, .obj, .off, .ply), the rest is the file. InputError (what is
// wrong with the surface) and IoError are the documented outcomes of a bad file.
#include <cstddef>
#include <cstdint>

#include "common/errors.hpp"
#include "fuzz/fuzz_common.hpp"
#include "solver/surface/surface.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kSuffix[] = {".stl", ".obj", ".off", ".ply"};
  const std::string path = upanel::fuzz::input_file(data + 1, size - 1, kSuffix[data[0] % 4]);
  try {
    std::vector<std::string> notes;
    const upanel::geometry::PanelMesh m = upanel::surface::import_surface(path, {}, &notes);
    (void)m;
  } catch (const upanel::InputError&) {
  } catch (const upanel::IoError&) {
  }
  return 0;
}
