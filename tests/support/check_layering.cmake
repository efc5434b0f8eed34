# Layering rules R1-R4 of docs/architecture.md, checked by scanning #include lines.
# Run as: cmake -DSOURCE_DIR=<repo> -P check_layering.cmake
set(violations "")

function(scan dir pattern exempt rule)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${dir}/*.hpp" "${SOURCE_DIR}/${dir}/*.cpp")
  foreach(f IN LISTS files)
    if(exempt AND f MATCHES "${exempt}")
      continue()
    endif()
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(l IN LISTS lines)
      if(l MATCHES "${pattern}")
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
        set(violations "${violations}\n  ${rule}: ${rel}: ${l}")
      endif()
    endforeach()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

# R1: the solver knows nothing of render, report, app, OpenCV, OSMesa, Mustache; CGAL only in
# geometry/remesh_cgal.cpp.
scan(solver "[<\"](render|report|app)/|opencv|GL/|osmesa|mustache|kainjow" "" "R1")
scan(solver "[<\"]CGAL/" "remesh_cgal\\.cpp$" "R1/R4 CGAL")
# R2: render and report use solver/snapshot only.
scan(render "[<\"]solver/(geometry|[a-z_]+\\.hpp)" "" "R2")
scan(report "[<\"]solver/(geometry|[a-z_]+\\.hpp)" "" "R2")
# R3: render and report do not know each other.
scan(render "[<\"]report/" "" "R3")
scan(report "[<\"]render/" "" "R3")
# R4: third-party headers stay in named translation units, never in public headers.
file(GLOB_RECURSE headers "${SOURCE_DIR}/solver/*.hpp" "${SOURCE_DIR}/render/*.hpp" "${SOURCE_DIR}/report/*.hpp")
foreach(f IN LISTS headers)
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(l IN LISTS lines)
    if(l MATCHES "yaml-cpp|nlohmann|opencv|CGAL|GL/|mustache|kainjow|CLI/")
      file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
      set(violations "${violations}\n  R4 (public header): ${rel}: ${l}")
    endif()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "layering violations (docs/architecture.md §3):${violations}")
endif()
message(STATUS "layering: R1-R4 hold")
