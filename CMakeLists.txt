# upanel: unsteady multi-body 3-D panel method with headless rendering and HTML reports.
cmake_minimum_required(VERSION 3.25)
project(upanel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UPANEL_BUILD_TESTS "Build the test suite" ON)
option(UPANEL_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets in fuzz/ (clang only; preset `fuzz`): instruments the whole build for
# coverage-guided fuzzing with AddressSanitizer and UndefinedBehaviorSanitizer.
option(UPANEL_FUZZ "Build the libFuzzer targets (fuzz/; needs clang)" OFF)

# Every dependency comes from Debian packages; nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# Warnings live in one interface target that every project target links.
add_library(upanel_warnings INTERFACE)
add_library(upanel::warnings ALIAS upanel_warnings)
target_compile_options(upanel_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                 -Wno-deprecated-copy -Wno-maybe-uninitialized -Wno-restrict)

if(UPANEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UPANEL_FUZZ needs clang (libFuzzer): configure with the 'fuzz' preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(common)
add_subdirectory(solver)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(sweep)
add_subdirectory(app)

if(UPANEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UPANEL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(UPANEL_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
# Targets left out of `all` (the asan preset skips what its labels do not run: the app, golden
# and slow tests), so a sanitizer build compiles only what it tests. New targets are built.
set(UPANEL_SKIP_TARGETS "" CACHE STRING "Targets to leave out of the default build (;-list)")
foreach(_upanel_skip IN LISTS UPANEL_SKIP_TARGETS)
  if(TARGET ${_upanel_skip})
    set_target_properties(${_upanel_skip} PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
endforeach()
