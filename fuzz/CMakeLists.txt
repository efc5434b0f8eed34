# libFuzzer targets: the readers of user-supplied files. Built only with
# -DUPANEL_FUZZ=ON and clang (preset `fuzz`); the top-level CMakeLists instruments the whole
# build with -fsanitize=fuzzer-no-link,address,undefined in that case.
#
# ctest label `fuzz`: for each target, fuzz_<t> fuzzes for a bounded time starting from the
# seed corpus fuzz/corpus/<t> (plus everything it found before, kept in the build dir), and
# fuzz_<t>_regressions replays fuzz/regressions/<t>/* (every input that once failed: keep it
# there for ever). A failing input lands in build/fuzz/fuzz/artifacts/; copy it into
# fuzz/regressions/<t>/ with the fix.
set(UPANEL_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs at most in the ctest 'fuzz' label")
# With a fixed seed and a fixed number of inputs a run is the same every time, so CI cannot turn
# red by luck; 60000 inputs is what fuzz_mesh (the slowest) runs in ~15 s here. That takes, besides
# the seed: ASLR off (libFuzzer learns compared values, pointers among them: `setarch -R`, skipped
# where the kernel refuses it), -reload=0 (re-reading the corpus directory is timed) and input
# files whose path does not vary (fuzz_common.hpp). A run cut short by max_total_time on a busy
# machine runs a prefix of the same inputs.
set(UPANEL_FUZZ_RUNS 60000 CACHE STRING "Inputs each fuzz target runs in the ctest 'fuzz' label (seed 1)")

add_custom_target(fuzz_all)

# upanel_fuzz_target(NAME LIBRARY sources...)
function(upanel_fuzz_target name library)
  add_executable(fuzz_${name} ${ARGN})
  target_link_libraries(fuzz_${name} PRIVATE ${library} upanel::warnings)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all fuzz_${name})

  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${work} ${artifacts})
  set(dict "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  # Corpus directories: the first collects new inputs (build dir), the others are read only.
  add_test(NAME fuzz_${name}
           COMMAND sh -c "if setarch -R true 2>/dev/null; then exec setarch -R \"$0\" \"$@\"; fi; exec \"$0\" \"$@\""
                   $<TARGET_FILE:fuzz_${name}> -seed=1 -runs=${UPANEL_FUZZ_RUNS} -reload=0 -max_total_time=${UPANEL_FUZZ_SECONDS} -timeout=5 -rss_limit_mb=2048
                   -max_len=65536 -print_final_stats=1 ${dict} -artifact_prefix=${artifacts}/${name}-
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  # -runs=0: execute every input of the directory once, then stop.
  add_test(NAME fuzz_${name}_regressions
           COMMAND fuzz_${name} -runs=0 -timeout=5 -rss_limit_mb=2048 -artifact_prefix=${artifacts}/${name}-regression-
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 180)
  set_tests_properties(fuzz_${name}_regressions PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

upanel_fuzz_target(case_parser upanel::case_file fuzz_case_parser.cpp)
upanel_fuzz_target(sweep_file upanel::case_file fuzz_sweep_file.cpp)
upanel_fuzz_target(airfoil upanel::geometry fuzz_airfoil.cpp)
upanel_fuzz_target(vtp upanel::snapshot fuzz_vtp.cpp)
# The CGAL mesh importer (solver/surface/surface.hpp): STL, OBJ, OFF, PLY.
if(TARGET upanel::surface)
  upanel_fuzz_target(mesh upanel::surface fuzz_mesh.cpp)
  # CGAL 5.5's OFF and PLY readers trust declared counts, indices and types;
  # solver/surface/mesh_file_check.cpp rejects such files before CGAL reads them. One case
  # is left to CGAL: a COFF colour given as a float is converted with
  # static_cast<unsigned char>(value * 255), undefined for a value outside 0..1 but harmless
  # on x86 (the colour is discarded). That is CGAL's code, not ours: do not trap on it.
  target_compile_options(upanel_surface PRIVATE -fno-sanitize=float-cast-overflow)
endif()
