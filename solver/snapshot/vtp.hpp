// VTK XML PolyData (.vtp) and ParaView collection (.pvd) files for snapshots.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "solver/snapshot/snapshot.hpp"

namespace upanel::snapshot {

/// Writes a snapshot as VTK XML PolyData (binary, base64-encoded inline, UInt64 headers):
/// Points, Polys, CellData arrays kind, body_id, component_id (Int32), mu, sigma, cp
/// (Float64), velocity (Float64×3); FieldData step, time, body_names, component_names.
/// Written to a temporary name and renamed, so the file is complete or absent. Throws IoError.
void write_vtp(const std::string& path, const Snapshot& snapshot);

/// Reads a file written by write_vtp (and any VTK XML PolyData with the same arrays in
/// ascii or inline-binary form). Throws IoError naming the file and what was wrong.
[[nodiscard]] Snapshot read_vtp(const std::string& path);

/// Writes a ParaView collection (.pvd) listing (time, relative path) pairs, atomically.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

/// Reads a .pvd: (time, path relative to the .pvd) pairs in file order. Throws IoError.
[[nodiscard]] std::vector<std::pair<double, std::string>> read_pvd(const std::string& path);

}  // namespace upanel::snapshot
