# Benchmarks (Google Benchmark): never part of the test run. Figures go to bench/RESULTS.md.
find_package(benchmark REQUIRED)
add_executable(bench_influence bench_influence.cpp)
target_link_libraries(bench_influence PRIVATE upanel::kernels benchmark::benchmark upanel::warnings)

# Rendering: a 1280x720 frame of a 3000-panel body with a 20 000-panel wake (target: < 0.5 s).
add_executable(bench_render bench_render.cpp ${PROJECT_SOURCE_DIR}/tests/golden/fixtures.cpp)
target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR}/tests/golden)
target_link_libraries(bench_render PRIVATE upanel::render benchmark::benchmark upanel::warnings)

add_executable(bench_wagner bench_wagner.cpp)
target_link_libraries(bench_wagner PRIVATE upanel::case_file benchmark::benchmark upanel::warnings)
target_compile_definitions(bench_wagner PRIVATE UPANEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Treecode vs direct summation for wake panels (velocity at wake nodes, potential at body points).
add_executable(bench_treecode bench_treecode.cpp)
target_link_libraries(bench_treecode PRIVATE upanel::kernels benchmark::benchmark upanel::warnings)

# Time per step against body panels and wake panels (plot: bench/solver_scaling.py).
add_executable(bench_solver_scaling bench_solver_scaling.cpp)
target_link_libraries(bench_solver_scaling PRIVATE upanel::case_file upanel::warnings)
target_compile_definitions(bench_solver_scaling PRIVATE UPANEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Surface import: the OFF/PLY structure walk before CGAL reads a file, against the whole import.
add_executable(bench_mesh_import bench_mesh_import.cpp)
target_link_libraries(bench_mesh_import PRIVATE upanel::surface benchmark::benchmark upanel::warnings)
