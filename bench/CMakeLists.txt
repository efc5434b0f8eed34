# Benchmarks (Google Benchmark): never part of the test run. Figures go to bench/RESULTS.md.
find_package(benchmark REQUIRED)
add_executable(bench_influence bench_influence.cpp)
target_link_libraries(bench_influence PRIVATE upanel::kernels benchmark::benchmark upanel::warnings)
