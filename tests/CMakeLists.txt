# Test tiers (docs/architecture.md §6): unit, validation, golden, cases; slow ones are opt-in.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(upanel_test_support INTERFACE)
target_include_directories(upanel_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(upanel_test_support INTERFACE
  UPANEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  UPANEL_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One executable per module, each test case a ctest.
# upanel_gtest(NAME LABEL TIMEOUT LIBRARY sources...)
function(upanel_gtest name label timeout library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} upanel_test_support GTest::gtest GTest::gtest_main
                                        upanel::warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                                  ENVIRONMENT "OMP_NUM_THREADS=2")
endfunction()

# Unit tests mirror the module folders (tests/unit/<module>/).
upanel_gtest(common_test unit 60 upanel::common unit/common/common_test.cpp unit/common/colour_range_test.cpp)
upanel_gtest(influence_test unit 60 upanel::kernels unit/kernels/influence_test.cpp)
# Treecode (wake velocities, wake-on-body potential) against direct summation.
upanel_gtest(treecode_test unit 60 upanel::kernels unit/kernels/treecode_test.cpp)
upanel_gtest(geometry_test unit 60 upanel::geometry unit/geometry/geometry_test.cpp)
# Rigid-body flight dynamics (solver/flight/): RK4 against closed forms, conservation, order.
upanel_gtest(flight_test unit 60 upanel::flight unit/flight/rigid_body_test.cpp)
upanel_gtest(remesh_test unit 120 upanel::surface unit/surface/remesh_test.cpp)
upanel_gtest(snapshot_test unit 60 upanel::snapshot unit/snapshot/snapshot_test.cpp)
# The parser (and, for mesh-file bodies, imported when built, the solver's body build).
upanel_gtest(case_parser_test unit 60 upanel::case_file unit/case_file/case_parser_test.cpp)
upanel_gtest(solver_unit_test unit 60 upanel::solver unit/solver/surface_velocity_test.cpp
             unit/solver/kinematics_test.cpp unit/solver/loads_test.cpp unit/solver/simulation_parts_test.cpp
             unit/solver/run_estimate_test.cpp unit/solver/free_flight_test.cpp unit/solver/system_operator_test.cpp)
# The ETA of `upanel run` (app/progress.cpp, compiled in: app/ is no library) on recorded runs.
upanel_gtest(progress_eta_test unit 60 upanel::solver unit/app/progress_eta_test.cpp ${PROJECT_SOURCE_DIR}/app/progress.cpp)
# Bodies overlapping at t = 0 and at every step (solver/overlap.hpp).
upanel_gtest(overlap_test unit 60 upanel::case_file unit/solver/overlap_test.cpp)
upanel_gtest(steady_validation_test validation 300 upanel::case_file validation/steady_validation_test.cpp)
upanel_gtest(unsteady_validation_test validation 300 upanel::solver validation/unsteady_validation_test.cpp)
# Flyby: trim to a target CL, and a wing crossing another wing's tip vortex.
upanel_gtest(flyby_trim_test validation 120 upanel::case_file validation/flyby_trim_test.cpp)
upanel_gtest(flyby_wake_crossing_test validation 120 upanel::case_file validation/flyby_wake_crossing_test.cpp)
# Antisymmetric loading (the flyby's rolling moments): roll damping against lifting line.
upanel_gtest(roll_damping_test validation 120 upanel::case_file validation/roll_damping_test.cpp)
# Free flight (motion.free): the parabola with no fluid, roll subsidence against the code's L_p.
upanel_gtest(free_flight_test validation 300 upanel::case_file validation/free_flight_test.cpp)
upanel_gtest(fast_methods_test validation 300 upanel::case_file validation/fast_methods_test.cpp)
# A wake aimed straight at a body stays outside it (keep-out rule, velocity form).
upanel_gtest(wake_into_body_test validation 120 upanel::case_file validation/wake_into_body_test.cpp)
# Rotor: a hovering type-rotor rotor against blade-element/momentum theory; the
# finer four-bladed variant only under 'slow'.
upanel_gtest(rotor_hover_test validation 600 upanel::solver validation/rotor_hover_test.cpp)
upanel_gtest(rotor_fuselage_test validation 180 upanel::case_file validation/rotor_fuselage_test.cpp)
upanel_gtest(rotor_hover_slow_test slow 3600 upanel::solver validation/rotor_hover_test.cpp)
target_compile_definitions(rotor_hover_slow_test PRIVATE UPANEL_SLOW_TESTS)
# The same file's full-size variants (the paper's meshes), only under the 'slow' label.
upanel_gtest(unsteady_slow_test slow 3600 upanel::solver validation/unsteady_validation_test.cpp)
target_compile_definitions(unsteady_slow_test PRIVATE UPANEL_SLOW_TESTS)

# Rendering: unit tests of the render module and golden images (tests/golden/CMakeLists.txt).
add_subdirectory(golden)
# Reports: golden HTML text and a headless-Chromium check (tests/report/CMakeLists.txt).
add_subdirectory(report)

# The default case's automatic Cp range against its mid-span flow, in the frames and the report.
upanel_gtest(colour_range_case_test cases 120 upanel::case_file cases/colour_range_case_test.cpp)
target_link_libraries(colour_range_case_test PRIVATE upanel::render upanel::report)

# Layering rules R1-R4 and the "uses" column of architecture.md §2, checked by scanning #include lines.
add_test(NAME layering
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_layering.cmake)
set_tests_properties(layering PROPERTIES LABELS unit)

# One C++ style for the tree (.clang-format; scripts/format.sh applies it).
find_program(UPANEL_CLANG_FORMAT clang-format)
add_test(NAME format COMMAND ${CMAKE_COMMAND} -E env CLANG_FORMAT=${UPANEL_CLANG_FORMAT}
                             bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
set_tests_properties(format PROPERTIES LABELS unit TIMEOUT 120)

# The CLI end to end: exit codes and messages for bad input, and every shipped case.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases/cli_test.sh $<TARGET_FILE:upanel>
                          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_runs)
set_tests_properties(cli PROPERTIES LABELS cases TIMEOUT 300)
# Hostile input: ownership of directories, locks, resource limits, what a report embeds.
add_test(NAME hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile_test.sh $<TARGET_FILE:upanel>
                              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile_runs)
set_tests_properties(hostile PROPERTIES LABELS cases TIMEOUT 240)
# Bodies in relative motion killed with SIGKILL and resumed: loads.csv byte for byte.
add_test(NAME resume_relative COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume_relative_test.sh
                                      $<TARGET_FILE:upanel> ${PROJECT_SOURCE_DIR}
                                      ${CMAKE_CURRENT_BINARY_DIR}/resume_relative_runs)
set_tests_properties(resume_relative PROPERTIES LABELS cases TIMEOUT 120)
add_test(NAME mesh_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases/mesh_cli_test.sh $<TARGET_FILE:upanel> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mesh_cli_runs)
set_tests_properties(mesh_cli PROPERTIES LABELS cases TIMEOUT 120)
# Bodies driven into each other part-way through a run: status collision, the steps before kept.
add_test(NAME overlap_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/overlap_test.sh $<TARGET_FILE:upanel>
                                  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/overlap_cli_runs)
set_tests_properties(overlap_cli PROPERTIES LABELS cases TIMEOUT 120)
# Sweeps on this machine: grids, zips, ranges, sweep.csv, a failing member, --resume after a kill.
add_test(NAME sweep_local COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_local_test.sh $<TARGET_FILE:upanel>
                                  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_local_runs)
set_tests_properties(sweep_local PROPERTIES LABELS cases TIMEOUT 240)
# Sweeps through a real Slurm: a single-node cluster on localhost started and stopped by the test
# (tests/sweep/slurm_cluster.sh); the same sweep.csv as the local engine, scancel and --resume.
add_test(NAME sweep_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_slurm_test.sh $<TARGET_FILE:upanel>
                                  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_slurm_runs)
set_tests_properties(sweep_slurm PROPERTIES LABELS cases TIMEOUT 400 SKIP_RETURN_CODE 77)
# Phase lines and the ETA on a real run; alone, since it measures time (RUN_SERIAL).
add_test(NAME progress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cases/progress_test.sh $<TARGET_FILE:upanel>
                               ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/progress_runs)
set_tests_properties(progress PROPERTIES LABELS cases TIMEOUT 180 RUN_SERIAL TRUE)

# VTK's own reader (Debian python3-vtk9, for Debian's /usr/bin/python3) must read our .vtp/.pvd
# files with the values we wrote, and read_vtp must read files VTK wrote. The script runs the
# fixture writer itself; it fails, naming the package, when VTK's Python modules are missing.
add_executable(vtk_fixture_writer support/vtk_fixture_writer.cpp)
target_link_libraries(vtk_fixture_writer PRIVATE upanel::snapshot upanel::warnings)
if(EXISTS /usr/bin/python3)
  set(_upanel_vtk_python_default /usr/bin/python3)
else()
  set(_upanel_vtk_python_default python3)
endif()
set(UPANEL_VTK_PYTHON ${_upanel_vtk_python_default} CACHE FILEPATH
    "Python interpreter that can import vtkmodules (Debian: python3-vtk9 for /usr/bin/python3)")
add_test(NAME vtk_reader
         COMMAND ${UPANEL_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/support/vtk_read_check.py
                 --writer $<TARGET_FILE:vtk_fixture_writer> --workdir ${CMAKE_CURRENT_BINARY_DIR}/vtk_reader_run)
set_tests_properties(vtk_reader PROPERTIES LABELS unit TIMEOUT 60)
