# solver/: one folder per module library, so a test links (and a change rebuilds) only what it
# needs; docs/architecture.md draws the layers. This folder's top level is the solver proper.
add_subdirectory(kernels)
add_subdirectory(geometry)
add_subdirectory(flight)
add_subdirectory(surface)
add_subdirectory(snapshot)
add_subdirectory(case_file)

# upanel::solver: kinematics, bodies (body_build, body_set), overlap check, rotor downwash, the
# wakes (wake, wake_influence), the body system (linear_system), surface velocity, loads, the
# time-stepping driver (simulation) and trim.
add_library(upanel_solver STATIC
  kinematics.cpp
  body_build.cpp
  body_set.cpp
  overlap.cpp
  surface_velocity.cpp
  rotor_downwash.cpp
  wake.cpp
  wake_influence.cpp
  linear_system.cpp
  system_operator.cpp
  loads.cpp
  run_estimate.cpp
  free_flight.cpp
  simulation.cpp
  trim.cpp
)
add_library(upanel::solver ALIAS upanel_solver)
target_link_libraries(upanel_solver
  PUBLIC upanel::geometry upanel::kernels upanel::flight upanel::surface upanel::snapshot OpenMP::OpenMP_CXX
  PRIVATE upanel::warnings)
