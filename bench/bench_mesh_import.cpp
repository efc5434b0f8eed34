// Surface import: the OFF/PLY structure walk that runs before CGAL reads a file
// (solver/surface/mesh_file_check.hpp, with reading the file) against the whole import (CGAL read, merge, closure,
// orientation and self-intersection checks), on UV spheres of N triangles written as text OFF,
// ASCII PLY and binary PLY. The walk must stay linear in the file size and small against the
// import. Figures: bench/RESULTS.md, "Surface import".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "common/file_io.hpp"
#include "solver/surface/mesh_file_check.hpp"
#include "solver/surface/surface.hpp"

namespace {

enum Format { kOff = 0, kPlyAscii = 1, kPlyBinary = 2 };

/// A closed UV sphere of about `faces` triangles in the given format; returns its path (written
/// once per size and format into the temp directory).
std::string sphere_file(int faces, Format format) {
  const int rings = std::max(3, static_cast<int>(std::sqrt(faces / 2.0)));
  const int segments = std::max(3, faces / (2 * rings));
  std::vector<std::array<double, 3>> v{{0.0, 0.0, 1.0}};
  for (int i = 1; i < rings; ++i) {
    const double th = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / segments;
      v.push_back({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
    }
  }
  v.push_back({0.0, 0.0, -1.0});
  const int last = static_cast<int>(v.size()) - 1;
  std::vector<std::array<int, 3>> f;
  auto at = [&](int ring, int seg) { return 1 + ring * segments + (seg % segments); };
  for (int j = 0; j < segments; ++j) f.push_back({0, at(0, j), at(0, j + 1)});
  for (int i = 0; i + 2 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j) f.push_back({last, at(rings - 2, j + 1), at(rings - 2, j)});

  static const char* const kExt[] = {".off", "_ascii.ply", "_binary.ply"};
  const std::string path =
      (std::filesystem::temp_directory_path() / ("upanel_bench_sphere_" + std::to_string(faces) + kExt[format]))
          .string();
  if (std::filesystem::exists(path)) return path;
  std::ofstream out(path, std::ios::binary);
  if (format == kOff) {
    out << "OFF\n" << v.size() << ' ' << f.size() << " 0\n";
  } else {
    out << "ply\nformat " << (format == kPlyAscii ? "ascii" : "binary_little_endian") << " 1.0\nelement vertex "
        << v.size() << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << f.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
  }
  char line[128];
  for (const auto& p : v) {
    if (format == kPlyBinary) {
      for (double c : p) {
        const float x = static_cast<float>(c);
        out.write(reinterpret_cast<const char*>(&x), 4);
      }
    } else {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p[0], p[1], p[2]);
      out << line;
    }
  }
  for (const auto& t : f) {
    if (format == kPlyBinary) {
      const unsigned char n = 3;
      out.write(reinterpret_cast<const char*>(&n), 1);
      out.write(reinterpret_cast<const char*>(t.data()), 12);
    } else {
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    }
  }
  return path;
}

void BM_StructureWalk(benchmark::State& state) {
  const auto format = static_cast<Format>(state.range(1));
  const std::string path = sphere_file(static_cast<int>(state.range(0)), format);
  for (auto _ : state) {
    const std::string bytes = upanel::read_file(path);  // as import_surface does
    const std::string problem =
        format == kOff ? upanel::mesh_file::off_problem(bytes) : upanel::mesh_file::ply_problem(bytes);
    if (!problem.empty()) state.SkipWithError(problem.c_str());
    benchmark::DoNotOptimize(problem);
  }
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

void BM_WholeImport(benchmark::State& state) {
  const auto format = static_cast<Format>(state.range(1));
  const std::string path = sphere_file(static_cast<int>(state.range(0)), format);
  for (auto _ : state) {
    const upanel::geometry::PanelMesh m = upanel::surface::import_surface(path);
    benchmark::DoNotOptimize(m.num_faces());
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int format : {kOff, kPlyAscii, kPlyBinary})
    for (int faces : {10000, 100000, 400000}) b->Args({faces, format});
  b->ArgNames({"faces", "format"})->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_StructureWalk)->Apply(sizes);
BENCHMARK(BM_WholeImport)->Apply(sizes)->Iterations(1);
BENCHMARK_MAIN();
