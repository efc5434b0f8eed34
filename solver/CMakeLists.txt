# solver: numerics (std + Eigen + OpenMP), geometry generators, case parsing, snapshot I/O.
# Split into module libraries so each test links (and each change rebuilds) only what it needs.

add_library(upanel_common STATIC errors.cpp file_io.cpp)
add_library(upanel::common ALIAS upanel_common)
target_include_directories(upanel_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(upanel_common PUBLIC Eigen3::Eigen PRIVATE upanel::warnings)

# Panel meshes and their generators (CGAL stays in geometry/remesh_cgal.cpp, issue 6).
add_library(upanel_geometry STATIC
  geometry/mesh.cpp
  geometry/airfoil.cpp
  geometry/wing.cpp
  geometry/revolution.cpp
  geometry/rotor.cpp
)
add_library(upanel::geometry ALIAS upanel_geometry)
target_link_libraries(upanel_geometry PUBLIC upanel::common PRIVATE upanel::warnings)

# Influence kernels of source and doublet panels.
add_library(upanel_kernels STATIC panels.cpp influence.cpp treecode.cpp)
add_library(upanel::kernels ALIAS upanel_kernels)
target_link_libraries(upanel_kernels PUBLIC upanel::common OpenMP::OpenMP_CXX PRIVATE upanel::warnings)
# Vectorisation of the kernel loops without changing a single result: -fno-math-errno lets sqrt
# be inlined (errno is never read in solver/), -fno-trapping-math lets the branch-free selects be
# if-converted (FP traps are never enabled). No -ffast-math: the kernels rely on IEEE rounding,
# infinities and signed zeros. -ffp-contract=off: no FMA contraction, so the AVX-512 / AVX2 /
# baseline clones of the hot loops (influence.cpp) give bit-identical results on every CPU.
target_compile_options(upanel_kernels PRIVATE
                       $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math -ffp-contract=off>)

# Snapshot value types and run-directory files (.vtp, .pvd, loads.csv, manifest.json).
add_library(upanel_snapshot STATIC snapshot/snapshot.cpp snapshot/vtp.cpp snapshot/run_dir.cpp)
add_library(upanel::snapshot ALIAS upanel_snapshot)
target_link_libraries(upanel_snapshot PUBLIC upanel::common PRIVATE nlohmann_json::nlohmann_json upanel::warnings)

# Case files (YAML) -> CaseSpec.
add_library(upanel_case STATIC case_parser.cpp)
add_library(upanel::case ALIAS upanel_case)
# Mesh-file bodies are read (import_surface) while parsing, so file errors point at the `file` key.
target_link_libraries(upanel_case PUBLIC upanel::geometry PRIVATE yaml-cpp upanel::mesh_cgal upanel::warnings)

# The solver proper: kinematics, assembly, solve, surface velocity, loads, simulation driver.
add_library(upanel_solver STATIC
  kinematics.cpp
  surface_velocity.cpp
  loads.cpp
  simulation.cpp
  wake.cpp
  trim.cpp
  geometry/build.cpp
  geometry/overlap.cpp
)
add_library(upanel::solver ALIAS upanel_solver)
target_link_libraries(upanel_solver
  PUBLIC upanel::geometry upanel::kernels upanel::snapshot upanel::case OpenMP::OpenMP_CXX
  PRIVATE upanel::warnings)

# Surface import (STL/OBJ/OFF/PLY), CGAL isotropic remeshing and the AABB-tree surface locator
# (issue 6). CGAL is header-only here; linking CGAL::CGAL privately keeps its flags (e.g.
# -frounding-math) and include paths on this one target. CGAL's imported target is used, never
# UseCGAL.cmake, so CGAL does not touch CMAKE_BUILD_TYPE or CMAKE_CXX_FLAGS.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
add_library(upanel_mesh_cgal STATIC geometry/remesh_cgal.cpp geometry/mesh_file_check.cpp)
add_library(upanel::mesh_cgal ALIAS upanel_mesh_cgal)
target_link_libraries(upanel_mesh_cgal PUBLIC upanel::geometry PRIVATE CGAL::CGAL upanel::warnings)
target_link_libraries(upanel_solver PUBLIC upanel::mesh_cgal)
