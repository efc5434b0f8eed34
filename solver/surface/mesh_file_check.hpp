// Structural checks of OFF and PLY surface files, run before CGAL 5.5's readers see them.
//
// Those readers trust the counts a file declares: they resize arrays to a vertex, face, corner
// or list count before reading the items, cast unchecked doubles to size_t and dereference a
// failed dynamic_cast when a property has an unexpected type. On a garbled file that means
// gigabytes allocated, undefined behaviour or a crash (every case was found by fuzzing; the
// inputs are kept in fuzz/regressions/mesh/). These checks walk the file the way CGAL will and
// reject, with a message naming the line or item, the value and what was expected, any file on
// which CGAL would go wrong. A file that passes may still be rejected by CGAL (a missing index,
// text where a number belongs), which it does cleanly.
#pragma once

#include <string>
#include <string_view>

namespace upanel::mesh_file {

// "" when an OFF file's bytes can be given to CGAL::IO::read_OFF, else what is wrong with them.
// The caller gives CGAL the same bytes (a stream over them), so what is read is what was checked.
std::string off_problem(std::string_view text);

// "" when a PLY file's bytes can be given to CGAL::IO::read_PLY, else what is wrong with them.
std::string ply_problem(std::string_view text);

}  // namespace upanel::mesh_file
